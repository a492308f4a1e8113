/* test_fe_model.c: the FE model container (fe.h): adds, id limits, lookups, and every
 * validation error naming the deck line of the item at fault. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "fe_testmodels.h"

/* A small valid model: beam 1-2, shell 2-3-4-5, point mass at 3, spring at 4. */
static hdd_fe_model *small(void)
{
    hdd_fe_model *m = fe_new();
    fe_material(m, "STEEL", 210e9, 0.3, 7800);
    const double x[5][3] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}};
    for (int i = 0; i < 5; i++)
        FE_OK(hdd_fe_model_add_node(m, i + 1, x[i], fe_at(10 + i), NULL));
    long b[2] = {1, 2}, q[4] = {2, 3, 4, 5}, p[1] = {3}, s[1] = {4};
    FE_OK(hdd_fe_model_add_element(m, 1, HDD_FE_B31, b, fe_at(20), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "B", 1, fe_at(20), NULL));
    FE_OK(hdd_fe_model_add_element(m, 2, HDD_FE_S4, q, fe_at(21), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P", 2, fe_at(21), NULL));
    FE_OK(hdd_fe_model_add_element(m, 3, HDD_FE_MASS, p, fe_at(22), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "M", 3, fe_at(22), NULL));
    FE_OK(hdd_fe_model_add_element(m, 4, HDD_FE_SPRING1, s, fe_at(23), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "K", 4, fe_at(23), NULL));
    double dim[2] = {0.02, 0.01}, n1[3] = {0, 1, 0};
    FE_OK(hdd_fe_model_add_beam_section(m, "b", "steel", HDD_FE_RECT, dim, n1, fe_at(30), NULL));
    FE_OK(hdd_fe_model_add_shell_section(m, "P", "STEEL", 0.002, fe_at(31), NULL));
    FE_OK(hdd_fe_model_add_mass(m, "M", 0.5, fe_at(32), NULL));
    FE_OK(hdd_fe_model_add_spring(m, "K", 3, 0, 1e5, fe_at(33), NULL));
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 6, fe_at(34), NULL));
    return m;
}

static void expect_invalid(hdd_fe_model *m, long line, const char *needle)
{
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_validate(m, &e), HDD_EPARSE);
    if (line != e.line || !strstr(e.msg, needle)) fprintf(stderr, "got line %ld: %s\n", e.line, e.msg);
    assert_int_equal(e.line, line);
    assert_string_equal(e.file, "test.inp");
    assert_non_null(strstr(e.msg, needle));
    hdd_fe_model_free(m);
}

static void test_valid_model_and_lookups(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_validate(m, &e), HDD_OK);
    assert_int_equal(hdd_fe_model_node_index(m, 4), 3);
    assert_int_equal(hdd_fe_model_node_index(m, 99), -1);
    assert_int_equal(hdd_fe_model_elem_index(m, 2), 1);
    assert_non_null(hdd_fe_model_find_set(m, HDD_FE_ELSET, "p")); /* case-insensitive */
    assert_null(hdd_fe_model_find_set(m, HDD_FE_NSET, "P"));
    int f2 = -1;
    FE_OK(hdd_fe_model_add_source(m, "test.inp", &f2, &e));
    assert_int_equal(f2, 0);
    FE_OK(hdd_fe_model_set_heading(m, "arm", &e));
    assert_string_equal(m->heading, "arm");
    hdd_fe_model_free(m);
}

static void test_ids_and_duplicates(void **state)
{
    (void)state;
    hdd_fe_model *m = fe_new();
    hdd_error e;
    double x[3] = {0, 0, 0};
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_node(m, 0, x, fe_at(5), &e), HDD_ELIMIT);
    assert_int_equal(e.line, 5);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_node(m, HDD_FE_ID_MAX + 1, x, fe_at(6), &e), HDD_ELIMIT);
    assert_int_equal(m->nnodes, 0); /* refused before anything was stored */
    /* a large id costs nothing: hash map */
    FE_OK(hdd_fe_model_add_node(m, HDD_FE_ID_MAX, x, fe_at(7), NULL));
    FE_OK(hdd_fe_model_add_node(m, 1, x, fe_at(8), NULL));
    assert_int_equal(hdd_fe_model_node_index(m, HDD_FE_ID_MAX), 0);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_node(m, 1, x, fe_at(9), &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "line 8"));
    double bad[3] = {0, NAN, 0};
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_node(m, 2, bad, fe_at(10), &e), HDD_EPARSE);
    /* many nodes through the map (rehashing) */
    for (long i = 100; i < 5100; i++) {
        double y[3] = {(double)i, 0, 0};
        FE_OK(hdd_fe_model_add_node(m, i * 7919, y, fe_at(11), NULL));
    }
    for (long i = 100; i < 5100; i++)
        assert_true(m->nodes[hdd_fe_model_node_index(m, i * 7919)].x[0] == (double)i);
    long nd[2] = {1, 1};
    FE_OK(hdd_fe_model_add_element(m, 1, HDD_FE_B31, nd, fe_at(12), NULL));
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_element(m, 1, HDD_FE_B31, nd, fe_at(13), &e), HDD_EPARSE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_element(m, 2, HDD_FE_NTYPES, nd, fe_at(14), &e), HDD_EPARSE);
    size_t idx;
    FE_OK(hdd_fe_model_add_material(m, "A", fe_at(15), &idx, NULL));
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_material(m, "a", fe_at(16), &idx, &e), HDD_EPARSE);
    FE_OK(hdd_fe_material_set_density(m, 0, 1.0, fe_at(17), NULL));
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_material_set_density(m, 0, 2.0, fe_at(18), &e), HDD_EPARSE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_boundary(m, NULL, 1, 3, 2, fe_at(19), &e), HDD_EPARSE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_add_spring(m, "K", 7, 0, 1.0, fe_at(20), &e), HDD_EPARSE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_set_frequency(m, 0, NULL, NULL, fe_at(21), &e), HDD_EPARSE);
    double lo = 10, hi = 5;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_set_frequency(m, 5, &lo, &hi, fe_at(22), &e), HDD_EPARSE);
    FE_OK(hdd_fe_model_set_frequency(m, 5, &hi, &lo, fe_at(23), NULL));
    assert_true(m->frequency.present && m->frequency.has_fmin && m->frequency.fmax_hz == 10);
    char longname[HDD_FE_NAME_MAX + 2];
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_model_set_add(m, HDD_FE_NSET, longname, 1, fe_at(24), &e), HDD_EPARSE);
    hdd_fe_model_free(m);
    hdd_fe_model_free(NULL);
}

static void test_names_parse(void **state)
{
    (void)state;
    hdd_fe_elem_type t;
    assert_int_equal(hdd_fe_elem_type_parse("s4r", &t), HDD_OK);
    assert_int_equal(t, HDD_FE_S4R);
    assert_int_equal(hdd_fe_elem_nnodes(t), 4);
    assert_int_equal(hdd_fe_elem_type_parse("C3D8", &t), HDD_EINVAL);
    assert_string_equal(hdd_fe_elem_name(HDD_FE_ROTARYI), "ROTARYI");
    hdd_fe_beam_shape s;
    assert_int_equal(hdd_fe_beam_shape_parse("Box", &s), HDD_OK);
    assert_int_equal(hdd_fe_beam_shape_ndim(s), 6);
    assert_int_equal(hdd_fe_beam_shape_parse("I", &s), HDD_EINVAL);
    unsigned mask = 0;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_dofs_parse("ux,uy", &mask, &e), HDD_OK);
    assert_int_equal(mask, 3u);
    assert_int_equal(hdd_fe_dofs_parse("UX, rz,3", &mask, &e), HDD_OK);
    assert_int_equal(mask, 1u | 4u | 32u);
    assert_int_equal(hdd_fe_dofs_parse("all", &mask, &e), HDD_OK);
    assert_int_equal(mask, HDD_FE_DOF_ALL);
    assert_int_equal(hdd_fe_dofs_parse("ux,uw", &mask, &e), HDD_EUSAGE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_fe_dofs_parse("", &mask, &e), HDD_EUSAGE);
}

static void test_missing_node(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    long nd[2] = {2, 99};
    FE_OK(hdd_fe_model_add_element(m, 9, HDD_FE_B31, nd, fe_at(77), NULL));
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "B", 9, fe_at(77), NULL));
    expect_invalid(m, 77, "node 99");
}

static void test_missing_section(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    long nd[3] = {2, 3, 4};
    FE_OK(hdd_fe_model_add_element(m, 9, HDD_FE_S3, nd, fe_at(78), NULL));
    expect_invalid(m, 78, "no *SHELL SECTION");
}

static void test_missing_material(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P2", 2, fe_at(79), NULL));
    m->shells[0].material[0] = 'X';
    expect_invalid(m, 31, "material 'XTEEL'");
}

static void test_bad_numbers(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    m->shells[0].thickness = 0;
    expect_invalid(m, 31, "thickness");
    m = small();
    m->materials[0].rho = -1;
    expect_invalid(m, 3, "density");
    m = small();
    m->materials[0].E = 0;
    expect_invalid(m, 2, "Young");
    m = small();
    m->beams[0].dim[1] = -0.01;
    expect_invalid(m, 30, "positive");
    m = small();
    m->masses[0].mass = 0;
    expect_invalid(m, 32, "mass");
    m = small();
    m->springs[0].k = -5;
    expect_invalid(m, 33, "stiffness");
    m = small();
    m->nodes[1].x[0] = 0; /* beam 1-2 has zero length */
    expect_invalid(m, 20, "zero length");
    m = small();
    m->beams[0].n1[0] = 1;
    m->beams[0].n1[1] = 0; /* n1 along the beam axis */
    expect_invalid(m, 20, "parallel");
    m = small();
    memcpy(m->nodes[2].x, m->nodes[1].x, sizeof m->nodes[1].x);
    memcpy(m->nodes[3].x, m->nodes[1].x, sizeof m->nodes[1].x);
    expect_invalid(m, 21, "zero area");
}

static void test_sets_and_boundaries(void **state)
{
    (void)state;
    hdd_fe_model *m = small();
    FE_OK(hdd_fe_model_add_boundary(m, "FIX", 0, 1, 3, fe_at(80), NULL));
    expect_invalid(m, 80, "node set 'FIX'");
    m = small();
    FE_OK(hdd_fe_model_add_boundary(m, NULL, 42, 1, 3, fe_at(81), NULL));
    expect_invalid(m, 81, "node 42");
    m = small();
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_NSET, "N", 55, fe_at(82), NULL));
    expect_invalid(m, 82, "node 55");
    m = small();
    FE_OK(hdd_fe_model_add_mass(m, "NOPE", 1.0, fe_at(83), NULL));
    expect_invalid(m, 83, "'NOPE'");
    m = small();
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "P", 1, fe_at(84), NULL)); /* beam into shell set */
    expect_invalid(m, 31, "element 1 of type B31");
    m = small();
    FE_OK(hdd_fe_model_add_shell_section(m, "P", "STEEL", 0.003, fe_at(85), NULL));
    expect_invalid(m, 85, "already has");
    m = small();
    FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "B", 1234, fe_at(86), NULL));
    expect_invalid(m, 86, "element 1234");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid_model_and_lookups),
        cmocka_unit_test(test_ids_and_duplicates),
        cmocka_unit_test(test_names_parse),
        cmocka_unit_test(test_missing_node),
        cmocka_unit_test(test_missing_section),
        cmocka_unit_test(test_missing_material),
        cmocka_unit_test(test_bad_numbers),
        cmocka_unit_test(test_sets_and_boundaries),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
