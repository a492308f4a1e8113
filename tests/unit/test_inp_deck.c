/* test_inp_deck.c: the lexical layer of the .inp reader (src/fe/inp_deck.c): comments,
 * keyword and parameter normalisation, continuation lines, *INCLUDE splicing with file:line
 * bookkeeping, number parsing and GENERATE ranges, and every syntax error it reports. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fe/inp_deck.h"

static char tmpdir[256];

static int setup_dir(void **state)
{
    (void)state;
    const char *base = getenv("TMPDIR");
    snprintf(tmpdir, sizeof tmpdir, "%s/hdd_inp_deck_XXXXXX", base && base[0] ? base : "/tmp");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown_dir(void **state)
{
    (void)state;
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static void write_file(const char *name, const char *text, char *path, size_t len)
{
    snprintf(path, len, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static hdd_inp_deck *read_ok(const char *text)
{
    hdd_inp_deck *d = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_inp_deck_read_string("t.inp", text, &d, &e);
    if (rc) fprintf(stderr, "unexpected error: %s:%ld: %s\n", e.file, e.line, e.msg);
    assert_int_equal(rc, 0);
    assert_non_null(d);
    return d;
}

/* Reads text expecting HDD_EPARSE at `line` with `needle` in the message. */
static void read_fails(const char *text, long line, const char *needle)
{
    hdd_inp_deck *d = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_inp_deck_read_string("bad.inp", text, &d, &e);
    assert_int_equal(rc, HDD_EPARSE);
    assert_null(d);
    assert_string_equal(e.file, "bad.inp");
    assert_int_equal(e.line, line);
    if (!strstr(e.msg, needle)) fprintf(stderr, "message '%s' lacks '%s'\n", e.msg, needle);
    assert_non_null(strstr(e.msg, needle));
}

static void test_include_name_keeps_case(void **state)
{
    (void)state;
    char inc[512], top[512];
    write_file("Mixed_Case.INP", "*Node\n7, 1, 2, 3\n", inc, sizeof inc);
    write_file("case.inp", "*include , Input = \"Mixed_Case.INP\"\n*end   step\n", top, sizeof top);
    hdd_inp_deck *d = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_deck_read(top, &d, &e), 0);
    assert_int_equal(hdd_inp_deck_ncards(d), 2);
    assert_string_equal(hdd_inp_deck_card(d, 0)->keyword, "NODE");
    assert_string_equal(hdd_inp_deck_card(d, 0)->file, inc);
    assert_string_equal(hdd_inp_deck_card(d, 1)->keyword, "END STEP");
    hdd_inp_deck_free(d);
}

static void test_card_structure(void **state)
{
    (void)state;
    hdd_inp_deck *d = read_ok("** a comment\n"
                              "\n"
                              "*heading\n"
                              "  Arm Model, Case Kept  \n"
                              "*Beam   Section , elset = Arms, material=\"Al 7075\", Section=rect\n"
                              "0.002, 0.01\n"
                              "   ** an indented comment\n"
                              "0,0 ,-1\n"
                              "*step, perturbation\n");
    assert_int_equal(hdd_inp_deck_ncards(d), 3);
    hdd_inp_card *h = hdd_inp_deck_card(d, 0);
    assert_string_equal(h->keyword, "HEADING");
    assert_int_equal(h->line, 3);
    assert_int_equal(h->ndata, 1);
    assert_int_equal(h->data[0].nfield, 1);
    assert_string_equal(h->data[0].field[0], "Arm Model, Case Kept");

    hdd_inp_card *b = hdd_inp_deck_card(d, 1);
    assert_string_equal(b->keyword, "BEAM SECTION");
    assert_int_equal(b->line, 5);
    assert_int_equal(b->nparam, 3);
    assert_string_equal(hdd_inp_card_value(b, "ELSET"), "ARMS");
    assert_string_equal(hdd_inp_card_value(b, "MATERIAL"), "AL 7075");
    assert_string_equal(hdd_inp_card_value(b, "SECTION"), "RECT");
    assert_null(hdd_inp_card_value(b, "OFFSET1"));
    assert_int_equal(b->ndata, 2);
    assert_int_equal(b->data[0].line, 6);
    assert_int_equal(b->data[1].line, 8);
    assert_int_equal(b->data[1].nfield, 3);
    assert_string_equal(b->data[1].field[1], "0");
    assert_string_equal(b->data[1].field[2], "-1");

    hdd_inp_card *s = hdd_inp_deck_card(d, 2);
    assert_string_equal(s->keyword, "STEP");
    hdd_inp_param *p = hdd_inp_card_param(s, "PERTURBATION");
    assert_non_null(p);
    assert_null(p->value);
    assert_true(p->used);
    assert_int_equal(s->ndata, 0);
    hdd_inp_deck_free(d);
}

static void test_continuations_and_trailing_commas(void **state)
{
    (void)state;
    hdd_inp_deck *d = read_ok("*ELEMENT, TYPE=S4,\n"
                              "   ELSET=PLATE\n"
                              "1, 1, 2,\n"
                              "** comment inside a continued line\n"
                              "3, 4\n"
                              "2, 2, 5, 6, 3\n"
                              "*NSET,NSET=CLAMP\r\n"
                              "1, 4, 12, \r\n"
                              "13,\r\n"
                              "*NSET, NSET=GAP\n"
                              "1, , 3\n");
    assert_int_equal(hdd_inp_deck_ncards(d), 3);
    hdd_inp_card *e = hdd_inp_deck_card(d, 0);
    assert_string_equal(hdd_inp_card_value(e, "TYPE"), "S4");
    assert_string_equal(hdd_inp_card_value(e, "ELSET"), "PLATE");
    assert_int_equal(e->ndata, 2);
    assert_int_equal(e->data[0].nfield, 5);
    assert_int_equal(e->data[0].line, 3);
    assert_string_equal(e->data[0].field[4], "4");
    assert_int_equal(e->data[1].line, 6);
    hdd_inp_card *n = hdd_inp_deck_card(d, 1);
    assert_int_equal(n->ndata, 2);
    assert_int_equal(n->data[0].nfield, 3); /* Gmsh's trailing comma adds no field; CR stripped */
    assert_string_equal(n->data[0].field[2], "12");
    assert_int_equal(n->data[1].nfield, 1);
    hdd_inp_card *g = hdd_inp_deck_card(d, 2);
    assert_int_equal(g->data[0].nfield, 3); /* an inner empty field is kept */
    assert_string_equal(g->data[0].field[1], "");
    hdd_inp_deck_free(d);
}

static void test_include_splices_in_place(void **state)
{
    (void)state;
    char inc[512], sub[512], top[512];
    char subdir[300];
    snprintf(subdir, sizeof subdir, "%s/mesh", tmpdir);
    char cmd[400];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", subdir);
    assert_int_equal(system(cmd), 0);
    write_file("mesh/nodes.inp", "2, 1.0, 0, 0\n*include, input=more.inp\n4, 3.0\n", inc, sizeof inc);
    write_file("mesh/more.inp", "** nested\n3, 2.0, 0, 0\n", sub, sizeof sub);
    write_file("top.inp", "*NODE, NSET=ALL\n1, 0, 0, 0\n*INCLUDE, INPUT=mesh/nodes.inp\n5, 4.0\n*ELSET, ELSET=E\n1\n",
               top, sizeof top);
    (void)sub;
    hdd_inp_deck *d = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_deck_read(top, &d, &e), 0);
    assert_int_equal(hdd_inp_deck_ncards(d), 2);
    hdd_inp_card *n = hdd_inp_deck_card(d, 0);
    assert_int_equal(n->ndata, 5);
    const char *ids[5] = {"1", "2", "3", "4", "5"};
    const long lines[5] = {2, 1, 2, 3, 4};
    for (size_t i = 0; i < 5; i++) {
        assert_string_equal(n->data[i].field[0], ids[i]);
        assert_int_equal(n->data[i].line, lines[i]);
    }
    assert_string_equal(n->data[0].file, top);
    assert_string_equal(n->data[1].file, inc);
    assert_non_null(strstr(n->data[2].file, "mesh/more.inp"));
    assert_string_equal(n->data[4].file, top);
    hdd_inp_deck_free(d);
}

static void test_include_errors(void **state)
{
    (void)state;
    char a[512], b[512];
    write_file("cyc_a.inp", "*NODE\n1\n*INCLUDE, INPUT=cyc_b.inp\n", a, sizeof a);
    write_file("cyc_b.inp", "** b\n*INCLUDE, INPUT=cyc_a.inp\n", b, sizeof b);
    hdd_inp_deck *d = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_deck_read(a, &d, &e), HDD_EPARSE);
    assert_null(d);
    assert_non_null(strstr(e.msg, "nested deeper"));

    char m[512];
    write_file("missing.inp", "*NODE\n1\n\n*INCLUDE,INPUT=nothere.inp\n", m, sizeof m);
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_deck_read(m, &d, &e), HDD_EPARSE);
    assert_string_equal(e.file, m);
    assert_int_equal(e.line, 4);
    assert_non_null(strstr(e.msg, "nothere.inp"));

    hdd_error_clear(&e);
    char nofile[600];
    snprintf(nofile, sizeof nofile, "%s/absent.inp", tmpdir);
    assert_int_equal(hdd_inp_deck_read(nofile, &d, &e), HDD_EPARSE);
    assert_string_equal(e.file, nofile);

    read_fails("*NODE\n*INCLUDE\n", 2, "INPUT=");
    read_fails("*NODE\n*INCLUDE, INPUT=x.inp, FOO=1\n", 2, "unknown parameter FOO");
}

static void test_syntax_errors(void **state)
{
    (void)state;
    read_fails("** nothing yet\n1, 2, 3\n", 2, "before the first keyword");
    read_fails("*NODE\n1,0\n* , A=1\n", 3, "empty keyword");
    read_fails("*ELEMENT, TYPE=S4, type=S3\n", 1, "given twice");
    read_fails("*ELEMENT, =S4\n", 1, "without a name");
    /* a line longer than the limit */
    size_t n = HDD_INP_MAX_LINE + 10;
    char *big = malloc(n + 16);
    assert_non_null(big);
    strcpy(big, "*NODE\n1,");
    size_t k = strlen(big);
    while (k < n) big[k++] = '0';
    big[k++] = '\n';
    big[k] = '\0';
    read_fails(big, 2, "longer than");
    free(big);
}

static void test_bom_and_no_final_newline(void **state)
{
    (void)state;
    hdd_inp_deck *d = read_ok("\xEF\xBB\xBF*NODE\n1, 2.5");
    assert_int_equal(hdd_inp_deck_ncards(d), 1);
    hdd_inp_card *c = hdd_inp_deck_card(d, 0);
    assert_string_equal(c->keyword, "NODE");
    assert_int_equal(c->ndata, 1);
    assert_string_equal(c->data[0].field[1], "2.5");
    hdd_inp_deck_free(d);
}

static void test_numbers(void **state)
{
    (void)state;
    double v;
    assert_int_equal(hdd_inp_parse_real("2.1e+11", &v), 0);
    assert_true(v == 2.1e11);
    assert_int_equal(hdd_inp_parse_real("1.5D3", &v), 0);
    assert_true(v == 1500.0);
    assert_int_equal(hdd_inp_parse_real("-.5", &v), 0);
    assert_true(v == -0.5);
    assert_int_equal(hdd_inp_parse_real("7.", &v), 0);
    assert_true(v == 7.0);
    const char *bad[] = {"", "abc", "1.0x", "nan", "inf", "0x10", "1e999", "1,0", "--1", ".", "e5", "1 2"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) assert_int_equal(hdd_inp_parse_real(bad[i], &v), HDD_EPARSE);

    const char *f[] = {"12", "", "1.5", "1000000000000", "abc", "-3"};
    hdd_inp_dline l = {"t.inp", 7, f, 6};
    hdd_error e;
    long id;
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_field_long(&l, 0, 1, 999999999L, "node id", &id, &e), 0);
    assert_int_equal(id, 12);
    for (size_t i = 1; i < 6; i++) {
        hdd_error_clear(&e);
        assert_int_equal(hdd_inp_field_long(&l, i, 1, 999999999L, "node id", &id, &e), HDD_EPARSE);
        assert_int_equal(e.line, 7);
        assert_string_equal(e.file, "t.inp");
    }
    hdd_error_clear(&e);
    hdd_inp_field_long(&l, 3, 1, 999999999L, "node id", &id, &e);
    assert_non_null(strstr(e.msg, "out of range"));
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_field_real(&l, 1, 1, 3.5, "x", &v, &e), 0); /* empty allowed: default */
    assert_true(v == 3.5);
    assert_int_equal(hdd_inp_field_real(&l, 1, 0, 0, "x", &v, &e), HDD_EPARSE);
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_field_real(&l, 4, 0, 0, "x", &v, &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "'abc'"));
    assert_true(hdd_inp_field_is_int("-12"));
    assert_false(hdd_inp_field_is_int("1e3"));
    assert_false(hdd_inp_field_is_int("SETA"));
}

static void test_generate(void **state)
{
    (void)state;
    long *ids;
    size_t n;
    hdd_error e;
    hdd_error_clear(&e);
    const char *f1[] = {"1", "10", "3"};
    hdd_inp_dline l1 = {"t.inp", 3, f1, 3};
    assert_int_equal(hdd_inp_generate(&l1, 999999999L, 100, &ids, &n, &e), 0);
    assert_int_equal(n, 4);
    assert_int_equal(ids[0], 1);
    assert_int_equal(ids[3], 10);
    hdd_mem_free(hdd_error_allocator(&e), ids);
    const char *f2[] = {"5", "8"};
    hdd_inp_dline l2 = {"t.inp", 4, f2, 2};
    assert_int_equal(hdd_inp_generate(&l2, 999999999L, 100, &ids, &n, &e), 0);
    assert_int_equal(n, 4);
    assert_int_equal(ids[3], 8);
    hdd_mem_free(hdd_error_allocator(&e), ids);
    const char *bad[][3] = {{"8", "5", "1"}, {"1", "5", "0"}, {"1", "1000", "1"}, {"1", "x", "1"},
                            {"0", "5", "1"}, {"1", "1000000000000", "1"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hdd_inp_dline l = {"t.inp", 9, bad[i], 3};
        hdd_error_clear(&e);
        assert_int_equal(hdd_inp_generate(&l, 999999999L, 100, &ids, &n, &e), HDD_EPARSE);
        assert_null(ids);
        assert_int_equal(e.line, 9);
    }
    const char *f4[] = {"1"};
    hdd_inp_dline l4 = {"t.inp", 2, f4, 1};
    hdd_error_clear(&e);
    assert_int_equal(hdd_inp_generate(&l4, 999999999L, 100, &ids, &n, &e), HDD_EPARSE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_include_name_keeps_case),
        cmocka_unit_test(test_card_structure),
        cmocka_unit_test(test_continuations_and_trailing_commas),
        cmocka_unit_test(test_include_splices_in_place),
        cmocka_unit_test(test_include_errors),
        cmocka_unit_test(test_syntax_errors),
        cmocka_unit_test(test_bom_and_no_final_newline),
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_generate),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
