/* eig.h: generalised symmetric eigenproblems K x = lambda M x, lowest eigenvalues above a
 * shift sigma, with K - sigma M positive definite and M positive semi-definite.
 *
 * Dense: LAPACK dsygvx on the inverted pencil M z = mu (K - sigma M) z, mu = 1/(lambda -
 * sigma), so that a singular M (massless DOFs) is allowed and a singular K (free
 * structures) is handled by the shift. Sparse: ARPACK dsaupd/dseupd in shift-invert mode
 * (mode 3, B = M) on a CHOLMOD factorisation of K - sigma M (supernodal LL^T; simplicial
 * LDL^T when K - sigma M is not positive definite, i.e. a shift inside the spectrum).
 * Eigenvectors come back M-orthonormal (X^T M X = I).
 *
 * Memory: the solvers' workspaces come from err's allocator (hdd_error_allocator), except
 * CHOLMOD's (the shifted matrix, its factor and solve workspace), which has only a
 * process-wide allocator table: SuiteSparse_config is pointed once at the library's default
 * allocator (unless the host set functions of its own there), so that memory never comes
 * from the context's allocator.
 *
 * Threads: sparse solves may run in several threads at once, but their ARPACK iterations take
 * turns under one process-wide lock (ARPACK keeps the state of a run in static variables; two
 * runs at once corrupt memory), while their factorisations run concurrently. A host program
 * must not call ARPACK itself while a sparse solve of this library runs.
 *
 * Beside them, the eigenvalues of a small real general matrix (hdd_eig_values, LAPACK dgeev):
 * the one wrapper the regime, Floquet and plant analyses share. */
#ifndef HDDYN_EIG_H
#define HDDYN_EIG_H

#include <signal.h>
#include <stddef.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Lowest nev eigenpairs of dense symmetric K, M (n x n column-major, leading dimension
 * ld, only the upper triangles are read). lambda[nev] ascending; X (n x nev, leading
 * dimension ldx) M-orthonormal. Codes: HDD_EINVAL (sizes), HDD_ESINGULAR (K - sigma M not
 * positive definite), HDD_ELAPACK, HDD_ENOMEM; HDD_ENUMERIC when fewer than nev finite
 * eigenvalues exist (nev exceeds the rank of M). */
int hdd_eig_dense(size_t n, const double *K, const double *M, size_t ld, double sigma, size_t nev, double *lambda,
                  double *X, size_t ldx, hdd_error *err);

typedef struct hdd_eig_sparse_opts {
    double tol;                          /* ARPACK relative accuracy of Ritz values (default 1e-10) */
    int maxiter;                         /* Arnoldi restarts (default 1000) */
    size_t ncv;                          /* Lanczos basis size; 0: max(2 nev + 1, nev + 20), at most n */
    int allow_ldlt;                      /* 1 (default): fall back to LDL^T when K - sigma M is not positive
                                            definite; 0: return HDD_ESINGULAR instead */
    const volatile hdd_cancel_flag *cancel; /* polled every iteration (HDD_EINTR) */
    int omp_dynamic;                     /* 1 (default): OpenMP's dynamic adjustment is on for the call, so that
                                            CHOLMOD's fixed 4-thread teams fit the free CPUs; set on the calling
                                            thread only (an OpenMP setting is per thread) and restored on return,
                                            and never with OpenBLAS's OpenMP build (hdd_blas_openmp). 0: the
                                            caller's OpenMP settings are left as they are. */
} hdd_eig_sparse_opts;

void hdd_eig_sparse_opts_default(hdd_eig_sparse_opts *o);

typedef struct hdd_eig_sparse_info {
    int iterations;    /* Arnoldi restarts */
    int nop;           /* operator applications (solves) */
    size_t factor_nnz; /* entries of the factor */
    int ldlt;          /* 1 when the LDL^T fallback was used */
} hdd_eig_sparse_info;

/* Lowest nev eigenpairs above sigma of the sparse pencil (K, M): both upper-triangle CSC
 * matrices of order n sharing one pattern (colptr[n+1], rowind[colptr[n]]) with values
 * Kval, Mval. lambda ascending, X (n x nev, ld ldx) M-orthonormal. info may be NULL.
 * Needs nev < n. Codes: HDD_EINVAL, HDD_ESINGULAR (factorisation failed), HDD_ENOCONV,
 * HDD_ESOLVER (ARPACK error), HDD_EINTR, HDD_ENOMEM. */
int hdd_eig_sparse(size_t n, const size_t *colptr, const size_t *rowind, const double *Kval, const double *Mval,
                   double sigma, size_t nev, const hdd_eig_sparse_opts *opt, double *lambda, double *X, size_t ldx,
                   hdd_eig_sparse_info *info, hdd_error *err);

/* y = A x for the symmetric matrix A of order n given by its upper triangle in compressed
 * sparse columns (colptr[n+1], rowind[colptr[n]], val), by CHOLMOD's cholmod_sdmult: the
 * mat-vec of the sparse eigensolver and of the FE module's checks. x and y (n each) must not
 * overlap. Allocates nothing. */
void hdd_eig_symv(size_t n, const size_t *colptr, const size_t *rowind, const double *val, const double *x, double *y);

/* Largest order hdd_eig_values accepts (its copy of A and its workspace are on the stack). */
#define HDD_EIG_VALUES_STACK 64

/* Eigenvalues wr[k] + i wi[k] (k < n) of the real n x n matrix A (column-major, leading
 * dimension n; A is read only) by LAPACK dgeev without eigenvectors, in dgeev's order (a
 * complex pair adjacent, positive imaginary part first). Allocates nothing. Codes: HDD_EINVAL
 * (n is 0 or above HDD_EIG_VALUES_STACK), HDD_ELAPACK (the QR iteration did not converge). */
int hdd_eig_values(size_t n, const double *A, double *wr, double *wi, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
