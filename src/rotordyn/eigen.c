/* eigen.c: modes of the spinning rotor at one speed (rotordyn.h): the quadratic
 * eigenproblem (s^2 M + s (C + Omega G) + K) x = 0 in first-order form with z = (x, s x),
 * by LAPACK dgeev on A = [0 I; -M^-1 K, -M^-1 D] (D = C + Omega G) when M is positive
 * definite (Cholesky once, in the plan) and by dggev on the pencil (A, B) =
 * ([0 I; -K -D], diag(I, M)) when it is not (massless DOFs: infinite eigenvalues, dropped).
 * Then natural frequencies, damping ratio and logarithmic decrement from s (Friswell et al.
 * 2010, sec. 3.6), whirl direction per node from the orbit (sec. 3.5), and the residual of
 * the quadratic problem as the solution's own check. */
#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/rotordyn.h"
#include "internal.h"

void hdd_rotordyn_opts_default(hdd_rotordyn_opts *o)
{
    memset(o, 0, sizeof *o);
    o->wd_tol = 1e-7; /* not a key */
    hdd_key_defaults(hdd_rotordyn_keys, hdd_rotordyn_nkeys, rd_opts_binds, rd_nopts_binds, o);
}

const char *hdd_rotordyn_whirl_name(hdd_rd_whirl w)
{
    switch (w) {
    case HDD_RD_FORWARD:
        return "forward";
    case HDD_RD_BACKWARD:
        return "backward";
    default:
        return "mixed";
    }
}

int hdd_rotordyn_orbit(double Ure, double Uim, double Vre, double Vim, double *major, double *minor)
{
    /* U + iV and U - iV */
    double af = hypot(Ure - Vim, Uim + Vre) / 2, ab = hypot(Ure + Vim, Uim - Vre) / 2;
    if (major) *major = af + ab;
    if (minor) *minor = fabs(af - ab);
    double tol = 1e-9 * (af + ab);
    if (af - ab > tol) return 1;
    if (ab - af > tol) return -1;
    return 0;
}

/* frees the arrays of md (through md->alloc), not md */
void rd_modes_clear(hdd_rd_modes *md)
{
    if (!md) return;
    const hdd_allocator *a = &md->alloc;
    HDD_MEM_FREE_ALL(a, md->s_re, md->s_im, md->wn, md->wd, md->zeta, md->logdec, md->whirl, md->shape_re,
                     md->shape_im);
    memset(md, 0, sizeof *md);
}

void hdd_rd_modes_free(hdd_rd_modes *md)
{
    if (!md) return;
    const hdd_allocator a = md->alloc;
    rd_modes_clear(md);
    hdd_mem_free(&a, md);
}

int hdd_rd_modes_create(size_t nmodes, size_t ndof, hdd_rd_modes **out, hdd_error *err)
{
    const hdd_allocator *a = hdd_error_allocator(err);
    *out = hdd_mem_malloc(a, sizeof **out);
    if (!*out) return hdd_error_nomem(err);
    int rc = rd_modes_init(a, nmodes, ndof, *out, err);
    if (rc) {
        hdd_mem_free(a, *out);
        *out = NULL;
    }
    return rc;
}

int rd_modes_init(const hdd_allocator *alloc, size_t nmodes, size_t ndof, hdd_rd_modes *md, hdd_error *err)
{
    memset(md, 0, sizeof *md);
    md->alloc = *alloc;
    const hdd_allocator *a = &md->alloc;
    size_t k = nmodes ? nmodes : 1;
    md->ndof = ndof;
    int rc = HDD_MEM_CALLOC_DOUBLES(a, k, &md->s_re, &md->s_im, &md->wn, &md->wd, &md->zeta, &md->logdec);
    if (!rc) rc = HDD_MEM_CALLOC_DOUBLES(a, k * ndof, &md->shape_re, &md->shape_im);
    md->whirl = hdd_mem_calloc(a, k, sizeof(int));
    if (rc || !md->whirl) {
        rd_modes_clear(md);
        return hdd_error_nomem(err);
    }
    return HDD_OK;
}

void hdd_rotordyn_plan_free(hdd_rotordyn_plan *p)
{
    if (!p) return;
    const hdd_allocator a = p->alloc;
    HDD_MEM_FREE_ALL(&a, p->free_of, p->red, p->M, p->G, p->K0, p->L, p->K, p->D, p->T, p->A, p->B, p->VR, p->wr, p->wi,
                     p->beta, p->work, p->c, p->x, p->r, p->Z, p->ipiv);
    rd_banded_free(p);
    hdd_mem_free(&a, p);
}

size_t hdd_rotordyn_plan_nfree(const hdd_rotordyn_plan *p)
{
    return p->n;
}
int hdd_rotordyn_plan_uses_ggev(const hdd_rotordyn_plan *p)
{
    return !p->banded && p->ggev;
}
/* For solver = auto: whether K(Omega) is nonsingular at every speed by the model's make-up, as
 * the ARPACK path (shift 0) needs: a clamp (a node with all four DOFs fixed), or two support
 * points or more at different nodes, a support point being a node with both translations fixed
 * or a bearing with a film (a fluid-film bearing: stiff at every speed above 0) or direct
 * stiffness in x and y at every tabulated speed. A free rotor, one on a single support point, or
 * one held by a single fixed translation takes the dense path. */
static int rd_pinned(const hdd_rotordyn_model *m, size_t node)
{
    const unsigned char *f = m->fixed + HDD_RD_NDOF_NODE * node;
    if (f[0] && f[1]) return 1;
    for (size_t b = 0; b < m->nbearings; b++) {
        const hdd_rd_bearing *br = &m->bearings[b];
        if (br->node != node) continue;
        int stiff = br->kind == HDD_RD_BEARING_SHORT;
        if (!stiff) {
            stiff = 1;
            for (size_t k = 0; k < br->nspeeds; k++)
                if (br->k[HDD_RD_XX][k] == 0 || br->k[HDD_RD_YY][k] == 0) stiff = 0;
        }
        if (stiff) return 1;
    }
    return 0;
}

static int rd_supported(const hdd_rotordyn_model *m)
{
    size_t points = 0;
    for (size_t i = 0; i < m->nnodes; i++) {
        const unsigned char *f = m->fixed + HDD_RD_NDOF_NODE * i;
        if (f[0] && f[1] && f[2] && f[3]) return 1;
        if (rd_pinned(m, i) && ++points >= 2) return 1;
    }
    return 0;
}

int hdd_rotordyn_auto_arpack(size_t n, size_t nmodes)
{
    double m = (double)nmodes;
    return n >= HDD_RD_AUTO_MIN_DOFS && n >= 4 * nmodes && 3.5 * (double)n >= m * m;
}

const char *hdd_rotordyn_plan_solver(const hdd_rotordyn_plan *p)
{
    return p->banded ? "arpack" : p->ggev ? "dggev" : "dgeev";
}
size_t hdd_rotordyn_plan_nmodes(const hdd_rotordyn_plan *p)
{
    return p->o.nmodes;
}
size_t hdd_rotordyn_plan_ndof(const hdd_rotordyn_plan *p)
{
    return p->nfull;
}

static double norm_inf(const double *A, size_t n)
{
    double mx = 0;
    for (size_t i = 0; i < n; i++) {
        double s = 0;
        for (size_t j = 0; j < n; j++)
            s += fabs(A[i + n * j]);
        mx = fmax(mx, s);
    }
    return mx;
}

int hdd_rotordyn_plan_create(const hdd_rotordyn_model *m, const hdd_rotordyn_opts *o, hdd_rotordyn_plan **out,
                             hdd_error *err)
{
    *out = NULL;
    int rc = hdd_rotordyn_model_validate(m, err);
    if (rc) return rc;
    if (o && !(o->arpack_zeta >= 0 && o->arpack_zeta <= 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "arpack_zeta %g: a damping ratio in [0, 1] is needed",
                             o->arpack_zeta);
    if (o && !(o->zeta_max > 0 && o->zeta_max <= 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "zeta_max %g: a damping ratio in (0, 1] is needed", o->zeta_max);
    if (o && (!(o->track_resolved >= 0 && o->track_resolved <= 1) || o->track_refine > 30))
        return hdd_error_set(
            err, HDD_EINVAL, NULL, 0,
            "track_resolved %g, track_refine %zu: a MAC in [0, 1] and at most 30 bisections are needed",
            o->track_resolved, o->track_refine);
    if (o && !(o->wd_tol >= 0 && o->wd_tol < 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "wd_tol %g: a value in [0, 1) is needed", o->wd_tol);
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    hdd_rotordyn_plan *p = hdd_mem_calloc(ta, 1, sizeof *p);
    if (!p) return hdd_error_nomem(err);
    p->alloc = *ta;
    const hdd_allocator *a = &p->alloc; /* the plan's arrays */
    p->m = m;
    if (o)
        p->o = *o;
    else
        hdd_rotordyn_opts_default(&p->o);
    size_t nf = HDD_RD_NDOF_NODE * m->nnodes;
    p->nfull = nf;
    p->red = hdd_mem_malloc(a, nf * sizeof(long));
    p->free_of = hdd_mem_malloc(a, nf * sizeof(size_t));
    double *Mf = hdd_mem_malloc(ta, nf * nf * sizeof(double)), *Gf = hdd_mem_malloc(ta, nf * nf * sizeof(double)),
           *Kf = hdd_mem_malloc(ta, nf * nf * sizeof(double));
    if (!p->red || !p->free_of || !Mf || !Gf || !Kf) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for %zu DOFs", nf);
        goto fail;
    }
    size_t n = 0;
    for (size_t i = 0; i < nf; i++) {
        if (m->fixed[i]) {
            p->red[i] = -1;
        } else {
            p->red[i] = (long)n;
            p->free_of[n++] = i;
        }
    }
    p->n = n;
    if (n == 0) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "every DOF of the rotor is clamped");
        goto fail;
    }
    hdd_rotordyn_assemble(m, Mf, Gf, Kf);
    size_t nn = n * n, N = 2 * n;
    p->banded = p->o.solver == HDD_RD_SOLVER_ARPACK ||
                (p->o.solver == HDD_RD_SOLVER_AUTO && hdd_rotordyn_auto_arpack(n, p->o.nmodes) && rd_supported(m));
    /* ARPACK needs room for the requested pairs and their restart space */
    if (p->banded && 2 * n < 4 * p->o.nmodes + 16) p->banded = 0;
    p->M = hdd_mem_malloc(a, nn * sizeof(double));
    p->G = hdd_mem_malloc(a, nn * sizeof(double));
    p->K0 = hdd_mem_malloc(a, nn * sizeof(double));
    p->K = hdd_mem_malloc(a, nn * sizeof(double));
    p->D = hdd_mem_malloc(a, nn * sizeof(double));
    size_t dn = p->banded ? 1 : nn, dN = p->banded ? 1 : N * N; /* the dense path's own arrays */
    p->L = hdd_mem_malloc(a, dn * sizeof(double));
    p->T = hdd_mem_malloc(a, dn * sizeof(double));
    p->A = hdd_mem_malloc(a, dN * sizeof(double));
    p->B = hdd_mem_malloc(a, dN * sizeof(double));
    p->VR = hdd_mem_malloc(a, dN * sizeof(double));
    p->wr = hdd_mem_malloc(a, N * sizeof(double));
    p->wi = hdd_mem_malloc(a, N * sizeof(double));
    p->beta = hdd_mem_malloc(a, N * sizeof(double));
    p->c = hdd_mem_malloc(a, N * sizeof(cand));
    p->x = hdd_mem_malloc(a, n * sizeof(double complex));
    p->r = hdd_mem_malloc(a, n * sizeof(double complex));
    p->Z = hdd_mem_malloc(a, (p->banded ? 1 : nn) * sizeof(double complex)); /* banded: p->Zb */
    p->ipiv = hdd_mem_malloc(a, n * sizeof(lapack_int));
    if (!p->Z || !p->ipiv || !p->M || !p->G || !p->K0 || !p->L || !p->K || !p->D || !p->T || !p->A || !p->B || !p->VR ||
        !p->wr || !p->wi || !p->beta || !p->c || !p->x || !p->r) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for %zu free DOFs", n);
        goto fail;
    }
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            size_t f = p->free_of[i] + nf * p->free_of[j];
            p->M[i + n * j] = Mf[f];
            p->G[i + n * j] = Gf[f];
            p->K0[i + n * j] = Kf[f];
        }
    p->Mnorm = norm_inf(p->M, n);
    if (p->banded) {
        HDD_MEM_FREE_ALL(ta, Mf, Gf, Kf);
        Mf = Gf = Kf = NULL;
        if ((rc = rd_banded_setup(p, err))) goto fail;
        *out = p;
        return HDD_OK;
    }
    memcpy(p->L, p->M, nn * sizeof(double));
    /* M positive definite "enough": Cholesky succeeds and the smallest pivot is not at
     * round-off relative to the largest (massless DOFs give zero or round-off pivots) */
    lapack_int info = LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'U', (lapack_int)n, p->L, (lapack_int)n);
    p->ggev = info != 0;
    if (!p->ggev) {
        double dmin = HUGE_VAL, dmax = 0;
        for (size_t i = 0; i < n; i++) {
            double d = p->L[i * (n + 1)] * p->L[i * (n + 1)];
            dmin = fmin(dmin, d);
            dmax = fmax(dmax, d);
        }
        if (dmin < 1e-10 * dmax) p->ggev = 1;
    }
    /* workspace query */
    double wq = 0;
    lapack_int ld = (lapack_int)N;
    if (p->ggev)
        info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', ld, p->A, ld, p->B, ld, p->wr, p->wi, p->beta, NULL, 1,
                                  p->VR, ld, &wq, -1);
    else
        info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', ld, p->A, ld, p->wr, p->wi, NULL, 1, p->VR, ld, &wq, -1);
    if (info != 0) {
        rc = hdd_error_set(err, HDD_ELAPACK, NULL, 0, "eigen workspace query failed (info %d)", (int)info);
        goto fail;
    }
    p->lwork = (lapack_int)wq;
    p->work = hdd_mem_malloc(a, (size_t)p->lwork * sizeof(double));
    if (!p->work) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    HDD_MEM_FREE_ALL(ta, Mf, Gf, Kf);
    *out = p;
    return HDD_OK;
fail:
    HDD_MEM_FREE_ALL(ta, Mf, Gf, Kf);
    hdd_rotordyn_plan_free(p);
    return rc;
}

static int cand_cmp(const void *a, const void *b)
{
    double x = ((const cand *)a)->wd, y = ((const cand *)b)->wd;
    return (x > y) - (x < y);
}

int rd_speed_matrices(hdd_rotordyn_plan *p, double omega, hdd_error *err)
{
    return rd_speed_fill(p, omega, p->K0, p->G, p->n * p->n, 0, p->n, p->K, p->D, err);
}

int hdd_rotordyn_solve(hdd_rotordyn_plan *p, double omega, hdd_rd_modes *md, hdd_error *err)
{
    if (p->banded) return rd_solve_arpack(p, omega, md, err);
    size_t n = p->n, N = 2 * n;
    lapack_int ln = (lapack_int)n, lN = (lapack_int)N, info;
    int rc = rd_speed_matrices(p, omega, err);
    if (rc) return rc;
    for (size_t i = 0; i < n * n; i++)
        if (!isfinite(p->K[i]) || !isfinite(p->D[i]))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "non-finite matrix entry at %g rad/s", omega);
    /* A = [0 I; X Y] */
    memset(p->A, 0, N * N * sizeof(double));
    for (size_t i = 0; i < n; i++)
        p->A[i + N * (n + i)] = 1;
    if (!p->ggev) {
        /* X = -M^-1 K, Y = -M^-1 D by the Cholesky factor */
        memcpy(p->T, p->K, n * n * sizeof(double));
        LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', ln, ln, p->L, ln, p->T, ln);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                p->A[(n + i) + N * j] = -p->T[i + n * j];
        memcpy(p->T, p->D, n * n * sizeof(double));
        LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'U', ln, ln, p->L, ln, p->T, ln);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                p->A[(n + i) + N * (n + j)] = -p->T[i + n * j];
        info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', lN, p->A, lN, p->wr, p->wi, NULL, 1, p->VR, lN, p->work,
                                  p->lwork);
        for (size_t i = 0; i < N; i++)
            p->beta[i] = 1;
    } else {
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++) {
                p->A[(n + i) + N * j] = -p->K[i + n * j];
                p->A[(n + i) + N * (n + j)] = -p->D[i + n * j];
            }
        memset(p->B, 0, N * N * sizeof(double));
        for (size_t i = 0; i < n; i++)
            p->B[i * (N + 1)] = 1;
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                p->B[(n + i) + N * (n + j)] = p->M[i + n * j];
        info = LAPACKE_dggev_work(LAPACK_COL_MAJOR, 'N', 'V', lN, p->A, lN, p->B, lN, p->wr, p->wi, p->beta, NULL, 1,
                                  p->VR, lN, p->work, p->lwork);
    }
    if (info != 0)
        return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "%s failed at %g rad/s (info %d)", p->ggev ? "dggev" : "dgeev",
                             omega, (int)info);
    return rd_collect(p, omega, N, p->VR, N, md, err);
}

/* dense |(s^2 M + s D + K) x|_inf and the inf-norms of K and D at this speed */
static double dense_residual(const hdd_rotordyn_plan *p, double complex s, const double complex *x)
{
    size_t n = p->n;
    double rmax = 0;
    for (size_t i = 0; i < n; i++) {
        double complex acc = 0;
        for (size_t j = 0; j < n; j++)
            acc += (s * s * p->M[i + n * j] + s * p->D[i + n * j] + p->K[i + n * j]) * x[j];
        rmax = fmax(rmax, cabs(acc));
    }
    return rmax;
}

double hdd_rotordyn_root_floor(double Mnorm, double Dnorm, double Knorm)
{
    return Mnorm > 0 ? sqrt(Knorm / Mnorm) + Dnorm / Mnorm : 0;
}

int hdd_rotordyn_root_is_mode(const hdd_rotordyn_opts *o, double s_re, double s_im, double floor)
{
    double wn = hypot(s_re, s_im);
    return s_im > o->wd_tol * floor && s_im > sqrt(1 - o->zeta_max * o->zeta_max) * wn;
}

int rd_collect(hdd_rotordyn_plan *p, double omega, size_t N, const double *VR, size_t ldv, hdd_rd_modes *md,
               hdd_error *err)
{
    size_t n = p->n, nf = p->nfull;
    double Knorm, Dnorm;
    if (p->banded) {
        Knorm = rd_band_norm(p, p->Kb);
        Dnorm = rd_band_norm(p, p->Db);
    } else {
        Knorm = norm_inf(p->K, n);
        Dnorm = norm_inf(p->D, n);
    }
    /* which roots are vibration modes: one rule for both paths, from this root and the norms of
     * the problem only, never from the other roots a path happened to compute (rotordyn.h) */
    const double floor = hdd_rotordyn_root_floor(p->Mnorm, Dnorm, Knorm);
    size_t nc = 0;
    for (size_t i = 0; i < N; i++) {
        double mod = hypot(p->wr[i], p->wi[i]);
        if (!isfinite(mod)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "NaN eigenvalue at %g rad/s", omega);
        if (!(fabs(p->beta[i]) > 1e-12 * mod)) continue; /* infinite */
        /* dggev may return a negative beta: then the member with wi < 0 has wd > 0 */
        double sr = p->wr[i] / p->beta[i], wd = p->wi[i] / p->beta[i];
        if (hdd_rotordyn_root_is_mode(&p->o, sr, wd, floor)) {
            p->c[nc].wd = wd;
            p->c[nc].col = i;
            nc++;
        }
    }
    qsort(p->c, nc, sizeof(cand), cand_cmp);
    size_t nm = nc < p->o.nmodes ? nc : p->o.nmodes;
    md->nmodes = nm;
    md->omega = omega;
    md->residual = 0;
    md->complete_zeta = 1; /* every root is there (the ARPACK path restates it) */
    const hdd_rotordyn_model *m = p->m;
    for (size_t k = 0; k < nm; k++) {
        size_t col = p->c[k].col;
        double b = p->beta[col];
        double sr = p->wr[col] / b, si = p->wi[col] / b;
        /* the eigenvector of wr + i wi: columns col (Re) and col+1 (Im) when wi > 0; for
         * wi < 0 it is the conjugate of the pair's first */
        size_t c0 = p->wi[col] > 0 ? col : col - 1;
        double sg = p->wi[col] > 0 ? 1 : -1;
        double big = 0;
        size_t ibig = 0;
        for (size_t i = 0; i < n; i++) {
            p->x[i] = VR[i + ldv * c0] + sg * I * VR[i + ldv * (c0 + 1)];
            if (cabs(p->x[i]) > big) {
                big = cabs(p->x[i]);
                ibig = i;
            }
        }
        double nrm = 0;
        for (size_t i = 0; i < n; i++)
            nrm += creal(p->x[i] * conj(p->x[i]));
        nrm = sqrt(nrm);
        if (!(nrm > 0)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "zero eigenvector at %g rad/s", omega);
        double complex ph = conj(p->x[ibig]) / cabs(p->x[ibig]) / nrm;
        for (size_t i = 0; i < n; i++)
            p->x[i] *= ph;
        /* residual of the quadratic problem */
        double complex s = sr + I * si;
        double rmax = p->banded ? rd_band_residual(p, s, p->x) : dense_residual(p, s, p->x);
        double xmax = 0;
        for (size_t i = 0; i < n; i++)
            xmax = fmax(xmax, cabs(p->x[i]));
        double scale = (si * si + sr * sr) * p->Mnorm + hypot(sr, si) * Dnorm + Knorm;
        md->residual = fmax(md->residual, rmax / (scale * xmax));
        md->s_re[k] = sr;
        md->s_im[k] = si;
        md->wn[k] = hypot(sr, si);
        md->wd[k] = si;
        md->zeta[k] = -sr / md->wn[k];
        md->logdec[k] = -2 * M_PI * sr / si;
        double *re = md->shape_re + k * nf, *im = md->shape_im + k * nf;
        memset(re, 0, nf * sizeof(double));
        memset(im, 0, nf * sizeof(double));
        for (size_t i = 0; i < n; i++) {
            re[p->free_of[i]] = creal(p->x[i]);
            im[p->free_of[i]] = cimag(p->x[i]);
        }
        /* whirl: every node whose orbit is not negligible votes */
        double amax = 0;
        for (size_t j = 0; j < m->nnodes; j++)
            amax = fmax(amax, hypot(hypot(re[4 * j], im[4 * j]), hypot(re[4 * j + 1], im[4 * j + 1])));
        int fw = 0, bw = 0;
        for (size_t j = 0; j < m->nnodes; j++) {
            double a = hypot(hypot(re[4 * j], im[4 * j]), hypot(re[4 * j + 1], im[4 * j + 1]));
            if (!(a > 1e-3 * amax)) continue;
            int d = hdd_rotordyn_orbit(re[4 * j], im[4 * j], re[4 * j + 1], im[4 * j + 1], NULL, NULL);
            fw += d > 0;
            bw += d < 0;
        }
        md->whirl[k] = fw && !bw ? HDD_RD_FORWARD : bw && !fw ? HDD_RD_BACKWARD : HDD_RD_MIXED;
    }
    return HDD_OK;
}
