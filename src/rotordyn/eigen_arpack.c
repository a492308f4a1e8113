/* eigen_arpack.c: the modes of a large rotor at one speed by shift-invert about 0 (rotordyn.h,
 * HDD_RD_SOLVER_ARPACK): ARPACK dnaupd/dneupd (Lehoucq, Sorensen and Yang, ARPACK Users'
 * Guide, SIAM 1998) in regular mode on OP = A^-1 B for the first-order pencil
 * A z = s B z, A = [0 I; -K -D], B = diag(I, M), whose largest eigenvalues mu = 1/s are the
 * roots of least |s|. With the state scaled as z = (x, s x / c) (c: Rayleigh's estimate of the
 * lowest |s|, which balances the two halves of the Ritz vectors), applying OP to z = (z1, z2)
 * needs one solve with K:
 *     OP z = (-K^-1 (c M z2 + D z1), z1 / c),
 * and K, M, D of a shaft-element rotor are banded (each element couples 8 consecutive DOFs),
 * so a banded LU of K(Omega) (LAPACK dgbtrf, O(n bw^2)) and band products make every step
 * O(n). The eigenvectors z = (x, s x) are ARPACK's Ritz vectors; their x parts go through the
 * same selection, residual check and whirl classification as the dense path (eigen.c).
 * The roots of least |s| are not always the modes of least wd: a heavily damped mode has a
 * small wd but a large |s| (wd = |s| sqrt(1 - zeta^2)). A root that was not computed has
 * |s| > R, the largest |s| computed, so if its wd is at most W, the highest wd reported, its
 * damping ratio exceeds sqrt(1 - (W / R)^2): that is what a solve can guarantee
 * (hdd_rd_modes.complete_zeta). Below opts.arpack_zeta the solve is repeated with twice the
 * eigenvalues, up to four times the first count (the workspaces are made for that once). */
#include <arpack/arpack.h>
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "eig/eig_internal.h"
#include "internal.h"

#define BREF(Ab, ld, bw, i, j) ((Ab)[((bw) + (i) - (j)) + (ld) * (j)])

void rd_banded_free(hdd_rotordyn_plan *p)
{
    double **d[] = {&p->Mb,    &p->Gb,    &p->K0b,    &p->Kb, &p->Db, &p->LU, &p->resid, &p->V,
                    &p->workd, &p->workl, &p->workev, &p->Zr, &p->dr, &p->di, &p->tmp};
    const hdd_allocator *a = &p->alloc;
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++) {
        hdd_mem_free(a, *d[i]);
        *d[i] = NULL;
    }
    HDD_MEM_FREE_ALL(a, p->bpiv, p->select, p->Zb);
    p->Zb = NULL;
    p->bpiv = NULL;
    p->select = NULL;
}

/* ARPACK's Krylov dimension for nev eigenvalues of an operator of size Nop */
static size_t arpack_ncv(size_t nev, size_t Nop)
{
    size_t ncv = 2 * nev + 1 > nev + 20 ? 2 * nev + 1 : nev + 20;
    return ncv > Nop ? Nop : ncv;
}

int rd_banded_setup(hdd_rotordyn_plan *p, hdd_error *err)
{
    size_t n = p->n, bw = 1, Nop = 2 * n;
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            if (p->M[i + n * j] != 0 || p->G[i + n * j] != 0 || p->K0[i + n * j] != 0) {
                size_t d = i > j ? i - j : j - i;
                if (d > bw) bw = d;
            }
    p->bw = bw;
    size_t ld = 2 * bw + 1;
    p->nev = 2 * p->o.nmodes + 6;
    if (p->nev > Nop - 3) p->nev = Nop - 3;
    p->ncv = arpack_ncv(p->nev, Nop);
    p->nev_max = 4 * p->nev < Nop - 3 ? 4 * p->nev : Nop - 3;
    p->ncv_max = arpack_ncv(p->nev_max, Nop);
    size_t ncv = p->ncv_max, nev = p->nev_max;
    const hdd_allocator *a = &p->alloc;
    int rc = HDD_MEM_CALLOC_DOUBLES(a, ld * n, &p->Mb, &p->Gb, &p->K0b, &p->Kb, &p->Db);
    p->LU = hdd_mem_calloc(a, (3 * bw + 1) * n, sizeof(double));
    p->bpiv = hdd_mem_calloc(a, n, sizeof(lapack_int));
    p->resid = hdd_mem_calloc(a, Nop, sizeof(double));
    p->V = hdd_mem_calloc(a, Nop * ncv, sizeof(double));
    p->workd = hdd_mem_calloc(a, 3 * Nop, sizeof(double));
    p->workl = hdd_mem_calloc(a, 3 * ncv * ncv + 6 * ncv, sizeof(double));
    p->workev = hdd_mem_calloc(a, 3 * ncv, sizeof(double));
    p->Zr = hdd_mem_calloc(a, Nop * (nev + 1), sizeof(double));
    p->dr = hdd_mem_calloc(a, nev + 1, sizeof(double));
    p->di = hdd_mem_calloc(a, nev + 1, sizeof(double));
    p->tmp = hdd_mem_calloc(a, n, sizeof(double));
    p->select = hdd_mem_calloc(a, ncv, sizeof(int));
    p->Zb = hdd_mem_calloc(a, (3 * bw + 1) * n, sizeof(double complex));
    if (rc || !p->LU || !p->bpiv || !p->resid || !p->V || !p->workd || !p->workl || !p->workev || !p->Zr || !p->dr ||
        !p->di || !p->tmp || !p->select || !p->Zb)
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for the banded eigensolver (%zu DOFs)", n);
    for (size_t j = 0; j < n; j++)
        for (size_t i = (j > bw ? j - bw : 0); i < n && i <= j + bw; i++) {
            BREF(p->Mb, ld, bw, i, j) = p->M[i + n * j];
            BREF(p->Gb, ld, bw, i, j) = p->G[i + n * j];
            BREF(p->K0b, ld, bw, i, j) = p->K0[i + n * j];
        }
    return HDD_OK;
}

/* y = A x (+ y when acc) for a band matrix of the plan */
static void band_mv(const hdd_rotordyn_plan *p, const double *Ab, const double *x, double *y, int acc)
{
    size_t n = p->n, bw = p->bw, ld = 2 * bw + 1;
    if (!acc) memset(y, 0, n * sizeof(double));
    for (size_t j = 0; j < n; j++) {
        double xj = x[j];
        if (xj == 0) continue;
        size_t i0 = j > bw ? j - bw : 0, i1 = j + bw < n ? j + bw : n - 1;
        for (size_t i = i0; i <= i1; i++)
            y[i] += BREF(Ab, ld, bw, i, j) * xj;
    }
}

double rd_band_norm(const hdd_rotordyn_plan *p, const double *Ab)
{
    size_t n = p->n, bw = p->bw, ld = 2 * bw + 1;
    double mx = 0;
    for (size_t i = 0; i < n; i++) {
        double s = 0;
        size_t j0 = i > bw ? i - bw : 0, j1 = i + bw < n ? i + bw : n - 1;
        for (size_t j = j0; j <= j1; j++)
            s += fabs(BREF(Ab, ld, bw, i, j));
        mx = fmax(mx, s);
    }
    return mx;
}

double rd_band_residual(const hdd_rotordyn_plan *p, double complex s, const double complex *x)
{
    size_t n = p->n, bw = p->bw, ld = 2 * bw + 1;
    double rmax = 0;
    double complex s2 = s * s;
    for (size_t i = 0; i < n; i++) {
        double complex acc = 0;
        size_t j0 = i > bw ? i - bw : 0, j1 = i + bw < n ? i + bw : n - 1;
        for (size_t j = j0; j <= j1; j++)
            acc += (s2 * BREF(p->Mb, ld, bw, i, j) + s * BREF(p->Db, ld, bw, i, j) + BREF(p->Kb, ld, bw, i, j)) * x[j];
        rmax = fmax(rmax, cabs(acc));
    }
    return rmax;
}

/* Kb = K0b + bearings, Db = omega Gb + bearings at omega */
int rd_band_speed(hdd_rotordyn_plan *p, double omega, hdd_error *err)
{
    size_t n = p->n, bw = p->bw, ld = 2 * bw + 1;
    /* entry (i, j) of the band is at BREF: bw + i - j + ld j = i + bw + (ld - 1) j */
    int rc = rd_speed_fill(p, omega, p->K0b, p->Gb, ld * n, bw, ld - 1, p->Kb, p->Db, err);
    if (rc) return rc;
    for (size_t i = 0; i < ld * n; i++)
        if (!isfinite(p->Kb[i]) || !isfinite(p->Db[i]))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "non-finite matrix entry at %g rad/s", omega);
    return HDD_OK;
}

/* One ARPACK run for nev roots of least |s| with the LU of K in p->LU and the scale c; then
 * the modes into md. *rmax: the largest |s| computed (HUGE_VAL when every root was). */
static int arpack_run_locked(hdd_rotordyn_plan *p, double omega, double c, size_t nev, hdd_rd_modes *md,
                             double *rmax, hdd_error *err)
{
    size_t n = p->n, bw = p->bw, ldlu = 3 * bw + 1, Nop = 2 * n, ncv = arpack_ncv(nev, Nop);
    /* a fixed starting vector: the same speed gives the same result */
    unsigned long long st = 0x9E3779B97F4A7C15ull;
    for (size_t i = 0; i < Nop; i++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        p->resid[i] = (double)(st >> 11) / 9007199254740992.0 - 0.5;
    }
    a_int iparam[11] = {0}, ipntr[14] = {0}, ido = 0, ainfo = 1;
    a_int lworkl = (a_int)(3 * ncv * ncv + 6 * ncv);
    iparam[0] = 1;
    iparam[2] = 1000;
    iparam[6] = 1;
    for (;;) {
        dnaupd_c(&ido, "I", (a_int)Nop, "LM", (a_int)nev, 0.0, p->resid, (a_int)ncv, p->V, (a_int)Nop, iparam, ipntr,
                 p->workd, p->workl, lworkl, &ainfo);
        if (ido != 1 && ido != -1) break;
        const double *z = p->workd + ipntr[0] - 1;
        double *y = p->workd + ipntr[1] - 1;
        /* y1 = -K^-1 (c M z2 + D z1), y2 = z1 / c */
        band_mv(p, p->Mb, z + n, p->tmp, 0);
        for (size_t i = 0; i < n; i++)
            p->tmp[i] *= c;
        band_mv(p, p->Db, z, p->tmp, 1);
        for (size_t i = 0; i < n; i++)
            p->tmp[i] = -p->tmp[i];
        LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)bw, (lapack_int)bw, 1, p->LU,
                            (lapack_int)ldlu, p->bpiv, p->tmp, (lapack_int)n);
        for (size_t i = 0; i < n; i++)
            y[n + i] = z[i] / c;
        memcpy(y, p->tmp, n * sizeof(double));
    }
    if (ainfo == 1 || (ainfo == 0 && iparam[4] < (a_int)nev))
        return hdd_error_set(err, HDD_ENOCONV, NULL, 0, "ARPACK: %d of %zu eigenvalues converged at %g rpm",
                             (int)iparam[4], nev, omega * 30 / M_PI);
    if (ainfo != 0)
        return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "ARPACK dnaupd info %d at %g rpm", (int)ainfo,
                             omega * 30 / M_PI);
    a_int einfo = 0;
    dneupd_c(1, "A", p->select, p->dr, p->di, p->Zr, (a_int)Nop, 0.0, 0.0, p->workev, "I", (a_int)Nop, "LM", (a_int)nev,
             0.0, p->resid, (a_int)ncv, p->V, (a_int)Nop, iparam, ipntr, p->workd, p->workl, lworkl, &einfo);
    if (einfo != 0)
        return hdd_error_set(err, HDD_ESOLVER, NULL, 0, "ARPACK dneupd info %d at %g rpm", (int)einfo,
                             omega * 30 / M_PI);
    size_t nconv = (size_t)iparam[4];
    if (nconv > nev + 1) nconv = nev + 1;
    /* mu = 1/s into dgeev's layout: for a pair (columns j, j+1 with di[j] > 0) s = 1/mu has
     * Im s < 0, so column j carries conj(s) (Im > 0) with the vector Z_j - i Z_j+1 */
    for (size_t j = 0; j < nconv; j++) {
        double complex mu = p->dr[j] + I * p->di[j];
        p->beta[j] = 1;
        if (p->di[j] == 0 || j + 1 >= nconv) {
            if (p->di[j] != 0 || cabs(mu) == 0) { /* a pair cut at the end, or an infinite root */
                p->wr[j] = p->wi[j] = 0;
                p->beta[j] = 0;
            } else {
                p->wr[j] = 1 / p->dr[j];
                p->wi[j] = 0;
            }
            continue;
        }
        double complex s = conj(1 / mu);
        p->wr[j] = p->wr[j + 1] = creal(s);
        p->wi[j] = cimag(s);
        p->wi[j + 1] = -cimag(s);
        p->beta[j + 1] = 1;
        for (size_t i = 0; i < Nop; i++)
            p->Zr[i + Nop * (j + 1)] = -p->Zr[i + Nop * (j + 1)];
        j++;
    }
    /* the largest |s| among the roots kept (a pair cut at the end is not) */
    double r = 0;
    for (size_t j = 0; j < nconv; j++)
        if (p->beta[j] != 0) r = fmax(r, hypot(p->wr[j], p->wi[j]));
    *rmax = nconv >= Nop ? HUGE_VAL : r;
    return rd_collect(p, omega, nconv, p->Zr, Nop, md, err);
}

/* arpack_run_locked under the library's ARPACK lock (eig/eig_internal.h): dnaupd's saved state
 * is one per process, so runs in two threads take turns */
static int arpack_run(hdd_rotordyn_plan *p, double omega, double c, size_t nev, hdd_rd_modes *md, double *rmax,
                      hdd_error *err)
{
    hdd_arpack_lock();
    int rc = arpack_run_locked(p, omega, c, nev, md, rmax, err);
    hdd_arpack_unlock();
    return rc;
}

int rd_solve_arpack(hdd_rotordyn_plan *p, double omega, hdd_rd_modes *md, hdd_error *err)
{
    size_t n = p->n, bw = p->bw, ld = 2 * bw + 1, ldlu = 3 * bw + 1;
    int rc = rd_band_speed(p, omega, err);
    if (rc) return rc;
    /* the LU of K in dgbtrf's layout: rows bw..3bw hold the band */
    memset(p->LU, 0, ldlu * n * sizeof(double));
    for (size_t j = 0; j < n; j++)
        for (size_t i = (j > bw ? j - bw : 0); i < n && i <= j + bw; i++)
            p->LU[(2 * bw + i - j) + ldlu * j] = BREF(p->Kb, ld, bw, i, j);
    lapack_int info = LAPACKE_dgbtrf_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, (lapack_int)bw,
                                          (lapack_int)bw, p->LU, (lapack_int)ldlu, p->bpiv);
    /* exactly or numerically singular (rigid-body motion): a pivot at round-off of |K| */
    double pmin = HUGE_VAL, knorm = rd_band_norm(p, p->Kb);
    for (size_t j = 0; info == 0 && j < n; j++)
        pmin = fmin(pmin, fabs(p->LU[2 * bw + ldlu * j]));
    if (info > 0 || !(pmin > 1e-13 * knorm))
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                             "the stiffness at %g rpm is singular: the ARPACK path (shift 0) needs a supported rotor; "
                             "use the dense solver",
                             omega * 30 / M_PI);
    if (info < 0) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "dgbtrf failed (info %d)", (int)info);
    /* the scale c of z = (x, s x / c), which balances the two halves of the Ritz vectors: the
     * Rayleigh quotient of the static deflection under the inertia loads M 1, an estimate of
     * the lowest |s| (workd is free scratch before ARPACK's first call) */
    double *v = p->workd, *x0 = v + n, *mx = x0 + n, num = 0, den = 0;
    for (size_t i = 0; i < n; i++)
        x0[i] = 1;
    band_mv(p, p->Mb, x0, v, 0);
    memcpy(x0, v, n * sizeof(double));
    LAPACKE_dgbtrs_work(LAPACK_COL_MAJOR, 'N', (lapack_int)n, (lapack_int)bw, (lapack_int)bw, 1, p->LU,
                        (lapack_int)ldlu, p->bpiv, x0, (lapack_int)n);
    band_mv(p, p->Mb, x0, mx, 0);
    for (size_t i = 0; i < n; i++) {
        num += x0[i] * v[i];
        den += x0[i] * mx[i];
    }
    double c = sqrt(fabs(num / den));
    if (!(c > 0) || !isfinite(c)) c = 1;
    /* the roots of least |s|, widened while the guarantee on heavily damped modes is short of
     * arpack_zeta (see the top of this file) */
    for (size_t nev = p->nev;; nev = 2 * nev < p->nev_max ? 2 * nev : p->nev_max) {
        double rmax = HUGE_VAL;
        if ((rc = arpack_run(p, omega, c, nev, md, &rmax, err))) return rc;
        double W = md->nmodes == p->o.nmodes && md->nmodes > 0 ? md->wd[md->nmodes - 1] : HUGE_VAL;
        md->complete_zeta = rmax == HUGE_VAL ? 1 : W >= rmax ? 0 : sqrt(1 - (W / rmax) * (W / rmax));
        /* a root above zeta_max is not reported by either path: no need to search for it */
        if (md->complete_zeta >= fmin(p->o.arpack_zeta, p->o.zeta_max) || nev >= p->nev_max) break;
    }
    return HDD_OK;
}
