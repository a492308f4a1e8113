/* sweep.c: `hddyn bench sweep`, the performance figures of issue 4 in one run.
 *
 * Base scenario (Table 2.1), 10 revolutions a point at dt = 1e-3 rev, exact method, N = 3000
 * points (--quick: 40), each measurement repeated 3 times (--quick: once) and the median
 * reported (and, for the rate per core, the best run: other load only ever slows a run):
 *  - in memory (hdd_sweep_run, no journal), for a sweep of bearing.R (the R = 0 reference is
 *    shared by all points) and of bearing.zeta (a reference run at every point): points per
 *    second per core (points / CPU seconds on 1 thread), and the 2-thread wall-clock speed-up
 *    and parallel efficiency (speed-up / 2); the 1- and 2-thread runs alternate so that a
 *    change of load hits both;
 *  - through the CLI with the journal (this executable as a child), zeta sweep: `hddyn sweep
 *    -j 1`, `-j 2`, `mpirun -n 1` and `mpirun -n 2` (wall clock), the 2-rank speed-up against
 *    -j 1 and against mpirun -n 1 (both include the launcher's start-up), the start-up itself
 *    (a one-point sweep under mpirun -n 1 and -n 2) and the speed-up without it, and whether
 *    the MPI results.csv is byte-identical to the serial one.
 * The load average before and after is reported: wall-clock figures need an idle machine.
 * Results in OUT/sweep/bench_sweep.json. */
#define _DEFAULT_SOURCE
#include "harness.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/sweep.h"

#define MAXREP 9

/* One in-memory sweep: wall and CPU seconds. */
static int run_mem(const char *spec, int threads, double *wall, double *cpu, hdd_error *err)
{
    hdd_sweep_actuator *a = NULL;
    hdd_sweep_plan *p = NULL;
    hdd_sweep_results *r = NULL;
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_actuator_create(NULL, NULL, 0, &a, err);
    if (!rc) rc = hdd_sweep_plan_create(keys, nk, &p, err);
    if (!rc) rc = hdd_sweep_plan_add(p, spec, err);
    if (!rc) rc = hdd_sweep_plan_finish(p, err);
    const hdd_sweep_model *model = a ? hdd_sweep_actuator_model(a) : NULL;
    if (!rc) rc = hdd_sweep_results_create(hdd_sweep_plan_npoints(p), model->nmetrics, &r, err);
    if (!rc) {
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = threads;
        double w0 = hdd_bench_clock_s(CLOCK_MONOTONIC), c0 = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        rc = hdd_sweep_run(p, model, &o, r, err);
        *wall = hdd_bench_clock_s(CLOCK_MONOTONIC) - w0;
        *cpu = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        for (size_t i = 0; !rc && i < r->npoints; i++)
            if (r->status[i]) rc = hdd_error_set(err, r->status[i], NULL, 0, "%s: point %zu failed", spec, i);
    }
    hdd_sweep_results_free(r);
    hdd_sweep_plan_free(p);
    hdd_sweep_actuator_free(a);
    return rc;
}

/* The median wall seconds of `reps` runs of a shell command. */
static int median_wall(const char *cmd, int reps, double *median, hdd_error *err)
{
    double v[MAXREP];
    for (int k = 0; k < reps; k++) {
        double t0 = hdd_bench_clock_s(CLOCK_MONOTONIC);
        int st = system(cmd);
        v[k] = hdd_bench_clock_s(CLOCK_MONOTONIC) - t0;
        if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
            return hdd_error_set(err, HDD_EIO, NULL, 0, "failed: %s", cmd);
    }
    *median = hdd_bench_median(v, (size_t)reps);
    return HDD_OK;
}

typedef struct mem_fig {
    double per_core, per_core_best, speedup, eff, cpu_ratio;
} mem_fig;

static int bench_mem(const char *spec, int reps, mem_fig *f, hdd_error *err)
{
    double pc[MAXREP], su[MAXREP], cr[MAXREP];
    size_t n = 0;
    const char *c = strrchr(spec, ':');
    if (c) n = (size_t)strtoul(c + 1, NULL, 10);
    for (int k = 0; k < reps; k++) {
        double w1, c1, w2, c2;
        int rc = run_mem(spec, 1, &w1, &c1, err);
        if (rc || (rc = run_mem(spec, 2, &w2, &c2, err))) return rc;
        pc[k] = (double)n / c1;
        su[k] = w1 / w2;
        cr[k] = c2 / c1;
    }
    f->per_core = hdd_bench_median(pc, (size_t)reps);
    f->per_core_best = pc[reps - 1]; /* hdd_bench_median() sorted pc ascending */
    f->speedup = hdd_bench_median(su, (size_t)reps);
    f->eff = f->speedup / 2.0;
    f->cpu_ratio = hdd_bench_median(cr, (size_t)reps);
    return HDD_OK;
}

/* The state of one `bench sweep` run, shared by its steps below. */
typedef struct sweep_bench {
    int quick, reps, mpi;
    size_t n;
    hdd_error *err;
    const char *dir;
    char self[4096];
    char spec[2][128]; /* the R and the zeta sweep */
    double load0, load1;
    mem_fig mf[2];
    double t[4];  /* the CLI: -j 1, -j 2, mpirun -n 1, mpirun -n 2 (NAN: not run) */
    double t0[2]; /* the launcher's start-up at -n 1 and -n 2 */
    double net;   /* the 2-rank speed-up without it */
    int same;     /* the MPI results.csv is the serial one (-1: not compared) */
} sweep_bench;

static const char *const MPIRUN = "mpirun --oversubscribe --allow-run-as-root";

/* in memory: points/s per core, the 2-thread speed-up and efficiency */
static int sw_memory(sweep_bench *b)
{
    const char *what[2] = {"bearing.R (R = 0 reference shared)", "bearing.zeta (a reference per point)"};
    printf("%-38s %11s %9s %14s %11s %14s\n", "in memory, sweep of", "pts/s/core", "(best)", "2-thr speed-up",
           "efficiency", "CPU 2 thr / 1");
    for (int k = 0; k < 2; k++) {
        mem_fig *m = &b->mf[k];
        int rc = bench_mem(b->spec[k], b->reps, m, b->err);
        if (rc) return rc;
        printf("%-38s %11.0f %9.0f %14.2f %10.0f%% %14.3f\n", what[k], m->per_core, m->per_core_best, m->speedup,
               100.0 * m->eff, m->cpu_ratio);
    }
    return HDD_OK;
}

/* the CLI with the journal (this executable as a child); MPI when mpirun is installed; and the
 * launcher's own cost, a one-point sweep under mpirun -n 1 and -n 2 */
static int sw_cli(sweep_bench *b)
{
    char cmd[20480];
    int rc;
    for (int q = 0; q < (b->mpi ? 4 : 2); q++) {
        snprintf(cmd, sizeof cmd,
                 "rm -rf '%s/cli%d' && %s%s '%s' sweep --param %s -j %d --plot none --quiet "
                 "--out '%s/cli%d' >/dev/null 2>&1",
                 b->dir, q, q >= 2 ? MPIRUN : "",
                 q == 2   ? " -n 1"
                 : q == 3 ? " -n 2"
                          : "",
                 b->self, b->spec[1], q == 1 ? 2 : 1, b->dir, q);
        if ((rc = median_wall(cmd, b->reps, &b->t[q], b->err))) return rc;
    }
    for (int q = 0; b->mpi && q < 2; q++) {
        snprintf(cmd, sizeof cmd,
                 "rm -rf '%s/mpi0' && %s -n %d '%s' sweep --param bearing.zeta=0.1 -j 1 --plot none "
                 "--quiet --out '%s/mpi0' >/dev/null 2>&1",
                 b->dir, MPIRUN, q + 1, b->self, b->dir);
        if ((rc = median_wall(cmd, b->reps, &b->t0[q], b->err))) return rc;
    }
    /* the speed-up without the launcher's start-up: measured only when both runs outlast it
     * (in a --quick run the start-up can be most of the time: then n/a, not a number) */
    const double *t = b->t, *t0 = b->t0;
    b->net = b->mpi && t[3] > t0[1] && t[2] > t0[0] ? (t[2] - t0[0]) / (t[3] - t0[1]) : NAN;
    if (b->mpi) {
        snprintf(cmd, sizeof cmd, "cmp -s '%s/cli0/results.csv' '%s/cli3/results.csv'", b->dir, b->dir);
        b->same = system(cmd) == 0;
    }
    return HDD_OK;
}

static void sw_print_cli(const sweep_bench *b)
{
    const char *lbl[4] = {"hddyn sweep -j 1", "hddyn sweep -j 2", "mpirun -n 1 hddyn sweep -j 1",
                          "mpirun -n 2 hddyn sweep -j 1"};
    const double *t = b->t;
    char fb[32];
    printf("\nCLI with the journal (wall clock), sweep of bearing.zeta, %zu points:\n", b->n);
    for (int q = 0; q < 4; q++) {
        if (!isfinite(t[q])) {
            printf("  %-30s (mpirun not found: skipped)\n", lbl[q]);
            continue;
        }
        printf("  %-30s %8.3f s %8.0f points/s", lbl[q], t[q], (double)b->n / t[q]);
        if (q == 1) printf("  speed-up %.2f", t[0] / t[1]);
        if (q == 3)
            printf("  speed-up %.2f (vs -j 1), %.2f (vs mpirun -n 1)\n  %30s results.csv %s; launcher start-up "
                   "(a 1-point sweep) %.3f s at -n 1, %.3f s at -n 2;\n  %30s speed-up without it %s",
                   t[0] / t[3], t[2] / t[3], "", b->same ? "identical to -j 1's" : "DIFFERS from -j 1's", b->t0[0],
                   b->t0[1], "", hdd_bench_figure(fb, sizeof fb, "%.2f", b->net, 0));
        printf("\n");
    }
}

/* bench_sweep.json: a figure that was not measured is null */
static int sw_json(const sweep_bench *b, hdd_outset *os)
{
    FILE *js;
    int rc = hdd_outset_fopen(os, "bench_sweep.json", &js, b->err);
    if (rc) return rc;
    const double *t = b->t;
    char fb[3][32];
    fprintf(js, "{\n  \"quick\": %s,\n  \"points\": %zu,\n  \"repetitions\": %d,\n", b->quick ? "true" : "false", b->n,
            b->reps);
    fprintf(js, "  \"load_average_start\": %s,\n  \"load_average_end\": %s,\n",
            hdd_bench_figure(fb[0], sizeof fb[0], "%.2f", b->load0, 1),
            hdd_bench_figure(fb[1], sizeof fb[1], "%.2f", b->load1, 1));
    const char *key[2] = {"R_sweep", "zeta_sweep"};
    for (int k = 0; k < 2; k++)
        fprintf(js,
                "  \"%s\": {\"points_per_s_per_core\": %.1f, \"points_per_s_per_core_best\": %.1f, "
                "\"speedup_2_threads\": %.3f, \"efficiency_2_threads\": %.3f, \"cpu_ratio_2_threads\": %.3f},\n",
                key[k], b->mf[k].per_core, b->mf[k].per_core_best, b->mf[k].speedup, b->mf[k].eff, b->mf[k].cpu_ratio);
    fprintf(js, "  \"cli_zeta_sweep_s\": {\"j1\": %.4f, \"j2\": %.4f", t[0], t[1]);
    if (b->mpi)
        fprintf(js,
                ", \"mpirun_n1\": %.4f, \"mpirun_n2\": %.4f, \"mpi_speedup_vs_j1\": %.3f, "
                "\"mpi_speedup_vs_n1\": %.3f, \"mpirun_startup_n1\": %.4f, \"mpirun_startup_n2\": %.4f, "
                "\"mpi_speedup_without_startup\": %s, \"mpi_results_identical\": %s",
                t[2], t[3], t[0] / t[3], t[2] / t[3], b->t0[0], b->t0[1],
                hdd_bench_figure(fb[2], sizeof fb[2], "%.3f", b->net, 1), b->same ? "true" : "false");
    fprintf(js, "},\n  \"mpi\": %s\n}\n", b->mpi ? "true" : "false");
    return HDD_OK;
}

int hdd_bench_sweep(const hdd_bench_opts *o, hdd_error *err)
{
    sweep_bench b = {.quick = o->quick,
                     .reps = o->quick ? 1 : 3,
                     .n = o->quick ? 40 : 3000,
                     .err = err,
                     .mpi = system("command -v mpirun >/dev/null 2>&1") == 0,
                     .t = {NAN, NAN, NAN, NAN},
                     .t0 = {NAN, NAN},
                     .net = NAN,
                     .same = -1};
    char dir[4096], fb[2][32];
    hdd_outset *os = NULL;
    /* the directory first: the CLI runs write their results under it */
    int rc = hdd_bench_outset(o, "sweep", dir, sizeof dir, &os, err);
    if (!rc) rc = hdd_io_mkdir_p(dir, NULL, err);
    if (!rc && hdd_bench_self_exe(b.self, sizeof b.self))
        rc = hdd_error_set(err, HDD_EIO, NULL, 0, "cannot find this executable");
    if (rc) {
        hdd_outset_free(os);
        return rc;
    }
    b.dir = dir;
    snprintf(b.spec[0], sizeof b.spec[0], "bearing.R=log:1e-5:1e-1:%zu", b.n);
    snprintf(b.spec[1], sizeof b.spec[1], "bearing.zeta=lin:0.02:0.3:%zu", b.n);
    b.load0 = hdd_bench_loadavg();
    printf("hddyn bench sweep: base scenario (Table 2.1), 10 revolutions a point, dt = 1e-3 rev, exact method,\n"
           "%zu points, median of %d run(s); load average %s (1 min) at the start\n\n",
           b.n, b.reps, hdd_bench_figure(fb[0], sizeof fb[0], "%.2f", b.load0, 0));
    rc = sw_memory(&b);
    if (!rc) rc = sw_cli(&b);
    if (!rc) {
        sw_print_cli(&b);
        b.load1 = hdd_bench_loadavg();
        printf("\nload average %s (1 min) at the end; wall-clock speed-ups are only meaningful when it is\n"
               "well below the 2 cores used\n",
               hdd_bench_figure(fb[1], sizeof fb[1], "%.2f", b.load1, 0));
        rc = sw_json(&b, os);
    }
    if (!rc) rc = hdd_bench_commit(os, "bench_sweep.json", err);
    hdd_outset_free(os);
    if (!rc && b.same == 0)
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "the 2-rank MPI sweep's results.csv differs from -j 1's");
    return rc;
}
