/* test_io.c: scenario binding (every error names file and line; forms replace each other)
 * and atomic output sets (earlier results survive a failed run). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>

#include "hddyn/actuator.h"
#include "hddyn/io.h"
#include "hddyn/rotor.h"

#include "support/tag_alloc.h"

static const hdd_key_spec specs[] = {
    {"bearing", "k", HDD_KEY_REAL, "N/m", "28.1e6", 0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, "stiff", "stiffness", 0, 0},
    {"bearing", "Omega1", HDD_KEY_REAL, "1", NULL, 0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, "stiff", "nondim", 0, 0},
    {"bearing", "zeta", HDD_KEY_REAL, "1", "0.05", 0, 1, 0, NULL, NULL, "damping ratio", 0, 0.5},
    {"disk", "me", HDD_KEY_REAL_LIST, "kg m", "1,2,3", 0, HUGE_VAL, 0, NULL, NULL, "unbalances", 0, 10},
    {"solver", "steps", HDD_KEY_INT, "1", "10", 1, 1000, 0, NULL, NULL, "steps", 0, 0},
    {"solver", "method", HDD_KEY_ENUM, "", "exact", 0, 0, 0, "exact|thesis|rkgill", NULL, "method", 0, 0},
    {"output", "history", HDD_KEY_BOOL, "", "true", 0, 0, 0, NULL, NULL, "write history", 0, 0},
};
#define NSPECS (sizeof specs / sizeof specs[0])

static hdd_scenario *make(void)
{
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(specs, NSPECS, &sc, NULL), HDD_OK);
    return sc;
}

/* Loads text; returns status and the error. */
static int load(hdd_scenario *sc, const char *text, hdd_error *e)
{
    hdd_error_clear(e);
    return hdd_scenario_load_string(sc, "s.ini", text, e);
}

static void test_defaults_and_values(void **state)
{
    (void)state;
    hdd_scenario *sc = make();
    assert_true(hdd_scenario_real(sc, "bearing", "k") == 28.1e6);
    assert_int_equal(hdd_scenario_source(sc, "bearing", "Omega1"), HDD_SRC_NONE);
    assert_true(isnan(hdd_scenario_real(sc, "bearing", "Omega1")));
    const double *v;
    size_t n;
    assert_int_equal(hdd_scenario_list(sc, "disk", "me", &v, &n), HDD_OK);
    assert_int_equal(n, 3);
    assert_true(v[2] == 3.0);
    hdd_error e;
    assert_int_equal(load(sc, "; comment\n[bearing]\nzeta = 0.1 ; inline\n[disk]\nme = 1e-6, 2e-6\n[output]\nhistory = no\n", &e), HDD_OK);
    assert_true(hdd_scenario_real(sc, "bearing", "zeta") == 0.1);
    assert_int_equal(hdd_scenario_list(sc, "disk", "me", &v, &n), HDD_OK);
    assert_int_equal(n, 2);
    assert_true(v[1] == 2e-6);
    assert_int_equal(hdd_scenario_bool(sc, "output", "history"), 0);
    /* a list continues on indented lines, with or without a trailing comma */
    assert_int_equal(load(sc, "[disk]\nme = 1, 2,\n   3\n   4, 5\n[bearing]\nzeta=0.2\n", &e), HDD_OK);
    assert_int_equal(hdd_scenario_list(sc, "disk", "me", &v, &n), HDD_OK);
    assert_int_equal(n, 5);
    assert_true(v[4] == 5.0 && v[2] == 3.0);
    assert_true(hdd_scenario_real(sc, "bearing", "zeta") == 0.2);
    const char *file;
    long line;
    hdd_scenario_where(sc, "disk", "me", &file, &line);
    assert_string_equal(file, "s.ini");
    assert_int_equal(line, 2);
    hdd_scenario_free(sc);
}

typedef struct bad_case {
    const char *text;
    long line;
    const char *needle;
} bad_case;

/* Inline comments (; or # after white space) are cut on every line of a value, also on the
 * indented lines that continue a list (the docs/spindle.md [stations] example). */
static void test_comments_on_continued_lists(void **state)
{
    (void)state;
    hdd_scenario *sc = make();
    hdd_error e;
    assert_int_equal(load(sc,
                          "[disk]\nme = 1, 2,   ; first line\n   3          ; a list continues on indented lines\n"
                          "   # only a comment\n   4, 5 # another\n[bearing]\nzeta = 0.2 # hash comment\n",
                          &e),
                     HDD_OK);
    const double *v;
    size_t n = 0;
    assert_int_equal(hdd_scenario_list(sc, "disk", "me", &v, &n), HDD_OK);
    assert_int_equal(n, 5);
    for (size_t k = 0; k < n; k++) assert_true(v[k] == (double)(k + 1));
    assert_true(hdd_scenario_real(sc, "bearing", "zeta") == 0.2);
    hdd_scenario_free(sc);
}

static void test_bad_inputs_name_the_line(void **state)
{
    (void)state;
    const bad_case cases[] = {
        {"[bearing]\nzeta = 0.1\nzeta = 0.2\n", 3, "duplicate key"},
        {"[bearing]\nkk = 1\n", 2, "unknown key"},
        {"[disk]\nme = 1\nme = 2\n", 3, "duplicate key"},
        {"[disk]\nme = 1,\n  x\n", 3, "item 2"}, /* the line that holds the bad item */
        {"[disk]\nme = 1, 2,\n  3,\n  4x\n", 4, "item 4"},
        {"[disk]\nme = 1x, 2,\n  3\n", 2, "item 1"},
        {"[disk]\nme = 1, 2\n  ; a comment line\n  -3 ; negative\n", 4, "item 3 of the list, -3, is out of range"},
        {"\n[nosuch]\n\nk = 1\n", 2, "unknown section"},
        {"[bearing]\nomega1 = 1\n", 2, "did you mean [bearing] Omega1"},
        {"[bear]\nk = 1\n", 1, "unknown section"},
        {"[bearing]\nzeta = abc\n", 2, "not a finite number"},
        {"[bearing]\nzeta = nan\n", 2, "not a finite number"},
        {"[bearing]\nzeta = inf\n", 2, "not a finite number"},
        {"[bearing]\nzeta = 1e999\n", 2, "not a finite number"},
        {"[bearing]\nzeta = 2\n", 2, "out of range"},
        {"[bearing]\nk = 0\n", 2, "out of range"},
        {"[bearing]\nk = 1\n\nOmega1 = 100\n", 4, "two forms of one parameter"},
        {"[disk]\nme = 1,,2\n", 2, "item 2"},
        {"[disk]\nme = 1, -2\n", 2, "out of range"},
        {"[solver]\nsteps = 2.5\n", 2, "not an integer"},
        {"[solver]\nsteps = 0\n", 2, "out of range"},
        {"[solver]\nmethod = euler\n", 2, "not one of exact|thesis|rkgill"},
        {"[output]\nhistory = maybe\n", 2, "not a boolean"},
        {"k = 1\n", 1, "before any [section]"},
        {"[bearing]\nthis is not a key\n", 2, "syntax error"},
        {"[bearing\nk = 1\n", 1, "syntax error"},
        {"[bearing]\nzeta =\n", 2, "empty value"},
        {"[bearing]\nzeta = 0.1\n  2\n", 3, "indented line"},
        {"[disk]\nme = 1,\n", 2, "item 2"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hdd_scenario *sc = make();
        hdd_error e;
        int rc = load(sc, cases[i].text, &e);
        if (rc != HDD_EPARSE || e.line != cases[i].line || !strstr(e.msg, cases[i].needle))
            fail_msg("case %zu: rc %d line %ld msg '%s' (want line %ld, '%s')", i, rc, e.line, e.msg, cases[i].line,
                     cases[i].needle);
        assert_string_equal(e.file, "s.ini");
        hdd_scenario_free(sc);
    }
    /* a line longer than inih's buffer */
    char big[600];
    memset(big, ' ', sizeof big);
    memcpy(big, "[bearing]\nzeta = 0.1", 20);
    big[sizeof big - 2] = '\n';
    big[sizeof big - 1] = '\0';
    hdd_scenario *sc = make();
    hdd_error e;
    assert_int_equal(load(sc, big, &e), HDD_EPARSE);
    assert_int_equal(e.line, 2);
    assert_non_null(strstr(e.msg, "longer than"));
    hdd_scenario_free(sc);
}

static void test_set_and_forms(void **state)
{
    (void)state;
    hdd_scenario *sc = make();
    hdd_error e;
    hdd_error_clear(&e);
    /* a form given by --set replaces the default form */
    assert_int_equal(hdd_scenario_set(sc, "bearing.Omega1=150", &e), HDD_OK);
    assert_int_equal(hdd_scenario_source(sc, "bearing", "k"), HDD_SRC_NONE);
    assert_int_equal(hdd_scenario_source(sc, "bearing", "Omega1"), HDD_SRC_SET);
    /* a form in a file replaces a form from --set given earlier, and vice versa */
    assert_int_equal(load(sc, "[bearing]\nk = 1e6\n", &e), HDD_OK);
    assert_int_equal(hdd_scenario_source(sc, "bearing", "Omega1"), HDD_SRC_NONE);
    assert_true(hdd_scenario_real(sc, "bearing", "k") == 1e6);
    assert_int_equal(hdd_scenario_set(sc, "bearing.Omega1 = 120", &e), HDD_OK);
    assert_int_equal(hdd_scenario_source(sc, "bearing", "k"), HDD_SRC_NONE);
    /* --set errors */
    const char *bad[] = {"bearing.zeta", "zeta=1", "bearing.zeta=x", "bearing.nokey=1", "nosec.k=1", "bearing.zeta=5",
                         ".k=1"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        hdd_error_clear(&e);
        assert_int_equal(hdd_scenario_set(sc, bad[i], &e), HDD_EPARSE);
        assert_string_equal(e.file, "--set");
        assert_true(strlen(e.msg) > 10);
    }
    /* errors raised later by an analysis point at the key's origin */
    hdd_error_clear(&e);
    assert_int_equal(hdd_scenario_fail(sc, "bearing", "Omega1", &e, "too %s", "big"), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "--set bearing.Omega1: too big"));
    hdd_scenario_free(sc);
}

static char *tmpdir(void)
{
    static char tpl[256];
    const char *base = getenv("TMPDIR");
    snprintf(tpl, sizeof tpl, "%s/hddyn-io-XXXXXX", base ? base : "/tmp");
    assert_non_null(mkdtemp(tpl));
    return tpl;
}

static void slurp(const char *path, char *buf, size_t len)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, len - 1, f);
    buf[n] = '\0';
    fclose(f);
}

static size_t count_entries(const char *dir)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", dir);
    FILE *p = popen(cmd, "r");
    size_t n = 0;
    assert_int_equal(fscanf(p, "%zu", &n), 1);
    pclose(p);
    return n;
}

/* Plausibility (issue 12 item 16): a value far outside its key's range of real drives is warned
 * about with its file:line (or --set), never refused; defaults never warn; a later value inside
 * the range clears the warning; list items are checked one by one. */
static void test_plausibility_warnings(void **state)
{
    (void)state;
    hdd_scenario *sc = make();
    hdd_error e;
    const char *w[4];
    assert_int_equal(hdd_scenario_warnings(sc, w, 4), 0); /* defaults */
    assert_int_equal(load(sc, "[bearing]\n\nzeta = 0.9\n", &e), HDD_OK); /* not refused */
    assert_int_equal(hdd_scenario_warnings(sc, w, 4), 1);
    printf("%s\n", w[0]);
    assert_string_equal(w[0], "s.ini:3: [bearing] zeta = 0.9 is far outside the range of real drives (0 to 0.5): "
                              "check the value and its unit");
    assert_true(hdd_scenario_real(sc, "bearing", "zeta") == 0.9);
    hdd_error_clear(&e);
    assert_int_equal(hdd_scenario_set(sc, "bearing.zeta=0.1", &e), HDD_OK);
    assert_int_equal(hdd_scenario_warnings(sc, NULL, 0), 0);
    assert_int_equal(hdd_scenario_set(sc, "disk.me=1,20,3", &e), HDD_OK);
    assert_int_equal(hdd_scenario_warnings(sc, w, 4), 1);
    printf("%s\n", w[0]);
    assert_string_equal(w[0], "--set disk.me=1,20,3 kg m (item 2, 20) is far outside the range of real drives (0 to "
                              "10 kg m): check the value and its unit");
    /* a value that is refused leaves no warning behind */
    assert_int_equal(hdd_scenario_set(sc, "bearing.zeta=2", &e), HDD_EPARSE);
    assert_int_equal(hdd_scenario_warnings(sc, NULL, 0), 1);
    hdd_scenario_free(sc);
}

/* hdd_scenario_warnings_copy: the same sentences, in the same order, owned by the copy's
 * allocator (they outlive the scenario); all or nothing when an allocation fails. */
typedef struct warn_copy {
    const hdd_scenario *sc;
    tag_alloc *t;
    char **w;
    size_t n;
} warn_copy;

static int warn_copy_call(void *ud, hdd_error *err)
{
    warn_copy *c = ud;
    int rc = hdd_scenario_warnings_copy(c->sc, &c->t->a, &c->w, &c->n, err);
    if (rc) assert_true(c->w == NULL && c->n == 0);
    return rc;
}

static void warn_copy_undo(void *ud)
{
    warn_copy *c = ud;
    hdd_mem_free_strings(&c->t->a, c->w, c->n);
    c->w = NULL;
    c->n = 0;
}

static void test_warnings_copy(void **state)
{
    (void)state;
    hdd_scenario *sc = make();
    hdd_error e;
    tag_alloc t;
    tag_alloc_init(&t, 7);
    warn_copy c = {sc, &t, NULL, 0};
    assert_int_equal(warn_copy_call(&c, NULL), HDD_OK); /* no warning: nothing made */
    assert_null(c.w);
    assert_int_equal(c.n, 0);
    tag_assert_live(&t, 0);
    assert_int_equal(load(sc, "[bearing]\nzeta = 0.9\n", &e), HDD_OK);
    assert_int_equal(hdd_scenario_set(sc, "disk.me=1,20,3", &e), HDD_OK);
    const char *w[2];
    assert_int_equal(hdd_scenario_warnings(sc, w, 2), 2);
    assert_int_equal(warn_copy_call(&c, NULL), HDD_OK);
    assert_int_equal(c.n, 2);
    for (size_t i = 0; i < 2; i++) {
        assert_string_equal(c.w[i], w[i]);
        assert_ptr_not_equal(c.w[i], w[i]);
        assert_int_equal(tag_alloc_owner(c.w[i]), 7);
    }
    tag_assert_live(&t, 3);
    warn_copy_undo(&c);
    tag_assert_live(&t, 0);
    /* each of the three requests failing in turn */
    tag_fail f = {.call = warn_copy_call, .undo = warn_copy_undo, .ud = &c, .what = "warnings copy"};
    assert_int_equal(tag_alloc_fail_each_with(&t, &f), 3);
    assert_int_equal(f.failed, 3);
    hdd_scenario_free(sc);
}

/* Every default of the actuator's and the spindle's keys lies inside its key's plausible range,
 * and every range is a range (min < max) where one is given. */
static void test_defaults_are_plausible(void **state)
{
    (void)state;
    size_t na;
    const hdd_key_spec *tabs[2] = {hdd_actuator_keys(&na), hdd_spindle_keys};
    const size_t ns[2] = {na, hdd_spindle_nkeys};
    size_t ranged = 0;
    for (int t = 0; t < 2; t++) {
        hdd_scenario *sc = NULL;
        assert_int_equal(hdd_scenario_create(tabs[t], ns[t], &sc, NULL), HDD_OK);
        for (size_t i = 0; i < ns[t]; i++) {
            const hdd_key_spec *s = &tabs[t][i];
            if (!(s->typ_min < s->typ_max)) {
                assert_true(s->typ_min == 0 && s->typ_max == 0);
                continue;
            }
            ranged++;
            /* the plausible range lies inside the allowed one */
            assert_true(s->typ_min >= s->min && s->typ_max <= s->max);
            const double *v;
            size_t n;
            assert_int_equal(hdd_scenario_list(sc, s->section, s->key, &v, &n), HDD_OK);
            for (size_t k = 0; k < n; k++) {
                if (!(v[k] >= s->typ_min && v[k] <= s->typ_max))
                    printf("default of %s.%s = %g outside %g..%g\n", s->section, s->key, v[k], s->typ_min, s->typ_max);
                assert_true(v[k] >= s->typ_min && v[k] <= s->typ_max);
            }
        }
        assert_int_equal(hdd_scenario_warnings(sc, NULL, 0), 0);
        hdd_scenario_free(sc);
    }
    assert_true(ranged >= 30);
}

static void test_outset_atomic(void **state)
{
    (void)state;
    char *dir = tmpdir();
    char path[512], buf[256];
    snprintf(path, sizeof path, "%s/a.csv", dir);
    FILE *f0 = fopen(path, "w");
    fputs("old\n", f0);
    fclose(f0);

    /* a run that fails before commit leaves the earlier file and no temporaries */
    hdd_outset *os;
    FILE *f;
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    assert_int_equal(hdd_outset_fopen(os, "a.csv", &f, NULL), HDD_OK);
    fputs("new\n", f);
    assert_int_equal(hdd_outset_fopen(os, "b.csv", &f, NULL), HDD_OK);
    fputs("b\n", f);
    slurp(path, buf, sizeof buf);
    assert_string_equal(buf, "old\n");
    hdd_outset_free(os);
    slurp(path, buf, sizeof buf);
    assert_string_equal(buf, "old\n");
    assert_int_equal(count_entries(dir), 1);

    /* a committed run replaces it */
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    assert_int_equal(hdd_outset_fopen(os, "a.csv", &f, NULL), HDD_OK);
    fputs("new\n", f);
    const char *tmp;
    assert_int_equal(hdd_outset_path(os, "c.txt", &tmp, NULL), HDD_OK);
    FILE *g = fopen(tmp, "w");
    fputs("c\n", g);
    fclose(g);
    assert_int_equal(hdd_outset_fopen(os, "a.csv", &f, NULL), HDD_EINVAL); /* twice */
    assert_int_equal(hdd_outset_commit(os, NULL), HDD_OK);
    hdd_outset_free(os);
    slurp(path, buf, sizeof buf);
    assert_string_equal(buf, "new\n");
    assert_int_equal(count_entries(dir), 2);

    /* a new directory that a failed run created is removed again */
    char sub[512];
    snprintf(sub, sizeof sub, "%s/x/y", dir);
    assert_int_equal(hdd_outset_create(sub, &os, NULL), HDD_OK);
    assert_int_equal(hdd_outset_fopen(os, "a.csv", &f, NULL), HDD_OK);
    hdd_outset_free(os);
    struct stat st;
    assert_int_not_equal(stat(sub, &st), 0);

    /* names under a prefix go to subdirectories, which a failed run removes again */
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    hdd_outset_set_prefix(os, "ch4/");
    assert_int_equal(hdd_outset_fopen(os, "f.csv", &f, NULL), HDD_OK);
    fputs("x\n", f);
    hdd_outset_free(os);
    snprintf(sub, sizeof sub, "%s/ch4", dir);
    assert_int_not_equal(stat(sub, &st), 0);
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    hdd_outset_set_prefix(os, "ch4/");
    assert_int_equal(hdd_outset_fopen(os, "f.csv", &f, NULL), HDD_OK);
    fputs("x\n", f);
    assert_int_equal(hdd_outset_fopen(os, "../evil", &f, NULL), HDD_EINVAL);
    assert_int_equal(hdd_outset_commit(os, NULL), HDD_OK);
    hdd_outset_free(os);
    snprintf(sub, sizeof sub, "%s/ch4/f.csv", dir);
    slurp(sub, buf, sizeof buf);
    assert_string_equal(buf, "x\n");

    /* an output path that is a file */
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_outset_create(path, &os, &e), HDD_EUSAGE);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_fmt_real_round_trips(void **state)
{
    (void)state;
    const double v[] = {0.1, 1.0 / 3.0, 19314.2, -2.5e-300, 1e22, 5e-324};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
        char b[40];
        hdd_fmt_real(b, sizeof b, v[i]);
        assert_true(strtod(b, NULL) == v[i]);
    }
    char b[40];
    hdd_fmt_real(b, sizeof b, 0.1);
    assert_string_equal(b, "0.1");
}

/* The fast path of hdd_fmt_real gives exactly the text of its definition (the first of
 * %.15g, %.16g, %.17g that reads back): on random doubles log-uniform over 1e-12..1e40 of
 * both signs, short decimals (k/10^j, the values users type), powers of two and their
 * neighbours (the narrower interval below), integers, and every result reads back. */
static uint64_t xs(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static void check_fmt(double v, size_t *n17)
{
    char a[40], b[40];
    int la = hdd_fmt_real(a, sizeof a, v), lb = hdd_fmt_real_reference(b, sizeof b, v);
    if (strcmp(a, b) != 0) fail_msg("%.17g: fast \"%s\", definition \"%s\"", v, a, b);
    assert_int_equal(la, lb);
    assert_true(strtod(a, NULL) == v || isnan(v));
    if (n17 && strlen(a) >= 17) (*n17)++;
}

static void test_fmt_real_matches_definition(void **state)
{
    (void)state;
    uint64_t s = 88172645463325252ull;
    size_t n17 = 0;
    for (int i = 0; i < 400000; i++) {
        double u = (double)(xs(&s) >> 11) * 0x1p-53;
        double v = pow(10.0, -12.0 + 52.0 * u);
        check_fmt((xs(&s) & 1) ? -v : v, &n17);
        /* a random bit pattern near v: random last bits of the mantissa */
        uint64_t bits;
        memcpy(&bits, &v, sizeof bits);
        bits ^= xs(&s) & 0xfffffu;
        memcpy(&v, &bits, sizeof v);
        check_fmt(v, NULL);
    }
    assert_true(n17 > 100000); /* most random doubles need 16 or 17 digits */
    for (int j = 0; j <= 12; j++)
        for (int k = -2000; k <= 2000; k++) {
            double v = (double)k / pow(10.0, j);
            check_fmt(v, NULL);
            check_fmt(v * 1e6, NULL);
        }
    for (int e = -60; e <= 126; e++) {
        double v = ldexp(1.0, e);
        check_fmt(v, NULL);
        check_fmt(nextafter(v, 0), NULL);
        check_fmt(nextafter(v, HUGE_VAL), NULL);
    }
    const double special[] = {0.0, -0.0, 1e-8, 1e38, 9.999999999999999e37, 5e-324, 2.2250738585072014e-308,
                              1.7976931348623157e308, 1e23, 9007199254740993.0, 0.3, 1.453, 1e15, 1e16, 1e17,
                              123456789012345678.0, HUGE_VAL, -HUGE_VAL, NAN};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; i++) check_fmt(special[i], NULL);
    char b[40];
    hdd_fmt_real(b, sizeof b, 1453 * 0.001);
    assert_string_equal(b, "1.453");
    hdd_fmt_real(b, sizeof b, 0.1 + 0.2); /* not 0.3: it must read back */
    assert_string_equal(b, "0.30000000000000004");
    hdd_fmt_real(b, sizeof b, 1e-5);
    assert_string_equal(b, "1e-05");
}

/* hdd_json_dumpf writes jansson's JSON_INDENT(2) layout, reals in shortest form. */
/* hdd_fmt_real_plain: positional notation, rounded to the significant digits asked, no
 * exponent in [1e-6, 1e15), trailing zeros dropped; and the digits agree with "%.{d}g". */
static void test_fmt_real_plain(void **state)
{
    (void)state;
    static const struct {
        double v;
        int d;
        const char *want;
    } cases[] = {
        {57680.0, 4, "57680"},      {57684.2, 4, "57680"},  {57684.2, 5, "57684"},  {0.00066, 4, "0.00066"},
        {9.99996, 4, "10"},         {-1234.5678, 6, "-1234.57"}, {1e-5, 4, "0.00001"}, {149.93, 5, "149.93"},
        {1.3e10, 4, "13000000000"}, {0.1, 17, "0.10000000000000001"}, {0, 4, "0"}, {2.5e-7, 3, "2.5e-07"},
        {1e16, 3, "1e+16"},         {702.4857957718855, 5, "702.49"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char b[48];
        int n = hdd_fmt_real_plain(b, sizeof b, cases[i].v, cases[i].d);
        if (strcmp(b, cases[i].want) != 0) fail_msg("%.17g with %d digits: '%s', want '%s'", cases[i].v, cases[i].d, b, cases[i].want);
        assert_int_equal(n, (int)strlen(b));
        if (fabs(cases[i].v) >= 1e-6 && fabs(cases[i].v) < 1e15) assert_null(strchr(b, 'e'));
    }
    /* a sweep of magnitudes: the value read back equals "%.{d}g"'s rounding, never an exponent */
    for (int x = -6; x < 15; x++)
        for (int d = 1; d <= 17; d++) {
            double v = 1.2345678901234567 * pow(10, x);
            char b[48], g[48];
            hdd_fmt_real_plain(b, sizeof b, v, d);
            snprintf(g, sizeof g, "%.*g", d, v);
            assert_null(strchr(b, 'e'));
            assert_true(strtod(b, NULL) == strtod(g, NULL));
        }
}

/* Item 12 of issue 12: a caption names the parameters that were used. Linear contact: R,
 * Omega1, zeta, Omega2, eta2; Hertz contact: the law and kh (with Omegah and eta1), never the
 * unused linear Omega1 or zeta; plain numbers, no exponent. */
static void test_actuator_describe(void **state)
{
    (void)state;
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, &err), HDD_OK);
    char b[320];
    hdd_actuator_params_describe(&p, 0, b, sizeof b);
    assert_non_null(strstr(b, "R = 0.01, Omega1 = "));
    assert_non_null(strstr(b, "zeta = "));
    assert_null(strstr(b, "Hertz"));
    assert_null(strstr(b, "e+"));
    assert_null(strstr(b, "e-"));
    p.contact = HDD_ACTUATOR_CONTACT_HERTZ;
    p.dim.kh = 1.3e10;
    assert_int_equal(hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, &err), HDD_OK);
    hdd_actuator_params_describe(&p, 0, b, sizeof b);
    assert_non_null(strstr(b, "Hertz contact kh = 13000000000 N/m^1.5 (Omegah = "));
    assert_non_null(strstr(b, "eta1 = "));
    assert_null(strstr(b, "Omega1"));
    assert_null(strstr(b, "zeta"));
    assert_null(strstr(b, "e+"));
    assert_null(strstr(b, "e-"));
    hdd_actuator_params_describe(&p, 1, b, sizeof b);
    assert_non_null(strstr(b, "k#dh#u = 13000000000 N/m#u1.5#d"));
}

/* Issue 12 item 11: a list of known keys that does not fit its message ends in a visible
 * ", ..." (a section of 90 long keys); nothing is cut silently. */
static void test_key_list_elided_visibly(void **state)
{
    (void)state;
    enum { NK = 90 };
    static hdd_key_spec big[NK];
    static char names[NK][40];
    for (int i = 0; i < NK; i++) {
        snprintf(names[i], sizeof names[i], "a_rather_long_key_name_%02d", i);
        big[i] = (hdd_key_spec){"big", names[i], HDD_KEY_REAL, "1", "1", 0, HUGE_VAL, 0, NULL, NULL, "k", 0, 0};
    }
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(big, NK, &sc, NULL), HDD_OK);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_scenario_set(sc, "big.zzz=1", &e), HDD_EPARSE);
    assert_non_null(strstr(e.msg, "a_rather_long_key_name_00, a_rather_long_key_name_01"));
    assert_non_null(strstr(e.msg, ", ..."));
    assert_true(strlen(e.msg) < HDD_ERROR_MSG_MAX - 1);
    hdd_scenario_free(sc);
}

static void test_json_dump(void **state)
{
    (void)state;
    json_t *o = json_pack("{s:f, s:f, s:f, s:f, s:i, s:s, s:b, s:n, s:[f, i], s:{}, s:[], s:{s:f}}", "a", 0.1, "b",
                          26.0, "c", 1e-8, "d", 1e16, "e", 42, "f", "q\"uote\n", "g", 1, "h", "i", 1.4529999999999998,
                          7, "j", "k", "l", "x", -2.5);
    assert_non_null(o);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(hdd_json_dumpf(o, f), 0);
    fclose(f);
    assert_string_equal(buf, "{\n  \"a\": 0.1,\n  \"b\": 26.0,\n  \"c\": 1e-8,\n  \"d\": 1e16,\n  \"e\": 42,\n"
                             "  \"f\": \"q\\\"uote\\n\",\n  \"g\": true,\n  \"h\": null,\n  \"i\": [\n"
                             "    1.4529999999999998,\n    7\n  ],\n  \"j\": {},\n  \"k\": [],\n  \"l\": {\n"
                             "    \"x\": -2.5\n  }\n}");
    /* jansson reads it back to the same tree (reals bit for bit) */
    json_error_t je;
    json_t *back = json_loads(buf, 0, &je);
    assert_non_null(back);
    assert_true(json_equal(o, back));
    json_decref(back);
    free(buf);
    json_decref(o);
}

/* hdd_io_mkdir_p makes every missing level and says whether it made the last; a file in the
 * way is HDD_EIO. hdd_io_read_text reads a file whole, refuses one over its limit (HDD_ELIMIT)
 * or holding a NUL byte (HDD_EPARSE, with its line), and a directory (HDD_EPARSE). */
static void test_files_mkdir_and_read(void **state)
{
    (void)state;
    char *dir = tmpdir();
    char deep[600], file[600];
    snprintf(deep, sizeof deep, "%s/a/b/c", dir);
    hdd_error e;
    hdd_error_clear(&e);
    int created = -1;
    assert_int_equal(hdd_io_mkdir_p(deep, &created, &e), 0);
    assert_int_equal(created, 1);
    struct stat st;
    assert_int_equal(stat(deep, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(hdd_io_mkdir_p(deep, &created, &e), 0); /* already there */
    assert_int_equal(created, 0);
    snprintf(file, sizeof file, "%s/a/f.txt", dir);
    FILE *f = fopen(file, "wb");
    assert_non_null(f);
    fputs("one\ntwo\n", f);
    fclose(f);
    char sub[700];
    snprintf(sub, sizeof sub, "%s/x", file);
    assert_int_equal(hdd_io_mkdir_p(sub, NULL, &e), HDD_EIO); /* a file in the way */
    hdd_error_clear(&e);
    assert_int_equal(hdd_io_mkdir_p(file, NULL, &e), HDD_EIO); /* exists, not a directory */
    hdd_error_clear(&e);

    char *text = NULL;
    assert_int_equal(hdd_io_read_text(file, HDD_IO_SCENARIO_MAX, &text, &e), 0);
    assert_string_equal(text, "one\ntwo\n");
    hdd_mem_free(hdd_error_allocator(&e), text);
    assert_int_equal(hdd_io_read_text(file, 4, &text, &e), HDD_ELIMIT);
    assert_null(text);
    hdd_error_clear(&e);
    assert_int_equal(hdd_io_read_text(deep, HDD_IO_SCENARIO_MAX, &text, &e), HDD_EPARSE);
    hdd_error_clear(&e);
    f = fopen(file, "wb");
    assert_non_null(f);
    fwrite("a\nb\n\0c", 1, 7, f);
    fclose(f);
    assert_int_equal(hdd_io_read_text(file, HDD_IO_SCENARIO_MAX, &text, &e), HDD_EPARSE);
    assert_int_equal(e.line, 3);
    assert_non_null(strstr(e.msg, "NUL"));
    remove(file);
    snprintf(sub, sizeof sub, "%s/a/b/c", dir);
    rmdir(sub);
    snprintf(sub, sizeof sub, "%s/a/b", dir);
    rmdir(sub);
    snprintf(sub, sizeof sub, "%s/a", dir);
    rmdir(sub);
    rmdir(dir);
}

/* the one integer parser: digits only, at most max; not-a-number and too-large told apart */
static void test_parse_unsigned(void **state)
{
    (void)state;
    unsigned long long v = 99;
    assert_int_equal(hdd_parse_unsigned("0", 10, &v), HDD_OK);
    assert_true(v == 0);
    assert_int_equal(hdd_parse_unsigned("007", 10, &v), HDD_OK);
    assert_true(v == 7);
    assert_int_equal(hdd_parse_unsigned("10", 10, &v), HDD_OK);
    assert_true(v == 10);
    assert_int_equal(hdd_parse_unsigned("11", 10, &v), HDD_ELIMIT);
    assert_int_equal(hdd_parse_unsigned("18446744073709551615", ULLONG_MAX, &v), HDD_OK);
    assert_true(v == ULLONG_MAX);
    assert_int_equal(hdd_parse_unsigned("18446744073709551616", ULLONG_MAX, &v), HDD_ELIMIT);
    assert_int_equal(hdd_parse_unsigned("99999999999999999999999", 5, &v), HDD_ELIMIT);
    v = 5;
    const char *bad[] = {"", "+1", "-1", " 1", "1 ", "1e3", "0x10", "1.0", "٣", NULL};
    for (int k = 0; bad[k]; k++) assert_int_equal(hdd_parse_unsigned(bad[k], ULLONG_MAX, &v), HDD_EPARSE);
    assert_int_equal(hdd_parse_unsigned(NULL, 1, &v), HDD_EPARSE);
    assert_true(v == 5); /* untouched on failure */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_and_values), cmocka_unit_test(test_bad_inputs_name_the_line),
        cmocka_unit_test(test_comments_on_continued_lists), cmocka_unit_test(test_parse_unsigned),
        cmocka_unit_test(test_set_and_forms),       cmocka_unit_test(test_outset_atomic),
        cmocka_unit_test(test_fmt_real_round_trips), cmocka_unit_test(test_fmt_real_matches_definition),
        cmocka_unit_test(test_fmt_real_plain), cmocka_unit_test(test_key_list_elided_visibly), cmocka_unit_test(test_actuator_describe),
        cmocka_unit_test(test_json_dump), cmocka_unit_test(test_plausibility_warnings), cmocka_unit_test(test_warnings_copy),
        cmocka_unit_test(test_defaults_are_plausible), cmocka_unit_test(test_files_mkdir_and_read),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
