/* test_actuator_model.c: parameters, nondimensionalisation and regime matrices of the
 * clearance actuator: Table 2.1's nondimensional values, the field against the dimensional
 * equations (2.1)-(2.8) evaluated in SI units, regime matrices against the field, the
 * eigenfrequencies of docs/theory.md section 0.1, the scenario binding (forms, conflicts, file:line),
 * and the error paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/actuator.h"

#define TWO_PI 6.283185307179586

extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);

/* Table 2.1 (docs/theory.md section 0.1): Omega1 = 149.93, eta1 = 14.8, zeta = 0.0494, Omega2 = 11.90,
 * eta2 = 5.64; printed to 4-5 digits, so compared to half a unit of the last printed digit. */
static void test_table_2_1(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    assert_true(fabs(p.nd.Omega1 - 149.93) < 0.005);
    assert_true(fabs(p.nd.eta1 - 14.8) < 0.05);
    assert_true(fabs(p.nd.zeta - 0.0494) < 0.00005);
    assert_true(fabs(p.nd.Omega2 - 11.90) < 0.005);
    assert_true(fabs(p.nd.eta2 - 5.64) < 0.005);
    assert_true(fabs(p.nd.alpha - 0.2) < 1e-15);
    assert_true(fabs(p.nd.R - 1e-2) < 1e-17);
    assert_true(fabs(p.nd.eta1 - 2 * p.nd.zeta * p.nd.Omega1) < 1e-12);
    /* round trip through the nondimensional form */
    hdd_actuator_params q = p;
    q.dim.k = q.dim.c = q.dim.K1 = q.dim.K2 = q.dim.r = -1;
    assert_int_equal(hdd_actuator_params_derive(&q, HDD_ACTUATOR_FROM_NONDIM, NULL), 0);
    assert_true(fabs(q.dim.k / p.dim.k - 1) < 1e-14);
    assert_true(fabs(q.dim.c / p.dim.c - 1) < 1e-14);
    assert_true(fabs(q.dim.K1 / p.dim.K1 - 1) < 1e-14);
    assert_true(fabs(q.dim.K2 / p.dim.K2 - 1) < 1e-14);
    assert_true(fabs(q.dim.r / p.dim.r - 1) < 1e-14);
}

/* The nondimensional field against (2.1)-(2.8) in SI: z'' = (2 pi / w)^2 y'' / a. */
static void test_field_vs_dimensional(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    p.seek_interval = 0.7;
    p.runout_phase_deg = 30;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, NULL), 0);
    const hdd_actuator_dim *d = &p.dim;
    const double w = TWO_PI * d->rpm / 60, a = d->a, T = TWO_PI / w;
    const double states[4][4] = {{0.3, -2.0, 0.1, 5.0}, {-0.2, 1.0, 0.05, -3.0}, {0.001, 0.4, 0.0, 0.2},
                                 {0.5, 40.0, 1.0, -7.0}};
    const double taus[4] = {0.1, 0.35, 1.2, 2.9};
    for (int k = 0; k < 4; k++) {
        const double *z = states[k], tau = taus[k], t = tau * T;
        /* SI state */
        double yg = z[0] * a, th = z[2] * a / d->l, ygd = z[1] * a / T, thd = z[3] * a / d->l / T;
        double yp = yg + d->l2 * th, ypd = ygd + d->l2 * thd, yh = d->l1 * th - yg, yhd = d->l1 * thd - ygd;
        double ph = p.runout_phase_deg * TWO_PI / 360;
        double ytr = hdd_actuator_seek_position(&p, tau) * a + a * sin(w * t + ph), ytrd = a * w * cos(w * t + ph);
        double F = 0, r = d->r;
        int side = yp >= r ? 1 : yp <= -r ? -1 : 0;
        if (side == 1) F = -(d->k * (yp - r) + d->c * ypd);
        if (side == -1) F = -(d->k * (yp + r) + d->c * ypd);
        double Fm = d->K1 * (ytr - yh) + d->K2 * (ytrd - yhd);
        double ygdd = (F + Fm) / d->M, thdd = (d->l2 * F + d->l3 * Fm) / d->J;
        double dz[4];
        hdd_actuator_field(&p, side, tau, z, dz);
        assert_int_equal(hdd_actuator_side_of(&p, z), side);
        const double ref[4] = {z[1], ygdd * T * T / a, z[3], thdd * T * T * d->l / a};
        for (int i = 0; i < 4; i++) assert_true(fabs(dz[i] - ref[i]) <= 1e-12 * (1 + fabs(ref[i])));
        double Eh = (ytr - yh) / a;
        assert_true(fabs(hdd_actuator_Eh(&p, tau, z) - Eh) < 1e-12);
        assert_true(fabs(hdd_actuator_Yp(&p, z) - yp / a) < 1e-14);
    }
}

/* A z + f0 + S fs + sin fsin + cos fcos equals the field in every side. */
static void test_regime_vs_field(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    const double z[4] = {0.3, -2.0, 0.1, 5.0}, tau = 0.37;
    const double S = hdd_actuator_seek_position(&p, tau), th = TWO_PI * tau;
    for (int side = -1; side <= 1; side++) {
        hdd_actuator_regime rg;
        assert_int_equal(hdd_actuator_regime_get(&p, side, &rg, NULL), 0);
        double dz[4];
        hdd_actuator_field(&p, side, tau, z, dz);
        for (int i = 0; i < 4; i++) {
            double v = rg.f0[i] + S * rg.fs[i] + sin(th) * rg.fsin[i] + cos(th) * rg.fcos[i];
            for (int j = 0; j < 4; j++) v += rg.A[i + 4 * j] * z[j];
            assert_true(fabs(v - dz[i]) <= 1e-12 * (1 + fabs(dz[i])));
        }
    }
    hdd_actuator_regime rg;
    assert_int_equal(hdd_actuator_regime_get(&p, 2, &rg, NULL), HDD_EINVAL);
}

static void eig_hz(const double A[16], double hz[4], double rpm)
{
    double a[16], wr[4], wi[4], work[64], dummy[1];
    memcpy(a, A, sizeof a);
    int n = 4, one = 1, lwork = 64, info;
    dgeev_("N", "N", &n, a, &n, wr, wi, dummy, &one, dummy, &one, work, &lwork, &info);
    assert_int_equal(info, 0);
    /* eigenvalues in 1/rev: frequency in Hz = |lambda| / (2 pi) * rpm / 60 */
    for (int i = 0; i < 4; i++) hz[i] = hypot(wr[i], wi[i]) / TWO_PI * rpm / 60;
}

/* docs/theory.md section 0.1: in contact about 1201 Hz and 199 Hz; free flight 177 Hz and a double zero. */
static void test_eigenfrequencies(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    hdd_actuator_regime rc, rf;
    assert_int_equal(hdd_actuator_regime_get(&p, 1, &rc, NULL), 0);
    assert_int_equal(hdd_actuator_regime_get(&p, 0, &rf, NULL), 0);
    double hc[4], hf[4];
    eig_hz(rc.A, hc, 3000);
    eig_hz(rf.A, hf, 3000);
    int n1201 = 0, n199 = 0, n177 = 0, nzero = 0;
    for (int i = 0; i < 4; i++) {
        n1201 += fabs(hc[i] - 1201) < 6;  /* 0.5%: the notes quote whole hertz */
        n199 += fabs(hc[i] - 199) < 1;
        n177 += fabs(hf[i] - 177) < 1;
        nzero += hf[i] < 1e-6;
    }
    assert_int_equal(n1201, 2); /* complex pair */
    assert_int_equal(n199, 2);
    assert_int_equal(n177, 2);
    assert_int_equal(nzero, 2);
}

/* The rule of every field that hdd_actuator_params_derive checks, from its one table: a value that
 * breaks the rule is refused (HDD_EINVAL) with a message naming the field, the value and the
 * rule; the edge of each rule is accepted (0 and -0 where the field may be zero), and NaN and
 * infinity never are (the finite rules take any finite value). */
static void test_field_rules(void **state)
{
    (void)state;
    enum { POSITIVE, NONNEGATIVE, FINITE };
    static const struct {
        const char *name;
        size_t off;
        hdd_actuator_form from;
        int rule;
    } f[] = {
        {"M", offsetof(hdd_actuator_params, dim.M), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"J", offsetof(hdd_actuator_params, dim.J), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"l1", offsetof(hdd_actuator_params, dim.l1), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"l", offsetof(hdd_actuator_params, dim.l), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"l2", offsetof(hdd_actuator_params, dim.l2), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"l3", offsetof(hdd_actuator_params, dim.l3), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"rpm", offsetof(hdd_actuator_params, dim.rpm), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"a", offsetof(hdd_actuator_params, dim.a), HDD_ACTUATOR_FROM_DIM, POSITIVE},
        {"k", offsetof(hdd_actuator_params, dim.k), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"kh", offsetof(hdd_actuator_params, dim.kh), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"c", offsetof(hdd_actuator_params, dim.c), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"r", offsetof(hdd_actuator_params, dim.r), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"K1", offsetof(hdd_actuator_params, dim.K1), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"K2", offsetof(hdd_actuator_params, dim.K2), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"Omega1", offsetof(hdd_actuator_params, nd.Omega1), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"Omegah", offsetof(hdd_actuator_params, nd.Omegah), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"eta1", offsetof(hdd_actuator_params, nd.eta1), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"Omega2", offsetof(hdd_actuator_params, nd.Omega2), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"eta2", offsetof(hdd_actuator_params, nd.eta2), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"R", offsetof(hdd_actuator_params, nd.R), HDD_ACTUATOR_FROM_NONDIM, NONNEGATIVE},
        {"step", offsetof(hdd_actuator_params, step), HDD_ACTUATOR_FROM_DIM, FINITE},
        {"seek_interval", offsetof(hdd_actuator_params, seek_interval), HDD_ACTUATOR_FROM_DIM, NONNEGATIVE},
        {"runout_phase_deg", offsetof(hdd_actuator_params, runout_phase_deg), HDD_ACTUATOR_FROM_DIM, FINITE},
    };
    static const char *const rule[] = {"positive and finite", "non-negative and finite", "finite"};
    for (size_t i = 0; i < sizeof f / sizeof *f; i++) {
        /* refused: the first value breaks the rule, then NaN and both infinities */
        const double bad[] = {f[i].rule == POSITIVE ? 0.0 : -1.0, NAN, INFINITY, -INFINITY};
        for (size_t b = f[i].rule == FINITE ? 1 : 0; b < 4; b++) {
            hdd_actuator_params p;
            hdd_actuator_params_default(&p);
            *(double *)((char *)&p + f[i].off) = bad[b];
            hdd_error err;
            hdd_error_clear(&err);
            assert_int_equal(hdd_actuator_params_derive(&p, f[i].from, &err), HDD_EINVAL);
            char want[96];
            snprintf(want, sizeof want, "actuator: %s = %g must be %s", f[i].name, bad[b], rule[f[i].rule]);
            if (strcmp(err.msg, want) != 0) fail_msg("%s = %g: '%s', not '%s'", f[i].name, bad[b], err.msg, want);
        }
        /* accepted: 0 and -0 where the field may be zero, half its default where it must be
         * positive, any finite value where it must be finite */
        hdd_actuator_params p;
        hdd_actuator_params_default(&p);
        double *v = (double *)((char *)&p + f[i].off), good[2];
        if (f[i].rule == POSITIVE) good[0] = good[1] = 0.5 * *v;
        else if (f[i].rule == NONNEGATIVE) good[0] = 0.0, good[1] = -0.0;
        else good[0] = 1e300, good[1] = -1e300;
        for (size_t g = 0; g < 2; g++) {
            hdd_actuator_params_default(&p);
            *v = good[g];
            if (hdd_actuator_params_derive(&p, f[i].from, NULL) != 0) fail_msg("%s = %g refused", f[i].name, good[g]);
        }
    }
}

static void test_bad_params(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_error err;
    hdd_actuator_params_default(&p);
    p.dim.M = -1;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, "M"));
    hdd_actuator_params_default(&p);
    p.dim.l3 = p.dim.l2;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, NULL), HDD_EINVAL);
    hdd_actuator_params_default(&p);
    p.dim.c = NAN;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, NULL), HDD_EINVAL);
    hdd_actuator_params_default(&p);
    p.contact = HDD_ACTUATOR_CONTACT_HERTZ;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, NULL), HDD_EINVAL);
    p.dim.kh = 1e12;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, NULL), 0);
    hdd_actuator_regime rg;
    assert_int_equal(hdd_actuator_regime_get(&p, 1, &rg, NULL), HDD_EINVAL);
    /* options the plan refuses */
    hdd_actuator_options o;
    hdd_actuator_plan *pl = NULL;
    hdd_actuator_options_default(&o);
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), HDD_EINVAL); /* hertz needs cvode */
    assert_null(pl);
    hdd_actuator_params_default(&p);
    o.dt = 0.3;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, "1/dt"));
    o.dt = 1e-3;
    o.revolutions = 1.00005;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), HDD_EINVAL);
    /* a steady window longer than the run is refused, not shortened (issue 12 item 3) */
    o.revolutions = 10;
    o.steady_revs = 20;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, "steady window"));
    assert_null(pl);
    o.steady_revs = 10; /* the whole run, asked for */
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, NULL), 0);
    hdd_actuator_plan_free(pl);
    hdd_actuator_method m;
    assert_int_equal(hdd_actuator_method_parse("bogus", &m), HDD_EINVAL);
    assert_int_equal(hdd_actuator_method_parse("rkgill", &m), 0);
    assert_int_equal(m, HDD_ACTUATOR_RKGILL);
}

static hdd_scenario *load(const char *text, hdd_error *err, int *rc)
{
    size_t n;
    const hdd_key_spec *k = hdd_actuator_keys(&n);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(k, n, &sc, NULL), 0);
    *rc = hdd_scenario_load_string(sc, "test.ini", text, err);
    return sc;
}

static void test_scenario(void **state)
{
    (void)state;
    hdd_error err;
    hdd_error_clear(&err);
    int rc;
    hdd_scenario *sc =
        load("[bearing]\nOmega1 = 224.90\nzeta = 0.05\nR = 1e-3\n[servo]\neta2 = 7.33\n[solver]\nmethod = rkgill\n", &err,
             &rc);
    assert_int_equal(rc, 0);
    hdd_actuator_params p;
    hdd_actuator_options o;
    int hist;
    assert_int_equal(hdd_actuator_params_from_scenario(sc, &p, &o, &hist, &err), 0);
    assert_true(fabs(p.nd.Omega1 - 224.90) < 1e-10);
    assert_true(fabs(p.nd.zeta - 0.05) < 1e-12);
    assert_true(fabs(p.nd.eta2 - 7.33) < 1e-12);
    assert_true(fabs(p.nd.R - 1e-3) < 1e-15);
    assert_true(fabs(p.nd.Omega2 - 11.90) < 0.005); /* default K1 */
    assert_int_equal(o.method, HDD_ACTUATOR_RKGILL);
    assert_int_equal(hist, 1);
    hdd_scenario_free(sc);
    /* two forms of one parameter in one file */
    hdd_error_clear(&err);
    sc = load("[bearing]\nk = 1e7\n\nOmega1 = 100\n", &err, &rc);
    assert_int_equal(rc, HDD_EPARSE);
    assert_int_equal(err.line, 4);
    hdd_scenario_free(sc);
    /* dt that does not divide a revolution: error at its line */
    hdd_error_clear(&err);
    sc = load("[solver]\n\ndt = 0.3\n", &err, &rc);
    assert_int_equal(rc, 0);
    assert_int_equal(hdd_actuator_params_from_scenario(sc, &p, &o, &hist, &err), HDD_EPARSE);
    assert_int_equal(err.line, 3);
    assert_string_equal(err.file, "test.ini");
    hdd_scenario_free(sc);
    /* hertz without kh */
    hdd_error_clear(&err);
    sc = load("[bearing]\ncontact = hertz\n[solver]\nmethod = cvode\n", &err, &rc);
    assert_int_equal(rc, 0);
    assert_int_equal(hdd_actuator_params_from_scenario(sc, &p, &o, &hist, &err), HDD_EPARSE);
    assert_int_equal(err.line, 2);
    hdd_scenario_free(sc);
    /* steady window longer than the run: refused at the key the user gave (file:line, --set,
     * or the run length when the window is the default) */
    const char *cases[][3] = {{"[metrics]\nsteady_revs = 20\n", NULL, "[metrics] steady_revs"},
                              {"[solver]\nrevolutions = 2\n", NULL, "[solver] revolutions"},
                              {"", "metrics.steady_revs=20", "--set metrics.steady_revs"}};
    for (int c = 0; c < 3; c++) {
        hdd_error_clear(&err);
        sc = load(cases[c][0], &err, &rc);
        assert_int_equal(rc, 0);
        if (cases[c][1]) assert_int_equal(hdd_scenario_set(sc, cases[c][1], &err), 0);
        assert_int_equal(hdd_actuator_params_from_scenario(sc, &p, &o, &hist, &err), HDD_EPARSE);
        char msg[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(&err, msg, sizeof msg);
        assert_non_null(strstr(msg, cases[c][2]));
        if (!cases[c][1]) assert_int_equal(err.line, 2);
        hdd_scenario_free(sc);
    }
    /* out of range value */
    hdd_error_clear(&err);
    sc = load("[actuator]\nM = -0.5\n", &err, &rc);
    assert_int_equal(rc, HDD_EPARSE);
    assert_int_equal(err.line, 2);
    hdd_scenario_free(sc);
}

/* history.csv's formatter: 16 significant digits, so a value reads back within half a unit
 * of the 16th digit (5e-16 relative) plus one rounding of the exact power-of-ten scaling. */
static void test_history_format(void **state)
{
    (void)state;
    enum { N = 4000 };
    static double h[N * 8];
    unsigned seed = 7u;
    for (int i = 0; i < N * 8; i++) {
        seed = seed * 1664525u + 1013904223u;
        double u = (double)(seed >> 8) / (double)(1u << 24);
        double mag = pow(10.0, (double)((int)(seed % 61u) - 30));
        h[i] = (i % 8 == 7) ? (double)((int)(seed % 3u) - 1) : (u - 0.5) * mag;
    }
    h[0] = 0.0;
    h[1] = 1e-300;
    h[2] = -2.5e250;
    h[3] = 0.001;
    h[4] = 123456789.0;
    h[5] = 9.9999999999999999e15;
    hdd_actuator_result r;
    memset(&r, 0, sizeof r);
    r.history = h;
    r.nhistory = N;
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(hdd_actuator_write_history(f, &r, NULL), 0);
    rewind(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "tau,Yp,Eh,z1,z2,z3,z4,contact\n");
    for (int i = 0; i < N; i++) {
        assert_non_null(fgets(line, sizeof line, f));
        char *p = line;
        for (int c = 0; c < 8; c++) {
            char *end;
            double v = strtod(p, &end);
            assert_true(end != p);
            double want = h[8 * i + c];
            assert_true(fabs(v - want) <= 8e-16 * fabs(want));
            p = end + 1;
        }
    }
    fclose(f);
    assert_true(strcmp(line, "") != 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_2_1),       cmocka_unit_test(test_field_vs_dimensional),
        cmocka_unit_test(test_regime_vs_field), cmocka_unit_test(test_eigenfrequencies),
        cmocka_unit_test(test_bad_params),      cmocka_unit_test(test_field_rules),      cmocka_unit_test(test_scenario),
        cmocka_unit_test(test_history_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
