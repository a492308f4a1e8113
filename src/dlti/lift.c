/* lift.c: the slow-rate equivalent of a fast-rate system seen through a hold and a decimator
 * (multirate lifting: Astrom and Wittenmark, Computer-Controlled Systems, 3rd ed., section
 * 7.7 "multirate sampling"; T. Chen and B. Francis, Optimal Sampled-Data Control Systems, 1995,
 * chapter 8).
 *
 * Over one slow period of m fast samples, x[(k+1)m] = A^m x[km] + sum_j A^(m-1-j) B u[km + j].
 * An input held over the period contributes (sum_{i<m} A^i) B; an input kept per phase
 * contributes one column A^(m-1-j) B per phase j. The output is read at the period's first
 * fast sample, y[km] = C x[km] + D u[km]. The result is exactly LTI at the slow rate: no
 * aliasing term is lost, unlike evaluating the fast response at the slow frequencies. */
#include "hddyn/dlti.h"

#include <string.h>

#include "internal.h"

int hdd_dlti_lift(const hdd_dlti *g, size_t m, const int *held, hdd_dlti **out, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    *out = NULL;
    if (!g || m == 0 || m > 4096 || !(g->ts > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: lifting needs a discrete system and a factor m >= 1");
    size_t n = g->n, mi = g->m, p = g->p;
    size_t ms = 0;
    for (size_t i = 0; i < mi; i++)
        ms += (!held || held[i]) ? 1 : m;
    int rc = hdd_dlti_create(n, ms, p, g->ts * (double)m, out, err);
    if (rc) return rc;
    hdd_dlti *s = *out;
    /* P[k] = A^k, k = 0..m */
    double *P = hdd_mem_calloc(al, n * n * (m + 1) + 1, sizeof(double));
    double *S = hdd_mem_calloc(al, n * n + 1, sizeof(double));
    if (!P || !S) {
        hdd_mem_free(al, P);
        hdd_mem_free(al, S);
        hdd_dlti_free(s);
        *out = NULL;
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dlti: out of memory");
    }
    size_t nn = n * n;
    for (size_t i = 0; i < n; i++)
        P[i + n * i] = 1.0;
    for (size_t k = 1; k <= m; k++)
        hdd_dlti_gemm(n, n, n, 1.0, P + nn * (k - 1), n, g->A, n, 0.0, P + nn * k, n);
    if (n > 0) memcpy(s->A, P + nn * m, nn * sizeof(double));
    /* S = sum_{k<m} A^k */
    for (size_t k = 0; k < m; k++)
        for (size_t i = 0; i < nn; i++)
            S[i] += P[nn * k + i];
    memcpy(s->C, g->C, p * n * sizeof(double));
    size_t col = 0;
    for (size_t i = 0; i < mi; i++) {
        const double *bi = g->B + n * i;
        if (!held || held[i]) {
            hdd_dlti_gemm(n, 1, n, 1.0, S, n, bi, n, 0.0, s->B + n * col, n);
            memcpy(s->D + p * col, g->D + p * i, p * sizeof(double));
            col++;
        } else {
            for (size_t j = 0; j < m; j++) {
                hdd_dlti_gemm(n, 1, n, 1.0, P + nn * (m - 1 - j), n, bi, n, 0.0, s->B + n * col, n);
                if (j == 0) memcpy(s->D + p * col, g->D + p * i, p * sizeof(double));
                col++;
            }
        }
    }
    hdd_mem_free(al, P);
    hdd_mem_free(al, S);
    return HDD_OK;
}
