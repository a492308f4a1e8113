/* pivot.c: `hddyn bench pivot`, the cost of the servo's pivot plant (servo_pivot.h)
 * against the number of contact transitions (issue 13: "with the clearance on, say how the cost
 * grows with the number of contact transitions").
 *
 * The default plant (the arm of examples/thesis/arm.inp on the Table 2.1 bearing, modal damping
 * 0.1) under the thesis's PD law (2.7) digitised at 3000 rpm x 400 sectors (backward-difference
 * derivative; with damping 0.1 the loop needs no notch, docs/theory.md 7.5), following a 10 um
 * seek plus a 1 um runout at the spindle frequency, for clearances 0 (the linear plant: one
 * product per sample) and 1e-10 .. 1e-7 m. Per clearance: samples, transitions, CPU seconds of
 * the calling thread (best of 3) and ns per sample; then the least-squares fit over the runs with
 * clearance, cpu = a samples + b transitions: a is the cost of a sample without a transition
 * (its sub-steps and end tests), b that of one transition (series, root, restart). Results in
 * OUT/pivot/bench_pivot.json. hdd_bench_pivot_measure is the measurement alone, for `bench
 * servo`. */
#define _DEFAULT_SOURCE
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hddyn/io.h"
#include "hddyn/servo_pivot.h"

#define TWO_PI 6.283185307179586

/* One closed-loop run of `revs` revolutions at clearance r. */
static int run_once(double r, size_t revs, double *samples, double *transitions, double *cpu, hdd_error *err)
{
    const double rpm = 3000.0, f_rot = rpm / 60.0, T = 60.0 / (rpm * 400.0);
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, r, 0.1);
    hdd_servo_pivot_plan *pl = NULL;
    hdd_servo_pivot_work *w = NULL;
    int rc = hdd_servo_pivot_plan_create(&p, T, 0.0, NULL, &pl, err);
    if (!rc) rc = hdd_servo_pivot_work_create(pl, &w, err);
    const size_t n = revs * 400;
    double e_prev = 0.0, u = 0.0;
    const double t0 = hdd_bench_clock_s(CLOCK_THREAD_CPUTIME_ID);
    for (size_t k = 0; k < n && !rc; k++) {
        const double t = (double)k * T;
        const double e = 10e-6 + 1e-6 * sin(TWO_PI * f_rot * t) - hdd_servo_pivot_head(pl, w);
        u = 177e3 * e + 141.0 * (e - (k ? e_prev : e)) / T;
        e_prev = e;
        rc = hdd_servo_pivot_step(pl, w, u, u, err);
    }
    *cpu = hdd_bench_clock_s(CLOCK_THREAD_CPUTIME_ID) - t0;
    *samples = (double)n;
    *transitions = w ? (double)hdd_servo_pivot_events_total(w) : 0.0;
    hdd_servo_pivot_work_free(w);
    hdd_servo_pivot_plan_free(pl);
    return rc;
}

int hdd_bench_pivot_measure(int quick, hdd_bench_pivot_row *rows, size_t *nrows, double *a_s, double *b_s,
                            hdd_error *err)
{
    static const double clear[] = {0.0, 1e-10, 1e-9, 1e-8, 3e-8, 1e-7};
    const size_t nc = sizeof clear / sizeof clear[0], revs = quick ? 2 : 20;
    const int nrep = quick ? 1 : 3;
    for (size_t i = 0; i < nc; i++) {
        hdd_bench_pivot_row *x = &rows[i];
        x->r_m = clear[i];
        x->cpu_s = HUGE_VAL;
        for (int k = 0; k < nrep; k++) {
            double s, tr, c;
            int rc = run_once(clear[i], revs, &s, &tr, &c, err);
            if (rc) return rc;
            x->samples = s;
            x->transitions = tr;
            if (c < x->cpu_s) x->cpu_s = c;
        }
        x->ns_per_sample = 1e9 * x->cpu_s / x->samples;
    }
    *nrows = nc;
    /* least squares cpu = a samples + b transitions over the runs with clearance */
    double saa = 0, sab = 0, sbb = 0, sac = 0, sbc = 0;
    for (size_t i = 1; i < nc; i++) {
        const double A = rows[i].samples, B = rows[i].transitions, C = rows[i].cpu_s;
        saa += A * A, sab += A * B, sbb += B * B, sac += A * C, sbc += B * C;
    }
    const double det = saa * sbb - sab * sab;
    *a_s = det != 0 ? (sac * sbb - sbc * sab) / det : NAN;
    *b_s = det != 0 ? (saa * sbc - sab * sac) / det : NAN;
    /* a cost that comes out zero or negative is timing noise (short --quick runs on a loaded
     * machine), not a measurement: not measured */
    if (!(*a_s > 0 && *b_s > 0)) *a_s = *b_s = NAN;
    return HDD_OK;
}

int hdd_bench_pivot(const hdd_bench_opts *o, hdd_error *err)
{
    const int quick = o->quick;
    hdd_bench_pivot_row rows[16];
    size_t nr = 0;
    double a, b;
    printf("hddyn bench pivot: the servo's pivot plant (thesis arm, 4 in-plane modes, Table 2.1 bearing), PD law at "
           "3000 rpm x 400 sectors, %s revolutions per clearance, best of %d\n",
           quick ? "2" : "20", quick ? 1 : 3);
    int rc = hdd_bench_pivot_measure(quick, rows, &nr, &a, &b, err);
    if (rc) return rc;
    printf("  %-10s %10s %12s %12s %14s\n", "r_m", "samples", "transitions", "cpu_s", "ns_per_sample");
    for (size_t i = 0; i < nr; i++)
        printf("  %-10.3g %10.0f %12.0f %12.4f %14.1f\n", rows[i].r_m, rows[i].samples, rows[i].transitions,
               rows[i].cpu_s, rows[i].ns_per_sample);
    char fa[32], fb[32];
    printf("  fit over r > 0: cpu = %s ns x samples + %s ns x transitions\n",
           hdd_bench_figure(fa, sizeof fa, "%.1f", 1e9 * a, 0), hdd_bench_figure(fb, sizeof fb, "%.1f", 1e9 * b, 0));
    char dir[4096];
    hdd_outset *os = NULL;
    FILE *f;
    if (!(rc = hdd_bench_outset(o, "pivot", dir, sizeof dir, &os, err)) &&
        !(rc = hdd_outset_fopen(os, "bench_pivot.json", &f, err))) {
        fprintf(f, "{\n  \"benchmark\": \"pivot\",\n  \"quick\": %s,\n  \"runs\": [\n", quick ? "true" : "false");
        for (size_t i = 0; i < nr; i++)
            fprintf(f,
                    "    {\"r_m\": %.6g, \"samples\": %.0f, \"transitions\": %.0f, \"cpu_s\": %.6g, \"ns_per_sample\": "
                    "%.6g}%s\n",
                    rows[i].r_m, rows[i].samples, rows[i].transitions, rows[i].cpu_s, rows[i].ns_per_sample,
                    i + 1 < nr ? "," : "");
        fprintf(f, "  ],\n  \"ns_per_sample\": %s,\n  \"ns_per_transition\": %s\n}\n",
                hdd_bench_figure(fa, sizeof fa, "%.6g", 1e9 * a, 1),
                hdd_bench_figure(fb, sizeof fb, "%.6g", 1e9 * b, 1));
        rc = hdd_bench_commit(os, "bench_pivot.json", err);
    }
    hdd_outset_free(os);
    return rc;
}
