/* test_frf.c: FRF estimation against the exact FRF of a simulated linear system.
 *
 * A 3-DOF spring-mass chain with Rayleigh damping is simulated exactly for sampled inputs
 * held over each interval (zero-order hold): x[n+1] = Phi x[n] + Gam u[n] with
 * Phi = exp(A dt), Gam = int_0^dt exp(A s) ds B (the project's matrix exponential). The FRF of
 * that sampled system is exactly H(z) = C (z I - Phi)^{-1} Gam at z = exp(i 2 pi f dt), which
 * is what an estimator from its samples must converge to:
 *   - periodic random excitation in steady state, rectangular window: H1 equals H(z) to
 *     round-off and the coherence is 1 (no leakage, no noise);
 *   - impact records that decay within the record: H1 = H(z) to round-off; with an
 *     exponential window exp(-t/tau), the FRF of the system with Phi -> a Phi, Gam -> a Gam,
 *     a = exp(-dt/tau) (every pole's decay rate raised by 1/tau);
 *   - MIMO with two uncorrelated periodic inputs: the 3 x 2 matrix to round-off;
 *   - random excitation, Hann, Welch: H1 within the bias of the method, and under input and
 *     output noise |H1| <= |Hv| <= |H2| at every line (H1/H2 = coherence) and H1 below, H2 above
 *     the true FRF where noise dominates as Bendat & Piersol (section 9.2) say.
 * UFF 58 write/read round trips, frf.csv's record of the exponential window and the bad-input
 * paths are tested too. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/expm.h"
#include "hddyn/frf.h"
#include "hddyn/uff.h"

#define NDOF 3
#define NS (2 * NDOF)

typedef struct sys {
    double Phi[NS * NS], Gam[NS * NDOF]; /* ZOH discretisation, inputs at every DOF */
    double dt;
} sys;

/* Chain: ground-k0-m0-k1-m1-k2-m2, Rayleigh damping C = a M + b K. */
static void make_sys(sys *s, double dt)
{
    const double m[NDOF] = {1.0, 1.5, 0.8}, k[NDOF] = {4e4, 3e4, 2e4};
    double K[NDOF * NDOF] = {0}, C[NDOF * NDOF] = {0};
    K[0] = k[0] + k[1];
    K[1] = K[3] = -k[1];
    K[4] = k[1] + k[2];
    K[5] = K[7] = -k[2];
    K[8] = k[2];
    const double a = 2.0, b = 1e-4; /* zeta 1.5-2% */
    for (int i = 0; i < NDOF * NDOF; i++)
        C[i] = b * K[i];
    for (int i = 0; i < NDOF; i++)
        C[i + NDOF * i] += a * m[i];
    double A[NS * NS] = {0}, Aug[(NS + NDOF) * (NS + NDOF)];
    for (int i = 0; i < NDOF; i++)
        A[i + NS * (NDOF + i)] = 1;
    for (int j = 0; j < NDOF; j++)
        for (int i = 0; i < NDOF; i++) {
            A[NDOF + i + NS * j] = -K[i + NDOF * j] / m[i];
            A[NDOF + i + NS * (NDOF + j)] = -C[i + NDOF * j] / m[i];
        }
    double B[NS * NDOF] = {0};
    for (int i = 0; i < NDOF; i++)
        B[NDOF + i + NS * i] = 1.0 / m[i];
    (void)Aug;
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(2 * NS, &w, NULL), 0);
    double G[NS * NS];
    assert_int_equal(hdd_expm_const(w, NS, A, NS, dt, s->Phi, NS, G, NS, NULL), 0);
    for (int j = 0; j < NDOF; j++)
        for (int i = 0; i < NS; i++) {
            double v = 0;
            for (int q = 0; q < NS; q++)
                v += G[i + NS * q] * B[q + NS * j];
            s->Gam[i + NS * j] = v;
        }
    hdd_expm_work_free(w);
    s->dt = dt;
}

/* y[n + ns*o] = displacement of DOF o at sample n for inputs u[n + ns*j] at DOF j (nin of them at dofs in[]). */
static void simulate(const sys *s, const double *u, const int *in, int nin, size_t ns, double *y)
{
    double x[NS] = {0}, xn[NS];
    for (size_t n = 0; n < ns; n++) {
        for (int o = 0; o < NDOF; o++)
            y[n + ns * (size_t)o] = x[o];
        for (int i = 0; i < NS; i++) {
            double v = 0;
            for (int q = 0; q < NS; q++)
                v += s->Phi[i + NS * q] * x[q];
            for (int j = 0; j < nin; j++)
                v += s->Gam[i + NS * in[j]] * u[n + ns * (size_t)j];
            xn[i] = v;
        }
        memcpy(x, xn, sizeof x);
    }
}

/* Exact H(z) of response o to input at DOF j, with Phi, Gam scaled by a (exponential window). */
static double complex exact(const sys *s, int o, int j, double f, double a)
{
    double complex M[NS * NS], r[NS];
    double complex z = cexp(I * 2 * acos(-1.0) * f * s->dt);
    for (int q = 0; q < NS * NS; q++)
        M[q] = -a * s->Phi[q];
    for (int i = 0; i < NS; i++) {
        M[i + NS * i] += z;
        r[i] = a * s->Gam[i + NS * j];
    }
    lapack_int ipiv[NS];
    assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, NS, 1, M, NS, ipiv, r, NS), 0);
    return r[o];
}

static double gauss(unsigned long long *st)
{
    /* xorshift64* then Box-Muller: reproducible on every platform */
    double u[2];
    for (int k = 0; k < 2; k++) {
        *st ^= *st >> 12;
        *st ^= *st << 25;
        *st ^= *st >> 27;
        u[k] = ((double)((*st * 2685821657736338717ULL) >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2 * log(u[0])) * cos(2 * acos(-1.0) * u[1]);
}

/* Signals: channels F0..F(nin-1) then responses 1x..3x (DOF labels "1x", "2x", "3x"), filled in
 * by the program (alloc all zero: the default allocator's arrays). */
static hdd_frf_signals *make_signals(size_t ns, double dt, int nin, const double *u, const double *y)
{
    hdd_frf_signals *s = calloc(1, sizeof *s);
    s->nch = (size_t)nin + NDOF;
    s->ns = ns;
    s->dt = dt;
    s->name = hdd_mem_calloc(NULL, s->nch, sizeof(char *));
    s->has_dof = hdd_mem_calloc(NULL, s->nch, sizeof(int));
    s->dof = hdd_mem_calloc(NULL, s->nch, sizeof(hdd_dof));
    s->x = hdd_mem_malloc(NULL, ns * s->nch * sizeof(double));
    for (size_t c = 0; c < s->nch; c++) {
        char b[16];
        if (c < (size_t)nin)
            snprintf(b, sizeof b, "F%zu", c);
        else {
            snprintf(b, sizeof b, "%zux", c - (size_t)nin + 1);
            s->has_dof[c] = 1;
            s->dof[c].node = (long)(c - (size_t)nin + 1);
            s->dof[c].dir = 1;
        }
        s->name[c] = hdd_mem_strdup(NULL, b);
        memcpy(s->x + ns * c, c < (size_t)nin ? u + ns * c : y + ns * (c - (size_t)nin), ns * sizeof(double));
    }
    return s;
}

static void free_signals(hdd_frf_signals *s)
{
    for (size_t c = 0; c < s->nch; c++)
        hdd_mem_free(NULL, s->name[c]);
    hdd_mem_free(NULL, s->name);
    hdd_mem_free(NULL, s->has_dof);
    hdd_mem_free(NULL, s->dof);
    hdd_mem_free(NULL, s->x);
    free(s);
}

static const size_t resp3[3] = {1, 2, 3};

/* Periodic random excitation in steady state, rectangular window: H1 is exact, coherence 1. */
static void test_periodic_random_exact(void **state)
{
    (void)state;
    sys s;
    const double dt = 1.0 / 256;
    make_sys(&s, dt);
    const size_t N = 1024, P = 16, skip = 10, ns = N * P;
    double *u = malloc(ns * sizeof(double)), *y = malloc(ns * NDOF * sizeof(double));
    unsigned long long st = 12345;
    for (size_t n = 0; n < N; n++)
        u[n] = gauss(&st);
    for (size_t n = N; n < ns; n++)
        u[n] = u[n % N];
    int in[1] = {0};
    simulate(&s, u, in, 1, ns, y);
    /* steady state: drop the first `skip` periods (transient e^{-zeta w t} < 1e-20 by then) */
    size_t ss = ns - skip * N;
    double *y2 = malloc(ss * NDOF * sizeof(double));
    for (int o = 0; o < NDOF; o++)
        memcpy(y2 + ss * (size_t)o, y + ns * (size_t)o + skip * N, ss * sizeof(double));
    hdd_frf_signals *sg = make_signals(ss, dt, 1, u + skip * N, y2);
    hdd_frf_options opt;
    hdd_frf_options_default(&opt);
    opt.nfft = N;
    opt.overlap = 0;
    opt.window = HDD_FRF_WIN_RECT;
    size_t ref[1] = {0};
    hdd_frf_set *f = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int estimators[3] = {HDD_FRF_H1, HDD_FRF_H2, HDD_FRF_HV};
    for (int q = 0; q < 3; q++) {
        opt.estimator = (hdd_frf_estimator)estimators[q];
        assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 3, &opt, &f, &e), 0);
        assert_int_equal(f->nf, N / 2);
        assert_int_equal(f->navg, P - skip);
        double maxerr = 0, maxcoh = 0;
        for (size_t k = 0; k < f->nf; k++)
            for (int o = 0; o < NDOF; o++) {
                double complex h = exact(&s, o, 0, f->freq_hz[k], 1.0);
                double er = cabs(f->H[k + f->nf * (size_t)o] - h) / cabs(h);
                if (er > maxerr) maxerr = er;
                double ce = fabs(f->coh[k + f->nf * (size_t)o] - 1);
                if (ce > maxcoh) maxcoh = ce;
            }
        print_message("periodic random, estimator %d: max rel error %.3g, max |coh - 1| %.3g\n", q, maxerr, maxcoh);
        assert_true(maxerr < 1e-9);
        assert_true(maxcoh < 1e-9);
        hdd_frf_set_free(f);
    }
    free_signals(sg);
    free(u);
    free(y);
    free(y2);
}

/* Two uncorrelated periodic random inputs at DOFs 1 and 3: the 3 x 2 FRF matrix, exactly.
 * Each record is one period of a steady-state run of its own (R runs with independent
 * inputs), so Gxx is a sum of R independent rank-1 terms and there is no leakage. A single
 * periodic run repeated would give identical records and a singular Gxx, which is reported. */
static void test_mimo_exact(void **state)
{
    (void)state;
    sys s;
    const double dt = 1.0 / 256;
    make_sys(&s, dt);
    const size_t N = 512, R = 6, skip = 20, ns2 = N * (skip + 1);
    int in[2] = {0, 2};
    unsigned long long st = 777;
    double *v = malloc(2 * ns2 * sizeof(double)), *w = malloc(ns2 * NDOF * sizeof(double));
    double *ur = malloc(2 * N * R * sizeof(double)), *yr = malloc(N * R * NDOF * sizeof(double));
    size_t ref[2] = {0, 1}, resp[3] = {2, 3, 4};
    hdd_frf_options opt;
    hdd_frf_options_default(&opt);
    opt.nfft = N;
    opt.overlap = 0;
    opt.window = HDD_FRF_WIN_RECT;
    hdd_frf_set *f = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    for (size_t r = 0; r < R; r++) {
        for (int j = 0; j < 2; j++)
            for (size_t n = 0; n < ns2; n++)
                v[n + ns2 * (size_t)j] = n < N ? gauss(&st) : v[(n % N) + ns2 * (size_t)j];
        simulate(&s, v, in, 2, ns2, w);
        for (int j = 0; j < 2; j++)
            memcpy(ur + N * R * (size_t)j + N * r, v + ns2 * (size_t)j + skip * N, N * sizeof(double));
        for (int o = 0; o < NDOF; o++)
            memcpy(yr + N * R * (size_t)o + N * r, w + ns2 * (size_t)o + skip * N, N * sizeof(double));
    }
    hdd_frf_signals *sg = make_signals(N * R, dt, 2, ur, yr);
    /* singular: both references the same channel's copy */
    memcpy(sg->x + N * R, sg->x, N * R * sizeof(double));
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 2, resp, 3, &opt, &f, &e), HDD_ESINGULAR);
    assert_non_null(strstr(e.msg, "not independent"));
    free_signals(sg);
    sg = make_signals(N * R, dt, 2, ur, yr);
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 2, resp, 3, &opt, &f, &e), 0);
    assert_int_equal(f->navg, R);
    for (int est = 0; est < 2; est++) {
        double maxerr = 0, maxcoh = 0;
        for (size_t k = 0; k < f->nf; k++)
            for (int i = 0; i < 2; i++)
                for (int o = 0; o < NDOF; o++) {
                    double complex h = exact(&s, o, in[i], f->freq_hz[k], 1.0);
                    size_t q = k + f->nf * ((size_t)o + 3 * (size_t)i);
                    double er = cabs(f->H[q] - h) / cabs(h);
                    if (er > maxerr) maxerr = er;
                    if (fabs(f->coh[q] - 1) > maxcoh) maxcoh = fabs(f->coh[q] - 1);
                }
        print_message("MIMO 3x2 %s, %zu records: max rel error %.3g, max |multiple coherence - 1| %.3g\n",
                      est ? "Hv" : "H1", R, maxerr, maxcoh);
        assert_true(maxerr < 1e-8);
        assert_true(maxcoh < 1e-8);
        hdd_frf_set_free(f);
        f = NULL;
        if (est == 0) {
            opt.estimator = HDD_FRF_HV;
            assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 2, resp, 3, &opt, &f, &e), 0);
        }
    }
    /* H2 with two references is refused */
    opt.estimator = HDD_FRF_H2;
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 2, resp, 3, &opt, &f, &e), HDD_EINVAL);
    free_signals(sg);
    free(v);
    free(w);
    free(ur);
    free(yr);
}

/* Impact hits: records cut at each hit; exact FRF without and with the exponential window. */
static void test_impact_exact(void **state)
{
    (void)state;
    sys s;
    const double dt = 1.0 / 512;
    make_sys(&s, dt);
    const size_t N = 16384, nhits = 3, gap = N + 700, ns = 700 + nhits * gap; /* 32 s records: e^{-42} left */
    double *u = calloc(ns, sizeof(double)), *y = malloc(ns * NDOF * sizeof(double));
    const double amp[3] = {80, 120, 95};
    for (size_t h = 0; h < nhits; h++) {
        size_t at = 500 + h * gap;
        for (int q = 0; q < 4; q++)
            u[at + (size_t)q] = amp[h] * sin(acos(-1.0) * (q + 1) / 5.0); /* half sine */
    }
    int in[1] = {1};
    simulate(&s, u, in, 1, ns, y);
    hdd_frf_signals *sg = make_signals(ns, dt, 1, u, y);
    hdd_frf_options opt;
    hdd_frf_options_default(&opt);
    opt.nfft = N;
    opt.impact = 1;
    opt.trigger = 0.05;
    opt.pretrigger_s = 10 * dt;
    opt.force_window_s = 30 * dt;
    opt.fmax_hz = 100; /* above, the response falls to round-off of the simulation relative to its peak */
    size_t ref[1] = {0};
    hdd_frf_set *f = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    const double taus[2] = {0, 0.5};
    for (int t = 0; t < 2; t++) {
        opt.exp_tau_s = taus[t];
        assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 3, &opt, &f, &e), 0);
        assert_int_equal(f->navg, nhits);
        double a = taus[t] > 0 ? exp(-dt / taus[t]) : 1.0, maxerr = 0;
        for (size_t k = 0; k < f->nf; k++)
            for (int o = 0; o < NDOF; o++) {
                double complex h = exact(&s, o, 1, f->freq_hz[k], a);
                double er = cabs(f->H[k + f->nf * (size_t)o] - h) / cabs(h);
                if (er > maxerr) maxerr = er;
            }
        print_message("impact, %zu hits, tau %g s: max rel error %.3g\n", nhits, taus[t], maxerr);
        assert_true(maxerr < 1e-7);
        hdd_frf_set_free(f);
    }
    /* a double hit inside the second record is rejected */
    u[500 + gap + 3000] = 50;
    simulate(&s, u, in, 1, ns, y);
    free_signals(sg);
    sg = make_signals(ns, dt, 1, u, y);
    opt.exp_tau_s = 0;
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 3, &opt, &f, &e), 0);
    assert_int_equal(f->navg, 2);
    assert_int_equal(f->rejected_hits, 1);
    hdd_frf_set_free(f);
    /* no complete record: an error naming the channel */
    opt.nfft = ns - 10;
    opt.pretrigger_s = 0;
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 3, &opt, &f, &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "'F0'"));
    free_signals(sg);
    free(u);
    free(y);
}

/* Random excitation (not periodic), Hann, Welch; noise on input and output. */
static void test_random_noise_bracket(void **state)
{
    (void)state;
    sys s;
    const double dt = 1.0 / 256;
    make_sys(&s, dt);
    const size_t N = 8192, ns = 60 * N; /* df = 1/32 Hz: about 1/13 of the first mode's half-power band */
    double *u = malloc(ns * sizeof(double)), *y = malloc(ns * NDOF * sizeof(double));
    unsigned long long st = 99;
    for (size_t n = 0; n < ns; n++)
        u[n] = gauss(&st);
    int in[1] = {0};
    simulate(&s, u, in, 1, ns, y);
    hdd_frf_options opt;
    hdd_frf_options_default(&opt);
    opt.nfft = N;
    opt.fmin_hz = 5;
    opt.fmax_hz = 100;
    size_t ref[1] = {0};
    hdd_frf_set *f = NULL, *f2 = NULL, *fv = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    /* clean data: H1 within the leakage bias of a Hann window over 4 s records (largest at the
     * lightly damped peaks), coherence near 1 */
    hdd_frf_signals *sg = make_signals(ns, dt, 1, u, y);
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 3, &opt, &f, &e), 0);
    double maxerr = 0, mincoh = 1, medsum = 0, peak = 0, maxabs = 0;
    for (size_t k = 0; k < f->nf; k++) {
        double complex h = exact(&s, 0, 0, f->freq_hz[k], 1.0);
        double er = cabs(f->H[k] - h) / cabs(h);
        medsum += er;
        if (er > maxerr) maxerr = er;
        if (cabs(h) > peak) peak = cabs(h);
        if (cabs(f->H[k] - h) > maxabs) maxabs = cabs(f->H[k] - h);
        if (f->coh[k] < mincoh) mincoh = f->coh[k];
    }
    print_message("random, Hann, %zu averages: H1 max error %.3g of the peak |H|, mean rel error %.3g (max %.3g, at "
                  "an antiresonance), min coherence %.4f\n",
                  f->navg, maxabs / peak, medsum / (double)f->nf, maxerr, mincoh);
    /* leakage bias at the lightly damped peaks, of order (B_e / B_r)^2 / 3 with B_e = 1.5 df the Hann
     * window's bandwidth and B_r = 2 zeta f the mode's (Bendat & Piersol eq. 9.86), plus the random
     * error sqrt(1 - coh) / sqrt(2 n_d coh) (eq. 9.90): measured 1.4% of the peak, 0.05% mean */
    assert_true(maxabs / peak < 0.03);
    assert_true(medsum / (double)f->nf < 0.002);
    hdd_frf_set_free(f);
    free_signals(sg);
    /* noise: measured input u + n_u, measured output y + n_y (white; 50% and 30% of the rms of each) */
    double ry = 0;
    for (size_t n = 0; n < ns; n++)
        ry += y[n] * y[n];
    ry = sqrt(ry / (double)ns);
    const double su_n = 0.5, sy_n = 0.3 * ry;
    for (size_t n = 0; n < ns; n++) {
        u[n] += su_n * gauss(&st);
        y[n] += sy_n * gauss(&st);
    }
    sg = make_signals(ns, dt, 1, u, y);
    opt.estimator = HDD_FRF_H1;
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 1, &opt, &f, &e), 0);
    opt.estimator = HDD_FRF_H2;
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 1, &opt, &f2, &e), 0);
    opt.estimator = HDD_FRF_HV;
    assert_int_equal(hdd_frf_estimate(sg, ref, NULL, NULL, 1, resp3, 1, &opt, &fv, &e), 0);
    /* Input noise of 0.5^2 the input's spectrum biases H1 by 1 / (1 + 0.25) = -20%; output noise
     * biases H2 up by 1 + Gnn/Gvv = 1 + sy^2 / (|H|^2 su^2) (Bendat & Piersol section 9.2.1).
     * Where that bias exceeds three times the random error, sqrt(1 - coh) / sqrt(2 n coh)
     * (eq. 9.90), plus the leakage bias bound of the clean case (1.5%), the estimate must lie on
     * its side of the true FRF. */
    size_t n1 = 0, ok1 = 0, n2 = 0, ok2 = 0;
    for (size_t k = 0; k < f->nf; k++) {
        double h1 = cabs(f->H[k]), h2 = cabs(f2->H[k]), hv = cabs(fv->H[k]);
        double ht = cabs(exact(&s, 0, 0, f->freq_hz[k], 1.0));
        /* an identity of the estimates: |H1| = coh |H2|, and Hv lies between */
        assert_true(fabs(h1 / h2 - f->coh[k]) < 1e-9);
        assert_true(h1 <= hv * (1 + 1e-12) && hv <= h2 * (1 + 1e-12));
        double c = f->coh[k], er = sqrt((1 - c) / (2 * (double)f->navg * c)), margin = 3 * er + 0.015;
        if (1 - 1 / (1 + su_n * su_n) > margin) {
            n1++;
            ok1 += h1 < ht;
        }
        if (sy_n * sy_n / (ht * ht) > margin) {
            n2++;
            ok2 += h2 > ht;
        }
    }
    print_message("noise on input and output: |H1| < |H| at %zu of the %zu lines where its bias is certain, |H2| > |H| "
                  "at %zu of %zu (of %zu lines)\n",
                  ok1, n1, ok2, n2, f->nf);
    assert_true(n1 > f->nf / 3 && n2 > f->nf / 2);
    assert_true(ok1 >= 99 * n1 / 100);
    assert_true(ok2 >= 99 * n2 / 100);
    hdd_frf_set_free(f);
    hdd_frf_set_free(f2);
    hdd_frf_set_free(fv);
    free_signals(sg);
    free(u);
    free(y);
}

/* ---- UFF 58 ---- */

static char *write_mem(const hdd_uff58 *r, size_t *len)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(hdd_uff58_write(f, r, NULL), 0);
    long l = ftell(f);
    assert_true(l > 0);
    rewind(f);
    char *buf = malloc((size_t)l + 1);
    assert_int_equal(fread(buf, 1, (size_t)l, f), (size_t)l);
    buf[l] = '\0';
    fclose(f);
    *len = (size_t)l;
    return buf;
}

static void test_uff_roundtrip(void **state)
{
    (void)state;
    const size_t n = 37;
    double x[37], re[37], im[37];
    unsigned long long st = 5;
    for (size_t k = 0; k < n; k++) {
        x[k] = 0.5 + 0.25 * (double)k + (double)(k % 3) * 1e-3;
        re[k] = gauss(&st) * 1e-4;
        im[k] = gauss(&st) * 1e3;
    }
    re[3] = -1e-300; /* three-digit exponents fit the E13.5 / E20.12 fields */
    for (int type = 2; type <= 6; type++) {
        if (type == 3) continue;
        for (int even = 0; even <= 1; even++)
            for (int binary = 0; binary <= 1; binary++)
                for (int big = 0; big <= binary; big++) {
                    hdd_uff58 *r = NULL;
                    assert_int_equal(hdd_uff58_create(n, type, &r, NULL), 0);
                    assert_true((r->im != NULL) == (type >= 5));
                    r->func_type = type >= 5 ? HDD_UFF_FRF : HDD_UFF_TIME;
                    r->rsp_node = 12;
                    r->rsp_dir = -3;
                    r->ref_node = 1;
                    r->ref_dir = 2;
                    r->even = even;
                    r->xmin = 0.5;
                    r->dx = 0.25;
                    memcpy(r->x, x, sizeof x);
                    memcpy(r->re, re, sizeof re);
                    if (r->im) memcpy(r->im, im, sizeof im);
                    r->binary = binary;
                    r->big_endian = big;
                    snprintf(r->id[0], sizeof r->id[0], "round trip %d %d %d", type, even, binary);
                    size_t len;
                    char *a = write_mem(r, &len);
                    hdd_uff_file *u;
                    hdd_error e;
                    hdd_error_clear(&e);
                    int rc = hdd_uff_read_buffer("mem", a, len, &u, &e);
                    if (rc) print_message("%s\n", e.msg);
                    assert_int_equal(rc, 0);
                    assert_int_equal(u->n, 1);
                    const hdd_uff58 *b = &u->rec[0];
                    assert_int_equal(b->n, n);
                    assert_int_equal(b->rsp_node, 12);
                    assert_int_equal(b->rsp_dir, -3);
                    assert_int_equal(b->ref_dir, 2);
                    assert_int_equal(b->ord_type, type);
                    assert_int_equal(b->binary, binary);
                    assert_string_equal(b->id[0], r->id[0]);
                    /* values: binary double bit for bit; single = the float of each value; ASCII
                     * to the digits of the format */
                    for (size_t k = 0; k < n; k++) {
                        double want = type == 2 || type == 5 ? (double)(float)re[k] : re[k];
                        if (binary)
                            assert_memory_equal(&b->re[k], &want, sizeof want);
                        else
                            assert_true(fabs(b->re[k] - re[k]) <=
                                        (type == 4 || type == 6 ? 1e-12 : 1e-5) * fabs(re[k]));
                        if (!even) assert_true(fabs(b->x[k] - x[k]) <= 1e-5 * x[k]);
                    }
                    /* writing what was read gives the same bytes */
                    size_t len2;
                    char *c = write_mem(b, &len2);
                    assert_int_equal(len, len2);
                    assert_memory_equal(a, c, len);
                    free(a);
                    free(c);
                    hdd_uff_file_free(u);
                    hdd_uff58_free(r);
                }
    }
}

/* A file laid out as other tools write it: header 151 and units 164 before two 58 records,
 * blank ID lines, D exponents, free-format values, CRLF line ends. */
static void test_uff_foreign_layout(void **state)
{
    (void)state;
    const char *txt = "    -1\r\n"
                      "   151\r\n"
                      "model\r\nNONE\r\nNONE\r\nNONE\r\nNONE\r\nNONE\r\nNONE\r\n"
                      "    -1\r\n"
                      "    -1\r\n"
                      "   164\r\n"
                      "         1SI - mks (Newton)      2\r\n"
                      "  1.00000000000000000D+00  1.00000000000000000D+00  1.00000000000000000D+00\r\n"
                      "  2.73149999999999977D+02\r\n"
                      "    -1\r\n"
                      "    -1\r\n"
                      "    58\r\n"
                      "Point3\r\n\r\n\r\n\r\n\r\n"
                      "    4         0    0         0 NONE               3   3 NONE               1   3\r\n"
                      "         5         3         1  0.00000E+00  2.50000E+00  0.00000E+00\r\n"
                      "        18    0    0    0 Frequency            Hz                  \r\n"
                      "        12    0    0    0 Acceleration         m/s^2               \r\n"
                      "        13    0    0    0 Force                N                   \r\n"
                      "         0    0    0    0 NONE                 NONE                \r\n"
                      "  1.00000E+00  2.00000E+00 -3.00000E-01  4.00000E+00  5.00000E+00 -6.00000D+00\r\n"
                      "    -1\r\n";
    hdd_uff_file *u;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_uff_read_buffer("foreign.uff", txt, strlen(txt), &u, &e);
    if (rc) print_message("%s\n", e.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(u->n, 1);
    assert_int_equal(u->record[0], 3);
    const hdd_uff58 *r = &u->rec[0];
    assert_int_equal(r->func_type, 4);
    assert_int_equal(r->rsp_node, 3);
    assert_int_equal(r->n, 3);
    assert_true(r->im != NULL);
    assert_true(r->x[2] == 5.0);
    assert_true(r->re[1] == -0.3 && r->im[1] == 4.0 && r->im[2] == -6.0);
    assert_string_equal(r->axis[1].units, "m/s^2");
    hdd_uff_file_free(u);
}

static void expect_uff_error(const char *txt, size_t len, const char *needle, long line)
{
    hdd_uff_file *u = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_uff_read_buffer("bad.uff", txt, len, &u, &e), HDD_EPARSE);
    assert_null(u);
    if (!strstr(e.msg, needle)) print_message("message: %s\n", e.msg);
    assert_non_null(strstr(e.msg, needle));
    if (line) assert_int_equal(e.line, line);
}

static void test_uff_bad(void **state)
{
    (void)state;
    double x[4] = {0, 1, 2, 3}, re[4] = {1, 2, 3, 4}, im[4] = {4, 3, 2, 1};
    hdd_uff58 *r = NULL;
    hdd_error e0;
    hdd_error_clear(&e0);
    assert_int_equal(hdd_uff58_create(4, 3, &r, &e0), HDD_EINVAL); /* no such ordinate type */
    assert_null(r);
    assert_int_equal(hdd_uff58_create(4, HDD_UFF_COMPLEX_DOUBLE, &r, NULL), 0);
    r->func_type = 4;
    r->rsp_node = 1;
    r->rsp_dir = 3;
    r->dx = 1;
    memcpy(r->x, x, sizeof x);
    memcpy(r->re, re, sizeof re);
    memcpy(r->im, im, sizeof im);
    size_t len;
    char *a = write_mem(r, &len);
    /* truncated ASCII: cut in the values */
    expect_uff_error(a, len - 60, "truncated", 0);
    /* binary truncated */
    r->binary = 1;
    char *b = write_mem(r, &len);
    expect_uff_error(b, len - 40, "truncated", 0);
    free(b);
    /* unknown dataset, in record 2 at line 16 */
    char *c = malloc(len + 64);
    r->binary = 0;
    char *d = write_mem(r, &len);
    size_t l2 = (size_t)snprintf(c, len + 64, "%s    -1\n  9999\nfoo\n    -1\n", d);
    expect_uff_error(c, l2, "UFF record 2: unknown dataset 9999", 18);
    /* bad ordinate type */
    char *t = strstr(d, "         6         4");
    assert_non_null(t);
    t[9] = '3';
    expect_uff_error(d, len, "ordinate data type 3", 9);
    free(a);
    free(c);
    free(d);
    hdd_uff58_free(r);
    expect_uff_error("hello\n", 6, "not a Universal File Format file", 1);
}

/* ---- CSV input ---- */

static void write_file(const char *path, const char *txt)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(txt, f);
    fclose(f);
}

static void test_csv_input(void **state)
{
    (void)state;
    char path[] = "/tmp/hddyn_frf_csvXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    write_file(path, "# comment\ntime_s,F,3z,12-y\n0,1,2,3\n0.001,1,2,3\n0.002,1,2,3\n");
    hdd_frf_signals *s;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_signals_read(path, &s, &e), 0);
    assert_int_equal(s->nch, 3);
    assert_int_equal(s->ns, 3);
    assert_true(fabs(s->dt - 0.001) < 1e-15);
    assert_int_equal(s->has_dof[0], 0);
    assert_int_equal(s->has_dof[2], 1);
    assert_int_equal(s->dof[2].node, 12);
    assert_int_equal(s->dof[2].dir, -2);
    hdd_frf_signals_free(s);
    write_file(path, "time_s,F,3z\n0,1,2\n0.001,1,2\n0.002,1,2\n# c\n0.0035,1,2\n0.0045,1,2\n");
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_signals_read(path, &s, &e), HDD_EPARSE);
    assert_int_equal(e.line, 6);
    assert_non_null(strstr(e.msg, "not uniform"));
    write_file(path, "t,F\n0,1\n");
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_signals_read(path, &s, &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "time_s"));
    write_file(path, "time_s,F\n0,1\n1,x\n");
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_signals_read(path, &s, &e), HDD_EPARSE);
    assert_int_equal(e.line, 3);
    remove(path);
}

/* frf.csv records the exponential window's tau in a comment line before the header, and reads it back */
static void test_csv_frf_tau(void **state)
{
    (void)state;
    hdd_frf_set *a = NULL, *b = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_set_create(3, 1, 1, 0, &a, &e), 0);
    a->resp_name[0] = hdd_mem_strdup(&a->alloc, "3z");
    a->ref_name[0] = hdd_mem_strdup(&a->alloc, "1z");
    a->resp_has_dof[0] = a->ref_has_dof[0] = 1;
    a->resp_dof[0] = (hdd_dof){3, 3};
    a->ref_dof[0] = (hdd_dof){1, 3};
    for (size_t k = 0; k < 3; k++) {
        a->freq_hz[k] = (double)(k + 1);
        a->H[k] = 0.1 * (double)k - 0.3 * I;
        a->coh[k] = 1;
    }
    a->exp_tau_s = 0.123456789012345678;
    char path[] = "/tmp/hddyn_frf_tauXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(hdd_frf_write_csv(f, a), 0);
    fclose(f);
    assert_int_equal(hdd_frf_set_read(path, &b, &e), 0);
    assert_true(b->exp_tau_s == a->exp_tau_s);
    assert_true(b->H[2] == a->H[2]);
    hdd_frf_set_free(b);
    write_file(path, "# exp_window_tau_s=-1\nfreq_hz,H_3z_1z_re,H_3z_1z_im\n1,0,1\n");
    hdd_error_clear(&e);
    assert_int_equal(hdd_frf_set_read(path, &b, &e), HDD_EPARSE);
    assert_int_equal(e.line, 1);
    a->exp_tau_s = 0; /* no window: no comment line */
    f = fopen(path, "w");
    assert_int_equal(hdd_frf_write_csv(f, a), 0);
    fclose(f);
    f = fopen(path, "r");
    char line[64];
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_int_equal(strncmp(line, "freq_hz,", 8), 0);
    hdd_frf_set_free(a);
    remove(path);
}

static void test_dof_labels(void **state)
{
    (void)state;
    hdd_dof d;
    const char *ok[] = {"3z", "12y", "7-x", "5rz", "1RX", "2+y"};
    const int dir[] = {3, 2, -1, 6, 4, 2};
    for (int k = 0; k < 6; k++) {
        assert_int_equal(hdd_dof_parse(ok[k], &d), 0);
        assert_int_equal(d.dir, dir[k]);
    }
    char b[32];
    d.node = 7;
    d.dir = -1;
    hdd_dof_format(&d, b, sizeof b);
    assert_string_equal(b, "7-x");
    const char *bad[] = {"z3", "3", "3w", "0z", "-3z", "3zz", "", "3 z"};
    for (int k = 0; k < 8; k++)
        assert_int_equal(hdd_dof_parse(bad[k], &d), HDD_EPARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_periodic_random_exact),
        cmocka_unit_test(test_mimo_exact),
        cmocka_unit_test(test_impact_exact),
        cmocka_unit_test(test_random_noise_bracket),
        cmocka_unit_test(test_uff_roundtrip),
        cmocka_unit_test(test_uff_foreign_layout),
        cmocka_unit_test(test_uff_bad),
        cmocka_unit_test(test_csv_input),
        cmocka_unit_test(test_dof_labels),
        cmocka_unit_test(test_csv_frf_tau),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
