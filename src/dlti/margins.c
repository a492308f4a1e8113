/* margins.c: every gain crossover and phase crossover of a SISO loop, with their margins, and
 * the peak of the sensitivity (Franklin, Powell and Workman, Digital Control of Dynamic
 * Systems, 3rd ed., section 7.3; Astrom and Wittenmark, Computer-Controlled Systems, 3rd ed.,
 * section 3.4: the Nyquist criterion and margins of a sampled loop on z = exp(j w T)).
 *
 * A loop with resonances crosses |L| = 1 and arg L = 180 deg several times, so every crossing
 * is found: sign changes of log|L| (gain) and of Im L where Re L < 0 (phase) are bracketed on a
 * log-spaced grid and each refined by Brent's method (R. P. Brent, Algorithms for Minimization
 * without Derivatives, 1973, chapter 4: secant / inverse quadratic steps safeguarded by
 * bisection). Two crossings closer than one grid step apart are missed; the grid's size is an
 * option. Only true crossings of -180 deg (mod 360) count: where Im L is within rounding of zero
 * relative to |L| (phase_tol), its sign says nothing, so a loop whose phase only tends to
 * -180 deg (a double integrator at low frequency) has no phase crossover there. At the Nyquist
 * frequency L is real, so a negative L(-1) is a phase crossover there unless it is a rounded
 * zero. L is evaluated on the modal form (modal.c: O(n) per frequency, each value within
 * HDD_DLTI_MODAL_RTOL of the exact response, the Hessenberg form taking over where it is not). */
#include "hddyn/dlti.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

enum { KIND_GAIN, KIND_IMAG, KIND_NEG_S };

typedef struct ctx {
    hdd_dlti_fr *fr;
    int kind;
    int fault;
} ctx;

static double fval(ctx *c, double w)
{
    double complex L;
    if (hdd_dlti_fr_eval(c->fr, w, &L) != HDD_OK) {
        c->fault = 1;
        return NAN;
    }
    switch (c->kind) {
    case KIND_GAIN:
        return log(cabs(L));
    case KIND_IMAG:
        return cimag(L);
    default:
        return -cabs(1.0 / (1.0 + L));
    }
}

/* Brent's zero finder on [a, b] with f(a) f(b) <= 0 (Brent 1973, procedure zero). */
static double brent_zero(ctx *c, double a, double b, double fa, double fb, double xtol)
{
    double cc = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
            cc = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = cc;
            cc = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        double tol = 2 * DBL_EPSILON * fabs(b) + 0.5 * xtol * fabs(b);
        double m = 0.5 * (cc - b);
        if (fabs(m) <= tol || fb == 0) return b;
        if (fabs(e) < tol || fabs(fa) <= fabs(fb)) {
            d = e = m;
        } else {
            double s = fb / fa, p, q;
            if (a == cc) {
                p = 2 * m * s;
                q = 1 - s;
            } else {
                double qq = fa / fc, r = fb / fc;
                p = s * (2 * m * qq * (qq - r) - (b - a) * (r - 1));
                q = (qq - 1) * (r - 1) * (s - 1);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2 * p < 3 * m * q - fabs(tol * q) && p < fabs(0.5 * e * q)) {
                e = d;
                d = p / q;
            } else {
                d = e = m;
            }
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        fb = fval(c, b);
        if (c->fault) return b;
    }
    return b;
}

/* Golden-section maximisation of |S| = -f on [a, b]. */
static double golden_max(ctx *c, double a, double b, double xtol)
{
    const double r = 0.5 * (sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a);
    double f1 = fval(c, x1), f2 = fval(c, x2);
    while (fabs(b - a) > xtol * fabs(x1) && !c->fault) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = fval(c, x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = fval(c, x2);
        }
    }
    return f1 < f2 ? x1 : x2;
}

void hdd_margins_free(hdd_margins *m)
{
    if (!m) return;
    hdd_allocator al = m->alloc;
    hdd_mem_free(&al, m->gain);
    hdd_mem_free(&al, m->phase);
    hdd_mem_free(&al, m);
}

static void fill(hdd_crossover *x, double w, double complex L, int is_gain, int rising)
{
    x->w = w;
    x->mag_db = 20 * log10(cabs(L));
    x->phase_deg = carg(L) * 180.0 / M_PI;
    if (is_gain) {
        double pm = 180.0 + x->phase_deg;
        if (pm > 180.0) pm -= 360.0;
        x->margin = pm;
    } else {
        x->margin = -x->mag_db;
    }
    x->rising = rising;
}

int hdd_dlti_margins(const hdd_dlti *l, const hdd_margin_opts *opts, hdd_margins **out, hdd_error *err)
{
    *out = NULL;
    if (l->m != 1 || l->p != 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "margins: the loop must be SISO (it is %zu x %zu)", l->p, l->m);
    hdd_margin_opts o = {0};
    if (opts) o = *opts;
    double wnyq = l->ts > 0 ? M_PI / l->ts : INFINITY;
    if (o.wmax == 0) o.wmax = wnyq;
    if (!isfinite(o.wmax) || !(o.wmax > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "margins: a continuous loop needs a finite band (wmax)");
    if (o.wmax > wnyq * (1 + 1e-12))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "margins: band end %g rad/s above the Nyquist frequency %g rad/s", o.wmax, wnyq);
    if (o.wmin == 0) o.wmin = 1e-4 * o.wmax;
    if (!(o.wmin > 0) || !(o.wmin < o.wmax))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "margins: bad band [%g, %g] rad/s", o.wmin, o.wmax);
    if (o.ngrid == 0) o.ngrid = 20000;
    if (o.ngrid < 3 || o.ngrid > 100000000)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "margins: grid of %zu points", o.ngrid);
    if (o.xtol == 0) o.xtol = 1e-13;
    if (o.phase_tol == 0) o.phase_tol = 1e-8;
    if (!(o.phase_tol > 0 && o.phase_tol < 1e-2))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "margins: phase_tol %g outside (0, 0.01)", o.phase_tol);
    int at_nyq = o.wmax >= wnyq * (1 - 1e-12);
    if (at_nyq) o.wmax = wnyq;

    size_t N = o.ngrid;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_margins *res = hdd_mem_calloc(al, 1, sizeof *res);
    if (res) res->alloc = *al;
    double *w = hdd_mem_calloc(al, N, sizeof *w);
    double complex *L = hdd_mem_calloc(al, N, sizeof *L);
    hdd_dlti_fr *fr = NULL;
    int rc;
    if (!res || !w || !L) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "margins: out of memory");
        goto done;
    }
    /* the modal evaluator: O(n) per frequency, each evaluation within HDD_DLTI_MODAL_RTOL (modal.c) */
    rc = hdd_dlti_fr_create_modal(l, 0, 0, &fr, err);
    if (rc) goto done;
    double lr = log(o.wmax / o.wmin);
    for (size_t k = 0; k < N; k++) {
        w[k] = o.wmin * exp(lr * (double)k / (double)(N - 1));
        if (k == N - 1) w[k] = o.wmax;
        if (hdd_dlti_fr_eval(fr, w[k], &L[k]) != HDD_OK) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "margins: the loop has a pole on the unit circle at %g rad/s", w[k]);
            goto done;
        }
    }
    /* count the brackets first, then fill */
    size_t cap_g = 0, cap_p = 1;
    for (size_t k = 0; k + 1 < N; k++) {
        double a = log(cabs(L[k])), b = log(cabs(L[k + 1]));
        if ((a < 0) != (b < 0)) cap_g++;
        if ((cimag(L[k]) < 0) != (cimag(L[k + 1]) < 0)) cap_p++;
    }
    res->gain = hdd_mem_calloc(al, cap_g + 1, sizeof(hdd_crossover));
    res->phase = hdd_mem_calloc(al, cap_p + 1, sizeof(hdd_crossover));
    if (!res->gain || !res->phase) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "margins: out of memory");
        goto done;
    }
    ctx c = {fr, KIND_GAIN, 0};
    for (size_t k = 0; k + 1 < N; k++) {
        double a = log(cabs(L[k])), b = log(cabs(L[k + 1]));
        if ((a < 0) == (b < 0)) continue;
        c.kind = KIND_GAIN;
        double wr = brent_zero(&c, w[k], w[k + 1], a, b, o.xtol);
        double complex Lr;
        if (c.fault || hdd_dlti_fr_eval(fr, wr, &Lr) != HDD_OK) goto numfail;
        fill(&res->gain[res->ngain++], wr, Lr, 1, b > a);
    }
    /* Phase crossovers: sign changes of Im L between grid points where its sign is known, i.e.
     * where L is off the real axis by more than the resolution of the phase: |Im L| > tol |L|.
     * A loop that starts as a double integrator has arg L -> -180 deg as w -> 0 without crossing
     * it, and there Im L is at the rounding level of |L|, its sign noise: those points bridge
     * nothing and make no crossing.
     * A run of such points between two resolved points of opposite sign is one bracket. The
     * Nyquist point (L real there) is left to the check below. */
    size_t last = at_nyq ? N - 1 : N; /* points that may bound a bracket: [0, last) */
    size_t prev = SIZE_MAX;
    /* the phase's resolution at w: phase_tol, or for a discrete loop the rounding of z = e^{jwT}
     * itself: z - 1 (the distance to an integrator's pole) is known to about eps / (w T)
     * relative, and each of up to n such poles adds that to arg L */
    const double zres = l->ts > 0 ? (double)(l->n ? l->n : 1) * DBL_EPSILON / l->ts : 0.0;
    for (size_t k = 0; k < last; k++) {
        double tol = fmax(o.phase_tol, zres / w[k]);
        if (!(fabs(cimag(L[k])) > tol * cabs(L[k]))) continue; /* not resolved off the axis */
        if (prev == SIZE_MAX || (cimag(L[prev]) < 0) == (cimag(L[k]) < 0)) {
            prev = k;
            continue;
        }
        double a = cimag(L[prev]), b = cimag(L[k]);
        c.kind = KIND_IMAG;
        double wr = brent_zero(&c, w[prev], w[k], a, b, o.xtol);
        prev = k;
        double complex Lr;
        if (c.fault || hdd_dlti_fr_eval(fr, wr, &Lr) != HDD_OK) goto numfail;
        if (creal(Lr) >= 0) continue; /* a crossing of the positive real axis */
        fill(&res->phase[res->nphase++], wr, Lr, 0, b > a);
    }
    /* At the Nyquist frequency L is real: a negative L(-1) is a phase crossover unless L(-1)
     * is a rounded zero (a zero of L at z = -1, as the ZOH double integrator's): then |L| falls
     * towards w = pi / ts far below its value one grid step before. */
    if (at_nyq && creal(L[N - 1]) < 0 && cabs(L[N - 1]) > o.phase_tol * cabs(L[N - 2])) {
        hdd_crossover *x = &res->phase[res->nphase++];
        fill(x, w[N - 1], creal(L[N - 1]) + 0.0 * I, 0, 0);
    }
    /* summary margins: the crossing closest to instability of each kind */
    res->gm_db = NAN;
    res->pm_deg = NAN;
    for (size_t i = 0; i < res->ngain; i++)
        if (isnan(res->pm_deg) || fabs(res->gain[i].margin) < fabs(res->pm_deg)) res->pm_deg = res->gain[i].margin;
    for (size_t i = 0; i < res->nphase; i++)
        if (isnan(res->gm_db) || fabs(res->phase[i].margin) < fabs(res->gm_db)) res->gm_db = res->phase[i].margin;
    /* peak of |S|: grid maximum refined by golden section on its two neighbouring intervals */
    size_t kmax = 0;
    double smax = -1;
    for (size_t k = 0; k < N; k++) {
        double s = cabs(1.0 / (1.0 + L[k]));
        if (s > smax) {
            smax = s;
            kmax = k;
        }
    }
    double wpk = w[kmax];
    if (kmax > 0 && kmax + 1 < N) {
        c.kind = KIND_NEG_S;
        double wg = golden_max(&c, w[kmax - 1], w[kmax + 1], o.xtol > 1e-10 ? o.xtol : 1e-10);
        if (c.fault) goto numfail;
        double sg = -fval(&c, wg);
        if (sg > smax) {
            smax = sg;
            wpk = wg;
        }
    }
    res->peak_s_db = 20 * log10(smax);
    res->peak_s_w = wpk;
    if (!isfinite(res->peak_s_db)) goto numfail;
    *out = res;
    res = NULL; /* the caller's */
    rc = HDD_OK;
    goto done;
numfail:
    rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "margins: the loop's response is not finite near a crossover");
done:
    hdd_dlti_fr_free(fr);
    hdd_mem_free(al, w);
    hdd_mem_free(al, L);
    hdd_margins_free(res);
    return rc;
}
