/* test_core.c: status names, exit-code classes, the error context, and the BLAS report. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <dlfcn.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/core.h"
#include "hddyn/report.h"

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
/* Issue 12 item 11: nothing is cut silently. A message longer than the error's field ends in
 * "..."; a path of PATH_MAX length is kept whole, a longer one keeps its end (the file's
 * name) after "..."; hdd_strdupf holds any length. */
static void test_error_never_cut_silently(void **state)
{
    (void)state;
    static char big[6000];
    memset(big, 'a', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    hdd_error e;
    hdd_error_clear(&e);
    hdd_error_set(&e, HDD_EPARSE, NULL, 0, "value '%s' is bad", big);
    size_t n = strlen(e.msg);
    assert_int_equal(n, HDD_ERROR_MSG_MAX - 1);
    assert_string_equal(e.msg + n - 3, "...");
    hdd_error_clear(&e);
    hdd_error_set(&e, HDD_EPARSE, "short.ini", 3, "fits");
    assert_string_equal(e.msg, "fits");
    assert_string_equal(e.file, "short.ini");
    static char path[5000];
    memset(path, 'd', sizeof path - 1);
    path[sizeof path - 1] = '\0';
    memcpy(path + sizeof path - 10, "/deck.inp", 9);
    hdd_error_clear(&e);
    hdd_error_set(&e, HDD_EPARSE, path, 7, "x");
    assert_memory_equal(e.file, "...", 3);
    assert_string_equal(e.file + strlen(e.file) - 9, "/deck.inp");
    path[4000] = '\0';
    hdd_error_clear(&e);
    hdd_error_set(&e, HDD_EPARSE, path, 7, "x");
    assert_string_equal(e.file, path);
    char *s = hdd_mem_strdupf(NULL, "%s|%d", big, 42);
    assert_non_null(s);
    assert_int_equal(strlen(s), sizeof big - 1 + 3);
    assert_string_equal(s + sizeof big - 1, "|42");
    hdd_mem_free(NULL, s);
}

/* The report holds text and table cells of any length (the Floquet table's last row was cut
 * at 90 characters, a paragraph at 4095). */
static void test_report_never_cuts(void **state)
{
    (void)state;
    static char big[10000];
    memset(big, 'w', sizeof big - 1);
    big[sizeof big - 1] = '\0';
    big[sizeof big - 2] = 'Z';
    hdd_error e;
    hdd_error_clear(&e);
    hdd_report *r = NULL;
    assert_int_equal(hdd_report_create("t", &r, &e), 0);
    hdd_report_text(r, "start %s end", big);
    const char *cell = hdd_report_strf(r, "transient (%s)", big);
    assert_int_equal(strlen(cell), sizeof big - 1 + 12);
    const char *hdr[] = {"a"};
    const char *cells[] = {cell};
    hdd_report_table(r, "tab", 1, hdr, 1, cells);
    assert_int_equal(hdd_report_failed(r), 0);
    char *doc = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&doc, &len);
    assert_non_null(f);
    assert_int_equal(hdd_report_write(r, f, &e), 0);
    fclose(f);
    assert_non_null(strstr(doc, "wZ end</p>"));
    assert_non_null(strstr(doc, "wZ)</td>"));
    free(doc);
    hdd_report_free(r);
}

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
        cmocka_unit_test(test_error_never_cut_silently),
        cmocka_unit_test(test_report_never_cuts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
