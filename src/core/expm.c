/* expm.c: matrix exponential by scaling and squaring with Pade approximants, and the
 * block (Van Loan) forms for constant and harmonic forcing (see expm.h).
 *
 * Reference: N. J. Higham, "The scaling and squaring method for the matrix exponential
 * revisited", SIAM J. Matrix Anal. Appl. 26(4):1179-1193, 2005, Algorithm 2.3: the smallest
 * Pade degree m in {3, 5, 7, 9, 13} with ||A||_1 <= theta_m is used; otherwise A is scaled
 * by 2^-s so that ||A/2^s||_1 <= theta_13, r_13 is evaluated and squared s times. The
 * theta_m bound the backward error by the unit roundoff (Table 2.3 of the paper).
 * C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE Trans.
 * Automatic Control 23(3), 1978, for the block forms.
 */
#include "hddyn/expm.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

enum { NMAT = 9 };

struct hdd_expm_work {
    hdd_allocator alloc; /* the creating context's: every block below and the struct */
    size_t nmax;
    double *m[NMAT]; /* nmax*nmax each: scaled A, A2, A4, A6, U, V, T1, T2, augmented input */
    double *aug_out;
    lapack_int *ipiv;
};

int hdd_expm_work_create(size_t nmax, hdd_expm_work **out, hdd_error *err)
{
    *out = NULL;
    if (nmax == 0 || nmax > 4096) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "expm: bad workspace size %zu", nmax);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_expm_work *w = hdd_mem_calloc(a, 1, sizeof *w);
    if (!w) goto fail;
    w->alloc = *a;
    w->nmax = nmax;
    for (int i = 0; i < NMAT; i++) {
        w->m[i] = hdd_mem_calloc(a, nmax * nmax, sizeof(double));
        if (!w->m[i]) goto fail;
    }
    w->aug_out = hdd_mem_calloc(a, nmax * nmax, sizeof(double));
    w->ipiv = hdd_mem_calloc(a, nmax, sizeof(lapack_int));
    if (!w->aug_out || !w->ipiv) goto fail;
    *out = w;
    return HDD_OK;
fail:
    hdd_expm_work_free(w);
    return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "expm: out of memory");
}

void hdd_expm_work_free(hdd_expm_work *w)
{
    if (!w) return;
    const hdd_allocator a = w->alloc;
    for (int i = 0; i < NMAT; i++) hdd_mem_free(&a, w->m[i]);
    hdd_mem_free(&a, w->aug_out);
    hdd_mem_free(&a, w->ipiv);
    hdd_mem_free(&a, w);
}

/* C = A B, all n x n with leading dimension n. */
static void mul(int n, const double *A, const double *B, double *C)
{
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, A, n, B, n, 0.0, C, n);
}

static double norm1(size_t n, const double *A)
{
    double best = 0.0;
    for (size_t j = 0; j < n; j++) {
        double s = 0.0;
        for (size_t i = 0; i < n; i++) s += fabs(A[i + n * j]);
        if (s > best) best = s;
    }
    return best;
}

static const double theta[5] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                                2.097847961257068e0, 5.371920351148152e0};
static const int degree[5] = {3, 5, 7, 9, 13};
static const double b3[] = {120.0, 60.0, 12.0, 1.0};
static const double b5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double b7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
static const double b9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                            2162160.0,     110880.0,     3960.0,       90.0,        1.0};
static const double b13[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
                             129060195264000.0,   10559470521600.0,    670442572800.0,     33522128640.0,
                             1323241920.0,        40840800.0,          960960.0,           16380.0,
                             182.0,               1.0};

/* exp of the n x n matrix X (leading dimension n) into E (leading dimension n), in w. */
static int expm_dense(hdd_expm_work *w, int n, const double *X, double *E, hdd_error *err)
{
    size_t nn = (size_t)n * (size_t)n;
    double *A = w->m[0], *A2 = w->m[1], *A4 = w->m[2], *A6 = w->m[3], *U = w->m[4], *V = w->m[5];
    double *T1 = w->m[6], *T2 = w->m[7];
    if (!hdd_all_finite(X, nn)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "expm: matrix is not finite");
    memcpy(A, X, nn * sizeof *A);
    double nrm = norm1((size_t)n, A);
    int s = 0, mi = 4;
    for (int i = 0; i < 4; i++)
        if (nrm <= theta[i]) {
            mi = i;
            break;
        }
    if (mi == 4 && nrm > theta[4]) {
        s = (int)ceil(log2(nrm / theta[4]));
        if (s < 0) s = 0;
        double scale = ldexp(1.0, -s);
        for (size_t i = 0; i < nn; i++) A[i] *= scale;
    }
    int m = degree[mi];
    const double *b = mi == 0 ? b3 : mi == 1 ? b5 : mi == 2 ? b7 : mi == 3 ? b9 : b13;
    mul(n, A, A, A2);
    if (m >= 5) mul(n, A2, A2, A4);
    if (m >= 7) mul(n, A4, A2, A6);
    if (m <= 9) {
        /* U = A * sum_{j odd} b_j A^{j-1}, V = sum_{j even} b_j A^j; powers up to A^8 */
        double *A8 = T2;
        if (m == 9) mul(n, A6, A2, A8);
        memset(T1, 0, nn * sizeof *T1);
        memset(V, 0, nn * sizeof *V);
        const double *pw[5] = {NULL, A2, A4, A6, A8};
        for (int k = 0; 2 * k <= m; k++) {
            for (size_t i = 0; i < nn; i++) {
                if (k == 0) {
                    if (i % (size_t)(n + 1) == 0) {
                        T1[i] += b[1];
                        V[i] += b[0];
                    }
                } else {
                    if (2 * k + 1 <= m) T1[i] += b[2 * k + 1] * pw[k][i];
                    V[i] += b[2 * k] * pw[k][i];
                }
            }
        }
        mul(n, A, T1, U);
    } else {
        /* Higham (2005), eq (2.11)-(2.12) for degree 13 */
        for (size_t i = 0; i < nn; i++) T1[i] = b[13] * A6[i] + b[11] * A4[i] + b[9] * A2[i];
        mul(n, A6, T1, T2);
        for (size_t i = 0; i < nn; i++) T2[i] += b[7] * A6[i] + b[5] * A4[i] + b[3] * A2[i];
        for (size_t i = 0; i < nn; i += (size_t)(n + 1)) T2[i] += b[1];
        mul(n, A, T2, U);
        for (size_t i = 0; i < nn; i++) T1[i] = b[12] * A6[i] + b[10] * A4[i] + b[8] * A2[i];
        mul(n, A6, T1, V);
        for (size_t i = 0; i < nn; i++) V[i] += b[6] * A6[i] + b[4] * A4[i] + b[2] * A2[i];
        for (size_t i = 0; i < nn; i += (size_t)(n + 1)) V[i] += b[0];
    }
    /* (V - U) E = (V + U) */
    for (size_t i = 0; i < nn; i++) {
        T1[i] = V[i] - U[i];
        E[i] = V[i] + U[i];
    }
    /* the _work interface neither allocates nor scans the input for NaN */
    lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, T1, n, w->ipiv, E, n);
    if (info > 0) return hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "expm: Pade denominator is singular");
    if (info < 0) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "expm: dgesv argument %d", -info);
    for (int k = 0; k < s; k++) {
        mul(n, E, E, T1);
        memcpy(E, T1, nn * sizeof *E);
    }
    if (!hdd_all_finite(E, nn)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "expm: result overflows");
    return HDD_OK;
}

int hdd_expm(hdd_expm_work *w, size_t n, const double *A, size_t lda, double t, double *E, size_t lde,
             hdd_error *err)
{
    if (!w || n == 0 || n > w->nmax || lda < n || lde < n)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "expm: bad dimensions (n %zu, workspace %zu)", n,
                             w ? w->nmax : 0);
    double *X = w->m[8], *Y = w->aug_out;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) X[i + n * j] = A[i + lda * j] * t;
    int rc = expm_dense(w, (int)n, X, Y, err);
    if (rc) return rc;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) E[i + lde * j] = Y[i + n * j];
    return HDD_OK;
}

int hdd_expm_block(hdd_expm_work *w, size_t n, size_t m, const double *A, size_t lda, const double *B,
                   size_t ldb, const double *S, size_t lds, double t, double *Phi, size_t ldphi, double *G,
                   size_t ldg, hdd_error *err)
{
    size_t N = n + m;
    if (!w || n == 0 || m == 0 || N > w->nmax || lda < n || ldb < n || lds < m || ldphi < n || ldg < n)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "expm: bad block dimensions (n %zu, m %zu, workspace %zu)",
                             n, m, w ? w->nmax : 0);
    double *X = w->m[8], *Y = w->aug_out;
    memset(X, 0, N * N * sizeof *X);
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) X[i + N * j] = A[i + lda * j] * t;
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < n; i++) X[i + N * (n + j)] = B[i + ldb * j] * t;
    if (S)
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < m; i++) X[n + i + N * (n + j)] = S[i + lds * j] * t;
    int rc = expm_dense(w, (int)N, X, Y, err);
    if (rc) return rc;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) Phi[i + ldphi * j] = Y[i + N * j];
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < n; i++) G[i + ldg * j] = Y[i + N * (n + j)];
    return HDD_OK;
}

int hdd_expm_const(hdd_expm_work *w, size_t n, const double *A, size_t lda, double t, double *Phi, size_t ldphi,
                   double *Gamma, size_t ldg, hdd_error *err)
{
    if (!w || n == 0 || 2 * n > w->nmax)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "expm: workspace too small for the constant-forcing form");
    /* B = I, held in scratch matrix m[7]: hdd_expm_block copies it into the augmented
     * matrix before expm_dense reuses m[7]. */
    double *Id = w->m[7];
    memset(Id, 0, n * n * sizeof *Id);
    for (size_t i = 0; i < n; i++) Id[i + n * i] = 1.0;
    return hdd_expm_block(w, n, n, A, lda, Id, n, NULL, n, t, Phi, ldphi, Gamma, ldg, err);
}

int hdd_expm_harmonic(hdd_expm_work *w, size_t n, const double *A, size_t lda, const double *B, size_t ldb,
                      double omega, double t, double *Phi, size_t ldphi, double *G, size_t ldg, hdd_error *err)
{
    /* u = (sin(omega s + th), cos(omega s + th)): u' = S u with S = [[0, omega], [-omega, 0]]
     * (column-major {0, -omega, omega, 0}). */
    const double S[4] = {0.0, -omega, omega, 0.0};
    return hdd_expm_block(w, n, 2, A, lda, B, ldb, S, 2, t, Phi, ldphi, G, ldg, err);
}
