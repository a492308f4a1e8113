/* cmd_spindle.c: `hddyn spindle [FILE] [--set ...] [--out DIR]`: the eight-disk spindle of
 * thesis Chapter 4 (natural frequencies, mode shapes, critical speeds, forced response). */
#include <stdio.h>

#include "cli.h"
#include "hddyn/rotor.h"

void hdd_cmd_spindle_help(void)
{
    printf("usage: hddyn spindle [FILE] [--set section.key=value ...] [--out DIR] [--quiet]\n\n"
           "Whirl and torsion natural frequencies and mass-normalised mode shapes of n disk stations on a\n"
           "shaft (thesis eqs. 4.1-4.24), critical-speed margins to the operating speed, and the response\n"
           "to disk unbalance and motor-torque fluctuation by modal superposition (eqs. 4.26-4.40).\n"
           "With no FILE: the thesis spindle (Table 4.1). Amplitudes are 0-to-peak.\n\n"
           "outputs in DIR (default out/spindle): frequencies.csv, modes_whirl.csv, modes_torsion.csv,\n"
           "response.csv, summary.json, mode_{whirl,torsion}_K.png, response_{whirl,torsion}.png\n\n"
           "scenario keys (INI sections and keys; --set section.key=value overrides):\n");
    hdd_scenario_write_doc(hdd_spindle_keys, hdd_spindle_nkeys, stdout, 0);
}

static int spindle_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    (void)o;
    hdd_spindle_job **job = ud;
    int rc = hdd_spindle_job_create(sc, job, err);
    return rc ? rc : hdd_spindle_job_run(*job, &hdd_cli_interrupted, err);
}

static int spindle_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_spindle_job_write(*(hdd_spindle_job **)ud, os, err);
}

static void spindle_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_spindle_job_print(*(hdd_spindle_job **)ud, stdout);
}

static void spindle_cleanup(void *ud)
{
    hdd_spindle_job_free(*(hdd_spindle_job **)ud);
}

int hdd_cmd_spindle(int argc, char **argv)
{
    hdd_spindle_job *job = NULL;
    const hdd_cli_job cj = {.cmd = "spindle",
                            .out_default = "out/spindle",
                            .keys = hdd_spindle_keys,
                            .nkeys = hdd_spindle_nkeys,
                            .ud = &job,
                            .run = spindle_run,
                            .write = spindle_write,
                            .print = spindle_print,
                            .cleanup = spindle_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
