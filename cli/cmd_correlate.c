/* cmd_correlate.c: `hddyn correlate A [B] [--set ...] [--out DIR]`: MAC, pairs, frequency
 * differences and COMAC of two mode sets, or the auto-MAC of one (src/ema/correlate.c). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "hddyn/ema.h"

void hdd_cmd_correlate_help(void)
{
    printf("usage: hddyn correlate A [B] [--config INI] [--set section.key=value ...] [--out DIR] [--quiet]\n\n"
           "Correlates two mode sets: A and B are each a modes.csv (hddyn identify) or the output directory\n"
           "of hddyn modal (its mode_shapes.csv). DOFs are matched by node and direction (3z is node 3 uz;\n"
           "7-x is node 7 ux with the opposite sense), or with correlate.match = coordinates each of A's\n"
           "nodes to the nearest node of B (correlate.a_nodes, b_nodes: node,x_m,y_m,z_m). With A alone: the\n"
           "auto-MAC of A, to judge a test's sensor placement (docs/ema.md).\n\n"
           "outputs in DIR (default out/correlate): mac.csv (a_mode,b_mode,mac), pairs.csv (a_mode,b_mode,\n"
           "a_freq_hz,b_freq_hz,freq_diff_pct,mac), comac.csv (dof,comac), matched.csv (by coordinates:\n"
           "a_dof,b_node,distance), mac.png, summary.json\n\n"
           "exit codes: 0 success, 2 bad usage or input (fewer than 2 common DOFs)\n\n"
           "scenario keys:\n");
    hdd_scenario_write_doc(hdd_correlate_keys, hdd_correlate_nkeys, stdout, 0);
}

typedef struct corr_cli {
    hdd_correlate_job *job;
    const char *b;
} corr_cli;

static int corr_setup(void *ud, const hdd_cli_opts *o, hdd_scenario *sc)
{
    (void)ud;
    if (!o->file) {
        fprintf(stderr, "hddyn correlate: no mode set given (usage: hddyn correlate A [B]; hddyn help correlate)\n");
        return 2;
    }
    hdd_error err;
    hdd_error_clear(&err);
    const char *ini = hdd_cli_opt(o, "--config");
    if (ini && hdd_scenario_load_file(sc, ini, &err)) return hdd_cli_report("correlate", &err);
    for (size_t i = 0; i < o->nsets; i++)
        if (hdd_scenario_set(sc, o->sets[i], &err)) return hdd_cli_report("correlate", &err);
    return 0;
}

static int corr_run(void *ud, const hdd_cli_opts *o, hdd_scenario *sc, hdd_error *err)
{
    corr_cli *c = ud;
    int rc = hdd_correlate_job_create(sc, o->file, c->b, &c->job, err);
    return rc ? rc : hdd_correlate_job_run(c->job, &hdd_cli_interrupted, err);
}

static int corr_write(void *ud, hdd_outset *os, hdd_error *err)
{
    return hdd_correlate_job_write(((corr_cli *)ud)->job, os, err);
}

static void corr_print(void *ud, const hdd_cli_opts *o)
{
    (void)o;
    hdd_correlate_job_print(((corr_cli *)ud)->job, stdout);
}

static void corr_cleanup(void *ud)
{
    hdd_correlate_job_free(((corr_cli *)ud)->job);
}

int hdd_cmd_correlate(int argc, char **argv)
{
    static const char *const valued[] = {"--config", NULL};
    corr_cli c = {NULL, NULL};
    /* the common parser takes one input file: take the second positional argument (B) out here */
    char *args[256];
    int n = 0, pos = 0;
    if (argc > 255) {
        fprintf(stderr, "hddyn correlate: too many arguments\n");
        return 2;
    }
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];

        if (i > 0 && a[0] != '-' &&
            !(i > 1 && (strcmp(argv[i - 1], "--set") == 0 || strcmp(argv[i - 1], "--out") == 0 ||
                        strcmp(argv[i - 1], "--config") == 0))) {
            if (++pos == 2) {
                c.b = a;
                continue;
            }
        }

        args[n++] = argv[i];
    }
    args[n] = NULL;
    const hdd_cli_job cj = {.cmd = "correlate",
                            .out_default = "out/correlate",
                            .valued = valued,
                            .keys = hdd_correlate_keys,
                            .nkeys = hdd_correlate_nkeys,
                            .ud = &c,
                            .setup = corr_setup,
                            .run = corr_run,
                            .write = corr_write,
                            .print = corr_print,
                            .cleanup = corr_cleanup};
    return hdd_cli_run_job(&cj, n, args);
}
