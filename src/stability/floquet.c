/* floquet.c: periodic orbits of the clearance actuator by shooting, and their Floquet
 * multipliers from the monodromy matrix with saltation matrices (see stability.h and
 * docs/theory.md section 4).
 *
 * Within a regime the variational equation is d(dz)/dtau = A_s dz, so its fundamental matrix
 * over a segment is exp(A_s dtau). At a transition where Y_p crosses +-R the vector field
 * jumps (damping acts only in contact), and a perturbation that reaches the surface earlier
 * or later picks up the jump: the saltation matrix S = I + (f+ - f-) n^T / (n^T f-). */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "core/swap.h"
#include "hddyn/eig.h"
#include "hddyn/expm.h"
#include "hddyn/stability.h"


/* M - I with a reciprocal condition number below this is singular to the accuracy of M: the
 * monodromy matrix from expm over a period carries errors of 1e-13 to 1e-12 (measured: at an
 * undamped resonance with the runout, a multiplier that is exactly 1 came out 3.7e-13 from 1),
 * and the Newton step is then made of those errors (an "orbit" of 6e12 runout amplitudes). */
#define HDD_ORBIT_RCOND_MIN 1e-11

void hdd_floquet_opts_default(hdd_floquet_opts *o)
{
    o->transient_revs = 60;
    o->max_period = 16;
    o->tol = 1e-10;
    o->max_iter = 30;
}

/* C = A B, 4x4 column-major. */
static void mul4(const double *A, const double *B, double *C)
{
    double t[16];
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += A[i + 4 * k] * B[k + 4 * j];
            t[i + 4 * j] = s;
        }
    memcpy(C, t, sizeof t);
}

int hdd_stability_monodromy(const hdd_actuator_params *p, double tau0, const double z0[4], double T,
                            const hdd_actuator_event *ev, size_t nev, double M[16], hdd_error *err)
{
    hdd_actuator_regime reg[3];
    for (int s = -1; s <= 1; s++) {
        if (p->nd.R == 0 && s == 0) continue; /* no free flight without clearance */
        int rc = hdd_actuator_regime_get(p, s, &reg[s + 1], err);
        if (rc) return rc;
    }
    hdd_expm_work *w = NULL;
    int rc = hdd_expm_work_create(4, &w, err);
    if (rc) return rc;
    memset(M, 0, 16 * sizeof *M);
    for (int i = 0; i < 4; i++)
        M[i + 4 * i] = 1.0;
    const double n[4] = {1.0, 0.0, p->nd.L2, 0.0}; /* grad Y_p */
    int side = hdd_actuator_side_of(p, z0);
    double t = tau0, E[16];
    for (size_t k = 0; k < nev && !rc; k++) {
        const hdd_actuator_event *e = &ev[k];
        if (e->tau < t || e->tau > tau0 + T) {
            rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "monodromy: event %zu at tau %.17g is outside the period", k,
                               e->tau);
            break;
        }
        if ((rc = hdd_expm(w, 4, reg[side + 1].A, 4, e->tau - t, E, 4, err))) break;
        mul4(E, M, M);
        int next;
        if (p->nd.R == 0) {
            next = e->side; /* both sides are one regime: nothing jumps */
        } else if (e->kind == HDD_ACTUATOR_ONSET) {
            if (side != 0) {
                rc =
                    hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "monodromy: onset at tau %.17g while in contact", e->tau);
                break;
            }
            next = e->side;
        } else {
            if (side != e->side) {
                rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "monodromy: separation at tau %.17g from the other side",
                                   e->tau);
                break;
            }
            next = 0;
        }
        double fm[4], fp[4], d[4];
        hdd_actuator_field(p, side, e->tau, e->z, fm);
        hdd_actuator_field(p, next, e->tau, e->z, fp);
        double nf = 0, dmax = 0, fscale = 0;
        for (int i = 0; i < 4; i++) {
            d[i] = fp[i] - fm[i];
            nf += n[i] * fm[i];
            dmax = fmax(dmax, fabs(d[i]));
            fscale = fmax(fscale, fabs(fm[i]));
        }
        if (dmax > 0) {
            /* the crossing speed n^T f- is the impact velocity; at a grazing contact it vanishes
             * and the flow is not differentiable there */
            if (!(fabs(nf) > 1e-12 * (fscale > 0 ? fscale : 1))) {
                rc = hdd_error_set(
                    err, HDD_ENUMERIC, NULL, 0,
                    "monodromy: grazing transition at tau %.17g (crossing speed %.3g): no saltation matrix", e->tau,
                    nf);
                break;
            }
            double S[16];
            for (int j = 0; j < 4; j++)
                for (int i = 0; i < 4; i++)
                    S[i + 4 * j] = (i == j) + d[i] * n[j] / nf;
            mul4(S, M, M);
        }
        side = next;
        t = e->tau;
    }
    if (!rc && (rc = hdd_expm(w, 4, reg[side + 1].A, 4, tau0 + T - t, E, 4, err)) == 0) mul4(E, M, M);
    hdd_expm_work_free(w);
    if (!rc && !hdd_all_finite(M, 16)) rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "monodromy matrix is not finite");
    return rc;
}

static double norm_inf(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

typedef struct runner {
    hdd_actuator_plan *plan;
    hdd_actuator_work *work;
} runner;

static void runner_free(runner *r)
{
    hdd_actuator_work_free(r->work);
    hdd_actuator_plan_free(r->plan);
    r->work = NULL;
    r->plan = NULL;
}

/* A plan and workspace for (p, o); the plan is made like `like` (may be NULL): the shooting
 * runs differ from the transient run only in their length and sampling, so their
 * propagators and sine table are copied from it (the same bits, docs/theory.md 4.6). */
static int runner_make(const hdd_actuator_params *p, const hdd_actuator_options *o, const hdd_actuator_plan *like,
                       runner *r, hdd_error *err)
{
    r->plan = NULL;
    r->work = NULL;
    int rc = hdd_actuator_plan_create_like(p, o, like, &r->plan, err);
    if (!rc) rc = hdd_actuator_work_create(r->plan, &r->work, err);
    if (rc) runner_free(r);
    return rc;
}

/* One run of the period map from (tau0, z): F = Phi_m(z) - z; the run's result stays in r. */
static int period_map(runner *r, double tau0, const double z[4], double F[4], hdd_error *err)
{
    hdd_actuator_start st = {tau0, {z[0], z[1], z[2], z[3]}};
    int rc = hdd_actuator_execute(r->plan, r->work, &st, NULL, err);
    if (rc) return rc;
    const hdd_actuator_result *res = hdd_actuator_work_result(r->work);
    if (res->nevents < res->summary.events)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "orbit: %zu transitions exceed the %zu stored events",
                             res->summary.events, res->nevents);
    for (int i = 0; i < 4; i++)
        F[i] = res->z_final[i] - z[i];
    if (!hdd_all_finite(F, 4)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "orbit: the period map is not finite");
    return HDD_OK;
}

/* Damped Newton shooting for a period-m orbit from (tau0, z): the Jacobian of F is M - I with
 * M the monodromy matrix. The period map of an impacting orbit is piecewise smooth (the
 * number of impacts per period changes between pieces) and strongly expanding (|M| ~ 1e3 at
 * R = 1e-2), so a full Newton step can leave the piece it was computed on: steps are halved
 * until |F| decreases (backtracking). Returns 0 when |F| <= tol (1 + |z|). */
static int shoot(const hdd_actuator_params *p, const hdd_actuator_options *base, const hdd_actuator_plan *like,
                 const hdd_floquet_opts *fo, size_t m, double tau0, const double zstart[4], hdd_floquet_result *out,
                 hdd_error *err)
{
    hdd_actuator_options o = *base;
    o.revolutions = (double)m;
    o.steady_revs = o.revolutions; /* the shooting runs' metrics are not used */
    runner r;
    int rc = runner_make(p, &o, like, &r, err);
    if (rc) return rc;
    double z[4], F[4];
    memcpy(z, zstart, sizeof z);
    rc = period_map(&r, tau0, z, F, err);
    for (int it = 0; !rc; it++) {
        const hdd_actuator_result *res = hdd_actuator_work_result(r.work);
        double M[16];
        if ((rc = hdd_stability_monodromy(p, tau0, z, (double)m, res->events, res->nevents, M, err))) break;
        double resid = norm_inf(F, 4);
        if (resid <= fo->tol * (1.0 + norm_inf(z, 4))) {
            out->period_rev = m;
            out->tau0 = tau0;
            memcpy(out->z0, z, sizeof z);
            memcpy(out->monodromy, M, sizeof M);
            out->transitions = res->nevents;
            out->iterations = it;
            out->residual = resid;
            break;
        }
        if (it == fo->max_iter) {
            rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0, "Newton: |F| = %.3g after %d iterations (period %zu)", resid,
                               it, m);
            break;
        }
        /* (M - I) dz = -F */
        double J[16], d[4], work[16], anorm, rcond = 0;
        lapack_int ipiv[4], iwork[4], info = 0;
        memcpy(J, M, sizeof J);
        for (int i = 0; i < 4; i++) {
            J[i + 4 * i] -= 1.0;
            d[i] = -F[i];
        }
        anorm = LAPACKE_dlange_work(LAPACK_COL_MAJOR, '1', 4, 4, J, 4, work);
        info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, 4, 4, J, 4, ipiv);
        if (info == 0) info = LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', 4, J, 4, anorm, &rcond, work, iwork);
        if (info != 0 || !(rcond > HDD_ORBIT_RCOND_MIN)) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "orbit: M - I is singular (reciprocal condition %.2g): a Floquet multiplier equals 1, "
                               "as for an undamped mode in resonance with the runout (period %zu)",
                               rcond, m);
            break;
        }
        info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', 4, 1, J, 4, ipiv, d, 4);
        double lambda = 1.0, zt[4], Ft[4];
        for (;;) {
            for (int i = 0; i < 4; i++)
                zt[i] = z[i] + lambda * d[i];
            hdd_error e;
            hdd_error_init(&e, hdd_error_allocator(err));
            int trc = period_map(&r, tau0, zt, Ft, &e);
            if (!trc && norm_inf(Ft, 4) < resid) break;
            lambda *= 0.5;
            if (lambda < 1e-6) {
                rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0, "Newton: no step reduces |F| = %.3g (period %zu)", resid,
                                   m);
                break;
            }
        }
        if (rc) break;
        memcpy(z, zt, sizeof z);
        memcpy(F, Ft, sizeof F);
    }
    runner_free(&r);
    return rc;
}

int hdd_stability_floquet(const hdd_actuator_params *p, const hdd_actuator_options *o, const hdd_floquet_opts *fo,
                          hdd_floquet_result *out, hdd_error *err)
{
    memset(out, 0, sizeof *out);
    if (p->seek_interval != 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "the periodic orbit needs a 1-periodic forcing: set track.seek_interval = 0 (one seek)");
    if (!(fo->transient_revs >= 1) || fo->max_period < 1 || !(fo->tol > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "floquet options: transient >= 1, max_period >= 1, tol > 0");
    hdd_actuator_options oo = *o;
    oo.method = HDD_ACTUATOR_EXACT;
    oo.keep_history = 0;
    oo.reference = 0;
    double spr = floor(1.0 / oo.dt + 0.5); /* output steps per revolution */
    size_t K = 2 * fo->max_period + 1;     /* Poincare samples after the transient */
    double transient = floor(fo->transient_revs);
    oo.revolutions = transient + (double)K - 1;
    oo.steady_revs = fmin(oo.steady_revs, oo.revolutions); /* (not used: the samples are) */
    oo.sample_every = (size_t)spr;
    oo.sample_offset = (size_t)(transient * spr);
    runner r;
    int rc = runner_make(p, &oo, NULL, &r, err);
    if (rc) return rc;
    rc = hdd_actuator_execute(r.plan, r.work, NULL, NULL, err);
    if (rc) {
        runner_free(&r);
        return rc;
    }
    const hdd_actuator_result *res = hdd_actuator_work_result(r.work);
    size_t ns = res->nsamples;
    if (ns < 2) {
        runner_free(&r);
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "orbit: too few Poincare samples (%zu)", ns);
    }
    const double *S = res->samples; /* rows: tau, z1..z4, contact */
    const size_t C = HDD_ACTUATOR_SAMPLE_COLS;
    /* smallest m with the last samples repeating after m revolutions */
    size_t m_seen = 0;
    for (size_t m = 1; m <= fo->max_period && m < ns && !m_seen; m++) {
        double d = 0;
        size_t kmin = ns > 1 + m + fo->max_period ? ns - 1 - m - fo->max_period : 0;
        for (size_t k = kmin; k + m < ns; k++)
            for (int i = 0; i < 4; i++) {
                double a = S[k * C + 1 + (size_t)i], b = S[(k + m) * C + 1 + (size_t)i];
                d = fmax(d, fabs(b - a) / (1.0 + fabs(a)));
            }
        if (d < 1e-6) m_seen = m;
    }
    double tau0 = S[(ns - 1) * C];
    double z[4] = {S[(ns - 1) * C + 1], S[(ns - 1) * C + 2], S[(ns - 1) * C + 3], S[(ns - 1) * C + 4]};
    tau0 = floor(tau0 + 0.5);
    /* the transient's plan stays: the shooting plans are made like it */
    hdd_actuator_plan *like = r.plan;
    hdd_actuator_work_free(r.work);
    hdd_error e;
    rc = HDD_ENOCONV;
    hdd_error_init(&e, hdd_error_allocator(err));
    if (m_seen) {
        hdd_error_dismiss(&e);
        rc = shoot(p, &oo, like, fo, m_seen, tau0, z, out, &e);
        if (rc == HDD_OK) out->detected = 1;
    }
    /* samples that do not repeat: try the short periods only (an impacting response that has
     * not settled after the transient is usually aperiodic, and each try costs Newton runs) */
    for (size_t m = 1; rc && m <= fo->max_period && m <= 4; m++) {
        if (m == m_seen) continue;
        hdd_error_dismiss(&e);
        rc = shoot(p, &oo, like, fo, m, tau0, z, out, &e);
    }
    hdd_actuator_plan_free(like);
    /* the message says which periods Newton tried: not every one up to max_period */
    if (rc) {
        const size_t mtry = fo->max_period < 4 ? fo->max_period : 4;
        char tried[96];
        if (m_seen && m_seen > mtry)
            snprintf(tried, sizeof tried, "the period %zu the samples repeat with, and 1 to %zu", m_seen, mtry);
        else
            snprintf(tried, sizeof tried, "1 to %zu", mtry);
        return hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                             "no periodic orbit of period <= %zu revolutions found after %.0f revolutions of transient "
                             "(Poincare samples %s; Newton tried periods %s; last attempt: %s)",
                             fo->max_period, transient, m_seen ? "repeat" : "do not repeat", tried,
                             e.msg[0] ? e.msg : "Newton did not converge");
    }
    rc = hdd_eig_values(4, out->monodromy, out->mult_re, out->mult_im, err);
    if (rc) return rc;
    /* by modulus, descending */
    for (int i = 1; i < 4; i++)
        for (int j = i;
             j > 0 && hypot(out->mult_re[j], out->mult_im[j]) > hypot(out->mult_re[j - 1], out->mult_im[j - 1]); j--) {
            hdd_swap_double(out->mult_re, (size_t)j, (size_t)j - 1);
            hdd_swap_double(out->mult_im, (size_t)j, (size_t)j - 1);
        }
    out->max_modulus = hypot(out->mult_re[0], out->mult_im[0]);
    out->stable = out->max_modulus < 1.0;
    return HDD_OK;
}
