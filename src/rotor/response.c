/* response.c: steady-state forced response of the spindle by modal superposition,
 * thesis eqs. (4.26)-(4.40), and by a direct complex solve for verification.
 *
 * Whirl: unbalance force m_i e_i w^2 at disk i with phase phi_i, F = Im(m e w^2 e^{i(wt+phi)}).
 * Torsion: motor torque T_m at station 1 at frequency w_t (an order of the running speed, or
 * fixed). With mass-normalised modes Phi and modal damping zeta_k:
 *     P_k = (Phi^T F)_k / (w_k^2 - w^2 + 2 i zeta_k w_k w),   X = Phi P      (4.40, 4.35)
 * and the equivalent physical damping C = M Phi diag(2 zeta_k w_k) Phi^T M. */
#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "hddyn/rotor.h"

/* What one chain's response needs, computed once; read only after hdd_rotor_plan_create. */
typedef struct chain_plan {
    hdd_rotor_modes *modes;
    double *M, *K, *C;       /* n x n */
    double *zeta;            /* n */
    double complex *F0;      /* forcing amplitude pattern (whirl: me e^{i phi}, torsion: unit at station 1) */
} chain_plan;

struct hdd_rotor_plan {
    hdd_allocator alloc; /* of the context it was made with: everything it holds */
    size_t n;
    chain_plan ch[2];
    double torque_amp, torque_order, torque_freq_hz;
};

/* What a response call writes, one per thread. */
typedef struct chain_work {
    double complex *P; /* n, modal amplitudes (the direct solve's right-hand side and solution) */
    double complex *D; /* n x n, dynamic stiffness of the direct solve */
    lapack_int *ipiv;  /* n */
} chain_work;

struct hdd_rotor_work {
    hdd_allocator alloc; /* of the context it was made with */
    size_t n;
    chain_work ch[2];
};

static void chain_free(const hdd_allocator *a, chain_plan *c)
{
    hdd_rotor_modes_free(c->modes);
    HDD_MEM_FREE_ALL(a, c->M, c->K, c->C, c->zeta, c->F0);
}

void hdd_rotor_plan_free(hdd_rotor_plan *p)
{
    if (!p) return;
    const hdd_allocator a = p->alloc;
    chain_free(&a, &p->ch[0]);
    chain_free(&a, &p->ch[1]);
    hdd_mem_free(&a, p);
}

void hdd_rotor_work_free(hdd_rotor_work *w)
{
    if (!w) return;
    const hdd_allocator a = w->alloc;
    for (int c = 0; c < 2; c++) {
        HDD_MEM_FREE_ALL(&a, w->ch[c].P, w->ch[c].D, w->ch[c].ipiv);
    }
    hdd_mem_free(&a, w);
}

int hdd_rotor_work_create(const hdd_rotor_plan *p, hdd_rotor_work **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rotor_work *w = hdd_mem_calloc(a, 1, sizeof *w);
    if (!w) return hdd_error_nomem(err);
    w->alloc = *a;
    a = &w->alloc;
    size_t n = w->n = p->n;
    for (int c = 0; c < 2; c++) {
        w->ch[c].P = hdd_mem_calloc(a, n, sizeof(double complex));
        w->ch[c].D = hdd_mem_calloc(a, n * n, sizeof(double complex));
        w->ch[c].ipiv = hdd_mem_calloc(a, n, sizeof(lapack_int));
        if (!w->ch[c].P || !w->ch[c].D || !w->ch[c].ipiv) {
            hdd_rotor_work_free(w);
            return hdd_error_nomem(err);
        }
    }
    *out = w;
    return HDD_OK;
}

const hdd_rotor_modes *hdd_rotor_plan_modes(const hdd_rotor_plan *p, hdd_rotor_chain chain)
{
    return p->ch[chain].modes;
}

/* One chain of the plan, its arrays from a (the plan's allocator, err's: the modes come from it) */
static int chain_init(const hdd_allocator *a, chain_plan *c, const hdd_rotor_model *m, hdd_rotor_chain chain,
                      const double *zeta, hdd_error *err)
{
    size_t n = m->n;
    int rc = hdd_rotor_modes_solve(m, chain, &c->modes, err);
    if (rc) return rc;
    c->M = hdd_mem_malloc(a, n * n * sizeof(double));
    c->K = hdd_mem_malloc(a, n * n * sizeof(double));
    c->C = hdd_mem_calloc(a, n * n, sizeof(double));
    c->zeta = hdd_mem_malloc(a, n * sizeof(double));
    c->F0 = hdd_mem_calloc(a, n, sizeof(double complex));
    if (!c->M || !c->K || !c->C || !c->zeta || !c->F0) return hdd_error_nomem(err);
    hdd_rotor_assemble(m, chain, c->M, c->K);
    for (size_t k = 0; k < n; k++) {
        double z = zeta ? zeta[k] : 0.0;
        if (!(isfinite(z) && z >= 0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "damping ratio of mode %zu must be >= 0 and finite", k + 1);
        c->zeta[k] = z;
    }
    /* C = (M Phi) diag(2 zeta w) (M Phi)^T ; M is diagonal in this model but do it generally */
    const double *Phi = c->modes->shapes;
    for (size_t k = 0; k < n; k++) {
        double d = 2.0 * c->zeta[k] * c->modes->omega[k];
        if (d == 0) continue;
        for (size_t i = 0; i < n; i++) {
            double mpi = 0;
            for (size_t l = 0; l < n; l++) mpi += c->M[i + n * l] * Phi[l + n * k];
            for (size_t j = 0; j < n; j++) {
                double mpj = 0;
                for (size_t l = 0; l < n; l++) mpj += c->M[j + n * l] * Phi[l + n * k];
                c->C[i + n * j] += d * mpi * mpj;
            }
        }
    }
    return HDD_OK;
}

int hdd_rotor_plan_create(const hdd_rotor_model *m, const hdd_rotor_excitation *ex, hdd_rotor_plan **out,
                          hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rotor_plan *p = hdd_mem_calloc(a, 1, sizeof *p);
    if (!p) return hdd_error_nomem(err);
    p->alloc = *a;
    a = &p->alloc;
    p->n = m->n;
    int rc = chain_init(a, &p->ch[0], m, HDD_ROTOR_WHIRL, ex ? ex->zeta_whirl : NULL, err);
    if (!rc) rc = chain_init(a, &p->ch[1], m, HDD_ROTOR_TORSION, ex ? ex->zeta_torsion : NULL, err);
    if (rc) {
        hdd_rotor_plan_free(p);
        return rc;
    }
    const double deg = acos(-1.0) / 180.0;
    for (size_t i = 0; i < m->n; i++) {
        double me = ex && ex->me ? ex->me[i] : 0.0;
        double ph = ex && ex->phase_deg ? ex->phase_deg[i] * deg : 0.0;
        if (!isfinite(me) || !isfinite(ph)) {
            hdd_rotor_plan_free(p);
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "unbalance of disk %zu is not finite", i + 1);
        }
        p->ch[0].F0[i] = me * cexp(I * ph);
    }
    p->ch[1].F0[0] = 1.0;
    if (ex) {
        p->torque_amp = ex->torque_amp;
        p->torque_order = ex->torque_order;
        p->torque_freq_hz = ex->torque_freq_hz;
    }
    if (!isfinite(p->torque_amp) || !isfinite(p->torque_order) || !isfinite(p->torque_freq_hz)) {
        hdd_rotor_plan_free(p);
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "torque excitation is not finite");
    }
    *out = p;
    return HDD_OK;
}

/* forcing frequency (rad/s) and scale of each chain at running speed w */
static void forcing(const hdd_rotor_plan *p, double w, double *wf, double *scale)
{
    wf[0] = w;
    scale[0] = w * w;
    wf[1] = p->torque_order > 0 ? p->torque_order * w : 2.0 * acos(-1.0) * p->torque_freq_hz;
    scale[1] = p->torque_amp;
}

/* X = Phi P with P_k of eq. (4.40), one chain at forcing frequency wf (rad/s). */
static int chain_modal(const chain_plan *ch, chain_work *cw, size_t n, double wf, double scale, double *re,
                       double *im)
{
    const double *Phi = ch->modes->shapes;
    /* Undamped resonance. The computed w_k^2 are uncertain by about residual * w_max^2
     * (the residual is relative to |K|, and |K| / |M| ~ w_max^2 here); a denominator
     * below that bound (x 64 n for the accumulation in the eigensolver) is zero to the
     * accuracy of the modes: the response is then rounding noise (1e10 m at the critical
     * speed of an undamped spindle) and the dynamic stiffness is singular. */
    double wmax = ch->modes->omega[n - 1];
    double den_floor = 64.0 * (double)n * fmax(ch->modes->residual, DBL_EPSILON) * wmax * wmax;
    for (size_t k = 0; k < n; k++) {
        double complex sigma = 0;
        for (size_t i = 0; i < n; i++) sigma += Phi[i + n * k] * ch->F0[i];
        double wk = ch->modes->omega[k];
        double complex den = wk * wk - wf * wf + 2.0 * I * ch->zeta[k] * wk * wf;
        if (!(cabs(den) > den_floor)) return HDD_ESINGULAR;
        cw->P[k] = scale * sigma / den;
    }
    for (size_t i = 0; i < n; i++) {
        double complex x = 0;
        for (size_t k = 0; k < n; k++) x += Phi[i + n * k] * cw->P[k];
        if (!isfinite(creal(x)) || !isfinite(cimag(x))) return HDD_ENUMERIC;
        re[i] = creal(x);
        im[i] = cimag(x);
    }
    return HDD_OK;
}

/* (K - wf^2 M + i wf C) X = scale F0 by LU, one chain. */
static int chain_direct(const chain_plan *ch, chain_work *cw, size_t n, double wf, double scale, double *re,
                        double *im)
{
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
            cw->D[i + n * j] = ch->K[i + n * j] - wf * wf * ch->M[i + n * j] + I * wf * ch->C[i + n * j];
    for (size_t i = 0; i < n; i++) cw->P[i] = scale * ch->F0[i];
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, (lapack_complex_double *)cw->D, (lapack_int)n,
                                    cw->ipiv, (lapack_complex_double *)cw->P, (lapack_int)n);
    if (info > 0) return HDD_ESINGULAR;
    if (info < 0) return HDD_ELAPACK;
    for (size_t i = 0; i < n; i++) {
        re[i] = creal(cw->P[i]);
        im[i] = cimag(cw->P[i]);
    }
    return HDD_OK;
}

typedef int (*chain_solver)(const chain_plan *ch, chain_work *cw, size_t n, double wf, double scale, double *re,
                            double *im);

/* Both chains at running speed speed_rpm, each by solve. */
static int respond(const hdd_rotor_plan *p, hdd_rotor_work *w, double speed_rpm, chain_solver solve, double *xw_re,
                   double *xw_im, double *xt_re, double *xt_im)
{
    if (w->n != p->n) return HDD_EINVAL;
    double om = 2.0 * acos(-1.0) * speed_rpm / 60.0, wf[2], scale[2];
    forcing(p, om, wf, scale);
    double *re[2] = {xw_re, xt_re}, *im[2] = {xw_im, xt_im};
    for (int c = 0; c < 2; c++) {
        int rc = solve(&p->ch[c], &w->ch[c], p->n, wf[c], scale[c], re[c], im[c]);
        if (rc) return rc;
    }
    return HDD_OK;
}

int hdd_rotor_response_modal(const hdd_rotor_plan *p, hdd_rotor_work *w, double speed_rpm, double *xw_re,
                             double *xw_im, double *xt_re, double *xt_im)
{
    return respond(p, w, speed_rpm, chain_modal, xw_re, xw_im, xt_re, xt_im);
}

int hdd_rotor_response_direct(const hdd_rotor_plan *p, hdd_rotor_work *w, double speed_rpm, double *xw_re,
                              double *xw_im, double *xt_re, double *xt_im)
{
    return respond(p, w, speed_rpm, chain_direct, xw_re, xw_im, xt_re, xt_im);
}
