/* harness.h: what the benchmarks of bench/harness/ share (common.c) and the benchmarks
 * themselves, one file each, listed once in list.c. Internal to the harness. */
#ifndef HDDYN_BENCH_HARNESS_H
#define HDDYN_BENCH_HARNESS_H

#include <stdio.h>
#include <time.h>

#include "hddyn/io.h"
#include "hddyn_bench.h"

/* ---- the benchmarks (each returns HDD_OK or a status with err set) ---- */
int hdd_bench_actuator(const hdd_bench_opts *o, hdd_error *err); /* actuator.c: OUT/actuator */
int hdd_bench_sweep(const hdd_bench_opts *o, hdd_error *err);    /* sweep.c: OUT/sweep */
int hdd_bench_servo(const hdd_bench_opts *o, hdd_error *err);    /* servo.c: OUT/servo */
int hdd_bench_rotor(const hdd_bench_opts *o, hdd_error *err);    /* rotor.c: OUT/rotor */
int hdd_bench_modal(const hdd_bench_opts *o, hdd_error *err);    /* modal.c: OUT/modal */
int hdd_bench_pivot(const hdd_bench_opts *o, hdd_error *err);    /* pivot.c: OUT/pivot */

/* The pivot plant's measurement alone (pivot.c, also for `bench servo`): per clearance one row
 * (rows holds 16), and the fit cpu = a samples + b transitions (seconds) over the runs with
 * clearance (NAN, NAN when the fit is timing noise). */
typedef struct hdd_bench_pivot_row {
    double r_m, samples, transitions, cpu_s, ns_per_sample;
} hdd_bench_pivot_row;
int hdd_bench_pivot_measure(int quick, hdd_bench_pivot_row *rows, size_t *nrows, double *a_s, double *b_s,
                            hdd_error *err);

/* ---- shared helpers (common.c) ---- */

/* A figure as text: printf(fmt, v) into buf, or, when v is not finite (the figure was not
 * measured: NAN is the benchmarks' one marker for that), "n/a" (json = 0) or "null" (json = 1).
 * Returns buf. A benchmark never prints a sentinel number as a measurement. */
const char *hdd_bench_figure(char *buf, size_t len, const char *fmt, double v, int json);

/* The median of v[0..n) (NAN when n is 0), sorting v ascending in place, so that v[0] is then
 * the best and v[n - 1] the worst of the repetitions. */
double hdd_bench_median(double *v, size_t n);

/* The reading of clock c in seconds: CLOCK_MONOTONIC (wall time), CLOCK_PROCESS_CPUTIME_ID (CPU
 * time of every thread of the process) or CLOCK_THREAD_CPUTIME_ID (of the calling thread). */
double hdd_bench_clock_s(clockid_t c);

/* The 1-minute load average, or NAN when it cannot be read (n/a, null). */
double hdd_bench_loadavg(void);

/* A private temporary directory for intermediates, $TMPDIR (or /tmp)/hddyn-bench-XXXXXX, into
 * buf: 0, or HDD_EIO in err. */
int hdd_bench_tmpdir(char *buf, size_t len, hdd_error *err);

/* The absolute path of the running executable (Linux /proc/self/exe) into buf; 0, or -1 when
 * it cannot be read or does not fit. The benchmarks start it (or find files beside it). */
int hdd_bench_self_exe(char *buf, size_t len);
/* A readable file of the source tree beside the running binary (its directory/../rel) into
 * buf: 0, or -1 when it is not there (an installed hddyn) or does not fit. */
int hdd_bench_beside_exe(const char *rel, char *buf, size_t len);

/* Whether Debian's /usr/bin/python3 imports numpy and scipy, which the Python peers
 * (bench/<name>_peer.py) need; without them a peer is skipped. */
int hdd_bench_have_scipy(void);
/* Runs a Python peer, `ENV /usr/bin/python3 SCRIPT ARG...` (env: variable settings such as
 * "OMP_NUM_THREADS=1", or ""), and reads its CPU seconds, the "cpu_s" of the result JSON it
 * writes (the path result_json): 0, or -1 when it fails or the figure cannot be read. */
int hdd_bench_python(const char *env, const char *script, const char *const *args, size_t nargs,
                     const char *result_json, double *cpu);
/* n doubles to/from a raw binary file (the peers' arrays): 0, or -1. */
int hdd_bench_write_raw(const char *path, const double *v, size_t n);
int hdd_bench_read_raw(const char *path, double *v, size_t n);

/* The benchmark's output set OUT/name (its path into dir): checked now, created with its first
 * file, committed at the end (hdd_bench_commit). A benchmark whose children write into it first
 * makes it with hdd_io_mkdir_p. */
int hdd_bench_outset(const hdd_bench_opts *o, const char *name, char *dir, size_t len, hdd_outset **os, hdd_error *err);
/* Commits os and prints "  results in DIR/" (and " (files)" when files is not NULL). */
int hdd_bench_commit(hdd_outset *os, const char *files, hdd_error *err);

#endif
