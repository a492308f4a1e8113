/* exact.c: the `exact` method. Within one contact regime the system is linear with constant
 * and harmonic forcing, so one sub-step h is exact up to roundoff:
 *
 *     z(t + h) = Phi z(t) + Gsc (sin th, cos th) + Gam (f0 + S fs)      (docs/theory.md 3.3)
 *
 * with Phi, Gsc, Gam from the block matrix exponential (planned once per regime). Contact
 * transitions |Y_p| = R are located inside a sub-step to machine precision on the Taylor
 * series of the augmented system (state, sin, cos, 1) about the sub-step start: the plan
 * chooses h so that rho h <= 1/2 (rho the largest eigenvalue modulus of any regime), so the
 * series truncated at HDD_ACT_TAYLOR terms is exact to roundoff. A crossing pair inside one
 * sub-step (grazing: Y_p touches +-R and turns back) is found from the sign change of dY_p/dtau,
 * whose root is located first. Then the rest of the sub-step is propagated in the new regime
 * by its own series, which is searched again (several transitions per step are allowed up to
 * max_events_per_step: the chattering bound). */
#include <math.h>
#include <string.h>

#include "internal.h"

enum { K = HDD_ACT_TAYLOR };

/* Taylor series of the state over [0, H] in the scaled variable x = s / H. */
typedef struct series {
    double c[K + 1][4]; /* z(x) = sum c_k x^k */
    double y[K + 1];    /* Y_p(x) = sum y_k x^k */
} series;

static void series_build(const act_regime_prop *rp, double L2, const double z0[4], double sn, double cs,
                         const double b[4], double H, series *s)
{
    const double *A = rp->reg.A, *fs = rp->reg.fsin, *fc = rp->reg.fcos;
    double d[4] = {z0[0], z0[1], z0[2], z0[3]};
    double us = sn, uc = cs; /* k-th derivative of sin(th) and cos(th), scaled by H^k / k! */
    memcpy(s->c[0], d, sizeof d);
    for (int k = 0; k < K; k++) {
        double f = H / (double)(k + 1), dn[4];
        for (int i = 0; i < 4; i++) {
            double v = A[i] * d[0] + A[i + 4] * d[1] + A[i + 8] * d[2] + A[i + 12] * d[3] + fs[i] * us + fc[i] * uc;
            if (k == 0) v += b[i];
            dn[i] = v * f;
        }
        double ns = HDD_TWO_PI * uc * f, nc = -HDD_TWO_PI * us * f;
        us = ns;
        uc = nc;
        memcpy(d, dn, sizeof d);
        memcpy(s->c[k + 1], d, sizeof d);
    }
    for (int k = 0; k <= K; k++) s->y[k] = s->c[k][0] + L2 * s->c[k][2];
}

static void series_state(const series *s, double x, double z[4])
{
    for (int i = 0; i < 4; i++) {
        double v = s->c[K][i];
        for (int k = K - 1; k >= 0; k--) v = v * x + s->c[k][i];
        z[i] = v;
    }
}

/* Y_p and its first and second derivatives with respect to x. */
static void series_y(const series *s, double x, double *y, double *y1, double *y2)
{
    double v = s->y[K], d1 = 0, d2 = 0;
    for (int k = K - 1; k >= 0; k--) {
        d2 = d2 * x + 2.0 * d1;
        d1 = d1 * x + v;
        v = v * x + s->y[k];
    }
    *y = v;
    *y1 = d1;
    if (y2) *y2 = d2;
}

/* Violation of one boundary: v = sg (Y_p - bnd) > 0 means the state left its regime. */
typedef struct bound {
    double sg, bnd;
} bound;

static void vfun(const series *s, const bound *b, int order, double x, double *v, double *v1)
{
    double y, y1, y2;
    series_y(s, x, &y, &y1, order ? &y2 : NULL);
    if (order == 0) {
        *v = b->sg * (y - b->bnd);
        *v1 = b->sg * y1;
    } else { /* the derivative and its derivative */
        *v = b->sg * y1;
        *v1 = b->sg * y2;
    }
}

/* Root of f (order 0: v, 1: v') in [lo, hi] with f(lo) <= 0 < f(hi) for `up`, or the reverse.
 * Safeguarded Newton; returns the end of the final bracket on the f > 0 side (up) so that the
 * located point is never short of the crossing. */
static double bracket_root(const series *s, const bound *b, int order, double lo, double hi, int up)
{
    double x = 0.5 * (lo + hi);
    for (int it = 0; it < 200 && hi - lo > 2.0 * 2.220446049250313e-16 * fmax(1.0, fabs(hi)); it++) {
        double f, f1;
        vfun(s, b, order, x, &f, &f1);
        if (!up) f = -f, f1 = -f1;
        if (f > 0) hi = x;
        else lo = x;
        if (f == 0) {
            lo = hi = x;
            break;
        }
        double xn = (f1 != 0) ? x - f / f1 : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        x = xn;
    }
    return hi;
}

/* First x in [0, 1] at which boundary b is violated, or -1. */
static double first_violation(const series *s, const bound *b)
{
    double va, da, vb, db;
    vfun(s, b, 0, 0.0, &va, &da);
    if (va > 0 && da >= 0) return 0.0; /* already outside and not coming back: switch now */
    vfun(s, b, 0, 1.0, &vb, &db);
    double xm = -1, vm = 0, dm;
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) {
        xm = bracket_root(s, b, 1, 0.0, 1.0, da < 0); /* root of v' */
        vfun(s, b, 0, xm, &vm, &dm);
    }
    if (xm >= 0 && da > 0) { /* maximum inside */
        if (vm > 0) return va <= 0 ? bracket_root(s, b, 0, 0.0, xm, 1) : 0.0;
        return -1;
    }
    if (vb <= 0) return -1;
    if (xm >= 0) { /* minimum inside, violated at the end */
        if (vm <= 0) return bracket_root(s, b, 0, xm, 1.0, 1);
        return 0.0;
    }
    if (va <= 0) return bracket_root(s, b, 0, 0.0, 1.0, 1);
    /* outside at the start but moving in (rounding at the boundary) and outside at the end:
     * look for the dip inside by sampling */
    for (int j = 1; j < 64; j++) {
        double x = j / 64.0, v, d;
        vfun(s, b, 0, x, &v, &d);
        if (v <= 0) return bracket_root(s, b, 0, x, 1.0, 1);
    }
    return 0.0;
}

/* Boundaries of a regime. */
static int bounds_of(int side, double R, bound out[2])
{
    if (side == 0) {
        out[0] = (bound){1.0, R};
        out[1] = (bound){-1.0, -R};
        return 2;
    }
    out[0] = side > 0 ? (bound){-1.0, R} : (bound){1.0, -R};
    return 1;
}

/* Cheap test on the two ends of a sub-step: can a boundary have been crossed? */
static int may_cross(int side, double R, double ya, double da, double yb, double db)
{
    bound b[2];
    int nb = bounds_of(side, R, b);
    for (int j = 0; j < nb; j++) {
        double va = b[j].sg * (ya - b[j].bnd), vb = b[j].sg * (yb - b[j].bnd);
        double sa = b[j].sg * da, sb = b[j].sg * db;
        if (vb > 0 || va > 0 || (sa > 0 && sb < 0)) return 1;
    }
    return 0;
}

typedef struct exact_state {
    const hdd_actuator_plan *pl;
    act_recorder *r;
    double gb[3][4]; /* Gam (f0 + S fs) per regime */
    double b[3][4];  /* f0 + S fs per regime */
    hdd_error *err;
    size_t grazings;
} exact_state;

static void set_seek(exact_state *es, double S)
{
    for (int q = 0; q < 3; q++) {
        const act_regime_prop *rp = &es->pl->prop[q];
        for (int i = 0; i < 4; i++) es->b[q][i] = rp->reg.f0[i] + S * rp->reg.fs[i];
        for (int i = 0; i < 4; i++) {
            double v = 0;
            for (int k = 0; k < 4; k++) v += rp->Gam[i + 4 * k] * es->b[q][k];
            es->gb[q][i] = v;
        }
    }
}

/* Sub-step from tau_a (state z, side *side) over h with an event search. z_end is the
 * matrix-exponential end state in the current regime. */
static int substep_events(exact_state *es, double tau_a, double *z, int *side, const double z_end[4])
{
    const hdd_actuator_plan *pl = es->pl;
    const double L2 = pl->p.nd.L2, R = pl->p.nd.R, h = pl->h;
    const double phi = pl->p.runout_phase_deg * (HDD_TWO_PI / 360.0);
    double t_off = 0.0, zc[4];
    memcpy(zc, z, sizeof zc);
    int side0 = *side, nev = 0;
    series s;
    for (;;) {
        const double H = h - t_off;
        const double th = HDD_TWO_PI * (tau_a + t_off) + phi;
        const int q = *side + 1;
        series_build(&pl->prop[q], L2, zc, sin(th), cos(th), es->b[q], H, &s);
        bound b[2];
        int nb = bounds_of(*side, R, b), jb = -1;
        double xbest = 2.0;
        for (int j = 0; j < nb; j++) {
            double x = first_violation(&s, &b[j]);
            if (x >= 0 && x < xbest) {
                xbest = x;
                jb = j;
            }
        }
        if (jb < 0) {
            if (t_off == 0.0) memcpy(z, z_end, 4 * sizeof *z);
            else series_state(&s, 1.0, z);
            break;
        }
        double ze[4];
        series_state(&s, xbest, ze);
        const double t_ev = t_off + xbest * H;
        const double v = ze[1] + L2 * ze[3];
        int new_side;
        hdd_actuator_event_kind kind;
        int ev_side;
        if (*side == 0) {
            new_side = b[jb].sg > 0 ? 1 : -1;
            kind = HDD_ACTUATOR_ONSET;
            ev_side = new_side;
        } else {
            new_side = 0;
            kind = HDD_ACTUATOR_SEPARATION;
            ev_side = *side;
        }
        int rc = act_rec_event(es->r, tau_a + t_ev, kind, ev_side, v, ze, es->err);
        if (rc) return rc;
        nev++;
        *side = new_side;
        memcpy(zc, ze, sizeof zc);
        t_off = t_ev;
        if (t_off >= h) {
            memcpy(z, zc, sizeof zc);
            break;
        }
    }
    if (nev >= 2 && *side == side0) es->grazings += (size_t)nev / 2;
    return HDD_OK;
}

int act_run_exact(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                  size_t nsteps, const volatile int *cancel, double zf[4], hdd_error *err)
{
    const double L2 = pl->p.nd.L2, R = pl->p.nd.R, dt = pl->o.dt;
    const size_t spr = pl->steps_per_rev, msub = pl->msub;
    const double *trig = pl->trig;
    exact_state es = {.pl = pl, .r = r, .err = err, .grazings = 0};
    double z[4] = {z0[0], z0[1], z0[2], z0[3]};
    const int r0 = R <= 0;
    int side = hdd_actuator_side_of(&pl->p, z);
    double S = act_seek_level(pl, i0);
    set_seek(&es, S);
    act_rec_step(r, 0, tau0, z, side, S, trig[2 * ((i0 % spr) * msub)]);
    for (size_t i = 1; i <= nsteps; i++) {
        const size_t g = i0 + i - 1; /* global index of this step's start */
        if (pl->seek_steps && g % pl->seek_steps == 0 && g > i0) {
            S = act_seek_level(pl, g);
            set_seek(&es, S);
        }
        const size_t jrow = (g % spr) * msub;
        for (size_t sub = 0; sub < msub; sub++) {
            const double sn = trig[2 * (jrow + sub)], cs = trig[2 * (jrow + sub) + 1];
            const int q = r0 ? 2 : side + 1;
            const act_regime_prop *rp = &pl->prop[q];
            const double *P = rp->Phi, *G = rp->Gsc, *gb = es.gb[q];
            double zn[4];
            for (int k = 0; k < 4; k++)
                zn[k] = P[k] * z[0] + P[k + 4] * z[1] + P[k + 8] * z[2] + P[k + 12] * z[3] + G[k] * sn +
                        G[k + 4] * cs + gb[k];
            if (!r0 && may_cross(side, R, z[0] + L2 * z[2], z[1] + L2 * z[3], zn[0] + L2 * zn[2],
                                 zn[1] + L2 * zn[3])) {
                double tau_a = tau0 + (double)(i - 1) * dt + (double)sub * pl->h;
                int rc = substep_events(&es, tau_a, z, &side, zn);
                if (rc) return rc;
            } else {
                memcpy(z, zn, sizeof z);
            }
        }
        if (r0) side = (z[0] + L2 * z[2]) >= 0 ? 1 : -1;
        const size_t gn = g + 1;
        const double Sn = act_seek_level(pl, gn);
        act_rec_step(r, i, tau0 + (double)i * dt, z, side, Sn, trig[2 * ((gn % spr) * msub)]);
        if ((i & 4095u) == 0) {
            if (!hdd_all_finite(z, 4))
                return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: state not finite at tau = %g",
                                     tau0 + (double)i * dt);
            if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "actuator: interrupted");
        }
    }
    if (!hdd_all_finite(z, 4))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: state not finite at the end of the run");
    r->s.grazings = es.grazings;
    memcpy(zf, z, 4 * sizeof *zf);
    return HDD_OK;
}
