/* critical.c: critical speeds (a tracked branch crossing the excitation line wd = h Omega)
 * and the onset of instability (a branch's damping ratio crossing zero), both by linear
 * interpolation between neighbouring speeds of the Campbell diagram (rotordyn.h). */
#include <math.h>
#include <stdlib.h>

#include "hddyn/rotordyn.h"

/* Column of branch b at speed k, or -1. */
static long col_of(const hdd_rd_campbell *c, size_t k, size_t b)
{
    const size_t *row = c->branch + k * c->nmodes;
    for (size_t j = 0; j < c->at[k].nmodes; j++)
        if (row[j] == b) return (long)j;
    return -1;
}

static int crit_cmp(const void *a, const void *b)
{
    double x = ((const hdd_rd_critical *)a)->omega, y = ((const hdd_rd_critical *)b)->omega;
    return (x > y) - (x < y);
}

int hdd_rotordyn_criticals(const hdd_rd_campbell *c, const double *h, size_t nh, hdd_rd_critical **out, size_t *ncrit,
                           hdd_error *err)
{
    *out = NULL;
    *ncrit = 0;
    const hdd_allocator *a = hdd_error_allocator(err); /* the caller frees *out through it */
    size_t cap = 16, n = 0;
    hdd_rd_critical *v = hdd_mem_malloc(a, cap * sizeof *v);
    if (!v) return hdd_error_nomem(err);
    for (size_t q = 0; q < nh; q++)
        for (size_t b = 0; b < c->nbranches; b++)
            for (size_t k = 1; k < c->nspeeds; k++) {
                long j0 = col_of(c, k - 1, b), j1 = col_of(c, k, b);
                if (j0 < 0 || j1 < 0) continue;
                const hdd_rd_modes *m0 = &c->at[k - 1], *m1 = &c->at[k];
                double g0 = m0->wd[j0] - h[q] * m0->omega, g1 = m1->wd[j1] - h[q] * m1->omega;
                if (!((g0 > 0 && g1 <= 0) || (g0 < 0 && g1 >= 0))) continue;
                if (g1 == 0 && k + 1 < c->nspeeds) continue; /* counted at the next interval */
                double t = g0 / (g0 - g1);
                if (n == cap) {
                    hdd_rd_critical *nv = hdd_mem_realloc(a, v, 2 * cap * sizeof *v);
                    if (!nv) {
                        hdd_mem_free(a, v);
                        return hdd_error_nomem(err);
                    }
                    v = nv;
                    cap *= 2;
                }
                v[n].branch = b;
                v[n].harmonic = h[q];
                v[n].omega = m0->omega + t * (m1->omega - m0->omega);
                v[n].whirl = t < 0.5 ? m0->whirl[j0] : m1->whirl[j1];
                n++;
            }
    qsort(v, n, sizeof *v, crit_cmp);
    *out = v;
    *ncrit = n;
    return HDD_OK;
}

int hdd_rotordyn_onset(const hdd_rd_campbell *c, double zeta_tol, double *omega, size_t *branch)
{
    int found = 0;
    for (size_t b = 0; b < c->nbranches; b++) {
        for (size_t k = 0; k < c->nspeeds; k++) {
            long j1 = col_of(c, k, b);
            if (j1 < 0) continue;
            double z1 = c->at[k].zeta[j1];
            if (!(z1 < -zeta_tol)) continue;
            double w = c->at[k].omega;
            long j0 = k > 0 ? col_of(c, k - 1, b) : -1;
            if (j0 >= 0) {
                double z0 = c->at[k - 1].zeta[j0];
                if (z0 >= 0)
                    w = c->at[k - 1].omega + z0 / (z0 - z1) * (c->at[k].omega - c->at[k - 1].omega);
                else
                    w = c->at[k - 1].omega;
            }
            if (!found || w < *omega) {
                *omega = w;
                *branch = b;
            }
            found = 1;
            break;
        }
    }
    return found;
}
