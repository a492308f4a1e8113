/* freqresp.c: frequency response of a state space over many frequencies, through the
 * Hessenberg form (A. J. Laub, "Efficient multivariable frequency response computations",
 * IEEE Trans. Automatic Control 26(2):407-408, 1981).
 *
 * After a diagonal balancing (LAPACK dgebal), A = Q H Q^T with H upper Hessenberg (LAPACK dgehrd, Householder
 * reflectors), so G(z) = C (zI - A)^-1 B + D = (C Q) (zI - H)^-1 (Q^T B) + D. At each frequency zI - H is still upper
 * Hessenberg: Gaussian elimination with partial pivoting between adjacent rows factors it in O(n^2) instead of the
 * O(n^3) of a dense solve. The factors are then applied from the side with fewer vectors: to the m columns of
 * Q^T B (a right solve, m back substitutions) or to the p rows of C Q (a left solve,
 * C Q (zI - H)^-1 = C Q U^-1 E_{n-2} P_{n-2} ... E_0 P_0 with the row interchanges P_r and eliminations E_r of
 * the factorisation), so a one-output system with many inputs costs one O(n^2) solve, not m of them.
 * z = exp(j w ts) for a discrete system, j w for a continuous one.
 *
 * The same evaluator serves the modal form of modal.c: there H is block diagonal with small upper Hessenberg
 * (real Schur) blocks and each block is solved alone. */
#include "hddyn/dlti.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "internal.h"

void hdd_dlti_fr_free(hdd_dlti_fr *f)
{
    if (!f) return;
    hdd_allocator al = f->alloc;
    HDD_MEM_FREE_ALL(&al, f->bofs, f->Hs, f->Bt, f->Ct, f->D, f->M, f->X, f->W, f->lm, f->sw, f->mag);
    hdd_dlti_fr_free(f->exact);
    hdd_mem_free(&al, f);
}

int hdd_dlti_fr_alloc_work(hdd_dlti_fr *f)
{
    size_t b = f->maxb, v = f->m > f->p ? f->m : f->p;
    f->M = hdd_mem_calloc(&f->alloc, b * b + 1, sizeof(double complex));
    f->X = hdd_mem_calloc(&f->alloc, b + 1, sizeof(double complex));
    f->W = hdd_mem_calloc(&f->alloc, f->n * v + 1, sizeof(double complex));
    f->lm = hdd_mem_calloc(&f->alloc, b + 1, sizeof(double complex));
    f->sw = hdd_mem_calloc(&f->alloc, b + 1, 1);
    f->mag = hdd_mem_calloc(&f->alloc, f->p * f->m + 1, sizeof(double));
    return f->M && f->X && f->W && f->lm && f->sw && f->mag ? HDD_OK : HDD_ENOMEM;
}

void hdd_dlti_fr_shift(hdd_dlti_fr *f)
{
    if (f->ts > 0)
        for (size_t i = 0; i < f->n; i++)
            f->Hs[i + f->n * i] -= 1.0;
}

int hdd_dlti_fr_create(const hdd_dlti *g, hdd_dlti_fr **out, hdd_error *err)
{
    *out = NULL;
    size_t n = g->n, m = g->m, p = g->p;
    if (!hdd_all_finite(g->A, n * n) || !hdd_all_finite(g->B, n * m) || !hdd_all_finite(g->C, p * n) ||
        !hdd_all_finite(g->D, p * m))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "freqresp: system matrix not finite");
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_dlti_fr *f = hdd_mem_calloc(al, 1, sizeof *f);
    if (!f) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
    f->alloc = *al;
    f->n = n;
    f->m = m;
    f->p = p;
    f->ts = g->ts;
    f->nblk = n > 0 ? 1 : 0;
    f->maxb = n;
    f->bofs = hdd_mem_calloc(al, 2, sizeof(size_t));
    f->Hs = hdd_mem_calloc(al, n * n + 1, sizeof(double));
    f->Bt = hdd_mem_calloc(al, n * m + 1, sizeof(double));
    f->Ct = hdd_mem_calloc(al, p * n + 1, sizeof(double));
    f->D = hdd_mem_calloc(al, p * m, sizeof(double));
    double *tau = hdd_mem_calloc(al, n + 1, sizeof(double));
    if (!f->bofs || !f->Hs || !f->Bt || !f->Ct || !f->D || !tau || hdd_dlti_fr_alloc_work(f)) {
        hdd_mem_free(al, tau);
        hdd_dlti_fr_free(f);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
    }
    f->bofs[1] = n;
    memcpy(f->Hs, g->A, n * n * sizeof(double));
    memcpy(f->Bt, g->B, n * m * sizeof(double));
    memcpy(f->Ct, g->C, p * n * sizeof(double));
    memcpy(f->D, g->D, p * m * sizeof(double));
    if (n > 0) {
        lapack_int ln = (lapack_int)n, lm = (lapack_int)m, lp = (lapack_int)p, ilo, ihi;
        /* diagonal balancing first (dgebal 'S', powers of 2, exact): A <- S^-1 A S, B <- S^-1 B,
         * C <- C S leave G unchanged and keep the reduction accurate when the states have very
         * different scales (positions and velocities of kilohertz modes) */
        lapack_int info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', ln, f->Hs, ln, &ilo, &ihi, tau);
        if (info == 0) {
            for (size_t i = 0; i < n; i++) {
                for (size_t j = 0; j < m; j++)
                    f->Bt[i + n * j] /= tau[i];
                for (size_t j = 0; j < p; j++)
                    f->Ct[j + p * i] *= tau[i];
            }
        }
        /* one workspace for dgehrd and the two dormhr from the context (LAPACKE's high-level calls
         * would take three from malloc); each runs with the size of its own query, as there */
        double wq[3] = {0, 0, 0}, *work = NULL;
        if (info == 0) info = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, ln, 1, ln, f->Hs, ln, tau, wq, -1);
        if (info == 0)
            info =
                LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'T', ln, lm, 1, ln, f->Hs, ln, tau, f->Bt, ln, wq + 1, -1);
        if (info == 0)
            info =
                LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'R', 'N', lp, ln, 1, ln, f->Hs, ln, tau, f->Ct, lp, wq + 2, -1);
        if (info == 0) {
            double lw = fmax(wq[0], fmax(wq[1], wq[2]));
            if (!(work = hdd_mem_malloc(al, (size_t)lw * sizeof(double)))) {
                hdd_mem_free(al, tau);
                hdd_dlti_fr_free(f);
                return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "freqresp: out of memory");
            }
            info = LAPACKE_dgehrd_work(LAPACK_COL_MAJOR, ln, 1, ln, f->Hs, ln, tau, work, (lapack_int)wq[0]);
        }
        if (info == 0)
            info = LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'L', 'T', ln, lm, 1, ln, f->Hs, ln, tau, f->Bt, ln, work,
                                       (lapack_int)wq[1]);
        if (info == 0)
            info = LAPACKE_dormhr_work(LAPACK_COL_MAJOR, 'R', 'N', lp, ln, 1, ln, f->Hs, ln, tau, f->Ct, lp, work,
                                       (lapack_int)wq[2]);
        hdd_mem_free(al, work);
        if (info != 0) {
            hdd_mem_free(al, tau);
            hdd_dlti_fr_free(f);
            return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "freqresp: Hessenberg reduction failed (info %d)",
                                 (int)info);
        }
        for (size_t j = 0; j < n; j++)
            for (size_t i = j + 2; i < n; i++)
                f->Hs[i + n * j] = 0.0; /* reflectors below the subdiagonal */
    }
    hdd_mem_free(al, tau);
    hdd_dlti_fr_shift(f);
    *out = f;
    return HDD_OK;
}

static inline double cabs1(double complex a)
{
    return fabs(creal(a)) + fabs(cimag(a));
}

/* a / b by Smith's algorithm (R. L. Smith, "Algorithm 116: complex division", CACM 5(8):435,
 * 1962): no overflow for moderate quotients, inline instead of libgcc's __divdc3 with its
 * C99 Annex G special cases (b is a nonzero pivot here) */
static inline double complex cdiv(double complex a, double complex b)
{
    double ar = creal(a), ai = cimag(a), br = creal(b), bi = cimag(b);
    if (fabs(br) >= fabs(bi)) {
        double r = bi / br, d = br + bi * r;
        return (ar + ai * r) / d + I * ((ai - ar * r) / d);
    }
    double r = br / bi, d = br * r + bi;
    return (ar * r + ai) / d + I * ((ai * r - ar) / d);
}

/* Block b's part of the solve, into the work W: left (p <= m), the rows Y_b = Ct_b (zI - H_b)^-1
 * (Y p x n, leading dimension p); right, the columns X_b = (zI - H_b)^-1 Bt_b (X n x m, leading
 * dimension n). 1x1 and 2x2 blocks (the modal form's) in closed form (Cramer's rule, forward stable
 * for order 2: N. J. Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., 2002,
 * section 1.10.1), larger ones by the elimination. 0 or HDD_ESINGULAR (z on an eigenvalue). */
static int block_solve(hdd_dlti_fr *f, size_t b, double complex z, /* z - 1 (discrete), j w (continuous) */
                       double complex *W)
{
    const size_t n = f->n, m = f->m, p = f->p, o = f->bofs[b], nb = f->bofs[b + 1] - o;
    const int left = p <= m;
    const double *Hs = f->Hs;
    if (nb == 1) {
        double complex d = z - Hs[o + n * o];
        if (d == 0) return HDD_ESINGULAR;
        double complex r = cdiv(1.0, d);
        if (left)
            for (size_t i = 0; i < p; i++) W[i + p * o] = f->Ct[i + p * o] * r;
        else
            for (size_t k = 0; k < m; k++) W[o + n * k] = f->Bt[o + n * k] * r;
        return HDD_OK;
    }
    if (nb == 2) {
        double complex a = z - Hs[o + n * o], bb = -Hs[o + n * (o + 1)], c = -Hs[(o + 1) + n * o],
                       d = z - Hs[(o + 1) + n * (o + 1)];
        double complex det = a * d - bb * c;
        if (det == 0) return HDD_ESINGULAR;
        double complex r = cdiv(1.0, det);
        if (left)
            for (size_t i = 0; i < p; i++) { /* t M = c: t = c adj(M) / det */
                double c0 = f->Ct[i + p * o], c1 = f->Ct[i + p * (o + 1)];
                W[i + p * o] = (c0 * d - c1 * c) * r;
                W[i + p * (o + 1)] = (c1 * a - c0 * bb) * r;
            }
        else
            for (size_t k = 0; k < m; k++) {
                double b0 = f->Bt[o + n * k], b1 = f->Bt[(o + 1) + n * k];
                W[o + n * k] = (d * b0 - bb * b1) * r;
                W[(o + 1) + n * k] = (a * b1 - c * b0) * r;
            }
        return HDD_OK;
    }
    double complex *M = f->M, *lm = f->lm;
    unsigned char *sw = f->sw;
    /* M = zI - H_b (the upper Hessenberg part), then M = (E P ...) U in place: U above, the
     * multipliers in lm, the interchanges in sw */
    for (size_t j = 0; j < nb; j++) {
        size_t top = j + 2 < nb ? j + 2 : nb;
        for (size_t i = 0; i < top; i++)
            M[i + nb * j] = -Hs[(o + i) + n * (o + j)];
        M[j + nb * j] += z;
    }
    for (size_t r = 0; r + 1 < nb; r++) {
        sw[r] = cabs1(M[r + 1 + nb * r]) > cabs1(M[r + nb * r]);
        if (sw[r])
            for (size_t j = r; j < nb; j++) {
                double complex t = M[r + nb * j];
                M[r + nb * j] = M[r + 1 + nb * j];
                M[r + 1 + nb * j] = t;
            }
        double complex piv = M[r + nb * r];
        if (piv == 0) return HDD_ESINGULAR;
        double complex l = cdiv(M[r + 1 + nb * r], piv);
        lm[r] = l;
        if (l != 0)
            for (size_t j = r + 1; j < nb; j++)
                M[r + 1 + nb * j] -= l * M[r + nb * j];
    }
    if (M[(nb - 1) + nb * (nb - 1)] == 0) return HDD_ESINGULAR;
    double complex *t = f->X; /* one row or column of the block, contiguous */
    if (left) {
        /* t = c U^-1, then t E_r, t P_r for r = nb-2 .. 0; each output row alone */
        for (size_t i = 0; i < p; i++) {
            for (size_t j = 0; j < nb; j++) {
                double complex sum = f->Ct[i + p * (o + j)];
                const double complex *Uc = M + nb * j;
                for (size_t k = 0; k < j; k++)
                    sum -= t[k] * Uc[k];
                t[j] = cdiv(sum, Uc[j]);
            }
            for (size_t r = nb - 1; r-- > 0;) {
                t[r] -= lm[r] * t[r + 1];
                if (sw[r]) {
                    double complex tt = t[r];
                    t[r] = t[r + 1];
                    t[r + 1] = tt;
                }
            }
            for (size_t j = 0; j < nb; j++) W[i + p * (o + j)] = t[j];
        }
    } else {
        /* right: x = U^-1 E P ... b for each input column */
        for (size_t k = 0; k < m; k++) {
            for (size_t j = 0; j < nb; j++)
                t[j] = f->Bt[(o + j) + n * k];
            for (size_t r = 0; r + 1 < nb; r++) {
                if (sw[r]) {
                    double complex tt = t[r];
                    t[r] = t[r + 1];
                    t[r + 1] = tt;
                }
                t[r + 1] -= lm[r] * t[r];
            }
            for (size_t r = nb; r-- > 0;) {
                double complex sum = t[r];
                for (size_t c = r + 1; c < nb; c++)
                    sum -= M[r + nb * c] * t[c];
                t[r] = cdiv(sum, M[r + nb * r]);
            }
            for (size_t j = 0; j < nb; j++) W[(o + j) + n * k] = t[j];
        }
    }
    return HDD_OK;
}

int hdd_dlti_fr_eval(hdd_dlti_fr *f, double w, double complex *Hk)
{
    const size_t n = f->n, m = f->m, p = f->p, pm = p * m;
    double complex z; /* z - 1 for a discrete system (hdd_dlti_fr_shift), j w for a continuous one */
    if (f->ts > 0) {
        double h = sin(0.5 * w * f->ts);
        z = -2 * h * h + I * sin(w * f->ts);
    } else {
        z = I * w;
    }
    double complex *W = f->W;
    int rc = HDD_OK;
    for (size_t b = 0; b < f->nblk && rc == HDD_OK; b++)
        rc = block_solve(f, b, z, W);
    int redo = rc != HDD_OK;
    /* G = D + Y Bt (left) or D + Ct X (right); in the modal form with mag = |Y| |Bt| or |Ct| |X|,
     * the magnitude the rounding of the non-orthogonal basis scales with */
    double *mag = f->exact ? f->mag : NULL;
    const int left = p <= m;
    for (size_t k = 0; k < m && !redo; k++)
        for (size_t i = 0; i < p; i++) {
            double sr = 0, si = 0, sm = 0;
            if (left) {
                const double *bc = f->Bt + n * k;
                for (size_t j = 0; j < n; j++) {
                    double complex y = W[i + p * j];
                    sr += creal(y) * bc[j];
                    si += cimag(y) * bc[j];
                    if (mag) sm += cabs1(y) * fabs(bc[j]);
                }
            } else {
                const double complex *xc = W + n * k;
                for (size_t j = 0; j < n; j++) {
                    double c = f->Ct[i + p * j];
                    sr += c * creal(xc[j]);
                    si += c * cimag(xc[j]);
                    if (mag) sm += fabs(c) * cabs1(xc[j]);
                }
            }
            Hk[i + p * k] = (f->D[i + p * k] + sr) + I * si;
            if (mag) mag[i + p * k] = sm;
        }
    for (size_t e = 0; e < pm && !redo; e++) {
        if (!isfinite(creal(Hk[e])) || !isfinite(cimag(Hk[e]))) redo = 1;
        /* modal: the terms carry a relative rounding of about eps cond(X) each */
        else if (mag && f->errfac * mag[e] > f->rtol * cabs1(Hk[e])) redo = 1;
    }
    if (!redo) return HDD_OK;
    if (!f->exact) return HDD_ESINGULAR;
    f->nfallback++;
    return hdd_dlti_fr_eval(f->exact, w, Hk);
}

int hdd_dlti_freqresp(const hdd_dlti *g, const double *w, size_t nw, double complex *H, hdd_error *err)
{
    if (!hdd_all_finite(w, nw)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "freqresp: frequency not finite");
    hdd_dlti_fr *f;
    int rc = hdd_dlti_fr_create(g, &f, err);
    if (rc) return rc;
    for (size_t k = 0; k < nw; k++) {
        if (hdd_dlti_fr_eval(f, w[k], H + g->p * g->m * k) != HDD_OK) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "freqresp: the frequency %g rad/s lies on a pole of the system", w[k]);
            break;
        }
    }
    hdd_dlti_fr_free(f);
    return rc;
}
