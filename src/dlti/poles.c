/* poles.c: the poles of a state space (the eigenvalues of A, LAPACK dgeev) and stability from
 * them: a discrete system is asymptotically stable when every pole lies inside the unit circle,
 * a continuous one when every pole lies in the open left half-plane (Astrom and Wittenmark,
 * Computer-Controlled Systems, 3rd ed., section 3.2). The tolerance keeps a pole that rounding
 * moved off the stability boundary (an integrator at z = 1) from counting as stable. */
#include "hddyn/dlti.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

int hdd_dlti_poles(const hdd_dlti *g, double *re, double *im, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = g->n;
    if (n == 0) return HDD_OK;
    if (!hdd_all_finite(g->A, n * n)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "poles: A not finite");
    double *a = hdd_mem_calloc(al, n * n, sizeof(double)), *work = NULL;
    if (!a) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "poles: out of memory");
    memcpy(a, g->A, n * n * sizeof(double));
    /* dgeev's workspace from the context, not from malloc as in LAPACKE_dgeev, of the size the
     * routine's query gives (as LAPACKE_dgeev sizes it: the same LAPACK call runs) */
    double dummy = 0, wq = 0;
    lapack_int ln = (lapack_int)n;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', ln, a, ln, re, im, &dummy, 1, &dummy, 1, &wq, -1);
    if (info == 0 && !(work = hdd_mem_malloc(al, (size_t)wq * sizeof(double)))) {
        hdd_mem_free(al, a);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "poles: out of memory");
    }
    if (info == 0)
        info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', ln, a, ln, re, im, &dummy, 1, &dummy, 1, work,
                                  (lapack_int)wq);
    HDD_MEM_FREE_ALL(al, a, work);
    if (info != 0) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "poles: dgeev failed (info %d)", (int)info);
    return HDD_OK;
}

int hdd_dlti_stable(const hdd_dlti *g, double tol, int *stable, double *radius, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = g->n;
    int disc = g->ts > 0;
    if (n == 0) {
        *stable = 1;
        if (radius) *radius = disc ? 0.0 : -INFINITY;
        return HDD_OK;
    }
    double *re = hdd_mem_calloc(al, 2 * n, sizeof(double));
    if (!re) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "poles: out of memory");
    int rc = hdd_dlti_poles(g, re, re + n, err);
    if (rc) {
        hdd_mem_free(al, re);
        return rc;
    }
    double r = disc ? 0.0 : -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double v = disc ? hypot(re[i], re[n + i]) : re[i];
        if (v > r) r = v;
    }
    hdd_mem_free(al, re);
    *stable = disc ? (r < 1.0 - tol) : (r < -tol);
    if (radius) *radius = r;
    return HDD_OK;
}
