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

/* The system of n1 + n2 states, m inputs and p outputs with the blocks every connection shares:
 * A = diag(A1, A2), B1 in the first n1 rows and m1 = g1->m columns of B, C2 in the last n2 columns
 * of C; the rest zero, for the caller's connection to fill. */
static int connect_begin(const hdd_dlti *g1, const hdd_dlti *g2, size_t m, size_t p, hdd_dlti **out, hdd_error *err)
{
    int rc = same_rate(g1, g2, err);
    if (rc) return rc;
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2;
    rc = hdd_dlti_create(N, m, p, g1->ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_blockdiag(g->A, g1->A, n1, g2->A, n2);
    hdd_dlti_copy_block(n1, g1->m, g1->B, n1, g->B, N);
    hdd_dlti_copy_block(p, n2, g2->C, p, g->C + p * n1, p);
    return HDD_OK;
}

int hdd_dlti_series(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (g1->p != g2->m)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: series of %zu outputs into %zu inputs", g1->p, g2->m);
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m = g1->m, q = g1->p, p = g2->p;
    int rc = connect_begin(g1, g2, m, p, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_gemm(n2, n1, q, 1.0, g2->B, n2, g1->C, q, 0.0, g->A + n1, N); /* B2 C1 */
    hdd_dlti_gemm(n2, m, q, 1.0, g2->B, n2, g1->D, q, 0.0, g->B + n1, N);  /* B2 D1 */
    hdd_dlti_gemm(p, n1, q, 1.0, g2->D, p, g1->C, q, 0.0, g->C, p);        /* D2 C1 */
    hdd_dlti_gemm(p, m, q, 1.0, g2->D, p, g1->D, q, 0.0, g->D, p);         /* D2 D1 */
    return HDD_OK;
}

int hdd_dlti_parallel(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    if (g1->m != g2->m || g1->p != g2->p)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: parallel systems of different sizes (%zux%zu, %zux%zu)",
                             g1->p, g1->m, g2->p, g2->m);
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m = g1->m, p = g1->p;
    int rc = connect_begin(g1, g2, m, p, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_copy_block(n2, m, g2->B, n2, g->B + n1, N);
    hdd_dlti_copy_block(p, n1, g1->C, p, g->C, p);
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
    size_t n1 = g1->n, n2 = g2->n, N = n1 + n2, m1 = g1->m, m2 = g2->m, p = g1->p;
    int rc = connect_begin(g1, g2, m1 + m2, p, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    hdd_dlti_copy_block(n2, m2, g2->B, n2, g->B + n1 + N * m1, N);
    hdd_dlti_copy_block(p, n1, g1->C, p, g->C, p);
    hdd_dlti_copy_block(p, m1, g1->D, p, g->D, p);
    hdd_dlti_copy_block(p, m2, g2->D, p, g->D + p * m1, p);
    return HDD_OK;
}
