/* plscf.c: poles of the polyreference least-squares complex frequency-domain estimator
 * (pLSCF / PolyMAX; Guillaume et al., IMAC 2003; Peeters et al., Shock and Vibration 11,
 * 2004), for every model order of a range, with the stabilisation labels.
 *
 * Right matrix-fraction model per output o (row of l outputs x m references):
 *     H_o(w) ~ [sum_r z^r beta_{o,r}] [sum_r z^r alpha_r]^{-1},  z = exp(i w dt), dt = 1/(2 f_max),
 * real coefficients, linearised equation error weighted by W_o = 1 / rms|H_o|. The numerator
 * coefficients are eliminated from the normal equations (the papers' reduced equations):
 *     M = sum_o W_o^2 (T_o - S_o^T R^{-1} S_o),   M [alpha_0; ..; alpha_n] = 0,  alpha_n = I,
 * where R (Toeplitz in r - s), S_o and T_o (Toeplitz blocks) come from the sums
 *     rho(d) = Re sum_k z_k^d,  sigma_oj(d) = Re sum_k z_k^d H_oj,  tau_ij(d) = Re sum_k z_k^d G_ij(k),
 * G_ij(k) = sum_o W_o^2 conj(H_oi) H_oj, computed once for the highest order by two matrix
 * products. The orders are nested: with R = L L^T for the highest order, the leading block of L
 * is the Cholesky factor for every lower order, so Q_o = L^{-1} S_o is formed once and
 * S_o^T R^{-1} S_o of order n is the sum over rows i <= n of Q_o's outer products, accumulated
 * order by order (docs/theory.md 9.4). The poles of order n are the eigenvalues of the block
 * companion matrix of sum_r z^r alpha_r^T, whose eigenvectors carry the participation factors;
 * lambda = ln(z) / dt. */
#include <cblas.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "ema_internal.h"

static double cpu_seconds(void)
{
    return (double)clock() / CLOCKS_PER_SEC;
}

/* The workspace (in doubles) that LAPACK's queries ask for at nm unknowns: dgelsy of the
 * rank-deficient fallback (*ls) and dgeev of the companion (*ev), the sizes LAPACKE's high-level
 * calls would take from malloc. The arrays are the caller's (the queries read none of them). */
static lapack_int order_lwork(size_t nm, size_t m, double *Mc, double *Xc, lapack_int *jpvt, double *C, double *wr,
                              double *wi, double *VR, lapack_int *ls, lapack_int *ev)
{
    double q[2] = {0, 0};
    lapack_int rank, n = (lapack_int)nm;
    lapack_int info =
        LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, n, n, (lapack_int)m, Mc, n, Xc, n, jpvt, HDD_EMA_RCOND, &rank, q, -1);
    if (info == 0) info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, C, n, wr, wi, NULL, 1, VR, n, q + 1, -1);
    *ls = (lapack_int)q[0];
    *ev = (lapack_int)q[1];
    return info;
}

int hdd_ema_poles(const hdd_frf_set *f, size_t k0, size_t nf, const hdd_ema_options *o, hdd_ema_result *r,
                  hdd_error *err)
{
    const double t_start = cpu_seconds();
    const size_t l = f->nresp, m = f->nref, N = o->order_max, K = (N + 1) * m, D = 2 * N + 1;
    const double fmax = f->freq_hz[k0 + nf - 1], dt = 1.0 / (2.0 * fmax), twopi = 2.0 * acos(-1.0);
    int rc = 0;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the temporaries; the poles are r's */
    double complex *Zp = hdd_mem_malloc(ta, nf * D * sizeof(double complex));
    double complex *sig = hdd_mem_malloc(ta, D * l * m * sizeof(double complex));
    double complex *G = hdd_mem_malloc(ta, nf * m * m * sizeof(double complex));
    double complex *tau = hdd_mem_malloc(ta, D * m * m * sizeof(double complex));
    double *w2 = hdd_mem_malloc(ta, l * sizeof(double)), *gw = hdd_mem_malloc(ta, nf * sizeof(double));
    double complex *Hw = hdd_mem_malloc(ta, nf * l * m * sizeof(double complex));
    double *R = hdd_mem_malloc(ta, (N + 1) * (N + 1) * sizeof(double));
    double *Q = hdd_mem_malloc(ta, (N + 1) * K * l * sizeof(double));
    double *T = hdd_mem_malloc(ta, K * K * sizeof(double)), *P = hdd_mem_calloc(ta, K * K, sizeof(double));
    double *Rn = hdd_mem_malloc(ta, l * K * sizeof(double));
    double *M = hdd_mem_malloc(ta, K * K * sizeof(double)), *X = hdd_mem_malloc(ta, K * m * sizeof(double));
    double *C = hdd_mem_malloc(ta, N * m * N * m * sizeof(double)),
           *VR = hdd_mem_malloc(ta, N * m * N * m * sizeof(double));
    double *wr = hdd_mem_malloc(ta, N * m * sizeof(double)), *wi = hdd_mem_malloc(ta, N * m * sizeof(double));
    double *Mc = hdd_mem_malloc(ta, N * m * N * m * sizeof(double)),
           *Xc = hdd_mem_malloc(ta, N * m * m * sizeof(double));
    lapack_int *jpvt = hdd_mem_malloc(ta, N * m * sizeof(lapack_int));
    double *work = NULL; /* dgelsy's and dgeev's, the largest any order's query asks for */
    size_t cap = 0;
    if (!Zp || !sig || !G || !tau || !w2 || !gw || !Hw || !R || !Q || !T || !P || !Rn || !M || !X || !C || !VR || !wr ||
        !wi || !Mc || !Xc || !jpvt) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    {
        lapack_int lw = 1, ls, ev;
        for (size_t n = o->order_min > 1 ? o->order_min : 1; n <= N; n++) {
            if ((n - o->order_min) % o->order_step) continue;
            if (order_lwork(n * m, m, Mc, Xc, jpvt, C, wr, wi, VR, &ls, &ev) != 0) {
                rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "pLSCF: LAPACK's workspace query of order %zu failed", n);
                goto done;
            }
            if (ls > lw) lw = ls;
            if (ev > lw) lw = ev;
        }
        if (!(work = hdd_mem_malloc(ta, (size_t)lw * sizeof(double)))) {
            rc = hdd_error_nomem(err);
            goto done;
        }
    }
    /* weights and powers of z */
    for (size_t q = 0; q < l; q++) {
        double s = 0;
        for (size_t j = 0; j < m; j++)
            for (size_t k = 0; k < nf; k++) {
                double complex h = f->H[k0 + k + f->nf * (q + l * j)];
                s += creal(h * conj(h));
            }
        s /= (double)(nf * m);
        if (!(s > 0)) {
            char a[64];
            hdd_frf_set_label(f, 0, q, a, sizeof a);
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "the FRFs of response %s are zero in the band", a);
            goto done;
        }
        w2[q] = 1.0 / s;
    }
    /* line weights g_k, common to all outputs (so R stays common): 1 / mean_o W_o^2 |H_o(k)|^2
     * makes every line count alike instead of the largest receptances (docs/theory.md 9.4) */
    for (size_t k = 0; k < nf; k++) {
        double s = 0;
        for (size_t q = 0; q < l; q++)
            for (size_t j = 0; j < m; j++) {
                double complex h = f->H[k0 + k + f->nf * (q + l * j)];
                s += w2[q] * creal(h * conj(h));
            }
        s /= (double)(l * m);
        gw[k] = o->line_weighting && s > 0 ? 1.0 / s : 1.0;
        for (size_t c = 0; c < l * m; c++)
            Hw[k + nf * c] = gw[k] * f->H[k0 + k + f->nf * c];
    }
    for (size_t d = 0; d < D; d++) {
        double e = (double)d - (double)N;
        for (size_t k = 0; k < nf; k++)
            Zp[k + nf * d] = cexp(I * twopi * f->freq_hz[k0 + k] * dt * e);
    }
    /* sigma = Zp^T H (D x lm), G, tau = Zp^T G (D x m^2) */
    {
        const double complex one = 1, zero = 0;
        cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)D, (int)(l * m), (int)nf, &one, Zp, (int)nf, Hw,
                    (int)nf, &zero, sig, (int)D);
        for (size_t j = 0; j < m; j++)
            for (size_t i = 0; i < m; i++)
                for (size_t k = 0; k < nf; k++) {
                    double complex g = 0;
                    for (size_t q = 0; q < l; q++)
                        g += w2[q] * conj(f->H[k0 + k + f->nf * (q + l * i)]) * f->H[k0 + k + f->nf * (q + l * j)];
                    G[k + nf * (i + m * j)] = g * gw[k];
                }
        cblas_zgemm(CblasColMajor, CblasTrans, CblasNoTrans, (int)D, (int)(m * m), (int)nf, &one, Zp, (int)nf, G,
                    (int)nf, &zero, tau, (int)D);
    }
    /* R (Toeplitz) and its Cholesky factor for the highest order */
    for (size_t s = 0; s <= N; s++)
        for (size_t q = 0; q <= N; q++) {
            double rho = 0;
            size_t d = s > q ? s - q : q - s;
            for (size_t k = 0; k < nf; k++)
                rho += gw[k] * creal(Zp[k + nf * (N + d)]);
            R[q + (N + 1) * s] = rho;
        }
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)(N + 1), R, (lapack_int)(N + 1)) != 0) {
        rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                           "pLSCF: the basis matrix of order %zu is singular on %zu lines (lower identify.order_max)",
                           N, nf);
        goto done;
    }
    /* S_o[(r), (s, j)] = -sigma_oj(s - r); Q_o = L^{-1} S_o, all outputs side by side */
    for (size_t q = 0; q < l; q++)
        for (size_t s = 0; s <= N; s++)
            for (size_t j = 0; j < m; j++)
                for (size_t rr = 0; rr <= N; rr++)
                    Q[rr + (N + 1) * (s * m + j + K * q)] = -creal(sig[(N + s - rr) + D * (q + l * j)]);
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, (int)(N + 1), (int)(K * l), 1.0, R,
                (int)(N + 1), Q, (int)(N + 1));
    /* T[(r,i),(s,j)] = tau_ij(s - r) */
    for (size_t s = 0; s <= N; s++)
        for (size_t j = 0; j < m; j++)
            for (size_t rr = 0; rr <= N; rr++)
                for (size_t i = 0; i < m; i++)
                    T[(rr * m + i) + K * (s * m + j)] = creal(tau[(N + s - rr) + D * (i + m * j)]);
    r->nref = m;
    size_t prev_first = 0, prev_n = 0, have_prev = 0;
    for (size_t n = 0; n <= N; n++) {
        /* P += sum_o W_o^2 q_{o,n} q_{o,n}^T */
        for (size_t q = 0; q < l; q++) {
            double w = sqrt(w2[q]);
            for (size_t c = 0; c < K; c++)
                Rn[q + l * c] = w * Q[n + (N + 1) * (c + K * q)];
        }
        cblas_dsyrk(CblasColMajor, CblasUpper, CblasTrans, (int)K, (int)l, 1.0, Rn, (int)l, 1.0, P, (int)K);
        if (n < o->order_min || n < 1 || (n - o->order_min) % o->order_step) continue;
        if (o->cancel && *o->cancel) {
            rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted at model order %zu of %zu", n, N);
            goto done;
        }
        const size_t Kn = (n + 1) * m, nm = n * m;
        for (size_t c = 0; c < Kn; c++)
            for (size_t a = 0; a <= c; a++) {
                double v = T[a + K * c] - P[a + K * c];
                M[a + Kn * c] = v;
                M[c + Kn * a] = v;
            }
        /* alpha_n = I: M11 [alpha_0..alpha_{n-1}] = -M12 */
        for (size_t j = 0; j < m; j++)
            for (size_t a = 0; a < nm; a++)
                X[a + nm * j] = -M[a + Kn * (nm + j)];
        double *M11 = M; /* compact the leading nm x nm block in place (column stride Kn -> nm) */
        for (size_t c = 0; c < nm; c++)
            memmove(M11 + nm * c, M + Kn * c, nm * sizeof(double));
        memcpy(Mc, M11, nm * nm * sizeof(double));
        memcpy(Xc, X, nm * m * sizeof(double));
        lapack_int lw_ls, lw_ev; /* this order's query succeeded before the loop */
        (void)order_lwork(nm, m, Mc, Xc, jpvt, C, wr, wi, VR, &lw_ls, &lw_ev);
        lapack_int info =
            LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)nm, (lapack_int)m, M11, (lapack_int)nm, X, (lapack_int)nm);
        if (info != 0) {
            /* rank deficient: an order above what the data hold (noise-free FRFs of fewer modes).
             * The minimum-norm solution by rank-revealing QR keeps the physical poles; the rest
             * are computational and do not stabilise. */
            memset(jpvt, 0, nm * sizeof(lapack_int));
            lapack_int rank;
            /* finite data only (LAPACKE_dgelsy refused NaN; the _work call checks nothing) */
            info =
                !hdd_all_finite(Mc, nm * nm) || !hdd_all_finite(Xc, nm * m)
                    ? -5
                    : LAPACKE_dgelsy_work(LAPACK_COL_MAJOR, (lapack_int)nm, (lapack_int)nm, (lapack_int)m, Mc,
                                          (lapack_int)nm, Xc, (lapack_int)nm, jpvt, HDD_EMA_RCOND, &rank, work, lw_ls);
            if (info != 0 || rank < 1) {
                rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                                   "pLSCF: the reduced normal equations of order %zu are singular", n);
                goto done;
            }
            memcpy(X, Xc, nm * m * sizeof(double));
            r->rank_deficient++;
        }
        /* companion of sum_r z^r alpha_r^T: block row b < n - 1 has I at b + 1; the last -alpha_r^T */
        memset(C, 0, nm * nm * sizeof(double));
        for (size_t b = 0; b + 1 < n; b++)
            for (size_t i = 0; i < m; i++)
                C[(b * m + i) + nm * ((b + 1) * m + i)] = 1.0;
        for (size_t rr = 0; rr < n; rr++)
            for (size_t i = 0; i < m; i++)
                for (size_t j = 0; j < m; j++) /* row (n-1, i), column (r, j): -alpha_r[j, i] */
                    C[((n - 1) * m + i) + nm * (rr * m + j)] = -X[(rr * m + j) + nm * i];
        info = !hdd_all_finite(C, nm * nm)
                   ? -5
                   : LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)nm, C, (lapack_int)nm, wr, wi, NULL, 1,
                                        VR, (lapack_int)nm, work, lw_ev);
        if (info != 0) {
            rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "pLSCF: the companion eigenproblem of order %zu failed", n);
            goto done;
        }
        size_t first = r->npoles;
        for (size_t e = 0; e < nm; e++) {
            if (!(wi[e] > 0)) continue;
            double complex z = wr[e] + I * wi[e];
            double complex lam = clog(z) / dt;
            double fr = cabs(lam) / twopi;
            if (fr < f->freq_hz[k0] || fr > fmax) continue;
            if (r->npoles == cap) {
                size_t nc = cap ? 2 * cap : 256;
                hdd_ema_pole *np = hdd_mem_realloc(&r->alloc, r->poles, nc * sizeof *np);
                if (np) r->poles = np;
                double complex *pp = hdd_mem_realloc(&r->alloc, r->participation, nc * m * sizeof *pp);
                if (pp) r->participation = pp;
                if (!np || !pp) {
                    rc = hdd_error_nomem(err);
                    goto done;
                }
                cap = nc;
            }
            hdd_ema_pole *p = &r->poles[r->npoles];
            memset(p, 0, sizeof *p);
            p->order = n;
            p->lambda = lam;
            p->cluster = -1;
            double complex *lv = r->participation + m * r->npoles;
            double nrm = 0;
            for (size_t j = 0; j < m; j++) {
                lv[j] = VR[j + nm * e] + I * VR[j + nm * (e + 1)];
                nrm += creal(lv[j] * conj(lv[j]));
            }
            nrm = sqrt(nrm);
            for (size_t j = 0; j < m; j++)
                lv[j] = nrm > 0 ? lv[j] / nrm : 1;
            hdd_ema_pole_finish(p, o);
            r->npoles++;
        }
        if (have_prev) hdd_ema_label(r, first, r->npoles, prev_first, first, m, o);
        (void)prev_n;
        prev_first = first;
        prev_n = n;
        have_prev = 1;
        r->norders++;
    }
done:
    HDD_MEM_FREE_ALL(ta, Zp, sig, G, tau, w2, gw, Hw, R, Q, T, P, Rn, M, X, C, VR, wr, wi, Mc, Xc, jpvt, work);
    r->seconds_poles = cpu_seconds() - t_start;
    return rc;
}
