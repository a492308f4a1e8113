/* bench_sweep.c: sweep throughput. Base scenario (Table 2.1), 10 revolutions a point at the
 * default output step (1e-3 rev), exact method:
 *   1. in memory (hdd_sweep_run, no journal): points per second on 1 thread (per core: CPU
 *      time) and on 2 threads (wall clock), for a sweep of bearing.R (the R = 0 reference is
 *      shared by all points) and of bearing.zeta (a reference run at every point);
 *   2. through the CLI with the journal: hddyn sweep -j 1, -j 2, and mpirun -n 2 (-j 1 each),
 *      wall clock, when the hddyn binary is found (argv[1], $HDDYN, or beside this program).
 * usage: bench_sweep [HDDYN] [--points N]
 * Wall-clock speed-ups are only meaningful on an otherwise idle machine; the CPU-time rate is
 * robust to other load. */
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/sweep.h"

static double now(clockid_t c)
{
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct measure {
    double wall, cpu;
} measure;

static int run_mem(const char *spec, int threads, measure *m, size_t *npoints)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_actuator *a = NULL;
    hdd_sweep_plan *p = NULL;
    hdd_sweep_results r;
    memset(&r, 0, sizeof r);
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_actuator_create(NULL, NULL, 0, &a, &err);
    if (!rc) rc = hdd_sweep_plan_create(keys, nk, &p, &err);
    if (!rc) rc = hdd_sweep_plan_add(p, spec, &err);
    if (!rc) rc = hdd_sweep_plan_finish(p, &err);
    const hdd_sweep_model *model = a ? hdd_sweep_actuator_model(a) : NULL;
    if (!rc) rc = hdd_sweep_results_init(&r, hdd_sweep_plan_npoints(p), model->nmetrics, &err);
    if (!rc) {
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = threads;
        double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
        rc = hdd_sweep_run(p, model, &o, &r, &err);
        m->wall = now(CLOCK_MONOTONIC) - w0;
        m->cpu = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
        *npoints = hdd_sweep_plan_npoints(p);
        for (size_t i = 0; !rc && i < r.npoints; i++)
            if (r.status[i]) rc = r.status[i];
    }
    if (rc) fprintf(stderr, "bench_sweep: %s\n", err.msg);
    hdd_sweep_results_free(&r);
    hdd_sweep_plan_free(p);
    hdd_sweep_actuator_free(a);
    return rc;
}

static double run_cli(const char *cmd)
{
    double t0 = now(CLOCK_MONOTONIC);
    int st = system(cmd);
    double t = now(CLOCK_MONOTONIC) - t0;
    if (st == -1 || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        fprintf(stderr, "bench_sweep: failed: %s\n", cmd);
        return -1;
    }
    return t;
}

int main(int argc, char **argv)
{
    size_t n = 2000;
    const char *hddyn = getenv("HDDYN");
    char beside[4096];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--points") == 0 && i + 1 < argc)
            n = (size_t)strtoul(argv[++i], NULL, 10);
        else
            hddyn = argv[i];
    }
    if (!hddyn) {
        char self[4096];
        snprintf(self, sizeof self, "%s", argv[0]);
        snprintf(beside, sizeof beside, "%s/hddyn", dirname(self));
        if (access(beside, X_OK) == 0) hddyn = beside;
    }
    printf("hddyn sweep benchmark: base scenario (Table 2.1), 10 revolutions a point, dt = 1e-3 rev, exact method\n\n");
    const char *names[2] = {"bearing.R=log:1e-5:1e-1:%zu", "bearing.zeta=lin:0.02:0.3:%zu"};
    const char *what[2] = {"bearing.R (shared R = 0 reference)", "bearing.zeta (a reference run per point)"};
    printf("%-42s %10s %14s %14s %10s\n", "in memory, sweep of", "points", "pts/s/core", "pts/s 2 thr", "speed-up");
    for (int k = 0; k < 2; k++) {
        char spec[128];
        snprintf(spec, sizeof spec, names[k], n);
        measure m1, m2;
        size_t np;
        if (run_mem(spec, 1, &m1, &np) || run_mem(spec, 2, &m2, &np)) return 1;
        printf("%-42s %10zu %14.0f %14.0f %10.2f\n", what[k], np, (double)np / m1.cpu, (double)np / m2.wall,
               m1.wall / m2.wall);
        printf(
            "    1 thread: %.3f s wall, %.3f s CPU; 2 threads: %.3f s wall, %.3f s CPU (CPU-time efficiency %.0f%%:\n"
            "    2 threads spent %.3f x the CPU time of 1 thread; on an idle machine the 2-thread speed-up is\n"
            "    2 x this efficiency, as the dynamic schedule leaves at most one point's imbalance)\n",
            m1.wall, m1.cpu, m2.wall, m2.cpu, 100.0 * m1.cpu / m2.cpu, m2.cpu / m1.cpu);
    }
    if (!hddyn) {
        printf("\n(hddyn binary not found: CLI and MPI figures skipped)\n");
        return 0;
    }
    char dir[] = "/tmp/bench_sweep.XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char cmd[8192];
    double t[3];
    const char *run[3] = {"", "", "mpirun --oversubscribe --allow-run-as-root -n 2 "};
    const int j[3] = {1, 2, 1};
    for (int q = 0; q < 3; q++) {
        snprintf(
            cmd, sizeof cmd,
            "%s%s sweep --param bearing.R=log:1e-5:1e-1:%zu -j %d --plot none --quiet --out %s/r%d >/dev/null 2>&1",
            run[q], hddyn, n, j[q], dir, q);
        t[q] = run_cli(cmd);
    }
    snprintf(cmd, sizeof cmd, "cmp -s %s/r0/results.csv %s/r2/results.csv", dir, dir);
    int same = t[0] > 0 && t[2] > 0 && system(cmd) == 0;
    printf("\nCLI with the journal (wall clock), sweep of bearing.R, %zu points:\n", n);
    printf("  hddyn sweep -j 1              %8.3f s  %8.0f points/s\n", t[0], (double)n / t[0]);
    if (t[1] > 0)
        printf("  hddyn sweep -j 2              %8.3f s  %8.0f points/s  speed-up %.2f\n", t[1], (double)n / t[1],
               t[0] / t[1]);
    if (t[2] > 0)
        printf(
            "  mpirun -n 2 hddyn sweep -j 1  %8.3f s  %8.0f points/s  speed-up %.2f  (results.csv %s the serial one)\n",
            t[2], (double)n / t[2], t[0] / t[2], same ? "identical to" : "DIFFERS from");
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) return 1;
    return 0;
}
