/* sparse.c: lowest eigenpairs of a sparse symmetric pencil by shift-invert Lanczos
 * (eig.h): ARPACK dsaupd/dseupd, mode 3 (OP = (K - sigma M)^-1 M, B = M; Lehoucq, Sorensen
 * and Yang, ARPACK Users' Guide, 1998, sec. 3.2.5), with the solves done by a CHOLMOD
 * factorisation of K - sigma M (Chen, Davis, Hager, Rajamanickam, ACM TOMS 35, 2008).
 * All memory, including CHOLMOD's solve workspace (cholmod_l_solve2), is allocated before
 * the Lanczos iteration. The Lanczos basis, ARPACK's work arrays, the ordering and the
 * compressed mass come from the call context's allocator (hdd_error_allocator(err)).
 * CHOLMOD has no allocator per call, only a process-wide table (SuiteSparse_config): it is
 * pointed once (pthread_once) at malloc-compatible wrappers of the library's DEFAULT
 * allocator (hdd_mem_malloc(NULL, n), ...), so that the factor keeps the default's huge-page
 * advice, unless the host program has installed functions of its own there. CHOLMOD's
 * memory (the shifted matrix, the factor, its solve workspace) therefore always comes from
 * the default allocator (or the host's SuiteSparse table), never from the context's
 * (docs/api.md, "Process-wide state"). */
#include "hddyn/eig.h"

#include "eig/eig_internal.h"

#include <arpack/arpack.h>
#include <cholmod.h>
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* The process's one ARPACK run at a time (eig_internal.h). */
static pthread_mutex_t arpack_mutex = PTHREAD_MUTEX_INITIALIZER;
void hdd_arpack_lock(void)
{
    pthread_mutex_lock(&arpack_mutex);
}
void hdd_arpack_unlock(void)
{
    pthread_mutex_unlock(&arpack_mutex);
}

void hdd_eig_sparse_opts_default(hdd_eig_sparse_opts *o)
{
    memset(o, 0, sizeof *o);
    o->tol = 1e-10;
    o->maxiter = 1000;
    o->allow_ldlt = 1;
    o->omp_dynamic = 1;
}

/* SuiteSparse_config's signatures over the library's default allocator (an all-zero table):
 * the C library's functions with huge-page advice for large blocks (core.h). */
static void *ss_malloc(size_t size)
{
    return hdd_mem_malloc(NULL, size);
}
static void *ss_calloc(size_t n, size_t size)
{
    return hdd_mem_calloc(NULL, n, size);
}
static void *ss_realloc(void *p, size_t size)
{
    return hdd_mem_realloc(NULL, p, size);
}
static void ss_free(void *p)
{
    hdd_mem_free(NULL, p);
}

/* Only a table that still holds the C library's functions (SuiteSparse's defaults) is
 * pointed at the wrappers: a host that configured SuiteSparse itself keeps its choice. */
static void route_suitesparse_allocator(void)
{
    if (SuiteSparse_config.malloc_func != malloc || SuiteSparse_config.calloc_func != calloc ||
        SuiteSparse_config.realloc_func != realloc || SuiteSparse_config.free_func != free)
        return;
    SuiteSparse_config.malloc_func = ss_malloc;
    SuiteSparse_config.calloc_func = ss_calloc;
    SuiteSparse_config.realloc_func = ss_realloc;
    SuiteSparse_config.free_func = ss_free;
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

/* A view of the upper triangle (colptr[n+1], rowind, val) as a CHOLMOD matrix, without a
 * copy: size_t and SuiteSparse_long are both 64 bits here (checked at compile time), and a
 * signed and an unsigned integer of one width may alias. */
_Static_assert(sizeof(size_t) == sizeof(SuiteSparse_long), "CSC index arrays viewed as SuiteSparse_long");
static cholmod_sparse csc_view(size_t n, const size_t *colptr, const size_t *rowind, const double *val)
{
    cholmod_sparse A;
    memset(&A, 0, sizeof A);
    A.nrow = A.ncol = n;
    A.nzmax = colptr[n];
    A.p = (void *)colptr;
    A.i = (void *)rowind;
    A.x = (void *)val;
    A.stype = 1; /* symmetric, upper triangle stored */
    A.itype = CHOLMOD_LONG;
    A.xtype = CHOLMOD_REAL;
    A.dtype = CHOLMOD_DOUBLE;
    A.sorted = 1;
    A.packed = 1;
    return A;
}

static cholmod_dense vec_view(size_t n, const double *x)
{
    cholmod_dense v;
    memset(&v, 0, sizeof v);
    v.nrow = v.d = v.nzmax = n;
    v.ncol = 1;
    v.x = (void *)x;
    v.xtype = CHOLMOD_REAL;
    v.dtype = CHOLMOD_DOUBLE;
    return v;
}

/* y = A x by cholmod_sdmult (one right-hand side: no workspace, no allocation). */
static void sdmult(const cholmod_sparse *A, const double *x, double *y, cholmod_common *c)
{
    double one[2] = {1, 0}, zero[2] = {0, 0}; /* cholmod_sdmult takes them as double * */
    cholmod_dense X = vec_view(A->nrow, x), Y = vec_view(A->nrow, y);
    cholmod_l_sdmult((cholmod_sparse *)A, 0, one, zero, &X, &Y, c);
}

void hdd_eig_symv(size_t n, const size_t *colptr, const size_t *rowind, const double *val, const double *x, double *y)
{
    if (n == 0) return;
    cholmod_common c;
    cholmod_l_start(&c);
    c.print = 0;
    c.error_handler = NULL;
    cholmod_sparse A = csc_view(n, colptr, rowind, val);
    sdmult(&A, x, y, &c);
    cholmod_l_finish(&c);
}

/* Fill-reducing ordering on the compressed graph. A finite-element matrix has one block of
 * columns per node (its free DOFs), all with the same pattern: supervariables. Consecutive
 * columns j, j+1 are merged when pattern(j+1) = pattern(j) + {j+1} in the upper triangle
 * and rows j and j+1 occur together in every later column. AMD, METIS and CHOLMOD's nested
 * dissection (NESDIS) then order the graph of the groups, which is block-size^2 times
 * smaller; CHOLMOD keeps the best of the three by its symbolic analysis, and the groups
 * are expanded back to their columns in order. Any grouping gives a valid permutation (a
 * wrong one could only cost fill). Returns an n-permutation (from al) or NULL, in which
 * case CHOLMOD orders A itself. */
static SuiteSparse_long *block_ordering(const hdd_allocator *al, cholmod_sparse *A, cholmod_common *c,
                                        size_t *ngroups)
{
    size_t n = A->nrow;
    const SuiteSparse_long *Ap = A->p, *Ai = A->i;
    SuiteSparse_long *gid = hdd_mem_malloc(al, n * sizeof *gid), *gstart = hdd_mem_malloc(al, (n + 1) * sizeof *gstart),
                     *P = NULL;
    unsigned char *cand = hdd_mem_calloc(al, n, 1);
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
    P = hdd_mem_malloc(al, n * sizeof *P);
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
    hdd_mem_free(al, gid);
    hdd_mem_free(al, gstart);
    hdd_mem_free(al, cand);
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

/* The CHOLMOD matrix K - sigma M (upper triangle, K's pattern). */
static cholmod_sparse *shifted_matrix(size_t n, const size_t *colptr, const size_t *rowind, const double *Kval,
                                      const double *Mval, double sigma, cholmod_common *c)
{
    size_t nnz = colptr[n];
    cholmod_sparse *A = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, c);
    if (!A) return NULL;
    SuiteSparse_long *Ap = A->p, *Ai = A->i;
    double *Ax = A->x;
    for (size_t j = 0; j <= n; j++)
        Ap[j] = (SuiteSparse_long)colptr[j];
    for (size_t p = 0; p < nnz; p++) {
        Ai[p] = (SuiteSparse_long)rowind[p];
        Ax[p] = Kval[p] - sigma * Mval[p];
    }
    return A;
}

/* Factors A = K - sigma M into *Lout: supernodal LL^T, or, when A is not positive definite
 * and opt allows it, simplicial LDL^T (a shift inside the spectrum). */
static int factor_shifted(cholmod_sparse *A, SuiteSparse_long *perm, double sigma, const hdd_eig_sparse_opts *opt,
                          cholmod_common *c, cholmod_factor **Lout, hdd_eig_sparse_info *info, hdd_error *err)
{
    size_t n = A->nrow;
    cholmod_factor *L = analyze(A, perm, c);
    if (L) cholmod_l_factorize(A, L, c);
    *Lout = L;
    if (!L || c->status == CHOLMOD_OUT_OF_MEMORY)
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory in the factorisation");
    int indefinite = (c->status == CHOLMOD_NOT_POSDEF || L->minor < n);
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
            c->status = CHOLMOD_NOT_POSDEF;
    }
    if (indefinite && !opt->allow_ldlt)
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                             "sparse eigensolver: K - sigma M is not positive definite (sigma = %g)", sigma);
    if (indefinite) {
        /* shift inside the spectrum: simplicial LDL^T (no pivoting) */
        cholmod_l_free_factor(Lout, c);
        c->supernodal = CHOLMOD_SIMPLICIAL;
        c->final_ll = 0;
        c->status = CHOLMOD_OK;
        L = *Lout = analyze(A, perm, c);
        if (L) cholmod_l_factorize(A, L, c);
        if (!L || L->minor < n || c->status < CHOLMOD_OK)
            return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                                 "sparse eigensolver: K - sigma M is singular (sigma = %g); try another shift", sigma);
        if (info) info->ldlt = 1;
    }
    if (info) info->factor_nnz = (size_t)c->lnz;
    return HDD_OK;
}

/* M without its explicit zeros (a lumped mass shares K's pattern but is nearly diagonal):
 * every Lanczos step multiplies by it. *cp, *ri, *v come from err's allocator. */
static int compress_mass(size_t n, const size_t *colptr, const size_t *rowind, const double *Mval, size_t **cp,
                         size_t **ri, double **v, hdd_error *err)
{
    size_t nnz = colptr[n], mnz = 0;
    for (size_t p = 0; p < nnz; p++)
        mnz += Mval[p] != 0;
    const hdd_allocator *a = hdd_error_allocator(err);
    size_t *mcp = *cp = hdd_mem_malloc(a, (n + 1) * sizeof *mcp);
    size_t *mri = *ri = hdd_mem_malloc(a, (mnz + 1) * sizeof *mri);
    double *mvz = *v = hdd_mem_malloc(a, (mnz + 1) * sizeof *mvz);
    if (!mcp || !mri || !mvz) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory");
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
    return HDD_OK;
}

/* The Lanczos basis and ARPACK's work arrays, allocated before the iteration. */
typedef struct lanczos_work {
    const hdd_allocator *a; /* the call's: every array below */
    size_t n, ncv, nev;
    int lworkl;
    double *resid, *V, *workd, *workl, *d, *Z;
    a_int *select;
} lanczos_work;

static void lanczos_free(lanczos_work *w)
{
    HDD_MEM_FREE_ALL(w->a, w->resid, w->V, w->workd, w->workl, w->d, w->Z, w->select);
}

static int lanczos_alloc(lanczos_work *w, size_t n, size_t ncv, size_t nev, hdd_error *err)
{
    memset(w, 0, sizeof *w);
    const hdd_allocator *a = w->a = hdd_error_allocator(err);
    w->n = n;
    w->ncv = ncv;
    w->nev = nev;
    w->lworkl = (int)(ncv * (ncv + 8));
    w->resid = hdd_mem_calloc(a, n, sizeof *w->resid);
    w->V = hdd_mem_malloc(a, n * ncv * sizeof *w->V);
    w->workd = hdd_mem_malloc(a, 3 * n * sizeof *w->workd);
    w->workl = hdd_mem_malloc(a, (size_t)w->lworkl * sizeof *w->workl);
    w->d = hdd_mem_malloc(a, ncv * sizeof *w->d);
    w->Z = hdd_mem_malloc(a, n * nev * sizeof *w->Z);
    w->select = hdd_mem_calloc(a, ncv, sizeof *w->select);
    if (!w->resid || !w->V || !w->workd || !w->workl || !w->d || !w->Z || !w->select)
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory for the Lanczos basis");
    /* Deterministic pseudo-random start (ARPACK's own random start depends on earlier
     * calls in the process); random rather than smooth, so that no mode is orthogonal to
     * it by symmetry. */
    unsigned long long st = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < n; i++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        w->resid[i] = (double)(st >> 11) / 9007199254740992.0 - 0.5;
    }
    return HDD_OK;
}

/* The solves with the factor and their CHOLMOD workspace (allocated by the first solve). */
typedef struct factor_solve {
    cholmod_factor *L;
    cholmod_dense *B, *X, *Y, *E;
} factor_solve;

/* X = L^-1 B; 0 when CHOLMOD failed. */
static int fsolve(factor_solve *f, cholmod_common *c)
{
    if (!cholmod_l_solve2(CHOLMOD_A, f->L, f->B, NULL, &f->X, NULL, &f->Y, &f->E, c)) return 0;
    keep_solve_workspace(f->L, f->Y);
    return 1;
}

/* ARPACK's reverse-communication loop, mode 3: OP x = (K - sigma M)^-1 M x, B x = M x. */
static int lanczos_iterate(lanczos_work *w, factor_solve *f, const cholmod_sparse *Mfull, const cholmod_sparse *Mnz,
                           const hdd_eig_sparse_opts *opt, a_int *iparam, a_int *ipntr, int *nop, a_int *ainfo,
                           cholmod_common *c, hdd_error *err)
{
    size_t n = w->n;
    a_int ido = 0;
    *ainfo = 1;
    iparam[0] = 1;
    iparam[2] = opt->maxiter;
    iparam[6] = 3;
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)n, "LM", (a_int)w->nev, opt->tol, w->resid, (a_int)w->ncv, w->V, (a_int)n, iparam,
                 ipntr, w->workd, w->workl, w->lworkl, ainfo);
        if (opt->cancel && *opt->cancel)
            return hdd_error_set(err, HDD_EINTR, NULL, 0, "sparse eigensolver: interrupted");
        double *xin = w->workd + ipntr[0] - 1, *yout = w->workd + ipntr[1] - 1;
        if (ido == -1 || ido == 1) {
            double *bx = f->B->x;
            if (ido == -1)
                sdmult(Mfull, xin, bx, c);
            else
                memcpy(bx, w->workd + ipntr[2] - 1, n * sizeof *bx);
            if (!fsolve(f, c)) return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "sparse eigensolver: CHOLMOD solve failed");
            memcpy(yout, f->X->x, n * sizeof *yout);
            (*nop)++;
        } else if (ido == 2) {
            sdmult(Mnz, xin, yout, c);
        } else {
            return HDD_OK;
        }
    }
}

/* dseupd's eigenpairs into lambda (ascending) and X (ld ldx). */
static void sorted_pairs(lanczos_work *w, double *lambda, double *X, size_t ldx)
{
    size_t n = w->n, nev = w->nev;
    double *d = w->d, *Z = w->Z;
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
     * only, restored on return, and only when the caller asks (opt->omp_dynamic, the
     * default). Not with OpenBLAS's OpenMP build: its kernels spin until every thread of
     * their team arrives, and a team cut short never completes (a run hung). */
    const int omp_dynamic = omp_get_dynamic(), set_dynamic = opt->omp_dynamic && !hdd_blas_openmp();
    if (set_dynamic) omp_set_dynamic(1);
    cholmod_common c;
    cholmod_l_start(&c);
    c.print = 0;
    c.error_handler = NULL;
    cholmod_sparse *A = NULL;
    factor_solve f = {NULL, NULL, NULL, NULL, NULL};
    const hdd_allocator *al = hdd_error_allocator(err);
    lanczos_work w;
    memset(&w, 0, sizeof w);
    w.a = al;
    SuiteSparse_long *perm = NULL;
    size_t *mcp = NULL, *mri = NULL;
    double *mvz = NULL;

    A = shifted_matrix(n, colptr, rowind, Kval, Mval, sigma, &c);
    f.B = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &c);
    if (!A || !f.B) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: out of memory (n %zu, nnz %zu)", n,
                           colptr[n]);
        goto done;
    }
    size_t ngroups = 0;
    perm = block_ordering(al, A, &c, &ngroups);
    if ((rc = factor_shifted(A, perm, sigma, opt, &c, &f.L, info, err))) goto done;
    if ((rc = lanczos_alloc(&w, n, ncv, nev, err))) goto done;
    if ((rc = compress_mass(n, colptr, rowind, Mval, &mcp, &mri, &mvz, err))) goto done;
    /* one solve outside the loop so that CHOLMOD allocates its workspace here */
    memset(f.B->x, 0, n * sizeof(double));
    if (!fsolve(&f, &c)) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sparse eigensolver: solve workspace");
        goto done;
    }
    const cholmod_sparse Mfull = csc_view(n, colptr, rowind, Mval), Mnz = csc_view(n, mcp, mri, mvz);
    a_int iparam[11] = {0}, ipntr[14] = {0}, ainfo = 1, einfo = 0;
    int nop = 0;
    /* ARPACK keeps its iteration state in Fortran SAVE variables (dsaupd and the routines under
     * it, dgetv0 shared with the nonsymmetric driver): one reverse-communication run at a time
     * in the process (the factorisation above runs concurrently) */
    hdd_arpack_lock();
    rc = lanczos_iterate(&w, &f, &Mfull, &Mnz, opt, iparam, ipntr, &nop, &ainfo, &c, err);
    if (!rc && ainfo == 0 && iparam[4] >= (a_int)nev)
        dseupd_c(1, "A", w.select, w.d, w.Z, (a_int)n, sigma, "G", (a_int)n, "LM", (a_int)nev, opt->tol, w.resid,
                 (a_int)ncv, w.V, (a_int)n, iparam, ipntr, w.workd, w.workl, w.lworkl, &einfo);
    hdd_arpack_unlock();
    if (rc) goto done;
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
    if (einfo != 0) {
        rc = hdd_error_set(err, HDD_ESOLVER, NULL, 0, "sparse eigensolver: ARPACK dseupd info %d", (int)einfo);
        goto done;
    }
    sorted_pairs(&w, lambda, X, ldx);
    if (!hdd_all_finite(lambda, nev)) rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "sparse eigensolver: NaN");
done:
    hdd_mem_free(al, perm);
    hdd_mem_free(al, mcp);
    hdd_mem_free(al, mri);
    hdd_mem_free(al, mvz);
    lanczos_free(&w);
    cholmod_l_free_dense(&f.B, &c);
    cholmod_l_free_dense(&f.X, &c);
    cholmod_l_free_dense(&f.Y, &c);
    cholmod_l_free_dense(&f.E, &c);
    cholmod_l_free_factor(&f.L, &c);
    cholmod_l_free_sparse(&A, &c);
    cholmod_l_finish(&c);
    if (set_dynamic) omp_set_dynamic(omp_dynamic);
    return rc;
}
