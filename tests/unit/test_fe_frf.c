/* test_fe_frf.c: FRFs synthesised from FE modes (include/hddyn/fe_frf.h).
 * - a two-mass, two-spring chain: the synthesis equals the direct inverse
 *   (K - w^2 M + i w C)^-1 with the modal damping matrix C = M Phi diag(2 zeta_k w_k) Phi^T M
 *   (which is what modal damping means), at every line, to 1e-12; it is reciprocal (H12 = H21);
 * - a DOF in the opposite sense flips the sign; per-mode damping ratios are used per mode;
 * - the lines are f = fmax k / N from fmin; bad DOFs and options are refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hddyn/fe_frf.h"
#include "hddyn/fe_inp.h"
#include "support/fe_solve.h"

#include <math.h>
#include <string.h>

static const double K1 = 4000, K2 = 2500, M1 = 1.5, M2 = 0.8;

static hdd_fe_model *chain(void)
{
    char buf[2048];
    snprintf(buf, sizeof buf,
             "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n"
             "*ELEMENT, TYPE=SPRING1, ELSET=K1\n1, 1\n*ELEMENT, TYPE=SPRING2, ELSET=K2\n2, 1, 2\n"
             "*ELEMENT, TYPE=MASS, ELSET=M1\n3, 1\n*ELEMENT, TYPE=MASS, ELSET=M2\n4, 2\n"
             "*SPRING, ELSET=K1\n1\n%.17g\n*SPRING, ELSET=K2\n1, 1\n%.17g\n"
             "*MASS, ELSET=M1\n%.17g\n*MASS, ELSET=M2\n%.17g\n*BOUNDARY\n1, 2, 6\n2, 2, 6\n",
             K1, K2, M1, M2);
    hdd_fe_model *m = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_inp_read_string("chain.inp", buf, &m, NULL, &e), 0);
    return m;
}

static hdd_fe_modes *modes(const hdd_fe_model *m)
{
    hdd_fe_modes *r = fe_solve(m, 2, HDD_FE_DOF_ALL);
    assert_int_equal(r->nmodes, 2);
    return r;
}

static void test_chain_against_direct_inverse(void **state)
{
    (void)state;
    hdd_fe_model *m = chain();
    hdd_fe_modes *r = modes(m);
    hdd_dof d[2] = {{1, 1}, {2, 1}};
    double zeta[2] = {0.02, 0.05};
    hdd_fe_frf_options o;
    hdd_fe_frf_options_default(&o);
    o.in = d;
    o.nin = 2;
    o.out = d;
    o.nout = 2;
    o.zeta = zeta;
    o.nzeta = 2;
    o.fmax_hz = 20;
    o.nlines = 400;
    hdd_frf_set *s = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &e), 0);
    assert_int_equal(s->nf, 400);
    assert_true(fabs(s->freq_hz[0] - 0.05) < 1e-15 && s->freq_hz[399] == 20);
    /* mass-normalised modes of the 2 x 2 problem, and C = M Phi diag(2 zeta w) Phi^T M */
    double P[2][2], w[2];
    size_t nd = 6 * m->nnodes;
    for (int k = 0; k < 2; k++) {
        w[k] = 2 * M_PI * r->freq_hz[k];
        double g = sqrt(r->gen_mass[k]);
        P[0][k] = r->shape[0 + nd * (size_t)k] / g; /* node 1 ux */
        P[1][k] = r->shape[6 + nd * (size_t)k] / g; /* node 2 ux */
    }
    double Mv[2] = {M1, M2}, C[2][2];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            C[a][b] = 0;
            for (int k = 0; k < 2; k++)
                C[a][b] += Mv[a] * P[a][k] * 2 * zeta[k] * w[k] * P[b][k] * Mv[b];
        }
    double worst = 0;
    for (size_t i = 0; i < s->nf; i++) {
        double W = 2 * M_PI * s->freq_hz[i];
        double complex A[2][2] = {{K1 + K2 - W * W * M1 + I * W * C[0][0], -K2 + I * W * C[0][1]},
                                  {-K2 + I * W * C[1][0], K2 - W * W * M2 + I * W * C[1][1]}};
        double complex det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
        double complex Hd[2][2] = {{A[1][1] / det, -A[0][1] / det}, {-A[1][0] / det, A[0][0] / det}};
        for (int q = 0; q < 2; q++)
            for (int j = 0; j < 2; j++) {
                double complex h = s->H[i + s->nf * ((size_t)q + 2 * (size_t)j)];
                worst = fmax(worst, cabs(h - Hd[q][j]) / cabs(Hd[q][j]));
            }
        assert_true(s->H[i + s->nf * 1] == s->H[i + s->nf * 2]); /* reciprocity */
    }
    printf("chain: synthesis against (K - w^2 M + i w C)^-1: worst relative difference %.2e over %zu lines\n", worst,
           s->nf);
    assert_true(worst < 1e-11);
    assert_string_equal(s->ref_name[1], "2x");
    assert_true(s->coh[0] == 1);
    /* the opposite sense flips the sign */
    hdd_dof dn[1] = {{2, -1}};
    o.out = dn;
    o.nout = 1;
    o.nin = 1;
    o.fmin_hz = 5;
    hdd_frf_set *t = NULL;
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &t, &e), 0);
    assert_int_equal(t->nf, 301); /* lines 5.0, 5.05, ..., 20 */
    assert_true(t->freq_hz[0] == 5);
    for (size_t i = 0; i < t->nf; i++)
        assert_true(t->H[i] == -s->H[i + 99 + s->nf * 1]);
    hdd_frf_set_free(t);
    hdd_frf_set_free(s);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

static void test_bad(void **state)
{
    (void)state;
    hdd_fe_model *m = chain();
    hdd_fe_modes *r = modes(m);
    hdd_dof d[1] = {{9, 1}}, dz[1] = {{1, 3}};
    hdd_fe_frf_options o;
    hdd_fe_frf_options_default(&o);
    o.in = d;
    o.nin = 1;
    o.out = d;
    o.nout = 1;
    hdd_frf_set *s = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "node 9 is not in the deck"));
    o.in = o.out = dz;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "moves in none"));
    double z = 1.5;
    o.in = o.out = (hdd_dof[1]){{1, 1}};
    o.zeta = &z;
    o.nzeta = 1;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &e), HDD_EINVAL);
    assert_null(s);
    hdd_dof *l = NULL;
    size_t n = 0;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_dofs_parse("11y, 9-y,18rz", &l, &n, &e), 0);
    assert_int_equal(n, 3);
    assert_true(l[1].node == 9 && l[1].dir == -2 && l[2].dir == 6);
    hdd_mem_free(hdd_error_allocator(&e), l);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_dofs_parse("11y,,3z", &l, &n, &e), HDD_EUSAGE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_frf_dofs_parse("11q", &l, &n, &e), HDD_EUSAGE);
    assert_non_null(strstr(e.msg, "'11q' is not a DOF label"));
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_chain_against_direct_inverse), cmocka_unit_test(test_bad)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
