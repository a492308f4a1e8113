/* general.c: eigenvalues of a small real general matrix by LAPACK dgeev (eig.h,
 * hdd_eig_values): the one wrapper behind the actuator's regime eigenvalues, the Floquet
 * multipliers of the stability module and the pivot plant's spectral radius.
 *
 * dgeev balances A (dgebal), reduces it to Hessenberg form (dgehrd) and runs the QR algorithm
 * (dhseqr); for n <= HDD_EIG_VALUES_STACK these take the unblocked paths whatever the
 * workspace, and the copy and workspace live on the stack, so a call allocates nothing. */
#include "hddyn/eig.h"

#include <lapacke.h>
#include <string.h>

int hdd_eig_values(size_t n, const double *A, double *wr, double *wi, hdd_error *err)
{
    if (n == 0 || n > HDD_EIG_VALUES_STACK)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "eigenvalues: order %zu outside 1..%d", n,
                             HDD_EIG_VALUES_STACK);
    enum { NMAX = HDD_EIG_VALUES_STACK, LWORK = 8 * HDD_EIG_VALUES_STACK };
    double a[NMAX * NMAX], work[LWORK], dummy[1];
    memcpy(a, A, n * n * sizeof *a);
    const lapack_int ni = (lapack_int)n;
    lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'N', ni, a, ni, wr, wi, dummy, 1, dummy, 1, work,
                                         LWORK);
    if (info != 0)
        return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "dgeev failed (info %d): eigenvalues did not converge",
                             (int)info);
    return HDD_OK;
}
