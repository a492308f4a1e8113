/* bench_identify.c: time of hddyn identify's analysis (pLSCF poles over all orders with the
 * stabilisation labels, clustering, LSFD), and how it grows with the number of FRFs and the
 * highest model order. The FRFs are receptances of 12 proportionally damped modes (8-470 Hz,
 * zeta 0.5-2%) at 60 DOFs on one driving-point reference, 4000 lines (0.125-500 Hz), complex
 * noise of 1% of each line's value (40 dB). Reports wall and CPU seconds (best of 3) and the accuracy of the modes.
 * Usage: bench_identify [--quick] */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hddyn/ema.h"

#define NM 12

static double now(clockid_t c)
{
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double gauss(unsigned long long *st)
{
    double u[2];
    for (int k = 0; k < 2; k++) {
        *st ^= *st >> 12;
        *st ^= *st << 25;
        *st ^= *st >> 27;
        u[k] = ((double)((*st * 2685821657736338717ULL) >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2 * log(u[0])) * cos(2 * acos(-1.0) * u[1]);
}

static const double fm[NM] = {8, 31, 55, 84, 122, 160, 205, 251, 302, 355, 410, 470};
static double zm(int r)
{
    return 0.005 + 0.015 * (double)(r % 4) / 3.0;
}
static double phi(int r, size_t d, size_t nd)
{
    return sin((double)(r + 1) * acos(-1.0) * (double)(d + 1) / (double)(nd + 1));
}

static hdd_frf_set *make(size_t nresp, size_t nf, double df)
{
    hdd_frf_set *f;
    if (hdd_frf_set_create(nf, nresp, 1, 0, &f, NULL)) return NULL;
    const double tp = 2 * acos(-1.0);
    const size_t ref = 6;
    unsigned long long st = 42;
    for (size_t k = 0; k < nf; k++)
        f->freq_hz[k] = df * (double)(k + 1);
    for (size_t o = 0; o < nresp; o++) {
        char b[32];
        snprintf(b, sizeof b, "%zuz", o + 1);
        f->resp_name[o] = hdd_mem_strdup(&f->alloc, b);
        f->resp_has_dof[o] = 1;
        f->resp_dof[o].node = (long)o + 1;
        f->resp_dof[o].dir = 3;
    }
    f->ref_name[0] = hdd_mem_strdup(&f->alloc, "7z");
    f->ref_has_dof[0] = 1;
    f->ref_dof[0].node = (long)ref + 1;
    f->ref_dof[0].dir = 3;
    for (size_t o = 0; o < nresp; o++) {
        double complex *h = f->H + nf * o;
        for (size_t k = 0; k < nf; k++) {
            double w = tp * f->freq_hz[k];
            double complex s = 0;
            for (int r = 0; r < NM; r++) {
                double wr = tp * fm[r];
                s += phi(r, o, 60) * phi(r, ref, 60) / (wr * wr - w * w + 2 * I * zm(r) * wr * w);
            }
            /* noise of 1% of each line's value (40 dB), as a measured FRF's random error at coherence ~0.9998 */
            h[k] = s * (1 + 0.01 * (gauss(&st) + I * gauss(&st)) / sqrt(2.0));
        }
    }
    hdd_mem_free(&f->alloc, f->coh);
    f->coh = NULL;
    return f;
}

static int one(size_t nresp, size_t omax, int reps, int verbose, int lw)
{
    hdd_frf_set *f = make(nresp, 4000, 0.125);
    if (!f) return 1;
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    o.order_max = omax;
    o.line_weighting = lw;
    double bw = HUGE_VAL, bc = HUGE_VAL;
    hdd_ema_result *r = NULL;
    for (int k = 0; k < reps; k++) {
        hdd_ema_result_free(r);
        r = NULL;
        hdd_error e;
        hdd_error_clear(&e);
        double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
        int rc = hdd_ema_identify(f, &o, &r, &e);
        double w1 = now(CLOCK_MONOTONIC), c1 = now(CLOCK_PROCESS_CPUTIME_ID);
        if (rc) { /* too low an order for 12 modes, for example: say so and go on */
            printf("%-7s %6zu %6zu %6zu   n/a: %s\n", lw ? "line" : "uniform", nresp, (size_t)4000, omax, e.msg);
            hdd_frf_set_free(f);
            return 0;
        }
        if (w1 - w0 < bw) bw = w1 - w0;
        if (c1 - c0 < bc) bc = c1 - c0;
    }
    double edf = 0, edz = 0;
    size_t found = 0;
    for (int t = 0; t < NM; t++) {
        size_t b = 0;
        for (size_t k = 1; k < r->nmodes; k++)
            if (fabs(r->freq_hz[k] - fm[t]) < fabs(r->freq_hz[b] - fm[t])) b = k;
        if (r->nmodes && fabs(r->freq_hz[b] / fm[t] - 1) < 0.01) {
            found++;
            edf = fmax(edf, fabs(r->freq_hz[b] / fm[t] - 1));
            edz = fmax(edz, fabs(r->damping[b] / zm(t) - 1));
        }
    }
    printf("%-7s %6zu %6zu %6zu %9.3f %9.3f %7zu %9zu/%d %10.2e %10.2e\n", lw ? "line" : "uniform", nresp, (size_t)4000,
           omax, bw, bc, r->npoles, found, NM, edf, edz);
    if (verbose) printf("  (poles and stabilisation %.3f s CPU, LSFD %.3f s)\n", r->seconds_poles, r->seconds_lsfd);
    hdd_ema_result_free(r);
    hdd_frf_set_free(f);
    return 0;
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && strcmp(argv[1], "--quick") == 0;
    int reps = quick ? 1 : 3;
    printf("bench_identify: pLSCF orders 4..max (step 1) with stabilisation, clustering and LSFD; best of %d\n", reps);
    printf("%-7s %6s %6s %6s %9s %9s %7s %11s %10s %10s\n", "weights", "FRFs", "lines", "order", "wall_s", "cpu_s",
           "poles", "modes", "max_df/f", "max_dz/z");
    int rc = one(60, 80, reps, 1, 0);
    if (!rc) rc = one(60, 80, reps, 1, 1); /* identify.weighting = line, for comparison */
    const size_t nr[3] = {15, 30, 60}, om[3] = {30, 40, 80};
    for (int i = 0; i < 3 && !rc; i++)
        rc = one(nr[i], 80, reps, 0, 0);
    for (int i = 0; i < 3 && !rc; i++)
        rc = one(60, om[i], reps, 0, 0);
    return rc;
}
