/* internal.h: small dense helpers shared by the dlti files (column-major, explicit leading
 * dimensions). Not part of the public API. */
#ifndef HDDYN_DLTI_INTERNAL_H
#define HDDYN_DLTI_INTERNAL_H

#include <stddef.h>

/* C (r x c, ldc) = beta C + A (r x k, lda) B (k x c, ldb), through BLAS dgemm. */
void hdd_dlti_gemm(size_t r, size_t c, size_t k, double alpha, const double *A, size_t lda, const double *B, size_t ldb,
                   double beta, double *C, size_t ldc);

/* D (r x c, ldd) = S (r x c, lds): a block copied into a larger matrix. */
void hdd_dlti_copy_block(size_t r, size_t c, const double *S, size_t lds, double *D, size_t ldd);

/* The diagonal blocks of A (N x N, N = n1 + n2, leading dimension N) from A1 (n1 x n1) and
 * A2 (n2 x n2); the off-diagonal blocks are left as they are. */
void hdd_dlti_blockdiag(double *A, const double *A1, size_t n1, const double *A2, size_t n2);

#endif
