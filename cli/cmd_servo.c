/* cmd_servo.c: `hddyn servo [FILE] [--set ...] [--models nominal|all] [-j N] [--out DIR]`: the
 * sampled-data track-following servo and its position-error budget (the library's servo job). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hddyn/servo.h"
#include "hddyn/servo_pivot.h"

void hdd_cmd_servo_help(void)
{
    printf("usage: hddyn servo [FILE] [--set section.key=value ...] [--models nominal|all] [-j N] [--out DIR]\n"
           "                   [--quiet]\n\n"
           "Sampled-data head-positioning servo in track following: the plant in modal form (a family of\n"
           "perturbed models), discretised exactly with zero-order hold and the input delay; a controller\n"
           "chain of discrete blocks at the PES rate Ts = 60/(rpm sectors) and at Ts/m (multirate); RRO,\n"
           "force disturbance, disk flutter and sensor noise; the position-error budget evaluated as the\n"
           "IEEJ/NSS HDD benchmark does (first 10 ms dropped, RPE p-p, NRPE 3 sigma, in nm and %% of the track\n"
           "pitch), and each disturbance's contribution. An unstable closed loop: exit 1, no budget.\n"
           "With no FILE: the thesis's actuator with the flexible arm and the pivot clearance\n"
           "(examples/servo/thesis.ini: the arm of examples/thesis/arm.inp on the Table 2.1 bearing, r = 10 nm,\n"
           "the thesis's PD law at 3000 rpm x 400 sectors with a notch, the runout and the spindle's whirl);\n"
           "the IEEJ benchmark: examples/servo/ieej_v1.ini.\n\n"
           "  --models nominal   case 1 of the family only (default)\n"
           "  --models all       every case (loop gains x dF x dZ x dG rows): the benchmark's 30\n"
           "  -j N               threads over the cases (default: OpenMP's)\n\n"
           "outputs in DIR (default out/servo): pes.csv, budget.csv, margins.csv, rpe.csv, spectrum.csv (the\n"
           "NRPE's Welch PSD and the PSD predicted from the disturbance spectra and the closed loop),\n"
           "freqresp.csv, crossovers.csv, summary.json, pes_trace.png, rpe.png, pes_spectrum.png (simulated\n"
           "and predicted), bode.png, nyquist.png, sensitivity.png, margins.png. servo.nrpe_spectral_points\n"
           "sets the spectral cross-check of the predicted NRPE (N = 8192; 0 skips it: faster with many cases)\n\n"
           "scenario keys (INI sections and keys; --set section.key=value overrides):\n");
    hdd_scenario_write_doc(hdd_servo_keys, hdd_servo_nkeys, stdout, 0);
}

/* servo-pivot: without a FILE the built-in thesis scenario (examples/servo/thesis.ini), then --set */
static int servo_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    (void)ud;
    if (!o->file) {
        hdd_error err;
        hdd_error_clear(&err);
        if (hdd_scenario_load_string(sc, "built-in thesis scenario", hdd_servo_pivot_default_scenario(), &err))
            return hdd_cli_report("servo", &err);
    }
    return hdd_cli_load_scenario(sc, o, "servo");
}

static int servo_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    hdd_servo_job **job = ud;
    const char *mo = hdd_cli_opt(o, "--models");
    hdd_servo_models models = HDD_SERVO_MODELS_NOMINAL;
    if (mo && strcmp(mo, "all") == 0) models = HDD_SERVO_MODELS_ALL;
    else if (mo && strcmp(mo, "nominal") != 0)
        return hdd_error_set(err, HDD_EUSAGE, "--models", 0, "'%s' is not nominal or all", mo);
    int threads = 0;
    const char *j = hdd_cli_opt(o, "-j");
    if (j) {
        char *end;
        long v = strtol(j, &end, 10);
        if (*end || v < 1 || v > 4096)
            return hdd_error_set(err, HDD_EUSAGE, "-j", 0, "'%s' is not a thread count 1..4096", j);
        threads = (int)v;
    }
    int rc = hdd_servo_job_create(sc, models, job, err);
    return rc ? rc : hdd_servo_job_run(*job, &hdd_cli_interrupted, threads, err);
}

static int servo_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_servo_job_write(*(hdd_servo_job **)ud, os, err);
}

static void servo_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_servo_job_print(*(hdd_servo_job **)ud, stdout);
}

static void servo_cleanup(void *ud)
{
    hdd_servo_job_free(*(hdd_servo_job **)ud);
}

int hdd_cmd_servo(int argc, char **argv)
{
    static const char *const valued[] = {"--models", "-j", NULL};
    hdd_servo_job *job = NULL;
    const hdd_cli_job cj = {.cmd = "servo",
                            .out_default = "out/servo",
                            .valued = valued,
                            .keys = hdd_servo_keys,
                            .nkeys = hdd_servo_nkeys,
                            .ud = &job,
                            .setup = servo_setup,
                            .run = servo_run,
                            .write = servo_write,
                            .print = servo_print,
                            .cleanup = servo_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
