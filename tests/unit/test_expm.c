/* test_expm.c: the matrix exponential (src/core/expm.c) against closed forms, the
 * semigroup property exp(A(t+s)) = exp(At) exp(As) on every Pade degree and the scaling
 * path, the block forms against Gamma = A^-1 (Phi - I) and the Sylvester particular
 * solution of harmonic forcing, error paths, and no allocation in hdd_expm.
 *
 * Tolerances: Higham's theta_m bound the backward error of each Pade degree by the unit
 * roundoff u = 1.1e-16; forward errors are u times a condition number that stays below ~1e3
 * for the matrices used here, hence 1e-13 relative unless stated otherwise. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/expm.h"
#include "support/tag_alloc.h"

extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b, const int *ldb,
                   int *info);

static void matmul(size_t n, const double *A, const double *B, double *C)
{
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double s = 0;
            for (size_t k = 0; k < n; k++) s += A[i + n * k] * B[k + n * j];
            C[i + n * j] = s;
        }
}

static double maxabs(size_t n, const double *A)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(A[i]) > m) m = fabs(A[i]);
    return m;
}

static double maxdiff(size_t n, const double *A, const double *B)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (fabs(A[i] - B[i]) > m) m = fabs(A[i] - B[i]);
    return m;
}

static void test_rotation(void **state)
{
    (void)state;
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(4, &w, NULL), 0);
    const double ts[] = {1e-3, 0.1, 0.7, 1.9, 4.0, 50.0, 400.0};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
        double om = 1.3, t = ts[k];
        double A[4] = {0, -om, om, 0}, E[4];
        assert_int_equal(hdd_expm(w, 2, A, 2, t, E, 2, NULL), 0);
        double c = cos(om * t), s = sin(om * t);
        double ref[4] = {c, -s, s, c};
        /* squaring s times amplifies rounding by ~2^s ~ ||A t||: relative to that */
        assert_true(maxdiff(4, E, ref) < 1e-14 * (1.0 + om * t));
    }
    hdd_expm_work_free(w);
}

/* A = V D V^-1 with known V and D. */
static void test_diagonalisable(void **state)
{
    (void)state;
    const size_t n = 3;
    double V[9] = {1, 0, 1, 2, 1, 0, 0, 3, 1}; /* columns */
    double d[3] = {-1.0, 0.5, -3.0};
    double Vi[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, Vc[9];
    memcpy(Vc, V, sizeof V);
    int nn = 3, ipiv[3], info;
    dgesv_(&nn, &nn, Vc, &nn, ipiv, Vi, &nn, &info);
    assert_int_equal(info, 0);
    double VD[9], A[9];
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) VD[i + n * j] = V[i + n * j] * d[j];
    matmul(n, VD, Vi, A);
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(3, &w, NULL), 0);
    const double ts[] = {1e-4, 4e-3, 0.05, 0.25, 0.6, 1.0, 3.0, 10.0};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
        double t = ts[k], E[9], VE[9], ref[9];
        assert_int_equal(hdd_expm(w, n, A, n, t, E, n, NULL), 0);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) VE[i + n * j] = V[i + n * j] * exp(d[j] * t);
        matmul(n, VE, Vi, ref);
        assert_true(maxdiff(9, E, ref) <= 1e-13 * maxabs(9, ref) * 10.0);
    }
    hdd_expm_work_free(w);
}

static void test_nilpotent(void **state)
{
    (void)state;
    double A[9] = {0, 0, 0, 2, 0, 0, -1, 3, 0}; /* strictly upper triangular */
    double A2[9], E[9];
    matmul(3, A, A, A2);
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(3, &w, NULL), 0);
    assert_int_equal(hdd_expm(w, 3, A, 3, 1.0, E, 3, NULL), 0);
    for (size_t i = 0; i < 9; i++) {
        double ref = A[i] + 0.5 * A2[i] + (i % 4 == 0 ? 1.0 : 0.0);
        assert_true(fabs(E[i] - ref) < 1e-14 * 10);
    }
    hdd_expm_work_free(w);
}

/* exp(A (t+s)) = exp(A t) exp(A s) for a non-normal 6x6 matrix over norms that select every
 * Pade degree (3, 5, 7, 9, 13) and the scaling path. */
static void test_semigroup(void **state)
{
    (void)state;
    const size_t n = 6;
    double A[36];
    unsigned seed = 12345u;
    for (size_t i = 0; i < 36; i++) {
        seed = seed * 1103515245u + 12345u;
        A[i] = ((double)(seed >> 8) / (double)(1u << 24)) - 0.5;
    }
    for (size_t i = 0; i < n; i++) A[i + n * i] -= 1.0; /* keep it decaying so errors stay relative */
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(n, &w, NULL), 0);
    const double ts[] = {2e-3, 0.04, 0.15, 0.35, 0.9, 3.0, 12.0};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++) {
        double t = ts[k], s = 0.37 * ts[k];
        double Et[36], Es[36], Ets[36], P[36];
        assert_int_equal(hdd_expm(w, n, A, n, t, Et, n, NULL), 0);
        assert_int_equal(hdd_expm(w, n, A, n, s, Es, n, NULL), 0);
        assert_int_equal(hdd_expm(w, n, A, n, t + s, Ets, n, NULL), 0);
        matmul(n, Et, Es, P);
        double scale = maxabs(36, Ets) + 1e-300;
        assert_true(maxdiff(36, P, Ets) <= 1e-13 * (1.0 + t) * fmax(scale, 1.0));
    }
    hdd_expm_work_free(w);
}

/* Gamma = int_0^t exp(As) ds = A^-1 (exp(At) - I) for invertible A; Gamma = t I for A = 0. */
static void test_const(void **state)
{
    (void)state;
    const size_t n = 4;
    double A[16] = {0, -4, 0, 0.5, 1, -0.3, 0, 0, 0, 1, 0, -9, 0.2, 0, 1, -0.4};
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(2 * n, &w, NULL), 0);
    double Phi[16], Gam[16], R[16], Ac[16];
    const double t = 0.8;
    assert_int_equal(hdd_expm_const(w, n, A, n, t, Phi, n, Gam, n, NULL), 0);
    memcpy(R, Phi, sizeof R);
    for (size_t i = 0; i < n; i++) R[i + n * i] -= 1.0;
    memcpy(Ac, A, sizeof Ac);
    int nn = 4, ipiv[4], info;
    dgesv_(&nn, &nn, Ac, &nn, ipiv, R, &nn, &info);
    assert_int_equal(info, 0);
    assert_true(maxdiff(16, R, Gam) < 1e-13 * maxabs(16, Gam) * 10);
    double Z[16] = {0};
    assert_int_equal(hdd_expm_const(w, n, Z, n, t, Phi, n, Gam, n, NULL), 0);
    for (size_t i = 0; i < 16; i++) {
        assert_true(fabs(Phi[i] - (i % 5 == 0 ? 1.0 : 0.0)) < 1e-15);
        assert_true(fabs(Gam[i] - (i % 5 == 0 ? t : 0.0)) < 1e-15);
    }
    hdd_expm_work_free(w);
}

/* Harmonic forcing: with P solving A P - P S = -B (Sylvester, by Kronecker product), the
 * solution is x(t) = Phi (x0 - P u0) + P u(t), u(t) = exp(S t) u0. */
static void test_harmonic(void **state)
{
    (void)state;
    const size_t n = 4;
    double A[16] = {0, -4, 0, 0.5, 1, -0.3, 0, 0, 0, 1, 0, -9, 0.2, 0, 1, -0.4};
    double B[8] = {0, 1, 0, 0.3, 0, 0.2, 0, -1};
    const double om = 6.283185307179586, t = 0.37;
    const double S[4] = {0, -om, om, 0};
    /* vec(A P - P S) = (I2 (x) A - S^T (x) I4) vec(P) */
    double K[64] = {0}, rhs[8];
    for (size_t jb = 0; jb < 2; jb++)
        for (size_t ib = 0; ib < 2; ib++)
            for (size_t j = 0; j < n; j++)
                for (size_t i = 0; i < n; i++) {
                    double v = (ib == jb ? A[i + n * j] : 0.0) - (i == j ? S[jb + 2 * ib] : 0.0);
                    K[(ib * n + i) + 8 * (jb * n + j)] = v;
                }
    for (size_t i = 0; i < 8; i++) rhs[i] = -B[i];
    int nn = 8, one = 1, ipiv[8], info;
    dgesv_(&nn, &one, K, &nn, ipiv, rhs, &nn, &info);
    assert_int_equal(info, 0);
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(6, &w, NULL), 0);
    double Phi[16], G[8];
    assert_int_equal(hdd_expm_harmonic(w, n, A, n, B, n, om, t, Phi, n, G, n, NULL), 0);
    for (int col = 0; col < 2; col++) {
        double th = col ? 0.4 : -1.1;
        double u0[2] = {sin(th), cos(th)}, ut[2] = {sin(om * t + th), cos(om * t + th)};
        for (size_t i = 0; i < n; i++) {
            double Pu0[4], x = 0;
            for (size_t r = 0; r < n; r++) Pu0[r] = rhs[r] * u0[0] + rhs[n + r] * u0[1];
            for (size_t k = 0; k < n; k++) x += Phi[i + n * k] * (-Pu0[k]);
            x += rhs[i] * ut[0] + rhs[n + i] * ut[1];
            double got = G[i] * u0[0] + G[i + n] * u0[1];
            assert_true(fabs(got - x) < 1e-13);
        }
    }
    hdd_expm_work_free(w);
}

static void test_errors(void **state)
{
    (void)state;
    hdd_expm_work *w = NULL;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_expm_work_create(0, &w, &err), HDD_EINVAL);
    assert_null(w);
    assert_int_equal(hdd_expm_work_create(2, &w, NULL), 0);
    double A[9] = {0}, E[9];
    hdd_error_clear(&err);
    assert_int_equal(hdd_expm(w, 3, A, 3, 1.0, E, 3, &err), HDD_EINVAL);
    assert_true(strstr(err.msg, "dimensions") != NULL);
    A[0] = NAN;
    assert_int_equal(hdd_expm(w, 2, A, 2, 1.0, E, 2, NULL), HDD_ENUMERIC);
    double big[4] = {1000, 0, 0, 1000};
    assert_int_equal(hdd_expm(w, 2, big, 2, 1.0, E, 2, NULL), HDD_ENUMERIC);
    assert_int_equal(hdd_expm_const(w, 2, big, 2, 1.0, E, 2, E, 2, NULL), HDD_EINVAL);
    hdd_expm_work_free(w);
    hdd_expm_work_free(NULL);
}

/* the workspace takes its memory from the creating context's allocator, once; the
 * exponentials allocate nothing, from it or from the context they are given */
static void test_no_alloc(void **state)
{
    (void)state;
    tag_alloc ta, tb;
    tag_alloc_init(&ta, 1);
    tag_alloc_init(&tb, 2);
    hdd_error ea, eb;
    tag_alloc_context(&ta, &ea);
    tag_alloc_context(&tb, &eb);
    hdd_expm_work *w;
    assert_int_equal(hdd_expm_work_create(8, &w, &ea), 0);
    long before = atomic_load(&ta.nalloc);
    assert_true(before >= 12); /* the struct, 9 matrices, the output and the pivots */
    double A[16] = {0, -4, 0, 0.5, 1, -0.3, 0, 0, 0, 1, 0, -9, 0.2, 0, 1, -0.4}, E[16], G[16];
    for (int k = 0; k < 10; k++) {
        assert_int_equal(hdd_expm(w, 4, A, 4, 0.1 * k, E, 4, &eb), 0);
        assert_int_equal(hdd_expm_const(w, 4, A, 4, 0.1 * k, E, 4, G, 4, &eb), 0);
    }
    assert_int_equal(atomic_load(&ta.nalloc), before);
    assert_int_equal(atomic_load(&ta.nrealloc), 0);
    assert_int_equal(atomic_load(&tb.nalloc), 0);
    hdd_expm_work_free(w);
    assert_int_equal(atomic_load(&ta.live), 0);
    assert_int_equal(atomic_load(&ta.live_bytes), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotation),  cmocka_unit_test(test_diagonalisable), cmocka_unit_test(test_nilpotent),
        cmocka_unit_test(test_semigroup), cmocka_unit_test(test_const),          cmocka_unit_test(test_harmonic),
        cmocka_unit_test(test_errors),    cmocka_unit_test(test_no_alloc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
