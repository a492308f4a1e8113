/* exact.c: the `exact` method. Within one contact regime the system is linear with constant
 * and harmonic forcing, so one sub-step h is exact up to roundoff:
 *
 *     z(t + h) = Phi z(t) + Gsc (sin th, cos th) + Gam (f0 + S fs)      (docs/theory.md 3.3)
 *
 * with Phi, Gsc, Gam from the block matrix exponential (planned once per regime). The step loop
 * runs on SSE2 pairs (z0, z1), (z2, z3) with the state in registers, and carries Y_p, dY_p/dtau
 * of the sub-step start from the previous step, so a plain step is one 4x4 product and four
 * comparisons.
 *
 * Contact transitions |Y_p| = R are located inside a sub-step to machine precision on the
 * Taylor series of the augmented system w = (state, sin, cos, 1, S) about the sub-step start:
 * the plan chooses h so that rho h <= 1/2 (rho the largest eigenvalue modulus of any regime),
 * so the series truncated where (max(rho_q, 2 pi) h)^n / n! <= 1e-22 (rho_q of the regime) is
 * exact to roundoff. Its coefficients are independent dot
 * products with rows r_k = (e2, e4)^T (M h)^k / k! of the augmented matrix M, planned per
 * regime (act_exact_prepare): the velocity coefficients come from the rows in pairs, the
 * positions and Y_p by integration term by term; Y_p and its derivative are evaluated in
 * blocks of four with shared powers of x, the state at an event by Horner in x^2, and sin, cos
 * at the event by rotating the sub-step's table values (no libm call).
 *
 * A sub-step is searched only when its two ends allow a crossing (a violated end, or the
 * derivative of a violation function changing sign: an interior extremum). A crossing pair
 * inside one sub-step (grazing: Y_p touches +-R and turns back) is found from the sign change
 * of dY_p/dtau, whose root is located first. Roots are refined by safeguarded Newton to 2 ulp
 * of the scaled time, on the far side of the crossing. Then the rest of the sub-step is
 * propagated in the new regime by its own series (the rows of that regime applied to the
 * event state, in x = (t - t_event) / h on [0, 1 - t_event / h]), which is searched again
 * (several transitions per step are allowed up to max_events_per_step: the chattering bound). */
#include <math.h>
#include <string.h>

#include "core/event_root.h"
#include "internal.h"

enum { K = HDD_ACT_TAYLOR, NP = HDD_ACT_NP };

void act_exact_prepare(hdd_actuator_plan *pl)
{
    const double h = pl->h, w = HDD_TWO_PI;
    memset(pl->rv, 0, sizeof pl->rv);
    for (int q = 0; q < 3; q++) {
        /* terms: the plan's criterion with this regime's rate max(rho_q, 2 pi) */
        pl->nq[q] = act_taylor_terms(fmax(pl->rho_s[q], HDD_TWO_PI) * h, pl->taylor_terms);
        /* rows r_{k+1} = r_k M h / (k + 1) of the augmented matrix over w = (z, sin, cos, 1, S):
         * rows 0 and 2 of M are e1 and e3, rows 1 and 3 are (A, fsin, fcos, f0, fs), rows 4
         * and 5 rotate (sin, cos), rows 6 and 7 are zero */
        const hdd_actuator_regime *rg = &pl->prop[q].reg;
        double m1[8], m3[8];
        for (int j = 0; j < 4; j++) m1[j] = rg->A[1 + 4 * j], m3[j] = rg->A[3 + 4 * j];
        m1[4] = rg->fsin[1], m1[5] = rg->fcos[1], m1[6] = rg->f0[1], m1[7] = rg->fs[1];
        m3[4] = rg->fsin[3], m3[5] = rg->fcos[3], m3[6] = rg->f0[3], m3[7] = rg->fs[3];
        for (int c = 0; c < 2; c++) {
            double r[8] = {0};
            r[c ? 3 : 1] = 1.0;
            for (int k = 0; k <= pl->nq[q]; k++) {
                for (int j = 0; j < 8; j++) pl->rv[q][k][j][c] = r[j];
                const double f = h / (double)(k + 1);
                double t[8];
                for (int j = 0; j < 8; j++) t[j] = (r[1] * m1[j] + r[3] * m3[j]) * f;
                t[1] += r[0] * f;
                t[3] += r[2] * f;
                t[4] -= w * r[5] * f;
                t[5] += w * r[4] * f;
                memcpy(r, t, sizeof r);
            }
        }
    }
    double tk = 1.0;
    for (int k = 0; k < NP; k++) {
        pl->hk[k] = k ? h / (double)k : 0.0;
        const int on = k <= pl->taylor_terms + 1;
        pl->cosc[k] = on && k % 2 == 0 ? ((k / 2) % 2 ? -tk : tk) : 0.0;
        pl->sinc[k] = on && k % 2 == 1 ? (((k - 1) / 2) % 2 ? -tk : tk) : 0.0;
        tk *= w * h / (double)(k + 1);
    }
}

/* Two doubles in one SSE2 register (GCC/clang vector extension): the step loop runs on
 * (z0, z1) and (z2, z3) pairs and the series on coefficient pairs, which halves their
 * instructions and keeps the state in registers. */
typedef double v2d __attribute__((vector_size(16)));

#define ACT_INLINE static inline __attribute__((always_inline))

ACT_INLINE v2d ld2(const double *p)
{
    v2d v;
    memcpy(&v, p, sizeof v);
    return v;
}

ACT_INLINE v2d bc2(double x) { return (v2d){x, x}; }

/* Taylor series of the state from the series start t0 in x = (t - t0) / h, over [0, xe]
 * (xe = 1 for a whole sub-step, less for its rest after an event). Arrays are zero beyond their
 * degree up to np (a multiple of 4), so they are evaluated in blocks of 4; 4 spare entries take
 * the unconditional zero tail of series_build. */
typedef struct series {
    int n;              /* velocity terms 0..n; positions and Y_p 0..n+1 */
    int np;             /* evaluated length */
    double xe;          /* end of the series */
    double sn, cs;      /* sin th, cos th at x = 0 */
    v2d v13[NP + 4];    /* (z1, z3)(x) = sum v13[k] x^k */
    v2d v02[NP + 4];    /* (z0, z2)(x) = sum v02[k] x^k */
    double y[NP + 4];   /* Y_p(x) = sum y[k] x^k */
    double d[NP + 4];   /* dY_p/dx */
    double y_end[2];    /* Y_p and dY_p/dx at x = xe */
} series;

ACT_INLINE void st2(double *p, v2d v) { memcpy(p, &v, sizeof v); }

/* Velocity coefficients k of regime q at w: the rows applied to (z, sin, cos) plus the column
 * of the constant forcing (rb). */
ACT_INLINE v2d row_apply(const double *r, const double *rbk, v2d W0, v2d W1, v2d W2, v2d W3, v2d W4, v2d W5)
{
    return ((ld2(r) * W0 + ld2(r + 2) * W1) + (ld2(r + 4) * W2 + ld2(r + 6) * W3)) +
           ((ld2(r + 8) * W4 + ld2(r + 10) * W5) + ld2(rbk));
}

/* sum_k (a[k], b[k]) x^k over k < np (np a multiple of 4): powers of x in pairs advanced by
 * x^4, so the two sums share them and the dependency chains stay short. */
ACT_INLINE v2d poly2(const double *a, const double *b, double x, int np)
{
    const v2d X2 = bc2(x * x), X4 = X2 * X2;
    v2d P0 = {1.0, x}, P1 = P0 * X2;
    v2d sa = ld2(a) * P0 + ld2(a + 2) * P1, sb = ld2(b) * P0 + ld2(b + 2) * P1;
    for (int k = 4; k < np; k += 4) {
        P0 *= X4;
        P1 *= X4;
        sa += ld2(a + k) * P0 + ld2(a + k + 2) * P1;
        sb += ld2(b + k) * P0 + ld2(b + k + 2) * P1;
    }
    return (v2d){sa[0] + sa[1], sb[0] + sb[1]};
}

/* The series of regime q about w = (z, sin th, cos th) over [0, xe], nq[q] terms (fixed per
 * regime: its loops run the same way every time). The coefficients are those of a whole
 * sub-step whatever xe is. */
static void series_build(const hdd_actuator_plan *pl, const double (*rb)[2], int q, const double w[6], double xe,
                         series *s)
{
    const int n = pl->nq[q], np = (n + 5) / 4 * 4;
    const double L2 = pl->p.nd.L2, h = pl->h;
    const double(*rv)[8][2] = pl->rv[q];
    const v2d W0 = bc2(w[0]), W1 = bc2(w[1]), W2 = bc2(w[2]), W3 = bc2(w[3]), W4 = bc2(w[4]), W5 = bc2(w[5]);
    const v2d l2 = bc2(L2), hv = bc2(h);
    s->n = n;
    s->np = np;
    s->xe = xe;
    s->sn = w[4];
    s->cs = w[5];
    s->v02[0] = (v2d){w[0], w[2]};
    const double y0 = w[0] + L2 * w[2];
    s->y[0] = y0;
    v2d sy = {0.0, 0.0}, sd = {0.0, 0.0};
    int k = 0;
    for (; k < n; k += 2) { /* terms k, k + 1 */
        const v2d ab0 = row_apply(&rv[k][0][0], rb[k], W0, W1, W2, W3, W4, W5);
        const v2d ab1 = row_apply(&rv[k + 1][0][0], rb[k + 1], W0, W1, W2, W3, W4, W5);
        const v2d hk = ld2(pl->hk + k + 1); /* (h/(k+1), h/(k+2)) */
        s->v13[k] = ab0;
        s->v13[k + 1] = ab1;
        s->v02[k + 1] = ab0 * bc2(hk[0]);
        s->v02[k + 2] = ab1 * bc2(hk[1]);
        /* (dY_p/dtau coefficients k, k+1) = (z1 + L2 z3 coefficients k, k+1) */
        const v2d v = (v2d){ab0[0], ab1[0]} + l2 * (v2d){ab0[1], ab1[1]};
        const v2d yk = v * hk, dk = v * hv;
        st2(s->y + k + 1, yk);
        st2(s->d + k, dk);
        sy += yk;
        sd += dk;
    }
    if (k == n) { /* n even: the last term alone */
        const v2d ab0 = row_apply(&rv[k][0][0], rb[k], W0, W1, W2, W3, W4, W5);
        const double hk = pl->hk[k + 1], v = ab0[0] + L2 * ab0[1];
        s->v13[k] = ab0;
        s->v02[k + 1] = ab0 * bc2(hk);
        s->y[k + 1] = v * hk;
        s->d[k] = v * h;
        sy[0] += s->y[k + 1];
        sd[0] += s->d[k];
    }
    const v2d zero = {0.0, 0.0};
    for (int j = 0; j < 4; j++) { /* zero up to np (<= n + 5) */
        s->v13[n + 1 + j] = zero, s->d[n + 1 + j] = 0.0;
        s->v02[n + 2 + j] = zero, s->y[n + 2 + j] = 0.0;
    }
    if (xe == 1.0) {
        s->y_end[0] = y0 + (sy[0] + sy[1]);
        s->y_end[1] = sd[0] + sd[1];
    } else {
        const v2d e = poly2(s->y, s->d, xe, np);
        s->y_end[0] = e[0];
        s->y_end[1] = e[1];
    }
}

/* State at x (Horner in x^2 on the even and odd coefficient pairs); the plain sums at x = 1. */
static void series_state(const series *s, double x, double z[4])
{
    const int np = s->np;
    v2d z02, z13;
    if (x == 1.0) {
        v2d a02 = {0, 0}, a13 = {0, 0}, b02 = {0, 0}, b13 = {0, 0};
        for (int k = 0; k < np; k += 2) {
            a02 += s->v02[k], a13 += s->v13[k];
            b02 += s->v02[k + 1], b13 += s->v13[k + 1];
        }
        z02 = a02 + b02;
        z13 = a13 + b13;
    } else {
        const v2d X2 = bc2(x * x);
        v2d e02 = s->v02[np - 2], o02 = s->v02[np - 1], e13 = s->v13[np - 2], o13 = s->v13[np - 1];
        for (int k = np - 4; k >= 0; k -= 2) {
            e02 = e02 * X2 + s->v02[k], o02 = o02 * X2 + s->v02[k + 1];
            e13 = e13 * X2 + s->v13[k], o13 = o13 * X2 + s->v13[k + 1];
        }
        const v2d X = bc2(x);
        z02 = e02 + o02 * X;
        z13 = e13 + o13 * X;
    }
    z[0] = z02[0], z[1] = z13[0], z[2] = z02[1], z[3] = z13[1];
}

/* State and (sin th, cos th) at x: w = (z, sin, cos). */
static void series_at(const hdd_actuator_plan *pl, const series *s, double x, double w[6])
{
    series_state(s, x, w);
    /* rotation by u = 2 pi h x from the start of the series: (cos u, sin u / x) in x^2 */
    const int np = s->np;
    const double x2 = x * x;
    double c = pl->cosc[np - 2], sg = pl->sinc[np - 1];
    for (int k = np - 4; k >= 0; k -= 2) {
        c = c * x2 + pl->cosc[k];
        sg = sg * x2 + pl->sinc[k + 1];
    }
    sg *= x;
    w[4] = s->sn * c + s->cs * sg;
    w[5] = s->cs * c - s->sn * sg;
}

/* Y_p and dY_p/dx (order 0), or dY_p/dx and d2Y_p/dx2 (order 1), at x. */
ACT_INLINE void series_y(const series *s, int order, double x, double *y, double *y1)
{
    if (x == 0.0) {
        *y = order ? s->d[0] : s->y[0];
        *y1 = order ? s->d[1] : s->d[0];
        return;
    }
    if (x == s->xe && order == 0) {
        *y = s->y_end[0];
        *y1 = s->y_end[1];
        return;
    }
    if (order == 0) {
        const v2d r = poly2(s->y, s->d, x, s->np);
        *y = r[0];
        *y1 = r[1];
    } else { /* d2Y_p/dx2 = sum_k (k + 1) d[k + 1] x^k */
        double dd[NP];
        for (int k = 0; k + 1 < s->np; k++) dd[k] = (double)(k + 1) * s->d[k + 1];
        dd[s->np - 1] = 0.0;
        const v2d r = poly2(s->d, dd, x, s->np);
        *y = r[0];
        *y1 = r[1];
    }
}

/* hdd_event_yfun over this file's series (event_root.h); inlined into the search. */
ACT_INLINE void series_yfun(const void *ctx, int order, double x, double *y, double *y1)
{
    series_y(ctx, order, x, y, y1);
}

/* The two-end test of a regime in the form the step loop uses: a sub-step from (ya, da) to
 * (yb, db) (Y_p and dY_p/dtau) is searched if an end lies outside [lo, hi], or if dY_p
 * changes sign where an interior maximum (mx) or minimum (mn) could cross a boundary. Equal
 * to: some boundary has v > 0 at an end, or v' going from positive to negative. */
typedef struct gate {
    double lo, hi;
    int mx, mn;
} gate;

static gate gate_of(int side, double R)
{
    if (R <= 0) return (gate){-INFINITY, INFINITY, 0, 0}; /* R = 0: no events */
    if (side == 0) return (gate){-R, R, 1, 1};
    return side > 0 ? (gate){R, INFINITY, 0, 1} : (gate){-INFINITY, -R, 1, 0};
}

typedef struct exact_state {
    const hdd_actuator_plan *pl;
    act_recorder *r;
    double gb[3][4];          /* Gam (f0 + S fs) per regime */
    double rb[3][K + 1][2];   /* the columns of 1 and S of the rows: rv[q][k][6] + S rv[q][k][7] */
    hdd_error *err;
    size_t grazings;
} exact_state;

static void set_seek(exact_state *es, double S)
{
    const hdd_actuator_plan *pl = es->pl;
    for (int q = 0; q < 3; q++) {
        act_gamma_b(&pl->prop[q], S, es->gb[q]);
        for (int k = 0; k <= pl->nq[q]; k++)
            for (int c = 0; c < 2; c++) es->rb[q][k][c] = pl->rv[q][k][6][c] + S * pl->rv[q][k][7][c];
    }
}

/* Sub-step from tau_a (state z, side *side, sin/cos sn, cs) over h with an event search.
 * z_end is the matrix-exponential end state in the current regime. */
static int substep_events(exact_state *es, double tau_a, double sn, double cs, double *z, int *side,
                          const double z_end[4])
{
    const hdd_actuator_plan *pl = es->pl;
    const double L2 = pl->p.nd.L2, R = pl->p.nd.R, h = pl->h;
    double t_off = 0.0, xe = 1.0, w[6] = {z[0], z[1], z[2], z[3], sn, cs};
    int side0 = *side, nev = 0;
    series s;
    for (;;) {
        const int q = *side + 1;
        series_build(pl, es->rb[q], q, w, xe, &s);
        hdd_event_bound b[2];
        int nb = hdd_event_bounds(*side, R, b), jb = -1;
        double xbest = 2.0;
        for (int j = 0; j < nb; j++) {
            double x = hdd_event_first_violation(series_yfun, &s, &b[j], s.xe);
            if (x >= 0 && x < xbest) {
                xbest = x;
                jb = j;
            }
        }
        if (jb < 0) {
            if (t_off == 0.0) memcpy(z, z_end, 4 * sizeof *z);
            else series_state(&s, xe, z);
            break;
        }
        if (xbest < xe) series_at(pl, &s, xbest, w);
        else series_state(&s, xe, w); /* (sin, cos) unused: the sub-step ends here */
        const double t_ev = t_off + xbest * h;
        const double v = w[1] + L2 * w[3];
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
        int rc = act_rec_event(es->r, tau_a + t_ev, kind, ev_side, v, w, es->err);
        if (rc) return rc;
        nev++;
        *side = new_side;
        t_off = t_ev;
        if (t_off >= h) {
            memcpy(z, w, 4 * sizeof *z);
            break;
        }
        xe = (h - t_off) / h;
    }
    if (nev >= 2 && *side == side0) es->grazings += (size_t)nev / 2;
    return HDD_OK;
}

/* The step loop; `msub` is a compile-time constant 1 at the common call (one sub-step per
 * output step), so the inner loop disappears there. */
ACT_INLINE int exact_loop(const hdd_actuator_plan *pl, act_recorder *r, exact_state *es, size_t i0, double tau0,
                          size_t nsteps, const size_t msub, const volatile hdd_cancel_flag *cancel, double z[4], int *pside,
                          hdd_error *err)
{
    const double L2 = pl->p.nd.L2, R = pl->p.nd.R, dt = pl->o.dt;
    const size_t spr = pl->steps_per_rev;
    const double *trig = pl->trig;
    const int r0 = R <= 0;
    int side = *pside;
    double S = act_seek_level(pl, i0);
    size_t jstep = i0 % spr; /* step index within the revolution (counters, not divisions) */
    size_t to_seek = pl->seek_steps ? pl->seek_steps - i0 % pl->seek_steps : (size_t)-1;
    int q = r0 ? 2 : side + 1;
    gate gt = gate_of(side, R);
    const act_regime_prop *rp = &pl->prop[q];
    const double *P = rp->Phi, *G = rp->Gsc, *gb = es->gb[q];
    const v2d l2 = bc2(L2);
    v2d z01 = ld2(z), z23 = ld2(z + 2);
    v2d yd = z01 + l2 * z23; /* (Y_p, dY_p/dtau) at the sub-step start */
    /* a start outside the regime's interval is searched (after an event the state is on the
     * boundary, and the plain steps check their end values) */
    int pending = (yd[0] > gt.hi) | (yd[0] < gt.lo);
    for (size_t i = 1; i <= nsteps; i++) {
        if (to_seek == 0) { /* a seek at the start of this step */
            S = act_seek_level(pl, i0 + i - 1);
            set_seek(es, S);
            to_seek = pl->seek_steps;
        }
        const double *tr = trig + 2 * (jstep * msub);
        for (size_t sub = 0; sub < msub; sub++) {
            const double sn = tr[2 * sub], cs = tr[2 * sub + 1];
            /* the forcing terms do not depend on the state: off the step-to-step dependency chain */
            const v2d vs = bc2(sn), vc = bc2(cs);
            const v2d c01 = (ld2(G) * vs + ld2(G + 4) * vc) + ld2(gb);
            const v2d c23 = (ld2(G + 2) * vs + ld2(G + 6) * vc) + ld2(gb + 2);
            const v2d b0 = bc2(z01[0]), b1 = bc2(z01[1]), b2 = bc2(z23[0]), b3 = bc2(z23[1]);
            const v2d n01 = ((ld2(P) * b0 + ld2(P + 4) * b1) + (ld2(P + 8) * b2 + ld2(P + 12) * b3)) + c01;
            const v2d n23 = ((ld2(P + 2) * b0 + ld2(P + 6) * b1) + (ld2(P + 10) * b2 + ld2(P + 14) * b3)) + c23;
            const v2d ydb = n01 + l2 * n23;
            const double da = yd[1], yb = ydb[0], db = ydb[1];
            const int search = pending | (yb > gt.hi) | (yb < gt.lo) | (gt.mx & (da > 0) & (db < 0)) |
                               (gt.mn & (da < 0) & (db > 0));
            if (search) {
                double zs[4] = {z01[0], z01[1], z23[0], z23[1]};
                const double zn[4] = {n01[0], n01[1], n23[0], n23[1]};
                double tau_a = tau0 + (double)(i - 1) * dt + (double)sub * pl->h;
                int rc = substep_events(es, tau_a, sn, cs, zs, &side, zn);
                if (rc) return rc;
                z01 = ld2(zs);
                z23 = ld2(zs + 2);
                yd = z01 + l2 * z23;
                q = side + 1;
                gt = gate_of(side, R);
                rp = &pl->prop[q];
                P = rp->Phi, G = rp->Gsc, gb = es->gb[q];
                pending = (yd[0] > gt.hi) | (yd[0] < gt.lo);
            } else {
                z01 = n01;
                z23 = n23;
                yd = ydb;
            }
        }
        jstep = jstep + 1 == spr ? 0 : jstep + 1;
        to_seek--;
        if (r0) side = yd[0] >= 0 ? 1 : -1;
        /* the row carries the next step's level (set_seek then rewrites es->gb, which gb points into) */
        const double Sn = to_seek == 0 ? act_seek_level(pl, i0 + i) : S;
        const double zr[4] = {z01[0], z01[1], z23[0], z23[1]};
        act_rec_step(r, i, tau0 + (double)i * dt, zr, side, Sn, trig[2 * (jstep * msub)]);
        if ((i & 4095u) == 0) {
            if (!hdd_all_finite(zr, 4))
                return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: state not finite at tau = %g",
                                     tau0 + (double)i * dt);
            if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "actuator: interrupted");
        }
    }
    z[0] = z01[0], z[1] = z01[1], z[2] = z23[0], z[3] = z23[1];
    *pside = side;
    return HDD_OK;
}

int act_run_exact(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                  size_t nsteps, const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err)
{
    exact_state es = {.pl = pl, .r = r, .err = err, .grazings = 0};
    int side = hdd_actuator_side_of(&pl->p, z0);
    set_seek(&es, act_seek_level(pl, i0));
    act_rec_step(r, 0, tau0, z0, side, act_seek_level(pl, i0), pl->trig[2 * ((i0 % pl->steps_per_rev) * pl->msub)]);
    double z[4] = {z0[0], z0[1], z0[2], z0[3]};
    int rc = pl->msub == 1 ? exact_loop(pl, r, &es, i0, tau0, nsteps, 1, cancel, z, &side, err)
                           : exact_loop(pl, r, &es, i0, tau0, nsteps, pl->msub, cancel, z, &side, err);
    if (rc) return rc;
    if (!hdd_all_finite(z, 4))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: state not finite at the end of the run");
    r->res.summary.grazings = es.grazings;
    memcpy(zf, z, 4 * sizeof *zf);
    return HDD_OK;
}
