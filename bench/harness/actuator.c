/* actuator.c: `hddyn bench actuator` (issue 3): for the base case (Table 2.1) at R = 1e-2,
 * measured in one run:
 *  - `exact` output steps per second in memory (one thread, CPU time, best of 3);
 *  - a work-precision diagram (max |dY_p|, |dE_h| at common output times over 10 revolutions
 *    against CPU seconds per simulated revolution) of exact, thesis, rkgill, cvode and a scipy
 *    solve_ivp DOP853 peer (bench/actuator_peer.py, Debian's /usr/bin/python3), with the
 *    reference = exact at dt = 1e-4;
 *  - the time to write one million history rows.
 * Results in OUT/actuator: work_precision.png, work_precision.csv, bench_actuator.json. */
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/actuator.h"
#include "hddyn/plot.h"

/* CPU time of the calling thread: every actuator run measured here is single-threaded and
 * runs in it. The process's CPU time would also count other threads' start-up, such as
 * OpenBLAS's pthread pool spinning for ~0.1 s after it is created at load time, which lowered
 * the first (0.05 s) throughput figure by up to a third. */
static const clockid_t ACT_CPU_CLOCK = CLOCK_THREAD_CPUTIME_ID;

typedef struct act_run {
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    double cpu; /* seconds, best of nrep */
} act_run;

static int act_make(act_run *x, hdd_actuator_method m, double dt, double revs, double rtol, int keep, int reps,
                    hdd_error *err)
{
    hdd_actuator_params p;
    hdd_actuator_options op;
    hdd_actuator_params_default(&p);
    hdd_actuator_options_default(&op);
    op.method = m;
    op.dt = dt;
    op.revolutions = revs;
    op.steady_revs = fmin(op.steady_revs, revs);
    op.rtol = rtol;
    op.atol = rtol * 1e-2;
    op.keep_history = keep;
    op.reference = 0;
    op.max_events = 1u << 20;
    memset(x, 0, sizeof *x);
    int rc = hdd_actuator_plan_create(&p, &op, &x->pl, err);
    if (!rc) rc = hdd_actuator_work_create(x->pl, &x->w, err);
    x->cpu = HUGE_VAL;
    for (int k = 0; k < reps && !rc; k++) {
        double t0 = hdd_bench_clock_s(ACT_CPU_CLOCK);
        rc = hdd_actuator_execute(x->pl, x->w, NULL, NULL, err);
        double t = hdd_bench_clock_s(ACT_CPU_CLOCK) - t0;
        if (t < x->cpu) x->cpu = t;
    }
    return rc;
}

static void act_free(act_run *x)
{
    hdd_actuator_work_free(x->w);
    hdd_actuator_plan_free(x->pl);
}

/* max |dYp|, |dEh| at the times tau = k * cmp_dt common to both histories */
static double hist_err(const hdd_actuator_result *ref, double ref_dt, const double *tau, const double *yp,
                       const double *eh, size_t n, double dt, double cmp_dt)
{
    size_t sa = (size_t)llround(cmp_dt / ref_dt), sb = (size_t)llround(cmp_dt / dt);
    double m = 0;
    for (size_t k = 0; k * sb < n && k * sa < ref->nhistory; k++) {
        const double *r = ref->history + 8 * k * sa;
        if (fabs(r[0] - tau[k * sb]) > 1e-9) return NAN;
        m = fmax(m, fmax(fabs(r[1] - yp[k * sb]), fabs(r[2] - eh[k * sb])));
    }
    return m;
}

static double result_err(const hdd_actuator_result *ref, double ref_dt, const hdd_actuator_result *r, double dt,
                         double cmp_dt)
{
    /* strided views of the history columns */
    size_t n = r->nhistory;
    double *t = malloc(n * sizeof *t), *y = malloc(n * sizeof *y), *e = malloc(n * sizeof *e);
    if (!t || !y || !e) {
        free(t), free(y), free(e);
        return NAN;
    }
    for (size_t i = 0; i < n; i++) {
        t[i] = r->history[8 * i];
        y[i] = r->history[8 * i + 1];
        e[i] = r->history[8 * i + 2];
    }
    double m = hist_err(ref, ref_dt, t, y, e, n, dt, cmp_dt);
    free(t), free(y), free(e);
    return m;
}

typedef struct wp_point {
    const char *method;
    double param;   /* dt or rtol */
    double cpu_rev; /* CPU seconds per simulated revolution */
    double err;
} wp_point;

enum { WP_MAX = 64 };

/* cvode's and the scipy peer's tolerances in the diagram */
static const double act_rtols[] = {1e-6, 1e-8, 1e-10, 1e-12, 1e-13};

static const char *peer_script(char *buf, size_t len)
{
    const char *env = getenv("HDDYN_PEER");
    if (env && access(env, R_OK) == 0) return env;
    return hdd_bench_beside_exe("bench/actuator_peer.py", buf, len) == 0 ? buf : NULL;
}

/* Runs the scipy peer at rtol; returns its CPU seconds and fills err against ref. */
static int run_peer(const char *script, const char *summary, const char *csv, double rtol,
                    const hdd_actuator_result *ref, double ref_dt, double dt, double cmp_dt, double *cpu, double *err)
{
    char cmd[16384];
    if ((size_t)snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s' --rtol %g --atol %g", script, summary, csv,
                         rtol, rtol * 1e-2) >= sizeof cmd)
        return -1;
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    double c = NAN;
    long nev = 0;
    int got = fscanf(p, "%lf %ld", &c, &nev);
    int st = pclose(p);
    if (got != 2 || st != 0) return -1;
    FILE *f = fopen(csv, "r");
    if (!f) return -1;
    size_t cap = ref->nhistory * 2 + 16, n = 0;
    double *t = malloc(cap * sizeof *t), *y = malloc(cap * sizeof *y), *e = malloc(cap * sizeof *e);
    char line[512];
    if (!t || !y || !e || !fgets(line, sizeof line, f)) {
        free(t), free(y), free(e);
        fclose(f);
        return -1;
    }
    while (n < cap && fscanf(f, "%lf,%lf,%lf", &t[n], &y[n], &e[n]) == 3)
        n++;
    fclose(f);
    *err = hist_err(ref, ref_dt, t, y, e, n, dt, cmp_dt);
    *cpu = c;
    free(t), free(y), free(e);
    return 0;
}

/* The state of one `bench actuator` run, shared by its steps below. */
typedef struct act_bench {
    int quick;
    hdd_outset *os;
    hdd_error *err;
    act_run big[3], ref;     /* the throughput runs (kept: the first one's history is written) and the reference */
    double sps[3];           /* output steps per second of the throughput runs */
    double t_write, w_write; /* CPU and wall seconds to write the history rows */
    double revs, cmp_dt;     /* work-precision: revolutions, spacing of the compared outputs */
    wp_point pts[WP_MAX];
    size_t np;
    double speed_cvode, speed_scipy;
    char tmpdir[4096], tmp_hist[4200], tmp_sum[4200], tmp_csv[4200];
} act_bench;

/* 1. exact throughput in memory: with and without the history, and without transitions */
static int ab_throughput(act_bench *b)
{
    const double revs_big = b->quick ? 20 : 1000;
    const struct {
        double R;
        int keep;
        const char *what;
    } tp[3] = {{1e-2, 1, "R = 1e-2, history in memory"},
               {1e-2, 0, "R = 1e-2, no history"},
               {0.0, 1, "R = 0 (no transitions), history in memory"}};
    for (int k = 0; k < 3; k++) {
        hdd_actuator_params p;
        hdd_actuator_options op;
        hdd_actuator_params_default(&p);
        hdd_actuator_options_default(&op);
        p.nd.R = tp[k].R;
        hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_NONDIM, NULL);
        op.revolutions = revs_big;
        op.keep_history = tp[k].keep;
        op.reference = 0;
        op.max_events = 1024;
        act_run *x = &b->big[k];
        if (hdd_actuator_plan_create(&p, &op, &x->pl, b->err) || hdd_actuator_work_create(x->pl, &x->w, b->err))
            return -1;
        double best = HUGE_VAL;
        for (int r = 0; r < 3; r++) {
            double t0 = hdd_bench_clock_s(ACT_CPU_CLOCK);
            if (hdd_actuator_execute(x->pl, x->w, NULL, NULL, b->err)) return -1;
            best = fmin(best, hdd_bench_clock_s(ACT_CPU_CLOCK) - t0);
        }
        b->sps[k] = (double)hdd_actuator_plan_steps(x->pl) / best;
        printf("  exact, %-42s %8.2f M output steps/s (%zu steps, %zu transitions, %.3f s CPU)\n", tp[k].what,
               b->sps[k] * 1e-6, hdd_actuator_plan_steps(x->pl), hdd_actuator_work_result(x->w)->summary.events, best);
    }
    return 0;
}

/* 3. one million history rows (from the first throughput run), into a file that is not a result */
static int ab_write_rows(act_bench *b)
{
    const hdd_actuator_result *rbig = hdd_actuator_work_result(b->big[0].w);
    const char *tmp = b->tmp_hist;
    FILE *f = fopen(tmp, "w");
    if (!f) {
        hdd_error_set(b->err, HDD_EIO, tmp, 0, "cannot open for writing");
        return -1;
    }
    double c0 = hdd_bench_clock_s(ACT_CPU_CLOCK), w0 = hdd_bench_clock_s(CLOCK_MONOTONIC);
    int rc = hdd_actuator_write_history(f, rbig, b->err);
    rc |= fclose(f);
    b->t_write = hdd_bench_clock_s(ACT_CPU_CLOCK) - c0;
    b->w_write = hdd_bench_clock_s(CLOCK_MONOTONIC) - w0;
    if (rc) return -1;
    unlink(tmp);
    printf("  writing %zu history rows: %.3f s CPU, %.3f s wall\n", rbig->nhistory, b->t_write, b->w_write);
    return 0;
}

/* One point of the diagram: method m at dt (or rtol), best of reps, against the reference. */
static int ab_point(act_bench *b, hdd_actuator_method m, const char *name, double dt, double rtol, double param,
                    int reps)
{
    act_run x;
    if (act_make(&x, m, dt, b->revs, rtol, 1, reps, b->err)) {
        act_free(&x);
        return -1;
    }
    b->pts[b->np++] =
        (wp_point){name, param, x.cpu / b->revs,
                   result_err(hdd_actuator_work_result(b->ref.w), 1e-4, hdd_actuator_work_result(x.w), dt, b->cmp_dt)};
    act_free(&x);
    return 0;
}

/* 2. work-precision of exact, thesis, rkgill and cvode against exact at dt = 1e-4 */
static int ab_work_precision(act_bench *b)
{
    const int q = b->quick;
    b->revs = q ? 2 : 10;
    b->cmp_dt = 1e-2;
    if (act_make(&b->ref, HDD_ACTUATOR_EXACT, 1e-4, b->revs, 1e-10, 1, 1, b->err)) return -1;
    const double exact_dts[] = {1e-2, 5e-3, 1e-3};
    for (size_t k = 0; k < 3; k++)
        if (ab_point(b, HDD_ACTUATOR_EXACT, "exact", exact_dts[k], 1e-10, exact_dts[k], 3)) return -1;
    const double fixed_dts[] = {1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5};
    for (int mth = 0; mth < 2; mth++) {
        hdd_actuator_method m = mth ? HDD_ACTUATOR_RKGILL : HDD_ACTUATOR_THESIS;
        for (size_t k = 0; k < (q ? 2u : 5u); k++)
            if (ab_point(b, m, hdd_actuator_method_name(m), fixed_dts[k], 1e-10, fixed_dts[k], q ? 1 : 2)) return -1;
    }
    for (size_t k = 0; k < (q ? 2u : 5u); k++)
        if (ab_point(b, HDD_ACTUATOR_CVODE, "cvode", 1e-3, act_rtols[k], act_rtols[k], q ? 1 : 2)) return -1;
    return 0;
}

/* The scipy DOP853 peer on the same case (skipped without the script or numpy/scipy). */
static int ab_scipy_peer(act_bench *b)
{
    const int q = b->quick;
    char sbuf[4096];
    const char *script = peer_script(sbuf, sizeof sbuf);
    int have_peer = script && hdd_bench_have_scipy();
    if (!have_peer) {
        printf("  scipy peer skipped (no bench/actuator_peer.py beside the binary, or no numpy/scipy)\n");
        return 0;
    }
    act_run x;
    if (act_make(&x, HDD_ACTUATOR_EXACT, 1e-3, b->revs, 1e-10, 1, 1, b->err)) {
        act_free(&x);
        return -1;
    }
    const char *sum = b->tmp_sum, *csv = b->tmp_csv;
    FILE *f = fopen(sum, "w");
    int rc = f ? hdd_actuator_write_summary(f, x.pl, hdd_actuator_work_result(x.w), NULL, 0, b->err) : HDD_EIO;
    if (f && fclose(f)) rc = HDD_EIO;
    act_free(&x);
    if (rc) {
        hdd_error_set(b->err, HDD_EIO, sum, 0, "cannot write the peer's input");
        return -1;
    }
    const hdd_actuator_result *rr = hdd_actuator_work_result(b->ref.w);
    for (size_t k = 0; k < (q ? 1u : 5u); k++) {
        double c, e, rtol = act_rtols[q ? 3 : k];
        if (run_peer(script, sum, csv, rtol, rr, 1e-4, 1e-3, b->cmp_dt, &c, &e) == 0)
            b->pts[b->np++] = (wp_point){"scipy-DOP853", rtol, c / b->revs, e};
        else
            printf("  scipy peer at rtol %g failed\n", rtol);
    }
    unlink(csv);
    unlink(sum);
    return 0;
}

/* The table on stdout and work_precision.csv; then exact at dt = 1e-3 against each peer at
 * its most accurate setting with error <= exact's, or else its most accurate setting (then
 * exact is both faster and more accurate). */
static int ab_report(act_bench *b)
{
    FILE *f;
    if (hdd_outset_fopen(b->os, "work_precision.csv", &f, b->err)) return -1;
    fprintf(f, "method,dt_or_rtol,cpu_s_per_rev,max_abs_error\n");
    printf("\n  %-13s %-10s %-16s %s\n", "method", "dt/rtol", "CPU s per rev", "max |dYp|,|dEh| (vs exact dt=1e-4)");
    const wp_point *pts = b->pts;
    const size_t np = b->np;
    for (size_t k = 0; k < np; k++) {
        fprintf(f, "%s,%.6g,%.6e,%.6e\n", pts[k].method, pts[k].param, pts[k].cpu_rev, pts[k].err);
        printf("  %-13s %-10.3g %-16.4e %.3e\n", pts[k].method, pts[k].param, pts[k].cpu_rev, pts[k].err);
    }
    const wp_point *ex = &pts[2];
    b->speed_cvode = b->speed_scipy = NAN;
    for (int which = 0; which < 2; which++) {
        const char *name = which ? "scipy-DOP853" : "cvode";
        const wp_point *best = NULL, *cheapest_ok = NULL;
        for (size_t k = 0; k < np; k++) {
            if (strcmp(pts[k].method, name) || !isfinite(pts[k].err)) continue;
            if (!best || pts[k].err < best->err) best = &pts[k];
            if (pts[k].err <= ex->err && (!cheapest_ok || pts[k].cpu_rev < cheapest_ok->cpu_rev)) cheapest_ok = &pts[k];
        }
        const wp_point *cmp = cheapest_ok ? cheapest_ok : best;
        if (!cmp) continue;
        double sp = cmp->cpu_rev / ex->cpu_rev;
        if (which)
            b->speed_scipy = sp;
        else
            b->speed_cvode = sp;
        printf("  exact (dt 1e-3, error %.2e) is %.0fx faster per revolution than %s at %s (%.3g, error %.2e)\n",
               ex->err, sp, name, cheapest_ok ? "the cheapest setting as accurate" : "its most accurate setting",
               cmp->param, cmp->err);
    }
    return 0;
}

/* work_precision.png: one series per method */
static int ab_plot(act_bench *b)
{
    const char *names[5] = {"exact", "thesis", "rkgill", "cvode", "scipy-DOP853"};
    double xs[5][WP_MAX], ys[5][WP_MAX];
    hdd_series s[5];
    size_t ns = 0;
    for (int m = 0; m < 5; m++) {
        size_t n = 0;
        for (size_t k = 0; k < b->np; k++)
            if (!strcmp(b->pts[k].method, names[m]) && b->pts[k].err > 0 && b->pts[k].cpu_rev > 0) {
                xs[m][n] = b->pts[k].cpu_rev;
                ys[m][n++] = b->pts[k].err;
            }
        if (n) s[ns++] = (hdd_series){xs[m], ys[m], n, names[m], 2};
    }
    const char *png;
    hdd_plot_spec spec = {"work-precision: actuator base case, R = 1e-2, 10 revolutions",
                          "CPU seconds per simulated revolution",
                          "max |#gDY#dp#u|, |#gDE#dh#u| (units of a)",
                          1,
                          1,
                          900,
                          600};
    if (hdd_outset_path(b->os, "work_precision.png", &png, b->err) || hdd_plot_lines(png, &spec, s, ns, b->err))
        return -1;
    return 0;
}

/* bench_actuator.json: a speed-up that was not measured (no scipy peer, ...) is null, never a number */
static int ab_json(act_bench *b)
{
    FILE *f;
    if (hdd_outset_fopen(b->os, "bench_actuator.json", &f, b->err)) return -1;
    char fc[32], fs[32];
    fprintf(f,
            "{\n  \"exact_steps_per_s_history\": %.6e,\n  \"exact_steps_per_s_no_history\": %.6e,\n"
            "  \"exact_steps_per_s_R0\": %.6e,\n  \"write_1e6_rows_cpu_s\": %.6f,\n  \"write_rows\": %zu,\n"
            "  \"write_wall_s\": %.6f,\n  \"speedup_vs_cvode\": %s,\n  \"speedup_vs_scipy\": %s,\n  \"quick\": %s\n}\n",
            b->sps[0], b->sps[1], b->sps[2], b->t_write, hdd_actuator_work_result(b->big[0].w)->nhistory, b->w_write,
            hdd_bench_figure(fc, sizeof fc, "%.6g", b->speed_cvode, 1),
            hdd_bench_figure(fs, sizeof fs, "%.6g", b->speed_scipy, 1), b->quick ? "true" : "false");
    return 0;
}

int hdd_bench_actuator(const hdd_bench_opts *o, hdd_error *err)
{
    act_bench b;
    memset(&b, 0, sizeof b);
    b.err = err;
    b.quick = o->quick;
    b.t_write = b.w_write = NAN;
    char dir[4096];
    /* intermediates (the 1e6-row file, the peer's input and output) go to a private temp dir */
    int rc = hdd_bench_tmpdir(b.tmpdir, sizeof b.tmpdir, err);
    if (rc) return rc;
    snprintf(b.tmp_hist, sizeof b.tmp_hist, "%s/history.csv", b.tmpdir);
    snprintf(b.tmp_sum, sizeof b.tmp_sum, "%s/summary.json", b.tmpdir);
    snprintf(b.tmp_csv, sizeof b.tmp_csv, "%s/peer.csv", b.tmpdir);
    rc = hdd_bench_outset(o, "actuator", dir, sizeof dir, &b.os, err);
    if (!rc) {
        printf("hddyn bench actuator: base case (Table 2.1), R = 1e-2%s\n", b.quick ? " (--quick: reduced sizes)" : "");
        if (ab_throughput(&b) || ab_write_rows(&b) || ab_work_precision(&b) || ab_scipy_peer(&b) || ab_report(&b) ||
            ab_plot(&b) || ab_json(&b))
            rc = err->code ? err->code : HDD_EIO;
        else
            rc = hdd_bench_commit(b.os, "work_precision.png, work_precision.csv, bench_actuator.json", err);
    }
    act_free(&b.ref);
    for (int k = 0; k < 3; k++)
        act_free(&b.big[k]);
    hdd_outset_free(b.os);
    unlink(b.tmp_hist);
    unlink(b.tmp_sum);
    unlink(b.tmp_csv);
    rmdir(b.tmpdir);
    return rc;
}
