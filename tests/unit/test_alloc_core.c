/* test_alloc_core.c: the call context's allocator (core.h, docs/api.md "Memory") and the
 * tests' checking allocator (support/tag_alloc.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "hddyn/core.h"
#include "support/tag_alloc.h"

/* hdd_error_init takes a full table or none, and copies it */
static void test_init_rules(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 7);
    hdd_error err;
    assert_int_equal(hdd_error_init(&err, &t.a), HDD_OK);
    assert_ptr_equal(hdd_error_allocator(&err)->ud, &t);
    assert_int_equal(err.code, 0);
    /* re-initialising a context with its own allocator keeps it (a aliases err->alloc) */
    hdd_error_set(&err, HDD_EPARSE, "f.ini", 3, "bad");
    assert_int_equal(hdd_error_init(&err, hdd_error_allocator(&err)), HDD_OK);
    assert_int_equal(err.code, 0);
    assert_ptr_equal(err.alloc.malloc_fn, t.a.malloc_fn);
    /* a partial table is refused, the context falls back to the default */
    hdd_allocator half = t.a;
    half.free_fn = NULL;
    assert_int_equal(hdd_error_init(&err, &half), HDD_EINVAL);
    assert_int_equal(err.code, HDD_EINVAL);
    assert_non_null(strstr(err.msg, "free_fn"));
    assert_null(err.alloc.malloc_fn);
    /* NULL: the default; the default's table is all zero */
    assert_int_equal(hdd_error_init(&err, NULL), HDD_OK);
    assert_null(hdd_error_allocator(&err)->malloc_fn);
    assert_non_null(hdd_error_allocator(NULL));
    assert_null(hdd_error_allocator(NULL)->malloc_fn);
}

/* dismiss forgets the error and keeps the allocator; clear resets both */
static void test_dismiss_clear(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 8);
    hdd_error err;
    tag_alloc_context(&t, &err);
    hdd_error_set(&err, HDD_EIO, "x", 1, "first");
    assert_int_equal(hdd_error_set(&err, HDD_EPARSE, "y", 2, "second"), HDD_EPARSE);
    assert_string_equal(err.msg, "first"); /* the first error wins */
    hdd_error_dismiss(&err);
    assert_int_equal(err.code, 0);
    assert_string_equal(err.msg, "");
    assert_string_equal(err.file, "");
    assert_int_equal(err.line, 0);
    assert_ptr_equal(err.alloc.ud, &t);
    hdd_error_set(&err, HDD_EPARSE, "y", 2, "second");
    assert_string_equal(err.msg, "second");
    hdd_error_clear(&err);
    assert_int_equal(err.code, 0);
    assert_null(err.alloc.malloc_fn);
    hdd_error_dismiss(NULL);
    hdd_error_clear(NULL);
}

/* hdd_mem_* go through the table given, and count in it */
static void test_mem_through_table(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 9);
    const hdd_allocator *a = &t.a;
    double *x = hdd_mem_calloc(a, 100, sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < 100; i++) assert_true(x[i] == 0.0);
    for (int i = 0; i < 100; i++) x[i] = i;
    assert_int_equal(tag_alloc_owner(x), 9);
    x = hdd_mem_realloc(a, x, 1000 * sizeof *x);
    assert_non_null(x);
    for (int i = 0; i < 100; i++) assert_true(x[i] == i); /* content kept */
    char *s = hdd_mem_strdup(a, "pivot");
    char *f = hdd_mem_strdupf(a, "%s at %d rpm: %.3g", "mode 2", 7200, 1234.5678);
    assert_string_equal(s, "pivot");
    assert_string_equal(f, "mode 2 at 7200 rpm: 1.23e+03");
    void *z = hdd_mem_malloc(a, 0); /* a unique block */
    assert_non_null(z);
    assert_int_equal(atomic_load(&t.live), 4);
    assert_int_equal(atomic_load(&t.nalloc), 4);
    assert_int_equal(atomic_load(&t.nrealloc), 1);
    /* exact: x grown to 1000 doubles, "pivot" and its NUL (6), the 28 characters of f and
     * its NUL (29), and the 0-byte request, which asks the table for 1 byte */
    assert_int_equal(atomic_load(&t.live_bytes), 1000 * (long)sizeof(double) + 6 + 29 + 1);
    hdd_mem_free(a, x);
    hdd_mem_free(a, s);
    hdd_mem_free(a, f);
    hdd_mem_free(a, z);
    hdd_mem_free(a, NULL);
    assert_int_equal(atomic_load(&t.live), 0);
    assert_int_equal(atomic_load(&t.live_bytes), 0);
    /* overflow of n * size is refused before the allocator is asked */
    assert_null(hdd_mem_calloc(a, SIZE_MAX / 2, 4));
    assert_int_equal(atomic_load(&t.nalloc), 4);
    /* a failing allocator's NULL comes back as NULL */
    atomic_store(&t.fail_after, 1);
    assert_null(hdd_mem_malloc(a, 16));
    atomic_store(&t.fail_after, 1);
    assert_null(hdd_mem_strdup(a, "x"));
    assert_int_equal(atomic_load(&t.live), 0);
    /* the default (NULL or an all-zero table) is the C library's */
    hdd_allocator zero = {0};
    char *d = hdd_mem_strdup(&zero, "default");
    assert_string_equal(d, "default");
    hdd_mem_free(NULL, d);
}

/* the checking allocator stops the process on a wrong pairing: a block freed or grown
 * through another allocator, or freed twice */
static int child_status(int which)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        tag_alloc t1, t2;
        tag_alloc_init(&t1, 1);
        tag_alloc_init(&t2, 2);
        void *p = hdd_mem_malloc(&t1.a, 64);
        (void)!freopen("/dev/null", "w", stderr);
        if (which == 0) hdd_mem_free(&t2.a, p);
        if (which == 1) {
            hdd_mem_free(&t1.a, p);
            hdd_mem_free(&t1.a, p);
        }
        if (which == 2) (void)hdd_mem_realloc(&t2.a, p, 128);
        if (which == 3) hdd_mem_free(&t1.a, p); /* the right pairing: no abort */
        _exit(0);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    return st;
}

static int aborted(int st) { return WIFSIGNALED(st) && WTERMSIG(st) == SIGABRT; }

static void test_wrong_pairing_aborts(void **state)
{
    (void)state;
    assert_true(aborted(child_status(0))); /* freed through another allocator */
    int st;
#if !defined(__SANITIZE_ADDRESS__)
    /* freed twice: tag_alloc aborts (under AddressSanitizer its second look at the freed
     * header would be ASan's report, which the asan stage counts as a failure: ASan itself
     * catches a double free there) */
    st = child_status(1);
    assert_true(aborted(st));
#endif
    assert_true(aborted(child_status(2))); /* grown through another allocator */
    st = child_status(3);                  /* the right pairing */
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_rules),
        cmocka_unit_test(test_dismiss_clear),
        cmocka_unit_test(test_mem_through_table),
        cmocka_unit_test(test_wrong_pairing_aborts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
