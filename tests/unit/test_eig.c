/* test_eig.c: the generalised symmetric eigensolvers (eig.h).
 * - dense: random SPD pencil against LAPACK dsygvd (all eigenvalues), M-orthonormality,
 *   residuals; singular M (massless DOFs); a shift above the lowest eigenvalue refused;
 * - sparse: the 1D Laplacian pencil with consistent mass, whose eigenvalues are known in
 *   closed form; a shift inside the spectrum (LDL^T) returns the eigenvalues nearest to it;
 *   error paths (strict factorisation, no convergence, interrupt, sizes);
 * - the Lanczos iteration allocates nothing: the allocation counts of the context's allocator
 *   (a tag allocator given through the hdd_error) and of CHOLMOD's table do not depend on the
 *   number of iterations; the dense solver's workspace comes from the context's allocator, and
 *   a failure of any of its requests is HDD_ENOMEM with nothing kept;
 * - sparse solves in two threads at once give the closed-form eigenvalues every time (the
 *   library serialises ARPACK, which keeps static state). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <stdatomic.h>
#include <suitesparse/SuiteSparse_config.h>

#include "hddyn/eig.h"
#include "support/threads.h"
#include "support/tag_alloc.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

extern void dsygvd_(const int *itype, const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
                    double *b, const int *ldb, double *w, double *work, const int *lwork, int *iwork, const int *liwork,
                    int *info, size_t, size_t);

static double rnd(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return ((*s >> 8) & 0xFFFF) / 65536.0 - 0.5;
}

/* A = G G^T + shift I, column-major n x n */
static void spd(int n, double shift, unsigned seed, double *A)
{
    double *G = malloc((size_t)(n * n) * sizeof *G);
    for (int i = 0; i < n * n; i++)
        G[i] = rnd(&seed);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double s = (i == j) ? shift : 0;
            for (int k = 0; k < n; k++)
                s += G[k * n + i] * G[k * n + j];
            A[j * n + i] = s;
        }
    free(G);
}

static void test_dense_against_dsygvd(void **state)
{
    (void)state;
    int n = 40;
    size_t nev = 6;
    double *K = malloc((size_t)(n * n) * sizeof *K), *M = malloc((size_t)(n * n) * sizeof *M);
    spd(n, 0.1, 1, K);
    spd(n, 1.0, 2, M);
    double lam[6], *X = malloc((size_t)n * nev * sizeof *X);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_dense((size_t)n, K, M, (size_t)n, -1e-3, nev, lam, X, (size_t)n, &e), HDD_OK);
    double *A = malloc((size_t)(n * n) * sizeof *A), *B = malloc((size_t)(n * n) * sizeof *B), w[40];
    memcpy(A, K, (size_t)(n * n) * sizeof *A);
    memcpy(B, M, (size_t)(n * n) * sizeof *B);
    int one = 1, lwork = 1 + 6 * n + 2 * n * n, liwork = 3 + 5 * n, info;
    double *work = malloc((size_t)lwork * sizeof *work);
    int *iwork = malloc((size_t)liwork * sizeof *iwork);
    dsygvd_(&one, "N", "U", &n, A, &n, B, &n, w, work, &lwork, iwork, &liwork, &info, 1, 1);
    assert_int_equal(info, 0);
    for (size_t k = 0; k < nev; k++) {
        assert_true(fabs(lam[k] - w[k]) < 1e-11 * w[n - 1]);
        /* residual and M-orthonormality */
        double r = 0, kn = 0;
        for (int i = 0; i < n; i++) {
            double kx = 0, mx = 0;
            for (int j = 0; j < n; j++) {
                kx += K[j * n + i] * X[k * (size_t)n + (size_t)j];
                mx += M[j * n + i] * X[k * (size_t)n + (size_t)j];
            }
            r += (kx - lam[k] * mx) * (kx - lam[k] * mx);
            kn += kx * kx;
        }
        assert_true(sqrt(r) < 1e-10 * sqrt(kn));
        for (size_t l = 0; l < nev; l++) {
            double xm = 0;
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    xm += X[l * (size_t)n + (size_t)i] * M[j * n + i] * X[k * (size_t)n + (size_t)j];
            assert_true(fabs(xm - (k == l)) < 1e-10);
        }
    }
    /* a shift above the lowest eigenvalue makes K - sigma M indefinite */
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_dense((size_t)n, K, M, (size_t)n, 0.5 * (w[0] + w[1]), nev, lam, X, (size_t)n, &e),
                     HDD_ESINGULAR);
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_dense((size_t)n, K, M, (size_t)n, 0, (size_t)n + 1, lam, X, (size_t)n, &e), HDD_EINVAL);
    free(K);
    free(M);
    free(X);
    free(A);
    free(B);
    free(work);
    free(iwork);
}

static void test_dense_singular_mass(void **state)
{
    (void)state;
    /* diagonal pencil: K = diag(1..8), M = diag with zeros: finite eigenvalues k_i / m_i */
    double K[64] = {0}, M[64] = {0}, lam[4], X[32];
    const double m[8] = {1, 0, 2, 0, 0.5, 1, 0, 4};
    for (int i = 0; i < 8; i++) {
        K[i * 8 + i] = i + 1;
        M[i * 8 + i] = m[i];
    }
    /* finite: 1/1, 3/2, 5/0.5, 6/1, 8/4 -> 1, 1.5, 2, 6, 10 */
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_dense(8, K, M, 8, 0, 4, lam, X, 8, &e), HDD_OK);
    const double want[4] = {1, 1.5, 2, 6};
    for (int k = 0; k < 4; k++)
        assert_true(fabs(lam[k] - want[k]) < 1e-13 * want[k]);
    double lam6[6], X6[48];
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_dense(8, K, M, 8, 0, 6, lam6, X6, 8, &e), HDD_ENUMERIC); /* rank M = 5 */
}

/* 1D bar: n interior nodes of a fixed-fixed chain, K = tridiag(-1, 2, -1) / h,
 * M = h / 6 tridiag(1, 4, 1); lambda_k = (6 / h^2) (1 - cos t) / (2 + cos t), t = k pi h. */
typedef struct chain {
    size_t n, *cp, *ri;
    double *kv, *mv, h;
} chain;

static chain make_chain(size_t n)
{
    chain c;
    c.n = n;
    c.h = 1.0 / (double)(n + 1);
    c.cp = malloc((n + 1) * sizeof *c.cp);
    c.ri = malloc(2 * n * sizeof *c.ri);
    c.kv = malloc(2 * n * sizeof *c.kv);
    c.mv = malloc(2 * n * sizeof *c.mv);
    size_t q = 0;
    for (size_t j = 0; j < n; j++) {
        c.cp[j] = q;
        if (j > 0) {
            c.ri[q] = j - 1;
            c.kv[q] = -1 / c.h;
            c.mv[q++] = c.h / 6;
        }
        c.ri[q] = j;
        c.kv[q] = 2 / c.h;
        c.mv[q++] = 4 * c.h / 6;
    }
    c.cp[n] = q;
    return c;
}

static void free_chain(chain *c)
{
    free(c->cp);
    free(c->ri);
    free(c->kv);
    free(c->mv);
}

static double chain_lambda(const chain *c, int k)
{
    double t = k * M_PI * c->h;
    return 6 / (c->h * c->h) * (1 - cos(t)) / (2 + cos(t));
}

static void test_sparse_chain(void **state)
{
    (void)state;
    chain c = make_chain(3000);
    size_t nev = 6;
    double lam[6], *X = malloc(c.n * nev * sizeof *X);
    hdd_eig_sparse_info info;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, 0.0, nev, NULL, lam, X, c.n, &info, &e), HDD_OK);
    for (int k = 0; k < 6; k++)
        assert_true(fabs(lam[k] - chain_lambda(&c, k + 1)) < 1e-10 * lam[k]);
    assert_int_equal(info.ldlt, 0);
    assert_true(info.factor_nnz >= 2 * c.n - 1);
    /* shift between lambda_10 and lambda_11: the 4 nearest are 9, 10, 11, 12 */
    double sig = 0.5 * (chain_lambda(&c, 10) + chain_lambda(&c, 11)), l4[4];
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, sig, 4, NULL, l4, X, c.n, &info, &e), HDD_OK);
    assert_int_equal(info.ldlt, 1);
    for (int k = 0; k < 4; k++)
        assert_true(fabs(l4[k] - chain_lambda(&c, 9 + k)) < 1e-9 * l4[k]);
    /* the same, refusing the indefinite factorisation */
    hdd_eig_sparse_opts o;
    hdd_eig_sparse_opts_default(&o);
    o.allow_ldlt = 0;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, sig, 4, &o, l4, X, c.n, NULL, &e), HDD_ESINGULAR);
    /* no convergence in one restart with a tiny basis */
    hdd_eig_sparse_opts_default(&o);
    o.maxiter = 1;
    o.ncv = 7;
    o.tol = 1e-15;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, sig, 6, &o, lam, X, c.n, NULL, &e), HDD_ENOCONV);
    /* interrupt */
    volatile sig_atomic_t flag = 1;
    hdd_eig_sparse_opts_default(&o);
    o.cancel = &flag;
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, 0, 6, &o, lam, X, c.n, NULL, &e), HDD_EINTR);
    hdd_error_clear(&e);
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, 0, c.n, NULL, lam, X, c.n, NULL, &e), HDD_EINVAL);
    free(X);
    free_chain(&c);
}

/* CHOLMOD allocates through SuiteSparse_config, its process-wide table, which the library points
 * at its default allocator (not the context's; eig.h): counted here by wrapping that table for
 * the two runs, so that its solve workspace is held to the same rule. */
static atomic_long g_ss_allocs;
static void *(*ss_malloc0)(size_t);
static void *(*ss_calloc0)(size_t, size_t);
static void *(*ss_realloc0)(void *, size_t);
static void *cnt_ss_malloc(size_t s)
{
    atomic_fetch_add(&g_ss_allocs, 1);
    return ss_malloc0(s);
}
static void *cnt_ss_calloc(size_t n, size_t s)
{
    atomic_fetch_add(&g_ss_allocs, 1);
    return ss_calloc0(n, s);
}
static void *cnt_ss_realloc(void *p, size_t s)
{
    atomic_fetch_add(&g_ss_allocs, 1);
    return ss_realloc0(p, s);
}

/* The Lanczos iteration allocates nothing: the same number of allocations from the context's
 * allocator (a counting tag allocator given through the hdd_error) and from CHOLMOD's table for
 * a run of few and one of many solves; every block of the context's comes back to it. */
static void test_no_allocation_in_iteration(void **state)
{
    (void)state;
    chain c = make_chain(2000);
    double lam[8], *X = malloc(c.n * 8 * sizeof *X);
    /* one solve first, so that the library has set CHOLMOD's table up (once per process) */
    assert_int_equal(hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, 0, 8, NULL, lam, X, c.n, NULL, NULL), HDD_OK);
    ss_malloc0 = SuiteSparse_config.malloc_func;
    ss_calloc0 = SuiteSparse_config.calloc_func;
    ss_realloc0 = SuiteSparse_config.realloc_func;
    SuiteSparse_config.malloc_func = cnt_ss_malloc;
    SuiteSparse_config.calloc_func = cnt_ss_calloc;
    SuiteSparse_config.realloc_func = cnt_ss_realloc;
    long counts[2], ss_counts[2];
    int iters[2];
    for (int run = 0; run < 2; run++) {
        hdd_eig_sparse_opts o;
        hdd_eig_sparse_opts_default(&o);
        o.tol = run ? 1e-14 : 1e-3;
        o.ncv = 17;
        hdd_eig_sparse_info info;
        tag_alloc t;
        tag_alloc_init(&t, (unsigned)(1 + run));
        hdd_error e;
        tag_alloc_context(&t, &e);
        atomic_store(&g_ss_allocs, 0);
        int rc = hdd_eig_sparse(c.n, c.cp, c.ri, c.kv, c.mv, 0, 8, &o, lam, X, c.n, &info, &e);
        counts[run] = atomic_load(&t.nalloc) + atomic_load(&t.nrealloc);
        ss_counts[run] = atomic_load(&g_ss_allocs);
        assert_int_equal(rc, HDD_OK);
        assert_true(counts[run] > 0);               /* the context's allocator is the one used ... */
        assert_int_equal(atomic_load(&t.live), 0); /* ... and gets every block back */
        iters[run] = info.nop;
    }
    SuiteSparse_config.malloc_func = ss_malloc0;
    SuiteSparse_config.calloc_func = ss_calloc0;
    SuiteSparse_config.realloc_func = ss_realloc0;
    assert_true(iters[1] > iters[0]);             /* more solves ... */
    assert_int_equal(counts[0], counts[1]);       /* ... and not one allocation more */
    assert_true(ss_counts[0] > 0);                /* CHOLMOD's table is the one its factor uses */
    assert_int_equal(ss_counts[0], ss_counts[1]); /* (its solve workspace included) */
    free(X);
    free_chain(&c);
}

/* The dense solver's workspace comes from the context's allocator and comes back to it. */
static void test_dense_context_allocator(void **state)
{
    (void)state;
    chain c = make_chain(60);
    size_t n = c.n;
    double *K = calloc(n * n, sizeof *K), *M = calloc(n * n, sizeof *M), lam[4], *X = malloc(n * 4 * sizeof *X);
    for (size_t j = 0; j < n; j++)
        for (size_t p = c.cp[j]; p < c.cp[j + 1]; p++) {
            K[j * n + c.ri[p]] = c.kv[p];
            M[j * n + c.ri[p]] = c.mv[p];
        }
    tag_alloc t;
    tag_alloc_init(&t, 5);
    hdd_error e;
    tag_alloc_context(&t, &e);
    assert_int_equal(hdd_eig_dense(n, K, M, n, 0, 4, lam, X, n, &e), HDD_OK);
    for (int k = 0; k < 4; k++) /* the closed form of the chain */
        assert_true(fabs(lam[k] - chain_lambda(&c, k + 1)) <= 1e-10 * chain_lambda(&c, k + 1));
    assert_true(atomic_load(&t.nalloc) >= 7);
    assert_int_equal(atomic_load(&t.live), 0);
    /* out of memory at every one of its requests: HDD_ENOMEM, nothing kept */
    for (long k = 1;; k++) {
        atomic_store(&t.fail_after, k);
        hdd_error_dismiss(&e);
        int rc = hdd_eig_dense(n, K, M, n, 0, 4, lam, X, n, &e);
        int consumed = atomic_load(&t.fail_after) == 0;
        atomic_store(&t.fail_after, 0);
        assert_int_equal(atomic_load(&t.live), 0);
        if (!consumed) {
            assert_int_equal(rc, HDD_OK);
            assert_true(k > 7);
            break;
        }
        assert_int_equal(rc, HDD_ENOMEM);
    }
    free(K);
    free(M);
    free(X);
    free_chain(&c);
}

/* Sparse solves in two threads at once: ARPACK keeps its iteration state in static (SAVE)
 * variables, so the library runs one ARPACK iteration at a time (eig_internal.h); without that
 * lock this test corrupts the heap or the eigenvalues within a few dozen solves. */
typedef struct solve_thread {
    const chain *c;
    const double *ref;
    int bad;
} solve_thread;

static void *solve_many(void *p)
{
    solve_thread *st = p;
    const chain *c = st->c;
    double lam[8], *X = malloc(c->n * 8 * sizeof *X);
    for (int r = 0; r < 100 && X; r++) {
        hdd_eig_sparse_opts o;
        hdd_eig_sparse_opts_default(&o);
        o.ncv = 17;
        if (hdd_eig_sparse(c->n, c->cp, c->ri, c->kv, c->mv, 0, 8, &o, lam, X, c->n, NULL, NULL) != HDD_OK) {
            st->bad++;
            continue;
        }
        for (int k = 0; k < 8; k++)
            if (fabs(lam[k] - st->ref[k]) > 1e-8 * st->ref[k]) {
                st->bad++;
                break;
            }
    }
    if (!X) st->bad = -1;
    free(X);
    return NULL;
}

static void test_sparse_threads(void **state)
{
    (void)state;
    chain c = make_chain(300);
    double ref[8];
    for (int k = 0; k < 8; k++) ref[k] = chain_lambda(&c, k + 1);
    solve_thread st[2] = {{&c, ref, 0}, {&c, ref, 0}};
    test_threads_run(2, solve_many, st, sizeof st[0]);
    assert_int_equal(st[0].bad, 0);
    assert_int_equal(st[1].bad, 0);
    free_chain(&c);
}

/* hdd_eig_symv (CHOLMOD's sdmult on the upper triangle) against the full symmetric product
 * written out, on a 5x5 matrix with an empty column and off-diagonal entries in both halves. */
static void test_symv(void **state)
{
    (void)state;
    enum { N = 5 };
    double full[N][N] = {{4, 1, 0, 2, 0}, {1, 3, 0, 0, -1}, {0, 0, 0, 0, 0}, {2, 0, 0, 5, 0.5}, {0, -1, 0, 0.5, 2}};
    size_t colptr[N + 1], rowind[N * N];
    double val[N * N];
    size_t q = 0;
    for (size_t j = 0; j < N; j++) {
        colptr[j] = q;
        for (size_t i = 0; i <= j; i++)
            if (full[i][j] != 0) {
                rowind[q] = i;
                val[q++] = full[i][j];
            }
    }
    colptr[N] = q;
    const double x[N] = {1, -2, 3, 0.5, 4};
    double y[N], want[N];
    for (size_t i = 0; i < N; i++) {
        want[i] = 0;
        for (size_t j = 0; j < N; j++) want[i] += full[i][j] * x[j];
    }
    hdd_eig_symv(N, colptr, rowind, val, x, y);
    for (size_t i = 0; i < N; i++) assert_true(fabs(y[i] - want[i]) <= 1e-15 * (1 + fabs(want[i])));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dense_against_dsygvd),
        cmocka_unit_test(test_dense_singular_mass),
        cmocka_unit_test(test_sparse_chain),
        cmocka_unit_test(test_no_allocation_in_iteration),
        cmocka_unit_test(test_dense_context_allocator),
        cmocka_unit_test(test_sparse_threads),
        cmocka_unit_test(test_symv),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
