/* test_fe_shell.c: the S3/S4 shells against closed forms.
 * - (hard) simply supported rectangular plate against the exact Mindlin frequencies, which
 *   at t/a = 1e-4 equal Kirchhoff's f_mn = (pi/2) ((m/a)^2 + (n/b)^2) sqrt(D / rho t) to
 *   1e-7: h^2 convergence for t/a = 1e-2 and 1e-4 (a locking element would be orders of
 *   magnitude off at 1e-4);
 * - moderately thick plate (t/a = 0.1) against the exact Mindlin solution (hard simple
 *   support), which differs from Kirchhoff by several per cent;
 * - membrane and bending patch tests on the distorted MacNeal-Harder patch: linear
 *   displacement / constant curvature fields reproduced to roundoff;
 * - one element's stiffness has exactly six zero eigenvalues (no spurious modes);
 * - frequencies invariant under rotation of the plate in space. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "fe_testmodels.h"
#include "fe/fe_internal.h"
#include "support/fe_solve.h"

extern void dposv_(const char *uplo, const int *n, const int *nrhs, double *a, const int *lda, double *b,
                   const int *ldb, int *info, size_t);
extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w, double *work,
                   const int *lwork, int *info, size_t, size_t);

static const double E = 70e9, NU = 0.3, RHO = 2700;
static const double EX[3] = {1, 0, 0}, EY[3] = {0, 1, 0};

/* Simply supported edges: w = 0 and the in-plane motion fixed; hard = also the rotation
 * about the edge normal (tangential rotation of the normal) fixed. */
static void support_edges(hdd_fe_model *m, int nx, int ny, int hard)
{
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            long id = 1 + i + j * (nx + 1);
            if (i == 0 || i == nx || j == 0 || j == ny)
                FE_OK(hdd_fe_model_add_boundary(m, NULL, id, 1, 3, fe_at(30), NULL));
            if (hard && (i == 0 || i == nx)) FE_OK(hdd_fe_model_add_boundary(m, NULL, id, 4, 4, fe_at(31), NULL));
            if (hard && (j == 0 || j == ny)) FE_OK(hdd_fe_model_add_boundary(m, NULL, id, 5, 5, fe_at(32), NULL));
        }
}

static double kirchhoff(int mm, int nn, double a, double b, double t)
{
    double D = E * t * t * t / (12 * (1 - NU * NU));
    return M_PI / 2 * ((mm / a) * (mm / a) + (nn / b) * (nn / b)) * sqrt(D / (RHO * t));
}

/* Exact Mindlin frequency (Hz) of the hard simply supported plate, mode (m, n): with
 * k^2 = (m pi / a)^2 + (n pi / b)^2 the flexural branch is the lower root of
 * (kGt k^2 - rho t w2)(D k^2 + kGt - rho I w2) - kGt^2 k^2 = 0, I = t^3 / 12. */
static double mindlin(int mm, int nn, double a, double b, double t)
{
    double kappa = 5.0 / 6.0, G = E / (2 * (1 + NU));
    double k2 = M_PI * M_PI * ((mm / a) * (mm / a) + (nn / b) * (nn / b));
    double D = E * t * t * t / (12 * (1 - NU * NU)), kGt = kappa * G * t, I = t * t * t / 12;
    double a2 = RHO * t * RHO * I, a1 = -(kGt * k2 * RHO * I + RHO * t * (D * k2 + kGt));
    double a0 = kGt * k2 * (D * k2 + kGt) - kGt * kGt * k2;
    /* the lower root, in the cancellation-free form 2 a0 / (-a1 + sqrt(disc)) */
    return sqrt(2 * a0 / (-a1 + sqrt(a1 * a1 - 4 * a2 * a0))) / (2 * M_PI);
}

static void plate_convergence(int tri, double t)
{
    double a = 1.0, b = 0.7;
    /* first three modes: (1,1), (2,1), (1,2) for b/a = 0.7 */
    double fm[3] = {mindlin(1, 1, a, b, t), mindlin(2, 1, a, b, t), mindlin(1, 2, a, b, t)};
    /* Mindlin tends to Kirchhoff: at t/a = 1e-4 they agree to 1e-7 */
    if (t < 1e-3)
        for (int k = 0; k < 3; k++) {
            int mm = k == 1 ? 2 : 1, nn = k == 2 ? 2 : 1;
            assert_true(fabs(fm[k] - kirchhoff(mm, nn, a, b, t)) < 1e-6 * fm[k]);
        }
    double err[3][3];
    for (int lvl = 0; lvl < 3; lvl++) {
        int nx = 8 << lvl, ny = (int)(0.7 * nx + 0.5);
        hdd_fe_model *m = fe_plate(nx, ny, a, b, EX, EY, t, E, NU, RHO, tri);
        support_edges(m, nx, ny, 1);
        hdd_fe_modes *r = fe_solve(m, 3, HDD_FE_DOF_ALL);
        for (int k = 0; k < 3; k++) {
            err[lvl][k] = fabs(r->freq_hz[k] - fm[k]) / fm[k];
            if (getenv("FE_DEBUG"))
                fprintf(stderr, "tri %d t %g nx %d mode %d f %.5f err %.2e res %.1e\n", tri, t, nx, k, r->freq_hz[k],
                        err[lvl][k], r->residual[k]);
            assert_true(r->residual[k] < 1e-12); /* backward error: a stable solver gives ~eps */
        }
        hdd_fe_modes_free(r);
        hdd_fe_model_free(m);
    }
    for (int k = 0; k < 3; k++) {
        /* 32 x 22 mesh: within 0.3 %; h^2 convergence: 16x from 8 to 32, asserted > 8x */
        assert_true(err[2][k] < 3e-3);
        assert_true(err[0][k] / err[2][k] > 8.0);
    }
}

static void test_ss_plate_s4(void **state)
{
    (void)state;
    plate_convergence(0, 0.01);
    plate_convergence(0, 1e-4);
}

static void test_ss_plate_s3(void **state)
{
    (void)state;
    plate_convergence(1, 0.01);
    plate_convergence(1, 1e-4);
}

static void test_thick_plate_mindlin(void **state)
{
    (void)state;
    double a = 1.0, t = 0.1, kappa = 5.0 / 6.0, G = E / (2 * (1 + NU));
    int nx = 24;
    for (int tri = 0; tri < 2; tri++) {
        hdd_fe_model *m = fe_plate(nx, nx, a, a, EX, EY, t, E, NU, RHO, tri);
        support_edges(m, nx, nx, 1);
        hdd_fe_modes *r = fe_solve(m, 1, HDD_FE_DOF_ALL);
        double k2 = 2 * M_PI * M_PI / (a * a), D = E * t * t * t / (12 * (1 - NU * NU)), kGt = kappa * G * t;
        double I = t * t * t / 12;
        /* (kGt k^2 - rho t w2)(D k^2 + kGt - rho I w2) - kGt^2 k^2 = 0, lower root */
        double a2 = RHO * t * RHO * I, a1 = -(kGt * k2 * RHO * I + RHO * t * (D * k2 + kGt));
        double a0 = kGt * k2 * (D * k2 + kGt) - kGt * kGt * k2;
        double fm = sqrt((-a1 - sqrt(a1 * a1 - 4 * a2 * a0)) / (2 * a2)) / (2 * M_PI);
        double fk = kirchhoff(1, 1, a, a, t);
        if (getenv("FE_DEBUG"))
            fprintf(stderr, "thick tri %d f %.4f mindlin %.4f kirchhoff %.4f\n", tri, r->freq_hz[0], fm, fk);
        assert_true(fabs(r->freq_hz[0] - fm) / fm < 0.01);
        assert_true((fk - fm) / fm > 0.03);
        hdd_fe_modes_free(r);
        hdd_fe_model_free(m);
    }
}

/* MacNeal-Harder patch: 0.24 x 0.12 with four interior nodes. */
static const double PX[8][2] = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                                {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
static const long PQ[5][4] = {{1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8}, {5, 6, 7, 8}};

static void exact_field(int bending, const double *x, double *u)
{
    memset(u, 0, 6 * sizeof *u);
    if (!bending) {
        u[0] = 1e-3 * (1 + 2 * x[0] + 3 * x[1]);
        u[1] = 1e-3 * (-1 + 4 * x[0] - 2 * x[1]);
        u[5] = 0.5 * 1e-3 * (4 - 3);
    } else {
        double c1 = 1e-3, c2 = -2e-3, c3 = 1.5e-3;
        u[2] = 0.5 * (c1 * x[0] * x[0] + c2 * x[1] * x[1] + c3 * x[0] * x[1]);
        u[4] = -(c1 * x[0] + 0.5 * c3 * x[1]); /* th_y = beta_x = -dw/dx */
        u[3] = c2 * x[1] + 0.5 * c3 * x[0];    /* th_x = -beta_y = dw/dy */
    }
}

static void patch(int tri, int bending)
{
    hdd_fe_model *m = fe_new();
    fe_material(m, "AL", E, NU, RHO);
    for (int i = 0; i < 8; i++) {
        double x[3] = {PX[i][0], PX[i][1], 0};
        FE_OK(hdd_fe_model_add_node(m, i + 1, x, fe_at(10), NULL));
    }
    long id = 1;
    for (int q = 0; q < 5; q++) {
        if (tri) {
            long a[3] = {PQ[q][0], PQ[q][1], PQ[q][2]}, b[3] = {PQ[q][0], PQ[q][2], PQ[q][3]};
            FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S3, a, fe_at(20), NULL));
            FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P", id++, fe_at(20), NULL));
            FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S3, b, fe_at(20), NULL));
            FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P", id++, fe_at(20), NULL));
        } else {
            FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S4, PQ[q], fe_at(20), NULL));
            FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P", id++, fe_at(20), NULL));
        }
    }
    FE_OK(hdd_fe_model_add_shell_section(m, "P", "AL", 0.001, fe_at(7), NULL));
    hdd_fe_system *s = NULL;
    FE_OK(hdd_fe_assemble(m, HDD_FE_DOF_ALL, &s, NULL));
    int n = 48;
    double Kd[48 * 48] = {0}, ue[48];
    for (size_t j = 0; j < 48; j++)
        for (size_t p = s->K_all.colptr[j]; p < s->K_all.colptr[j + 1]; p++) {
            size_t i = s->K_all.rowind[p];
            Kd[j * 48 + i] = Kd[i * 48 + j] = s->K_all.val[p];
        }
    for (int k = 0; k < 8; k++)
        exact_field(bending, PX[k], ue + 6 * k);
    /* free: interior nodes 5..8, the DOFs of the field being tested */
    int fr[48], nf = 0;
    for (int k = 4; k < 8; k++)
        for (int d = 0; d < 6; d++) {
            int active = bending ? (d >= 2 && d <= 4) : (d < 2 || d == 5);
            if (active) fr[nf++] = 6 * k + d;
        }
    int isfree[48] = {0};
    for (int i = 0; i < nf; i++)
        isfree[fr[i]] = 1;
    double A[24 * 24], b[24];
    for (int i = 0; i < nf; i++) {
        b[i] = 0;
        for (int j = 0; j < n; j++)
            if (!isfree[j]) b[i] -= Kd[j * 48 + fr[i]] * ue[j];
        for (int j = 0; j < nf; j++)
            A[j * nf + i] = Kd[fr[j] * 48 + fr[i]];
    }
    int one = 1, info = 0;
    dposv_("U", &nf, &one, A, &nf, b, &nf, &info, 1);
    assert_int_equal(info, 0);
    double scale = 0, errmax = 0;
    for (int i = 0; i < nf; i++) {
        scale = fmax(scale, fabs(ue[fr[i]]));
        errmax = fmax(errmax, fabs(b[i] - ue[fr[i]]));
    }
    if (getenv("FE_DEBUG")) fprintf(stderr, "patch tri %d bending %d err %.2e of %.2e\n", tri, bending, errmax, scale);
    assert_true(errmax < 1e-9 * scale); /* roundoff of a 24-equation solve */
    hdd_fe_system_free(s);
    hdd_fe_model_free(m);
}

static void test_patch_tests(void **state)
{
    (void)state;
    for (int tri = 0; tri < 2; tri++)
        for (int bending = 0; bending < 2; bending++)
            patch(tri, bending);
}

static void test_element_rank(void **state)
{
    (void)state;
    const double xq[4][3] = {{0.1, 0.0, 0.2}, {1.1, 0.1, 0.3}, {1.3, 0.9, 0.5}, {0.0, 1.2, 0.4}};
    /* make the quad planar: project onto the plane through its first three points */
    double xp[4][3];
    memcpy(xp, xq, sizeof xp);
    double a[3], b[3], nrm[3];
    for (int d = 0; d < 3; d++) {
        a[d] = xq[1][d] - xq[0][d];
        b[d] = xq[2][d] - xq[0][d];
    }
    nrm[0] = a[1] * b[2] - a[2] * b[1];
    nrm[1] = a[2] * b[0] - a[0] * b[2];
    nrm[2] = a[0] * b[1] - a[1] * b[0];
    double nn = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]), dist = 0;
    for (int d = 0; d < 3; d++)
        dist += (xq[3][d] - xq[0][d]) * nrm[d] / nn;
    for (int d = 0; d < 3; d++)
        xp[3][d] -= dist * nrm[d] / nn;
    for (int nnode = 3; nnode <= 4; nnode++) {
        int n = 6 * nnode;
        double K[576], M[576], w[24], work[24 * 64];
        assert_int_equal(hdd_fe_shell_matrices(nnode, (const double(*)[3])xp, 0.01, E, NU, RHO, K, M), HDD_OK);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                assert_true(fabs(K[i * n + j] - K[j * n + i]) < 1e-12 * fabs(K[0]) * 1e3);
                assert_true(fabs(M[i * n + j] - M[j * n + i]) < 1e-15);
            }
        int lw = 24 * 64, info;
        dsyev_("N", "U", &n, K, &n, w, work, &lw, &info, 1, 1);
        assert_int_equal(info, 0);
        int zeros = 0;
        for (int i = 0; i < n; i++)
            zeros += fabs(w[i]) < 1e-10 * w[n - 1];
        if (getenv("FE_DEBUG"))
            fprintf(stderr, "nnode %d zero eigenvalues %d (w6 %.3e w7 %.3e max %.3e)\n", nnode, zeros, w[5], w[6],
                    w[n - 1]);
        assert_int_equal(zeros, 6);
        dsyev_("N", "U", &n, M, &n, w, work, &lw, &info, 1, 1);
        assert_true(w[0] > 0); /* consistent mass positive definite */
    }
}

static void test_rotation_invariance(void **state)
{
    (void)state;
    double s2 = 1 / sqrt(2.0), s3 = 1 / sqrt(3.0), s6 = 1 / sqrt(6.0);
    double ex[3] = {s2, -s2, 0}, ey[3] = {s6, s6, -2 * s6};
    (void)s3;
    for (int tri = 0; tri < 2; tri++) {
        hdd_fe_model *m1 = fe_plate(6, 4, 0.3, 0.2, EX, EY, 0.003, E, NU, RHO, tri);
        hdd_fe_model *m2 = fe_plate(6, 4, 0.3, 0.2, ex, ey, 0.003, E, NU, RHO, tri);
        for (int j = 0; j <= 4; j++) {
            FE_OK(hdd_fe_model_add_boundary(m1, NULL, 1 + j * 7, 1, 6, fe_at(1), NULL));
            FE_OK(hdd_fe_model_add_boundary(m2, NULL, 1 + j * 7, 1, 6, fe_at(1), NULL));
        }
        hdd_fe_modes *r1 = fe_solve(m1, 8, HDD_FE_DOF_ALL), *r2 = fe_solve(m2, 8, HDD_FE_DOF_ALL);
        for (int k = 0; k < 8; k++)
            assert_true(fabs(r1->freq_hz[k] - r2->freq_hz[k]) < 1e-8 * r1->freq_hz[k]);
        hdd_fe_modes_free(r1);
        hdd_fe_modes_free(r2);
        hdd_fe_model_free(m1);
        hdd_fe_model_free(m2);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ss_plate_s4),         cmocka_unit_test(test_ss_plate_s3),
        cmocka_unit_test(test_thick_plate_mindlin), cmocka_unit_test(test_patch_tests),
        cmocka_unit_test(test_element_rank),        cmocka_unit_test(test_rotation_invariance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
