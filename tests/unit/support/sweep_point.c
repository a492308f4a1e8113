/* sweep_point.c: the actuator's parameters at a point of a sweep plan (sweep_point.h). */
#include "sweep_point.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>

void sweep_point_params(const hdd_sweep_actuator *a, const hdd_sweep_plan *sp, size_t i, hdd_actuator_params *p,
                        hdd_actuator_options *o)
{
    size_t n = hdd_sweep_plan_nparams(sp);
    assert_true(n <= SWEEP_POINT_MAXPARAMS);
    char buf[SWEEP_POINT_MAXPARAMS * HDD_SWEEP_ASSIGN_MAX];
    const char *ptrs[SWEEP_POINT_MAXPARAMS];
    hdd_sweep_plan_assign(sp, i, buf, ptrs);
    hdd_error err;
    hdd_error_clear(&err);
    int rc = hdd_sweep_actuator_params(a, ptrs, n, p, o, &err);
    if (rc) print_error("point %zu: %s\n", i, err.msg);
    assert_int_equal(rc, 0);
}
