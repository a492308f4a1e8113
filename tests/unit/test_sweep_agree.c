/* test_sweep_agree.c: the ranks' agreement that every one could start (hdd_sweep_comm_agree),
 * over ranks that are threads (support/fake_comm.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "hddyn/sweep.h"
#include "support/fake_comm.h"

typedef struct agree_arg {
    fake_world *w;
    int rank, code;  /* in */
    int all, lead;   /* out */
} agree_arg;

static void *agree_thread(void *p)
{
    agree_arg *a = p;
    fake_rank r;
    hdd_sweep_comm c;
    fake_comm(a->w, a->rank, &r, &c);
    a->all = hdd_sweep_comm_agree(&c, a->code, &a->lead);
    return NULL;
}

/* codes[q] for rank q of a world of n: every rank gets the largest and rank 0's */
static void agree_case(int n, const int *codes)
{
    fake_world w;
    fake_world_init(&w, n);
    agree_arg a[FAKE_COMM_MAX];
    void *args[FAKE_COMM_MAX];
    int worst = 0;
    for (int q = 0; q < n; q++) {
        a[q] = (agree_arg){&w, q, codes[q], -7, -7};
        args[q] = &a[q];
        if (codes[q] > worst) worst = codes[q];
    }
    fake_world_run(&w, agree_thread, args);
    for (int q = 0; q < n; q++) {
        assert_int_equal(a[q].all, worst);
        assert_int_equal(a[q].lead, codes[0]);
    }
    fake_world_destroy(&w);
}

static void test_agree(void **state)
{
    (void)state;
    agree_case(2, (const int[]){0, 0});
    agree_case(2, (const int[]){0, 2}); /* rank 1 alone: rank 0 learns it, and that it was fine */
    agree_case(2, (const int[]){2, 0});
    agree_case(2, (const int[]){1, 2});
    agree_case(3, (const int[]){0, 1, 0});
    agree_case(4, (const int[]){0, 0, 0, 2});
    agree_case(4, (const int[]){1, 1, 1, 1});
}

/* one process: no collective, the code itself */
static void test_agree_solo(void **state)
{
    (void)state;
    int lead = -1;
    assert_int_equal(hdd_sweep_comm_agree(NULL, 2, &lead), 2);
    assert_int_equal(lead, 2);
    assert_int_equal(hdd_sweep_comm_agree(NULL, 0, NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agree),
        cmocka_unit_test(test_agree_solo),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
