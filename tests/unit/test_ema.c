/* test_ema.c: identification (pLSCF poles, stabilisation and clustering, LSFD shapes) on FRFs
 * synthesised from known modal models: receptances of proportionally damped modes,
 *     H_oj(w) = sum_r phi_or phi_jr / (w_r^2 - w^2 + 2 i zeta_r w_r w),
 * with mass-normalised phi. Cases: well separated modes; two modes 0.8% apart (one and two
 * references); heavy (8%) and light (0.2%) damping; complex noise at 40, 30 and 20 dB SNR (the
 * error must fall as the noise falls); modes outside the fitted band (residuals); an
 * exponential window's damping (corrected); a model order that exceeds the data. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frf/frf_internal.h"
#include "hddyn/ema.h"

#define MAXM 8

typedef struct model {
    size_t nm, ndof;
    double f[MAXM], z[MAXM];
    double phi[MAXM * 16]; /* phi[d + ndof * r] */
} model;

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

/* smooth shapes: phi_dr = sin((r + 1) pi (d + 1) / (ndof + 1)) scaled (a string's modes) */
static void shapes(model *m, double scale)
{
    for (size_t r = 0; r < m->nm; r++)
        for (size_t d = 0; d < m->ndof; d++)
            m->phi[d + m->ndof * r] =
                scale * sin((double)(r + 1) * acos(-1.0) * (double)(d + 1) / (double)(m->ndof + 1));
}

/* FRF set of ndof responses (DOFs 1z..ndof z) on references at DOFs refs[] (1-based nodes),
 * lines df..fmax, complex noise of rms |H|_rms / snr per FRF (snr <= 0: none), extra damping
 * 1/tau (exponential window) when tau > 0. */
static hdd_frf_set *synth(const model *m, const int *refs, size_t nref, double df, double fmax, double snr, double tau,
                          unsigned long long seed)
{
    size_t nf = (size_t)floor(fmax / df + 1e-9);
    hdd_frf_set *f;
    assert_int_equal(hdd_frf_set_create(nf, m->ndof, nref, 0, &f, NULL), 0);
    const double tp = 2 * acos(-1.0);
    for (size_t k = 0; k < nf; k++)
        f->freq_hz[k] = df * (double)(k + 1);
    for (size_t o = 0; o < m->ndof; o++) {
        char b[32];
        snprintf(b, sizeof b, "%zuz", o + 1);
        f->resp_name[o] = hdd_mem_strdup(&f->alloc, b);
        f->resp_has_dof[o] = 1;
        f->resp_dof[o].node = (long)o + 1;
        f->resp_dof[o].dir = 3;
    }
    for (size_t j = 0; j < nref; j++) {
        char b[32];
        snprintf(b, sizeof b, "%dz", refs[j]);
        f->ref_name[j] = hdd_mem_strdup(&f->alloc, b);
        f->ref_has_dof[j] = 1;
        f->ref_dof[j].node = refs[j];
        f->ref_dof[j].dir = 3;
    }
    unsigned long long st = seed;
    for (size_t j = 0; j < nref; j++)
        for (size_t o = 0; o < m->ndof; o++) {
            double complex *h = f->H + nf * (o + m->ndof * j);
            double rms = 0;
            for (size_t k = 0; k < nf; k++) {
                double w = tp * f->freq_hz[k];
                double complex s = 0;
                for (size_t r = 0; r < m->nm; r++) {
                    double wr = tp * m->f[r];
                    double complex lam = -m->z[r] * wr + I * wr * sqrt(1 - m->z[r] * m->z[r]);
                    if (tau > 0) lam -= 1 / tau;
                    double complex R =
                        m->phi[o + m->ndof * r] * m->phi[(size_t)(refs[j] - 1) + m->ndof * r] / (2 * I * cimag(lam));
                    s += R / (I * w - lam) + conj(R) / (I * w - conj(lam));
                }
                h[k] = s;
                rms += creal(s * conj(s));
            }
            rms = sqrt(rms / (double)nf);
            if (snr > 0)
                for (size_t k = 0; k < nf; k++)
                    h[k] += rms / snr * (gauss(&st) + I * gauss(&st)) / sqrt(2.0);
        }
    hdd_mem_free(&f->alloc, f->coh);
    f->coh = NULL;
    return f;
}

typedef struct errs {
    double df, dz, mac, dmass; /* worst relative frequency, damping error, worst MAC, mass-normalised shape error */
    size_t found;
} errs;

/* Matches every true in-band mode to the nearest identified one. */
static errs compare(const model *m, const hdd_ema_result *r, double flo, double fhi, int verbose)
{
    errs e = {0, 0, 1, 0, 0};
    for (size_t t = 0; t < m->nm; t++) {
        if (m->f[t] < flo || m->f[t] > fhi) continue;
        size_t best = 0;
        for (size_t k = 1; k < r->nmodes; k++)
            if (fabs(r->freq_hz[k] - m->f[t]) < fabs(r->freq_hz[best] - m->f[t])) best = k;
        assert_true(r->nmodes > 0);
        double df = fabs(r->freq_hz[best] / m->f[t] - 1), dz = fabs(r->damping[best] / m->z[t] - 1);
        double complex s = 0;
        double na = 0, nb = 0, dm = 0, nn = 0;
        for (size_t d = 0; d < m->ndof; d++) {
            double complex p = r->shape[d + r->ndof * best];
            double q = m->phi[d + m->ndof * t];
            s += conj(p) * q;
            na += creal(p * conj(p));
            nb += q * q;
        }
        double mac = creal(s * conj(s)) / (na * nb);
        /* mass-normalised: compare with the sign fixed by the largest component */
        double sg = creal(s) < 0 ? -1 : 1;
        for (size_t d = 0; d < m->ndof; d++) {
            double complex p = r->shape[d + r->ndof * best];
            double q = m->phi[d + m->ndof * t];
            dm += creal((sg * p - q) * conj(sg * p - q));
            nn += q * q;
        }
        dm = sqrt(dm / nn);
        if (verbose)
            print_message("  mode %.4g Hz zeta %.4g: found %.6g Hz zeta %.6g (df %.2e, dzeta %.2e, MAC %.6f, |dphi| "
                          "%.2e, cluster %zu)\n",
                          m->f[t], m->z[t], r->freq_hz[best], r->damping[best], df, dz, mac, dm, r->cluster_size[best]);
        if (df > e.df) e.df = df;
        if (dz > e.dz) e.dz = dz;
        if (mac < e.mac) e.mac = mac;
        if (dm > e.dmass) e.dmass = dm;
        e.found++;
    }
    return e;
}

static hdd_ema_result *run(const hdd_frf_set *f, const hdd_ema_options *o)
{
    hdd_ema_result *r = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_ema_identify(f, o, &r, &e);
    if (rc) print_message("identify: %s\n", e.msg);
    assert_int_equal(rc, 0);
    return r;
}

static void test_well_separated(void **state)
{
    (void)state;
    model m = {3, 8, {18, 41, 77}, {0.012, 0.02, 0.015}, {0}};
    shapes(&m, 0.5);
    int refs[1] = {2};
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    const double snrs[4] = {0, 1000, 100, 31.6}; /* none, 60, 40, 30 dB */
    for (int s = 0; s < 4; s++) {
        hdd_frf_set *f = synth(&m, refs, 1, 0.1, 100, snrs[s], 0, 11);
        hdd_ema_result *r = run(f, &o);
        print_message("well separated, SNR %s%g: %zu modes\n", snrs[s] > 0 ? "" : "inf ", snrs[s], r->nmodes);
        errs e = compare(&m, r, 0, 100, 1);
        assert_int_equal(r->nmodes, 3);
        assert_int_equal(r->mass_normalised, 1);
        assert_true(e.df < 1e-3);
        assert_true(e.dz < 0.05);
        assert_true(e.mac > 0.99);
        if (snrs[s] == 0) { /* exact data: the medians over orders agree to 1e-7 and better */
            assert_true(e.df < 1e-7 && e.dz < 1e-6 && e.mac > 1 - 1e-10 && e.dmass < 1e-5);
        } else
            assert_true(e.dmass < 0.05);
        /* synthesis against the data */
        for (size_t q = 0; q < f->nresp; q++)
            assert_true(r->frac[q] > (snrs[s] > 0 ? 0.99 : 1 - 1e-10));
        hdd_ema_result_free(r);
        hdd_frf_set_free(f);
    }
}

/* two modes 0.8% apart with orthogonal shapes */
static void test_close_modes(void **state)
{
    (void)state;
    model m = {3, 8, {30, 50, 50.4}, {0.01, 0.005, 0.005}, {0}};
    shapes(&m, 0.4);
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    int refs2[2] = {2, 5}, refs1[1] = {2};
    for (int nr = 1; nr <= 2; nr++) {
        hdd_frf_set *f = synth(&m, nr == 2 ? refs2 : refs1, (size_t)nr, 0.05, 80, 300, 0, 5);
        hdd_ema_result *r = run(f, &o);
        print_message("close modes (0.8%% apart), %d reference%s, SNR 50 dB: %zu modes\n", nr, nr > 1 ? "s" : "",
                      r->nmodes);
        errs e = compare(&m, r, 0, 80, 1);
        assert_int_equal(r->nmodes, 3);
        assert_true(e.df < 1e-3);
        assert_true(e.dz < 0.05);
        assert_true(e.mac > 0.99);
        hdd_ema_result_free(r);
        hdd_frf_set_free(f);
    }
}

static void test_damping_extremes(void **state)
{
    (void)state;
    model m = {3, 6, {15, 40, 70}, {0.08, 0.002, 0.03}, {0}};
    shapes(&m, 1.0);
    int refs[1] = {1};
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    hdd_frf_set *f = synth(&m, refs, 1, 0.02, 100, 300, 0, 3);
    hdd_ema_result *r = run(f, &o);
    print_message("heavy (8%%) and light (0.2%%) damping, SNR 50 dB: %zu modes\n", r->nmodes);
    errs e = compare(&m, r, 0, 100, 1);
    assert_int_equal(r->nmodes, 3);
    assert_true(e.df < 1e-3 && e.dz < 0.05 && e.mac > 0.99);
    hdd_ema_result_free(r);
    hdd_frf_set_free(f);
}

/* the error falls as the noise falls (mean over 4 noise realisations) */
static void test_noise_levels(void **state)
{
    (void)state;
    model m = {4, 10, {12, 33, 51, 88}, {0.02, 0.01, 0.015, 0.01}, {0}};
    shapes(&m, 0.7);
    int refs[2] = {1, 4};
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    const double snr_db[4] = {20, 30, 40, 60};
    double prev_f = HUGE_VAL, prev_z = HUGE_VAL, prev_m = HUGE_VAL;
    for (int s = 0; s < 4; s++) {
        double ef = 0, ez = 0, em = 0;
        for (unsigned long long seed = 1; seed <= 4; seed++) {
            hdd_frf_set *f = synth(&m, refs, 2, 0.1, 100, pow(10, snr_db[s] / 20), 0, seed * 7919);
            hdd_ema_result *r = run(f, &o);
            errs e = compare(&m, r, 0, 100, 0);
            assert_int_equal(e.found, 4);
            ef += e.df / 4;
            ez += e.dz / 4;
            em += (1 - e.mac) / 4;
            hdd_ema_result_free(r);
            hdd_frf_set_free(f);
        }
        print_message("SNR %g dB: mean worst |df|/f %.3e, |dzeta|/zeta %.3e, 1 - MAC %.3e\n", snr_db[s], ef, ez, em);
        assert_true(ef < 1e-3 && ez < 0.05);
        if (snr_db[s] >= 30) assert_true(em < 0.01);
        assert_true(ef < prev_f && ez < prev_z && em < prev_m);
        prev_f = ef;
        prev_z = ez;
        prev_m = em;
    }
}

/* modes below and above the fitted band 20-70 Hz: the residual terms take them */
static void test_out_of_band(void **state)
{
    (void)state;
    model m = {4, 8, {6, 31, 52, 140}, {0.02, 0.01, 0.012, 0.02}, {0}};
    shapes(&m, 0.5);
    int refs[1] = {2};
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    o.fmin_hz = 20;
    o.fmax_hz = 70;
    hdd_frf_set *f = synth(&m, refs, 1, 0.05, 200, 300, 0, 9);
    hdd_ema_result *r = run(f, &o);
    print_message("out-of-band modes at 6 and 140 Hz, band 20-70 Hz: %zu modes\n", r->nmodes);
    errs e = compare(&m, r, 20, 70, 1);
    assert_int_equal(r->nmodes, 2);
    assert_true(e.df < 1e-3 && e.dz < 0.05 && e.mac > 0.99);
    for (size_t q = 0; q < f->nresp; q++)
        assert_true(r->frac[q] > 0.99);
    /* without residuals the synthesis is worse */
    o.residuals = 0;
    hdd_ema_result *r0 = run(f, &o);
    double with = 0, without = 0;
    for (size_t q = 0; q < f->nresp; q++) {
        with += r->rel_error[q];
        without += r0->rel_error[q];
    }
    print_message("  mean synthesis error with residuals %.3e, without %.3e\n", with / 8, without / 8);
    assert_true(with < 0.5 * without);
    hdd_ema_result_free(r0);
    hdd_ema_result_free(r);
    hdd_frf_set_free(f);
}

/* exponential window: damping raised by 1/(tau w); corrected */
static void test_exp_window_and_real_modes(void **state)
{
    (void)state;
    model m = {3, 6, {20, 45, 72}, {0.004, 0.006, 0.005}, {0}};
    shapes(&m, 0.8);
    int refs[1] = {1};
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    hdd_frf_set *f = synth(&m, refs, 1, 0.05, 100, 0, 0.5, 1);
    o.exp_tau_s = 0.5;
    hdd_ema_result *r = run(f, &o);
    errs e = compare(&m, r, 0, 100, 1);
    print_message("exponential window tau 0.5 s corrected: worst dzeta %.2e\n", e.dz);
    assert_true(e.dz < 1e-4 && e.df < 1e-6);
    hdd_ema_result_free(r);
    /* real (normal) modes on normal-mode data: shapes real */
    o.real_modes = 1;
    r = run(f, &o);
    double im = 0, re = 0;
    for (size_t q = 0; q < r->ndof * r->nmodes; q++) {
        im += fabs(cimag(r->shape[q]));
        re += fabs(creal(r->shape[q]));
    }
    e = compare(&m, r, 0, 100, 0);
    print_message("real modes: sum |Im phi| / sum |Re phi| = %.2e, worst MAC %.8f\n", im / re, e.mac);
    assert_true(im / re < 1e-12);
    assert_true(e.mac > 1 - 1e-8);
    hdd_ema_result_free(r);
    hdd_frf_set_free(f);
}

static void test_bad_options(void **state)
{
    (void)state;
    model m = {1, 3, {20}, {0.01}, {0}};
    shapes(&m, 1);
    int refs[1] = {1};
    hdd_frf_set *f = synth(&m, refs, 1, 1, 30, 0, 0, 1);
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    hdd_ema_result *r = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    o.order_max = 40; /* 30 lines */
    assert_int_equal(hdd_ema_identify(f, &o, &r, &e), HDD_ELIMIT);
    assert_non_null(strstr(e.msg, "exceeds the data"));
    o.order_max = 10;
    o.order_min = 12;
    assert_int_equal(hdd_ema_identify(f, &o, &r, &e), HDD_EINVAL);
    o.order_min = 2;
    double bands[2] = {50, 60};
    o.bands_hz = bands;
    o.nbands = 1;
    hdd_error_clear(&e);
    assert_int_equal(hdd_ema_identify(f, &o, &r, &e), HDD_ENOCONV);
    assert_non_null(strstr(e.msg, "50-60 Hz"));
    assert_null(r);
    hdd_frf_set_free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_well_separated),   cmocka_unit_test(test_close_modes),
        cmocka_unit_test(test_damping_extremes), cmocka_unit_test(test_noise_levels),
        cmocka_unit_test(test_out_of_band),      cmocka_unit_test(test_exp_window_and_real_modes),
        cmocka_unit_test(test_bad_options),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
