/* lsfd.c: mode shapes and residues by least-squares frequency-domain fitting (LSFD) at the
 * chosen poles, with lower and upper residuals (Peeters et al., Shock and Vibration 11, 2004,
 * section 2.3; Ewins, Modal Testing, section 4.4):
 *     H_oj(w) = sum_k [psi_ok l_kj / (i w - lambda_k) + conj(psi_ok l_kj) / (i w - conj lambda_k)]
 *               - LR_oj / w^2 + UR_oj,
 * linear in the complex psi_ok (or, for real modes, psi_ok = i u_ok with u real and the
 * participation made real), LR and UR real. Every output has the same design matrix, so one QR
 * (LAPACK dgels) solves all outputs at once. Shapes are mass-normalised from a driving point
 * (residue R = phi phi^T / (2 i w_d), exact for proportional damping) when the FRFs hold one. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>
#include <time.h>

#include "ema_internal.h"

void hdd_ema_synthesise(size_t nmodes, const double complex *lambda, const double complex *res, size_t res_stride,
                        double lower, double upper, const double *freq_hz, size_t nf, double complex *H)
{
    const double twopi = 2 * acos(-1.0);
    for (size_t k = 0; k < nf; k++) {
        double w = twopi * freq_hz[k];
        double complex h = upper - lower / (w * w), iw = I * w;
        for (size_t q = 0; q < nmodes; q++) {
            double complex R = res[q * res_stride];
            h += R / (iw - lambda[q]) + conj(R) / (iw - conj(lambda[q]));
        }
        H[k] = h;
    }
}

int hdd_ema_lsfd(const hdd_frf_set *f, size_t k0, size_t nf, const hdd_ema_options *o, const double complex *lam,
                 const double complex *part, hdd_ema_result *r, hdd_error *err)
{
    const double t0 = (double)clock() / CLOCKS_PER_SEC;
    const size_t nm = r->nmodes, m = f->nref, l = f->nresp;
    const size_t per = o->real_modes ? 1 : 2, nres = o->residuals ? 2 * m : 0, ncol = per * nm + nres;
    const size_t nrow = 2 * nf * m;
    const double twopi = 2 * acos(-1.0);
    if (nrow < ncol)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0,
                             "LSFD: %zu modes and residuals need %zu unknowns; the band holds %zu "
                             "equations",
                             nm, ncol, nrow);
    int rc = 0;
    const hdd_allocator *ta = hdd_error_allocator(err), *ra = &r->alloc; /* temporaries; the result's */
    double *A = hdd_mem_calloc(ta, nrow * ncol, sizeof(double)), *B = hdd_mem_malloc(ta, nrow * l * sizeof(double));
    double *scale = hdd_mem_malloc(ta, ncol * sizeof(double)), *work = NULL;
    double complex *lp = hdd_mem_malloc(ta, nm * m * sizeof(double complex));
    r->residue = hdd_mem_calloc(ra, l * m * nm, sizeof(double complex));
    r->lower = hdd_mem_calloc(ra, l * m, sizeof(double));
    r->upper = hdd_mem_calloc(ra, l * m, sizeof(double));
    r->shape = hdd_mem_calloc(ra, l * nm, sizeof(double complex));
    r->H_synth = hdd_mem_malloc(ra, nf * l * m * sizeof(double complex));
    r->frac = hdd_mem_malloc(ra, l * m * sizeof(double));
    r->rel_error = hdd_mem_malloc(ra, l * m * sizeof(double));
    r->freq_fit_hz = hdd_mem_malloc(ra, nf * sizeof(double));
    r->lambda = hdd_mem_malloc(ra, nm * sizeof(double complex));
    r->freq_hz = hdd_mem_malloc(ra, nm * sizeof(double));
    r->damping = hdd_mem_malloc(ra, nm * sizeof(double));
    if (!A || !B || !scale || !lp || !r->residue || !r->lower || !r->upper || !r->shape || !r->H_synth || !r->frac ||
        !r->rel_error || !r->freq_fit_hz || !r->lambda || !r->freq_hz || !r->damping) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    r->ndof = l;
    r->nf = nf;
    r->line0 = k0;
    memcpy(r->freq_fit_hz, f->freq_hz + k0, nf * sizeof(double));
    /* participation: as fitted, or made real for normal modes */
    for (size_t q = 0; q < nm; q++) {
        const double complex *v = part + m * q;
        double complex s = 0;
        for (size_t j = 0; j < m; j++)
            s += v[j] * v[j];
        double complex rot = cexp(-I * carg(s) / 2);
        for (size_t j = 0; j < m; j++)
            lp[j + m * q] = o->real_modes ? creal(v[j] * rot) : v[j];
    }
    /* design matrix: rows (k, j) re/im, columns per mode then residuals */
    for (size_t j = 0; j < m; j++)
        for (size_t k = 0; k < nf; k++) {
            double w = twopi * f->freq_hz[k0 + k];
            double complex iw = I * w;
            size_t row = 2 * (k + nf * j);
            for (size_t q = 0; q < nm; q++) {
                double complex a = lp[j + m * q] / (iw - lam[q]), b = conj(lp[j + m * q]) / (iw - conj(lam[q]));
                double complex c1 = a + b, c2 = I * a - I * b;
                if (per == 2) {
                    A[row + nrow * (2 * q)] = creal(c1);
                    A[row + 1 + nrow * (2 * q)] = cimag(c1);
                    A[row + nrow * (2 * q + 1)] = creal(c2);
                    A[row + 1 + nrow * (2 * q + 1)] = cimag(c2);
                } else {
                    A[row + nrow * q] = creal(c2);
                    A[row + 1 + nrow * q] = cimag(c2);
                }
            }
            if (nres) {
                A[row + nrow * (per * nm + 2 * j)] = -1.0 / (w * w);
                A[row + nrow * (per * nm + 2 * j + 1)] = 1.0;
            }
            for (size_t q = 0; q < l; q++) {
                double complex h = f->H[k0 + k + f->nf * (q + l * j)];
                B[row + nrow * q] = creal(h);
                B[row + 1 + nrow * q] = cimag(h);
            }
        }
    for (size_t c = 0; c < ncol; c++) {
        double s = 0;
        for (size_t i = 0; i < nrow; i++)
            s += A[i + nrow * c] * A[i + nrow * c];
        scale[c] = s > 0 ? 1.0 / sqrt(s) : 1.0;
        for (size_t i = 0; i < nrow; i++)
            A[i + nrow * c] *= scale[c];
    }
    /* rank check through the condition of the scaled design (QR of dgels has none) */
    /* dgels on finite data only (LAPACKE_dgels refused NaN: the _work call checks nothing), its
     * workspace of the query's size (as LAPACKE_dgels takes from malloc) from the context */
    const lapack_int lr = (lapack_int)nrow, lcol = (lapack_int)ncol, ll = (lapack_int)l;
    double wq = 0;
    lapack_int info = !hdd_all_finite(A, nrow * ncol) || !hdd_all_finite(B, nrow * l)
                          ? -6
                          : LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', lr, lcol, ll, A, lr, B, lr, &wq, -1);
    if (info == 0) {
        if (!(work = hdd_mem_malloc(ta, (size_t)wq * sizeof(double)))) {
            rc = hdd_error_nomem(err);
            goto done;
        }
        info = LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', lr, lcol, ll, A, lr, B, lr, work, (lapack_int)wq);
    }
    if (info != 0) {
        rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                           "LSFD: the design matrix is rank deficient (two chosen poles coincide, or a residual term "
                           "is indistinguishable from a mode)");
        goto done;
    }
    for (size_t q = 0; q < l; q++) {
        for (size_t k = 0; k < nm; k++) {
            double complex psi =
                per == 2 ? B[2 * k + nrow * q] * scale[2 * k] + I * B[2 * k + 1 + nrow * q] * scale[2 * k + 1]
                         : I * B[k + nrow * q] * scale[k];
            for (size_t j = 0; j < m; j++)
                r->residue[q + l * (j + m * k)] = psi * lp[j + m * k];
        }
        for (size_t j = 0; j < m && nres; j++) {
            r->lower[q + l * j] = B[per * nm + 2 * j + nrow * q] * scale[per * nm + 2 * j];
            r->upper[q + l * j] = B[per * nm + 2 * j + 1 + nrow * q] * scale[per * nm + 2 * j + 1];
        }
    }
    /* synthesis and per-FRF correlation */
    for (size_t j = 0; j < m; j++)
        for (size_t q = 0; q < l; q++) {
            double complex *hs = r->H_synth + nf * (q + l * j);
            hdd_ema_synthesise(nm, lam, r->residue + q + l * j, l * m, r->lower[q + l * j], r->upper[q + l * j],
                               f->freq_hz + k0, nf, hs);
            double complex cross = 0;
            double nmm = 0, nss = 0, nd = 0;
            for (size_t k = 0; k < nf; k++) {
                double complex hm = f->H[k0 + k + f->nf * (q + l * j)];
                cross += conj(hm) * hs[k];
                nmm += creal(hm * conj(hm));
                nss += creal(hs[k] * conj(hs[k]));
                double complex dd = hs[k] - hm;
                nd += creal(dd * conj(dd));
            }
            r->frac[q + l * j] = nmm > 0 && nss > 0 ? creal(cross * conj(cross)) / (nmm * nss) : 0;
            r->rel_error[q + l * j] = nmm > 0 ? sqrt(nd / nmm) : 0;
        }
    /* poles reported (corrected for the exponential window) */
    for (size_t k = 0; k < nm; k++) {
        double complex lc = lam[k] + (o->exp_tau_s > 0 ? 1.0 / o->exp_tau_s : 0.0);
        r->lambda[k] = lc;
        r->freq_hz[k] = cabs(lc) / twopi;
        r->damping[k] = -creal(lc) / cabs(lc);
    }
    /* shapes: mass-normalised from the first driving point, else unit largest component */
    size_t dp_o = 0, dp_j = 0;
    int dp_sign = 1, have_dp = 0;
    for (size_t j = 0; j < m && !have_dp; j++) {
        if (!f->ref_has_dof[j]) continue;
        for (size_t q = 0; q < l && !have_dp; q++)
            if (f->resp_has_dof[q] && hdd_dof_same_axis(&f->resp_dof[q], &f->ref_dof[j], &dp_sign)) {
                dp_o = q;
                dp_j = j;
                have_dp = 1;
            }
    }
    r->mass_normalised = have_dp;
    for (size_t k = 0; k < nm; k++) {
        double complex *phi = r->shape + l * k;
        if (have_dp) {
            double wd = cimag(lam[k]);
            double complex rdp = dp_sign * r->residue[dp_o + l * (dp_j + m * k)];
            double complex pj = csqrt(2 * I * wd * rdp);
            for (size_t q = 0; q < l; q++)
                phi[q] = cabs(pj) > 0 ? 2 * I * wd * r->residue[q + l * (dp_j + m * k)] / pj : 0;
        } else {
            /* the column of the reference with the largest residues */
            size_t jb = 0;
            double best = -1;
            for (size_t j = 0; j < m; j++) {
                double s = 0;
                for (size_t q = 0; q < l; q++)
                    s += cabs(r->residue[q + l * (j + m * k)]);
                if (s > best) {
                    best = s;
                    jb = j;
                }
            }
            for (size_t q = 0; q < l; q++)
                phi[q] = r->residue[q + l * (jb + m * k)];
        }
        size_t big = 0;
        for (size_t q = 1; q < l; q++)
            if (cabs(phi[q]) > cabs(phi[big])) big = q;
        double complex ph = cabs(phi[big]) > 0 ? conj(phi[big]) / cabs(phi[big]) : 1;
        /* mass-normalised shapes keep their length; only the sign (complex modes: the phase) is fixed */
        double scl = have_dp ? 1.0 : (cabs(phi[big]) > 0 ? 1.0 / cabs(phi[big]) : 1.0);
        if (have_dp && !o->real_modes) ph = creal(phi[big]) < 0 ? -1 : 1;
        for (size_t q = 0; q < l; q++)
            phi[q] *= ph * scl;
    }
    if (!hdd_all_finite((const double *)r->shape, 2 * l * nm) ||
        !hdd_all_finite((const double *)r->residue, 2 * l * m * nm))
        rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "LSFD: the residues are not finite");
done:
    HDD_MEM_FREE_ALL(ta, A, B, scale, lp, work);
    r->seconds_lsfd = (double)clock() / CLOCKS_PER_SEC - t0;
    return rc;
}
