/* assemble.c: global matrices of the finite-element rotor (rotordyn.h): shaft elements
 * (element.c), rigid disks (Friswell et al. 2010, sec. 5.3: diag(m, m, Id, Id) and the
 * gyroscopic couple Ip Omega between theta and psi) and bearings (translational 2x2 K, C). */
#include <math.h>
#include <string.h>

#include "hddyn/rotordyn.h"
#include "internal.h"

void hdd_rotordyn_assemble(const hdd_rotordyn_model *m, double *M, double *G, double *K)
{
    size_t n = HDD_RD_NDOF_NODE * m->nnodes;
    if (M) memset(M, 0, n * n * sizeof(double));
    if (G) memset(G, 0, n * n * sizeof(double));
    if (K) memset(K, 0, n * n * sizeof(double));
    double Me[64], Ge[64], Ke[64];
    for (size_t e = 0; e + 1 < m->nnodes; e++) {
        hdd_rotordyn_shaft_element(m->z[e + 1] - m->z[e], m->od[e], m->id[e], m->E, m->G, m->rho, m->shear,
                                   m->rotary_inertia, Me, Ge, Ke);
        size_t o = HDD_RD_NDOF_NODE * e; /* the element's 8 DOFs are contiguous */
        for (size_t j = 0; j < 8; j++)
            for (size_t i = 0; i < 8; i++) {
                size_t gi = (o + i) + n * (o + j);
                if (M) M[gi] += Me[i + 8 * j];
                if (G && m->gyroscopic) G[gi] += Ge[i + 8 * j];
                if (K) K[gi] += Ke[i + 8 * j];
            }
    }
    for (size_t d = 0; d < m->ndisks; d++) {
        const hdd_rd_disk *k = &m->disks[d];
        size_t o = HDD_RD_NDOF_NODE * k->node;
        if (M) {
            M[(o + 0) * (n + 1)] += k->m;
            M[(o + 1) * (n + 1)] += k->m;
            M[(o + 2) * (n + 1)] += k->Id;
            M[(o + 3) * (n + 1)] += k->Id;
        }
        if (G && m->gyroscopic) {
            G[(o + 2) + n * (o + 3)] += k->Ip;
            G[(o + 3) + n * (o + 2)] -= k->Ip;
        }
    }
}

/* a speed w [rad/s] in the unit of a message: rpm or rad/s */
static double speed_in(double w, int rpm) { return rpm ? w * 30 / M_PI : w; }

int rd_bearing_coeffs(const hdd_rotordyn_model *m, size_t b, double omega, int rpm, double k[4], double c[4],
                      hdd_error *err)
{
    const hdd_rd_bearing *br = &m->bearings[b];
    if (!hdd_rotordyn_bearing_at(br, omega, k, c)) return HDD_OK;
    const char *un = rpm ? "rpm" : "rad/s";
    if (br->kind == HDD_RD_BEARING_SHORT)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu is a fluid-film bearing: it has no film at %g %s", b,
                             speed_in(omega, rpm), un);
    return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bearing %zu: its table covers %g to %g %s, not the speed %g %s", b,
                         speed_in(br->speeds[0], rpm), speed_in(br->speeds[br->nspeeds - 1], rpm), un,
                         speed_in(omega, rpm), un);
}

int hdd_rotordyn_assemble_bearings(const hdd_rotordyn_model *m, double omega, double *Kf, double *Cf, hdd_error *err)
{
    size_t n = HDD_RD_NDOF_NODE * m->nnodes;
    for (size_t b = 0; b < m->nbearings; b++) {
        const hdd_rd_bearing *br = &m->bearings[b];
        double k[4], c[4];
        int rc = rd_bearing_coeffs(m, b, omega, 0, k, c, err);
        if (rc) return rc;
        size_t o = HDD_RD_NDOF_NODE * br->node;
        /* rows (u, v) = (o, o+1); k order xx xy yx yy */
        size_t ix[4] = {o + n * o, o + n * (o + 1), (o + 1) + n * o, (o + 1) + n * (o + 1)};
        for (int j = 0; j < 4; j++) {
            if (Kf) Kf[ix[j]] += k[j];
            if (Cf) Cf[ix[j]] += c[j];
        }
    }
    return HDD_OK;
}

int rd_speed_fill(const hdd_rotordyn_plan *p, double omega, const double *K0, const double *G, size_t len, size_t off,
                  size_t stride, double *K, double *D, hdd_error *err)
{
    memcpy(K, K0, len * sizeof(double));
    for (size_t i = 0; i < len; i++)
        D[i] = omega * G[i];
    const hdd_rotordyn_model *m = p->m;
    for (size_t b = 0; b < m->nbearings; b++) {
        double k[4], c[4];
        int rc = rd_bearing_coeffs(m, b, omega, 1, k, c, err);
        if (rc) return rc;
        const long *r = &p->red[HDD_RD_NDOF_NODE * m->bearings[b].node]; /* reduced indices of u, v or -1 */
        for (int a = 0; a < 2; a++)
            for (int q = 0; q < 2; q++) {
                if (r[a] < 0 || r[q] < 0) continue;
                size_t ix = (size_t)r[a] + off + stride * (size_t)r[q];
                K[ix] += k[2 * a + q];
                D[ix] += c[2 * a + q];
            }
    }
    return HDD_OK;
}
