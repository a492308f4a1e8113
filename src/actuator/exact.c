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
    int n;              /* terms used: the plan's taylor_terms (<= K) */
    double c[K + 1][4]; /* z(x) = sum c_k x^k */
    double y[K + 1];    /* Y_p(x) = sum y_k x^k */
    double y_end[3];    /* Y_p and its first two x-derivatives at x = 1 */
    double z_end[4];    /* z(1) */
} series;

static void series_build(const act_regime_prop *rp, int nterms, double L2, const double z0[4], double sn, double cs,
                         const double b[4], double H, series *s)
{
    /* rows 1 and 3 of A are (0 1 0 0) and (0 0 0 1), and the forcing acts on rows 2 and 4 only
     * (hdd_actuator_regime_get), so each term costs two dense rows */
    const double *A = rp->reg.A;
    const double a10 = A[1], a11 = A[5], a12 = A[9], a13 = A[13];
    const double a30 = A[3], a31 = A[7], a32 = A[11], a33 = A[15];
    const double s1 = rp->reg.fsin[1], s3 = rp->reg.fsin[3], c1 = rp->reg.fcos[1], c3 = rp->reg.fcos[3];
    double d0 = z0[0], d1 = z0[1], d2 = z0[2], d3 = z0[3];
    double us = sn, uc = cs; /* k-th derivative of sin(th) and cos(th), scaled by H^k / k! */
    s->n = nterms;
    s->c[0][0] = d0, s->c[0][1] = d1, s->c[0][2] = d2, s->c[0][3] = d3;
    s->y[0] = d0 + L2 * d2;
    double b1 = b[1], b3 = b[3];
    double e0 = d0, e1 = d1, e2 = d2, e3 = d3, Y0 = s->y[0], Y1 = 0, Y2 = 0;
    for (int k = 0; k < nterms; k++) {
        const double f = H / (double)(k + 1);
        const double n1 = (a10 * d0 + a11 * d1 + a12 * d2 + a13 * d3 + s1 * us + c1 * uc + b1) * f;
        const double n3 = (a30 * d0 + a31 * d1 + a32 * d2 + a33 * d3 + s3 * us + c3 * uc + b3) * f;
        const double n0 = d1 * f, n2 = d3 * f;
        b1 = b3 = 0.0;
        const double ns = HDD_TWO_PI * uc * f, nc = -HDD_TWO_PI * us * f;
        us = ns;
        uc = nc;
        d0 = n0, d1 = n1, d2 = n2, d3 = n3;
        double *c = s->c[k + 1];
        c[0] = d0, c[1] = d1, c[2] = d2, c[3] = d3;
        const double yk = d0 + L2 * d2, kk = (double)(k + 1);
        s->y[k + 1] = yk;
        e0 += d0, e1 += d1, e2 += d2, e3 += d3;
        Y0 += yk;
        Y1 += kk * yk;
        Y2 += kk * (kk - 1.0) * yk;
    }
    s->z_end[0] = e0, s->z_end[1] = e1, s->z_end[2] = e2, s->z_end[3] = e3;
    s->y_end[0] = Y0, s->y_end[1] = Y1, s->y_end[2] = Y2;
}

static void series_state(const series *s, double x, double z[4])
{
    if (x == 1.0) {
        memcpy(z, s->z_end, sizeof s->z_end);
        return;
    }
    for (int i = 0; i < 4; i++) {
        double v = s->c[s->n][i];
        for (int k = s->n - 1; k >= 0; k--) v = v * x + s->c[k][i];
        z[i] = v;
    }
}

/* Y_p and its first and second derivatives with respect to x. */
static void series_y(const series *s, double x, double *y, double *y1, double *y2)
{
    if (x == 0.0) { /* the ends are cheap: the coefficients, and their sums (built in) */
        *y = s->y[0];
        *y1 = s->y[1];
        if (y2) *y2 = 2.0 * s->y[2];
        return;
    }
    if (x == 1.0) {
        *y = s->y_end[0];
        *y1 = s->y_end[1];
        if (y2) *y2 = s->y_end[2];
        return;
    }
    double v = s->y[s->n], d1 = 0, d2 = 0;
    if (y2) {
        for (int k = s->n - 1; k >= 0; k--) {
            d2 = d2 * x + 2.0 * d1;
            d1 = d1 * x + v;
            v = v * x + s->y[k];
        }
        *y2 = d2;
    } else {
        for (int k = s->n - 1; k >= 0; k--) {
            d1 = d1 * x + v;
            v = v * x + s->y[k];
        }
    }
    *y = v;
    *y1 = d1;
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
 * Safeguarded Newton (bisection when a Newton step leaves the bracket) until the step is below
 * 2 ulp; the point returned is on the f > 0 side (for `up`), so that the located event is never
 * short of the crossing. */
static double bracket_root(const series *s, const bound *b, int order, double lo, double hi, int up, double flo,
                           double fhi)
{
    const double eps = 2.220446049250313e-16;
    /* start at the secant point of the bracket when its end values are known (most crossings
     * are transversal: Newton then needs two or three steps) */
    double x = 0.5 * (lo + hi);
    if (isfinite(flo) && isfinite(fhi) && flo != fhi) {
        double xs = lo + (hi - lo) * flo / (flo - fhi);
        if (xs > lo && xs < hi) x = xs;
    }
    for (int it = 0; it < 100; it++) {
        double f, f1;
        vfun(s, b, order, x, &f, &f1);
        if (!up) f = -f, f1 = -f1;
        if (f == 0) return x;
        if (f > 0) hi = x;
        else lo = x;
        double xn = (f1 != 0) ? x - f / f1 : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        if (fabs(xn - x) <= 2.0 * eps * fmax(1.0, fabs(x)) || hi - lo <= 2.0 * eps * fmax(1.0, fabs(hi))) {
            x = xn;
            break;
        }
        x = xn;
    }
    /* step onto the f > 0 side within a few ulp, else the bracket end */
    for (int k = 0; k < 8; k++) {
        double f, f1;
        vfun(s, b, order, x, &f, &f1);
        if (!up) f = -f;
        if (f >= 0) return x;
        x = nextafter(x, 2.0);
        if (x > hi) break;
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
        xm = bracket_root(s, b, 1, 0.0, 1.0, da < 0, da, db); /* root of v' */
        vfun(s, b, 0, xm, &vm, &dm);
    }
    if (xm >= 0 && da > 0) { /* maximum inside */
        if (vm > 0) return va <= 0 ? bracket_root(s, b, 0, 0.0, xm, 1, va, vm) : 0.0;
        return -1;
    }
    if (vb <= 0) return -1;
    if (xm >= 0) { /* minimum inside, violated at the end */
        if (vm <= 0) return bracket_root(s, b, 0, xm, 1.0, 1, vm, vb);
        return 0.0;
    }
    if (va <= 0) return bracket_root(s, b, 0, 0.0, 1.0, 1, va, vb);
    /* outside at the start but moving in (rounding at the boundary) and outside at the end:
     * look for the dip inside by sampling */
    for (int j = 1; j < 64; j++) {
        double x = j / 64.0, v, d;
        vfun(s, b, 0, x, &v, &d);
        if (v <= 0) return bracket_root(s, b, 0, x, 1.0, 1, v, vb);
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
        series_build(&pl->prop[q], pl->taylor_terms, L2, zc, sin(th), cos(th), es->b[q], H, &s);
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
    size_t jstep = i0 % spr; /* step index within the revolution (counters, not divisions) */
    size_t to_seek = pl->seek_steps ? pl->seek_steps - i0 % pl->seek_steps : (size_t)-1;
    act_rec_step(r, 0, tau0, z, side, S, trig[2 * (jstep * msub)]);
    for (size_t i = 1; i <= nsteps; i++) {
        if (to_seek == 0) { /* a seek at the start of this step */
            S = act_seek_level(pl, i0 + i - 1);
            set_seek(&es, S);
            to_seek = pl->seek_steps;
        }
        const size_t jrow = jstep * msub;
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
        jstep = jstep + 1 == spr ? 0 : jstep + 1;
        to_seek--;
        if (r0) side = (z[0] + L2 * z[2]) >= 0 ? 1 : -1;
        const double Sn = to_seek == 0 ? act_seek_level(pl, i0 + i) : S; /* the row carries the next step's level */
        act_rec_step(r, i, tau0 + (double)i * dt, z, side, Sn, trig[2 * (jstep * msub)]);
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
