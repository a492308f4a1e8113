/* test_fe_modal.c: modal analysis of mixed models through the fe.h API.
 * - a free structure of beams, shells (S4 and S3), a point mass and a rotary inertia has
 *   exactly six zero modes, and K annihilates the six rigid-body motions;
 * - total mass, centre of mass and inertia from M equal the hand sums;
 * - dense and sparse solvers agree; modes are M-orthogonal; backward errors ~ eps;
 * - effective masses of all modes add up to the rigid-body mass in each direction;
 * - the DOF restriction of a planar frame keeps exactly its in-plane modes, and equals
 *   fixing the other DOFs; the *FREQUENCY window (dense and shift-invert LDL^T paths);
 * - springs and masses against one- and two-DOF closed forms; error paths. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "fe_testmodels.h"

static const double E = 70e9, NU = 0.33, RHO = 2700;

static int modal(hdd_fe_model *m, const hdd_fe_options *o, hdd_fe_modes **r)
{
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_fe_modal(m, o, r, &e);
    if (rc != 0) fprintf(stderr, "modal: %s (line %ld)\n", e.msg, e.line);
    return rc;
}

static hdd_fe_options opts(int nmodes)
{
    hdd_fe_options o;
    hdd_fe_options_default(&o);
    o.nmodes = nmodes;
    return o;
}

/* plate 0.2 x 0.15 (4 x 3 S4, t = 2 mm) + beam of 3 B31 from plate node 5 along x (RECT
 * 10 x 4 mm) + S3 facet + point mass and rotary inertia at the beam tip. */
static hdd_fe_model *mixed(double *mass_expected, double com[3])
{
    double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, t = 0.002;
    hdd_fe_model *m = fe_plate(4, 3, 0.2, 0.15, ex, ey, t, E, NU, RHO, 0);
    for (int i = 1; i <= 3; i++) {
        double x[3] = {0.2 + 0.1 * i, 0, 0};
        FE_OK(hdd_fe_model_add_node(m, 100 + i, x, fe_at(40), NULL));
        long nd[2] = {i == 1 ? 5 : 100 + i - 1, 100 + i};
        FE_OK(hdd_fe_model_add_element(m, 100 + i, HDD_FE_B31, nd, fe_at(41), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "BEAM", 100 + i, fe_at(41), NULL));
    }
    double dim[2] = {0.01, 0.004}, n1[3] = {0, 1, 0};
    FE_OK(hdd_fe_model_add_beam_section(m, "BEAM", "AL", HDD_FE_RECT, dim, n1, fe_at(42), NULL));
    double xt[3] = {0.25, 0.15, 0.03};
    FE_OK(hdd_fe_model_add_node(m, 200, xt, fe_at(43), NULL));
    long tri[3] = {15, 20, 200};
    FE_OK(hdd_fe_model_add_element(m, 200, HDD_FE_S3, tri, fe_at(44), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "TRI", 200, fe_at(44), NULL));
    FE_OK(hdd_fe_model_add_shell_section(m, "TRI", "AL", 0.001, fe_at(45), NULL));
    long tip[1] = {103};
    FE_OK(hdd_fe_model_add_element(m, 300, HDD_FE_MASS, tip, fe_at(46), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "PM", 300, fe_at(46), NULL));
    FE_OK(hdd_fe_model_add_mass(m, "PM", 0.05, fe_at(47), NULL));
    FE_OK(hdd_fe_model_add_element(m, 301, HDD_FE_ROTARYI, tip, fe_at(48), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "RI", 301, fe_at(48), NULL));
    double I[6] = {1e-5, 2e-5, 3e-5, 0, 0, 0};
    FE_OK(hdd_fe_model_add_rotary_inertia(m, "RI", I, fe_at(49), NULL));
    /* hand sums: tri nodes 15 (0.2, 0.1, 0), 20 (0.2, 0.15, 0), 200 (0.25, 0.15, 0.03) */
    double mp = RHO * t * 0.2 * 0.15, mb = RHO * 0.01 * 0.004 * 0.3;
    double a[3] = {0, 0.05, 0}, b[3] = {0.05, 0.05, 0.03}, c[3];
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
    double at = 0.5 * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), mt = RHO * 0.001 * at;
    double ms = 0.05;
    *mass_expected = mp + mb + mt + ms;
    double xp[3] = {0.1, 0.075, 0}, xb[3] = {0.35, 0, 0},
           xtc[3] = {(0.2 + 0.2 + 0.25) / 3, (0.1 + 0.15 + 0.15) / 3, 0.01}, xs[3] = {0.5, 0, 0};
    for (int d = 0; d < 3; d++)
        com[d] = (mp * xp[d] + mb * xb[d] + mt * xtc[d] + ms * xs[d]) / *mass_expected;
    return m;
}

static void test_free_structure(void **state)
{
    (void)state;
    double mass, com[3];
    hdd_fe_model *m = mixed(&mass, com);
    hdd_fe_options o = opts(10);
    hdd_fe_modes *r = NULL;
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_int_equal(r->nrigid, 6);
    for (int k = 0; k < 6; k++)
        assert_true(r->rigid[k] && r->freq_hz[k] == 0);
    assert_true(!r->rigid[6] && r->freq_hz[6] > 1.0);
    /* the rigid modes carry all the translational and rotational effective mass */
    for (int d = 0; d < 6; d++) {
        double sum = 0;
        for (int k = 0; k < 6; k++)
            sum += r->eff_mass[k * 6 + d];
        assert_true(fabs(sum - r->eff_total[d]) < 1e-8 * r->eff_total[d]);
    }
    for (size_t k = 6; k < r->nmodes; k++)
        assert_true(r->residual[k] < 1e-12);
    /* K annihilates rigid motions about an arbitrary point */
    hdd_fe_system *s = NULL;
    FE_OK(hdd_fe_assemble(m, 0, &s, NULL));
    size_t nd = s->ndof_all;
    double *u = malloc(nd * sizeof *u), *f = malloc(nd * sizeof *f), kmax = 0;
    for (size_t p = 0; p < s->K_all.colptr[nd]; p++)
        kmax = fmax(kmax, fabs(s->K_all.val[p]));
    double p0[3] = {0.3, -0.2, 0.1};
    for (int d = 0; d < 6; d++) {
        for (size_t i = 0; i < nd; i++) {
            const double *x = m->nodes[i / 6].x;
            double rr[3] = {x[0] - p0[0], x[1] - p0[1], x[2] - p0[2]}, e[3] = {0, 0, 0};
            int dof = (int)(i % 6);
            if (d < 3)
                u[i] = dof == d ? 1 : 0;
            else if (dof >= 3)
                u[i] = dof == d ? 1 : 0;
            else {
                e[d - 3] = 1;
                double w[3] = {e[1] * rr[2] - e[2] * rr[1], e[2] * rr[0] - e[0] * rr[2], e[0] * rr[1] - e[1] * rr[0]};
                u[i] = w[dof];
            }
        }
        hdd_fe_csc_symv(&s->K_all, u, f);
        double fmax_ = 0;
        for (size_t i = 0; i < nd; i++)
            fmax_ = fmax(fmax_, fabs(f[i]));
        assert_true(fmax_ < 1e-9 * kmax);
    }
    free(u);
    free(f);
    hdd_fe_system_free(s);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

static void test_mass_properties(void **state)
{
    (void)state;
    double mass, com[3];
    hdd_fe_model *m = mixed(&mass, com);
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 6, fe_at(50), NULL));
    hdd_fe_options o = opts(3);
    hdd_fe_modes *r = NULL;
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_int_equal(r->nrigid, 0);
    assert_true(fabs(r->total_mass - mass) < 1e-12 * mass);
    for (int d = 0; d < 3; d++)
        assert_true(fabs(r->com[d] - com[d]) < 1e-12);
    for (int d = 0; d < 3; d++)
        assert_true(r->ref[d] == m->nodes[0].x[d]); /* the fixed node */
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);

    /* point masses and a rotary inertia: the inertia tensor in closed form */
    m = fe_new();
    const double x[4][3] = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0.05}, {-0.1, 0.1, 0.3}};
    const double mm[4] = {1.0, 0.5, 0.25, 2.0};
    const double J[6] = {0.01, 0.02, 0.03, 0.001, -0.002, 0.003};
    double Iref[9] = {0};
    for (int i = 0; i < 4; i++) {
        FE_OK(hdd_fe_model_add_node(m, i + 1, x[i], fe_at(1), NULL));
        long nd[1] = {i + 1};
        char name[8];
        snprintf(name, sizeof name, "M%d", i);
        FE_OK(hdd_fe_model_add_element(m, 10 + i, HDD_FE_MASS, nd, fe_at(2), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, name, 10 + i, fe_at(2), NULL));
        FE_OK(hdd_fe_model_add_mass(m, name, mm[i], fe_at(3), NULL));
        for (int d = 1; d <= 6; d++) { /* ground springs in every DOF */
            long id = 100 + 10 * i + d;
            char sn[8];
            snprintf(sn, sizeof sn, "K%ld", id);
            FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_SPRING1, nd, fe_at(4), NULL));
            FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, sn, id, fe_at(4), NULL));
            FE_OK(hdd_fe_model_add_spring(m, sn, d, 0, 1e4 * d, fe_at(5), NULL));
        }
        double r2 = x[i][0] * x[i][0] + x[i][1] * x[i][1] + x[i][2] * x[i][2];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Iref[b * 3 + a] += mm[i] * ((a == b) * r2 - x[i][a] * x[i][b]);
    }
    long n4[1] = {4};
    FE_OK(hdd_fe_model_add_element(m, 50, HDD_FE_ROTARYI, n4, fe_at(6), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "RI", 50, fe_at(6), NULL));
    FE_OK(hdd_fe_model_add_rotary_inertia(m, "RI", J, fe_at(7), NULL));
    const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    for (int k = 0; k < 6; k++) {
        Iref[ij[k][1] * 3 + ij[k][0]] += J[k];
        if (ij[k][0] != ij[k][1]) Iref[ij[k][0] * 3 + ij[k][1]] += J[k];
    }
    o = opts(4);
    o.has_ref = 1; /* about the origin */
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_true(fabs(r->total_mass - 3.75) < 1e-14);
    for (int k = 0; k < 9; k++)
        assert_true(fabs(r->inertia[k] - Iref[k]) < 1e-14);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

static void test_dense_vs_sparse(void **state)
{
    (void)state;
    double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    hdd_fe_model *m = fe_plate(12, 8, 0.3, 0.2, ex, ey, 0.002, E, NU, RHO, 0);
    for (int j = 0; j <= 8; j++)
        FE_OK(hdd_fe_model_add_boundary(m, NULL, 1 + 13 * j, 1, 6, fe_at(1), NULL));
    hdd_fe_options o = opts(10);
    hdd_fe_modes *rd = NULL, *rs = NULL;
    o.solver = HDD_FE_SOLVER_DENSE;
    assert_int_equal(modal(m, &o, &rd), HDD_OK);
    o.solver = HDD_FE_SOLVER_SPARSE;
    assert_int_equal(modal(m, &o, &rs), HDD_OK);
    assert_non_null(strstr(rd->solver, "dense"));
    assert_non_null(strstr(rs->solver, "sparse"));
    hdd_fe_system *s = NULL;
    FE_OK(hdd_fe_assemble(m, 0, &s, NULL));
    size_t nd = s->ndof_all;
    double *w = malloc(nd * sizeof *w);
    for (size_t k = 0; k < 10; k++) {
        assert_true(fabs(rd->freq_hz[k] - rs->freq_hz[k]) < 1e-9 * rd->freq_hz[k]);
        assert_true(rd->residual[k] < 1e-13 && rs->residual[k] < 1e-13);
        const double *a = rd->shape + k * nd, *b = rs->shape + k * nd;
        double ab = 0, aa = 0, bb = 0;
        for (size_t i = 0; i < nd; i++) {
            ab += a[i] * b[i];
            aa += a[i] * a[i];
            bb += b[i] * b[i];
        }
        assert_true(fabs(fabs(ab) / sqrt(aa * bb) - 1) < 1e-8);
        /* M-orthogonality and generalised mass */
        hdd_fe_csc_symv(&s->M_all, a, w);
        for (size_t l = 0; l < 10; l++) {
            const double *c = rd->shape + l * nd;
            double cm = 0;
            for (size_t i = 0; i < nd; i++)
                cm += c[i] * w[i];
            if (l == k)
                assert_true(fabs(cm - rd->gen_mass[k]) < 1e-12 * rd->gen_mass[k]);
            else
                assert_true(fabs(cm) < 1e-10 * sqrt(rd->gen_mass[k] * rd->gen_mass[l]));
        }
    }
    free(w);
    hdd_fe_system_free(s);
    hdd_fe_modes_free(rd);
    hdd_fe_modes_free(rs);
    hdd_fe_model_free(m);
}

static void test_effective_mass_sum(void **state)
{
    (void)state;
    double dir[3] = {0.6, 0.8, 0}, dim[2] = {0.01, 0.02}, n1[3] = {0, 0, 1};
    hdd_fe_model *m = fe_beam(5, 0.5, dir, HDD_FE_RECT, dim, n1, E, NU, RHO, 1);
    hdd_fe_options o = opts(30); /* all 30 free DOFs */
    hdd_fe_modes *r = NULL;
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_int_equal(r->nmodes, 30);
    for (int d = 0; d < 6; d++) {
        double sum = 0;
        for (int k = 0; k < 30; k++)
            sum += r->eff_mass[k * 6 + d];
        assert_true(fabs(sum - r->eff_total[d]) < 1e-9 * r->eff_total[d]);
        for (int k = 0; k < 30; k++) /* eff = Gamma^2 * gen_mass */
            assert_true(fabs(r->eff_mass[k * 6 + d] - r->partic[k * 6 + d] * r->partic[k * 6 + d] * r->gen_mass[k]) <=
                        1e-12 * r->eff_total[d]);
    }
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

/* Planar L frame in the x-y plane, clamped at node 1. */
static hdd_fe_model *frame(int extra_bc)
{
    hdd_fe_model *m = fe_new();
    fe_material(m, "AL", E, NU, RHO);
    for (int i = 0; i <= 8; i++) {
        double x[3] = {i <= 4 ? 0.1 * i : 0.4, i <= 4 ? 0 : 0.1 * (i - 4), 0};
        FE_OK(hdd_fe_model_add_node(m, i + 1, x, fe_at(1), NULL));
    }
    for (int i = 0; i < 8; i++) {
        long nd[2] = {i + 1, i + 2};
        FE_OK(hdd_fe_model_add_element(m, i + 1, HDD_FE_B31, nd, fe_at(2), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "F", i + 1, fe_at(2), NULL));
    }
    double dim[2] = {0.01, 0.006}, n1[3] = {0, 0, 1};
    FE_OK(hdd_fe_model_add_beam_section(m, "F", "AL", HDD_FE_RECT, dim, n1, fe_at(3), NULL));
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 6, fe_at(4), NULL));
    if (extra_bc)
        for (int i = 2; i <= 9; i++)
            FE_OK(hdd_fe_model_add_boundary(m, NULL, i, 3, 5, fe_at(5), NULL));
    return m;
}

static void test_dof_restriction(void **state)
{
    (void)state;
    hdd_fe_model *m = frame(0);
    hdd_fe_options o = opts(24);
    hdd_fe_modes *full = NULL, *plane = NULL, *bc = NULL;
    assert_int_equal(modal(m, &o, &full), HDD_OK);
    o.nmodes = 6;
    hdd_error e;
    hdd_error_clear(&e);
    FE_OK(hdd_fe_dofs_parse("ux,uy,rz", &o.dof_mask, &e));
    assert_int_equal(modal(m, &o, &plane), HDD_OK);
    assert_int_equal(plane->ndof_free, 8 * 3);
    /* each in-plane frequency is one of the full model's (planar frame: decoupled) */
    for (size_t k = 0; k < plane->nmodes; k++) {
        double best = 1;
        for (size_t l = 0; l < full->nmodes; l++)
            best = fmin(best, fabs(full->freq_hz[l] - plane->freq_hz[k]) / plane->freq_hz[k]);
        assert_true(best < 1e-9);
        /* and has no out-of-plane motion */
        for (size_t i = 0; i < 6 * plane->nnodes; i++)
            if (i % 6 >= 2 && i % 6 <= 4) assert_true(plane->shape[k * 6 * plane->nnodes + i] == 0);
    }
    /* the restriction equals fixing uz, rx, ry by boundary conditions */
    hdd_fe_model *m2 = frame(1);
    o.dof_mask = HDD_FE_DOF_ALL;
    assert_int_equal(modal(m2, &o, &bc), HDD_OK);
    for (size_t k = 0; k < 6; k++)
        assert_true(fabs(bc->freq_hz[k] - plane->freq_hz[k]) < 1e-10 * bc->freq_hz[k]);
    hdd_fe_modes_free(full);
    hdd_fe_modes_free(plane);
    hdd_fe_modes_free(bc);
    hdd_fe_model_free(m);
    hdd_fe_model_free(m2);
}

static void test_frequency_window(void **state)
{
    (void)state;
    double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0};
    for (int big = 0; big < 2; big++) {
        int nx = big ? 16 : 6, ny = big ? 12 : 4;
        hdd_fe_model *m = fe_plate(nx, ny, 0.3, 0.2, ex, ey, 0.002, E, NU, RHO, 0);
        for (int j = 0; j <= ny; j++)
            FE_OK(hdd_fe_model_add_boundary(m, NULL, 1 + (nx + 1) * j, 1, 6, fe_at(1), NULL));
        hdd_fe_options o = opts(12);
        hdd_fe_modes *all = NULL, *win = NULL;
        assert_int_equal(modal(m, &o, &all), HDD_OK);
        double lo = 0.5 * (all->freq_hz[2] + all->freq_hz[3]), hi = 0.5 * (all->freq_hz[8] + all->freq_hz[9]);
        FE_OK(hdd_fe_model_set_frequency(m, 20, &lo, &hi, fe_at(9), NULL));
        o.nmodes = 0; /* from *FREQUENCY */
        assert_int_equal(modal(m, &o, &win), HDD_OK);
        assert_int_equal(win->nmodes, 6); /* modes 4..9 */
        for (size_t k = 0; k < 6; k++) {
            assert_true(fabs(win->freq_hz[k] - all->freq_hz[k + 3]) < 1e-9 * all->freq_hz[k + 3]);
            assert_true(win->residual[k] < 1e-12);
        }
        hdd_fe_modes_free(all);
        hdd_fe_modes_free(win);
        hdd_fe_model_free(m);
    }
}

static hdd_fe_model *mass_spring(int two, int rot)
{
    hdd_fe_model *m = fe_new();
    double x0[3] = {0, 0, 0}, x1[3] = {1, 0, 0};
    FE_OK(hdd_fe_model_add_node(m, 1, x0, fe_at(1), NULL));
    FE_OK(hdd_fe_model_add_node(m, 2, x1, fe_at(1), NULL));
    long n1[1] = {1}, n2[1] = {2}, n12[2] = {1, 2};
    if (rot) {
        double I[6] = {0, 0, 0.2, 0, 0, 0};
        FE_OK(hdd_fe_model_add_element(m, 1, HDD_FE_ROTARYI, n1, fe_at(2), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "R", 1, fe_at(2), NULL));
        FE_OK(hdd_fe_model_add_rotary_inertia(m, "R", I, fe_at(3), NULL));
    } else {
        FE_OK(hdd_fe_model_add_element(m, 1, HDD_FE_MASS, n1, fe_at(2), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "A", 1, fe_at(2), NULL));
        FE_OK(hdd_fe_model_add_mass(m, "A", 2.0, fe_at(3), NULL));
    }
    if (two) {
        FE_OK(hdd_fe_model_add_element(m, 2, HDD_FE_MASS, n2, fe_at(4), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "B", 2, fe_at(4), NULL));
        FE_OK(hdd_fe_model_add_mass(m, "B", 3.0, fe_at(5), NULL));
        FE_OK(hdd_fe_model_add_element(m, 3, HDD_FE_SPRING2, n12, fe_at(6), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "S", 3, fe_at(6), NULL));
        FE_OK(hdd_fe_model_add_spring(m, "S", 1, 1, 600.0, fe_at(7), NULL));
    } else {
        FE_OK(hdd_fe_model_add_element(m, 3, HDD_FE_SPRING1, n1, fe_at(6), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "S", 3, fe_at(6), NULL));
        FE_OK(hdd_fe_model_add_spring(m, "S", rot ? 6 : 1, 0, 500.0, fe_at(7), NULL));
    }
    return m;
}

static void test_springs_and_masses(void **state)
{
    (void)state;
    hdd_fe_modes *r = NULL;
    hdd_fe_options o = opts(1);
    o.dof_mask = 1u; /* ux */
    hdd_fe_model *m = mass_spring(0, 0);
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_int_equal(r->nmodes, 1);
    assert_true(fabs(r->omega2[0] - 250.0) < 1e-12 * 250);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);

    m = mass_spring(1, 0); /* two masses, one spring: a rigid mode and k (1/m1 + 1/m2) */
    o.nmodes = 2;
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_int_equal(r->nmodes, 2);
    assert_int_equal(r->nrigid, 1);
    assert_true(r->rigid[0] && r->omega2[0] == 0);
    assert_true(fabs(r->omega2[1] - 600.0 * (1 / 2.0 + 1 / 3.0)) < 1e-10 * 500);
    assert_true(fabs(r->eff_mass[0] - 5.0) < 1e-10); /* the rigid mode carries both masses */
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);

    m = mass_spring(0, 1); /* rotary inertia on a torsion spring */
    o.nmodes = 1;
    o.dof_mask = 1u << 5;
    assert_int_equal(modal(m, &o, &r), HDD_OK);
    assert_true(fabs(r->omega2[0] - 2500.0) < 1e-10 * 2500);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

static void test_errors(void **state)
{
    (void)state;
    hdd_fe_model *m = mass_spring(0, 0);
    hdd_fe_options o = opts(1);
    hdd_fe_modes *r = NULL;
    hdd_error e;
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 6, fe_at(9), NULL));
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_modal(m, &o, &r, &e), HDD_EINVAL); /* nothing free */
    assert_null(r);
    o.tol = -1;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_modal(m, &o, &r, &e), HDD_EINVAL);
    hdd_fe_model_free(m);
    m = mass_spring(0, 0);
    long bad[1] = {77};
    FE_OK(hdd_fe_model_add_element(m, 9, HDD_FE_MASS, bad, fe_at(33), NULL));
    o = opts(1);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_modal(m, &o, &r, &e), HDD_EPARSE);
    assert_int_equal(e.line, 33);
    assert_null(r);
    hdd_fe_model_free(m);
    hdd_fe_modes_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_structure),     cmocka_unit_test(test_mass_properties),
        cmocka_unit_test(test_dense_vs_sparse),    cmocka_unit_test(test_effective_mass_sum),
        cmocka_unit_test(test_dof_restriction),    cmocka_unit_test(test_frequency_window),
        cmocka_unit_test(test_springs_and_masses), cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
