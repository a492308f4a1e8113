/* modal.c: modal analysis of an FE model (theory.md 5.5-5.6): assembly, choice of solver
 * and shift, then the modal quantities: shapes on all nodes, generalised masses,
 * participation factors and effective masses for the six rigid-body directions about a
 * reference point, eigen-residuals, and the rigid-body mass properties of the model. */
#include "fe/fe_internal.h"

#include "hddyn/eig.h"

#include <ctype.h>
#include <math.h>
#include <string.h>
#include <strings.h>

/* Largest model the dense path takes when it must (every finite mode of a model whose mass
 * sits on few DOFs): four n x n matrices, 3.2 GB at 10000 free DOFs. */
#define HDD_FE_DENSE_LIMIT 10000

void hdd_fe_options_default(hdd_fe_options *o)
{
    memset(o, 0, sizeof *o);
    o->dof_mask = HDD_FE_DOF_ALL;
    o->solver = HDD_FE_SOLVER_AUTO;
    o->dense_max = 500;
    o->shift = -1.0;
    o->tol = 1e-10;
    o->maxiter = 1000;
    o->zero_tol = 1e-13;
}

int hdd_fe_dofs_parse(const char *list, unsigned *mask, hdd_error *err)
{
    static const char *const names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
    unsigned m = 0;
    const char *p = list ? list : "";
    while (*p) {
        while (*p == ',' || isspace((unsigned char)*p))
            p++;
        if (!*p) break;
        const char *q = p;
        while (*q && *q != ',' && !isspace((unsigned char)*q))
            q++;
        size_t len = (size_t)(q - p);
        int found = 0;
        if (len == 3 && strncasecmp(p, "all", 3) == 0) {
            m |= HDD_FE_DOF_ALL;
            found = 1;
        }
        for (int d = 0; d < 6 && !found; d++)
            if ((len == 2 && strncasecmp(p, names[d], 2) == 0) || (len == 1 && *p == (char)('1' + d))) {
                m |= 1u << d;
                found = 1;
            }
        if (!found)
            return hdd_error_set(err, HDD_EUSAGE, NULL, 0,
                                 "unknown degree of freedom '%.*s' (use ux, uy, uz, rx, ry, rz, 1-6 or all)", (int)len,
                                 p);
        p = q;
    }
    if (m == 0) return hdd_error_set(err, HDD_EUSAGE, NULL, 0, "empty degree-of-freedom list");
    *mask = m;
    return HDD_OK;
}

void hdd_fe_modes_free(hdd_fe_modes *r)
{
    if (!r) return;
    hdd_allocator a = r->alloc; /* r itself is freed through it last */
    HDD_MEM_FREE_ALL(&a, r->omega2, r->freq_hz, r->rigid, r->shape, r->gen_mass, r->residual, r->partic, r->eff_mass,
                     r);
}

/* Rigid-body vector d (0..5: ux uy uz rx ry rz about ref) at node DOF (x, dof). */
static double rigid_value(int d, const double *x, const double *ref, int dof)
{
    if (d < 3) return dof == d ? 1.0 : 0.0;
    if (dof >= 3) return dof == d ? 1.0 : 0.0;
    double rr[3] = {x[0] - ref[0], x[1] - ref[1], x[2] - ref[2]};
    int a = d - 3; /* displacement = e_a x rr */
    double e[3] = {0, 0, 0};
    e[a] = 1.0;
    double u[3] = {e[1] * rr[2] - e[2] * rr[1], e[2] * rr[0] - e[0] * rr[2], e[0] * rr[1] - e[1] * rr[0]};
    return u[dof];
}

/* 6x6 R^T M_all R about ref. */
static int rigid_mass(const hdd_allocator *al, const hdd_fe_model *m, const hdd_fe_system *s, const double *ref,
                      double *out)
{
    size_t nd = s->ndof_all;
    double *R = hdd_mem_malloc(al, 6 * nd * sizeof *R), *MR = hdd_mem_malloc(al, nd * sizeof *MR);
    if (!R || !MR) {
        hdd_mem_free(al, R);
        hdd_mem_free(al, MR);
        return HDD_ENOMEM;
    }
    for (int d = 0; d < 6; d++)
        for (size_t i = 0; i < nd; i++)
            R[(size_t)d * nd + i] = rigid_value(d, m->nodes[i / 6].x, ref, (int)(i % 6));
    for (int b = 0; b < 6; b++) {
        hdd_fe_csc_symv(&s->M_all, R + (size_t)b * nd, MR);
        for (int a = 0; a < 6; a++) {
            double sum = 0;
            for (size_t i = 0; i < nd; i++)
                sum += R[(size_t)a * nd + i] * MR[i];
            out[b * 6 + a] = sum;
        }
    }
    hdd_mem_free(al, R);
    hdd_mem_free(al, MR);
    return HDD_OK;
}

static int choose_ref(const hdd_allocator *a, const hdd_fe_model *m, const hdd_fe_system *s, const hdd_fe_options *opt,
                      double *ref)
{
    if (opt->has_ref) {
        memcpy(ref, opt->ref, 3 * sizeof *ref);
        return HDD_OK;
    }
    /* centroid of the nodes that carry a boundary condition */
    double c[3] = {0, 0, 0};
    size_t cnt = 0;
    hdd_fe_bc_iter it = {0};
    const hdd_fe_boundary *b;
    long ni;
    while (hdd_fe_bc_next(m, &it, &b, &ni)) {
        for (int d = 0; d < 3; d++)
            c[d] += m->nodes[ni].x[d];
        cnt++;
    }
    if (cnt > 0) {
        for (int d = 0; d < 3; d++)
            ref[d] = c[d] / (double)cnt;
        return HDD_OK;
    }
    /* no constraint: centre of mass */
    double zero[3] = {0, 0, 0}, rb[36];
    if (rigid_mass(a, m, s, zero, rb) != HDD_OK) return HDD_ENOMEM;
    double mass = (rb[0] + rb[7] + rb[14]) / 3.0;
    if (!(mass > 0)) { /* only rotary inertia: no centre of mass, use the origin */
        ref[0] = ref[1] = ref[2] = 0;
        return HDD_OK;
    }
    ref[0] = rb[5 * 6 + 1] / mass;
    ref[1] = rb[3 * 6 + 2] / mass;
    ref[2] = rb[4 * 6 + 0] / mass;
    return HDD_OK;
}

/* Dense copy (upper triangle) of a free-DOF CSC matrix. */
static void to_dense(const hdd_fe_csc *A, double *D)
{
    size_t n = A->n;
    memset(D, 0, n * n * sizeof *D);
    for (size_t j = 0; j < n; j++)
        for (size_t p = A->colptr[j]; p < A->colptr[j + 1]; p++)
            D[j * n + A->rowind[p]] = A->val[p];
}

static double diag_of(const hdd_fe_csc *A, size_t j)
{
    return A->val[A->colptr[j + 1] - 1];
}

static double norm2(const double *v, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

/* 1-norm (max absolute column sum) of a symmetric upper-stored matrix; w: n scratch. */
static double norm1(const hdd_fe_csc *A, double *w)
{
    memset(w, 0, A->n * sizeof *w);
    for (size_t j = 0; j < A->n; j++)
        for (size_t p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
            size_t i = A->rowind[p];
            w[j] += fabs(A->val[p]);
            if (i != j) w[i] += fabs(A->val[p]);
        }
    double mx = 0;
    for (size_t j = 0; j < A->n; j++)
        mx = fmax(mx, w[j]);
    return mx;
}

/* Solves for nev modes with shift sigma; returns lambda and M-orthonormal X (n x nev).
 * nmass: free DOFs that carry mass, which bounds the rank of M: the shift-invert operator
 * (K - sigma M)^-1 M has at most that rank, so its Krylov spaces cannot hold more Lanczos
 * vectors (more would break ARPACK down on massless members, info -9999). */
static int solve(const hdd_fe_system *s, const hdd_fe_options *opt, int dense, double sigma, int strict, size_t nev,
                 size_t nmass, double *lambda, double *X, hdd_error *err)
{
    size_t n = s->ndof;
    if (dense) {
        const hdd_allocator *a = hdd_error_allocator(err);
        double *Kd = hdd_mem_malloc(a, n * n * sizeof *Kd), *Md = hdd_mem_malloc(a, n * n * sizeof *Md);
        if (!Kd || !Md) {
            hdd_mem_free(a, Kd);
            hdd_mem_free(a, Md);
            return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for the dense matrices (%zu DOFs)", n);
        }
        to_dense(&s->K, Kd);
        to_dense(&s->M, Md);
        int rc = hdd_eig_dense(n, Kd, Md, n, sigma, nev, lambda, X, n, err);
        hdd_mem_free(a, Kd);
        hdd_mem_free(a, Md);
        return rc;
    }
    hdd_eig_sparse_opts so;
    hdd_eig_sparse_opts_default(&so);
    so.tol = opt->tol;
    so.maxiter = opt->maxiter;
    so.cancel = opt->cancel;
    so.allow_ldlt = !strict;
    so.ncv = 2 * nev + 1 > nev + 20 ? 2 * nev + 1 : nev + 20;
    if (so.ncv > nmass) so.ncv = nmass; /* > nev: the caller solves nev >= nmass densely */
    return hdd_eig_sparse(n, s->K.colptr, s->K.rowind, s->K.val, s->M.val, sigma, nev, &so, lambda, X, n, NULL, err);
}

int hdd_fe_modes_limited(const hdd_fe_modes *r)
{
    return r && r->nmodes_requested > r->nmodes_finite;
}

/* The state of one modal analysis while its steps run (hdd_fe_modal below). */
typedef struct modal_run {
    const hdd_allocator *a; /* the call's allocator: the temporaries */
    const hdd_fe_model *m;
    hdd_fe_options opt;
    hdd_fe_system *s;
    size_t n;          /* free DOFs */
    size_t nmass;      /* free DOFs that carry mass: the rank of M */
    double lam_ref;    /* spectrum scale */
    int want;          /* modes wanted */
    int window;        /* the deck's *FREQUENCY gives a band */
    int dense;         /* dense LAPACK (1) or sparse ARPACK (0) */
    int auto_shift;    /* the shift is ours (a small negative one), not the caller's */
    size_t nev;        /* eigenpairs computed */
    double sigma;      /* shift */
    double *lambda, *X; /* nev eigenvalues, n x nev M-orthonormal vectors */
} modal_run;

/* Spectrum scale lambda_ref = max K_ii / M_ii over the translational DOFs (over all DOFs
 * when no translation has mass): rotations of thin shells carry thickness-shear ratios
 * 12 kappa G / (rho t^2) that would make the scale, and so the shift and the zero-mode
 * threshold, meaningless for the flexural modes. Also the mass rank. */
static int spectrum_scale(modal_run *mr, hdd_error *err)
{
    const hdd_fe_system *s = mr->s;
    double lam_ref = 0, lam_all = 0;
    size_t nmass = 0;
    for (size_t i = 0; i < s->ndof_all; i++) {
        if (s->eq[i] < 0) continue;
        size_t j = (size_t)s->eq[i];
        double kd = diag_of(&s->K, j), md = diag_of(&s->M, j);
        if (md > 0) {
            nmass++;
            if (kd / md > lam_all) lam_all = kd / md;
            if (i % 6 < 3 && kd / md > lam_ref) lam_ref = kd / md;
        }
    }
    if (!(lam_ref > 0)) lam_ref = lam_all;
    if (nmass == 0) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the free degrees of freedom carry no mass");
    if (!(lam_ref > 0)) lam_ref = 1.0;
    mr->lam_ref = lam_ref;
    mr->nmass = nmass;
    return HDD_OK;
}

/* Which solver, how many eigenpairs and which shift. */
static int choose_solver(modal_run *mr, hdd_error *err)
{
    const hdd_fe_options *opt = &mr->opt;
    const hdd_fe_frequency *fr = &mr->m->frequency;
    size_t n = mr->n, nmass = mr->nmass;
    mr->window = fr->present && (fr->has_fmin || fr->has_fmax);
    mr->dense = opt->solver == HDD_FE_SOLVER_DENSE || (opt->solver == HDD_FE_SOLVER_AUTO && n <= opt->dense_max);
    mr->nev = (size_t)mr->want;
    mr->sigma = opt->shift >= 0 ? opt->shift : -1e-12 * mr->lam_ref;
    if (mr->window && fr->has_fmin && fr->fmin_hz > 0) {
        if (mr->dense)
            mr->nev = nmass; /* small: all finite modes, filtered below */
        else {
            mr->nev = 2 * (size_t)mr->want;
            if (opt->shift < 0) mr->sigma = pow(2 * M_PI * fr->fmin_hz, 2);
        }
    }
    /* At most nmass finite modes exist (the rank of M): more are not computed, and the
     * result says so (nmodes_requested, nmodes_finite) for the caller to report. */
    if (mr->nev > nmass) mr->nev = nmass;
    /* ARPACK needs nev < ncv <= min(n, nmass) (see solve): every finite mode at once is a
     * dense problem, whichever solver was asked for, within the dense solver's size limit */
    if (!mr->dense && mr->nev >= nmass) {
        if (n > HDD_FE_DENSE_LIMIT)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                 "%zu modes wanted, but the %zu free DOFs carry mass at only %zu: the sparse solver "
                                 "finds at most %zu modes of such a model (ask for fewer)",
                                 (size_t)mr->want, n, nmass, nmass - 1);
        mr->dense = 1;
    }
    if (!mr->dense && mr->nev >= n) mr->dense = 1; /* ARPACK needs nev < n */
    mr->auto_shift = opt->shift < 0 && mr->sigma < 0;
    return HDD_OK;
}

/* The eigenpairs, moving an automatic shift further down while roundoff leaves K - sigma M
 * indefinite. */
static int solve_modes(modal_run *mr, hdd_error *err)
{
    size_t n = mr->n, nev = mr->nev;
    mr->lambda = hdd_mem_malloc(mr->a, nev * sizeof *mr->lambda);
    mr->X = hdd_mem_malloc(mr->a, n * nev * sizeof *mr->X);
    if (!mr->lambda || !mr->X)
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for %zu modes of %zu DOFs", nev, n);
    for (int attempt = 0;; attempt++) {
        hdd_error e2;
        hdd_error_init(&e2, mr->a);
        int rc = solve(mr->s, &mr->opt, mr->dense, mr->sigma, mr->auto_shift, nev, mr->nmass, mr->lambda, mr->X, &e2);
        if (rc == HDD_ESINGULAR && mr->auto_shift && attempt < 3) {
            mr->sigma *= 1e3; /* roundoff made K - sigma M indefinite: move further down */
            continue;
        }
        if (rc == HDD_ESINGULAR && mr->auto_shift)
            /* K - sigma M stays indefinite however far sigma moves down: a motion with neither
             * stiffness nor mass (massless parts free to move) makes the pencil singular */
            return hdd_error_set(err, rc, NULL, 0,
                                 "%s: the stiffness is singular where there is no mass (a mechanism: massless parts "
                                 "free to move); support them or give them mass",
                                 e2.msg);
        if (rc != HDD_OK) return hdd_error_set(err, e2.code, e2.file[0] ? e2.file : NULL, e2.line, "%s", e2.msg);
        return HDD_OK;
    }
}

/* A free structure factors with the tiny shift, but the elastic modes then carry errors of
 * order eps * lambda_ref / |sigma|. Re-solve with the shift at minus the first elastic
 * eigenvalue: K - sigma M is then as well conditioned as for a supported structure and the
 * rigid modes stay well separated. Keeps the first solution when the second fails. */
static void refine_free_shift(modal_run *mr)
{
    if (!mr->auto_shift) return;
    size_t n = mr->n, nev = mr->nev, first = nev;
    for (size_t k = 0; k < nev && first == nev; k++)
        if (!(fabs(mr->lambda[k]) < mr->opt.zero_tol * mr->lam_ref)) first = k;
    if (!(first > 0 && first < nev)) return;
    hdd_error e2;
    hdd_error_init(&e2, mr->a);
    double sigma2 = -mr->lambda[first];
    double *l2 = hdd_mem_malloc(mr->a, nev * sizeof *l2), *X2 = hdd_mem_malloc(mr->a, n * nev * sizeof *X2);
    if (l2 && X2 && solve(mr->s, &mr->opt, mr->dense, sigma2, 1, nev, mr->nmass, l2, X2, &e2) == HDD_OK) {
        hdd_mem_free(mr->a, mr->lambda);
        hdd_mem_free(mr->a, mr->X);
        mr->lambda = l2;
        mr->X = X2;
        mr->sigma = sigma2;
    } else {
        hdd_mem_free(mr->a, l2);
        hdd_mem_free(mr->a, X2);
    }
}

/* The reference point, the 6x6 rigid-body mass about it, total mass, centre of mass and
 * inertia. */
static int rigid_body_properties(const modal_run *mr, hdd_fe_modes *r, hdd_error *err)
{
    int rc = choose_ref(mr->a, mr->m, mr->s, &mr->opt, r->ref);
    if (rc != HDD_OK) return hdd_error_set(err, rc, NULL, 0, "cannot place the reference point (no mass?)");
    if (rigid_mass(mr->a, mr->m, mr->s, r->ref, r->rigid_mass) != HDD_OK)
        return hdd_error_nomem(err);
    const double *rb = r->rigid_mass;
    r->total_mass = (rb[0] + rb[7] + rb[14]) / 3.0;
    if (r->total_mass > 0) {
        r->com[0] = r->ref[0] + rb[5 * 6 + 1] / r->total_mass;
        r->com[1] = r->ref[1] + rb[3 * 6 + 2] / r->total_mass;
        r->com[2] = r->ref[2] + rb[4 * 6 + 0] / r->total_mass;
    }
    for (int b = 0; b < 3; b++)
        for (int a = 0; a < 3; a++)
            r->inertia[b * 3 + a] = rb[(3 + b) * 6 + 3 + a];
    return HDD_OK;
}

/* The computed modes inside the frequency window, ascending, at most `want`: their indices
 * into sel (nev + 1 entries); returns how many. */
static size_t select_modes(const modal_run *mr, size_t *sel)
{
    const hdd_fe_frequency *fr = &mr->m->frequency;
    size_t keep = 0;
    for (size_t k = 0; k < mr->nev && keep < (size_t)mr->want; k++) {
        double f = sqrt(fmax(mr->lambda[k], 0)) / (2 * M_PI);
        if (mr->window && fr->has_fmin && f < fr->fmin_hz) continue;
        if (mr->window && fr->has_fmax && f > fr->fmax_hz) continue;
        sel[keep++] = k;
    }
    return keep;
}

/* The result's per-mode arrays for nk modes (at least one entry each). */
static int modes_alloc(hdd_fe_modes *r, size_t nk, size_t nd)
{
    r->omega2 = hdd_mem_calloc(&r->alloc, nk, sizeof *r->omega2);
    r->freq_hz = hdd_mem_calloc(&r->alloc, nk, sizeof *r->freq_hz);
    r->rigid = hdd_mem_calloc(&r->alloc, nk, sizeof *r->rigid);
    r->shape = hdd_mem_calloc(&r->alloc, nd * nk, sizeof *r->shape);
    r->gen_mass = hdd_mem_calloc(&r->alloc, nk, sizeof *r->gen_mass);
    r->residual = hdd_mem_calloc(&r->alloc, nk, sizeof *r->residual);
    r->partic = hdd_mem_calloc(&r->alloc, 6 * nk, sizeof *r->partic);
    r->eff_mass = hdd_mem_calloc(&r->alloc, 6 * nk, sizeof *r->eff_mass);
    return r->omega2 && r->freq_hz && r->rigid && r->shape && r->gen_mass && r->residual && r->partic && r->eff_mass
               ? HDD_OK
               : HDD_ENOMEM;
}

/* Rigid-body influence vectors R (n x 6) on the free DOFs about r->ref, MR = M R, and the
 * total effective mass R_d^T M R_d of each direction. */
static void rigid_vectors(const modal_run *mr, hdd_fe_modes *r, double *R, double *MR)
{
    const hdd_fe_system *s = mr->s;
    size_t n = mr->n;
    for (size_t i = 0; i < s->ndof_all; i++) {
        if (s->eq[i] < 0) continue;
        for (int d = 0; d < 6; d++)
            R[(size_t)d * n + (size_t)s->eq[i]] = rigid_value(d, mr->m->nodes[i / 6].x, r->ref, (int)(i % 6));
    }
    for (int d = 0; d < 6; d++) {
        hdd_fe_csc_symv(&s->M, R + (size_t)d * n, MR + (size_t)d * n);
        double sum = 0;
        for (size_t i = 0; i < n; i++)
            sum += R[(size_t)d * n + i] * MR[(size_t)d * n + i];
        r->eff_total[d] = sum;
    }
}

/* Purify: elastic modes are M-orthogonal to the rigid ones in exact arithmetic; the
 * near-singular factor of a free structure leaves rigid-body components of relative size
 * eps * cond in them, which this Gram-Schmidt step removes. tmp: n scratch. */
static void purify(modal_run *mr, double *tmp)
{
    size_t n = mr->n;
    const double zlim = mr->opt.zero_tol * mr->lam_ref;
    for (size_t k = 0; k < mr->nev; k++) {
        if (fabs(mr->lambda[k]) < zlim) continue;
        double *phi = mr->X + k * n;
        for (size_t j = 0; j < mr->nev; j++) {
            if (!(fabs(mr->lambda[j]) < zlim)) continue;
            const double *z = mr->X + j * n;
            hdd_fe_csc_symv(&mr->s->M, z, tmp);
            double zz = 0, zp = 0;
            for (size_t i = 0; i < n; i++) {
                zz += z[i] * tmp[i];
                zp += phi[i] * tmp[i];
            }
            if (zz > 0)
                for (size_t i = 0; i < n; i++)
                    phi[i] -= zp / zz * z[i];
        }
    }
}

/* The diagonal of the model's bounding box. */
static double model_size(const hdd_fe_model *m)
{
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < m->nnodes; i++)
        for (int d = 0; d < 3; d++) {
            lo[d] = fmin(lo[d], m->nodes[i].x[d]);
            hi[d] = fmax(hi[d], m->nodes[i].x[d]);
        }
    return sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* Scales mode phi (free DOFs): largest translation component +1, or largest rotation when
 * the translations are roundoff (pure torsion): |u| < 1e-8 * size * |theta|. */
static void scale_mode(const hdd_fe_system *s, double size, double *phi, size_t n)
{
    double bigt = 0, valt = 0, bigr = 0, valr = 0;
    for (size_t i = 0; i < s->ndof_all; i++) {
        if (s->eq[i] < 0) continue;
        double v = phi[s->eq[i]];
        if (i % 6 < 3 && fabs(v) > bigt) {
            bigt = fabs(v);
            valt = v;
        } else if (i % 6 >= 3 && fabs(v) > bigr) {
            bigr = fabs(v);
            valr = v;
        }
    }
    double val = (bigt > 1e-8 * size * bigr) ? valt : valr;
    double sc = val != 0 ? 1.0 / val : 1.0;
    for (size_t i = 0; i < n; i++)
        phi[i] *= sc;
}

/* Mode q of the result from eigenpair k: scaled shape on all DOFs, generalised mass,
 * normwise backward error (Tisseur, Linear Algebra Appl. 309, 2000), participation factors
 * and effective masses. tmp1, tmp2: n scratch each. */
static int mode_result(modal_run *mr, hdd_fe_modes *r, size_t q, size_t k, const double *MR, double size,
                       double knorm, double mnorm, double *tmp1, double *tmp2, hdd_error *err)
{
    const hdd_fe_system *s = mr->s;
    size_t n = mr->n, nd = s->ndof_all;
    double *phi = mr->X + k * n;
    double lam = mr->lambda[k];
    int rigid = fabs(lam) < mr->opt.zero_tol * mr->lam_ref;
    scale_mode(s, size, phi, n);
    for (size_t i = 0; i < nd; i++)
        r->shape[q * nd + i] = s->eq[i] >= 0 ? phi[s->eq[i]] : 0.0;
    hdd_fe_csc_symv(&s->K, phi, tmp1);
    hdd_fe_csc_symv(&s->M, phi, tmp2);
    double gm = 0;
    for (size_t i = 0; i < n; i++)
        gm += phi[i] * tmp2[i];
    for (size_t i = 0; i < n; i++)
        tmp1[i] -= lam * tmp2[i];
    double res = norm2(tmp1, n) / ((knorm + fabs(lam) * mnorm) * norm2(phi, n) + 1e-300);
    r->omega2[q] = rigid ? 0.0 : lam;
    r->freq_hz[q] = sqrt(fmax(r->omega2[q], 0)) / (2 * M_PI);
    r->rigid[q] = rigid;
    r->nrigid += (size_t)rigid;
    r->gen_mass[q] = gm;
    r->residual[q] = res;
    for (int d = 0; d < 6; d++) {
        double L = 0;
        for (size_t i = 0; i < n; i++)
            L += phi[i] * MR[(size_t)d * n + i];
        r->partic[q * 6 + (size_t)d] = L / gm;
        r->eff_mass[q * 6 + (size_t)d] = L * L / gm;
    }
    if (!isfinite(res) || !isfinite(gm) || !(gm > 0))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "mode %zu is not finite or has no mass", q + 1);
    return HDD_OK;
}

/* The result from the solved eigenpairs: rigid-body properties, the selected modes with
 * their checks and participation. */
static int build_result(modal_run *mr, hdd_fe_modes *r, hdd_error *err)
{
    size_t n = mr->n, nd = mr->s->ndof_all;
    r->nnodes = mr->m->nnodes;
    r->ndof_free = n;
    r->nmodes_requested = (size_t)mr->want;
    r->nmodes_finite = mr->nmass;
    r->shift = mr->dense ? 0.0 : mr->sigma;
    snprintf(r->solver, sizeof r->solver, "%s", mr->dense ? "dense (LAPACK dsygvx)" : "sparse (ARPACK+CHOLMOD)");
    int rc = rigid_body_properties(mr, r, err);
    if (rc) return rc;
    const hdd_allocator *a = mr->a;
    size_t *sel = hdd_mem_malloc(a, (mr->nev + 1) * sizeof *sel);
    double *tmp1 = hdd_mem_malloc(a, n * sizeof *tmp1), *tmp2 = hdd_mem_malloc(a, n * sizeof *tmp2);
    double *R = hdd_mem_malloc(a, 6 * n * sizeof *R), *MR = hdd_mem_malloc(a, 6 * n * sizeof *MR);
    size_t keep = sel ? select_modes(mr, sel) : 0;
    r->nmodes = keep;
    if (!sel || !tmp1 || !tmp2 || !R || !MR || modes_alloc(r, keep ? keep : 1, nd)) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for the mode shapes");
        goto done;
    }
    rigid_vectors(mr, r, R, MR);
    purify(mr, tmp1);
    const double size = model_size(mr->m);
    const double knorm = norm1(&mr->s->K, tmp1), mnorm = norm1(&mr->s->M, tmp1);
    for (size_t q = 0; q < keep && !rc; q++)
        rc = mode_result(mr, r, q, sel[q], MR, size, knorm, mnorm, tmp1, tmp2, err);
done:
    HDD_MEM_FREE_ALL(a, sel, tmp1, tmp2, R, MR);
    return rc;
}

int hdd_fe_modal(const hdd_fe_model *m, const hdd_fe_options *opt_in, hdd_fe_modes **out, hdd_error *err)
{
    return hdd_fe_modal_into(m, opt_in, NULL, out, err);
}

int hdd_fe_modal_into(const hdd_fe_model *m, const hdd_fe_options *opt_in, const hdd_allocator *res, hdd_fe_modes **out,
                      hdd_error *err)
{
    *out = NULL;
    if (!res) res = hdd_error_allocator(err);
    modal_run mr;
    memset(&mr, 0, sizeof mr);
    mr.a = hdd_error_allocator(err);
    mr.m = m;
    if (opt_in)
        mr.opt = *opt_in;
    else
        hdd_fe_options_default(&mr.opt);
    const hdd_fe_options *opt = &mr.opt;
    if (opt->nmodes < 0 || !(opt->tol > 0) || opt->maxiter < 1 || !(opt->zero_tol >= 0) || !isfinite(opt->shift))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "invalid modal analysis options");
    mr.want = opt->nmodes > 0 ? opt->nmodes : (m->frequency.present ? m->frequency.nmodes : 10);
    int rc = hdd_fe_assemble(m, opt->dof_mask, &mr.s, err);
    if (rc != HDD_OK) return rc;
    mr.n = mr.s->ndof;
    hdd_fe_modes *r = NULL;
    if ((rc = spectrum_scale(&mr, err)) || (rc = choose_solver(&mr, err)) || (rc = solve_modes(&mr, err))) goto done;
    refine_free_shift(&mr);
    r = hdd_mem_calloc(res, 1, sizeof *r);
    if (!r) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    r->alloc = *res;
    rc = build_result(&mr, r, err);
done:
    hdd_mem_free(mr.a, mr.lambda);
    hdd_mem_free(mr.a, mr.X);
    hdd_fe_system_free(mr.s);
    if (rc) {
        hdd_fe_modes_free(r);
        return rc;
    }
    *out = r;
    return HDD_OK;
}
