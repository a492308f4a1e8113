/* modes.c: natural frequencies and mass-normalised mode shapes of a spindle chain by
 * LAPACK's generalised symmetric-definite eigensolver dsygvd (K x = w^2 M x, itype 1), with
 * the residual and M-orthonormality of the result measured, not assumed. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "hddyn/rotor.h"

void hdd_rotor_modes_free(hdd_rotor_modes *modes)
{
    if (!modes) return;
    const hdd_allocator a = modes->alloc;
    HDD_MEM_FREE_ALL(&a, modes->omega, modes->freq_hz, modes->shapes, modes);
}

int hdd_rotor_modes_solve(const hdd_rotor_model *m, hdd_rotor_chain chain, hdd_rotor_modes **result, hdd_error *err)
{
    *result = NULL;
    int rc = hdd_rotor_model_validate(m, err);
    if (rc) return rc;
    /* the result and the call's temporaries from err's allocator (the work matrix A becomes the shapes) */
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rotor_modes *out = hdd_mem_calloc(a, 1, sizeof *out);
    if (!out) return hdd_error_nomem(err);
    out->alloc = *a;
    size_t n = m->n;
    double *M = hdd_mem_malloc(a, n * n * sizeof(double)), *K = hdd_mem_malloc(a, n * n * sizeof(double));
    double *A = hdd_mem_malloc(a, n * n * sizeof(double)), *B = hdd_mem_malloc(a, n * n * sizeof(double));
    double *w = hdd_mem_malloc(a, n * sizeof(double));
    out->omega = hdd_mem_malloc(a, n * sizeof(double));
    out->freq_hz = hdd_mem_malloc(a, n * sizeof(double));
    if (!M || !K || !A || !B || !w || !out->omega || !out->freq_hz) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    hdd_rotor_assemble(m, chain, M, K);
    memcpy(A, K, n * n * sizeof(double));
    memcpy(B, M, n * n * sizeof(double));
    lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)n, A, (lapack_int)n, B,
                                     (lapack_int)n, w);
    if (info != 0) {
        rc = hdd_error_set(err, info > (lapack_int)n ? HDD_ESINGULAR : HDD_ELAPACK, NULL, 0,
                           "dsygvd failed (info %d): %s", (int)info,
                           info > (lapack_int)n ? "mass matrix is not positive definite" : "no convergence");
        goto fail;
    }
    const double two_pi = 2.0 * acos(-1.0);
    for (size_t j = 0; j < n; j++) {
        if (!(w[j] > 0) || !isfinite(w[j])) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "mode %zu has eigenvalue %g: the %s chain is not restrained (stiffness singular)", j + 1,
                               w[j], chain == HDD_ROTOR_WHIRL ? "whirl" : "torsion");
            goto fail;
        }
        out->omega[j] = sqrt(w[j]);
        out->freq_hz[j] = out->omega[j] / two_pi;
        /* sign: largest-magnitude component positive (first one on ties) */
        double *x = A + n * j;
        size_t imax = 0;
        for (size_t i = 1; i < n; i++)
            if (fabs(x[i]) > fabs(x[imax]) * (1 + 1e-12)) imax = i;
        if (x[imax] < 0)
            for (size_t i = 0; i < n; i++) x[i] = -x[i];
    }
    /* residual and orthonormality */
    double knorm = 0;
    for (size_t i = 0; i < n; i++) {
        double s = 0;
        for (size_t c = 0; c < n; c++) s += fabs(K[i + n * c]);
        if (s > knorm) knorm = s;
    }
    double res = 0, orth = 0;
    for (size_t j = 0; j < n; j++) {
        const double *x = A + n * j;
        double xn = 0, r = 0;
        for (size_t i = 0; i < n; i++) xn = fmax(xn, fabs(x[i]));
        for (size_t i = 0; i < n; i++) {
            double kx = 0, mx = 0;
            for (size_t c = 0; c < n; c++) {
                kx += K[i + n * c] * x[c];
                mx += M[i + n * c] * x[c];
            }
            r = fmax(r, fabs(kx - w[j] * mx));
        }
        res = fmax(res, r / (knorm * xn));
        for (size_t l = 0; l < n; l++) {
            const double *y = A + n * l;
            double s = 0;
            for (size_t i = 0; i < n; i++)
                for (size_t c = 0; c < n; c++) s += x[i] * M[i + n * c] * y[c];
            orth = fmax(orth, fabs(s - (j == l ? 1.0 : 0.0)));
        }
    }
    out->residual = res;
    out->orth_error = orth;
    out->n = n;
    out->shapes = A;
    A = NULL;
    rc = HDD_OK;
fail:
    HDD_MEM_FREE_ALL(a, M, K, A, B, w);
    if (rc)
        hdd_rotor_modes_free(out);
    else
        *result = out;
    return rc;
}
