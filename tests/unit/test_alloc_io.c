/* test_alloc_io.c: the scenario, the output set and the file reader take their memory from
 * the caller's context and give every block back to the allocator that made it (docs/api.md
 * "Memory"; support/tag_alloc.h aborts on a wrong pairing). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hddyn/io.h"
#include "support/tag_alloc.h"

static const hdd_key_spec specs[] = {
    {"bearing", "k", HDD_KEY_REAL, "N/m", "28.1e6", 0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, NULL, "stiffness", 1e5, 1e9},
    {"disk", "me", HDD_KEY_REAL_LIST, "kg m", "1,2,3", 0, HUGE_VAL, 0, NULL, NULL, "unbalances", 0, 10},
    {"solver", "method", HDD_KEY_ENUM, "", "exact", 0, 0, 0, "exact|thesis|rkgill", NULL, "method", 0, 0},
    {"arm.NAME", "mass", HDD_KEY_REAL, "kg", "0.01", 0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, NULL, "arm mass", 0, 0},
};
#define NSPECS (sizeof specs / sizeof specs[0])

static const char *TEXT = "[bearing]\nk = 1e12\n[disk]\nme = 4,\n  5, 6\n[arm.a]\nmass = 0.02\n[arm.b]\nmass = 0.03\n";

/* a scenario made under A, loaded under B and set under C: its entries are A's (they live
 * until the free), B and C hold nothing once their calls return */
static void test_scenario(void **state)
{
    (void)state;
    tag_three t;
    tag_three_init(&t);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create_families(specs, NSPECS, NULL, NULL, NULL, 0, &sc, &t.ea), HDD_OK);
    hdd_scenario_free(sc);
    assert_int_equal(atomic_load(&t.A.live), 0);
    const char *sets[] = {"arm.c.mass=0.04"};
    assert_int_equal(hdd_scenario_create_families(specs, NSPECS, "deck.ini", TEXT, sets, 1, &sc, &t.ea), HDD_OK);
    assert_true(atomic_load(&t.A.nalloc) > 10);
    assert_int_equal(hdd_scenario_load_string(sc, "more.ini", "[disk]\nme = 7, 8, 9, 10\n", &t.eb), HDD_OK);
    assert_int_equal(atomic_load(&t.B.live), 0);
    assert_int_equal(hdd_scenario_set(sc, "bearing.k=2e6", &t.ec), HDD_OK);
    assert_int_equal(atomic_load(&t.C.live), 0);
    /* a failing load leaves nothing behind in its context either */
    assert_int_not_equal(hdd_scenario_load_string(sc, "bad.ini", "[disk]\nme = 1, x\n", &t.eb), HDD_OK);
    hdd_error_dismiss(&t.eb);
    assert_int_equal(atomic_load(&t.B.live), 0);
    const double *v;
    size_t n;
    assert_int_equal(hdd_scenario_list(sc, "disk", "me", &v, &n), HDD_OK);
    assert_int_equal(n, 4);
    assert_true(v[3] == 10.0);
    assert_true(hdd_scenario_real(sc, "bearing", "k") == 2e6);
    const char *w[4];
    assert_int_equal(hdd_scenario_warnings(sc, w, 4), 0); /* the 1e12 warning went with its value */
    hdd_scenario_free(sc);
    tag_three_assert_empty(&t);
    assert_true(atomic_load(&t.B.nalloc) > 0);
}

/* every allocation of a scenario's construction may fail: each failure is HDD_ENOMEM and
 * leaves no block behind, but for the one of the plausibility warning on bearing.k = 1e12
 * (scenario.c's plausibility()), which the construction goes without */
static int create_scenario(void *ud, hdd_error *e)
{
    hdd_scenario **sc = ud;
    const char *sets[] = {"arm.c.mass=0.04"};
    int rc = hdd_scenario_create_families(specs, NSPECS, "deck.ini", TEXT, sets, 1, sc, e);
    if (rc) assert_null(*sc);
    if (rc == HDD_ENOMEM) assert_non_null(strstr(e->msg, "out of memory")); /* the message says so */
    return rc;
}

static void free_scenario(void *ud)
{
    hdd_scenario **sc = ud;
    hdd_scenario_free(*sc);
    *sc = NULL;
}

static void test_scenario_out_of_memory(void **state)
{
    (void)state;
    tag_alloc a;
    tag_alloc_init(&a, 1);
    hdd_scenario *sc = NULL;
    tag_fail f = {.call = create_scenario, .undo = free_scenario, .ud = &sc, .may_survive = 1};
    assert_true(tag_alloc_fail_each_with(&a, &f) > 10);
    assert_true(f.failed > 10);
}

static char *scratch(const char *leaf)
{
    const char *base = getenv("TMPDIR");
    return hdd_mem_strdupf(NULL, "%s/hdd_alloc_io_%ld_%s", base ? base : "/tmp", (long)getpid(), leaf);
}

/* an output set made under A: its names and temporaries are A's; B's commit and C's write
 * leave nothing in B and C */
static void test_outset_and_files(void **state)
{
    (void)state;
    tag_three t;
    tag_three_init(&t);
    char *dir = scratch("out/sub");
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &t.ea), HDD_OK);
    FILE *f = NULL;
    assert_int_equal(hdd_outset_fopen(os, "deep/er/a.csv", &f, &t.eb), HDD_OK);
    fputs("x,y\n1,2\n", f);
    const char *tmp = NULL;
    assert_int_equal(hdd_outset_path(os, "b.txt", &tmp, &t.ec), HDD_OK);
    FILE *g = fopen(tmp, "w");
    fputs("hello\n", g);
    fclose(g);
    tag_three_assert_bc_empty(&t);
    assert_int_equal(hdd_outset_commit(os, &t.eb), HDD_OK);
    assert_int_equal(atomic_load(&t.B.live), 0);
    hdd_outset_free(os);
    assert_int_equal(atomic_load(&t.A.live), 0);
    /* the file reader's buffer is the context's: freed through it */
    char *path = hdd_mem_strdupf(NULL, "%s/deep/er/a.csv", dir);
    char *text = NULL;
    assert_int_equal(hdd_io_read_text(path, 1 << 20, &text, &t.ec), HDD_OK);
    assert_string_equal(text, "x,y\n1,2\n");
    assert_int_equal(tag_alloc_owner(text), 3);
    hdd_mem_free(hdd_error_allocator(&t.ec), text);
    /* a refused read frees its buffer */
    assert_int_equal(hdd_io_read_text(path, 4, &text, &t.ec), HDD_ELIMIT);
    assert_null(text);
    assert_int_equal(atomic_load(&t.C.live), 0);
    /* mkdir -p and the atomic writer: temporaries only */
    char *made = scratch("mk/a/b/c");
    int created = 0;
    assert_int_equal(hdd_io_mkdir_p(made, &created, &t.eb), HDD_OK);
    assert_int_equal(created, 1);
    assert_int_equal(atomic_load(&t.B.live), 0);
    char *cmd = hdd_mem_strdupf(NULL, "rm -rf '%s' '%s'", dir, made);
    char *top = scratch("out");
    char *top2 = scratch("mk");
    char *rm = hdd_mem_strdupf(NULL, "rm -rf '%s' '%s'", top, top2);
    assert_int_equal(system(rm), 0);
    struct stat st;
    assert_int_not_equal(stat(top, &st), 0);
    hdd_mem_free(NULL, rm);
    hdd_mem_free(NULL, cmd);
    hdd_mem_free(NULL, top);
    hdd_mem_free(NULL, top2);
    hdd_mem_free(NULL, made);
    hdd_mem_free(NULL, path);
    hdd_mem_free(NULL, dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scenario),
        cmocka_unit_test(test_scenario_out_of_memory),
        cmocka_unit_test(test_outset_and_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
