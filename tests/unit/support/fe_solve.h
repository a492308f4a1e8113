/* fe_solve.h: the modes of an FE model for the tests that check what is done with them. */
#ifndef HDD_TEST_FE_SOLVE_H
#define HDD_TEST_FE_SOLVE_H

#include "hddyn/fe.h"

/* hdd_fe_modal of m with the default options but nmodes and the DOF mask (HDD_FE_DOF_ALL for
 * all), the default allocator; a failure fails the test with the solver's message. The caller
 * frees the result (hdd_fe_modes_free). */
hdd_fe_modes *fe_solve(const hdd_fe_model *m, int nmodes, unsigned dof_mask);

#endif
