/* controller.c: the controller as a chain of discrete SISO blocks, each a small state space
 * tagged with its rate. A block given as a transfer function in z^-1 is realised in the
 * transposed direct form II (observer canonical form; Oppenheim and Schafer, Discrete-Time
 * Signal Processing, 3rd ed., sec. 6.5):
 *     out = x_1 + b_0 e,   x_i <- x_{i+1} + (b_i - a_i b_0) e - a_i x_1  (x_{n+1} = 0),
 * and keeps its coefficients. Block stability from the eigenvalues of A (LAPACK dgeev). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lapacke.h>

#include "hddyn/servo.h"

/* A pole counts as on the unit circle (a marginal pole such as an integrator's) within this
 * distance of modulus 1; dgeev's eigenvalues of the small companion matrices are accurate to a
 * few ulps of |A|, far below it. */
#define HDD_SERVO_MARGINAL_TOL 1e-9

static void block_free(const hdd_allocator *a, hdd_servo_block *b)
{
    HDD_MEM_FREE_ALL(a, b->A, b->B, b->C, b->num, b->den);
    memset(b, 0, sizeof *b);
}

void hdd_servo_controller_clear(hdd_servo_controller *c)
{
    if (!c) return;
    for (size_t i = 0; i < c->nblocks; i++) block_free(&c->alloc, &c->blocks[i]);
    hdd_mem_free(&c->alloc, c->blocks);
    c->blocks = NULL;
    c->nblocks = 0;
    memset(&c->alloc, 0, sizeof c->alloc);
}

static int push_block(hdd_servo_controller *c, const char *name, hdd_servo_rate rate, size_t n, hdd_servo_block **out,
                      hdd_error *err)
{
    if (c->nblocks >= HDD_SERVO_MAX_BLOCKS)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "more than %d controller blocks", HDD_SERVO_MAX_BLOCKS);
    if (n > HDD_SERVO_MAX_ORDER)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "block %s has order %zu; at most %d", name, n,
                             HDD_SERVO_MAX_ORDER);
    /* the first block takes the allocator of the call's context; later ones grow the chain
     * through the allocator it records */
    if (!c->blocks) c->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &c->alloc;
    hdd_servo_block *nb = hdd_mem_realloc(a, c->blocks, (c->nblocks + 1) * sizeof *nb);
    if (!nb) return hdd_error_nomem(err);
    c->blocks = nb;
    hdd_servo_block *b = &nb[c->nblocks];
    memset(b, 0, sizeof *b);
    snprintf(b->name, sizeof b->name, "%s", name);
    b->rate = rate;
    b->n = n;
    size_t nn = n ? n : 1;
    b->A = hdd_mem_calloc(a, nn * nn, sizeof(double));
    b->B = hdd_mem_calloc(a, nn, sizeof(double));
    b->C = hdd_mem_calloc(a, nn, sizeof(double));
    if (!b->A || !b->B || !b->C) {
        block_free(a, b);
        return hdd_error_nomem(err);
    }
    c->nblocks++;
    *out = b;
    return HDD_OK;
}

int hdd_servo_controller_add_tf(hdd_servo_controller *c, const char *name, hdd_servo_rate rate, const double *num,
                                size_t nb, const double *den, size_t na, hdd_error *err)
{
    if (nb < 1 || na < 1 || !hdd_all_finite(num, nb) || !hdd_all_finite(den, na))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "block %s: the transfer function needs finite coefficients",
                             name);
    if (den[0] == 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "block %s: the denominator's first coefficient (of z^0) is 0: not causal", name);
    size_t len = nb > na ? nb : na;
    double bb[HDD_SERVO_MAX_ORDER + 1] = {0}, aa[HDD_SERVO_MAX_ORDER + 1] = {0};
    if (len > HDD_SERVO_MAX_ORDER + 1)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "block %s has order %zu; at most %d", name, len - 1,
                             HDD_SERVO_MAX_ORDER);
    for (size_t i = 0; i < nb; i++) bb[i] = num[i] / den[0];
    for (size_t i = 0; i < na; i++) aa[i] = den[i] / den[0];
    size_t n = len - 1;
    while (n > 0 && bb[n] == 0 && aa[n] == 0) n--;
    hdd_servo_block *b;
    int rc = push_block(c, name, rate, n, &b, err);
    if (rc) return rc;
    b->num = hdd_mem_malloc(&c->alloc, (n + 1) * sizeof(double));
    b->den = hdd_mem_malloc(&c->alloc, (n + 1) * sizeof(double));
    if (!b->num || !b->den) {
        block_free(&c->alloc, b);
        c->nblocks--;
        return hdd_error_nomem(err);
    }
    memcpy(b->num, bb, (n + 1) * sizeof(double));
    memcpy(b->den, aa, (n + 1) * sizeof(double));
    b->nnum = b->nden = n + 1;
    b->D = bb[0];
    for (size_t i = 0; i < n; i++) {
        b->A[i] = -aa[i + 1];                     /* first column */
        if (i + 1 < n) b->A[i + (i + 1) * n] = 1; /* superdiagonal */
        b->B[i] = bb[i + 1] - aa[i + 1] * bb[0];
    }
    if (n) b->C[0] = 1;
    return HDD_OK;
}

int hdd_servo_controller_add_ss(hdd_servo_controller *c, const char *name, hdd_servo_rate rate, size_t n,
                                const double *A, const double *B, const double *C, double D, hdd_error *err)
{
    if ((n && (!hdd_all_finite(A, n * n) || !hdd_all_finite(B, n) || !hdd_all_finite(C, n))) || !isfinite(D))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "block %s: the state space needs finite entries", name);
    hdd_servo_block *b;
    int rc = push_block(c, name, rate, n, &b, err);
    if (rc) return rc;
    if (n) {
        memcpy(b->A, A, n * n * sizeof(double));
        memcpy(b->B, B, n * sizeof(double));
        memcpy(b->C, C, n * sizeof(double));
    }
    b->D = D;
    return HDD_OK;
}

int hdd_servo_controller_validate(const hdd_servo_controller *c, int allow_marginal, hdd_error *err)
{
    if (c->nblocks == 0) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the controller has no blocks");
    if (c->multirate < 1 || c->multirate > HDD_SERVO_MAX_MULTIRATE)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "multirate factor %u must be 1..%d", c->multirate,
                             HDD_SERVO_MAX_MULTIRATE);
    int seen_fast = 0;
    for (size_t k = 0; k < c->nblocks; k++) {
        const hdd_servo_block *b = &c->blocks[k];
        if (b->rate == HDD_SERVO_FAST) seen_fast = 1;
        else if (seen_fast)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                 "block %s runs at the slow rate Ts after a fast block: every slow block must come "
                                 "before every fast one",
                                 b->name);
        if (b->n == 0) continue;
        double A[HDD_SERVO_MAX_ORDER * HDD_SERVO_MAX_ORDER], wr[HDD_SERVO_MAX_ORDER], wi[HDD_SERVO_MAX_ORDER];
        memcpy(A, b->A, b->n * b->n * sizeof(double));
        lapack_int n = (lapack_int)b->n;
        lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, A, n, wr, wi, NULL, 1, NULL, 1);
        if (info) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "block %s: dgeev failed (%d)", b->name, (int)info);
        for (size_t i = 0; i < b->n; i++) {
            double r = hypot(wr[i], wi[i]);
            double lim = allow_marginal ? 1.0 + HDD_SERVO_MARGINAL_TOL : 1.0 - HDD_SERVO_MARGINAL_TOL;
            if (r > lim)
                return hdd_error_set(err, HDD_EUNSTABLE, NULL, 0,
                                     "controller block %s is unstable: pole %.6g%+.6gi, |z| = %.9g > 1", b->name,
                                     wr[i], wi[i], r);
        }
    }
    return HDD_OK;
}

void hdd_servo_block_freqresp(const hdd_servo_block *b, double theta, double *re, double *im)
{
    double complex z = cexp(I * theta);
    double complex h;
    if (b->nnum) {
        double complex zi = 1.0 / z, p = 1, nu = 0, de = 0;
        for (size_t i = 0; i < b->nnum; i++) {
            nu += b->num[i] * p;
            de += b->den[i] * p;
            p *= zi;
        }
        h = nu / de;
    } else if (b->n == 0) {
        h = b->D;
    } else {
        /* C (zI - A)^-1 B + D by Gaussian elimination with partial pivoting */
        size_t n = b->n;
        double complex M[HDD_SERVO_MAX_ORDER * HDD_SERVO_MAX_ORDER], v[HDD_SERVO_MAX_ORDER];
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) M[i + j * n] = (i == j ? z : 0) - b->A[i + j * n];
        for (size_t i = 0; i < n; i++) v[i] = b->B[i];
        for (size_t k = 0; k < n; k++) {
            size_t p = k;
            for (size_t i = k + 1; i < n; i++)
                if (cabs(M[i + k * n]) > cabs(M[p + k * n])) p = i;
            if (p != k) {
                for (size_t j = 0; j < n; j++) {
                    double complex t = M[k + j * n];
                    M[k + j * n] = M[p + j * n];
                    M[p + j * n] = t;
                }
                double complex t = v[k];
                v[k] = v[p];
                v[p] = t;
            }
            for (size_t i = k + 1; i < n; i++) {
                double complex f = M[i + k * n] / M[k + k * n];
                for (size_t j = k; j < n; j++) M[i + j * n] -= f * M[k + j * n];
                v[i] -= f * v[k];
            }
        }
        for (size_t k = n; k-- > 0;) {
            for (size_t j = k + 1; j < n; j++) v[k] -= M[k + j * n] * v[j];
            v[k] /= M[k + k * n];
        }
        h = b->D;
        for (size_t i = 0; i < n; i++) h += b->C[i] * v[i];
    }
    *re = creal(h);
    *im = cimag(h);
}
