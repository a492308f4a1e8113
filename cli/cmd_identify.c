/* cmd_identify.c: `hddyn identify FRF [--config INI] [--set ...] [--out DIR]`: modal parameters
 * from FRFs (src/ema). The command maps arguments and exit codes. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/ema.h"

void hdd_cmd_identify_help(void)
{
    printf("usage: hddyn identify FRF [--config INI] [--set section.key=value ...] [--out DIR] [--quiet]\n\n"
           "Modal parameters from FRFs (frf.csv of hddyn frf or UFF 58 FRF records): poles by pLSCF (PolyMAX)\n"
           "over a range of model orders with a stabilisation diagram, physical poles chosen by clustering\n"
           "over the orders (or selection.bands_hz / poles_hz by hand), mode shapes and residues by LSFD\n"
           "with lower and upper residuals, complex or real modes; mass-normalised when the FRFs hold a\n"
           "driving point (docs/ema.md).\n\n"
           "outputs in DIR (default out/identify): modes.csv (mode,freq_hz,damping_ratio,<dof>_re,<dof>_im),\n"
           "stabilisation.csv, stabilisation.png, synthesis.png, summary.json (per-FRF FRAC and error)\n\n"
           "exit codes: 0 success, 1 no physical pole found or a singular fit, 2 bad usage or input (a model\n"
           "order that exceeds the data, a bad FRF file)\n\n"
           "scenario keys:\n");
    hdd_scenario_write_doc(hdd_identify_keys, hdd_identify_nkeys, stdout, 0);
}

static int id_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    (void)ud;
    if (!o->file) {
        fprintf(stderr, "hddyn identify: no FRF file given (usage: hddyn identify FRF; hddyn help identify)\n");
        return 2;
    }
    hdd_error err;
    hdd_error_clear(&err);
    const char *ini = hdd_cli_opt(o, "--config");
    if (ini && hdd_scenario_load_file(sc, ini, &err)) return hdd_cli_report("identify", &err);
    for (size_t i = 0; i < o->nsets; i++)
        if (hdd_scenario_set(sc, o->sets[i], &err)) return hdd_cli_report("identify", &err);
    return 0;
}

static int id_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    hdd_identify_job **job = ud;
    int rc = hdd_identify_job_create(sc, o->file, job, err);
    return rc ? rc : hdd_identify_job_run(*job, &hdd_cli_interrupted, err);
}

static int id_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_identify_job_write(*(hdd_identify_job **)ud, os, err);
}

static void id_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_identify_job_print(*(hdd_identify_job **)ud, stdout);
}

static void id_cleanup(void *ud)
{
    hdd_identify_job_free(*(hdd_identify_job **)ud);
}

int hdd_cmd_identify(int argc, char **argv)
{
    static const char *const valued[] = {"--config", NULL};
    hdd_identify_job *job = NULL;
    const hdd_cli_job cj = {.cmd = "identify",
                            .out_default = "out/identify",
                            .valued = valued,
                            .keys = hdd_identify_keys,
                            .nkeys = hdd_identify_nkeys,
                            .ud = &job,
                            .setup = id_setup,
                            .run = id_run,
                            .write = id_write,
                            .print = id_print,
                            .cleanup = id_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
