/* model.c: the lumped spindle model of thesis Chapter 4 (eqs. 4.1-4.24) and its matrices.
 * Geometry rules (docs/theory.md section 0.3; they reproduce Table 4.2 to 0.05%): disk mass
 * m = rho pi R^2 t, polar inertia I = m R^2 / 2 (shaft mass neglected); torsion segment
 * stiffness G (pi D^4 / 32) / L_i; whirl segment stiffness 12 E (pi D^4 / 64) / L_i^3
 * (a segment clamped against rotation at both ends, guided); L_1 for segment 1, L_2 for
 * the others. */
#include <math.h>
#include <string.h>

#include "hddyn/rotor.h"

void hdd_rotor_model_free(hdd_rotor_model *m)
{
    if (!m) return;
    const hdd_allocator a = m->alloc;
    HDD_MEM_FREE_ALL(&a, m->mass, m->inertia, m->k_whirl, m->k_torsion, m->z, m);
}

int hdd_rotor_model_create(size_t n, hdd_rotor_model **out, hdd_error *err)
{
    *out = NULL;
    if (n < 1 || n > HDD_ROTOR_MAX_STATIONS)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "number of stations %zu is outside 1..%d", n,
                             HDD_ROTOR_MAX_STATIONS);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rotor_model *m = hdd_mem_calloc(a, 1, sizeof *m);
    if (!m) return hdd_error_nomem(err);
    m->alloc = *a;
    a = &m->alloc;
    m->n = n;
    if (HDD_MEM_CALLOC_DOUBLES(a, n, &m->mass, &m->inertia, &m->k_whirl, &m->k_torsion, &m->z)) {
        hdd_rotor_model_free(m);
        return hdd_error_nomem(err);
    }
    *out = m;
    return HDD_OK;
}

int hdd_rotor_model_from_geometry(const hdd_rotor_geometry *g, hdd_rotor_model **out, hdd_error *err)
{
    *out = NULL;
    const double v[] = {g->D, g->E, g->G, g->L1, g->L2, g->R, g->t, g->rho};
    const char *names[] = {"D", "E", "G", "L1", "L2", "R", "thickness", "rho"};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!(isfinite(v[i]) && v[i] > 0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "geometry %s must be positive and finite", names[i]);
    hdd_rotor_model *m;
    int rc = hdd_rotor_model_create(g->n, &m, err);
    if (rc) return rc;
    const double pi = acos(-1.0);
    double mass = g->rho * pi * g->R * g->R * g->t;
    double ip = 0.5 * mass * g->R * g->R;
    double Jp = pi * pow(g->D, 4) / 32.0, Ib = pi * pow(g->D, 4) / 64.0;
    double z = 0;
    for (size_t i = 0; i < g->n; i++) {
        double L = i == 0 ? g->L1 : g->L2;
        z += L;
        m->mass[i] = mass;
        m->inertia[i] = ip;
        m->k_torsion[i] = g->G * Jp / L;
        m->k_whirl[i] = 12.0 * g->E * Ib / (L * L * L);
        m->z[i] = z;
    }
    *out = m;
    return HDD_OK;
}

int hdd_rotor_model_validate(const hdd_rotor_model *m, hdd_error *err)
{
    const struct {
        const double *a;
        const char *name;
    } arrays[] = {{m->mass, "mass"}, {m->inertia, "inertia"}, {m->k_whirl, "k_whirl"}, {m->k_torsion, "k_torsion"}};
    for (size_t k = 0; k < 4; k++)
        for (size_t i = 0; i < m->n; i++)
            if (!(isfinite(arrays[k].a[i]) && arrays[k].a[i] > 0))
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "station %zu: %s = %g must be positive and finite",
                                     i + 1, arrays[k].name, arrays[k].a[i]);
    if (!(isfinite(m->k9_whirl) && m->k9_whirl >= 0) || !(isfinite(m->k9_torsion) && m->k9_torsion >= 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "end stiffness K9 must be >= 0 and finite");
    return HDD_OK;
}

void hdd_rotor_assemble(const hdd_rotor_model *m, hdd_rotor_chain chain, double *M, double *K)
{
    size_t n = m->n;
    const double *mass = chain == HDD_ROTOR_WHIRL ? m->mass : m->inertia;
    const double *k = chain == HDD_ROTOR_WHIRL ? m->k_whirl : m->k_torsion;
    double k9 = chain == HDD_ROTOR_WHIRL ? m->k9_whirl : m->k9_torsion;
    memset(M, 0, n * n * sizeof(double));
    memset(K, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++) {
        M[i + n * i] = mass[i];
        K[i + n * i] += k[i];               /* segment i (ground side for i = 0) */
        if (i + 1 < n) {
            K[i + n * i] += k[i + 1];       /* segment i+1 to the next station */
            K[i + n * (i + 1)] -= k[i + 1];
            K[(i + 1) + n * i] -= k[i + 1];
        }
    }
    K[(n - 1) + n * (n - 1)] += k9;
}

void hdd_rotor_margin_compute(double freq_hz, double operating_rpm, hdd_rotor_margin *out)
{
    double fop = operating_rpm / 60.0;
    out->freq_hz = freq_hz;
    out->ratio = freq_hz / fop;
    out->margin_pct = 100.0 * (freq_hz - fop) / fop;
}
