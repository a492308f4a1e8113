/* swap.h: exchange of two elements of an array, for the insertion sorts that keep parallel
 * arrays in step (src/ema/correlate.c: the mode pairs; src/stability/floquet.c: the
 * multipliers). Library-internal, header-only. */
#ifndef HDDYN_CORE_SWAP_H
#define HDDYN_CORE_SWAP_H

#include <stddef.h>

static inline void hdd_swap_double(double *x, size_t i, size_t j)
{
    double t = x[i];
    x[i] = x[j];
    x[j] = t;
}

static inline void hdd_swap_size(size_t *x, size_t i, size_t j)
{
    size_t t = x[i];
    x[i] = x[j];
    x[j] = t;
}

#endif
