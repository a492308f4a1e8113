/* toy_sweep.h: a closed-form model for the tests of the sweep machinery (sweep.h), so that
 * every metric of every point is known: f = a^2 + b over the keys p.a (default 1) and p.b
 * (default 0), and n, the number of assignments the point gave; a point with f > 1e3 fails
 * (HDD_ENOCONV). The context counts the evaluations over all workers (evals), each point of
 * the grid a = 0..9, b = 0, 1, other (point_evals[3 a + j]), and may raise a cancel flag after
 * cancel_after of them. All workers share the context (the counters are atomic). */
#ifndef HDD_TEST_TOY_SWEEP_H
#define HDD_TEST_TOY_SWEEP_H

#include "hddyn/sweep.h"

#define TOY_NMETRICS 2

typedef struct toy_ctx {
    int evals;
    int point_evals[30];
    int cancel_after; /* > 0 with cancel: *cancel = 1 at that evaluation */
    volatile hdd_cancel_flag *cancel;
} toy_ctx;

extern const hdd_key_spec toy_keys[2];

/* The model over c (which must outlive it). */
hdd_sweep_model toy_model(toy_ctx *c);

/* The target of m: toy_keys, base "p.a=1\np.b=0\n", default plot f. */
hdd_sweep_target toy_target(const hdd_sweep_model *m);

#endif
