/* fe_solve.c: the modes of an FE model for the tests (fe_solve.h). */
#include "fe_solve.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

hdd_fe_modes *fe_solve(const hdd_fe_model *m, int nmodes, unsigned dof_mask)
{
    hdd_fe_options o;
    hdd_fe_options_default(&o);
    o.nmodes = nmodes;
    o.dof_mask = dof_mask;
    hdd_fe_modes *r = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_fe_modal(m, &o, &r, &e);
    if (rc != 0) print_error("modal: %s\n", e.msg);
    assert_int_equal(rc, HDD_OK);
    return r;
}
