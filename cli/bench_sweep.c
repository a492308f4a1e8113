/* bench_sweep.c: `hddyn bench sweep`, the performance figures of issue 4 in one run.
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
#include "cli.h"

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
static int run_mem(const char *spec, int threads, double *wall, double *cpu)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_actuator *a = NULL;
    hdd_sweep_plan *p = NULL;
    hdd_sweep_results *r = NULL;
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_actuator_create(NULL, NULL, 0, &a, &err);
    if (!rc) rc = hdd_sweep_plan_create(keys, nk, &p, &err);
    if (!rc) rc = hdd_sweep_plan_add(p, spec, &err);
    if (!rc) rc = hdd_sweep_plan_finish(p, &err);
    const hdd_sweep_model *model = a ? hdd_sweep_actuator_model(a) : NULL;
    if (!rc) rc = hdd_sweep_results_create(hdd_sweep_plan_npoints(p), model->nmetrics, &r, &err);
    if (!rc) {
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = threads;
        double w0 = hdd_cli_clock_s(CLOCK_MONOTONIC), c0 = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        rc = hdd_sweep_run(p, model, &o, r, &err);
        *wall = hdd_cli_clock_s(CLOCK_MONOTONIC) - w0;
        *cpu = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
        for (size_t i = 0; !rc && i < r->npoints; i++)
            if (r->status[i]) rc = r->status[i];
    }
    if (rc) fprintf(stderr, "hddyn bench sweep: %s\n", err.msg);
    hdd_sweep_results_free(r);
    hdd_sweep_plan_free(p);
    hdd_sweep_actuator_free(a);
    return rc;
}

/* Wall seconds of a shell command, or -1 if it failed. */
static double run_cmd(const char *cmd)
{
    double t0 = hdd_cli_clock_s(CLOCK_MONOTONIC);
    int st = system(cmd);
    double t = hdd_cli_clock_s(CLOCK_MONOTONIC) - t0;
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "hddyn bench sweep: failed: %s\n", cmd);
        return -1;
    }
    return t;
}

typedef struct mem_fig {
    double per_core, per_core_best, speedup, eff, cpu_ratio;
} mem_fig;

static int bench_mem(const char *spec, int reps, mem_fig *f)
{
    double pc[MAXREP], su[MAXREP], cr[MAXREP];
    size_t n = 0;
    const char *c = strrchr(spec, ':');
    if (c) n = (size_t)strtoul(c + 1, NULL, 10);
    for (int k = 0; k < reps; k++) {
        double w1, c1, w2, c2;
        if (run_mem(spec, 1, &w1, &c1) || run_mem(spec, 2, &w2, &c2)) return 1;
        pc[k] = (double)n / c1;
        su[k] = w1 / w2;
        cr[k] = c2 / c1;
    }
    f->per_core = hdd_cli_median(pc, (size_t)reps);
    f->per_core_best = pc[reps - 1]; /* hdd_cli_median() sorted pc ascending */
    f->speedup = hdd_cli_median(su, (size_t)reps);
    f->eff = f->speedup / 2.0;
    f->cpu_ratio = hdd_cli_median(cr, (size_t)reps);
    return 0;
}

static int have_mpirun(void)
{
    return system("command -v mpirun >/dev/null 2>&1") == 0;
}

int hdd_bench_sweep(const char *out_dir, int quick)
{
    const size_t n = quick ? 40 : 3000;
    const int reps = quick ? 1 : 3;
    char dir[4096], self[4096];
    snprintf(dir, sizeof dir, "%s/sweep", out_dir);
    hdd_error derr = {0};
    if (hdd_io_mkdir_p(dir, NULL, &derr)) {
        fprintf(stderr, "hddyn bench sweep: %s: %s\n", derr.file, derr.msg);
        return 1;
    }
    if (hdd_cli_self_exe(self, sizeof self)) {
        fprintf(stderr, "hddyn bench sweep: cannot find this executable\n");
        return 1;
    }
    /* not measured: NAN (n/a in the text, null in the JSON) */
    double load0[3] = {NAN, NAN, NAN}, load1[3] = {NAN, NAN, NAN};
    if (getloadavg(load0, 3) < 1) load0[0] = NAN;
    char fb[6][32];
    printf("hddyn bench sweep: base scenario (Table 2.1), 10 revolutions a point, dt = 1e-3 rev, exact method,\n"
           "%zu points, median of %d run(s); load average %s (1 min) at the start\n\n",
           n, reps, hdd_cli_figure(fb[0], sizeof fb[0], "%.2f", load0[0], 0));
    char spec[2][128];
    snprintf(spec[0], sizeof spec[0], "bearing.R=log:1e-5:1e-1:%zu", n);
    snprintf(spec[1], sizeof spec[1], "bearing.zeta=lin:0.02:0.3:%zu", n);
    const char *what[2] = {"bearing.R (R = 0 reference shared)", "bearing.zeta (a reference per point)"};
    mem_fig mf[2];
    printf("%-38s %11s %9s %14s %11s %14s\n", "in memory, sweep of", "pts/s/core", "(best)", "2-thr speed-up",
           "efficiency", "CPU 2 thr / 1");
    for (int k = 0; k < 2; k++) {
        if (bench_mem(spec[k], reps, &mf[k])) return 1;
        printf("%-38s %11.0f %9.0f %14.2f %10.0f%% %14.3f\n", what[k], mf[k].per_core, mf[k].per_core_best,
               mf[k].speedup, 100.0 * mf[k].eff, mf[k].cpu_ratio);
    }
    /* the CLI, with the journal; MPI when mpirun is installed */
    const int mpi = have_mpirun();
    const char *mpirun = "mpirun --oversubscribe --allow-run-as-root";
    const char *lbl[4] = {"hddyn sweep -j 1", "hddyn sweep -j 2", "mpirun -n 1 hddyn sweep -j 1",
                          "mpirun -n 2 hddyn sweep -j 1"};
    double t[4] = {NAN, NAN, NAN, NAN};
    int same = -1;
    for (int q = 0; q < (mpi ? 4 : 2); q++) {
        double v[MAXREP];
        for (int k = 0; k < reps; k++) {
            char cmd[20480];
            snprintf(cmd, sizeof cmd, "rm -rf '%s/cli%d' && %s%s '%s' sweep --param %s -j %d --plot none --quiet "
                     "--out '%s/cli%d' >/dev/null 2>&1",
                     dir, q, q >= 2 ? mpirun : "", q == 2 ? " -n 1" : q == 3 ? " -n 2" : "", self, spec[1],
                     q == 1 ? 2 : 1, dir, q);
            if (!((v[k] = run_cmd(cmd)) >= 0)) return 1;
        }
        t[q] = hdd_cli_median(v, (size_t)reps);
    }
    /* the launcher's own cost: a one-point sweep under mpirun -n 1 and -n 2 */
    double t0[2] = {NAN, NAN};
    for (int q = 0; mpi && q < 2; q++) {
        double v[MAXREP];
        for (int k = 0; k < reps; k++) {
            char cmd[20480];
            snprintf(cmd, sizeof cmd, "rm -rf '%s/mpi0' && %s -n %d '%s' sweep --param bearing.zeta=0.1 -j 1 --plot none "
                     "--quiet --out '%s/mpi0' >/dev/null 2>&1",
                     dir, mpirun, q + 1, self, dir);
            if (!((v[k] = run_cmd(cmd)) >= 0)) return 1;
        }
        t0[q] = hdd_cli_median(v, (size_t)reps);
    }
    /* the speed-up without the launcher's start-up: measured only when both runs outlast it
     * (in a --quick run the start-up can be most of the time: then n/a, not a number) */
    const double net = mpi && t[3] > t0[1] && t[2] > t0[0] ? (t[2] - t0[0]) / (t[3] - t0[1]) : NAN;
    if (mpi) {
        char cmd[9000];
        snprintf(cmd, sizeof cmd, "cmp -s '%s/cli0/results.csv' '%s/cli3/results.csv'", dir, dir);
        same = system(cmd) == 0;
    }
    printf("\nCLI with the journal (wall clock), sweep of bearing.zeta, %zu points:\n", n);
    for (int q = 0; q < 4; q++) {
        if (!isfinite(t[q])) {
            printf("  %-30s (mpirun not found: skipped)\n", lbl[q]);
            continue;
        }
        printf("  %-30s %8.3f s %8.0f points/s", lbl[q], t[q], (double)n / t[q]);
        if (q == 1) printf("  speed-up %.2f", t[0] / t[1]);
        if (q == 3)
            printf("  speed-up %.2f (vs -j 1), %.2f (vs mpirun -n 1)\n  %30s results.csv %s; launcher start-up "
                   "(a 1-point sweep) %.3f s at -n 1, %.3f s at -n 2;\n  %30s speed-up without it %s",
                   t[0] / t[3], t[2] / t[3], "", same ? "identical to -j 1's" : "DIFFERS from -j 1's", t0[0], t0[1], "",
                   hdd_cli_figure(fb[1], sizeof fb[1], "%.2f", net, 0));
        printf("\n");
    }
    if (getloadavg(load1, 3) < 1) load1[0] = NAN;
    printf("\nload average %s (1 min) at the end; wall-clock speed-ups are only meaningful when it is\n"
           "well below the 2 cores used\n", hdd_cli_figure(fb[2], sizeof fb[2], "%.2f", load1[0], 0));
    char jp[4200];
    snprintf(jp, sizeof jp, "%s/bench_sweep.json", dir);
    FILE *js = fopen(jp, "w");
    if (!js) {
        fprintf(stderr, "hddyn bench sweep: cannot write %s\n", jp);
        return 1;
    }
    fprintf(js, "{\n  \"quick\": %s,\n  \"points\": %zu,\n  \"repetitions\": %d,\n", quick ? "true" : "false", n, reps);
    fprintf(js, "  \"load_average_start\": %s,\n  \"load_average_end\": %s,\n",
            hdd_cli_figure(fb[3], sizeof fb[3], "%.2f", load0[0], 1), hdd_cli_figure(fb[4], sizeof fb[4], "%.2f", load1[0], 1));
    const char *key[2] = {"R_sweep", "zeta_sweep"};
    for (int k = 0; k < 2; k++)
        fprintf(js,
                "  \"%s\": {\"points_per_s_per_core\": %.1f, \"points_per_s_per_core_best\": %.1f, "
                "\"speedup_2_threads\": %.3f, \"efficiency_2_threads\": %.3f, \"cpu_ratio_2_threads\": %.3f},\n",
                key[k], mf[k].per_core, mf[k].per_core_best, mf[k].speedup, mf[k].eff, mf[k].cpu_ratio);
    fprintf(js, "  \"cli_zeta_sweep_s\": {\"j1\": %.4f, \"j2\": %.4f", t[0], t[1]);
    if (mpi)
        fprintf(js, ", \"mpirun_n1\": %.4f, \"mpirun_n2\": %.4f, \"mpi_speedup_vs_j1\": %.3f, "
                "\"mpi_speedup_vs_n1\": %.3f, \"mpirun_startup_n1\": %.4f, \"mpirun_startup_n2\": %.4f, "
                "\"mpi_speedup_without_startup\": %s, \"mpi_results_identical\": %s",
                t[2], t[3], t[0] / t[3], t[2] / t[3], t0[0], t0[1], hdd_cli_figure(fb[5], sizeof fb[5], "%.3f", net, 1),
                same ? "true" : "false");
    fprintf(js, "},\n  \"mpi\": %s\n}\n", mpi ? "true" : "false");
    if (fclose(js) != 0) return 1;
    printf("\nwrote %s\n", jp);
    return same == 0 ? 1 : 0;
}
