/* event_root.h: the location of a clearance contact event inside one sub-step, shared by the
 * actuator's exact integrator (src/actuator/exact.c) and the servo's pivot plant
 * (src/servo/pivot_step.c); docs/theory.md 3.3.
 *
 * A regime is left when a violation function v = sg (y - bnd) of one of its boundaries turns
 * positive: in free flight v = y - R and -R - y, in contact +1 v = R - y, in contact -1
 * v = y + R (hdd_event_bounds). y(x) is the caller's Taylor series of the pivot displacement
 * over the scaled time x in [0, xe]; the caller passes it as `yfun` (y and dy/dx for order 0,
 * dy/dx and d2y/dx2 for order 1) with its context. hdd_event_first_violation finds the first x
 * at which v > 0: the interior extremum of y first when v' changes sign, then the root of v by
 * safeguarded Newton (hdd_event_bracket_root) to 2 ulp of x, on the far side of the crossing,
 * so that a located event is never short of it.
 *
 * Header-only and always inlined: the actuator's step loop runs these on its hot path, and a
 * constant yfun is inlined into them (no call through a pointer, no allocation). */
#ifndef HDDYN_CORE_EVENT_ROOT_H
#define HDDYN_CORE_EVENT_ROOT_H

#include <math.h>

#define HDD_EVENT_INLINE static inline __attribute__((always_inline))

/* One boundary: v = sg (y - bnd) > 0 means the state left its regime. */
typedef struct hdd_event_bound {
    double sg, bnd;
} hdd_event_bound;

/* y and dy/dx (order 0), or dy/dx and d2y/dx2 (order 1), at x. */
typedef void (*hdd_event_yfun)(const void *ctx, int order, double x, double *y, double *y1);

/* The boundaries of regime `side` (0 free flight, +1 / -1 contact) at clearance r: 2 or 1. */
HDD_EVENT_INLINE int hdd_event_bounds(int side, double r, hdd_event_bound out[2])
{
    if (side == 0) {
        out[0] = (hdd_event_bound){1.0, r};
        out[1] = (hdd_event_bound){-1.0, -r};
        return 2;
    }
    out[0] = side > 0 ? (hdd_event_bound){-1.0, r} : (hdd_event_bound){1.0, -r};
    return 1;
}

/* v and dv/dx (order 0), or v' and dv'/dx (order 1), of boundary b at x. */
HDD_EVENT_INLINE void hdd_event_vfun(hdd_event_yfun yfun, const void *ctx, const hdd_event_bound *b, int order,
                                     double x, double *v, double *v1)
{
    double y, y1;
    yfun(ctx, order, x, &y, &y1);
    *v = order == 0 ? b->sg * (y - b->bnd) : b->sg * y;
    *v1 = b->sg * y1;
}

/* Root of f (order 0: v, 1: v') in [lo, hi] with f(lo) <= 0 < f(hi) for `up`, or the reverse;
 * flo, fhi are f at the ends when known (else NaN). Safeguarded Newton from the secant point
 * (bisection when a Newton step leaves the bracket) until the step is below 2 ulp; the point
 * returned is on the f > 0 side (for `up`), so that the located event is never short of the
 * crossing. */
HDD_EVENT_INLINE double hdd_event_bracket_root(hdd_event_yfun yfun, const void *ctx, const hdd_event_bound *b,
                                               int order, double lo, double hi, int up, double flo, double fhi)
{
    const double eps = 2.220446049250313e-16;
    /* start at the secant point of the bracket when its end values are known (most crossings
     * are transversal: Newton then needs two or three steps) */
    double x = 0.5 * (lo + hi);
    if (isfinite(flo) && isfinite(fhi) && flo != fhi) {
        const double xs = lo + (hi - lo) * flo / (flo - fhi);
        if (xs > lo && xs < hi) x = xs;
    }
    for (int it = 0; it < 100; it++) {
        double f, f1;
        hdd_event_vfun(yfun, ctx, b, order, x, &f, &f1);
        if (!up) f = -f, f1 = -f1;
        if (f == 0) return x;
        if (f > 0) hi = x;
        else lo = x;
        double xn = (f1 != 0) ? x - f / f1 : 0.5 * (lo + hi);
        if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
        if (fabs(xn - x) <= 2.0 * eps || hi - lo <= 2.0 * eps) { /* x in [0, 1]: 2 ulp of 1 */
            if (f > 0) return x; /* converged, and already beyond the crossing */
            x = xn;
            break;
        }
        x = xn;
    }
    /* step onto the f > 0 side within a few ulp, else the bracket end */
    for (int k = 0; k < 8; k++) {
        double f, f1;
        hdd_event_vfun(yfun, ctx, b, order, x, &f, &f1);
        if (!up) f = -f;
        if (f >= 0) return x;
        x = nextafter(x, 2.0);
        if (x > hi) break;
    }
    return hi;
}

/* First x in [0, xe] at which boundary b is violated, or -1. */
HDD_EVENT_INLINE double hdd_event_first_violation(hdd_event_yfun yfun, const void *ctx, const hdd_event_bound *b,
                                                  double xe)
{
    double va, da, vb, db;
    hdd_event_vfun(yfun, ctx, b, 0, 0.0, &va, &da);
    if (va > 0 && da >= 0) return 0.0; /* already outside and not coming back: switch now */
    hdd_event_vfun(yfun, ctx, b, 0, xe, &vb, &db);
    double xm = -1, vm = 0, dm;
    if ((da > 0 && db < 0) || (da < 0 && db > 0)) {
        xm = hdd_event_bracket_root(yfun, ctx, b, 1, 0.0, xe, da < 0, da, db); /* root of v' */
        hdd_event_vfun(yfun, ctx, b, 0, xm, &vm, &dm);
    }
    if (xm >= 0 && da > 0) { /* maximum inside */
        if (vm > 0) return va <= 0 ? hdd_event_bracket_root(yfun, ctx, b, 0, 0.0, xm, 1, va, vm) : 0.0;
        return -1;
    }
    if (vb <= 0) return -1;
    if (xm >= 0) { /* minimum inside, violated at the end */
        if (vm <= 0) return hdd_event_bracket_root(yfun, ctx, b, 0, xm, xe, 1, vm, vb);
        return 0.0;
    }
    if (va <= 0) return hdd_event_bracket_root(yfun, ctx, b, 0, 0.0, xe, 1, va, vb);
    /* outside at the start but moving in (rounding at the boundary) and outside at the end:
     * look for the dip inside by sampling */
    for (int j = 1; j < 64; j++) {
        const double x = j / 64.0 * xe;
        double v, d;
        hdd_event_vfun(yfun, ctx, b, 0, x, &v, &d);
        if (v <= 0) return hdd_event_bracket_root(yfun, ctx, b, 0, x, xe, 1, v, vb);
    }
    return 0.0;
}

#endif
