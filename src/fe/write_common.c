/* write_common.c: node id map and result checks shared by the modal output writers. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "fe/write_internal.h"

const char *const hdd_fe_dir_names[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};

static const hdd_fe_unit_labels unit_tab[] = {
    {"consistent", "", "", "", "", ""},
    {"SI", "m", "kg", "kg m^2", "kg/m^3", "Pa"},
    {"mm-t-s", "mm", "t", "t mm^2", "t/mm^3", "MPa"},
    {"in-lbf-s", "in", "lbf s^2/in", "lbf s^2 in", "lbf s^2/in^4", "psi"},
};

const hdd_fe_unit_labels *hdd_fe_units_labels(hdd_fe_units u)
{
    if ((int)u < 0 || (size_t)u >= sizeof unit_tab / sizeof unit_tab[0]) u = HDD_FE_UNITS_CONSISTENT;
    return &unit_tab[u];
}

int hdd_fe_units_parse(const char *name, hdd_fe_units *u, hdd_error *err)
{
    for (size_t i = 0; i < sizeof unit_tab / sizeof unit_tab[0]; i++)
        if (name && strcasecmp(name, unit_tab[i].name) == 0) {
            *u = (hdd_fe_units)i;
            return HDD_OK;
        }
    return hdd_error_set(err, HDD_EINVAL, NULL, 0, "unknown unit system '%s' (known: SI, mm-t-s, in-lbf-s, consistent)",
                         name ? name : "");
}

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
    map->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &map->alloc;
    size_t n = m->nnodes;
    pair *p = hdd_mem_malloc(a, (n ? n : 1) * sizeof *p);
    map->id = hdd_mem_malloc(a, (n ? n : 1) * sizeof *map->id);
    map->index = hdd_mem_malloc(a, (n ? n : 1) * sizeof *map->index);
    if (!p || !map->id || !map->index) {
        hdd_mem_free(a, p);
        hdd_fe_idmap_free(map);
        return hdd_error_nomem(err);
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
    hdd_mem_free(a, p);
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
    hdd_allocator a = map->alloc;
    hdd_mem_free(&a, map->id);
    hdd_mem_free(&a, map->index);
    memset(map, 0, sizeof *map);
    map->alloc = a;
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

