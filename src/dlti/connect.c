/* connect.c: series and parallel connection of state-space systems (Franklin, Powell and
 * Workman, Digital Control of Dynamic Systems, 3rd ed., section 4.3; the block forms are the
 * standard ones).
 *     series y = g2(g1(u)):  A = [[A1, 0], [B2 C1, A2]], B = [B1; B2 D1], C = [D2 C1, C2], D = D2 D1
 *     parallel y = g1(u) + g2(u): A = diag(A1, A2), B = [B1; B2], C = [C1, C2], D = D1 + D2
 *     join y = g1(u1) + g2(u2):   A = diag(A1, A2), B = diag(B1, B2), C = [C1, C2], D = [D1, D2] */
#include "hddyn/dlti.h"

#include <math.h>

#include "internal.h"

static int same_rate(const hdd_dlti *a, const hdd_dlti *b, hdd_error *err)
{
    if (fabs(a->ts - b->ts) > 1e-12 * fmax(a->ts, b->ts))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: systems of different sample times (%g s, %g s)", a->ts,
                             b->ts);
    return 0;
}

int hdd_dlti_series(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (g1->p != g2->m)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: series of %zu outputs into %zu inputs", g1->p, g2->m);
    int rc = same_rate(g1, g2, err);
    if (rc) return rc;
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m = g1->m, q = g1->p, p = g2->p;
    rc = hdd_dlti_create(N, m, p, g1->ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_blockdiag(g->A, g1->A, n1, g2->A, n2);
    for (size_t j = 0; j < n1; j++)
        for (size_t i = 0; i < n2; i++) {
            double s = 0;
            for (size_t k = 0; k < q; k++)
                s += g2->B[i + n2 * k] * g1->C[k + q * j];
            g->A[n1 + i + N * j] = s;
        }
    for (size_t j = 0; j < m; j++) {
        for (size_t i = 0; i < n1; i++)
            g->B[i + N * j] = g1->B[i + n1 * j];
        for (size_t i = 0; i < n2; i++) {
            double s = 0;
            for (size_t k = 0; k < q; k++)
                s += g2->B[i + n2 * k] * g1->D[k + q * j];
            g->B[n1 + i + N * j] = s;
        }
    }
    for (size_t i = 0; i < p; i++) {
        for (size_t j = 0; j < n1; j++) {
            double s = 0;
            for (size_t k = 0; k < q; k++)
                s += g2->D[i + p * k] * g1->C[k + q * j];
            g->C[i + p * j] = s;
        }
        for (size_t j = 0; j < n2; j++)
            g->C[i + p * (n1 + j)] = g2->C[i + p * j];
        for (size_t j = 0; j < m; j++) {
            double s = 0;
            for (size_t k = 0; k < q; k++)
                s += g2->D[i + p * k] * g1->D[k + q * j];
            g->D[i + p * j] = s;
        }
    }
    return HDD_OK;
}

int hdd_dlti_parallel(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (g1->m != g2->m || g1->p != g2->p)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: parallel systems of different sizes (%zux%zu, %zux%zu)",
                             g1->p, g1->m, g2->p, g2->m);
    int rc = same_rate(g1, g2, err);
    if (rc) return rc;
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m = g1->m, p = g1->p;
    rc = hdd_dlti_create(N, m, p, g1->ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_blockdiag(g->A, g1->A, n1, g2->A, n2);
    hdd_dlti_copy_block(n1, m, g1->B, n1, g->B, N);
    hdd_dlti_copy_block(n2, m, g2->B, n2, g->B + n1, N);
    hdd_dlti_copy_block(p, n1, g1->C, p, g->C, p);
    hdd_dlti_copy_block(p, n2, g2->C, p, g->C + p * n1, p);
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < p; i++)
            g->D[i + p * j] = g1->D[i + p * j] + g2->D[i + p * j];
    return HDD_OK;
}

int hdd_dlti_join(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (g1->p != g2->p)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: joined systems with %zu and %zu outputs", g1->p, g2->p);
    int rc = same_rate(g1, g2, err);
    if (rc) return rc;
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m1 = g1->m, m2 = g2->m, p = g1->p;
    rc = hdd_dlti_create(N, m1 + m2, p, g1->ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_blockdiag(g->A, g1->A, n1, g2->A, n2);
    hdd_dlti_copy_block(n1, m1, g1->B, n1, g->B, N);
    hdd_dlti_copy_block(n2, m2, g2->B, n2, g->B + n1 + N * m1, N);
    hdd_dlti_copy_block(p, n1, g1->C, p, g->C, p);
    hdd_dlti_copy_block(p, n2, g2->C, p, g->C + p * n1, p);
    hdd_dlti_copy_block(p, m1, g1->D, p, g->D, p);
    hdd_dlti_copy_block(p, m2, g2->D, p, g->D + p * m1, p);
    return HDD_OK;
}
