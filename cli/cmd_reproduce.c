/* cmd_reproduce.c: `hddyn reproduce [--out DIR]`: every table and figure of the thesis in one
 * HTML report (DIR/index.html), with progress on stderr. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "hddyn/report.h"

void hdd_cmd_reproduce_help(void)
{
    printf("usage: hddyn reproduce [--out DIR] [--quick] [--quiet]\n\n"
           "Runs every analysis of the thesis on its built-in default and writes DIR/index.html (default\n"
           "out/report) with its figures beside it: Table 2.1 and Figs. 2.3-2.31 (actuator), Table 3.1 and\n"
           "Figs. 3.4-3.7 (arm), Table 4.2 and Figs. 4.4-4.19 (spindle), each beside the published values,\n"
           "the thesis's conclusions checked against computed numbers, and the analyses that go past it\n"
           "(among them the rebuilt arm updated to Table 3.1's frequencies: hddyn update, docs/ema.md).\n"
           "Parts whose analysis is not available are listed as missing. The directory can be zipped and\n"
           "opened anywhere (no network).\n\n"
           "  --quick   a smoke run: sections that offer a smaller run take it and say so in the report\n"
           "            (the model updating stops at update.ftol = 0.01); for tests under valgrind\n");
}

typedef struct progress_state {
    struct timespec t0;
    int quiet;
} progress_state;

static void progress(void *ud, int stage, int nstages, const char *name)
{
    progress_state *ps = ud;
    if (ps->quiet) return;
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    double el = (double)(t.tv_sec - ps->t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - ps->t0.tv_nsec);
    fprintf(stderr, "[%d/%d %6.1f s] %s\n", stage, nstages, el, name);
}

int hdd_cmd_reproduce(int argc, char **argv)
{
    hdd_cli_opts o;
    static const char *const flags[] = {"--quick", NULL};
    int code = hdd_cli_parse(argc, argv, NULL, flags, &o);
    if (code) {
        hdd_cli_opts_free(&o);
        return code;
    }
    if (o.file || o.nsets) {
        fprintf(stderr, "hddyn reproduce: takes no input file and no --set (it reproduces the thesis defaults)\n");
        hdd_cli_opts_free(&o);
        return 2;
    }
    const char *dir = o.out_dir ? o.out_dir : "out/report";
    char cmdline[1024];
    int quick = hdd_cli_flag(&o, "--quick");
    snprintf(cmdline, sizeof cmdline, "hddyn reproduce --out %s%s", dir, quick ? " --quick" : "");
    progress_state ps = {{0, 0}, o.quiet};
    clock_gettime(CLOCK_MONOTONIC, &ps.t0);
    hdd_reproduce_options ro = {cmdline, progress, &ps, &hdd_cli_interrupted, quick};
    hdd_error err;
    hdd_error_clear(&err);
    hdd_outset *os = NULL;
    if (hdd_outset_create(dir, &os, &err) || hdd_reproduce_run(os, &ro, &err) ||
        (hdd_cli_interrupted ? hdd_error_set(&err, HDD_EINTR, NULL, 0, "interrupted; nothing written") : 0) ||
        hdd_outset_commit(os, &err)) {
        code = hdd_cli_report("reproduce", &err);
    } else {
        code = 0;
        if (!o.quiet) fprintf(stderr, "report: %s/index.html\n", dir);
    }
    hdd_outset_free(os);
    hdd_cli_opts_free(&o);
    return code;
}
