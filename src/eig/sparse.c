/* sparse.c: lowest eigenpairs of a sparse symmetric pencil by shift-invert Lanczos
 * (eig.h): ARPACK dsaupd/dseupd, mode 3 (OP = (K - sigma M)^-1 M, B = M; Lehoucq, Sorensen
 * and Yang, ARPACK Users' Guide, 1998, sec. 3.2.5), with the solves done by a CHOLMOD
 * factorisation of K - sigma M (Chen, Davis, Hager, Rajamanickam, ACM TOMS 35, 2008).
 * All memory, including CHOLMOD's solve workspace (cholmod_l_solve2), is allocated before
 * the Lanczos iteration. CHOLMOD allocates through the library's allocator hook (core.h):
 * SuiteSparse_config, CHOLMOD's process-wide allocator table, is pointed at hdd_malloc and
 * friends once (pthread_once), so the factor also gets the hook's huge-page advice. */
#include "hddyn/eig.h"

#include <arpack/arpack.h>
#include <cholmod.h>
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <string.h>

void hdd_eig_sparse_opts_default(hdd_eig_sparse_opts *o)
{
    memset(o, 0, sizeof *o);
    o->tol = 1e-10;
    o->maxiter = 1000;
    o->allow_ldlt = 1;
}

static void route_suitesparse_allocator(void)
{
    SuiteSparse_config.malloc_func = hdd_malloc;
    SuiteSparse_config.calloc_func = hdd_calloc;
    SuiteSparse_config.realloc_func = hdd_realloc;
    SuiteSparse_config.free_func = hdd_free;
}

/* cholmod_l_solve2 with a simplicial factor (CHOLMOD 3, real, one right-hand side) allocates
 * its workspace Y as 4 x n but leaves it reshaped to 1 x n (cholmod_solve.c, ptrans), so the
 * next call would free and allocate it again: an allocation per Lanczos step, which
 * test_eig's counting allocator sees. Give Y back the shape it was allocated with (its
 * nzmax covers it); a CHOLMOD that does not reshape finds nothing to change. */
static void keep_solve_workspace(const cholmod_factor *L, cholmod_dense *Y)
{
    if (Y && !L->is_super && Y->ncol == L->n && Y->nzmax >= 4 * L->n && Y->nrow < 4) {
        Y->nrow = 4;
        Y->d = 4;
    }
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

/* Fill-reducing ordering on the compressed graph. A finite-element matrix has one block of
 * columns per node (its free DOFs), all with the same pattern: supervariables. Consecutive
 * columns j, j+1 are merged when pattern(j+1) = pattern(j) + {j+1} in the upper triangle
 * and rows j and j+1 occur together in every later column. AMD, METIS and CHOLMOD's nested
 * dissection (NESDIS) then order the graph of the groups, which is block-size^2 times
 * smaller; CHOLMOD keeps the best of the three by its symbolic analysis, and the groups
 * are expanded back to their columns in order. Any grouping gives a valid permutation (a
 * wrong one could only cost fill). Returns an n-permutation (hdd_malloc) or NULL, in which
 * case CHOLMOD orders A itself. */
static SuiteSparse_long *block_ordering(cholmod_sparse *A, cholmod_common *c, size_t *ngroups)
{
    size_t n = A->nrow;
    const SuiteSparse_long *Ap = A->p, *Ai = A->i;
    SuiteSparse_long *gid = hdd_malloc(n * sizeof *gid), *gstart = hdd_malloc((n + 1) * sizeof *gstart),
                     *P = NULL;
    unsigned char *cand = hdd_calloc(n, 1);
    cholmod_sparse *G = NULL;
    cholmod_factor *LG = NULL;
    if (!gid || !gstart || !cand) goto out;
    for (size_t j = 0; j + 1 < n; j++) {
        SuiteSparse_long a = Ap[j], c0 = Ap[j + 1] - Ap[j], c1 = Ap[j + 2] - Ap[j + 1];
        cand[j] = c0 > 0 && c1 == c0 + 1 && Ai[a + c0 - 1] == (SuiteSparse_long)j &&
                  Ai[Ap[j + 2] - 1] == (SuiteSparse_long)(j + 1) &&
                  memcmp(Ai + a, Ai + Ap[j + 1], (size_t)c0 * sizeof *Ai) == 0;
    }
    for (size_t k = 0; k < n; k++)
        for (SuiteSparse_long p = Ap[k]; p < Ap[k + 1]; p++) {
            SuiteSparse_long i = Ai[p];
            if (i < 0 || (size_t)i >= k) continue;
            if ((size_t)i + 1 < k && cand[i] && (p + 1 >= Ap[k + 1] || Ai[p + 1] != i + 1)) cand[i] = 0;
            if (i > 0 && cand[i - 1] && (p == Ap[k] || Ai[p - 1] != i - 1)) cand[i - 1] = 0;
        }
    size_t ng = 0;
    for (size_t j = 0; j < n; j++) {
        if (j == 0 || !cand[j - 1]) gstart[ng++] = (SuiteSparse_long)j;
        gid[j] = (SuiteSparse_long)ng - 1;
    }
    gstart[ng] = (SuiteSparse_long)n;
    *ngroups = ng;
    /* the last column of a group holds the rows of the whole group */
    size_t gnz = 0;
    for (size_t g = 0; g < ng; g++) {
        size_t j = (size_t)gstart[g + 1] - 1;
        SuiteSparse_long last = -1;
        for (SuiteSparse_long p = Ap[j]; p < Ap[j + 1]; p++)
            if (gid[Ai[p]] != last) {
                last = gid[Ai[p]];
                gnz++;
            }
    }
    G = cholmod_l_allocate_sparse(ng, ng, gnz, 1, 1, 1, CHOLMOD_PATTERN, c);
    if (!G) goto out;
    {
        SuiteSparse_long *Gp = G->p, *Gi = G->i, q = 0;
        for (size_t g = 0; g < ng; g++) {
            size_t j = (size_t)gstart[g + 1] - 1;
            SuiteSparse_long last = -1;
            Gp[g] = q;
            for (SuiteSparse_long p = Ap[j]; p < Ap[j + 1]; p++)
                if (gid[Ai[p]] != last) Gi[q++] = last = gid[Ai[p]];
        }
        Gp[ng] = q;
    }
    {
        static const int methods[3] = {CHOLMOD_AMD, CHOLMOD_METIS, CHOLMOD_NESDIS};
        int nm = c->nmethods, ord[3], sup = c->supernodal;
        c->nmethods = 3;
        for (int k = 0; k < 3; k++) {
            ord[k] = c->method[k].ordering;
            c->method[k].ordering = methods[k];
        }
        c->supernodal = CHOLMOD_SIMPLICIAL;
        LG = cholmod_l_analyze(G, c);
        c->nmethods = nm;
        for (int k = 0; k < 3; k++)
            c->method[k].ordering = ord[k];
        c->supernodal = sup;
    }
    if (!LG || c->status < CHOLMOD_OK) goto out;
    P = hdd_malloc(n * sizeof *P);
    if (!P) goto out;
    {
        const SuiteSparse_long *gp = LG->Perm;
        size_t q = 0;
        for (size_t k = 0; k < ng; k++)
            for (SuiteSparse_long j = gstart[gp[k]]; j < gstart[gp[k] + 1]; j++)
                P[q++] = j;
    }
out:
    c->status = CHOLMOD_OK;
    cholmod_l_free_factor(&LG, c);
    cholmod_l_free_sparse(&G, c);
    hdd_free(gid);
    hdd_free(gstart);
    hdd_free(cand);
    return P;
}

/* Symbolic analysis with the given permutation (CHOLMOD postorders it), or CHOLMOD's own
 * ordering when perm is NULL. */
static cholmod_factor *analyze(cholmod_sparse *A, SuiteSparse_long *perm, cholmod_common *c)
{
    if (!perm) return cholmod_l_analyze(A, c);
    int nm = c->nmethods, ord0 = c->method[0].ordering;
    c->nmethods = 1;
    c->method[0].ordering = CHOLMOD_GIVEN;
    c->postorder = 1;
    cholmod_factor *L = cholmod_l_analyze_p(A, perm, NULL, 0, c);
    c->nmethods = nm;
    c->method[0].ordering = ord0;
    return L;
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
    static pthread_once_t route_once = PTHREAD_ONCE_INIT;
    pthread_once(&route_once, route_suitesparse_allocator);
    /* CHOLMOD 3 runs small loops of its supernodal factorisation on a fixed 4 OpenMP threads
     * (CHOLMOD_OMP_NUM_THREADS, cholmod_core.h), whatever the machine; with dynamic
     * adjustment the OpenMP runtime fits that team to the free CPUs. This thread's setting
     * only, restored on return. Not with OpenBLAS's OpenMP build: its kernels spin until
     * every thread of their team arrives, and a team cut short never completes (a run hung). */
    int omp_dynamic = omp_get_dynamic();
    if (!hdd_blas_openmp()) omp_set_dynamic(1);
    cholmod_common c;
    cholmod_l_start(&c);
    c.print = 0;
    c.error_handler = NULL;
    cholmod_sparse *A = NULL;
    cholmod_factor *L = NULL;
    cholmod_dense *B = NULL, *Xs = NULL, *Ys = NULL, *Es = NULL;
    double *resid = NULL, *V = NULL, *workd = NULL, *workl = NULL, *d = NULL, *Z = NULL;
    a_int *select = NULL;
    SuiteSparse_long *perm = NULL;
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
    size_t ngroups = 0;
    perm = block_ordering(A, &c, &ngroups);
    L = analyze(A, perm, &c);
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
        L = analyze(A, perm, &c);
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
    keep_solve_workspace(L, Ys);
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
            keep_solve_workspace(L, Ys);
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
    hdd_free(perm);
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
    omp_set_dynamic(omp_dynamic);
    return rc;
}
