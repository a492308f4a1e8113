/* cmd_update.c: `hddyn update DECK.inp --target MODES [--param NAME[=LO:HI] ...] [--config INI]
 * [--set ...] [--out DIR]`: FE model updating against target modes (src/update). The command
 * maps arguments and exit codes. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/update.h"

void hdd_cmd_update_help(void)
{
    printf("usage: hddyn update DECK.inp --target MODES [--param NAME[=LO:HI] ...] [--config INI]\n"
           "                    [--set section.key=value ...] [--out DIR] [--quiet]\n\n"
           "FE model updating: changes the named values of the deck, within bounds, until its modes match the\n"
           "target modes (a modes.csv of hddyn identify, a mode,freq_hz table, or a hddyn modal output\n"
           "directory): least squares on the paired relative frequency residuals plus a weighted (1 - MAC)\n"
           "term, by Levenberg-Marquardt on finite-difference sensitivities or NLopt's BOBYQA (docs/ema.md).\n\n"
           "  --target MODES   target modes; paired with the FE modes by MAC when they have shapes at the\n"
           "                   deck's nodes, else in order with the elastic FE modes\n"
           "  --param NAME[=LO:HI]  a value to update, repeatable (and update.params): material.NAME.E,\n"
           "                   material.NAME.nu, material.NAME.density, beam.ELSET.a|b|r|t|t1..t4 (or dim1..),\n"
           "                   shell.ELSET.thickness, mass.ELSET, rotary.ELSET.I11|I22|I33, spring.ELSET.k;\n"
           "                   bounds in the value's unit (default: deck value / and x update.bound_factor)\n\n"
           "outputs in DIR (default out/update): updated.inp (the deck with the new values, every other byte\n"
           "kept), parameters.csv, sensitivity.csv ((p/f) df/dp at the start and the end), pairs.csv (the\n"
           "correlation before and after), history.csv, frequencies.png, summary.json\n\n"
           "exit codes: 0 success, 1 no convergence or a failed eigensolution, 2 bad usage or input (an\n"
           "unknown parameter, bounds that exclude the deck's value, no target mode that pairs)\n\n"
           "scenario keys:\n");
    hdd_scenario_write_doc(hdd_update_keys, hdd_update_nkeys, stdout, 0);
}

typedef struct upd_cli {
    hdd_update_job *job;
    const char *target;
    const char *specs[HDD_UPDATE_MAX_PARAMS + 1];
    size_t nspecs;
} upd_cli;

static int upd_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    upd_cli *c = ud;
    if (!o->file) {
        fprintf(stderr, "hddyn update: no deck given (usage: hddyn update DECK.inp --target MODES --param NAME; "
                        "hddyn help update)\n");
        return 2;
    }
    if (!(c->target = hdd_cli_opt(o, "--target"))) {
        fprintf(stderr, "hddyn update: --target MODES is required (a modes.csv or a hddyn modal directory)\n");
        return 2;
    }
    for (size_t i = 0; i + 1 < o->nrest; i++)
        if (strcmp(o->rest[i], "--param") == 0) {
            if (c->nspecs == HDD_UPDATE_MAX_PARAMS) {
                fprintf(stderr, "hddyn update: more than %d --param\n", HDD_UPDATE_MAX_PARAMS);
                return 2;
            }
            c->specs[c->nspecs++] = o->rest[++i];
        } else if (o->rest[i][0] == '-')
            i++; /* the value of another valued option */
    hdd_error err;
    hdd_error_clear(&err);
    const char *ini = hdd_cli_opt(o, "--config");
    if (ini && hdd_scenario_load_file(sc, ini, &err)) return hdd_cli_report("update", &err);
    for (size_t i = 0; i < o->nsets; i++)
        if (hdd_scenario_set(sc, o->sets[i], &err)) return hdd_cli_report("update", &err);
    return 0;
}

static int upd_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    upd_cli *c = ud;
    int rc = hdd_update_job_create(sc, o->file, c->target, c->specs, c->nspecs, &c->job, err);
    return rc ? rc : hdd_update_job_run(c->job, &hdd_cli_interrupted, err);
}

static int upd_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_update_job_write(((upd_cli *)ud)->job, os, err);
}

static void upd_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_update_job_print(((upd_cli *)ud)->job, stdout);
}

static void upd_cleanup(void *ud)
{
    hdd_update_job_free(((upd_cli *)ud)->job);
}

int hdd_cmd_update(int argc, char **argv)
{
    static const char *const valued[] = {"--config", "--target", "--param", NULL};
    upd_cli c;
    memset(&c, 0, sizeof c);
    const hdd_cli_job cj = {.cmd = "update",
                            .out_default = "out/update",
                            .valued = valued,
                            .keys = hdd_update_keys,
                            .nkeys = hdd_update_nkeys,
                            .ud = &c,
                            .setup = upd_setup,
                            .run = upd_run,
                            .write = upd_write,
                            .print = upd_print,
                            .cleanup = upd_cleanup};
    return hdd_cli_run_job(&cj, argc, argv);
}
