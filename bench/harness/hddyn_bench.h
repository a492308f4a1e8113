/* hddyn_bench.h: the benchmark harness behind `hddyn bench` (bench/harness/, built as the
 * internal static library hddyn_bench that the hddyn program links; neither installed nor part
 * of libhddyn's API). Each benchmark runs its analyses, prints its table on stdout and writes
 * its files into OUT/<name>; the program only chooses which ones run and maps the status. */
#ifndef HDDYN_BENCH_H
#define HDDYN_BENCH_H

#include <stddef.h>

#include "hddyn/core.h"

typedef struct hdd_bench_opts {
    const char *out_dir; /* results in out_dir/<benchmark name> */
    int quick;           /* reduced sizes: a smoke test, not the benchmark's figures */
} hdd_bench_opts;

typedef struct hdd_bench {
    const char *name;    /* `hddyn bench NAME` */
    const char *summary; /* one line for `hddyn help bench` */
    /* Runs the benchmark: HDD_OK, or a status with the reason in err (its results may have
     * been written when a check of the run failed, e.g. ccx failed or the MPI results differ). */
    int (*run)(const hdd_bench_opts *o, hdd_error *err);
} hdd_bench;

/* The benchmarks, in the order `hddyn bench` runs them; *n is their number. */
const hdd_bench *hdd_bench_list(size_t *n);

#endif
