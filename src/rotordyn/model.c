/* model.c: the finite-element rotor model: allocation, validation, bearing tables
 * (linear interpolation over speed) and the total mass (rotordyn.h). */
#include <math.h>
#include <string.h>

#include "hddyn/rotordyn.h"

/* frees bearing br's tables (through the model's allocator a) and marks it without any */
static void bearing_tables_free(const hdd_allocator *a, hdd_rd_bearing *br)
{
    hdd_mem_free(a, br->speeds);
    br->speeds = NULL;
    for (int j = 0; j < 4; j++) {
        hdd_mem_free(a, br->k[j]);
        hdd_mem_free(a, br->c[j]);
        br->k[j] = br->c[j] = NULL;
    }
    br->nspeeds = 0;
}

void hdd_rotordyn_model_free(hdd_rotordyn_model *m)
{
    if (!m) return;
    const hdd_allocator a = m->alloc; /* m itself is freed through it last */
    HDD_MEM_FREE_ALL(&a, m->z, m->od, m->id, m->disks);
    if (m->bearings)
        for (size_t b = 0; b < m->nbearings; b++)
            bearing_tables_free(&a, &m->bearings[b]);
    HDD_MEM_FREE_ALL(&a, m->bearings, m->fixed, m->clamp_ta, m);
}

int hdd_rotordyn_model_create(size_t nnodes, size_t ndisks, size_t nbearings, hdd_rotordyn_model **out, hdd_error *err)
{
    *out = NULL;
    if (nnodes < 2 || nnodes > HDD_RD_MAX_NODES)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "a rotor needs 2 to %d nodes, not %zu", HDD_RD_MAX_NODES,
                             nnodes);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rotordyn_model *m = hdd_mem_calloc(a, 1, sizeof *m);
    if (!m) return hdd_error_nomem(err);
    m->alloc = *a;
    a = &m->alloc;
    m->nnodes = nnodes;
    m->ndisks = ndisks;
    m->nbearings = nbearings;
    m->shear = m->rotary_inertia = m->gyroscopic = 1;
    m->z = hdd_mem_calloc(a, nnodes, sizeof(double));
    m->od = hdd_mem_calloc(a, nnodes - 1, sizeof(double));
    m->id = hdd_mem_calloc(a, nnodes - 1, sizeof(double));
    m->fixed = hdd_mem_calloc(a, HDD_RD_NDOF_NODE * nnodes, 1);
    m->clamp_ta = hdd_mem_calloc(a, nnodes, 1);
    m->disks = hdd_mem_calloc(a, ndisks ? ndisks : 1, sizeof(hdd_rd_disk));
    m->bearings = hdd_mem_calloc(a, nbearings ? nbearings : 1, sizeof(hdd_rd_bearing));
    if (!m->z || !m->od || !m->id || !m->fixed || !m->clamp_ta || !m->disks || !m->bearings) {
        hdd_rotordyn_model_free(m);
        return hdd_error_nomem(err);
    }
    *out = m;
    return HDD_OK;
}

int hdd_rotordyn_bearing_alloc(hdd_rotordyn_model *m, size_t b, size_t nspeeds, hdd_error *err)
{
    if (b >= m->nbearings)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu of a model with %zu bearings", b, m->nbearings);
    hdd_rd_bearing *br = &m->bearings[b];
    if (nspeeds < 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "a bearing table needs at least one speed");
    const hdd_allocator *a = &m->alloc;
    bearing_tables_free(a, br); /* tables given before are replaced */
    br->nspeeds = nspeeds;
    br->speeds = hdd_mem_calloc(a, nspeeds, sizeof(double));
    int ok = br->speeds != NULL;
    for (int j = 0; j < 4; j++) {
        br->k[j] = hdd_mem_calloc(a, nspeeds, sizeof(double));
        br->c[j] = hdd_mem_calloc(a, nspeeds, sizeof(double));
        ok = ok && br->k[j] && br->c[j];
    }
    if (ok) return HDD_OK;
    bearing_tables_free(a, br);
    return hdd_error_nomem(err);
}

static int finite_all(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

int hdd_rotordyn_model_validate(const hdd_rotordyn_model *m, hdd_error *err)
{
    size_t n = m->nnodes;
    if (!finite_all(m->z, n)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "node positions must be finite");
    for (size_t i = 1; i < n; i++)
        if (!(m->z[i] > m->z[i - 1]))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                 "node positions must increase: node %zu at %g m follows node %zu at %g m", i, m->z[i],
                                 i - 1, m->z[i - 1]);
    for (size_t e = 0; e + 1 < n; e++) {
        if (!(m->od[e] > 0) || !isfinite(m->od[e]))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "element %zu: outer diameter %g m must be > 0", e, m->od[e]);
        if (!(m->id[e] >= 0) || !(m->id[e] < m->od[e]))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                 "element %zu: inner diameter %g m must be >= 0 and below the outer %g m", e, m->id[e],
                                 m->od[e]);
    }
    if (!(m->E > 0) || !isfinite(m->E)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "E must be > 0");
    if (m->shear && (!(m->G > 0) || !isfinite(m->G)))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "G must be > 0 for a shear-deformable shaft");
    if (m->shear && !(m->E / (2 * m->G) - 1 > -1 && m->E / (2 * m->G) - 1 < 0.5))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "E = %g and G = %g give Poisson's ratio %g, outside (-1, 0.5)",
                             m->E, m->G, m->E / (2 * m->G) - 1);
    if (!(m->rho >= 0) || !isfinite(m->rho)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "rho must be >= 0");
    for (size_t d = 0; d < m->ndisks; d++) {
        const hdd_rd_disk *k = &m->disks[d];
        if (k->node >= n)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "disk %zu is on node %zu; the rotor has nodes 0..%zu", d,
                                 k->node, n - 1);
        if (!(k->m >= 0) || !(k->Ip >= 0) || !(k->Id >= 0) || !isfinite(k->m + k->Ip + k->Id))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "disk %zu: mass, Ip and Id must be finite and >= 0", d);
    }
    for (size_t b = 0; b < m->nbearings; b++) {
        const hdd_rd_bearing *br = &m->bearings[b];
        if (br->node >= n)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu is on node %zu; the rotor has nodes 0..%zu", b,
                                 br->node, n - 1);
        if (br->nspeeds < 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu has no coefficients", b);
        if (!finite_all(br->speeds, br->nspeeds))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu: speeds must be finite", b);
        for (size_t p = 1; p < br->nspeeds; p++)
            if (!(br->speeds[p] > br->speeds[p - 1]))
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu: table speeds must increase", b);
        for (int j = 0; j < 4; j++)
            if (!finite_all(br->k[j], br->nspeeds) || !finite_all(br->c[j], br->nspeeds))
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu: coefficients must be finite", b);
        if (br->kind == HDD_RD_BEARING_SHORT) {
            const hdd_rd_short_bearing *j = &br->journal;
            double v[5] = {j->viscosity, j->length, j->diameter, j->clearance, j->load};
            for (int q = 0; q < 5; q++)
                if (!(v[q] > 0) || !isfinite(v[q]))
                    return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                         "bearing %zu: the journal's viscosity, length, diameter, clearance and "
                                         "load must be finite and > 0",
                                         b);
        } else if (br->kind != HDD_RD_BEARING_TABLE) {
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu: unknown kind %d", b, br->kind);
        }
    }
    return HDD_OK;
}

double hdd_rotordyn_model_mass(const hdd_rotordyn_model *m)
{
    double s = 0;
    for (size_t e = 0; e + 1 < m->nnodes; e++) {
        double Ro = m->od[e] / 2, Ri = m->id[e] / 2;
        s += m->rho * M_PI * (Ro * Ro - Ri * Ri) * (m->z[e + 1] - m->z[e]);
    }
    for (size_t d = 0; d < m->ndisks; d++)
        s += m->disks[d].m;
    return s;
}

int hdd_rotordyn_bearing_at(const hdd_rd_bearing *b, double omega, double k[4], double c[4])
{
    if (b->kind == HDD_RD_BEARING_SHORT) return hdd_rotordyn_short_bearing(&b->journal, omega, k, c, NULL);
    size_t n = b->nspeeds;
    if (n == 1) {
        for (int j = 0; j < 4; j++) {
            k[j] = b->k[j][0];
            c[j] = b->c[j][0];
        }
        return HDD_OK;
    }
    /* a relative slack of 1e-12 so that table ends given in rpm match speeds given in rpm */
    double lo = b->speeds[0], hi = b->speeds[n - 1], slack = 1e-12 * fmax(fabs(lo), fabs(hi));
    if (!(omega >= lo - slack && omega <= hi + slack)) return HDD_EINVAL;
    size_t p = 0;
    while (p + 2 < n && omega > b->speeds[p + 1])
        p++;
    double t = (omega - b->speeds[p]) / (b->speeds[p + 1] - b->speeds[p]);
    t = fmin(1, fmax(0, t));
    for (int j = 0; j < 4; j++) {
        k[j] = b->k[j][p] + t * (b->k[j][p + 1] - b->k[j][p]);
        c[j] = b->c[j][p] + t * (b->c[j][p + 1] - b->c[j][p]);
    }
    return HDD_OK;
}
