/* sweep_point.h: what the actuator runs at a point of a sweep plan, for tests that compare a
 * sweep's or a map's numbers with the actuator run directly. */
#ifndef HDD_TEST_SWEEP_POINT_H
#define HDD_TEST_SWEEP_POINT_H

#include "hddyn/actuator.h"
#include "hddyn/sweep.h"

#define SWEEP_POINT_MAXPARAMS 8

/* The actuator's parameters and options at point i of plan sp (its assignments applied to
 * a's base scenario); a failure fails the test. */
void sweep_point_params(const hdd_sweep_actuator *a, const hdd_sweep_plan *sp, size_t i, hdd_actuator_params *p,
                        hdd_actuator_options *o);

#endif
