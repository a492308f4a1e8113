/* test_mem_each.c: the list forms of the memory API (core.h, docs/api.md "Memory"):
 * HDD_MEM_CALLOC_DOUBLES makes a list of same-length arrays all or none, HDD_MEM_FREE_ALL frees
 * a list, hdd_error_nomem records the out-of-memory error. Failures are injected with the
 * checking allocator's fail_after (support/tag_alloc.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "hddyn/core.h"
#include "support/tag_alloc.h"

typedef struct three {
    double *x, *y, *z;
} three;

/* every array is made, zeroed, distinct and of n doubles; HDD_MEM_FREE_ALL gives all back */
static void test_calloc_doubles_ok(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 21);
    const size_t n = 7;
    three o = {0};
    assert_int_equal(HDD_MEM_CALLOC_DOUBLES(&t.a, n, &o.x, &o.y, &o.z), HDD_OK);
    assert_int_equal(atomic_load(&t.live), 3);
    assert_int_equal(atomic_load(&t.live_bytes), (long)(3 * n * sizeof(double)));
    assert_true(o.x != o.y && o.y != o.z && o.x != o.z);
    double *arrays[] = {o.x, o.y, o.z};
    for (size_t k = 0; k < 3; k++) {
        assert_non_null(arrays[k]);
        assert_int_equal(tag_alloc_owner(arrays[k]), 21);
        for (size_t i = 0; i < n; i++)
            assert_true(arrays[k][i] == 0.0);
        for (size_t i = 0; i < n; i++)
            arrays[k][i] = (double)(k * n + i); /* each block holds n doubles */
    }
    assert_true(o.z[n - 1] == (double)(3 * n - 1));
    HDD_MEM_FREE_ALL(&t.a, o.x, o.y, o.z);
    assert_int_equal(atomic_load(&t.live), 0);
    assert_int_equal(atomic_load(&t.nfree), 3);
}

/* the k-th request fails, for each k: HDD_ENOMEM, every pointer NULL (also those set before the
 * call and those after the failing one), and nothing left allocated */
static void test_calloc_doubles_fail(void **state)
{
    (void)state;
    double stale;
    for (long k = 1; k <= 4; k++) {
        tag_alloc t;
        tag_alloc_init(&t, 22);
        double *p[4] = {&stale, &stale, &stale, &stale};
        atomic_store(&t.fail_after, k);
        int rc = HDD_MEM_CALLOC_DOUBLES(&t.a, 5, &p[0], &p[1], &p[2], &p[3]);
        assert_int_equal(rc, HDD_ENOMEM);
        for (int i = 0; i < 4; i++)
            assert_null(p[i]);
        assert_int_equal(atomic_load(&t.live), 0);
        assert_int_equal(atomic_load(&t.nalloc), k - 1); /* stopped at the failing one */
        assert_int_equal(atomic_load(&t.nfree), k - 1);
    }
}

/* n * sizeof(double) that overflows is a failure, not a short block */
static void test_calloc_doubles_overflow(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 23);
    double *a = NULL, *b = NULL;
    assert_int_equal(HDD_MEM_CALLOC_DOUBLES(&t.a, (size_t)-1 / 4, &a, &b), HDD_ENOMEM);
    assert_null(a);
    assert_null(b);
    assert_int_equal(atomic_load(&t.live), 0);
}

/* n = 0 gives distinct blocks (hdd_mem_calloc's rule), which free as any other */
static void test_calloc_doubles_empty(void **state)
{
    (void)state;
    tag_alloc t;
    tag_alloc_init(&t, 24);
    double *a = NULL, *b = NULL, *c = NULL;
    assert_int_equal(HDD_MEM_CALLOC_DOUBLES(&t.a, 0, &a, &b, &c), HDD_OK);
    assert_true(a && b && c && a != b && b != c);
    HDD_MEM_FREE_ALL(&t.a, a, b, c, NULL);
    assert_int_equal(atomic_load(&t.live), 0);
}

/* hdd_error_nomem: HDD_ENOMEM with the library's one message; the first error still wins */
static void test_error_nomem(void **state)
{
    (void)state;
    hdd_error err;
    hdd_error_init(&err, NULL);
    assert_int_equal(hdd_error_nomem(&err), HDD_ENOMEM);
    assert_int_equal(err.code, HDD_ENOMEM);
    assert_string_equal(err.msg, "out of memory");
    assert_string_equal(err.file, "");
    hdd_error_init(&err, NULL);
    hdd_error_set(&err, HDD_EPARSE, "a.ini", 4, "bad key");
    assert_int_equal(hdd_error_nomem(&err), HDD_ENOMEM);
    assert_int_equal(err.code, HDD_EPARSE);
    assert_string_equal(err.msg, "bad key");
    assert_int_equal(hdd_error_nomem(NULL), HDD_ENOMEM); /* err may be NULL, as for hdd_error_set */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_calloc_doubles_ok),
        cmocka_unit_test(test_calloc_doubles_fail),
        cmocka_unit_test(test_calloc_doubles_overflow),
        cmocka_unit_test(test_calloc_doubles_empty),
        cmocka_unit_test(test_error_nomem),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
