/* cmd_bench.c: `hddyn bench [NAME ...] [--out DIR] [--quick]`: which benchmarks run, where their
 * results go, and the exit code. The benchmarks themselves (timings, never tests) are the harness
 * in bench/harness/ (hddyn_bench.h), one file each. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "hddyn_bench.h"

void hdd_cmd_bench_help(void)
{
    size_t n;
    const hdd_bench *b = hdd_bench_list(&n);
    printf("usage: hddyn bench [NAME ...] [--out DIR] [--quick]\n\n"
           "Runs benchmarks (all when no NAME is given) and writes their results into DIR\n"
           "(default out/bench). Timings are CPU time of this process (peers: of theirs).\n"
           "--quick runs reduced sizes (a smoke test; the figures are not the benchmark's).\n\nbenchmarks:\n");
    for (size_t i = 0; i < n; i++)
        printf("  %-10s %s\n", b[i].name, b[i].summary);
}

static int bench_index(const hdd_bench *b, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(name, b[i].name) == 0) return (int)i;
    return -1;
}

/* Runs benchmark b; its failure reads "hddyn bench NAME: ..." */
static int run_one(const hdd_bench *b, const hdd_bench_opts *o)
{
    hdd_error err;
    hdd_error_clear(&err);
    if (b->run(o, &err) == HDD_OK) return 0;
    char cmd[64];
    snprintf(cmd, sizeof cmd, "bench %s", b->name);
    return hdd_cli_report(cmd, &err);
}

int hdd_cmd_bench(int argc, char **argv)
{
    static const char *const flags[] = {"--quick", NULL};
    size_t nb;
    const hdd_bench *benches = hdd_bench_list(&nb);
    /* benchmark names are positional and may repeat the table's names in any number: take
     * them out of argv (not the value of an option), leave the rest to the shared parser,
     * which reports an unknown positional as the "file" */
    int nwant = 0, nrest = 0;
    int *want = calloc(nb ? nb : 1, sizeof *want);
    char **rest = malloc((size_t)(argc + 1) * sizeof *rest);
    if (!want || !rest) {
        fprintf(stderr, "hddyn bench: out of memory\n");
        free(want);
        free(rest);
        return 1;
    }
    for (int i = 0; i < argc; i++) {
        const int is_value = i > 0 && (strcmp(argv[i - 1], "--out") == 0 || strcmp(argv[i - 1], "--set") == 0);
        const int k = (i > 0 && !is_value && argv[i][0] != '-') ? bench_index(benches, nb, argv[i]) : -1;
        if (k >= 0) {
            if (!want[k]) nwant++;
            want[k] = 1;
        } else {
            rest[nrest++] = argv[i];
        }
    }
    rest[nrest] = NULL;
    hdd_cli_opts co;
    int code = hdd_cli_parse(nrest, rest, NULL, flags, &co);
    if (code == 0 && co.file) {
        fprintf(stderr, "hddyn bench: unknown benchmark '%s' (try: hddyn help bench)\n", co.file);
        code = 2;
    } else if (code == 0 && co.nsets) {
        fprintf(stderr, "hddyn bench: --set is not used by benchmarks\n");
        code = 2;
    }
    const hdd_bench_opts o = {co.out_dir ? co.out_dir : "out/bench", hdd_cli_flag(&co, "--quick")};
    for (size_t i = 0; i < nb && code == 0; i++)
        if (!nwant || want[i]) code = run_one(&benches[i], &o);
    hdd_cli_opts_free(&co);
    free(want);
    free(rest);
    return code;
}
