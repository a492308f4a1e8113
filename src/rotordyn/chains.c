/* chains.c: the torsional and axial vibration of the finite-element rotor's shaft
 * (rotordyn.h; Friswell et al. 2010, ch. 7): two-node elements with linear interpolation of
 * the twist phi (or the axial displacement w) along each element,
 *     K_e = (G J / L) [1 -1; -1 1],  M_e = (rho J L / 6) [2 1; 1 2]   (torsion),
 *     K_e = (E A / L) [1 -1; -1 1],  M_e = (rho A L / 6) [2 1; 1 2]   (axial),
 * J = pi (do^4 - di^4) / 32, A = pi (do^2 - di^2) / 4; a rigid disk adds its polar moment Ip
 * (torsion) or its mass (axial) at its node; a support that clamps a node (fixed = all, the
 * model's clamp flags) removes that node's DOF; bearings act laterally only. The lowest
 * modes come from the dense symmetric solver (hdd_eig_dense, which allows the singular mass
 * of a massless shaft) at a shift below zero, so that an unsupported shaft's rigid rotation
 * (or translation) is found as a zero frequency and then left out. Linear elements with a
 * consistent mass converge at order h^2 from above. */
#include <math.h>
#include <string.h>

#include "hddyn/eig.h"
#include "hddyn/rotordyn.h"

int hdd_rotordyn_chain_modes(const hdd_rotordyn_model *m, hdd_rd_chain kind, size_t nmodes, double *freq_hz,
                             size_t *nfound, hdd_error *err)
{
    *nfound = 0;
    if (kind != HDD_RD_TORSION && kind != HDD_RD_AXIAL)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "unknown chain %d", (int)kind);
    int rc = hdd_rotordyn_model_validate(m, err);
    if (rc) return rc;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    size_t nn = m->nnodes, n = 0;
    long *red = hdd_mem_malloc(ta, nn * sizeof(long));
    if (!red) return hdd_error_nomem(err);
    for (size_t i = 0; i < nn; i++)
        red[i] = m->clamp_ta[i] ? -1 : (long)n++;
    double *K = n ? hdd_mem_calloc(ta, n * n, sizeof(double)) : NULL;
    double *M = n ? hdd_mem_calloc(ta, n * n, sizeof(double)) : NULL;
    double *lam = n ? hdd_mem_malloc(ta, n * sizeof(double)) : NULL;
    double *X = n ? hdd_mem_malloc(ta, n * n * sizeof(double)) : NULL;
    if (n == 0) goto done; /* everything clamped: no modes */
    if (!K || !M || !lam || !X) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    double scale = 0;
    for (size_t e = 0; e + 1 < nn; e++) {
        double L = m->z[e + 1] - m->z[e], ro = m->od[e] / 2, ri = m->id[e] / 2;
        double prop = kind == HDD_RD_TORSION ? M_PI * (pow(ro, 4) - pow(ri, 4)) / 2 : M_PI * (ro * ro - ri * ri);
        double k = (kind == HDD_RD_TORSION ? m->G : m->E) * prop / L, mm = m->rho * prop * L / 6;
        long d[2] = {red[e], red[e + 1]};
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) {
                if (d[a] < 0 || d[b] < 0) continue;
                size_t ix = (size_t)d[a] + n * (size_t)d[b];
                K[ix] += a == b ? k : -k;
                M[ix] += a == b ? 2 * mm : mm;
            }
        scale = fmax(scale, k);
    }
    for (size_t q = 0; q < m->ndisks; q++) {
        long r = red[m->disks[q].node];
        if (r >= 0) M[(size_t)r * (n + 1)] += kind == HDD_RD_TORSION ? m->disks[q].Ip : m->disks[q].m;
    }
    /* the DOFs that carry inertia bound the number of finite frequencies */
    size_t rank = 0;
    double mmax = 0;
    for (size_t i = 0; i < n; i++)
        mmax = fmax(mmax, M[i * (n + 1)]);
    for (size_t i = 0; i < n; i++)
        rank += M[i * (n + 1)] > 1e-14 * mmax;
    if (rank == 0) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "the %s chain has no inertia (rho = 0 and no disks)",
                           kind == HDD_RD_TORSION ? "torsional" : "axial");
        goto done;
    }
    /* shift below 0 by a small fraction of the stiffest element over the heaviest DOF */
    size_t nev = nmodes + 1 < rank ? nmodes + 1 : rank;
    double sigma = -1e-6 * scale / mmax;
    if ((rc = hdd_eig_dense(n, K, M, n, sigma, nev, lam, X, n, err))) goto done;
    double lmax = fabs(lam[nev - 1]);
    for (size_t j = 0; j < nev && *nfound < nmodes; j++) {
        if (!(lam[j] > 1e-10 * lmax)) continue; /* rigid rotation or translation */
        freq_hz[(*nfound)++] = sqrt(lam[j]) / (2 * M_PI);
    }
done:
    HDD_MEM_FREE_ALL(ta, red, K, M, lam, X);
    return rc;
}
