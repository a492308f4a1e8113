/* model.c: the state-space object of dlti.h: create, free, copy, a SISO transfer function in
 * controllable canonical form (Franklin, Powell and Workman, Digital Control of Dynamic
 * Systems, 3rd ed., section 4.3.3), and output scaling. */
#include "hddyn/dlti.h"

#include <math.h>
#include <string.h>

int hdd_dlti_create(size_t n, size_t m, size_t p, double ts, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (m == 0 || p == 0 || !(ts >= 0) || !isfinite(ts))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: bad system size (n %zu, m %zu, p %zu) or sample time %g",
                             n, m, p, ts);
    if (n > 100000 || m > 100000 || p > 100000)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "dlti: system too large (n %zu, m %zu, p %zu)", n, m, p);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_dlti *g = hdd_mem_calloc(a, 1, sizeof *g);
    if (!g) goto fail;
    g->alloc = *a;
    g->n = n;
    g->m = m;
    g->p = p;
    g->ts = ts;
    /* n may be 0: allocate at least one element so that the pointers are valid */
    g->A = hdd_mem_calloc(a, n * n + 1, sizeof(double));
    g->B = hdd_mem_calloc(a, n * m + 1, sizeof(double));
    g->C = hdd_mem_calloc(a, p * n + 1, sizeof(double));
    g->D = hdd_mem_calloc(a, p * m, sizeof(double));
    if (!g->A || !g->B || !g->C || !g->D) goto fail;
    *out = g;
    return HDD_OK;
fail:
    hdd_dlti_free(g);
    return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dlti: out of memory");
}

void hdd_dlti_free(hdd_dlti *g)
{
    if (!g) return;
    hdd_allocator a = g->alloc;
    HDD_MEM_FREE_ALL(&a, g->A, g->B, g->C, g->D, g);
}

int hdd_dlti_copy(const hdd_dlti *g, hdd_dlti **out, hdd_error *err)
{
    int rc = hdd_dlti_create(g->n, g->m, g->p, g->ts, out, err);
    if (rc) return rc;
    hdd_dlti *c = *out;
    memcpy(c->A, g->A, g->n * g->n * sizeof(double));
    memcpy(c->B, g->B, g->n * g->m * sizeof(double));
    memcpy(c->C, g->C, g->p * g->n * sizeof(double));
    memcpy(c->D, g->D, g->p * g->m * sizeof(double));
    return HDD_OK;
}

int hdd_dlti_from_tf(const double *num, size_t nnum, const double *den, size_t nden, double ts, hdd_dlti **out,
                     hdd_error *err)
{
    *out = NULL;
    if (!num || !den || nnum == 0 || nden == 0 || nnum > nden)
        return hdd_error_set(
            err, HDD_EINVAL, NULL, 0,
            "dlti: transfer function must be proper (numerator of %zu coefficients, denominator of %zu)", nnum, nden);
    if (!hdd_all_finite(num, nnum) || !hdd_all_finite(den, nden))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "dlti: transfer function coefficient not finite");
    if (den[0] == 0.0) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: leading denominator coefficient is zero");
    size_t n = nden - 1;
    int rc = hdd_dlti_create(n, 1, 1, ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    double a0 = den[0];
    /* numerator padded to the denominator's degree: b_i, i = 0..n */
    double b0 = (nnum == nden) ? num[0] / a0 : 0.0;
    g->D[0] = b0;
    /* controllable canonical form: x1' = -a1 x1 - ... - an xn + u, x_{i+1}' = x_i,
     * y = sum_i (b_i - b0 a_i) x_i + b0 u */
    for (size_t i = 0; i < n; i++) {
        double ai = den[i + 1] / a0;
        size_t off = nden - nnum; /* number of leading zeros of the padded numerator */
        double bi = (i + 1 >= off) ? num[i + 1 - off] / a0 : 0.0;
        g->A[0 + n * i] = -ai;
        if (i + 1 < n) g->A[(i + 1) + n * i] = 1.0;
        g->C[i] = bi - b0 * ai;
    }
    if (n > 0) g->B[0] = 1.0;
    return HDD_OK;
}

void hdd_dlti_scale(hdd_dlti *g, double k)
{
    for (size_t i = 0; i < g->p * g->n; i++)
        g->C[i] *= k;
    for (size_t i = 0; i < g->p * g->m; i++)
        g->D[i] *= k;
}
