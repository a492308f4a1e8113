/* test_stability.c: eigenvalues of the regimes against the dimensional equations, the
 * monodromy matrix with saltation matrices against finite differences of the flow, Floquet
 * multipliers at R = 0 against exp(lambda_i T), the stability map, and plans made like the
 * previous one (bifurcation diagram, shooting) against fresh plans bit for bit. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "hddyn/eig.h"
#include "hddyn/stability.h"
#include "support/sweep_point.h"

#define TWO_PI 6.283185307179586476925286766559

static void base(hdd_actuator_params *p, hdd_actuator_options *o, double R)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_params_default(p);
    hdd_actuator_options_default(o);
    p->dim.r = R * p->dim.a;
    assert_int_equal(hdd_actuator_params_derive(p, HDD_ACTUATOR_FROM_DIM, &err), 0);
}

/* A fresh plan and work area for (p, o); with run, one execution from the plan's own start. */
static void fresh(const hdd_actuator_params *p, const hdd_actuator_options *o, int run, hdd_actuator_plan **pl,
                  hdd_actuator_work **w)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_options oc = *o;
    oc.steady_revs = fmin(oc.steady_revs, oc.revolutions); /* these runs do not use the window */
    assert_int_equal(hdd_actuator_plan_create(p, &oc, pl, &err), 0);
    assert_int_equal(hdd_actuator_work_create(*pl, w, &err), 0);
    if (run) assert_int_equal(hdd_actuator_execute(*pl, *w, NULL, NULL, &err), 0);
}

/* Companion matrix of (x - 1)(x + 2)(x^2 + 2x + 5) = x^4 + 3x^3 + 5x^2 + x - 10: roots 1, -2, -1 +- 2i. */
static void test_eig4(void **state)
{
    (void)state;
    double A[16] = {0};
    const double c[4] = {-10, 1, 5, 3}; /* x^4 = -(c0 + c1 x + c2 x^2 + c3 x^3) */
    for (int i = 0; i < 3; i++)
        A[(i + 1) + 4 * i] = 1.0;
    for (int i = 0; i < 4; i++)
        A[i + 4 * 3] = -c[i];
    double re[4], im[4];
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_eig_values(4, A, re, im, &err), 0);
    const double want_re[4] = {1, -2, -1, -1}, want_im[4] = {0, 0, 2, -2};
    for (int k = 0; k < 4; k++) {
        int found = 0;
        for (int i = 0; i < 4; i++)
            found |= fabs(re[i] - want_re[k]) < 1e-12 && fabs(im[i] - want_im[k]) < 1e-12;
        assert_true(found);
    }
}

/* The contact regime's eigenvalues, converted to 1/s, equal those of the dimensional
 * equations (2.1)-(2.7) written out here independently in SI units; docs/theory.md
 * section 0.1 quotes about 1201 Hz and 199 Hz in contact, 177 Hz and a double zero in free flight. */
static void test_modes_dimensional(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_options o;
    base(&p, &o, 1e-2);
    hdd_error err;
    hdd_error_clear(&err);
    for (int contact = 0; contact <= 1; contact++) {
        const hdd_actuator_dim *d = &p.dim;
        double k = contact ? d->k : 0, c = contact ? d->c : 0;
        /* state (y_g, y_g', theta, theta'); F = -k y_p - c y_p', F_m = -K1 y_h - K2 y_h' */
        double F[4] = {-k, -c, -k * d->l2, -c * d->l2}, Fm[4] = {d->K1, d->K2, -d->K1 * d->l1, -d->K2 * d->l1};
        double A[16] = {0};
        A[0 + 4 * 1] = 1;
        A[2 + 4 * 3] = 1;
        for (int j = 0; j < 4; j++) {
            A[1 + 4 * j] = (F[j] + Fm[j]) / d->M;
            A[3 + 4 * j] = (d->l2 * F[j] + d->l3 * Fm[j]) / d->J;
        }
        double re[4], im[4];
        assert_int_equal(hdd_eig_values(4, A, re, im, &err), 0);
        hdd_stability_mode m[4];
        assert_int_equal(hdd_stability_modes(&p, contact, m, &err), 0);
        double rev_per_s = d->rpm / 60.0;
        for (int i = 0; i < 4; i++) {
            double f = hypot(re[i], im[i]) / TWO_PI;
            if (f < 1e-3) continue; /* the rigid drift pair of free flight */
            int found = 0;
            for (int q = 0; q < 4; q++) {
                double lr = m[q].re * rev_per_s, li = m[q].im * rev_per_s;
                found |= hypot(lr - re[i], li - im[i]) <= 1e-9 * hypot(re[i], im[i]);
            }
            assert_true(found);
        }
        if (contact) {
            assert_true(fabs(m[0].freq_hz - 1201) < 1.5 && fabs(m[2].freq_hz - 199) < 1.5);
            assert_true(m[0].damping_ratio > 0 && m[2].damping_ratio > 0);
            assert_true(fabs(hdd_stability_least_damping(m) - fmin(m[0].damping_ratio, m[2].damping_ratio)) == 0);
        } else {
            assert_true(fabs(m[0].freq_hz - 177) < 1.0);
            assert_true(isnan(m[2].damping_ratio) && isnan(m[3].damping_ratio)); /* the double zero */
        }
    }
}

/* Runs the period map from (tau0, z) over T revolutions. */
static void flow(const hdd_actuator_plan *pl, hdd_actuator_work *w, double tau0, const double *z, double *out)
{
    hdd_actuator_start st = {tau0, {z[0], z[1], z[2], z[3]}};
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_actuator_execute(pl, w, &st, NULL, &e), 0);
    memcpy(out, hdd_actuator_work_result(w)->z_final, 4 * sizeof *out);
}

/* The monodromy matrix (exponentials and saltation matrices) is the Jacobian of the flow map.
 * Central differences D(h) differ from the true Jacobian by O(h^2) (the flow is smooth while
 * the impact sequence is kept; its second derivatives are large near impacts, ~1e9 here), so
 * |D(h) - M| must fall by ~100 when h falls by 10 if M is the Jacobian, and stay put if it is
 * not (without saltation matrices the error is of the order of |M|). Asserted: a fall by at
 * least 30 from h = 1e-6 to 1e-7 (relative to 1 + |z_j|), and |D(1e-7) - M| <= 1e-5 max |M|;
 * when the truncation error is already below the rounding floor (~1e-8 max |M| at h = 1e-7:
 * eps |Phi| / h amplified by the flow), the fall is not visible and the floor is asserted. */
static double fd_error(const hdd_actuator_plan *pl, hdd_actuator_work *w, double tau0, const double *z0,
                       const double *M, double hrel)
{
    double maxd = 0;
    for (int j = 0; j < 4; j++) {
        double h = hrel * (1 + fabs(z0[j])), zp[4], zm[4], fp[4], fm[4];
        memcpy(zp, z0, sizeof zp);
        memcpy(zm, z0, sizeof zm);
        zp[j] += h;
        zm[j] -= h;
        flow(pl, w, tau0, zp, fp);
        flow(pl, w, tau0, zm, fm);
        for (int i = 0; i < 4; i++)
            maxd = fmax(maxd, fabs((fp[i] - fm[i]) / (2 * h) - M[i + 4 * j]));
    }
    return maxd;
}

static void check_monodromy(double R, double T)
{
    hdd_actuator_params p;
    hdd_actuator_options o;
    base(&p, &o, R);
    o.keep_history = 0;
    o.reference = 0;
    o.revolutions = 30;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    fresh(&p, &o, 1, &pl, &w);
    const hdd_actuator_result *res = hdd_actuator_work_result(w);
    double z0[4], tau0 = res->tau_final;
    memcpy(z0, res->z_final, sizeof z0);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
    o.revolutions = T;
    fresh(&p, &o, 0, &pl, &w);
    double zf[4];
    flow(pl, w, tau0, z0, zf);
    res = hdd_actuator_work_result(w);
    assert_true(res->nevents > 0);
    double M[16];
    assert_int_equal(hdd_stability_monodromy(&p, tau0, z0, T, res->events, res->nevents, M, &err), 0);
    double maxm = 0;
    for (int i = 0; i < 16; i++)
        maxm = fmax(maxm, fabs(M[i]));
    double e6 = fd_error(pl, w, tau0, z0, M, 1e-6), e7 = fd_error(pl, w, tau0, z0, M, 1e-7);
    if (!(e7 * 30 <= e6 && e7 <= 1e-5 * maxm))
        fprintf(stderr, "R %g T %g: |D - M| = %g (h 1e-6), %g (h 1e-7), |M| = %g\n", R, T, e6, e7, maxm);
    assert_true(e7 * 30 <= e6 || e7 <= 1e-8 * maxm); /* or already at the rounding floor */
    assert_true(e7 <= 1e-5 * maxm);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
}

static void test_monodromy_fd(void **state)
{
    (void)state;
    check_monodromy(1e-3, 1.0);  /* fundamental impact: about 20 transitions */
    check_monodromy(1e-2, 1.0);  /* high-frequency impact: about 50 transitions */
    check_monodromy(1e-2, 0.25); /* a period that ends in the middle of the bouncing */
}

/* With R = 0 the bearing never separates: one linear regime, so M = exp(A T) and the
 * multipliers are exp(lambda_i T). Tolerance: the eigenvalues of exp(A T) are computed to
 * about eps |exp(A T)|; the orbit's Newton tolerance does not enter M (A is constant). */
static void test_floquet_R0(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_options o;
    base(&p, &o, 0.0);
    hdd_floquet_opts fo;
    hdd_floquet_opts_default(&fo);
    fo.transient_revs = 20;
    hdd_floquet_result fr;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_floquet(&p, &o, &fo, &fr, &err), 0);
    assert_int_equal(fr.period_rev, 1);
    assert_true(fr.stable);
    hdd_stability_mode m[4];
    assert_int_equal(hdd_stability_modes(&p, 1, m, &err), 0);
    double T = (double)fr.period_rev;
    for (int i = 0; i < 4; i++) {
        double er = exp(m[i].re * T) * cos(m[i].im * T), ei = exp(m[i].re * T) * sin(m[i].im * T);
        int found = 0;
        for (int q = 0; q < 4; q++)
            found |= hypot(fr.mult_re[q] - er, fr.mult_im[q] - ei) <= 1e-12 + 1e-9 * hypot(er, ei);
        if (!found) fprintf(stderr, "exp(lambda T) = %g%+gi not among the multipliers\n", er, ei);
        assert_true(found);
    }
    assert_true(fabs(fr.max_modulus - exp(fmax(m[0].re, m[2].re) * T)) < 1e-9);
}

/* R = 1e-3 (fundamental impact): a stable period-1 orbit with impacts; the orbit closes
 * (Phi_1(z0) = z0) and its leading multiplier governs how a perturbation decays: after k
 * revolutions |dz_k| ~ |mu_1|^k |dz_0| (checked over 6 revolutions to 5%). */
static void test_floquet_impacting(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_options o;
    base(&p, &o, 1e-3);
    hdd_floquet_opts fo;
    hdd_floquet_opts_default(&fo);
    hdd_floquet_result fr;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_floquet(&p, &o, &fo, &fr, &err), 0);
    assert_int_equal(fr.period_rev, 1);
    assert_true(fr.transitions >= 2);
    assert_true(fr.stable && fr.max_modulus < 1 && fr.max_modulus > 0.01);
    assert_true(fr.residual <= fo.tol * (1 + fabs(fr.z0[3])));
    /* perturb along the real leading eigenvector direction: take M^k v / |v| growth */
    o.keep_history = 0;
    o.reference = 0;
    o.revolutions = 1;
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    fresh(&p, &o, 0, &pl, &w);
    double z[4], zs[4], tau = fr.tau0;
    flow(pl, w, tau, fr.z0, zs);
    for (int i = 0; i < 4; i++)
        assert_true(fabs(zs[i] - fr.z0[i]) <= 1e-9 * (1 + fabs(fr.z0[i])));
    /* a perturbation in z2 (velocity), small enough to keep the impact sequence */
    memcpy(z, fr.z0, sizeof z);
    z[1] += 1e-6;
    double d0 = 0, dk = 0;
    for (int k = 0; k < 8; k++) {
        double zn[4];
        flow(pl, w, tau + k, z, zn);
        memcpy(z, zn, sizeof z);
        double d = 0;
        for (int i = 0; i < 4; i++)
            d = fmax(d, fabs(z[i] - fr.z0[i]));
        if (k == 1) d0 = d;
        if (k == 7) dk = d;
    }
    double rate = pow(dk / d0, 1.0 / 6.0);
    if (fabs(rate / fr.max_modulus - 1) > 0.05) fprintf(stderr, "decay %g per rev, |mu_1| %g\n", rate, fr.max_modulus);
    assert_true(fabs(rate / fr.max_modulus - 1) <= 0.05);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);

    /* successive seeks make the forcing aperiodic: refused */
    p.seek_interval = 2;
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_floquet(&p, &o, &fo, &fr, &err), HDD_EINVAL);
}

/* The contact regime loses stability without velocity feedback (eta2 = 0) at large Omega2:
 * the non-collocated servo (force at l3, sensor at the head l1) then feeds energy into the
 * servo mode; with the base gains it is stable. */
/* The sweep model on the base scenario and a two-parameter grid over it. */
static void grid_of(const char *param1, const char *param2, hdd_sweep_actuator **a, hdd_sweep_plan **p)
{
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_actuator_create(NULL, NULL, 0, a, &err), 0);
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    assert_int_equal(hdd_sweep_plan_create(keys, nk, p, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(*p, param1, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(*p, param2, &err), 0);
    assert_int_equal(hdd_sweep_plan_finish(*p, &err), 0);
}

static void test_stability_map(void **state)
{
    (void)state;
    hdd_sweep_actuator *a;
    hdd_sweep_plan *p;
    hdd_error err;
    hdd_error_clear(&err);
    grid_of("servo.Omega2=11.9,40", "servo.eta2=0,5.64", &a, &p);
    double least[4];
    assert_int_equal(hdd_stability_map(a, p, 1, least, &err), 0);
    assert_true(least[1] > 0);                            /* base gains */
    assert_true(least[2] < 0);                            /* Omega2 = 40, eta2 = 0 */
    assert_true(least[3] > 0 && least[3] < least[1] + 1); /* Omega2 = 40, base eta2 */
    hdd_sweep_plan_free(p);
    hdd_sweep_actuator_free(a);
}

/* Plans made like the previous point's (maps.c, floquet.c) give the results of fresh plans
 * bit for bit: a bifurcation diagram over R x zeta (in R only the offsets change, so every
 * propagator is copied; a zeta step recomputes the contact ones), on one thread and on two
 * (another order of points and so other "like" plans), against each point run here with a
 * fresh plan by the contract of stability.h (transient, then one sample per revolution);
 * and the Floquet orbit: a fresh plan's period map from the orbit's point gives the residual,
 * the transition count and the monodromy matrix that floquet.c reports, to the bit. */
static void test_plan_reuse_bitwise(void **state)
{
    (void)state;
    hdd_sweep_actuator *a;
    hdd_sweep_plan *sp;
    hdd_error err;
    hdd_error_clear(&err);
    grid_of("bearing.R=0,1e-4,1e-3,1e-2,1e-1", "bearing.zeta=0.05,0.2", &a, &sp);
    enum { NPT = 10, NS = 3, TRANS = 6 };
    assert_int_equal(hdd_sweep_plan_npoints(sp), NPT);
    double Yp[2][NPT * NS], Eh[2][NPT * NS], fYp[NPT * NS], fEh[NPT * NS];
    int st[NPT];
    for (int t = 0; t < 2; t++) {
        hdd_stability_bif_opts bo;
        hdd_stability_bif_opts_default(&bo);
        bo.transient_revs = TRANS;
        bo.nsamples = NS;
        bo.threads = t + 1;
        assert_int_equal(hdd_stability_bifurcation(a, sp, &bo, Yp[t], Eh[t], st, NULL, &err), 0);
        for (size_t i = 0; i < NPT; i++)
            assert_int_equal(st[i], 0);
    }
    for (size_t i = 0; i < NPT; i++) {
        hdd_actuator_params p;
        hdd_actuator_options o;
        sweep_point_params(a, sp, i, &p, &o);
        const size_t spr = (size_t)floor(1.0 / o.dt + 0.5);
        o.keep_history = 0;
        o.reference = 0;
        o.revolutions = TRANS + NS - 1;
        o.sample_every = spr;
        o.sample_offset = TRANS * spr;
        hdd_actuator_plan *pl;
        hdd_actuator_work *w;
        fresh(&p, &o, 1, &pl, &w);
        const hdd_actuator_result *res = hdd_actuator_work_result(w);
        assert_true(res->nsamples >= NS);
        for (size_t k = 0; k < NS; k++) {
            const double *row = res->samples + k * HDD_ACTUATOR_SAMPLE_COLS;
            assert_true(row[0] == (double)(TRANS + k));
            fYp[i * NS + k] = hdd_actuator_Yp(&p, row + 1);
            fEh[i * NS + k] = hdd_actuator_Eh(&p, row[0], row + 1);
        }
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(pl);
    }
    for (int t = 0; t < 2; t++) {
        assert_memory_equal(Yp[t], fYp, sizeof fYp);
        assert_memory_equal(Eh[t], fEh, sizeof fEh);
    }
    hdd_sweep_plan_free(sp);
    hdd_sweep_actuator_free(a);

    /* Floquet at R = 1e-3: transient plan, then the shooting plans made like it */
    hdd_actuator_params p;
    hdd_actuator_options o;
    base(&p, &o, 1e-3);
    hdd_floquet_opts fo;
    hdd_floquet_opts_default(&fo);
    fo.transient_revs = 20;
    hdd_floquet_result fr;
    assert_int_equal(hdd_stability_floquet(&p, &o, &fo, &fr, &err), 0);
    o.method = HDD_ACTUATOR_EXACT;
    o.keep_history = 0;
    o.reference = 0;
    o.revolutions = (double)fr.period_rev;
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
    fresh(&p, &o, 0, &pl, &w);
    hdd_actuator_start start = {fr.tau0, {fr.z0[0], fr.z0[1], fr.z0[2], fr.z0[3]}};
    assert_int_equal(hdd_actuator_execute(pl, w, &start, NULL, &err), 0);
    const hdd_actuator_result *res = hdd_actuator_work_result(w);
    double resid = 0, M[16];
    for (int i = 0; i < 4; i++)
        resid = fmax(resid, fabs(res->z_final[i] - fr.z0[i]));
    assert_true(resid == fr.residual);
    assert_int_equal(res->nevents, fr.transitions);
    const double T = (double)fr.period_rev;
    assert_int_equal(hdd_stability_monodromy(&p, fr.tau0, fr.z0, T, res->events, res->nevents, M, &err), 0);
    assert_memory_equal(M, fr.monodromy, sizeof M);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eig4),
        cmocka_unit_test(test_modes_dimensional),
        cmocka_unit_test(test_monodromy_fd),
        cmocka_unit_test(test_floquet_R0),
        cmocka_unit_test(test_floquet_impacting),
        cmocka_unit_test(test_stability_map),
        cmocka_unit_test(test_plan_reuse_bitwise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
