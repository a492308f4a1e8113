/* test_core.c: status names, exit-code classes and the error context. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strerror_and_exit_codes),
        cmocka_unit_test(test_error_first_wins_and_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
