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

int hdd_cmd_spindle(int argc, char **argv)
{
    hdd_cli_opts o;
    int code = hdd_cli_parse(argc, argv, NULL, NULL, &o);
    if (code) {
        hdd_cli_opts_free(&o);
        return code;
    }
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    hdd_spindle_job *job = NULL;
    hdd_outset *os = NULL;
    if (hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, &err)) {
        code = hdd_cli_report("spindle", &err);
        goto done;
    }
    if ((code = hdd_cli_load_scenario(sc, &o, "spindle"))) goto done;
    if (hdd_spindle_job_create(sc, &job, &err) || hdd_spindle_job_run(job, &err)) {
        code = hdd_cli_report("spindle", &err);
        goto done;
    }
    if (hdd_cli_interrupted) {
        fprintf(stderr, "hddyn spindle: interrupted; nothing written\n");
        code = 1;
        goto done;
    }
    const char *dir = o.out_dir ? o.out_dir : "out/spindle";
    if (hdd_outset_create(dir, &os, &err) || hdd_spindle_job_write(job, os, &err) ||
        (hdd_cli_interrupted ? hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written") : 0) ||
        hdd_outset_commit(os, &err)) {
        code = hdd_cli_report("spindle", &err);
        goto done;
    }
    if (!o.quiet) {
        hdd_spindle_job_print(job, stdout);
        printf("  results in %s/\n", dir);
    }
    code = 0;
done:
    hdd_outset_free(os);
    hdd_spindle_job_free(job);
    hdd_scenario_free(sc);
    hdd_cli_opts_free(&o);
    return code;
}
