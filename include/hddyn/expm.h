/* expm.h: the matrix exponential by scaling and squaring with Pade approximants
 * (N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
 * SIAM J. Matrix Anal. Appl. 26(4), 2005; Algorithm 2.3, degrees 3, 5, 7, 9, 13), and its
 * augmented forms for linear systems with constant and harmonic forcing (Van Loan 1978):
 *
 *     exp([[A, B], [0, S]] t) = [[Phi, G], [0, exp(S t)]],   Phi = exp(A t),
 *
 * so that x' = A x + B u, u' = S u gives x(t) = Phi x(0) + G u(0).
 * Arrays are column-major with explicit leading dimensions (LAPACK layout). All functions
 * use a workspace sized once (hdd_expm_work_create) and never allocate; a workspace must not
 * be shared between threads. Linear solves use LAPACK dgesv.
 */
#ifndef HDDYN_EXPM_H
#define HDDYN_EXPM_H

#include <stddef.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_expm_work hdd_expm_work;

/* Workspace for matrices up to nmax x nmax (augmented forms need n + m <= nmax).
 * Returns 0, HDD_EINVAL (nmax 0) or HDD_ENOMEM. */
int hdd_expm_work_create(size_t nmax, hdd_expm_work **out, hdd_error *err);
void hdd_expm_work_free(hdd_expm_work *w);

/* E = exp(A t), A n x n. Returns 0, HDD_EINVAL (n > nmax, lda/lde < n), HDD_ENUMERIC (A t not
 * finite), HDD_ESINGULAR (Pade denominator singular: cannot happen for finite input, checked). */
int hdd_expm(hdd_expm_work *w, size_t n, const double *A, size_t lda, double t, double *E, size_t lde,
             hdd_error *err);

/* Block form: Phi = exp(A t) (n x n) and G (n x m) from exp([[A, B], [0, S]] t), B n x m,
 * S m x m. */
int hdd_expm_block(hdd_expm_work *w, size_t n, size_t m, const double *A, size_t lda, const double *B,
                   size_t ldb, const double *S, size_t lds, double t, double *Phi, size_t ldphi, double *G,
                   size_t ldg, hdd_error *err);

/* Constant forcing: Phi = exp(A t), Gamma = int_0^t exp(A s) ds (n x n), so that
 * x' = A x + b gives x(t) = Phi x(0) + Gamma b. (Block form with B = I, S = 0.) */
int hdd_expm_const(hdd_expm_work *w, size_t n, const double *A, size_t lda, double t, double *Phi, size_t ldphi,
                   double *Gamma, size_t ldg, hdd_error *err);

/* Harmonic forcing x' = A x + bs sin(omega s + th) + bc cos(omega s + th): Phi = exp(A t) and
 * G (n x 2) with x(t) = Phi x(0) + G (sin th, cos th)^T. B = [bs bc] is n x 2. */
int hdd_expm_harmonic(hdd_expm_work *w, size_t n, const double *A, size_t lda, const double *B, size_t ldb,
                      double omega, double t, double *Phi, size_t ldphi, double *G, size_t ldg, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
