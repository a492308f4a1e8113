/* covariance.c: the steady-state covariance of a stable discrete system under white noise, by
 * the discrete Lyapunov equation X = A X A^T + B W B^T (Astrom and Wittenmark, Computer-
 * Controlled Systems, 3rd ed., section 10.4, eq. 10.17; Franklin, Powell and Workman, Digital
 * Control of Dynamic Systems, 3rd ed., section 12.7), solved by SLICOT SB03MD: the real Schur
 * form of A and the Bartels-Stewart back substitution (Barraud 1977 for the discrete case),
 * O(n^3), in a diagonally balanced basis. The output covariance is Y = C X C^T + D W D^T. */
#include "hddyn/dlti.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "internal.h"

/* SLICOT (Fortran; the hidden lengths of the four CHARACTER*1 arguments at the end). */
extern void sb03md_(const char *dico, const char *job, const char *fact, const char *trana, const int *n, double *a,
                    const int *lda, double *u, const int *ldu, double *c, const int *ldc, double *scale, double *sep,
                    double *ferr, double *wr, double *wi, int *iwork, double *dwork, const int *ldwork, int *info,
                    size_t l1, size_t l2, size_t l3, size_t l4);

/* s + sum_k P[i + ldp k] B[j + ldb k], k < kn: entry (i, j) of P B^T, summed in order. */
static double add_row_products(double s, const double *P, size_t ldp, size_t i, const double *B, size_t ldb, size_t j,
                               size_t kn)
{
    for (size_t k = 0; k < kn; k++)
        s += P[i + ldp * k] * B[j + ldb * k];
    return s;
}

/* The balanced system (*gb, a copy of g0 when n > 0; NULL otherwise): a diagonal similarity of
 * powers of two (LAPACK dgebal 'S'), sc its scaling (x = S xb), B / S and C S. */
static int balance(const hdd_dlti *g0, hdd_dlti **gb, double *sc, hdd_error *err)
{
    const size_t n = g0->n, m = g0->m, p = g0->p;
    *gb = NULL;
    for (size_t i = 0; i < n; i++)
        sc[i] = 1.0;
    if (n == 0) return HDD_OK;
    int rc = hdd_dlti_copy(g0, gb, err);
    if (rc) return rc;
    hdd_dlti *g = *gb;
    lapack_int ilo, ihi;
    if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', (lapack_int)n, g->A, (lapack_int)n, &ilo, &ihi, sc) != 0) {
        hdd_dlti_free(g);
        *gb = NULL;
        return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "covariance: balancing failed");
    }
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < m; j++)
            g->B[i + n * j] /= sc[i];
        for (size_t j = 0; j < p; j++)
            g->C[j + p * i] *= sc[i];
    }
    return HDD_OK;
}

/* Q = B W B^T (symmetrised); BW is n x m work. */
static void noise_input(const hdd_dlti *g, const double *Wm, double *BW, double *Q)
{
    const size_t n = g->n, m = g->m;
    hdd_dlti_gemm(n, m, m, 1.0, g->B, n, Wm, m, 0.0, BW, n);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            Q[i + n * j] = add_row_products(0.0, BW, n, i, g->B, n, j, m);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++)
            Q[i + n * j] = Q[j + n * i] = 0.5 * (Q[i + n * j] + Q[j + n * i]);
}

/* The work arrays of SB03MD. */
typedef struct lyap_work {
    double *Aw, *U, *wr, *dwork;
    size_t lw;
} lyap_work;

/* X = A X A^T + Q by SB03MD (n > 0), symmetrised; its failures as status codes. */
static int solve_lyapunov(const hdd_dlti *g, const double *Q, lyap_work *w, double *Xs, hdd_error *err)
{
    const size_t n = g->n, nn = n * n;
    /* SB03MD, TRANA = 'T': op(A) = A^T, so op(A)^T X op(A) - X = A X A^T - X = scale C, C = -Q */
    memcpy(w->Aw, g->A, nn * sizeof(double));
    for (size_t i = 0; i < nn; i++)
        Xs[i] = -Q[i];
    int in = (int)n, ilw = (int)w->lw, info = 0, iwork[1];
    double scale = 1, sep = 0, ferr = 0;
    sb03md_("D", "X", "N", "T", &in, w->Aw, &in, w->U, &in, Xs, &in, &scale, &sep, &ferr, w->wr, w->wr + n, iwork,
            w->dwork, &ilw, &info, 1, 1, 1, 1);
    if (info < 0) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "covariance: SB03MD argument %d invalid", -info);
    if (info > 0 && info <= in)
        return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "covariance: Schur form of A failed (SB03MD info %d)", info);
    if (info == in + 1)
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                             "covariance: A has (nearly) reciprocal eigenvalues: the Lyapunov equation is ill-posed");
    if (!(scale > 0)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "covariance: SB03MD scale %g", scale);
    for (size_t i = 0; i < nn; i++)
        Xs[i] /= scale;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < j; i++)
            Xs[i + n * j] = Xs[j + n * i] = 0.5 * (Xs[i + n * j] + Xs[j + n * i]);
    if (!hdd_all_finite(Xs, nn)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "covariance: solution not finite");
    return HDD_OK;
}

/* ||A X A^T - X + Q||_F / ||Q||_F (the absolute norm when Q = 0); T is n x n work. */
static double lyapunov_residual(const hdd_dlti *g, const double *Xs, const double *Q, double *T)
{
    const size_t n = g->n;
    hdd_dlti_gemm(n, n, n, 1.0, g->A, n, Xs, n, 0.0, T, n);
    double rn = 0, qn = 0;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double r = add_row_products(0.0, T, n, i, g->A, n, j, n) - Xs[i + n * j] + Q[i + n * j];
            rn += r * r;
            qn += Q[i + n * j] * Q[i + n * j];
        }
    return qn > 0 ? sqrt(rn / qn) : sqrt(rn);
}

/* Y = C X C^T + D W D^T; CX (p x n) and DW (p x m) are work. */
static void output_covariance(const hdd_dlti *g, const double *Xs, const double *Wm, double *CX, double *DW, double *Y)
{
    const size_t n = g->n, m = g->m, p = g->p;
    hdd_dlti_gemm(p, n, n, 1.0, g->C, p, Xs, n, 0.0, CX, p);
    hdd_dlti_gemm(p, m, m, 1.0, g->D, p, Wm, m, 0.0, DW, p);
    for (size_t j = 0; j < p; j++)
        for (size_t i = 0; i < p; i++)
            Y[i + p * j] = add_row_products(add_row_products(0.0, CX, p, i, g->C, p, j, n), DW, p, i, g->D, p, j, m);
}

int hdd_dlti_covariance(const hdd_dlti *g0, const double *W, double *Y, double *X, double *resid, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    const hdd_dlti *g = g0;
    size_t n = g->n, m = g->m, p = g->p;
    if (!(g->ts > 0)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "covariance: the system must be discrete");
    int stable;
    double rad;
    int rc = hdd_dlti_stable(g, HDD_DLTI_STABLE_TOL, &stable, &rad, err);
    if (rc) return rc;
    if (!stable)
        return hdd_error_set(err, HDD_EUNSTABLE, NULL, 0,
                             "covariance: the system is not stable (largest pole modulus %.12g): no steady state", rad);
    /* solve in a balanced basis: the servo's states mix positions in tracks with velocities ~1e4
     * times larger, and the Schur method lost three digits on the benchmark loop without it.
     * Y does not depend on the basis; X = S Xb S. */
    hdd_dlti *gb = NULL;
    double *sc = hdd_mem_calloc(al, n + 1, sizeof(double));
    if (!sc) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "covariance: out of memory");
    if ((rc = balance(g0, &gb, sc, err))) {
        hdd_mem_free(al, sc);
        return rc;
    }
    if (gb) g = gb;
    size_t nn = n * n;
    lyap_work w;
    w.lw = 2 * nn + 3 * n + 16;
    double *Wm = hdd_mem_calloc(al, m * m, sizeof(double)), *BW = hdd_mem_calloc(al, n * m + 1, sizeof(double));
    double *Q = hdd_mem_calloc(al, nn + 1, sizeof(double)), *Xs = hdd_mem_calloc(al, nn + 1, sizeof(double));
    w.Aw = hdd_mem_calloc(al, nn + 1, sizeof(double));
    w.U = hdd_mem_calloc(al, nn + 1, sizeof(double));
    w.wr = hdd_mem_calloc(al, 2 * n + 2, sizeof(double));
    double *T = hdd_mem_calloc(al, nn + 1, sizeof(double));
    double *DW = hdd_mem_calloc(al, p * m, sizeof(double)), *CX = hdd_mem_calloc(al, p * n + 1, sizeof(double));
    w.dwork = hdd_mem_calloc(al, w.lw, sizeof(double));
    if (!Wm || !BW || !Q || !Xs || !w.Aw || !w.U || !w.wr || !T || !DW || !CX || !w.dwork) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "covariance: out of memory");
        goto done;
    }
    if (W)
        memcpy(Wm, W, m * m * sizeof(double));
    else
        for (size_t i = 0; i < m; i++)
            Wm[i + m * i] = 1.0;
    noise_input(g, Wm, BW, Q);
    if (n > 0) {
        if ((rc = solve_lyapunov(g, Q, &w, Xs, err))) goto done;
        if (resid) *resid = lyapunov_residual(g, Xs, Q, T);
    } else if (resid) {
        *resid = 0;
    }
    if (X)
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                X[i + n * j] = sc[i] * Xs[i + n * j] * sc[j];
    output_covariance(g, Xs, Wm, CX, DW, Y);
    rc = HDD_OK;
done:
    hdd_dlti_free(gb);
    HDD_MEM_FREE_ALL(al, sc, Wm, BW, Q, Xs, w.Aw, w.U, w.wr, T, DW, CX, w.dwork);
    return rc;
}
