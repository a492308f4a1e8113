/* sparse.c: lowest eigenpairs of a sparse symmetric pencil by shift-invert Lanczos
 * (eig.h): ARPACK dsaupd/dseupd, mode 3 (OP = (K - sigma M)^-1 M, B = M; Lehoucq, Sorensen
 * and Yang, ARPACK Users' Guide, 1998, sec. 3.2.5), with the solves done by a CHOLMOD
 * factorisation of K - sigma M (Chen, Davis, Hager, Rajamanickam, ACM TOMS 35, 2008).
 * All memory, including CHOLMOD's solve workspace (cholmod_l_solve2), is allocated before
 * the Lanczos iteration. */
#include "hddyn/eig.h"

#include <arpack/arpack.h>
#include <cholmod.h>
#include <math.h>
#include <string.h>

void hdd_eig_sparse_opts_default(hdd_eig_sparse_opts *o)
{
    memset(o, 0, sizeof *o);
    o->tol = 1e-10;
    o->maxiter = 1000;
    o->allow_ldlt = 1;
}

static void symv(size_t n, const size_t *cp, const size_t *ri, const double *v, const double *x, double *y)
{
    memset(y, 0, n * sizeof *y);
    for (size_t j = 0; j < n; j++) {
        double xj = x[j], s = 0;
        for (size_t p = cp[j]; p < cp[j + 1]; p++) {
            size_t i = ri[p];
            y[i] += v[p] * xj;
            if (i != j) s += v[p] * x[i];
        }
        y[j] += s;
    }
}

int hdd_eig_sparse(size_t n, const size_t *colptr, const size_t *rowind, const double *Kval, const double *Mval,
                   double sigma, size_t nev, const hdd_eig_sparse_opts *opt, double *lambda, double *X, size_t ldx,
                   hdd_eig_sparse_info *info, hdd_error *err)
{
    hdd_eig_sparse_opts dflt;
    if (!opt) {
        hdd_eig_sparse_opts_default(&dflt);
        opt = &dflt;
    }
    if (n < 2 || nev == 0 || nev >= n || ldx < n || n > 2000000000u)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sparse eigensolver: bad sizes (n %zu, nev %zu)", n, nev);
    if (info) memset(info, 0, sizeof *info);
    size_t ncv = opt->ncv ? opt->ncv : (2 * nev + 1 > nev + 20 ? 2 * nev + 1 : nev + 20);
    if (ncv > n) ncv = n;
    if (ncv <= nev) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sparse eigensolver: ncv must exceed nev");
    int rc = HDD_OK;
    cholmod_common c;
    cholmod_l_start(&c);
    c.print = 0;
    c.error_handler = NULL;
    cholmod_sparse *A = NULL;
    cholmod_factor *L = NULL;
    cholmod_dense *B = NULL, *Xs = NULL, *Ys = NULL, *Es = NULL;
    double *resid = NULL, *V = NULL, *workd = NULL, *workl = NULL, *d = NULL, *Z = NULL;
    a_int *select = NULL;
    size_t *mcp = NULL, *mri = NULL;
    double *mvz = NULL;
    size_t nnz = colptr[n];

    A = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &c);
    B = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &c);
    if (!A || !B) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory (n %zu, nnz %zu)", n, nnz);
        goto done;
    }
    {
        SuiteSparse_long *Ap = A->p, *Ai = A->i;
        double *Ax = A->x;
        for (size_t j = 0; j <= n; j++)
            Ap[j] = (SuiteSparse_long)colptr[j];
        for (size_t p = 0; p < nnz; p++) {
            Ai[p] = (SuiteSparse_long)rowind[p];
            Ax[p] = Kval[p] - sigma * Mval[p];
        }
    }
    L = cholmod_l_analyze(A, &c);
    if (L) cholmod_l_factorize(A, L, &c);
    if (!L || c.status == CHOLMOD_OUT_OF_MEMORY) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory in the factorisation");
        goto done;
    }
    int indefinite = (c.status == CHOLMOD_NOT_POSDEF || L->minor < n);
    if (!indefinite && !L->is_ll && !L->is_super) {
        /* CHOLMOD's simplicial default is LDL^T, which succeeds on indefinite matrices:
         * K - sigma M is positive definite exactly when every pivot D_jj is positive */
        const SuiteSparse_long *Lp = L->p;
        const double *Lx = L->x;
        for (size_t j = 0; j < n && !indefinite; j++)
            indefinite = !(Lx[Lp[j]] > 0);
        if (indefinite && info) info->ldlt = 1;
        if (indefinite && opt->allow_ldlt)
            indefinite = 0; /* keep this factor */
        else if (indefinite)
            c.status = CHOLMOD_NOT_POSDEF;
    }
    if (indefinite && !opt->allow_ldlt) {
        rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                           "sparse eigensolver: K - sigma M is not positive definite (sigma = %g)", sigma);
        goto done;
    }
    if (indefinite) {
        /* shift inside the spectrum: simplicial LDL^T (no pivoting) */
        cholmod_l_free_factor(&L, &c);
        c.supernodal = CHOLMOD_SIMPLICIAL;
        c.final_ll = 0;
        c.status = CHOLMOD_OK;
        L = cholmod_l_analyze(A, &c);
        if (L) cholmod_l_factorize(A, L, &c);
        if (!L || L->minor < n || c.status < CHOLMOD_OK) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "sparse eigensolver: K - sigma M is singular (sigma = %g); try another shift", sigma);
            goto done;
        }
        if (info) info->ldlt = 1;
    }
    if (info) info->factor_nnz = (size_t)c.lnz;

    int lworkl = (int)(ncv * (ncv + 8));
    resid = hdd_calloc(n, sizeof *resid);
    V = hdd_malloc(n * ncv * sizeof *V);
    workd = hdd_malloc(3 * n * sizeof *workd);
    workl = hdd_malloc((size_t)lworkl * sizeof *workl);
    d = hdd_malloc(ncv * sizeof *d);
    Z = hdd_malloc(n * nev * sizeof *Z);
    select = hdd_calloc(ncv, sizeof *select);
    if (!resid || !V || !workd || !workl || !d || !Z || !select) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory for the Lanczos basis");
        goto done;
    }
    /* M without its explicit zeros (a lumped mass shares K's pattern but is nearly
     * diagonal): every Lanczos step multiplies by it */
    {
        size_t mnz = 0;
        for (size_t p = 0; p < nnz; p++)
            mnz += Mval[p] != 0;
        mcp = hdd_malloc((n + 1) * sizeof *mcp);
        mri = hdd_malloc((mnz + 1) * sizeof *mri);
        mvz = hdd_malloc((mnz + 1) * sizeof *mvz);
        if (!mcp || !mri || !mvz) {
            rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory");
            goto done;
        }
        size_t q = 0;
        for (size_t j = 0; j < n; j++) {
            mcp[j] = q;
            for (size_t p = colptr[j]; p < colptr[j + 1]; p++)
                if (Mval[p] != 0) {
                    mri[q] = rowind[p];
                    mvz[q++] = Mval[p];
                }
        }
        mcp[n] = q;
    }
    /* one solve outside the loop so that CHOLMOD allocates its workspace here */
    memset(B->x, 0, n * sizeof(double));
    if (!cholmod_l_solve2(CHOLMOD_A, L, B, NULL, &Xs, NULL, &Ys, &Es, &c)) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: solve workspace");
        goto done;
    }
    /* Deterministic pseudo-random start (ARPACK's own random start depends on earlier
     * calls in the process); random rather than smooth, so that no mode is orthogonal to
     * it by symmetry. */
    {
        unsigned long long st = 0x9E3779B97F4A7C15ull;
        for (size_t i = 0; i < n; i++) {
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            resid[i] = (double)(st >> 11) / 9007199254740992.0 - 0.5;
        }
    }
    a_int iparam[11] = {0}, ipntr[14] = {0}, ido = 0, ainfo = 1;
    iparam[0] = 1;
    iparam[2] = opt->maxiter;
    iparam[6] = 3;
    int nop = 0;
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)n, "LM", (a_int)nev, opt->tol, resid, (a_int)ncv, V, (a_int)n, iparam, ipntr, workd,
                 workl, lworkl, &ainfo);
        if (opt->cancel && *opt->cancel) {
            rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "sparse eigensolver: interrupted");
            goto done;
        }
        double *xin = workd + ipntr[0] - 1, *yout = workd + ipntr[1] - 1;
        if (ido == -1 || ido == 1) {
            double *bx = B->x;
            if (ido == -1)
                symv(n, colptr, rowind, Mval, xin, bx);
            else
                memcpy(bx, workd + ipntr[2] - 1, n * sizeof *bx);
            if (!cholmod_l_solve2(CHOLMOD_A, L, B, NULL, &Xs, NULL, &Ys, &Es, &c)) {
                rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "sparse eigensolver: CHOLMOD solve failed");
                goto done;
            }
            memcpy(yout, Xs->x, n * sizeof *yout);
            nop++;
        } else if (ido == 2) {
            symv(n, mcp, mri, mvz, xin, yout);
        } else {
            break;
        }
    }
    if (info) {
        info->iterations = (int)iparam[2];
        info->nop = nop;
    }
    if (ainfo == 1 || (ainfo == 0 && iparam[4] < (a_int)nev)) {
        rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                           "sparse eigensolver: %d of %zu eigenvalues converged in %d restarts", (int)iparam[4], nev,
                           opt->maxiter);
        goto done;
    }
    if (ainfo != 0) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "sparse eigensolver: ARPACK dsaupd info %d", (int)ainfo);
        goto done;
    }
    a_int einfo = 0;
    dseupd_c(1, "A", select, d, Z, (a_int)n, sigma, "G", (a_int)n, "LM", (a_int)nev, opt->tol, resid, (a_int)ncv, V,
             (a_int)n, iparam, ipntr, workd, workl, lworkl, &einfo);
    if (einfo != 0) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "sparse eigensolver: ARPACK dseupd info %d", (int)einfo);
        goto done;
    }
    /* dseupd returns ascending eigenvalues of the original pencil; sort defensively */
    for (size_t k = 0; k < nev; k++) {
        size_t best = k;
        for (size_t q = k + 1; q < nev; q++)
            if (d[q] < d[best]) best = q;
        if (best != k) {
            double t = d[k];
            d[k] = d[best];
            d[best] = t;
            for (size_t i = 0; i < n; i++) {
                t = Z[k * n + i];
                Z[k * n + i] = Z[best * n + i];
                Z[best * n + i] = t;
            }
        }
        lambda[k] = d[k];
        memcpy(X + k * ldx, Z + k * n, n * sizeof *X);
    }
    if (!hdd_all_finite(lambda, nev)) rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "sparse eigensolver: NaN");
done:
    hdd_free(mcp);
    hdd_free(mri);
    hdd_free(mvz);
    hdd_free(resid);
    hdd_free(V);
    hdd_free(workd);
    hdd_free(workl);
    hdd_free(d);
    hdd_free(Z);
    hdd_free(select);
    cholmod_l_free_dense(&B, &c);
    cholmod_l_free_dense(&Xs, &c);
    cholmod_l_free_dense(&Ys, &c);
    cholmod_l_free_dense(&Es, &c);
    cholmod_l_free_factor(&L, &c);
    cholmod_l_free_sparse(&A, &c);
    cholmod_l_finish(&c);
    return rc;
}
