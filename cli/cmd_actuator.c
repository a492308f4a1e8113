/* cmd_actuator.c: `hddyn actuator [FILE] [--set ...] [--method M] [--out DIR]`: the rotary
 * actuator with pivot clearance of thesis Chapter 2. The work is the library's actuator job
 * (actuator.h: hdd_actuator_job); this file maps --method to the scenario, and the outcome to
 * messages and exit codes through the commands' skeleton (cli/job.c). */
#include <stdio.h>

#include "cli.h"
#include "hddyn/actuator.h"

void hdd_cmd_actuator_help(void)
{
    printf("usage: hddyn actuator [FILE] [--set section.key=value ...] [--method exact|thesis|rkgill|cvode]\n"
           "                      [--out DIR] [--quiet]\n\n"
           "Bearing displacement Y_p = y_p/a and head positioning error E_h = (y_tr - y_h)/a of the rotary\n"
           "actuator with pivot-bearing clearance under servo control (thesis eqs. 2.1-2.35), after a seek\n"
           "step (or successive seeks) with sinusoidal track runout. With no FILE: Table 2.1 (R = 1e-2).\n"
           "Methods: exact (default; per-regime matrix exponential, transitions located to roundoff),\n"
           "thesis (eqs. 2.30-2.33, fixed step), rkgill (Runge-Kutta-Gill), cvode (SUNDIALS, adaptive;\n"
           "the only one for bearing.contact = hertz). --method overrides solver.method.\n\n"
           "outputs in DIR (default out/actuator): history.csv (tau,Yp,Eh,z1,z2,z3,z4,contact),\n"
           "events.csv, summary.json, Yp.png, Eh.png\n\n"
           "scenario keys (INI sections and keys; --set section.key=value overrides):\n");
    hdd_scenario_write_doc(hdd_actuator_key_table, hdd_actuator_nkeys, stdout, 0);
}

/* --method overrides solver.method; an unknown one is refused before the scenario is read. */
static int actuator_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    (void)ud;
    const char *method = hdd_cli_opt(o, "--method");
    if (!method) return hdd_cli_load_scenario(sc, o, "actuator");
    char set[64];
    snprintf(set, sizeof set, "solver.method=%s", method);
    hdd_actuator_method m;
    if (hdd_actuator_method_parse(method, &m)) {
        fprintf(stderr, "hddyn actuator: --method %s: unknown method (exact, thesis, rkgill, cvode)\n", method);
        return 2;
    }
    int code = hdd_cli_load_scenario(sc, o, "actuator");
    if (code) return code;
    hdd_error err;
    hdd_error_clear(&err);
    return hdd_scenario_set(sc, set, &err) ? hdd_cli_report("actuator", &err) : 0;
}

static int actuator_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    (void)o;
    hdd_actuator_job **job = ud;
    int rc = hdd_actuator_job_create(sc, job, err);
    if (!rc) rc = hdd_actuator_job_run(*job, &hdd_cli_interrupted, err);
    if (rc) return rc;
    const char *const *notes;
    size_t n = hdd_actuator_job_notes(*job, &notes);
    for (size_t i = 0; i < n; i++)
        fprintf(stderr, "hddyn actuator: warning: %s\n", notes[i]);
    return HDD_OK;
}

static int actuator_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_actuator_job_write(*(hdd_actuator_job **)ud, os, err);
}

static void actuator_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_actuator_job_print(*(hdd_actuator_job **)ud, stdout);
}

static void actuator_cleanup(void *ud)
{
    hdd_actuator_job_free(*(hdd_actuator_job **)ud);
}

int hdd_cmd_actuator(int argc, char **argv)
{
    static const char *const valued[] = {"--method", NULL};
    hdd_actuator_job *job = NULL;
    const hdd_cli_job cj = {.cmd = "actuator",
                            .out_default = "out/actuator",
                            .valued = valued,
                            .keys = hdd_actuator_key_table,
                            .nkeys = hdd_actuator_nkeys,
                            .ud = &job,
                            .setup = actuator_setup,
                            .run = actuator_run,
                            .write = actuator_write,
                            .print = actuator_print,
                            .cleanup = actuator_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
