/* test_actuator_exact.c: the propagators of the clearance actuator.
 *  - R = 0 against the closed-form solution of the linear system (eigendecomposition by
 *    LAPACK dgeev, complex arithmetic: independent of the matrix exponential);
 *  - exact does not depend on dt (1e-3 against 1e-4 and 1e-2 with sub-steps, 1e-10 at common
 *    times) at R = 1e-2, and locates every transition on its boundary to roundoff;
 *  - thesis and rkgill converge to exact with their orders (1 and 4 at R = 0); cvode agrees
 *    with exact within its tolerance;
 *  - a constructed grazing (Y_p touches R and turns back inside one step) is found;
 *  - the linear-regime energy balance; Poincare samples; no allocation in execute; two
 *    threads on one plan give the serial result; the chattering bound; the classification
 *    of the thesis's clearances. */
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

#include "hddyn/actuator.h"
#include "support/tag_alloc.h"

#define TWO_PI 6.283185307179586

extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);
extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b, const int *ldb,
                   int *info);

typedef struct run {
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    const hdd_actuator_result *r;
} run;

static int run_case(run *x, double R, hdd_actuator_method m, double dt, double revs, hdd_error *err)
{
    hdd_actuator_params p;
    hdd_actuator_options o;
    hdd_actuator_params_default(&p);
    hdd_actuator_options_default(&o);
    p.nd.R = R;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_NONDIM, NULL), 0);
    o.method = m;
    o.dt = dt;
    o.revolutions = revs;
    o.steady_revs = fmin(o.steady_revs, revs); /* the window must lie in the run */
    o.rtol = 1e-12;
    o.atol = 1e-14;
    memset(x, 0, sizeof *x);
    int rc = hdd_actuator_plan_create(&p, &o, &x->pl, err);
    if (!rc) rc = hdd_actuator_work_create(x->pl, &x->w, err);
    if (!rc) rc = hdd_actuator_execute(x->pl, x->w, NULL, NULL, err);
    if (!rc) x->r = hdd_actuator_work_result(x->w);
    return rc;
}

static void run_free(run *x)
{
    hdd_actuator_work_free(x->w);
    hdd_actuator_plan_free(x->pl);
}

/* max over common output times of |Yp| and |Eh| differences; b's step divides a's */
static double hist_diff(const hdd_actuator_result *a, const hdd_actuator_result *b)
{
    size_t stride = (b->nhistory - 1) / (a->nhistory - 1);
    double m = 0;
    for (size_t i = 0; i < a->nhistory; i++) {
        const double *ra = a->history + 8 * i, *rb = b->history + 8 * i * stride;
        assert_true(fabs(ra[0] - rb[0]) < 1e-12);
        m = fmax(m, fmax(fabs(ra[1] - rb[1]), fabs(ra[2] - rb[2])));
    }
    return m;
}

/* hist_diff(x, y) below tol (each caller states why), with the same number of transitions */
static void assert_same_history(const run *x, const run *y, double tol, const char *what)
{
    double d = hist_diff(x->r, y->r);
    printf("%s: max |dYp|, |dEh| = %.3g over %zu events\n", what, d, x->r->summary.events);
    assert_true(d < tol);
    assert_int_equal(x->r->summary.events, y->r->summary.events);
}

/* Closed form at R = 0: z(t) = V exp(L t) V^-1 (z0 - zp(0)) + zp(t), with the particular
 * solution zp = -A^-1 fs S + P (sin, cos), P from A P - P Srot = -[fsin fcos]. */
static void test_closed_form_R0(void **state)
{
    (void)state;
    run x;
    assert_int_equal(run_case(&x, 0.0, HDD_ACTUATOR_EXACT, 1e-3, 3.0, NULL), 0);
    hdd_actuator_regime rg;
    assert_int_equal(hdd_actuator_regime_get(hdd_actuator_plan_params(x.pl), 1, &rg, NULL), 0);
    const double S = 10.0;
    /* constant part */
    double Ac[16], zc[4];
    memcpy(Ac, rg.A, sizeof Ac);
    for (int i = 0; i < 4; i++) zc[i] = -(rg.f0[i] + S * rg.fs[i]);
    int n4 = 4, one = 1, ipiv[8], info;
    dgesv_(&n4, &one, Ac, &n4, ipiv, zc, &n4, &info);
    assert_int_equal(info, 0);
    /* harmonic part: zp = Ps sin + Pc cos with A Ps + 2pi Pc = -fsin... from d/dt:
     * 2pi Ps cos - 2pi Pc sin = A (Ps sin + Pc cos) + fsin sin + fcos cos */
    double K[64] = {0}, rhs[8];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            K[i + 8 * j] = rg.A[i + 4 * j];           /* sin row: A Ps + 2pi Pc = -fsin */
            K[(4 + i) + 8 * (4 + j)] = rg.A[i + 4 * j]; /* cos row: A Pc - 2pi Ps = -fcos */
        }
    for (int i = 0; i < 4; i++) {
        K[i + 8 * (4 + i)] += TWO_PI;
        K[(4 + i) + 8 * i] -= TWO_PI;
        rhs[i] = -rg.fsin[i];
        rhs[4 + i] = -rg.fcos[i];
    }
    int n8 = 8;
    dgesv_(&n8, &one, K, &n8, ipiv, rhs, &n8, &info);
    assert_int_equal(info, 0);
    /* eigendecomposition */
    double a[16], wr[4], wi[4], vr[16], work[64], dummy[1];
    memcpy(a, rg.A, sizeof a);
    int lwork = 64;
    dgeev_("N", "V", &n4, a, &n4, wr, wi, dummy, &one, vr, &n4, work, &lwork, &info);
    assert_int_equal(info, 0);
    double complex V[16], lam[4];
    for (int j = 0; j < 4; j++) {
        lam[j] = wr[j] + I * wi[j];
        for (int i = 0; i < 4; i++) {
            if (wi[j] == 0) V[i + 4 * j] = vr[i + 4 * j];
            else if (wi[j] > 0) V[i + 4 * j] = vr[i + 4 * j] + I * vr[i + 4 * (j + 1)];
            else V[i + 4 * j] = vr[i + 4 * (j - 1)] - I * vr[i + 4 * j];
        }
    }
    /* c = V^-1 (z0 - zp(0)), z0 = 0: complex Gaussian elimination with partial pivoting */
    double complex M[16], c[4];
    memcpy(M, V, sizeof M);
    for (int i = 0; i < 4; i++) c[i] = -(zc[i] + rhs[4 + i]);
    for (int k = 0; k < 4; k++) {
        int piv = k;
        for (int i = k + 1; i < 4; i++)
            if (cabs(M[i + 4 * k]) > cabs(M[piv + 4 * k])) piv = i;
        for (int j = 0; j < 4; j++) {
            double complex t = M[k + 4 * j];
            M[k + 4 * j] = M[piv + 4 * j];
            M[piv + 4 * j] = t;
        }
        double complex t = c[k];
        c[k] = c[piv];
        c[piv] = t;
        for (int i = k + 1; i < 4; i++) {
            double complex f = M[i + 4 * k] / M[k + 4 * k];
            for (int j = k; j < 4; j++) M[i + 4 * j] -= f * M[k + 4 * j];
            c[i] -= f * c[k];
        }
    }
    for (int k = 3; k >= 0; k--) {
        for (int j = k + 1; j < 4; j++) c[k] -= M[k + 4 * j] * c[j];
        c[k] /= M[k + 4 * k];
    }
    double worst = 0, zmax[4] = {0, 0, 0, 0}, emax[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < x.r->nhistory; i++) {
        const double *row = x.r->history + 8 * i;
        double t = row[0], z[4];
        for (int q = 0; q < 4; q++) {
            double complex v = 0;
            for (int j = 0; j < 4; j++) v += V[q + 4 * j] * cexp(lam[j] * t) * c[j];
            z[q] = creal(v) + zc[q] + rhs[q] * sin(TWO_PI * t) + rhs[4 + q] * cos(TWO_PI * t);
        }
        for (int q = 0; q < 4; q++) {
            emax[q] = fmax(emax[q], fabs(row[3 + q] - z[q]));
            zmax[q] = fmax(zmax[q], fabs(z[q]));
        }
    }
    for (int q = 0; q < 4; q++) {
        printf("  z%d: max |error| %.3g, max |z| %.3g\n", q + 1, emax[q], zmax[q]);
        worst = fmax(worst, emax[q] / zmax[q]);
    }
    /* both sides are exact up to roundoff amplified by the eigenvector condition (~1e3) */
    printf("R = 0 closed form: max state error relative to each component's range %.3g\n", worst);
    assert_true(worst < 1e-11);
    assert_int_equal(x.r->summary.events, 0);
    assert_int_equal(x.r->summary.vibration_type, HDD_ACTUATOR_SINUSOIDAL);
    assert_true(fabs(x.r->summary.contact_fraction - 1.0) == 0.0);
    run_free(&x);
}

static void test_dt_independence(void **state)
{
    (void)state;
    run a, b;
    assert_int_equal(run_case(&a, 1e-2, HDD_ACTUATOR_EXACT, 1e-3, 10.0, NULL), 0);
    assert_int_equal(run_case(&b, 1e-2, HDD_ACTUATOR_EXACT, 1e-4, 10.0, NULL), 0);
    assert_same_history(&a, &b, 1e-10, "exact dt 1e-3 vs 1e-4 at R = 1e-2");
    /* event times are as well determined as Y_p / |dY_p/dtau| allows */
    for (size_t k = 0; k < a.r->nevents; k++)
        assert_true(fabs(a.r->events[k].tau - b.r->events[k].tau) * fabs(a.r->events[k].impact_velocity) < 1e-10);
    /* every transition is located on its boundary to roundoff: Y_p = +-R with |z| ~ 10 (the
     * seek), so 1e-14 is ~50 ulp of the state; a located time off by dtau would miss by
     * |dY_p/dtau| dtau, ~1e-13 for dtau = 1e-13 */
    const hdd_actuator_params *p = hdd_actuator_plan_params(a.pl);
    double miss = 0;
    for (size_t k = 0; k < a.r->nevents; k++) {
        const hdd_actuator_event *e = &a.r->events[k];
        miss = fmax(miss, fabs(hdd_actuator_Yp(p, e->z) - e->side * p->nd.R));
        /* onsets move into contact, separations out of it */
        assert_true(e->side * e->impact_velocity * (e->kind == HDD_ACTUATOR_ONSET ? 1 : -1) > 0);
    }
    printf("largest |Y_p - s R| at the %zu located transitions: %.3g\n", a.r->nevents, miss);
    assert_true(miss < 1e-14);
    /* dt = 1e-2 takes four sub-steps per output step (ceil(rho dt / 0.5) = 4): the same solution at
     * the common times, the same transitions */
    run c;
    assert_int_equal(run_case(&c, 1e-2, HDD_ACTUATOR_EXACT, 1e-2, 10.0, NULL), 0);
    assert_same_history(&c, &a, 1e-10, "exact dt 1e-2 (4 sub-steps) vs 1e-3 at R = 1e-2");
    run_free(&c);
    run_free(&a);
    run_free(&b);
}

/* observed order log2(e(2h) / e(h)) against exact, errors at common output times */
static void orders(double R, hdd_actuator_method m, double revs, double *order, double *efine)
{
    run ref;
    assert_int_equal(run_case(&ref, R, HDD_ACTUATOR_EXACT, 1e-3, revs, NULL), 0);
    const double dts[3] = {1.0 / 2000, 1.0 / 4000, 1.0 / 8000};
    double e[3];
    for (int k = 0; k < 3; k++) {
        run x;
        assert_int_equal(run_case(&x, R, m, dts[k], revs, NULL), 0);
        e[k] = hist_diff(ref.r, x.r);
        run_free(&x);
    }
    *order = 0.5 * log2(e[0] / e[2]);
    *efine = e[2];
    printf("%s at R = %g: errors %.3g %.3g %.3g at dt = 1/2000..1/8000, observed orders %.2f, %.2f (overall %.2f)\n",
           m == HDD_ACTUATOR_THESIS ? "thesis" : "rkgill", R, e[0], e[1], e[2], log2(e[0] / e[1]), log2(e[1] / e[2]),
           *order);
    run_free(&ref);
}

static void test_convergence(void **state)
{
    (void)state;
    double p, e;
    orders(0.0, HDD_ACTUATOR_RKGILL, 2.0, &p, &e);
    assert_true(p > 3.7 && p < 4.3); /* fourth order on the smooth (R = 0) problem */
    orders(0.0, HDD_ACTUATOR_THESIS, 2.0, &p, &e);
    assert_true(p > 0.9 && p < 1.1); /* B held at t_i: first order */
    orders(1e-2, HDD_ACTUATOR_RKGILL, 2.0, &p, &e);
    assert_true(p > 0.9); /* events between steps cost order; it still converges */
    orders(1e-2, HDD_ACTUATOR_THESIS, 2.0, &p, &e);
    assert_true(p > 0.8);
}

static void test_cvode_agrees(void **state)
{
    (void)state;
    run a, b;
    assert_int_equal(run_case(&a, 1e-2, HDD_ACTUATOR_EXACT, 1e-3, 10.0, NULL), 0);
    assert_int_equal(run_case(&b, 1e-2, HDD_ACTUATOR_CVODE, 1e-3, 10.0, NULL), 0);
    /* CVODE's global error over ~540 re-initialisations at rtol 1e-12 measured 6e-10; 1e-8 allows
     * the growth of local errors without hiding a wrong model (those differ by >1e-4) */
    assert_same_history(&a, &b, 1e-8, "cvode (rtol 1e-12) vs exact at R = 1e-2");
    run_free(&a);
    run_free(&b);
}

/* Grazing: free flight from rest (R huge) gives a local maximum Y* of Y_p inside a coarse
 * step; with R just below Y* the bearing touches and leaves within that step. */
static void test_grazing(void **state)
{
    (void)state;
    run f;
    assert_int_equal(run_case(&f, 1e3, HDD_ACTUATOR_EXACT, 1e-5, 0.5, NULL), 0);
    size_t imax = 0;
    for (size_t i = 1; i + 1 < f.r->nhistory; i++) {
        const double *r0 = f.r->history + 8 * (i - 1), *r1 = r0 + 8, *r2 = r1 + 8;
        if (r1[1] > r0[1] && r1[1] >= r2[1] && r1[1] > 0) {
            imax = i;
            break;
        }
    }
    assert_true(imax > 0);
    const double tstar = f.r->history[8 * imax], ystar = f.r->history[8 * imax + 1];
    run_free(&f);
    /* the coarse step dt = 1e-3 containing tstar must not start or end within 1e-4 of it */
    double frac = fmod(tstar, 1e-3) / 1e-3;
    assert_true(frac > 0.1 && frac < 0.9);
    const double delta = 1e-9 * ystar; /* sampled max is within (1e-5)^2 |Y''| / 2 of the true one */
    hdd_actuator_params p;
    hdd_actuator_options o;
    hdd_actuator_params_default(&p);
    hdd_actuator_options_default(&o);
    p.nd.R = ystar - delta;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_NONDIM, NULL), 0);
    o.revolutions = floor(tstar / 1e-3) * 1e-3 + 2e-3;
    o.steady_revs = o.revolutions;
    o.reference = 0;
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), 0);
    assert_int_equal(hdd_actuator_work_create(pl, &w, NULL), 0);
    assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, NULL), 0);
    const hdd_actuator_result *r = hdd_actuator_work_result(w);
    assert_int_equal(r->summary.events, 2);
    assert_int_equal(r->summary.grazings, 1);
    const hdd_actuator_event *e = r->events;
    assert_int_equal(e[0].kind, HDD_ACTUATOR_ONSET);
    assert_int_equal(e[1].kind, HDD_ACTUATOR_SEPARATION);
    assert_int_equal(e[0].side, 1);
    assert_true(floor(e[0].tau / 1e-3) == floor(e[1].tau / 1e-3)); /* inside one output step */
    assert_true(e[0].tau < tstar + 1e-5 && e[1].tau > tstar - 1e-5);
    for (int k = 0; k < 2; k++) {
        double y = hdd_actuator_Yp(&p, e[k].z);
        assert_true(fabs(y - p.nd.R) < 1e-15 * 10); /* located to roundoff */
    }
    assert_true(e[0].impact_velocity > 0 && e[1].impact_velocity < 0);
    /* the chattering bound: one transition per step allowed -> reported failure */
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
    o.max_events_per_step = 1;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), 0);
    assert_int_equal(hdd_actuator_work_create(pl, &w, NULL), 0);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, &err), HDD_ENOCONV);
    assert_non_null(strstr(err.msg, "chattering"));
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
    /* and with R just above the maximum: no contact */
    p.nd.R = ystar * (1 + 1e-6);
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_NONDIM, NULL), 0);
    o.max_events_per_step = 64;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), 0);
    assert_int_equal(hdd_actuator_work_create(pl, &w, NULL), 0);
    assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, NULL), 0);
    assert_int_equal(hdd_actuator_work_result(w)->summary.events, 0);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
}

/* d/dtau [ (z2^2 + alpha z4^2)/2 + delta Omega1^2 (Y_p - side R)^2 / 2 ]
 *   = -delta eta1 Y_p'^2 + F_m (z2 + L3 z4)   in each linear regime (docs/theory.md 3.6),
 * integrated by composite Simpson over the history (error ~ (rho dt)^4). */
static double energy(const hdd_actuator_params *p, const double *z, int side)
{
    double y = z[0] + p->nd.L2 * z[2];
    double e = 0.5 * (z[1] * z[1] + p->nd.alpha * z[3] * z[3]);
    if (side) e += 0.5 * p->nd.Omega1 * p->nd.Omega1 * (y - side * p->nd.R) * (y - side * p->nd.R);
    return e;
}

static double power(const hdd_actuator_params *p, double tau, const double *z, int side)
{
    double dz[4];
    hdd_actuator_field(p, side, tau, z, dz);
    /* recover F and F_m from the field: dz2 = F + Fm, alpha dz4 = L2 F + L3 Fm */
    double Fm = (p->nd.alpha * dz[3] - p->nd.L2 * dz[1]) / (p->nd.L3 - p->nd.L2);
    double yd = z[1] + p->nd.L2 * z[3];
    double diss = side ? p->nd.eta1 * yd * yd : 0.0;
    return -diss + Fm * (z[1] + p->nd.L3 * z[3]);
}

static void energy_case(double R)
{
    run x;
    assert_int_equal(run_case(&x, R, HDD_ACTUATOR_EXACT, 1e-4, 1.0, NULL), 0);
    const hdd_actuator_params *p = hdd_actuator_plan_params(x.pl);
    assert_int_equal(x.r->summary.events, 0);
    size_t n = x.r->nhistory - 1; /* even */
    double integral = 0, scale = 0;
    for (size_t i = 0; i <= n; i++) {
        const double *row = x.r->history + 8 * i;
        double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        double P = power(p, row[0] + (i == 0 ? 1e-15 : 0), row + 3, (int)row[7]);
        integral += wgt * P;
        scale += fabs(P) * wgt;
    }
    const double h = 1e-4;
    integral *= h / 3;
    scale *= h / 3;
    const double *r0 = x.r->history, *r1 = x.r->history + 8 * n;
    double dE = energy(p, r1 + 3, (int)r1[7]) - energy(p, r0 + 3, (int)r0[7]);
    printf("energy balance R = %g: dE = %.12g, int P = %.12g, relative residual %.3g\n", R, dE, integral,
           fabs(dE - integral) / scale);
    assert_true(fabs(dE - integral) < 1e-8 * scale);
    run_free(&x);
}

static void test_energy(void **state)
{
    (void)state;
    energy_case(0.0); /* always in contact */
    energy_case(1e3); /* always free */
}

static void test_samples_and_threads(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_options o;
    hdd_actuator_params_default(&p);
    hdd_actuator_options_default(&o);
    o.sample_every = 1000;
    o.sample_offset = 0;
    hdd_actuator_plan *pl;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), 0);
    hdd_actuator_work *w[3];
    for (int k = 0; k < 3; k++) assert_int_equal(hdd_actuator_work_create(pl, &w[k], NULL), 0);
    assert_int_equal(hdd_actuator_execute(pl, w[0], NULL, NULL, NULL), 0);
    int rc[2] = {-1, -1};
#pragma omp parallel for num_threads(2)
    for (int k = 0; k < 2; k++) rc[k] = hdd_actuator_execute(pl, w[k + 1], NULL, NULL, NULL);
    assert_int_equal(rc[0], 0);
    assert_int_equal(rc[1], 0);
    const hdd_actuator_result *r0 = hdd_actuator_work_result(w[0]);
    assert_int_equal(r0->nsamples, 11);
    for (size_t s = 0; s < r0->nsamples; s++) {
        const double *row = r0->samples + 6 * s, *h = r0->history + 8 * 1000 * s;
        assert_true(row[0] == h[0] && fabs(row[0] - (double)s) < 1e-12);
        for (int q = 0; q < 4; q++) assert_true(row[1 + q] == h[3 + q]);
    }
    for (int k = 1; k < 3; k++) {
        const hdd_actuator_result *r = hdd_actuator_work_result(w[k]);
        assert_int_equal(r->nhistory, r0->nhistory);
        assert_memory_equal(r->history, r0->history, r0->nhistory * 8 * sizeof(double));
        assert_int_equal(r->summary.events, r0->summary.events);
    }
    /* restart from a Poincare sample reproduces the rest of the run */
    hdd_actuator_start st = {.tau0 = 5.0};
    memcpy(st.z, r0->samples + 6 * 5 + 1, sizeof st.z);
    assert_int_equal(hdd_actuator_execute(pl, w[1], &st, NULL, NULL), 0);
    const hdd_actuator_result *r1 = hdd_actuator_work_result(w[1]);
    for (size_t i = 0; i <= 5000; i++) {
        const double *a = r0->history + 8 * (5000 + i), *b = r1->history + 8 * i;
        assert_true(fabs(a[0] - b[0]) < 1e-12);
        assert_true(fabs(a[1] - b[1]) < 1e-12 && fabs(a[2] - b[2]) < 1e-12);
    }
    for (int k = 0; k < 3; k++) hdd_actuator_work_free(w[k]);
    hdd_actuator_plan_free(pl);
}

/* execute allocates nothing: the plan and workspace are made under a checking allocator A
 * (the context they record), the run is given a context of A too, and of a second allocator B
 * for the R = 0 reference's sub-context; neither counts a new block during the run */
static void test_no_alloc(void **state)
{
    (void)state;
    const hdd_actuator_method ms[3] = {HDD_ACTUATOR_EXACT, HDD_ACTUATOR_THESIS, HDD_ACTUATOR_RKGILL};
    for (int k = 0; k < 3; k++) {
        tag_three al;
        tag_three_init(&al);
        hdd_actuator_params p;
        hdd_actuator_options o;
        hdd_actuator_params_default(&p);
        hdd_actuator_options_default(&o);
        o.method = ms[k];
        o.revolutions = 2;
        o.steady_revs = 2;
        hdd_actuator_plan *pl;
        hdd_actuator_work *w;
        assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, &al.ea), 0);
        assert_int_equal(hdd_actuator_work_create(pl, &w, &al.ea), 0);
        long before = atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc);
        assert_true(before > 0); /* the counter sees the plan's and workspace's blocks */
        assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, &al.ea), 0);
        assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, &al.eb), 0);
        assert_true(hdd_actuator_work_result(w)->summary.events > 0);
        assert_int_equal(atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc), before);
        assert_int_equal(atomic_load(&al.B.nalloc) + atomic_load(&al.B.nrealloc), 0);
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(pl);
        assert_int_equal(atomic_load(&al.A.live), 0);
    }
}

/* Section 2.4.1 with one seek: R = 0 sinusoidal, 1e-4 and 1e-3 fundamental impact,
 * 1e-2 and 1e-1 high-frequency impact (docs/theory.md 3.5). */
static void test_classification(void **state)
{
    (void)state;
    const double Rs[5] = {0, 1e-4, 1e-3, 1e-2, 1e-1};
    const hdd_actuator_vibration want[5] = {HDD_ACTUATOR_SINUSOIDAL, HDD_ACTUATOR_FUNDAMENTAL_IMPACT,
                                            HDD_ACTUATOR_FUNDAMENTAL_IMPACT, HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT,
                                            HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT};
    for (int k = 0; k < 5; k++) {
        run x;
        assert_int_equal(run_case(&x, Rs[k], HDD_ACTUATOR_EXACT, 1e-3, 10.0, NULL), 0);
        const hdd_actuator_summary *s = &x.r->summary;
        printf("R = %g: %s, eh_amplification %.4f, impacts/rev %.2f, contact fraction %.3f\n", Rs[k],
               hdd_actuator_vibration_name(s->vibration_type), s->eh_amplification, s->impacts_per_rev,
               s->contact_fraction);
        assert_int_equal(s->vibration_type, want[k]);
        /* the public classifier on the summary gives the same, and a caller-given reference
         * (a sweep over R) replaces the R = 0 run with identical results */
        hdd_actuator_summary c = *s;
        c.vibration_type = (hdd_actuator_vibration)-1;
        hdd_actuator_classify(hdd_actuator_plan_options(x.pl), s->ref_max_abs_Eh, &c);
        assert_int_equal(c.vibration_type, want[k]);
        assert_true(c.eh_amplification == s->eh_amplification);
        if (Rs[k] > 0) {
            hdd_actuator_options o = *hdd_actuator_plan_options(x.pl);
            o.reference_max_abs_Eh = s->ref_max_abs_Eh;
            hdd_actuator_plan *pl;
            hdd_actuator_work *w;
            assert_int_equal(hdd_actuator_plan_create(hdd_actuator_plan_params(x.pl), &o, &pl, NULL), 0);
            assert_int_equal(hdd_actuator_work_create(pl, &w, NULL), 0);
            assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, NULL), 0);
            const hdd_actuator_summary *g = &hdd_actuator_work_result(w)->summary;
            assert_true(g->eh_amplification == s->eh_amplification && g->vibration_type == s->vibration_type);
            assert_true(g->ref_max_abs_Eh == s->ref_max_abs_Eh && g->max_abs_Eh == s->max_abs_Eh);
            hdd_actuator_work_free(w);
            hdd_actuator_plan_free(pl);
            o.reference_max_abs_Eh = -1;
            assert_int_equal(hdd_actuator_plan_create(hdd_actuator_plan_params(x.pl), &o, &pl, NULL), HDD_EINVAL);
        }
        run_free(&x);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form_R0), cmocka_unit_test(test_dt_independence),
        cmocka_unit_test(test_convergence),    cmocka_unit_test(test_cvode_agrees),
        cmocka_unit_test(test_grazing),        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_samples_and_threads), cmocka_unit_test(test_no_alloc),
        cmocka_unit_test(test_classification),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
