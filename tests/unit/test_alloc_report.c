/* test_alloc_report.c: `hddyn reproduce --quick` (hdd_reproduce_run: every analysis of the
 * thesis's chapters and the report) takes all of its memory from the caller's context and
 * gives every block back to the allocator that made it (docs/api.md "Memory";
 * support/tag_alloc.h aborts on a wrong pairing). The output set is made under A, the run is
 * given B, the commit C. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hddyn/io.h"
#include "hddyn/report.h"
#include "support/tag_alloc.h"

static void test_reproduce_quick(void **state)
{
    (void)state;
    tag_three t;
    tag_three_init(&t);
    const char *base = getenv("TMPDIR");
    char dir[512];
    snprintf(dir, sizeof dir, "%s/hdd_alloc_report_%ld", base ? base : "/tmp", (long)getpid());
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &t.ea), HDD_OK);
    hdd_reproduce_options o = {"test_alloc_report", NULL, NULL, NULL, 1};
    int rc = hdd_reproduce_run(os, &o, &t.eb);
    if (rc) fprintf(stderr, "%s\n", t.eb.msg);
    assert_int_equal(rc, HDD_OK);
    /* the whole run's memory came through B (thousands of blocks) and went back to it */
    assert_true(atomic_load(&t.B.nalloc) > 1000);
    assert_int_equal(atomic_load(&t.B.live), 0);
    assert_int_equal(atomic_load(&t.B.live_bytes), 0);
    assert_int_equal(hdd_outset_commit(os, &t.ec), HDD_OK);
    assert_int_equal(atomic_load(&t.C.live), 0);
    hdd_outset_free(os);
    tag_three_assert_empty(&t);
    char path[600];
    snprintf(path, sizeof path, "%s/index.html", dir);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(st.st_size > 10000);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_reproduce_quick)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
