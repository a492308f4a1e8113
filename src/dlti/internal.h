/* internal.h: small dense helpers shared by the dlti files (column-major, explicit leading
 * dimensions). Not part of the public API. */
#ifndef HDDYN_DLTI_INTERNAL_H
#define HDDYN_DLTI_INTERNAL_H

#include <stddef.h>

#include "hddyn/core.h"

/* C (r x c, ldc) = beta C + A (r x k, lda) B (k x c, ldb), through BLAS dgemm. */
void hdd_dlti_gemm(size_t r, size_t c, size_t k, double alpha, const double *A, size_t lda, const double *B, size_t ldb,
                   double beta, double *C, size_t ldc);

/* D (r x c, ldd) = S (r x c, lds): a block copied into a larger matrix. */
void hdd_dlti_copy_block(size_t r, size_t c, const double *S, size_t lds, double *D, size_t ldd);

/* The diagonal blocks of A (N x N, N = n1 + n2, leading dimension N) from A1 (n1 x n1) and
 * A2 (n2 x n2); the off-diagonal blocks are left as they are. */
void hdd_dlti_blockdiag(double *A, const double *A1, size_t n1, const double *A2, size_t n2);

/* The frequency-response evaluator (freqresp.c, modal.c): the system in a basis where A is block
 * diagonal with upper Hessenberg blocks (one block: the Hessenberg form; many: the modal form),
 * G(z) = D + sum_b Ct_b (zI - H_b)^-1 Bt_b. */
struct hdd_dlti_fr {
    size_t n, m, p;
    double ts;
    size_t nblk;              /* number of diagonal blocks */
    size_t *bofs;             /* block b holds states bofs[b] .. bofs[b+1]-1 (nblk + 1 entries) */
    size_t maxb;              /* largest block */
    double *Hs, *Bt, *Ct, *D; /* the block-diagonal H (n x n), Bt (n x m), Ct (p x n), D; a discrete system's
                                 H holds H - I (hdd_dlti_fr_shift) */
    double _Complex *M, *X;   /* per-frequency work of a block's elimination: maxb x maxb, maxb */
    double _Complex *W;       /* the solve's rows (p x n) or columns (n x m) */
    double _Complex *lm;      /* the elimination's multipliers (maxb) */
    unsigned char *sw;        /* its row interchanges (maxb) */
    double *mag;              /* modal: |Y| |Bt| or |Ct| |X| per entry (p x m) */
    double errfac;            /* modal: eps cond(X) (a term's relative rounding); 0: Hessenberg */
    double rtol;              /* modal: an entry whose estimated error exceeds rtol |G| is recomputed */
    struct hdd_dlti_fr *exact; /* modal: the Hessenberg evaluator of the same system */
    size_t nfallback;         /* modal: evaluations recomputed by exact */
    hdd_allocator alloc;      /* the allocator of every array above (the creating call's) */
};

/* A discrete evaluator works with zI - H = (z - 1) I - (H - I): z - 1 = -2 sin^2(w ts / 2) + j sin(w ts)
 * is computed to full relative precision, and the diagonal of H - I exactly where it is near 1
 * (Sterbenz), so the rounding of z itself (eps against |z - 1| = w ts) does not enter near an
 * integrator's pole. Subtracts 1 from the diagonal of f->Hs when f->ts > 0. */
void hdd_dlti_fr_shift(struct hdd_dlti_fr *f);

/* Allocates the block arrays and work of f (n, m, p, nblk, bofs, maxb and alloc set) through f->alloc.
 * 0 or HDD_ENOMEM. */
int hdd_dlti_fr_alloc_work(struct hdd_dlti_fr *f);

#endif
