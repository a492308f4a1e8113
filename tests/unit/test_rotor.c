/* test_rotor.c: the spindle model against thesis Table 4.2, closed-form chains, eigen
 * residuals, and modal superposition against the direct complex solve. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <string.h>

#include "hddyn/rotor.h"
#include "support/threads.h"

static const double table42_whirl[8] = {19310, 57670, 94930, 129800, 160700, 186300, 205400, 217200};
static const double table42_torsion[8] = {1921, 5705, 9315, 12630, 15540, 17930, 19700, 20800};

static hdd_rotor_model *thesis_model(void)
{
    hdd_rotor_geometry g = {8, 0.0635, 68.6e9, 26.5e9, 0.032, 0.028, 0.105, 0.00066, 2710};
    hdd_rotor_model *m = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_rotor_model_from_geometry(&g, &m, &e), HDD_OK);
    return m;
}

static void test_table_4_2(void **state)
{
    (void)state;
    hdd_rotor_model *m = thesis_model();
    hdd_rotor_modes *w = NULL, *t = NULL;
    assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_WHIRL, &w, NULL), HDD_OK);
    assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_TORSION, &t, NULL), HDD_OK);
    /* Table 4.2 prints 4 significant digits; the issue asks for 0.1% */
    for (int k = 0; k < 8; k++) {
        assert_true(fabs(w->freq_hz[k] / table42_whirl[k] - 1) < 1e-3);
        assert_true(fabs(t->freq_hz[k] / table42_torsion[k] - 1) < 1e-3);
    }
    /* round-off level: the chains are 8x8 with entries ~1e10 */
    assert_true(w->residual < 1e-13);
    assert_true(t->residual < 1e-13);
    assert_true(w->orth_error < 1e-12);
    assert_true(t->orth_error < 1e-12);
    hdd_rotor_modes_free(w);
    hdd_rotor_modes_free(t);
    hdd_rotor_model_free(m);
}

/* Fixed-free chain of n equal masses and springs: w_j = 2 sqrt(k/m) sin((2j-1) pi / (2(2n+1))). */
static void test_uniform_chain_closed_form(void **state)
{
    (void)state;
    const size_t sizes[] = {1, 2, 8, 50};
    for (size_t s = 0; s < 4; s++) {
        size_t n = sizes[s];
        hdd_rotor_model *m;
        assert_int_equal(hdd_rotor_model_create(n, &m, NULL), HDD_OK);
        for (size_t i = 0; i < n; i++) {
            m->mass[i] = 2.0;
            m->inertia[i] = 0.5;
            m->k_whirl[i] = 3.0e4;
            m->k_torsion[i] = 7.0e2;
        }
        hdd_rotor_modes *w = NULL, *t = NULL;
        assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_WHIRL, &w, NULL), HDD_OK);
        assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_TORSION, &t, NULL), HDD_OK);
        for (size_t j = 1; j <= n; j++) {
            double arg = (2.0 * (double)j - 1) * M_PI / (2.0 * (2.0 * (double)n + 1));
            double ww = 2 * sqrt(3.0e4 / 2.0) * sin(arg), wt = 2 * sqrt(7.0e2 / 0.5) * sin(arg);
            assert_true(fabs(w->omega[j - 1] / ww - 1) < 1e-11);
            assert_true(fabs(t->omega[j - 1] / wt - 1) < 1e-11);
        }
        hdd_rotor_modes_free(w);
        hdd_rotor_modes_free(t);
        hdd_rotor_model_free(m);
    }
}

/* the plan of m under ex and a workspace of it (the default allocator) */
static void plan_work(const hdd_rotor_model *m, const hdd_rotor_excitation *ex, hdd_rotor_plan **p, hdd_rotor_work **wk)
{
    assert_int_equal(hdd_rotor_plan_create(m, ex, p, NULL), HDD_OK);
    assert_int_equal(hdd_rotor_work_create(*p, wk, NULL), HDD_OK);
}

static void free_all(hdd_rotor_model *m, hdd_rotor_plan *p, hdd_rotor_work *wk)
{
    hdd_rotor_work_free(wk);
    hdd_rotor_plan_free(p);
    hdd_rotor_model_free(m);
}

static void test_modal_equals_direct(void **state)
{
    (void)state;
    hdd_rotor_model *m = thesis_model();
    m->k9_whirl = 1e8; /* exercise the end stiffness too */
    double me[8], ph[8], zw[8], zt[8];
    for (int i = 0; i < 8; i++) {
        me[i] = 1e-6 * (1 + i);
        ph[i] = 45.0 * i;
        zw[i] = 0.01 + 0.005 * i;
        zt[i] = 0.02;
    }
    hdd_rotor_excitation ex = {me, ph, zw, zt, 0.05, 3.0, 0};
    hdd_rotor_plan *p;
    hdd_rotor_work *wk;
    plan_work(m, &ex, &p, &wk);
    const hdd_rotor_modes *w = hdd_rotor_plan_modes(p, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *t = hdd_rotor_plan_modes(p, HDD_ROTOR_TORSION);
    /* speeds through the resonances: whirl mode 1, torsion mode 1 (order 3), plus ordinary */
    double speeds[] = {3000, 60 * w->freq_hz[0], 60 * t->freq_hz[0] / 3.0, 60 * w->freq_hz[3] * 1.01, 1e6};
    for (size_t s = 0; s < 5; s++) {
        double a[4][8], b[4][8];
        assert_int_equal(hdd_rotor_response_modal(p, wk, speeds[s], a[0], a[1], a[2], a[3]), HDD_OK);
        assert_int_equal(hdd_rotor_response_direct(p, wk, speeds[s], b[0], b[1], b[2], b[3]), HDD_OK);
        for (int c = 0; c < 2; c++) {
            double num = 0, den = 0;
            for (int i = 0; i < 8; i++) {
                num = fmax(num, hypot(a[2 * c][i] - b[2 * c][i], a[2 * c + 1][i] - b[2 * c + 1][i]));
                den = fmax(den, hypot(b[2 * c][i], b[2 * c + 1][i]));
            }
            assert_true(den > 0);
            assert_true(num / den < 1e-9);
        }
    }
    free_all(m, p, wk);
}

/* One station: X = me w^2 / (k - m w^2 + 2 i zeta sqrt(k m) w). */
static void test_single_station_analytic(void **state)
{
    (void)state;
    hdd_rotor_model *m;
    assert_int_equal(hdd_rotor_model_create(1, &m, NULL), HDD_OK);
    m->mass[0] = 0.3;
    m->inertia[0] = 0.01;
    m->k_whirl[0] = 1e7;
    m->k_torsion[0] = 1e4;
    double me = 2e-6, ph = 30, zeta = 0.05, zt = 0.1;
    hdd_rotor_excitation ex = {&me, &ph, &zeta, &zt, 0.2, 0, 100.0};
    hdd_rotor_plan *p;
    hdd_rotor_work *wk;
    plan_work(m, &ex, &p, &wk);
    double rpm = 40000, w = 2 * M_PI * rpm / 60, wt = 2 * M_PI * 100.0;
    double xr, xi, tr, ti;
    assert_int_equal(hdd_rotor_response_modal(p, wk, rpm, &xr, &xi, &tr, &ti), HDD_OK);
    double complex X = me * w * w * cexp(I * ph * M_PI / 180) /
                       (1e7 - 0.3 * w * w + 2 * I * zeta * sqrt(1e7 * 0.3) * w);
    double complex T = 0.2 / (1e4 - 0.01 * wt * wt + 2 * I * zt * sqrt(1e4 * 0.01) * wt);
    assert_true(cabs(xr + I * xi - X) / cabs(X) < 1e-12);
    assert_true(cabs(tr + I * ti - T) / cabs(T) < 1e-12);
    free_all(m, p, wk);
}

/* Undamped resonance: driven exactly at a natural frequency with zeta = 0, the dynamic
 * stiffness is singular to the accuracy of the modes and the response is refused; 1e-6
 * away it is finite and matches the single-mode closed form (the other modes add < 1e-3 of it). */
static void test_undamped_resonance(void **state)
{
    (void)state;
    hdd_rotor_model *m = thesis_model();
    double me[8], ph[8], z0[8];
    for (int i = 0; i < 8; i++) {
        me[i] = 1e-6;
        ph[i] = 0;
        z0[i] = 0;
    }
    hdd_rotor_excitation ex = {me, ph, z0, z0, 0.05, 1.0, 0};
    hdd_rotor_plan *p;
    hdd_rotor_work *wk;
    plan_work(m, &ex, &p, &wk);
    const hdd_rotor_modes *w = hdd_rotor_plan_modes(p, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *t = hdd_rotor_plan_modes(p, HDD_ROTOR_TORSION);
    double a[4][8];
    /* whirl mode 1 as the user reads it (rpm = 60 f, rounded) and torsion mode 2 (order 1) */
    assert_int_equal(hdd_rotor_response_modal(p, wk, 60 * w->freq_hz[0], a[0], a[1], a[2], a[3]), HDD_ESINGULAR);
    assert_int_equal(hdd_rotor_response_modal(p, wk, 60 * t->freq_hz[1], a[0], a[1], a[2], a[3]), HDD_ESINGULAR);
    /* 1e-6 above whirl mode 1: P_1 = Phi_1^T F / (w1^2 - w^2), X = Phi_1 P_1 dominates */
    double rpm = 60 * w->freq_hz[0] * (1 + 1e-6), wf = 2 * M_PI * rpm / 60, w1 = w->omega[0];
    assert_int_equal(hdd_rotor_response_modal(p, wk, rpm, a[0], a[1], a[2], a[3]), HDD_OK);
    double s1 = 0;
    for (int i = 0; i < 8; i++) s1 += w->shapes[i] * me[i];
    for (int i = 0; i < 8; i++) {
        double x1 = w->shapes[i] * wf * wf * s1 / (w1 * w1 - wf * wf);
        assert_true(isfinite(a[0][i]) && fabs(a[0][i] - x1) <= 1e-3 * fabs(x1));
    }
    free_all(m, p, wk);
}

static void test_bad_models(void **state)
{
    (void)state;
    hdd_rotor_model *m = thesis_model();
    hdd_error e;
    hdd_error_clear(&e);
    m->mass[3] = -1;
    hdd_rotor_modes *w = NULL;
    assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_WHIRL, &w, &e), HDD_EINVAL);
    assert_null(w); /* no half-made result on failure */
    assert_non_null(strstr(e.msg, "station 4"));
    m->mass[3] = NAN;
    hdd_error_clear(&e);
    assert_int_equal(hdd_rotor_model_validate(m, &e), HDD_EINVAL);
    hdd_rotor_model_free(m);
    hdd_rotor_model *big = NULL;
    hdd_error_clear(&e);
    assert_int_equal(hdd_rotor_model_create(100000, &big, &e), HDD_ELIMIT);
    assert_null(big);
    hdd_rotor_geometry g = {8, 0.0635, 68.6e9, 26.5e9, 0.0, 0.028, 0.105, 0.00066, 2710};
    hdd_error_clear(&e);
    assert_int_equal(hdd_rotor_model_from_geometry(&g, &big, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "L1"));
}

/* The plan is const once made: four threads, each with its own workspace, compute the
 * responses of one shared plan and get, to the bit, what one thread computes alone; a
 * workspace made for a plan of another size is refused. */
enum { NSPEED = 48 };
typedef struct shared_run {
    const hdd_rotor_plan *p;
    double x[NSPEED][8 * 8]; /* modal (4 x 8), then direct (4 x 8) */
    int rc;
} shared_run;

static void *shared_thread(void *arg)
{
    shared_run *r = arg;
    hdd_rotor_work *w = NULL;
    r->rc = hdd_rotor_work_create(r->p, &w, NULL);
    for (int s = 0; s < NSPEED && !r->rc; s++) {
        double rpm = 1000.0 + 977.0 * s, *x = r->x[s];
        r->rc = hdd_rotor_response_modal(r->p, w, rpm, x, x + 8, x + 16, x + 24);
        if (!r->rc) r->rc = hdd_rotor_response_direct(r->p, w, rpm, x + 32, x + 40, x + 48, x + 56);
    }
    hdd_rotor_work_free(w);
    return NULL;
}

static void test_plan_shared_by_threads(void **state)
{
    (void)state;
    hdd_rotor_model *m = thesis_model();
    double me[8], ph[8], zw[8], zt[8];
    for (int i = 0; i < 8; i++) {
        me[i] = 1e-6 * (1 + i);
        ph[i] = 30.0 * i;
        zw[i] = 0.02;
        zt[i] = 0.03;
    }
    hdd_rotor_excitation ex = {me, ph, zw, zt, 0.05, 2.0, 0};
    hdd_rotor_plan *p;
    assert_int_equal(hdd_rotor_plan_create(m, &ex, &p, NULL), HDD_OK);
    static shared_run alone, run[4];
    alone.p = p;
    shared_thread(&alone);
    assert_int_equal(alone.rc, HDD_OK);
    for (int t = 0; t < 4; t++) run[t].p = p;
    test_threads_run(4, shared_thread, run, sizeof run[0]);
    for (int t = 0; t < 4; t++) {
        assert_int_equal(run[t].rc, HDD_OK);
        assert_memory_equal(run[t].x, alone.x, sizeof alone.x);
    }
    hdd_rotor_model *m1;
    assert_int_equal(hdd_rotor_model_create(1, &m1, NULL), HDD_OK);
    m1->mass[0] = 0.3;
    m1->inertia[0] = 0.01;
    m1->k_whirl[0] = 1e7;
    m1->k_torsion[0] = 1e4;
    hdd_rotor_plan *p1;
    hdd_rotor_work *w1;
    assert_int_equal(hdd_rotor_plan_create(m1, NULL, &p1, NULL), HDD_OK);
    assert_int_equal(hdd_rotor_work_create(p1, &w1, NULL), HDD_OK);
    double x[8][4];
    assert_int_equal(hdd_rotor_response_modal(p, w1, 3000, x[0], x[1], x[2], x[3]), HDD_EINVAL);
    hdd_rotor_work_free(w1);
    hdd_rotor_plan_free(p1);
    hdd_rotor_model_free(m1);
    hdd_rotor_plan_free(p);
    hdd_rotor_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_4_2),           cmocka_unit_test(test_uniform_chain_closed_form),
        cmocka_unit_test(test_modal_equals_direct), cmocka_unit_test(test_single_station_analytic),
        cmocka_unit_test(test_bad_models),          cmocka_unit_test(test_undamped_resonance),
        cmocka_unit_test(test_plan_shared_by_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
