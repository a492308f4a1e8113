/* test_fe_beam.c: the B31 Timoshenko beam against closed forms.
 * - cantilever bending in both planes against the Euler-Bernoulli roots beta_n L, with
 *   the error falling at least as h^4 (cubic Hermite limit of the element);
 * - torsion and axial modes of a clamped-free bar, (2n-1) pi / 2 roots, error ~ h^2;
 * - a thick simply supported beam against the exact Timoshenko frequency equation, far
 *   from Euler-Bernoulli (so shear and rotary inertia are really in the element);
 * - invariance of the frequencies under a rigid rotation of the beam and its n1;
 * - element matrices: symmetric, six zero-energy rigid modes, mass = rho A L. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "fe_testmodels.h"
#include "fe/fe_internal.h"
#include "support/fe_solve.h"

static const double E = 210e9, NU = 0.3, RHO = 7800;
static const double BL[4] = {1.8751040687119611, 4.6940911329741745, 7.8547574382376126, 10.995540734875467};

/* Fraction of a mode's squared shape in DOF d (0..5) over all nodes, rotations weighted
 * by a length of 1 cm: enough to outweigh roundoff translations of a torsion mode, small
 * against the beams' length so that bending modes count as translations. */
static double dof_share(const hdd_fe_modes *r, size_t k, int d)
{
    double num = 0, den = 0;
    for (size_t i = 0; i < 6 * r->nnodes; i++) {
        double v = r->shape[k * 6 * r->nnodes + i] * (i % 6 < 3 ? 1.0 : 0.01);
        if ((int)(i % 6) == d) num += v * v;
        den += v * v;
    }
    return den > 0 ? num / den : 0;
}

/* First n frequencies of the modes dominated by DOF d. */
static int pick(const hdd_fe_modes *r, int d, double *f, int n)
{
    int c = 0;
    for (size_t k = 0; k < r->nmodes && c < n; k++)
        if (dof_share(r, k, d) > 0.9) f[c++] = r->freq_hz[k];
    return c;
}

static void test_cantilever_bending_both_planes(void **state)
{
    (void)state;
    /* slender (L/a = 1000): Timoshenko differs from Euler-Bernoulli by about
     * (beta r / L)^2 (1 + E / kappa G), which bounds the final comparison */
    double a = 1e-3, b = 0.5e-3, L = 1.0, dir[3] = {1, 0, 0}, dim[2] = {a, b}, n1[3] = {0, 1, 0};
    double A = a * b, Izz = b * a * a * a / 12, Iyy = a * b * b * b / 12;
    double kappa = 10 * (1 + NU) / (12 + 11 * NU), G = E / (2 * (1 + NU));
    double f[4][2][3];
    for (int lvl = 0; lvl < 4; lvl++) {
        int nel = 4 << lvl;
        hdd_fe_model *m = fe_beam(nel, L, dir, HDD_FE_RECT, dim, n1, E, NU, RHO, 1);
        hdd_fe_modes *r = fe_solve(m, 10, HDD_FE_DOF_ALL);
        for (int plane = 0; plane < 2; plane++)
            assert_int_equal(pick(r, plane == 0 ? 1 : 2, f[lvl][plane], 3), 3);
        hdd_fe_modes_free(r);
        hdd_fe_model_free(m);
    }
    for (int plane = 0; plane < 2; plane++) {
        double I = plane == 0 ? Izz : Iyy;
        for (int k = 0; k < 3; k++) {
            double exact = BL[k] * BL[k] / (2 * M_PI * L * L) * sqrt(E * I / (RHO * A));
            double shear = BL[k] * BL[k] * I / (A * L * L) * (1 + E / (kappa * G));
            double err = fabs(f[3][plane][k] - exact) / exact;
            /* order from successive differences: independent of the reference */
            double rate = log2(fabs(f[0][plane][k] - f[1][plane][k]) / fabs(f[1][plane][k] - f[2][plane][k]));
            if (getenv("FE_DEBUG"))
                fprintf(stderr, "plane %d k %d err %.3e bound %.3e rate %.2f\n", plane, k, err, shear, rate);
            assert_true(err < shear + 1e-6);
            assert_true(f[3][plane][k] < exact); /* shear and rotary inertia soften */
            assert_true(rate > 3.5);
        }
    }
}

static void test_torsion_and_axial(void **state)
{
    (void)state;
    double r0 = 0.01, L = 0.5, dir[3] = {0, 0, 1}, dim[1] = {r0}, n1[3] = {1, 0, 0};
    double G = E / (2 * (1 + NU));
    double prev[2] = {0, 0}, rate[2] = {0, 0};
    for (int nel = 8; nel <= 32; nel *= 2) {
        hdd_fe_model *m = fe_beam(nel, L, dir, HDD_FE_CIRC, dim, n1, E, NU, RHO, 1);
        /* keep uz (axial) and rz (torsion) only: the other DOFs are bending */
        hdd_fe_modes *r = fe_solve(m, 4, (1u << 2) | (1u << 5));
        double ft[2], fa[2];
        assert_int_equal(pick(r, 5, ft, 2), 2);
        assert_int_equal(pick(r, 2, fa, 2), 2);
        for (int k = 0; k < 2; k++) {
            double c = (2 * k + 1) / (4 * L);
            double et = fabs(ft[k] - c * sqrt(G / RHO)) / (c * sqrt(G / RHO)); /* J = Ip for a circle */
            double ea = fabs(fa[k] - c * sqrt(E / RHO)) / (c * sqrt(E / RHO));
            if (k == 1) {
                if (prev[0] > 0) rate[0] = log2(prev[0] / et);
                if (prev[1] > 0) rate[1] = log2(prev[1] / ea);
                prev[0] = et;
                prev[1] = ea;
            }
            if (getenv("FE_DEBUG")) fprintf(stderr, "nel %d k %d et %.3e ea %.3e\n", nel, k, et, ea);
            if (nel == 32) assert_true(et < 2e-3 && ea < 2e-3);
        }
        hdd_fe_modes_free(r);
        hdd_fe_model_free(m);
    }
    assert_true(rate[0] > 1.9 && rate[0] < 2.1); /* linear elements, consistent mass: h^2 */
    assert_true(rate[1] > 1.9 && rate[1] < 2.1);
}

/* Lower root omega^2 of the simply supported Timoshenko beam, wavenumber k. */
static double timoshenko_ss(double k, double A, double I, double kappa)
{
    double G = E / (2 * (1 + NU)), kGA = kappa * G * A;
    /* (kGA k^2 - rhoA w2)(EI k^2 + kGA - rhoI w2) - (kGA k)^2 = 0 */
    double a2 = RHO * A * RHO * I;
    double a1 = -(kGA * k * k * RHO * I + RHO * A * (E * I * k * k + kGA));
    double a0 = kGA * k * k * (E * I * k * k + kGA) - kGA * kGA * k * k;
    double disc = sqrt(a1 * a1 - 4 * a2 * a0);
    return (-a1 - disc) / (2 * a2);
}

static void test_thick_beam_against_timoshenko(void **state)
{
    (void)state;
    double a = 0.1, L = 0.5, dir[3] = {1, 0, 0}, dim[2] = {a, a}, n1[3] = {0, 1, 0};
    hdd_fe_model *m = fe_beam(64, L, dir, HDD_FE_RECT, dim, n1, E, NU, RHO, 0);
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 4, fe_at(40), NULL)); /* pin, and stop twist */
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 65, 2, 3, fe_at(41), NULL));
    hdd_fe_modes *r = fe_solve(m, 8, (1u << 0) | (1u << 1) | (1u << 5)); /* x-y plane: ux, uy, rz */
    double A = a * a, I = a * a * a * a / 12, kappa = 10 * (1 + NU) / (12 + 11 * NU), f[3];
    assert_int_equal(pick(r, 1, f, 3), 3);
    for (int n = 1; n <= 3; n++) {
        double k = n * M_PI / L;
        double ft = sqrt(timoshenko_ss(k, A, I, kappa)) / (2 * M_PI);
        double feb = k * k * sqrt(E * I / (RHO * A)) / (2 * M_PI);
        assert_true(fabs(f[n - 1] - ft) / ft < 1e-3 * n * n); /* discretisation, 64 elements */
        assert_true((feb - ft) / ft > 0.05 * n);              /* the beam is really thick */
    }
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

static void test_rotation_invariance(void **state)
{
    (void)state;
    double dim[6] = {0.03, 0.02, 0.002, 0.003, 0.004, 0.001};
    double dx[3] = {1, 0, 0}, nx[3] = {0, 1, 0};
    double s = 1 / sqrt(14.0), dr[3] = {1 * s, 2 * s, 3 * s};
    /* rotate (dx, nx) by the rotation that takes x to dr: any n1 perpendicular to dr works
     * if it is the image of nx; build it as the image under the same rotation */
    double c = dr[0], v[3] = {0, -dr[2], dr[1]}, vs = sqrt(v[1] * v[1] + v[2] * v[2]);
    for (int i = 0; i < 3; i++)
        v[i] /= vs;
    double th = acos(c), ct = cos(th), st = sin(th);
    /* Rodrigues: R y = y ct + (v x y) st + v (v.y)(1 - ct), y = (0, 1, 0) */
    double y[3] = {0, 1, 0}, vxy[3] = {v[1] * y[2] - v[2] * y[1], v[2] * y[0] - v[0] * y[2], v[0] * y[1] - v[1] * y[0]};
    double vy = v[1], nr[3];
    for (int i = 0; i < 3; i++)
        nr[i] = y[i] * ct + vxy[i] * st + v[i] * vy * (1 - ct);
    hdd_fe_model *m1 = fe_beam(10, 0.7, dx, HDD_FE_BOX, dim, nx, E, NU, RHO, 1);
    hdd_fe_model *m2 = fe_beam(10, 0.7, dr, HDD_FE_BOX, dim, nr, E, NU, RHO, 1);
    hdd_fe_modes *r1 = fe_solve(m1, 12, HDD_FE_DOF_ALL), *r2 = fe_solve(m2, 12, HDD_FE_DOF_ALL);
    for (size_t k = 0; k < 12; k++)
        assert_true(fabs(r1->freq_hz[k] - r2->freq_hz[k]) < 1e-9 * r1->freq_hz[k]);
    hdd_fe_modes_free(r1);
    hdd_fe_modes_free(r2);
    hdd_fe_model_free(m1);
    hdd_fe_model_free(m2);
}

static void test_element_matrices(void **state)
{
    (void)state;
    const hdd_fe_beam_shape shapes[4] = {HDD_FE_RECT, HDD_FE_CIRC, HDD_FE_PIPE, HDD_FE_BOX};
    const double dims[4][6] = {{0.03, 0.01}, {0.02}, {0.02, 0.003}, {0.03, 0.02, 0.002, 0.003, 0.004, 0.001}};
    double x1[3] = {0.1, -0.2, 0.3}, x2[3] = {0.4, 0.5, -0.1}, n1[3] = {0.3, -0.7, 0.2};
    double L = sqrt(0.09 + 0.49 + 0.16);
    for (int s = 0; s < 4; s++) {
        hdd_fe_beam_section sec;
        memset(&sec, 0, sizeof sec);
        sec.shape = shapes[s];
        memcpy(sec.dim, dims[s], sizeof sec.dim);
        hdd_fe_beam_props p;
        const char *why;
        assert_int_equal(hdd_fe_beam_section_props(&sec, NU, &p, &why), HDD_OK);
        double K[144], M[144];
        assert_int_equal(hdd_fe_beam_matrices(x1, x2, n1, &p, E, E / 2.6, RHO, K, M), HDD_OK);
        double kmax = 0;
        for (int i = 0; i < 144; i++)
            kmax = fmax(kmax, fabs(K[i]));
        for (int i = 0; i < 12; i++)
            for (int j = 0; j < 12; j++) {
                assert_true(fabs(K[i * 12 + j] - K[j * 12 + i]) <= 1e-13 * kmax);
                assert_true(fabs(M[i * 12 + j] - M[j * 12 + i]) <= 1e-13 * RHO * p.A * L);
            }
        /* rigid motions: translations and rotations about the origin give zero force, and
         * M sees the mass rho A L in each translation */
        for (int d = 0; d < 6; d++) {
            double u[12] = {0};
            for (int nd = 0; nd < 2; nd++) {
                const double *x = nd ? x2 : x1;
                if (d < 3)
                    u[6 * nd + d] = 1;
                else {
                    int a = d - 3;
                    double e[3] = {0, 0, 0};
                    e[a] = 1;
                    u[6 * nd + 0] = e[1] * x[2] - e[2] * x[1];
                    u[6 * nd + 1] = e[2] * x[0] - e[0] * x[2];
                    u[6 * nd + 2] = e[0] * x[1] - e[1] * x[0];
                    u[6 * nd + 3 + a] = 1;
                }
            }
            double f = 0, mu = 0;
            for (int i = 0; i < 12; i++) {
                double ki = 0, mi = 0;
                for (int j = 0; j < 12; j++) {
                    ki += K[j * 12 + i] * u[j];
                    mi += M[j * 12 + i] * u[j];
                }
                f = fmax(f, fabs(ki));
                mu += u[i] * mi;
            }
            assert_true(f < 1e-9 * kmax);
            if (d < 3) assert_true(fabs(mu - RHO * p.A * L) < 1e-12 * RHO * p.A * L);
        }
    }
    /* closed-form section properties */
    hdd_fe_beam_section sec;
    memset(&sec, 0, sizeof sec);
    hdd_fe_beam_props p;
    const char *why;
    sec.shape = HDD_FE_PIPE;
    sec.dim[0] = 0.02;
    sec.dim[1] = 0.02; /* t = r: solid */
    assert_int_equal(hdd_fe_beam_section_props(&sec, NU, &p, &why), HDD_OK);
    assert_true(fabs(p.Izz - M_PI * pow(0.02, 4) / 4) < 1e-15);
    sec.shape = HDD_FE_BOX; /* uniform box against outer minus inner rectangle */
    double bd[6] = {0.04, 0.02, 0.002, 0.002, 0.002, 0.002};
    memcpy(sec.dim, bd, sizeof bd);
    assert_int_equal(hdd_fe_beam_section_props(&sec, NU, &p, &why), HDD_OK);
    assert_true(fabs(p.Izz - (0.02 * pow(0.04, 3) - 0.016 * pow(0.036, 3)) / 12) < 1e-15);
    assert_true(fabs(p.A - (0.04 * 0.02 - 0.036 * 0.016)) < 1e-15);
    sec.dim[2] = 0.038; /* t1 + t3 = a: no inner cell */
    assert_int_equal(hdd_fe_beam_section_props(&sec, NU, &p, &why), HDD_EPARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cantilever_bending_both_planes),
        cmocka_unit_test(test_torsion_and_axial),
        cmocka_unit_test(test_thick_beam_against_timoshenko),
        cmocka_unit_test(test_rotation_invariance),
        cmocka_unit_test(test_element_matrices),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
