/* test_core.c: status names, exit-code classes, the error context, and the BLAS report. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/core.h"

static void test_strerror_and_exit_codes(void **state)
{
    (void)state;
    assert_string_equal(hdd_strerror(HDD_OK), "success");
    assert_string_equal(hdd_strerror(HDD_EPARSE), "bad input");
    assert_string_equal(hdd_strerror(-999), "unknown status");
    assert_int_equal(hdd_status_exit_code(HDD_OK), 0);
    assert_int_equal(hdd_status_exit_code(HDD_EPARSE), 2);
    assert_int_equal(hdd_status_exit_code(HDD_EUSAGE), 2);
    assert_int_equal(hdd_status_exit_code(HDD_ESINGULAR), 1);
    assert_int_equal(hdd_status_exit_code(HDD_ENOCONV), 1);
}

static void test_error_first_wins_and_format(void **state)
{
    (void)state;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_error_set(&e, HDD_EPARSE, "a.ini", 12, "bad %s", "value"), HDD_EPARSE);
    assert_int_equal(hdd_error_set(&e, HDD_ENOMEM, "b.ini", 3, "later"), HDD_ENOMEM);
    char buf[256];
    hdd_error_format(&e, buf, sizeof buf);
    assert_string_equal(buf, "a.ini:12: bad value");
    hdd_error_clear(&e);
    hdd_error_set(&e, HDD_EIO, "dir", 0, "cannot write");
    hdd_error_format(&e, buf, sizeof buf);
    assert_string_equal(buf, "dir: cannot write");
    assert_int_equal(hdd_error_set(NULL, HDD_EIO, NULL, 0, "x"), HDD_EIO);
}

/* hdd_blas_describe names an existing file as the provider of dgemm_, and a short buffer
 * still gets a terminated prefix; hdd_blas_set_threads reports 1 exactly when the loaded BLAS
 * is threaded OpenBLAS, which then runs on the requested number of threads. */
static void test_blas_report(void **state)
{
    (void)state;
    char full[512], shortbuf[8];
    hdd_blas_describe(full, sizeof full);
    const char *open = strrchr(full, '(');
    const char *path = open ? open + 1 : full;
    char file[512];
    snprintf(file, sizeof file, "%s", path);
    char *close = strrchr(file, ')');
    if (close) *close = 0;
    assert_true(file[0] == '/');
    assert_int_equal(access(file, R_OK), 0);
    memset(shortbuf, 'x', sizeof shortbuf);
    hdd_blas_describe(shortbuf, sizeof shortbuf);
    assert_int_equal(shortbuf[sizeof shortbuf - 1], 0);
    assert_int_equal(strncmp(shortbuf, full, sizeof shortbuf - 1), 0);

    union {
        void *obj;
        int (*fn)(void);
    } get;
    get.obj = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
    union {
        void *obj;
        int (*fn)(void);
    } par;
    par.obj = dlsym(RTLD_DEFAULT, "openblas_get_parallel");
    const int parallel = par.obj ? par.fn() : -1; /* 0 sequential, 1 pthreads, 2 OpenMP */
    /* only OpenBLAS's pthread build is told a thread count */
    int has = parallel == 1 && dlsym(RTLD_DEFAULT, "openblas_set_num_threads") != NULL;
    assert_int_equal(hdd_blas_set_threads(1), has);
    assert_int_equal(hdd_blas_openmp(), parallel == 2);
    /* thread-safe unless the loaded BLAS is OpenBLAS's sequential build */
    assert_int_equal(hdd_blas_thread_safe(), parallel != 0);
    if (has) {
        assert_non_null(get.obj);
        assert_int_equal(get.fn(), 1);
    }
    if (parallel >= 0) assert_non_null(strstr(full, "OpenBLAS"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strerror_and_exit_codes),
        cmocka_unit_test(test_error_first_wins_and_format),
        cmocka_unit_test(test_blas_report),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
