/* pivot_step.c: one fast period of the pivot plant with the voice-coil force held.
 *
 * Each sub-step h is one product with the regime's planned rows of exp(Maug h)
 * (pivot_plan.c). A sub-step is searched for contact transitions only when its two ends allow
 * one: a boundary violated at the end (v > 0), or v' going from positive to negative (an
 * interior maximum: y_p touches +-r and turns back within the sub-step), with the violation
 * functions v = y_p - r, -r - y_p in free flight, r - y_p in contact +1, y_p + r in contact -1
 * (the actuator's exact method, docs/theory.md 3.3). The search expands the state about the
 * start of the (rest of the) sub-step in its Taylor series, x(x0 + xi h) = sum_k xi^k T_k w,
 * from the planned terms (with rho h <= 1/2 exact to round-off), finds the extremum of y_p
 * first when v' changes sign, and refines the first root of v by safeguarded Newton to 2 ulp
 * of the scaled time, on the far side of the crossing. The state at the event is the series
 * at the root; the rest of the sub-step is expanded again in the new regime and searched
 * again. No matrix exponential, no allocation. */
#include <math.h>
#include <string.h>

#include "core/event_root.h"
#include "pivot_internal.h"

int hdd_servo_pivot_work_create(const hdd_servo_pivot_plan *pl, hdd_servo_pivot_work **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_pivot_work *w = hdd_mem_calloc(a, 1, sizeof *w);
    if (!w) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    w->alloc = *a;
    const size_t n = pl->n;
    w->pl = pl;
    w->x = hdd_mem_calloc(a, n, sizeof *w->x);
    w->w = hdd_mem_calloc(a, n + 2, sizeof *w->w);
    w->coef = hdd_mem_calloc(a, (size_t)SP_TAYLOR_MAX * n, sizeof *w->coef);
    w->ycoef = hdd_mem_calloc(a, (size_t)SP_TAYLOR_MAX, sizeof *w->ycoef);
    w->tmp = hdd_mem_calloc(a, n, sizeof *w->tmp);
    w->ev = hdd_mem_calloc(a, pl->o.max_events_per_step, sizeof *w->ev);
    if (!w->x || !w->w || !w->coef || !w->ycoef || !w->tmp || !w->ev) {
        hdd_servo_pivot_work_free(w);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    }
    hdd_servo_pivot_work_reset(w, NULL);
    *out = w;
    return HDD_OK;
}

void hdd_servo_pivot_work_free(hdd_servo_pivot_work *w)
{
    if (!w) return;
    const hdd_allocator a = w->alloc;
    HDD_MEM_FREE_ALL(&a, w->x, w->w, w->coef, w->ycoef, w->tmp, w->ev, w);
}

static int side_of(const hdd_servo_pivot_plan *pl, const double *x)
{
    const double r = pl->p.r, y = x[0], v = x[pl->d];
    if (pl->linear) return 1;
    if (y > r || (y == r && v >= 0)) return 1;
    if (y < -r || (y == -r && v <= 0)) return -1;
    return 0;
}

void hdd_servo_pivot_work_reset(hdd_servo_pivot_work *w, const double *x0)
{
    const hdd_servo_pivot_plan *pl = w->pl;
    if (x0) memcpy(w->x, x0, pl->n * sizeof *w->x);
    else memset(w->x, 0, pl->n * sizeof *w->x);
    w->side = side_of(pl, w->x);
    if (!x0 && !pl->linear && pl->p.r > 0) w->side = 0; /* at rest in the middle of the clearance */
    w->t = 0.0;
    w->steps = 0;
    w->events = w->onsets = 0;
    w->nev = w->nev_step = 0;
}

/* ---- the series of y_p over [0, xe] ---------------------------------------------------------- */

typedef struct series {
    const double *y; /* y_p coefficients */
    int K;
    double xe;
} series;

static inline double coef_y(const series *s, int k) { return s->y[k]; }

/* y_p and dy_p/dxi (order 0), or dy_p/dxi and d2y_p/dxi2 (order 1), at xi (Horner). */
static void series_y(const series *s, int order, double x, double *f, double *f1)
{
    double a = 0.0, b = 0.0, c = 0.0;
    for (int k = s->K - 1; k >= 0; k--) {
        c = c * x + b;
        b = b * x + a;
        a = a * x + coef_y(s, k);
    }
    /* a = y, b = y', c = y'' / 2 */
    if (order == 0) *f = a, *f1 = b;
    else *f = b, *f1 = 2.0 * c;
}

/* hdd_event_yfun over this file's series: the event search is the actuator's (event_root.h). */
static inline void series_yfun(const void *ctx, int order, double x, double *y, double *y1)
{
    series_y(ctx, order, x, y, y1);
}

/* Whether a sub-step from (ya, va) to (yb, vb) (y_p and its rate) may cross a boundary of side. */
static int may_cross(int side, double r, double ya, double va, double yb, double vb)
{
    hdd_event_bound b[2];
    const int nb = hdd_event_bounds(side, r, b);
    for (int j = 0; j < nb; j++) {
        const double v0 = b[j].sg * (ya - b[j].bnd), v1 = b[j].sg * (yb - b[j].bnd);
        const double d0 = b[j].sg * va, d1 = b[j].sg * vb;
        if (v1 > 0 || v0 > 0 || (d0 > 0 && d1 < 0)) return 1;
    }
    return 0;
}

/* x = E w (n x (n + 2) times w). */
static void apply(const double *E, size_t n, const double *w, double *x)
{
    memset(x, 0, n * sizeof *x);
    for (size_t j = 0; j < n + 2; j++) {
        const double wj = w[j];
        if (wj == 0.0) continue;
        const double *col = E + j * n;
        for (size_t i = 0; i < n; i++) x[i] += col[i] * wj;
    }
}

/* The series coefficients of regime q about w: coef[k n + i] = (T_k w)_i. */
static void series_coef(const sp_regime *rg, size_t n, const double *w, double *coef)
{
    for (int k = 0; k < rg->nterms; k++) apply(rg->T + (size_t)k * n * (n + 2), n, w, coef + (size_t)k * n);
}

/* State at xi from the coefficients (Horner). */
static void series_state(const double *coef, int K, size_t n, double xi, double *x)
{
    memcpy(x, coef + (size_t)(K - 1) * n, n * sizeof *x);
    for (int k = K - 2; k >= 0; k--) {
        const double *c = coef + (size_t)k * n;
        for (size_t i = 0; i < n; i++) x[i] = x[i] * xi + c[i];
    }
}

static int record(hdd_servo_pivot_work *w, double t, int onset, int side, double yp, double vp, hdd_error *err)
{
    const hdd_servo_pivot_plan *pl = w->pl;
    if (w->nev_step >= pl->o.max_events_per_step)
        return hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                             "pivot plant: more than %zu contact transitions in the fast period ending at t = %.9g s "
                             "(chattering)",
                             pl->o.max_events_per_step, (double)(w->steps + 1) * pl->T);
    hdd_servo_pivot_event *e = &w->ev[w->nev++];
    e->t = t;
    e->onset = onset;
    e->side = side;
    e->y_p = yp;
    e->v_p = vp;
    w->nev_step++;
    w->events++;
    w->onsets += (size_t)onset;
    return HDD_OK;
}

/* One sub-step from t0 with an event search; x holds the start state and receives the end
 * state; xn is the end state of the current regime's exponential. */
static int substep_events(hdd_servo_pivot_work *w, const sp_segment *sg, double t0, double F, const double *xn,
                          hdd_error *err)
{
    const hdd_servo_pivot_plan *pl = w->pl;
    const size_t n = pl->n, d = pl->d;
    const double h = sg->h, r = pl->p.r;
    double off = 0.0; /* fraction of h done */
    for (;;) {
        const sp_regime *rg = &sg->reg[w->side + 1];
        const size_t na = n + 2;
        memcpy(w->w, w->x, n * sizeof *w->x);
        w->w[n] = F;
        w->w[n + 1] = 1.0;
        /* the y_p series alone for the search (a sub-step searched without a transition needs
         * nothing more); the whole state's series only where it is evaluated */
        for (int k = 0; k < rg->nterms; k++) {
            const double *t = rg->Ty + (size_t)k * na;
            double v = 0.0;
            for (size_t j = 0; j < na; j++) v += t[j] * w->w[j];
            w->ycoef[k] = v;
        }
        series s = {w->ycoef, rg->nterms, 1.0 - off};
        hdd_event_bound b[2];
        const int nb = hdd_event_bounds(w->side, r, b);
        int jb = -1;
        double xbest = 2.0;
        for (int j = 0; j < nb; j++) {
            const double xi = hdd_event_first_violation(series_yfun, &s, &b[j], s.xe);
            if (xi >= 0 && xi < xbest) xbest = xi, jb = j;
        }
        if (jb < 0) {
            if (off == 0.0) memcpy(w->x, xn, n * sizeof *w->x);
            else {
                series_coef(rg, n, w->w, w->coef);
                series_state(w->coef, rg->nterms, n, s.xe, w->x);
            }
            return HDD_OK;
        }
        series_coef(rg, n, w->w, w->coef);
        series_state(w->coef, rg->nterms, n, xbest, w->x);
        const double te = t0 + (off + xbest) * h;
        int rc;
        if (w->side == 0) {
            const int ns = b[jb].sg > 0 ? 1 : -1;
            rc = record(w, te, 1, ns, w->x[0], w->x[d], err);
            w->side = ns;
        } else {
            rc = record(w, te, 0, w->side, w->x[0], w->x[d], err);
            w->side = 0;
        }
        if (rc) return rc;
        off += xbest;
        if (off >= 1.0 || xbest >= s.xe) return HDD_OK;
    }
}

int hdd_servo_pivot_step(const hdd_servo_pivot_plan *pl, hdd_servo_pivot_work *w, double u0, double u1,
                         hdd_error *err)
{
    const size_t n = pl->n, d = pl->d;
    const double r = pl->p.r, tstart = (double)w->steps * pl->T;
    w->nev = w->nev_step = 0;
    for (int g = 0; g < 2; g++) {
        const sp_segment *sg = &pl->seg[g];
        if (sg->len <= 0) continue;
        const double F = g ? u1 : u0, t0 = tstart + (g ? pl->tau : 0.0);
        for (size_t sub = 0; sub < sg->m; sub++) {
            const sp_regime *rg = &sg->reg[pl->linear ? 2 : w->side + 1];
            memcpy(w->w, w->x, n * sizeof *w->x);
            w->w[n] = F;
            w->w[n + 1] = 1.0;
            apply(rg->E, n, w->w, w->tmp);
            if (!pl->linear && may_cross(w->side, r, w->x[0], w->x[d], w->tmp[0], w->tmp[d])) {
                /* the search leaves w->tmp alone: it is the end state when nothing is found */
                int rc = substep_events(w, sg, t0 + (double)sub * sg->h, F, w->tmp, err);
                if (rc) return rc;
            } else {
                double *t = w->x;
                w->x = w->tmp;
                w->tmp = t;
            }
        }
    }
    w->steps++;
    w->t = (double)w->steps * pl->T;
    if (!hdd_all_finite(w->x, n))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "pivot plant: state not finite at t = %.9g s", w->t);
    return HDD_OK;
}

double hdd_servo_pivot_head(const hdd_servo_pivot_plan *pl, const hdd_servo_pivot_work *w)
{
    double y = 0.0;
    for (size_t i = 0; i < pl->d; i++) y += pl->out[i] * w->x[i];
    return y;
}

double hdd_servo_pivot_yp(const hdd_servo_pivot_work *w) { return w->x[0]; }
const double *hdd_servo_pivot_state(const hdd_servo_pivot_work *w) { return w->x; }
int hdd_servo_pivot_side(const hdd_servo_pivot_work *w) { return w->side; }
double hdd_servo_pivot_time(const hdd_servo_pivot_work *w) { return w->t; }

const hdd_servo_pivot_event *hdd_servo_pivot_step_events(const hdd_servo_pivot_work *w, size_t *n)
{
    *n = w->nev;
    return w->ev;
}

size_t hdd_servo_pivot_events_total(const hdd_servo_pivot_work *w) { return w->events; }
size_t hdd_servo_pivot_onsets_total(const hdd_servo_pivot_work *w) { return w->onsets; }
