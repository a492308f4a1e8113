/* write_common.c: node id map and result checks shared by the modal output writers. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/write_internal.h"

const char *const hdd_fe_dir_names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

void hdd_fe_write_opts_default(hdd_fe_write_opts *o)
{
    memset(o, 0, sizeof *o);
    o->nplots = 6;
    o->plot_scale = 0.1;
    o->plot_width = 1200;
    o->plot_height = 600;
}

typedef struct pair {
    long id;
    size_t index;
} pair;

static int cmp_pair(const void *a, const void *b)
{
    long x = ((const pair *)a)->id, y = ((const pair *)b)->id;
    return (x > y) - (x < y);
}

int hdd_fe_idmap_build(const hdd_fe_model *m, hdd_fe_idmap *map, hdd_error *err)
{
    memset(map, 0, sizeof *map);
    size_t n = m->nnodes;
    pair *p = hdd_malloc((n ? n : 1) * sizeof *p);
    map->id = hdd_malloc((n ? n : 1) * sizeof *map->id);
    map->index = hdd_malloc((n ? n : 1) * sizeof *map->index);
    if (!p || !map->id || !map->index) {
        hdd_free(p);
        hdd_fe_idmap_free(map);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        p[i].id = m->nodes[i].id;
        p[i].index = i;
    }
    qsort(p, n, sizeof *p, cmp_pair);
    for (size_t i = 0; i < n; i++) {
        map->id[i] = p[i].id;
        map->index[i] = p[i].index;
    }
    map->n = n;
    hdd_free(p);
    return 0;
}

long hdd_fe_idmap_find(const hdd_fe_idmap *map, long id)
{
    size_t lo = 0, hi = map->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (map->id[mid] < id) lo = mid + 1;
        else hi = mid;
    }
    return lo < map->n && map->id[lo] == id ? (long)map->index[lo] : -1;
}

void hdd_fe_idmap_free(hdd_fe_idmap *map)
{
    hdd_free(map->id);
    hdd_free(map->index);
    memset(map, 0, sizeof *map);
}

int hdd_fe_modes_check_finite(const hdd_fe_modes *r, hdd_error *err)
{
    size_t k = r->nmodes;
    int ok = hdd_all_finite(r->freq_hz, k) && hdd_all_finite(r->omega2, k) && hdd_all_finite(r->gen_mass, k) &&
             hdd_all_finite(r->partic, 6 * k) && hdd_all_finite(r->eff_mass, 6 * k) &&
             hdd_all_finite(r->shape, 6 * r->nnodes * k) && hdd_all_finite(r->eff_total, 6) &&
             hdd_all_finite(&r->total_mass, 1) && hdd_all_finite(r->com, 3) && hdd_all_finite(r->inertia, 9) &&
             (!r->residual || hdd_all_finite(r->residual, k));
    if (!ok) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "modal results hold NaN or Inf; nothing written");
    return 0;
}

static const double pow10_tab[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                     1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* a * 10^k for |k| <= 308, with exact powers up to 22 and at most three roundings */
static double scale10(double a, int k)
{
    while (k > 22) {
        a *= 1e22;
        k -= 22;
    }
    while (k < -22) {
        a /= 1e22;
        k += 22;
    }
    return k >= 0 ? a * pow10_tab[k] : a / pow10_tab[-k];
}

int hdd_fe_fmt12(char *buf, double v)
{
    if (v == 0) {
        buf[0] = '0';
        buf[1] = '\0';
        return 1;
    }
    double a = fabs(v);
    if (!isfinite(v) || a < 1e-280 || a > 1e280) return snprintf(buf, 32, "%.12g", v);
    int e = (int)floor(log10(a));
    uint64_t q = (uint64_t)llround(scale10(a, 11 - e));
    if (q >= 1000000000000ULL) { /* log10 rounded down to the wrong decade, or 9.99..95 rounded up */
        e++;
        q = (uint64_t)llround(scale10(a, 11 - e));
    } else if (q < 100000000000ULL) {
        e--;
        q = (uint64_t)llround(scale10(a, 11 - e));
    }
    char dig[12];
    for (int i = 11; i >= 0; i--) {
        dig[i] = (char)('0' + q % 10);
        q /= 10;
    }
    int nd = 12;
    while (nd > 1 && dig[nd - 1] == '0') nd--;
    char *p = buf;
    if (v < 0) *p++ = '-';
    if (e >= -4 && e < 12) { /* fixed notation, as %g */
        if (e < 0) {
            *p++ = '0';
            *p++ = '.';
            for (int i = 0; i < -e - 1; i++) *p++ = '0';
            for (int i = 0; i < nd; i++) *p++ = dig[i];
        } else {
            for (int i = 0; i <= e; i++) *p++ = dig[i];
            if (nd > e + 1) {
                *p++ = '.';
                for (int i = e + 1; i < nd; i++) *p++ = dig[i];
            }
        }
    } else {
        *p++ = dig[0];
        if (nd > 1) {
            *p++ = '.';
            for (int i = 1; i < nd; i++) *p++ = dig[i];
        }
        *p++ = 'e';
        int x = e;
        if (x < 0) {
            *p++ = '-';
            x = -x;
        } else {
            *p++ = '+';
        }
        if (x >= 100) *p++ = (char)('0' + x / 100);
        *p++ = (char)('0' + x / 10 % 10);
        *p++ = (char)('0' + x % 10);
    }
    *p = '\0';
    return (int)(p - buf);
}
