/* test_inp_fuzz.c: the .inp reader on 3000 deterministic mutations of the thesis arm deck
 * (bytes flipped, lines dropped, duplicated or swapped, fields cut, numbers blown up). Every
 * mutant must either read, or fail with HDD_EPARSE / HDD_ELIMIT naming a line inside the
 * deck; never crash, leak (checked under the sanitizer build) or report another code.
 * A mutant that reads must still validate: every element's nodes exist. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/fe.h"
#include "hddyn/fe_inp.h"
#include "support/files.h"

static uint64_t rng_state = 0x9E3779B97F4A7C15ULL;
static uint64_t rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

/* line starts of text (at most max) */
static size_t lines_of(const char *t, size_t n, size_t *start, size_t max)
{
    size_t k = 0;
    start[k++] = 0;
    for (size_t i = 0; i < n && k < max; i++)
        if (t[i] == '\n' && i + 1 < n) start[k++] = i + 1;
    return k;
}

static void mutate(const char *src, size_t n, char *dst, size_t cap)
{
    static size_t start[4096];
    size_t nl = lines_of(src, n, start, 4096);
    size_t a = rnd() % nl, b = rnd() % nl;
    size_t ea = a + 1 < nl ? start[a + 1] : n, eb = b + 1 < nl ? start[b + 1] : n;
    size_t o = 0;
#define PUT(p, len)                                                                                                  \
    do {                                                                                                             \
        size_t l_ = (len);                                                                                           \
        if (o + l_ >= cap) l_ = cap - o - 1;                                                                         \
        memcpy(dst + o, (p), l_);                                                                                    \
        o += l_;                                                                                                     \
    } while (0)
    switch (rnd() % 7) {
    case 0: /* flip a few bytes to something syntactic */
        PUT(src, n);
        for (int k = 0; k < 3; k++) dst[rnd() % n] = ",*=.-eE 9\n"[rnd() % 10];
        break;
    case 1: /* drop a line */
        PUT(src, start[a]);
        PUT(src + ea, n - ea);
        break;
    case 2: /* duplicate a line */
        PUT(src, ea);
        PUT(src + start[a], ea - start[a]);
        PUT(src + ea, n - ea);
        break;
    case 3: /* move line b after line a */
        if (b < a) {
            size_t t = a;
            a = b;
            b = t;
            ea = a + 1 < nl ? start[a + 1] : n;
            eb = b + 1 < nl ? start[b + 1] : n;
        }
        PUT(src, start[a]);
        PUT(src + start[b], eb - start[b]);
        PUT(src + start[a], start[b] - start[a]);
        PUT(src + eb, n - eb);
        break;
    case 4: /* cut a line short */
        PUT(src, start[a] + (ea - start[a]) / 2);
        PUT("\n", 1);
        PUT(src + ea, n - ea);
        break;
    case 5: /* blow a number up */
        PUT(src, ea > start[a] ? ea - 1 : ea);
        if (rnd() % 2) PUT("99999999999999999999", 20);
        else PUT("-1e308", 6);
        PUT("\n", 1);
        PUT(src + ea, n - ea);
        break;
    default: /* truncate the deck */
        PUT(src, start[a]);
        break;
    }
#undef PUT
    dst[o] = '\0';
}

static void test_mutants(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/thesis/arm.inp", HDD_SOURCE_DIR);
    size_t n;
    char *src = test_slurp_must(path, &n);
    size_t cap = 2 * n + 64;
    char *buf = malloc(cap);
    assert_non_null(buf);
    int nread = 0, nfail = 0;
    for (int it = 0; it < 3000; it++) {
        mutate(src, n, buf, cap);
        size_t nlines = 1;
        for (const char *p = buf; *p; p++) nlines += *p == '\n';
        hdd_fe_model *m = NULL;
        hdd_error e;
        hdd_error_clear(&e);
        hdd_fe_inp_notes notes;
        int rc = hdd_fe_inp_read_string("mutant.inp", buf, &m, &notes, &e);
        if (rc == 0) {
            nread++;
            for (size_t i = 0; i < m->nelems; i++)
                for (int j = 0; j < m->elems[i].nnode; j++)
                    assert_true(hdd_fe_model_node_index(m, m->elems[i].node[j]) >= 0);
            hdd_fe_inp_notes_free(&notes);
            hdd_fe_model_free(m);
            continue;
        }
        nfail++;
        if (!(rc == HDD_EPARSE || rc == HDD_ELIMIT) || e.line < 0 || (size_t)e.line > nlines)
            fprintf(stderr, "mutant %d: rc %d, %s:%ld: %s\n", it, rc, e.file, e.line, e.msg);
        assert_true(rc == HDD_EPARSE || rc == HDD_ELIMIT);
        assert_null(m);
        assert_true(e.line >= 0 && (size_t)e.line <= nlines);
        assert_true(e.msg[0] != '\0');
    }
    /* both outcomes occur, so the mutations neither always break nor never touch the deck */
    assert_true(nread > 100 && nfail > 100);
    free(buf);
    free(src);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_mutants)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
