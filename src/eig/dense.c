/* dense.c: lowest eigenpairs of a dense symmetric pencil with LAPACK dsygvx (eig.h).
 *
 * Solves the inverted pencil M z = mu (K - sigma M) z: B = K - sigma M is positive definite
 * by the caller's choice of sigma, while M may be singular. The largest mu give the lowest
 * lambda = sigma + 1/mu; z^T B z = 1 means z^T M z = mu, so x = z / sqrt(mu) is
 * M-normalised. dsygvx computes only the wanted eigenvectors (RANGE = 'I'). */
#include "hddyn/eig.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

int hdd_eig_dense(size_t n, const double *K, const double *M, size_t ld, double sigma, size_t nev, double *lambda,
                  double *X, size_t ldx, hdd_error *err)
{
    if (n == 0 || nev == 0 || nev > n || ld < n || ldx < n || n > 46000)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dense eigensolver: bad sizes (n %zu, nev %zu)", n, nev);
    int rc = HDD_OK;
    lapack_int N = (lapack_int)n, il = (lapack_int)(n - nev + 1), iu = (lapack_int)n, mfound = 0, info = 0, lwork = -1;
    const hdd_allocator *a = hdd_error_allocator(err);
    double *A = hdd_mem_malloc(a, n * n * sizeof *A), *B = hdd_mem_malloc(a, n * n * sizeof *B);
    double *W = hdd_mem_malloc(a, n * sizeof *W), *Z = hdd_mem_malloc(a, n * nev * sizeof *Z), *work = NULL;
    lapack_int *iwork = hdd_mem_malloc(a, 5 * n * sizeof *iwork), *ifail = hdd_mem_malloc(a, n * sizeof *ifail);
    if (!A || !B || !W || !Z || !iwork || !ifail) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dense eigensolver: out of memory (n = %zu)", n);
        goto done;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i <= j; i++) {
            A[j * n + i] = M[j * ld + i];
            B[j * n + i] = K[j * ld + i] - sigma * M[j * ld + i];
        }
    /* the _work interface: the workspace is ours (the context's allocator), LAPACKE allocates nothing */
    double vl = 0, vu = 0, abstol = 2 * LAPACKE_dlamch('S'), wq = 0;
    info = LAPACKE_dsygvx_work(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', N, A, N, B, N, vl, vu, il, iu, abstol, &mfound, W,
                               Z, N, &wq, lwork, iwork, ifail);
    lwork = (lapack_int)wq;
    if (lwork < 8 * N) lwork = 8 * N;
    work = hdd_mem_malloc(a, (size_t)lwork * sizeof *work);
    if (!work) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dense eigensolver: out of memory");
        goto done;
    }
    info = LAPACKE_dsygvx_work(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', N, A, N, B, N, vl, vu, il, iu, abstol, &mfound, W,
                               Z, N, work, lwork, iwork, ifail);
    if (info > N) {
        rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                           "dense eigensolver: K - sigma M is not positive definite (sigma = %g, minor %d)", sigma,
                           info - N);
        goto done;
    }
    if (info != 0 || mfound != (int)nev) {
        rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "dense eigensolver: dsygvx info %d, %d of %zu eigenvalues", info,
                           mfound, nev);
        goto done;
    }
    double mumax = fabs(W[nev - 1]);
    for (size_t k = 0; k < nev; k++) {
        size_t src = nev - 1 - k; /* largest mu first */
        double mu = W[src];
        if (!(mu > 1e-14 * mumax)) {
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0,
                               "dense eigensolver: only %zu finite eigenvalues (the mass matrix has lower rank)", k);
            goto done;
        }
        lambda[k] = sigma + 1.0 / mu;
        double sc = 1.0 / sqrt(mu);
        for (size_t i = 0; i < n; i++)
            X[k * ldx + i] = Z[src * n + i] * sc;
    }
done:
    HDD_MEM_FREE_ALL(a, A, B, W, Z, work, iwork, ifail);
    return rc;
}
