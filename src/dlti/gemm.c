/* gemm.c: the dlti module's block helpers: copies of blocks into a larger matrix, and the
 * matrix product through BLAS dgemm with the empty cases (a zero dimension, which dgemm's
 * argument checks reject for leading dimensions) handled here. */
#include <cblas.h>

#include "internal.h"

void hdd_dlti_copy_block(size_t r, size_t c, const double *S, size_t lds, double *D, size_t ldd)
{
    for (size_t j = 0; j < c; j++)
        for (size_t i = 0; i < r; i++)
            D[i + ldd * j] = S[i + lds * j];
}

void hdd_dlti_blockdiag(double *A, const double *A1, size_t n1, const double *A2, size_t n2)
{
    const size_t N = n1 + n2;
    hdd_dlti_copy_block(n1, n1, A1, n1, A, N);
    hdd_dlti_copy_block(n2, n2, A2, n2, A + n1 + N * n1, N);
}

void hdd_dlti_gemm(size_t r, size_t c, size_t k, double alpha, const double *A, size_t lda, const double *B, size_t ldb,
                   double beta, double *C, size_t ldc)
{
    if (r == 0 || c == 0) return;
    if (k == 0) {
        for (size_t j = 0; j < c; j++)
            for (size_t i = 0; i < r; i++)
                C[i + ldc * j] = beta == 0.0 ? 0.0 : beta * C[i + ldc * j];
        return;
    }
    int ir = (int)r, ic = (int)c, ik = (int)k, la = (int)(lda ? lda : 1), lb = (int)(ldb ? ldb : 1),
        lc = (int)(ldc ? ldc : 1);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ir, ic, ik, alpha, A, la, B, lb, beta, C, lc);
}
