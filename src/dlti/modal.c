/* modal.c: the frequency-response evaluator on the block-diagonal (modal) form of A, for many
 * evaluations of one system (margins' grids, spectral integrals).
 *
 * After the diagonal balancing (LAPACK dgebal) and the real Schur form A = Q T Q^T (LAPACK dgees),
 * SLICOT MB03RD block-diagonalises T by non-orthogonal similarities, T = Y Tb Y^-1 (C. Bavely and
 * G. W. Stewart, "An algorithm for computing reducing subspaces by block diagonalization", SIAM J.
 * Numer. Anal. 16:359-367, 1979): each step solves a Sylvester equation for the coupling of a
 * leading block with the rest and accepts it only when its elements stay below pmax; otherwise
 * the block takes in the nearest eigenvalue and tries again, so that clustered or defective
 * eigenvalues (a double integrator's pair at z = 1, a delay chain at z = 0) stay in one block and
 * well separated ones are split into 1x1 and 2x2 blocks. With X = Q Y,
 *     G(z) = D + sum_b (C X)_b (zI - Tb_b)^-1 (X^-1 B)_b,
 * each block an upper Hessenberg (quasi-triangular) solve of its own order (freqresp.c), so a
 * frequency costs O(n (m + p)) instead of the Hessenberg form's O(n^2).
 *
 * The terms are computed in a non-orthogonal basis: each carries a relative rounding of about
 * eps cond(X). Where they cancel (|G| much smaller than the sum of the terms' magnitudes) the
 * response loses that factor, so every evaluation estimates its error entry by entry,
 * eps cond(X) sum_j |y_j| |(X^-1 B)_jk| with y = (C X)_i (zI - Tb)^-1 (or the transposed form for
 * fewer inputs than outputs), and an entry above rtol |G| makes that frequency be recomputed by the
 * Hessenberg form (kept beside). The response is therefore as accurate as rtol at every frequency. */
#include "hddyn/dlti.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "internal.h"

/* SLICOT MB03RD (Fortran; the hidden lengths of the two CHARACTER*1 arguments at the end). */
extern void mb03rd_(const char *jobx, const char *sort, const int *n, const double *pmax, double *a, const int *lda,
                    double *x, const int *ldx, int *nblcks, int *blsize, double *wr, double *wi, const double *tol,
                    double *dwork, int *info, size_t l1, size_t l2);

static lapack_logical no_select(const double *re, const double *im)
{
    (void)re;
    (void)im;
    return 0;
}

int hdd_dlti_fr_create_modal(const hdd_dlti *g, double pmax, double rtol, hdd_dlti_fr **out, hdd_error *err)
{
    *out = NULL;
    if (pmax == 0) pmax = HDD_DLTI_MODAL_PMAX;
    if (rtol == 0) rtol = HDD_DLTI_MODAL_RTOL;
    if (!(pmax >= 1) || !isfinite(pmax) || !(rtol > 0 && rtol < 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "freqresp: modal form with pmax %g, rtol %g", pmax, rtol);
    hdd_dlti_fr *ex;
    int rc = hdd_dlti_fr_create(g, &ex, err); /* checks the matrices are finite */
    if (rc) return rc;
    size_t n = g->n, m = g->m, p = g->p;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_dlti_fr *f = hdd_mem_calloc(al, 1, sizeof *f);
    if (f) f->alloc = *al;
    double *sc = hdd_mem_calloc(al, n + 1, sizeof(double)), *Z = hdd_mem_calloc(al, n * n + 1, sizeof(double));
    double *wr = hdd_mem_calloc(al, 2 * n + 2, sizeof(double)), *dw = hdd_mem_calloc(al, n + 1, sizeof(double));
    int *bs = hdd_mem_calloc(al, n + 1, sizeof(int));
    lapack_int *ipiv = hdd_mem_calloc(al, n + 1, sizeof(lapack_int)), *iwork = NULL;
    double *work = NULL;
    if (!f || !sc || !Z || !wr || !dw || !bs || !ipiv) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
        goto done;
    }
    f->exact = ex;
    ex = NULL;
    f->n = n;
    f->m = m;
    f->p = p;
    f->ts = g->ts;
    f->rtol = rtol;
    f->Hs = hdd_mem_calloc(al, n * n + 1, sizeof(double));
    f->Bt = hdd_mem_calloc(al, n * m + 1, sizeof(double));
    f->Ct = hdd_mem_calloc(al, p * n + 1, sizeof(double));
    f->D = hdd_mem_calloc(al, p * m, sizeof(double));
    f->bofs = hdd_mem_calloc(al, n + 2, sizeof(size_t));
    if (!f->Hs || !f->Bt || !f->Ct || !f->D || !f->bofs) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
        goto done;
    }
    memcpy(f->Hs, g->A, n * n * sizeof(double));
    memcpy(f->D, g->D, p * m * sizeof(double));
    if (n > 0) {
        lapack_int ln = (lapack_int)n, ilo, ihi, sdim;
        lapack_int info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', ln, f->Hs, ln, &ilo, &ihi, sc);
        /* the workspaces of dgees (the size of its query, as LAPACKE_dgees takes) and dgecon (4n
         * and n, as LAPACKE_dgecon's) from the context instead of malloc */
        double wq = 0;
        if (info == 0)
            info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', no_select, ln, f->Hs, ln, &sdim, wr, wr + n, Z, ln,
                                      &wq, -1, NULL);
        if (info == 0) {
            work = hdd_mem_malloc(al, ((size_t)wq > 4 * n ? (size_t)wq : 4 * n) * sizeof(double));
            iwork = hdd_mem_malloc(al, n * sizeof(lapack_int));
            if (!work || !iwork) {
                rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
                goto done;
            }
            info = LAPACKE_dgees_work(LAPACK_COL_MAJOR, 'V', 'N', no_select, ln, f->Hs, ln, &sdim, wr, wr + n, Z, ln,
                                      work, (lapack_int)wq, NULL);
        }
        if (info != 0) {
            rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "freqresp: Schur form failed (info %d)", (int)info);
            goto done;
        }
        int in = (int)n, nbl = 0, inf = 0;
        double tol = 0;
        mb03rd_("U", "N", &in, &pmax, f->Hs, &in, Z, &in, &nbl, bs, wr, wr + n, &tol, dw, &inf, 1, 1);
        if (inf != 0 || nbl < 1) {
            rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "freqresp: block diagonalisation failed (info %d)", inf);
            goto done;
        }
        f->nblk = (size_t)nbl;
        for (size_t b = 0; b < f->nblk; b++) {
            f->bofs[b + 1] = f->bofs[b] + (size_t)bs[b];
            if ((size_t)bs[b] > f->maxb) f->maxb = (size_t)bs[b];
        }
        /* Ct = (C S) X, Bt = X^-1 (S^-1 B), cond(X) from its LU (dgecon, 1-norm) */
        for (size_t i = 0; i < n; i++) {
            for (size_t j = 0; j < p; j++)
                f->Ct[j + p * i] = 0;
            for (size_t j = 0; j < m; j++)
                f->Bt[i + n * j] = g->B[i + n * j] / sc[i];
        }
        for (size_t k = 0; k < n; k++)
            for (size_t i = 0; i < n; i++) {
                double zik = Z[i + n * k] * sc[i];
                for (size_t j = 0; j < p; j++)
                    f->Ct[j + p * k] += g->C[j + p * i] * zik;
            }
        double anorm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', ln, ln, Z, ln), rcond = 0;
        info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, ln, ln, Z, ln, ipiv);
        if (info == 0) info = LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', ln, Z, ln, anorm, &rcond, work, iwork);
        if (info == 0 && m > 0)
            info = LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', ln, (lapack_int)m, Z, ln, ipiv, f->Bt, ln);
        if (info != 0 || !(rcond > 0)) {
            rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "freqresp: modal basis singular (info %d)", (int)info);
            goto done;
        }
        f->errfac = DBL_EPSILON / rcond;
        for (size_t b = 0; b < f->nblk; b++) /* only the blocks are read; clear the rest */
            for (size_t j = f->bofs[b]; j < f->bofs[b + 1]; j++)
                for (size_t i = 0; i < n; i++)
                    if (i < f->bofs[b] || i >= f->bofs[b + 1]) f->Hs[i + n * j] = 0;
    }
    hdd_dlti_fr_shift(f);
    if (hdd_dlti_fr_alloc_work(f)) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
        goto done;
    }
    *out = f;
    f = NULL;
done:
    hdd_dlti_fr_free(ex);
    hdd_dlti_fr_free(f);
    HDD_MEM_FREE_ALL(al, sc, Z, wr, dw, bs, ipiv, work, iwork);
    return rc;
}

size_t hdd_dlti_fr_blocks(const hdd_dlti_fr *f, size_t *largest, size_t *fallbacks, double *cond)
{
    if (largest) *largest = f->maxb;
    if (fallbacks) *fallbacks = f->nfallback;
    if (cond) *cond = f->exact ? f->errfac / DBL_EPSILON : 1.0;
    return f->nblk;
}
