/* test_update.c: FE model updating (include/hddyn/update.h).
 * - the normalised sensitivities of a cantilever's frequencies to E and density are +1/2 and -1/2
 *   (f ~ sqrt(E / rho) for every mode: closed form);
 * - a two-mass, two-spring chain updated against the closed-form eigenvalues of
 *   [[k1 + k2, -k2], [-k2, k2]] x = w^2 diag(m1, m2) x recovers k1 and k2 from a start 30% off,
 *   by Levenberg-Marquardt and by BOBYQA (frequency-only target: pairs in order);
 * - a cantilever with a tip mass, E and the mass perturbed, updated against test-like modes of the
 *   true model (uy, uz at five nodes, one sensor reversed): both recovered, the MACs 1;
 * - the updated deck reads back with the final values bit for bit, every other line unchanged;
 * - bounds hold; bad parameters and a target that pairs with nothing are HDD_EPARSE. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/fe_inp.h"
#include "hddyn/update.h"

#include "hddyn/ema.h"
#include "support/fe_solve.h"

/* 20 B31 elements, 1 m, RECT 20 x 10 mm, tip mass */
static char *cantilever(double E, double tip)
{
    static char buf[8192];
    size_t o = 0;
    o += (size_t)snprintf(buf + o, sizeof buf - o, "*NODE, NSET=ALL\n");
    for (int i = 1; i <= 21; i++)
        o += (size_t)snprintf(buf + o, sizeof buf - o, "%d, %.17g, 0, 0\n", i, 0.05 * (i - 1));
    o += (size_t)snprintf(buf + o, sizeof buf - o, "*ELEMENT, TYPE=B31, ELSET=BEAM\n");
    for (int i = 1; i <= 20; i++)
        o += (size_t)snprintf(buf + o, sizeof buf - o, "%d, %d, %d\n", i, i, i + 1);
    o += (size_t)snprintf(buf + o, sizeof buf - o,
                          "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 21\n*MASS, ELSET=TIP\n%.17g\n"
                          "** the material\n*MATERIAL, NAME=STEEL\n*ELASTIC\n  %.17g ,  0.3\n*DENSITY\n7850.\n"
                          "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT\n0.02, 0.01\n0., 1., 0.\n"
                          "*BOUNDARY\n1, 1, 6\n*STEP\n*FREQUENCY\n8\n*END STEP\n",
                          tip, E);
    return buf;
}

/* two masses on a line (ux only): ground -k1- m1 -k2- m2 */
static char *chain(double k1, double k2, double m1, double m2)
{
    static char buf[2048];
    snprintf(buf, sizeof buf,
             "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n"
             "*ELEMENT, TYPE=SPRING1, ELSET=K1\n1, 1\n*ELEMENT, TYPE=SPRING2, ELSET=K2\n2, 1, 2\n"
             "*ELEMENT, TYPE=MASS, ELSET=M1\n3, 1\n*ELEMENT, TYPE=MASS, ELSET=M2\n4, 2\n"
             "*SPRING, ELSET=K1\n1\n%.17g\n*SPRING, ELSET=K2\n1, 1\n%.17g\n"
             "*MASS, ELSET=M1\n%.17g\n*MASS, ELSET=M2\n%.17g\n"
             "*BOUNDARY\n1, 2, 6\n2, 2, 6\n",
             k1, k2, m1, m2);
    return buf;
}

static char *write_tmp(const char *text)
{
    static int n;
    char *path = malloc(64);
    snprintf(path, 64, "/tmp/hdd_test_update_%d_%d.inp", (int)getpid(), n++);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static hdd_fe_model *read_deck(const char *path)
{
    hdd_fe_model *m = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_fe_inp_read(path, &m, NULL, &e);
    if (rc) fprintf(stderr, "%s:%ld: %s\n", e.file, e.line, e.msg);
    assert_int_equal(rc, 0);
    return m;
}

static hdd_update_param param(const hdd_fe_model *m, const char *spec)
{
    hdd_update_param p;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_update_param_parse(m, spec, 2, &p, &e);
    if (rc) fprintf(stderr, "%s\n", e.msg);
    assert_int_equal(rc, 0);
    return p;
}

/* The modes of m at chosen DOFs as a target set (real shapes). */
static hdd_mode_set *fe_target(const hdd_fe_model *m, const hdd_dof *dofs, size_t nd, size_t nmodes)
{
    hdd_fe_modes *r = fe_solve(m, (int)nmodes, HDD_FE_DOF_ALL);
    hdd_mode_set *s = hdd_mem_calloc(NULL, 1, sizeof *s); /* alloc all zero: the default's arrays */
    s->nmodes = r->nmodes;
    s->ndof = nd;
    s->freq_hz = hdd_mem_malloc(NULL, r->nmodes * sizeof(double));
    s->dof = hdd_mem_malloc(NULL, (nd + 1) * sizeof(hdd_dof));
    s->shape = hdd_mem_malloc(NULL, (nd * r->nmodes + 1) * sizeof(double complex));
    for (size_t d = 0; d < nd; d++)
        s->dof[d] = dofs[d];
    for (size_t k = 0; k < r->nmodes; k++) {
        s->freq_hz[k] = r->freq_hz[k];
        for (size_t d = 0; d < nd; d++) {
            long ni = hdd_fe_model_node_index(m, dofs[d].node);
            int dir = dofs[d].dir;
            double v = r->shape[6 * (size_t)ni + (size_t)abs(dir) - 1 + 6 * m->nnodes * k];
            s->shape[d + nd * k] = dir < 0 ? -v : v;
        }
    }
    hdd_fe_modes_free(r);
    return s;
}

static hdd_update_result *run(hdd_fe_model *m, const hdd_mode_set *t, const hdd_update_param *p, size_t np,
                              const hdd_update_options *o)
{
    hdd_update_result *r = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_update_run(m, t, "target.csv", p, np, o, &r, &e);
    if (rc) fprintf(stderr, "update: %s\n", e.msg);
    assert_int_equal(rc, 0);
    return r;
}

static void test_sensitivity_closed_form(void **state)
{
    (void)state;
    char *path = write_tmp(cantilever(2.1e11, 0.5));
    hdd_fe_model *m = read_deck(path);
    hdd_dof dofs[4] = {{6, 2}, {11, 3}, {16, 2}, {21, 3}};
    hdd_mode_set *t = fe_target(m, dofs, 4, 8);
    hdd_update_param p[3] = {param(m, "material.STEEL.E"), param(m, "material.STEEL.density"), param(m, "mass.TIP")};
    hdd_update_options o;
    hdd_update_options_default(&o);
    hdd_update_result *r = run(m, t, p, 3, &o);
    assert_int_equal(r->npairs, 8);
    double worst = 0;
    size_t n = r->npairs;
    for (size_t i = 0; i < n; i++) {
        /* K is proportional to E; M is homogeneous of degree 1 in (density, tip mass) */
        worst = fmax(worst, fabs(r->start.sens[i] - 0.5));
        worst = fmax(worst, fabs(r->start.sens[i + n] + r->start.sens[i + 2 * n] + 0.5));
        assert_true(r->start.sens[i + n] < -0.2 && r->start.sens[i + 2 * n] < 0); /* both matter */
        assert_true(r->start.mac[i] > 1 - 1e-12);
    }
    printf("sensitivities: worst |S_E - 1/2|, |S_rho + S_tip + 1/2| = %.2e over %zu modes\n", worst, r->npairs);
    assert_true(worst < 1e-4);
    hdd_update_result_free(r);
    hdd_mode_set_free(t);
    hdd_fe_model_free(m);
    unlink(path);
    free(path);
}

/* The chain's two frequencies fix w1^2 w2^2 = k1 k2 / (m1 m2) and w1^2 + w2^2 = (k1 + k2) / m1 + k2 / m2:
 * two spring pairs have them, the truth and (with c = 1/m1 + 1/m2, S the sum, P the product)
 * k2' the other root of c k2^2 - S k2 + m2 P = 0, k1' = m1 m2 P / k2'. From a start near the truth the
 * update finds the truth; from one nearer the other pair, that pair: both match the target exactly. */
static void chain_case(hdd_update_method method, double tol, double s1, double s2, int other)
{
    const double k1 = 4000, k2 = 2500, m1 = 1.5, m2 = 0.8;
    /* closed form: w^2 solves m1 m2 w^4 - (m2 (k1 + k2) + m1 k2) w^2 + k1 k2 = 0 */
    double b = m2 * (k1 + k2) + m1 * k2, disc = sqrt(b * b - 4 * m1 * m2 * k1 * k2);
    double w2[2] = {(b - disc) / (2 * m1 * m2), (b + disc) / (2 * m1 * m2)};
    double S = w2[0] + w2[1], P = w2[0] * w2[1], c = 1 / m1 + 1 / m2;
    double r1 = (S + sqrt(S * S - 4 * c * m2 * P)) / (2 * c), r2 = (S - sqrt(S * S - 4 * c * m2 * P)) / (2 * c);
    double k2x = fabs(r1 - k2) > fabs(r2 - k2) ? r1 : r2, k1x = m1 * m2 * P / k2x;
    double want1 = other ? k1x : k1, want2 = other ? k2x : k2;
    hdd_mode_set t = {.nmodes = 2, .freq_hz = (double[2]){sqrt(w2[0]) / (2 * M_PI), sqrt(w2[1]) / (2 * M_PI)}};
    char *path = write_tmp(chain(s1 * k1, s2 * k2, m1, m2));
    hdd_fe_model *m = read_deck(path);
    hdd_update_param p[2] = {param(m, "spring.K1.k=1000:9000"), param(m, "spring.K2.k=1000:5000")};
    hdd_update_options o;
    hdd_update_options_default(&o);
    o.method = method;
    o.fe_modes = 2;
    hdd_update_result *r = run(m, &t, p, 2, &o);
    printf("%s from (%g, %g): k1 %.17g (error %.2e), k2 %.17g (error %.2e) %s; cost %.3g -> %.3g, %zu "
           "eigensolutions\n",
           r->method, s1 * k1, s2 * k2, r->final.p[0], r->final.p[0] / want1 - 1, r->final.p[1],
           r->final.p[1] / want2 - 1, other ? "against the other pair" : "against the truth", r->start.cost,
           r->final.cost, r->evaluations);
    assert_true(fabs(r->final.p[0] / want1 - 1) < tol);
    assert_true(fabs(r->final.p[1] / want2 - 1) < tol);
    assert_true(isnan(r->final.mac[0])); /* no shapes: no MAC */
    /* the model holds the final values */
    assert_true(m->springs[0].k == r->final.p[0] && m->springs[1].k == r->final.p[1]);
    hdd_update_result_free(r);
    hdd_fe_model_free(m);
    unlink(path);
    free(path);
}

static void test_chain_lm(void **state)
{
    (void)state;
    chain_case(HDD_UPDATE_LM, 1e-9, 1.15, 0.85, 0);
    chain_case(HDD_UPDATE_LM, 1e-9, 1.5, 0.6, 1);
}

static void test_chain_bobyqa(void **state)
{
    (void)state;
    chain_case(HDD_UPDATE_BOBYQA, 1e-6, 1.15, 0.85, 0);
}

static void test_cantilever_recovery_and_deck(void **state)
{
    (void)state;
    char *tpath = write_tmp(cantilever(2.1e11, 0.5)), *wpath = write_tmp(cantilever(2.5e11, 0.35));
    hdd_fe_model *mt = read_deck(tpath), *m = read_deck(wpath);
    hdd_dof dofs[10] = {{5, 2}, {9, 3}, {13, -2}, {17, 3}, {21, 2}, {5, 3}, {9, 2}, {13, 3}, {17, 2}, {21, 3}};
    hdd_mode_set *t = fe_target(mt, dofs, 10, 6);
    hdd_update_param p[2] = {param(m, "material.STEEL.E"), param(m, "mass.TIP")};
    hdd_update_options o;
    hdd_update_options_default(&o);
    hdd_update_result *r = run(m, t, p, 2, &o);
    printf("E %.17g (error %.2e), tip mass %.17g (error %.2e); rms frequency residual %.2e -> %.2e in %zu "
           "iterations\n",
           r->final.p[0], r->final.p[0] / 2.1e11 - 1, r->final.p[1], r->final.p[1] / 0.5 - 1, r->start.freq_rms,
           r->final.freq_rms, r->iterations);
    assert_int_equal(r->npairs, 6);
    assert_true(fabs(r->final.p[0] / 2.1e11 - 1) < 1e-9);
    assert_true(fabs(r->final.p[1] / 0.5 - 1) < 1e-9);
    assert_true(r->start.freq_rms > 0.05 && r->final.freq_rms < 1e-10);
    for (size_t i = 0; i < r->npairs; i++)
        assert_true(r->final.mac[i] > 1 - 1e-10);
    /* the updated deck: the two values changed, every other line as it was */
    char out[64];
    snprintf(out, sizeof out, "/tmp/hdd_test_update_%d_out.inp", (int)getpid());
    FILE *f = fopen(out, "w");
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_update_write_deck(f, wpath, m, p, 2, &e), 0);
    fclose(f);
    hdd_fe_model *mu = read_deck(out);
    assert_true(mu->materials[0].E == r->final.p[0]);
    assert_true(mu->masses[0].mass == r->final.p[1]);
    assert_true(mu->materials[0].nu == 0.3);
    FILE *a = fopen(wpath, "r"), *b = fopen(out, "r");
    char la[256], lb[256];
    int changed = 0, lines = 0;
    while (fgets(la, sizeof la, a) && fgets(lb, sizeof lb, b)) {
        lines++;
        if (strcmp(la, lb) != 0) {
            changed++;
            if (strstr(la, ",  0.3")) assert_non_null(strstr(lb, " ,  0.3\n")); /* the blanks round the field kept */
        }
    }
    assert_null(fgets(lb, sizeof lb, b));
    fclose(a);
    fclose(b);
    assert_int_equal(changed, 2);
    assert_true(lines > 50);
    hdd_fe_model_free(mu);
    unlink(out);
    /* bounds hold: with E held below the truth the mass goes elsewhere and E ends on its bound */
    hdd_update_param q[2];
    hdd_fe_model_free(m);
    m = read_deck(wpath);
    q[0] = param(m, "material.STEEL.E=2.3e11:2.6e11");
    q[1] = param(m, "mass.TIP");
    hdd_update_result *rb = run(m, t, q, 2, &o);
    assert_true(rb->final.p[0] == 2.3e11);
    assert_int_equal(rb->at_bound, 1);
    hdd_update_result_free(rb);
    hdd_update_result_free(r);
    hdd_mode_set_free(t);
    hdd_fe_model_free(mt);
    hdd_fe_model_free(m);
    unlink(tpath);
    unlink(wpath);
    free(tpath);
    free(wpath);
}

static void expect_bad(const hdd_fe_model *m, const char *spec, const char *words)
{
    hdd_update_param p;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_update_param_parse(m, spec, 2, &p, &e), HDD_EPARSE);
    if (!strstr(e.msg, words)) fprintf(stderr, "'%s': %s\n", spec, e.msg);
    assert_non_null(strstr(e.msg, words));
}

static void test_bad_input(void **state)
{
    (void)state;
    char *path = write_tmp(cantilever(2.1e11, 0.5));
    hdd_fe_model *m = read_deck(path);
    expect_bad(m, "material.STEL.E", "the deck has STEEL");
    expect_bad(m, "material.STEEL.G", "E, nu or density");
    expect_bad(m, "beam.BEAM.c", "a, b");
    expect_bad(m, "beam.ARM.a", "BEAM");
    expect_bad(m, "shell.BEAM.thickness", "none");
    expect_bad(m, "spring.X.k", "none");
    expect_bad(m, "mass.TOP", "TIP");
    expect_bad(m, "plate.BEAM.t", "unknown kind");
    expect_bad(m, "material.STEEL.E=3e11:4e11", "outside the bounds");
    expect_bad(m, "material.STEEL.E=4e11:3e11", "not increasing");
    expect_bad(m, "material.STEEL.E=-1:4e11", "physical range");
    expect_bad(m, "material.STEEL.E=1e11", "LO:HI");
    expect_bad(m, "material.STEEL.nu=0.1:0.6", "physical range");
    /* shapes orthogonal to every mode at the given DOFs: nothing pairs */
    hdd_dof dofs[2] = {{11, 1}, {21, 1}}; /* axial: no mode below the 8th moves there */
    hdd_mode_set *t = fe_target(m, dofs, 2, 4);
    for (size_t k = 0; k < t->nmodes; k++) {
        t->shape[2 * k] = 1;
        t->shape[2 * k + 1] = -1;
    }
    hdd_update_param p = param(m, "material.STEEL.E");
    hdd_update_options o;
    hdd_update_options_default(&o);
    o.min_mac = 0.9;
    hdd_update_result *r = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_update_run(m, t, "target.csv", &p, 1, &o, &r, &e), HDD_EPARSE);
    assert_null(r);
    assert_string_equal(e.file, "target.csv");
    assert_int_equal(e.line, 1);
    assert_non_null(strstr(e.msg, "no target mode pairs"));
    assert_true(m->materials[0].E == 2.1e11); /* the deck's value back */
    hdd_mode_set_free(t);
    hdd_fe_model_free(m);
    unlink(path);
    free(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sensitivity_closed_form),
        cmocka_unit_test(test_chain_lm),
        cmocka_unit_test(test_chain_bobyqa),
        cmocka_unit_test(test_cantilever_recovery_and_deck),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
