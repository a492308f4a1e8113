/* stabilise.c: the stabilisation diagram's labels and the choice of the physical poles.
 *
 * Labels: a pole of order n is compared with the nearest pole (in frequency) of the previous
 * order computed: stable in frequency when |df|/f <= tol_freq, in damping when
 * |dzeta|/zeta <= tol_damp, in participation when 1 - MAC(l, l_prev) <= tol_vec
 * (Peeters et al. 2004, section 3; the defaults 1%, 5%, 2% are the usual ones).
 * Selection (automatic): the poles labelled stable in all three and physical (0 < zeta <=
 * max_damping) are sorted by frequency and joined into clusters where consecutive frequencies
 * differ by at most cluster_tol (relative); a cluster that holds two poles of one order holds
 * that many modes and is split at its largest frequency gaps; a cluster is a mode when its poles
 * come from at least min_fraction of the orders computed. The mode's pole is the median
 * frequency and median damping of its cluster, its participation vector that of the member
 * nearest the median frequency. Manual: in each band (lo, hi) the largest cluster whose median
 * lies in the band; for each given frequency the largest cluster nearest to it (within 10%). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ema_internal.h"

void hdd_ema_pole_finish(hdd_ema_pole *p, const hdd_ema_options *o)
{
    double complex lam = p->lambda;
    if (o->exp_tau_s > 0) lam += 1.0 / o->exp_tau_s;
    double w = cabs(lam);
    p->freq_hz = w / (2 * acos(-1.0));
    p->damping = w > 0 ? -creal(lam) / w : 0;
    p->physical = p->damping > 0 && p->damping <= o->max_damping;
}

static double mac_c(const double complex *a, const double complex *b, size_t m)
{
    double complex s = 0;
    double na = 0, nb = 0;
    for (size_t j = 0; j < m; j++) {
        s += conj(a[j]) * b[j];
        na += creal(a[j] * conj(a[j]));
        nb += creal(b[j] * conj(b[j]));
    }
    return na > 0 && nb > 0 ? creal(s * conj(s)) / (na * nb) : 0;
}

void hdd_ema_label(hdd_ema_result *r, size_t first, size_t end, size_t pfirst, size_t pend, size_t m,
                   const hdd_ema_options *o)
{
    for (size_t p = first; p < end; p++) {
        hdd_ema_pole *a = &r->poles[p];
        size_t best = (size_t)-1;
        double bd = HUGE_VAL;
        for (size_t q = pfirst; q < pend; q++) {
            double d = fabs(r->poles[q].freq_hz - a->freq_hz);
            if (d < bd) {
                bd = d;
                best = q;
            }
        }
        a->label = HDD_EMA_NEW;
        if (best == (size_t)-1 || !(bd <= o->tol_freq * a->freq_hz)) continue;
        const hdd_ema_pole *b = &r->poles[best];
        int dmp = fabs(a->damping - b->damping) <= o->tol_damp * fabs(a->damping);
        int vec = 1 - mac_c(r->participation + m * p, r->participation + m * best, m) <= o->tol_vec;
        a->label = dmp && vec ? HDD_EMA_STABLE : dmp ? HDD_EMA_FREQ_DAMP : vec ? HDD_EMA_FREQ_VEC : HDD_EMA_FREQ;
    }
}

typedef struct cl {
    size_t a, b; /* range in the sorted candidate list */
    double fmed;
    size_t orders; /* distinct orders */
} cl;

static int cmp_d(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;
    return (a > b) - (a < b);
}

/* sorts idx[0..n) by frequency without a global: insertion sort keyed on a copy */
static void sort_by_freq(const hdd_ema_pole *poles, size_t *idx, size_t n)
{
    for (size_t i = 1; i < n; i++) {
        size_t v = idx[i], j = i;
        while (j > 0 && poles[idx[j - 1]].freq_hz > poles[v].freq_hz) {
            idx[j] = idx[j - 1];
            j--;
        }
        idx[j] = v;
    }
}

static size_t distinct_orders(const hdd_ema_pole *poles, const size_t *idx, size_t a, size_t b, size_t *maxdup)
{
    /* orders are small integers: count with a scan (cluster sizes are at most the number of orders times a few) */
    size_t n = 0, md = 1;
    for (size_t i = a; i < b; i++) {
        size_t dup = 0, seen = 0;
        for (size_t j = a; j < b; j++)
            if (poles[idx[j]].order == poles[idx[i]].order) {
                if (j < i) seen = 1;
                dup++;
            }
        if (!seen) n++;
        if (dup > md) md = dup;
    }
    if (maxdup) *maxdup = md;
    return n;
}

int hdd_ema_select(hdd_ema_result *r, const hdd_ema_options *o, double complex **lam_fit, double complex **part,
                   hdd_error *err)
{
    *lam_fit = NULL;
    *part = NULL;
    const size_t m = r->nref;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the temporaries and *lam_fit, *part */
    size_t *idx = hdd_mem_malloc(ta, (r->npoles + 1) * sizeof(size_t));
    cl *cls = hdd_mem_malloc(ta, (r->npoles + 1) * sizeof(cl));
    double *tmp = hdd_mem_malloc(ta, (r->npoles + 1) * sizeof(double));
    size_t nc = 0, n = 0;
    int rc = 0;
    if (!idx || !cls || !tmp) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (size_t p = 0; p < r->npoles; p++)
        if (r->poles[p].label == HDD_EMA_STABLE && r->poles[p].physical) idx[n++] = p;
    sort_by_freq(r->poles, idx, n);
    /* single linkage in frequency */
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n &&
               r->poles[idx[j]].freq_hz - r->poles[idx[j - 1]].freq_hz <= o->cluster_tol * r->poles[idx[j - 1]].freq_hz)
            j++;
        /* split a cluster holding k poles of one order at its k - 1 largest gaps */
        size_t maxdup;
        distinct_orders(r->poles, idx, i, j, &maxdup);
        size_t cuts[64], ncut = 0;
        while (ncut + 1 < maxdup && ncut < 63) {
            double bg = -1;
            size_t at = 0;
            for (size_t q = i + 1; q < j; q++) {
                int used = 0;
                for (size_t c = 0; c < ncut; c++)
                    used |= cuts[c] == q;
                double g = r->poles[idx[q]].freq_hz - r->poles[idx[q - 1]].freq_hz;
                if (!used && g > bg) {
                    bg = g;
                    at = q;
                }
            }
            if (bg < 0) break;
            cuts[ncut++] = at;
        }
        /* sort cuts */
        for (size_t a = 1; a < ncut; a++)
            for (size_t b = a; b > 0 && cuts[b - 1] > cuts[b]; b--) {
                size_t t = cuts[b];
                cuts[b] = cuts[b - 1];
                cuts[b - 1] = t;
            }
        size_t s0 = i;
        for (size_t c = 0; c <= ncut; c++) {
            size_t s1 = c < ncut ? cuts[c] : j;
            cls[nc].a = s0;
            cls[nc].b = s1;
            cls[nc].orders = distinct_orders(r->poles, idx, s0, s1, NULL);
            for (size_t q = s0; q < s1; q++)
                tmp[q - s0] = r->poles[idx[q]].freq_hz;
            qsort(tmp, s1 - s0, sizeof(double), cmp_d);
            cls[nc].fmed = tmp[(s1 - s0) / 2];
            nc++;
            s0 = s1;
        }
        i = j;
    }
    /* choose */
    size_t *chosen = hdd_mem_malloc(ta, (nc + o->nbands + o->npoles + 1) * sizeof(size_t));
    size_t nch = 0;
    if (!chosen) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    if (o->nbands || o->npoles) {
        for (size_t b = 0; b < o->nbands; b++) {
            double lo = o->bands_hz[2 * b], hi = o->bands_hz[2 * b + 1];
            size_t best = (size_t)-1;
            for (size_t c = 0; c < nc; c++)
                if (cls[c].fmed >= lo && cls[c].fmed <= hi && (best == (size_t)-1 || cls[c].orders > cls[best].orders))
                    best = c;
            if (best == (size_t)-1) {
                hdd_mem_free(ta, chosen);
                rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0, "no stable physical pole in the band %g-%g Hz", lo, hi);
                goto done;
            }
            chosen[nch++] = best;
        }
        for (size_t q = 0; q < o->npoles; q++) {
            double fq = o->poles_hz[q];
            size_t best = (size_t)-1;
            double bd = HUGE_VAL;
            for (size_t c = 0; c < nc; c++) {
                double d = fabs(cls[c].fmed - fq);
                if (d > 0.1 * fq) continue;
                /* nearest first, the larger cluster among those within the stabilisation tolerance */
                if (best == (size_t)-1 || d < bd - o->tol_freq * fq ||
                    (fabs(d - bd) <= o->tol_freq * fq && cls[c].orders > cls[best].orders)) {
                    best = c;
                    bd = d;
                }
            }
            if (best == (size_t)-1) {
                hdd_mem_free(ta, chosen);
                rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0, "no stable physical pole within 10%% of %g Hz", fq);
                goto done;
            }
            chosen[nch++] = best;
        }
    } else {
        double need = o->min_fraction * (double)r->norders;
        for (size_t c = 0; c < nc; c++)
            if ((double)cls[c].orders >= need && cls[c].orders >= 2) chosen[nch++] = c;
        if (!nch) {
            hdd_mem_free(ta, chosen);
            rc = hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                               "no physical pole is stable over %.0f%% of the %zu orders (raise identify.order_max, "
                               "or give poles.bands_hz)",
                               100 * o->min_fraction, r->norders);
            goto done;
        }
    }
    /* sort chosen by frequency, drop duplicates */
    for (size_t a = 1; a < nch; a++)
        for (size_t b = a; b > 0 && cls[chosen[b - 1]].fmed > cls[chosen[b]].fmed; b--) {
            size_t t = chosen[b];
            chosen[b] = chosen[b - 1];
            chosen[b - 1] = t;
        }
    size_t u = 0;
    for (size_t a = 0; a < nch; a++)
        if (!u || chosen[u - 1] != chosen[a]) chosen[u++] = chosen[a];
    nch = u;
    r->nmodes = nch;
    r->cluster_size = hdd_mem_calloc(&r->alloc, nch, sizeof(size_t));
    *lam_fit = hdd_mem_malloc(ta, nch * sizeof(double complex));
    *part = hdd_mem_malloc(ta, nch * m * sizeof(double complex));
    if (!r->cluster_size || !*lam_fit || !*part) {
        hdd_mem_free(ta, chosen);
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (size_t k = 0; k < nch; k++) {
        const cl *c = &cls[chosen[k]];
        size_t cnt = c->b - c->a;
        r->cluster_size[k] = cnt;
        /* medians of the fitted |lambda| and zeta (before the window correction) */
        for (size_t q = c->a; q < c->b; q++)
            tmp[q - c->a] = cabs(r->poles[idx[q]].lambda);
        qsort(tmp, cnt, sizeof(double), cmp_d);
        double w = tmp[cnt / 2];
        for (size_t q = c->a; q < c->b; q++) {
            double complex l = r->poles[idx[q]].lambda;
            tmp[q - c->a] = -creal(l) / cabs(l);
        }
        qsort(tmp, cnt, sizeof(double), cmp_d);
        double z = tmp[cnt / 2];
        (*lam_fit)[k] = -z * w + I * w * sqrt(1 - z * z);
        size_t near = idx[c->a];
        for (size_t q = c->a; q < c->b; q++) {
            r->poles[idx[q]].cluster = (long)k;
            if (fabs(cabs(r->poles[idx[q]].lambda) - w) < fabs(cabs(r->poles[near].lambda) - w)) near = idx[q];
        }
        memcpy(*part + m * k, r->participation + m * near, m * sizeof(double complex));
    }
    hdd_mem_free(ta, chosen);
done:
    hdd_mem_free(ta, idx);
    hdd_mem_free(ta, cls);
    hdd_mem_free(ta, tmp);
    if (rc) {
        hdd_mem_free(ta, *lam_fit);
        hdd_mem_free(ta, *part);
        *lam_fit = *part = NULL;
    }
    return rc;
}
