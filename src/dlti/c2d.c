/* c2d.c: exact zero-order-hold equivalent of a continuous state space whose input is delayed
 * by a time that need not be a multiple of the sample time (the "modified z-transform" case of
 * Franklin, Powell and Workman, Digital Control of Dynamic Systems, 3rd ed., section 4.3.4;
 * Astrom and Wittenmark, Computer-Controlled Systems, 3rd ed., section 2.3, eqs. 2.11-2.13).
 *
 * With delay = d T + f, 0 <= f < T, and the input held over each sample, the delayed input on
 * [kT, kT + f) is u[k-d-1] and on [kT + f, (k+1)T) it is u[k-d], so
 *     x[k+1] = e^{AT} x[k] + G0 u[k-d] + G1 u[k-d-1],
 *     G0 = Gamma(T - f) B,  G1 = e^{A(T - f)} Gamma(f) B,  Gamma(t) = int_0^t e^{As} ds,
 * and y[k] = C x[k] + D u[k-d-(f>0)]. The past inputs u[k-1] .. u[k-L], L = d + (f > 0), are
 * shift-register states after x. e^{At} and Gamma(t) B come from the exponential of the
 * augmented [[A, B], [0, 0]] t (Van Loan 1978, expm.h). */
#include "hddyn/dlti.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "hddyn/expm.h"

int hdd_dlti_c2d_zoh(const hdd_dlti *gc, double ts, double delay, hdd_dlti **out, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    *out = NULL;
    if (!gc || gc->ts != 0.0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "c2d: the system to discretise must be continuous (ts = 0)");
    if (!(ts > 0) || !isfinite(ts) || !(delay >= 0) || !isfinite(delay))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "c2d: bad sample time %g s or delay %g s", ts, delay);
    size_t n = gc->n, m = gc->m, p = gc->p;
    if (!hdd_all_finite(gc->A, n * n) || !hdd_all_finite(gc->B, n * m) || !hdd_all_finite(gc->C, p * n) ||
        !hdd_all_finite(gc->D, p * m))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "c2d: system matrix not finite");
    /* delay = d ts + f; a delay within 1e-12 ts of a whole number of samples is taken as whole */
    double q = delay / ts;
    double dr = floor(q + 1e-12);
    if (dr > 1e6) return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "c2d: delay of %g samples too long", q);
    size_t d = (size_t)dr;
    double f = delay - dr * ts;
    if (f < 1e-12 * ts) f = 0.0;
    size_t L = d + (f > 0 ? 1 : 0);
    size_t N = n + m * L;

    hdd_expm_work *w = NULL;
    double *Phi = NULL, *G0 = NULL, *G1 = NULL, *Eh = NULL, *Gf = NULL, *Mb = NULL, *E = NULL, *sc = NULL;
    int rc = hdd_dlti_create(N, m, p, ts, out, err);
    if (rc) return rc;
    hdd_dlti *g = *out;
    if (n > 0) {
        size_t M = n + m;
        rc = hdd_expm_work_create(M, &w, err);
        if (rc) goto fail;
        Phi = hdd_mem_calloc(al, n * n, sizeof *Phi);
        G0 = hdd_mem_calloc(al, n * m, sizeof *G0);
        G1 = hdd_mem_calloc(al, n * m, sizeof *G1);
        Eh = hdd_mem_calloc(al, n * n, sizeof *Eh);
        Gf = hdd_mem_calloc(al, n * m, sizeof *Gf);
        Mb = hdd_mem_calloc(al, M * M, sizeof *Mb);
        E = hdd_mem_calloc(al, M * M, sizeof *E);
        sc = hdd_mem_calloc(al, M, sizeof *sc);
        if (!Phi || !G0 || !G1 || !Eh || !Gf || !Mb || !E || !sc) {
            rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "c2d: out of memory");
            goto fail;
        }
        /* Mb = S^-1 [[A, B], [0, 0]] S with S diagonal (powers of 2, LAPACK dgebal 'S'): mechanical
         * modes in SI units mix entries of 1 and w^2 ~ 1e10, and the exponential of the balanced
         * matrix is far more accurate; exp(M t) = S exp(Mb t) S^-1 exactly. */
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                Mb[i + M * j] = gc->A[i + n * j];
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < n; i++)
                Mb[i + M * (n + j)] = gc->B[i + n * j];
        lapack_int ilo, ihi;
        if (LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', (lapack_int)M, Mb, (lapack_int)M, &ilo, &ihi, sc) != 0) {
            rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "c2d: balancing failed");
            goto fail;
        }
        /* t = ts: Phi (and G0 = Gamma(ts) B without fractional delay); t = ts - f: e^{A(ts-f)} and
         * G0 = Gamma(ts - f) B; t = f: Gamma(f) B, G1 = e^{A(ts-f)} Gamma(f) B */
        double tl[3] = {ts, ts - f, f};
        double *dst_e[3] = {Phi, Eh, NULL}, *dst_g[3] = {f > 0 ? NULL : G0, G0, Gf};
        for (int c = 0; c < (f > 0 ? 3 : 1); c++) {
            rc = hdd_expm(w, M, Mb, M, tl[c], E, M, err);
            if (rc) goto fail;
            /* unscale: exp(M t)_ij = E_ij s_i / s_j */
            if (dst_e[c])
                for (size_t j = 0; j < n; j++)
                    for (size_t i = 0; i < n; i++)
                        dst_e[c][i + n * j] = E[i + M * j] * sc[i] / sc[j];
            if (dst_g[c])
                for (size_t j = 0; j < m; j++)
                    for (size_t i = 0; i < n; i++)
                        dst_g[c][i + n * j] = E[i + M * (n + j)] * sc[i] / sc[n + j];
        }
        if (f > 0) {
            const int in = (int)n, im = (int)m;
            cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, in, im, in, 1.0, Eh, in, Gf, in, 0.0, G1, in);
        }
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                g->A[i + N * j] = Phi[i + n * j];
    }
    /* where the two input terms enter: column block of u[k-s] is the input itself for s = 0,
     * shift-register block s (states n + m (s-1) ..) for s >= 1 */
    const double *Gs[2] = {G0, G1};
    size_t lag[2] = {d, d + 1};
    for (int t = 0; t < (f > 0 ? 2 : 1); t++) {
        if (n == 0) break;
        const double *Gt = Gs[t];
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < n; i++) {
                if (lag[t] == 0)
                    g->B[i + N * j] = Gt[i + n * j];
                else
                    g->A[i + N * (n + m * (lag[t] - 1) + j)] = Gt[i + n * j];
            }
    }
    /* shift register: block 1 <- u[k], block s+1 <- block s */
    for (size_t s = 0; s < L; s++)
        for (size_t j = 0; j < m; j++) {
            size_t row = n + m * s + j;
            if (s == 0)
                g->B[row + N * j] = 1.0;
            else
                g->A[row + N * (n + m * (s - 1) + j)] = 1.0;
        }
    /* output: C x plus D times the delayed input at the sample instant, u[k-L] */
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < p; i++)
            g->C[i + p * j] = gc->C[i + p * j];
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < p; i++) {
            if (L == 0)
                g->D[i + p * j] = gc->D[i + p * j];
            else
                g->C[i + p * (n + m * (L - 1) + j)] = gc->D[i + p * j];
        }
    rc = HDD_OK;
fail:
    hdd_expm_work_free(w);
    HDD_MEM_FREE_ALL(al, Phi, G0, G1, Eh, Gf, Mb, E, sc);
    if (rc) {
        hdd_dlti_free(*out);
        *out = NULL;
    }
    return rc;
}
