/* feedback.c: a loop closed around a plant with exogenous inputs and extra outputs (the
 * standard interconnection of Franklin, Powell and Workman, Digital Control of Dynamic
 * Systems, 3rd ed., section 8.1, with direct feedthrough on both sides).
 *
 * Plant g: inputs [u; w], outputs [y; z]; controller k: y -> v; u = r - v. With
 * M = (I + Dyu Dk)^-1 the loop's algebraic part solves to
 *     y = M [Cy, -Dyu Ck] x + M [Dyu, Dyw] [r; w],
 *     u = [0, -Ck] x + [I, 0] [r; w] - Dk y,
 * and the states x = [xg; xk] follow xg+ = Ag xg + Bu u + Bw w, xk+ = Ak xk + Bk y. */
#include "hddyn/dlti.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "internal.h"

int hdd_dlti_feedback(const hdd_dlti *g, const hdd_dlti *k, hdd_dlti **out, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    *out = NULL;
    size_t nu = k->p, ny = k->m;
    if (nu > g->m || ny > g->p)
        return hdd_error_set(
            err, HDD_EINVAL, NULL, 0,
            "dlti: feedback of a %zu-input, %zu-output controller around a %zu-input, %zu-output plant", ny, nu, g->m,
            g->p);
    if (fabs(g->ts - k->ts) > 1e-12 * fmax(g->ts, k->ts))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "dlti: feedback of systems of different sample times");
    size_t ng = g->n, nk = k->n, N = ng + nk, m = g->m, p = g->p, nw = m - nu, nz = p - ny;
    size_t gp = g->p, kp = k->p;
    /* work: M (ny x ny), Cyc (ny x N), Dyc (ny x m), Cu (nu x N), Du (nu x m) */
    double *Mw = hdd_mem_calloc(al, ny * ny + 1, sizeof(double));
    double *Cyc = hdd_mem_calloc(al, ny * N + 1, sizeof(double)), *Dyc = hdd_mem_calloc(al, ny * m + 1, sizeof(double));
    double *Cu = hdd_mem_calloc(al, nu * N + 1, sizeof(double)), *Du = hdd_mem_calloc(al, nu * m + 1, sizeof(double));
    lapack_int *ipiv = hdd_mem_calloc(al, ny + 1, sizeof(lapack_int));
    int rc;
    if (!Mw || !Cyc || !Dyc || !Cu || !Du || !ipiv) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dlti: out of memory");
        goto done;
    }
    /* Mw = I + Dyu Dk; Dyu = g->D rows 0..ny-1, columns 0..nu-1 (ld gp) */
    for (size_t i = 0; i < ny; i++)
        Mw[i + ny * i] = 1.0;
    hdd_dlti_gemm(ny, ny, nu, 1.0, g->D, gp, k->D, kp, 1.0, Mw, ny);
    /* right-hand sides: Cyc = [Cy, -Dyu Ck], Dyc = [Dyu, Dyw] */
    for (size_t j = 0; j < ng; j++)
        for (size_t i = 0; i < ny; i++)
            Cyc[i + ny * j] = g->C[i + gp * j];
    hdd_dlti_gemm(ny, nk, nu, -1.0, g->D, gp, k->C, kp, 0.0, Cyc + ny * ng, ny);
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < ny; i++)
            Dyc[i + ny * j] = g->D[i + gp * j];
    if (ny > 0) {
        const lapack_int in = (lapack_int)ny;
        lapack_int info = 0;
        double *Mc = hdd_mem_calloc(al, ny * ny, sizeof(double));
        if (!Mc) {
            rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "dlti: out of memory");
            goto done;
        }
        memcpy(Mc, Mw, ny * ny * sizeof(double));
        if (N > 0) info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, in, (lapack_int)N, Mc, in, ipiv, Cyc, in);
        if (info == 0) {
            memcpy(Mc, Mw, ny * ny * sizeof(double));
            info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, in, (lapack_int)m, Mc, in, ipiv, Dyc, in);
        }
        hdd_mem_free(al, Mc);
        if (info != 0) {
            rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                               "dlti: the feedback loop has no solution (I + D_plant D_controller is singular)");
            goto done;
        }
    }
    /* Cu = [0, -Ck] - Dk Cyc, Du = [I, 0] - Dk Dyc */
    for (size_t j = 0; j < nk; j++)
        for (size_t i = 0; i < nu; i++)
            Cu[i + nu * (ng + j)] = -k->C[i + kp * j];
    hdd_dlti_gemm(nu, N, ny, -1.0, k->D, kp, Cyc, ny, 1.0, Cu, nu);
    for (size_t i = 0; i < nu; i++)
        Du[i + nu * i] = 1.0;
    hdd_dlti_gemm(nu, m, ny, -1.0, k->D, kp, Dyc, ny, 1.0, Du, nu);

    rc = hdd_dlti_create(N, m, p, g->ts, out, err);
    if (rc) goto done;
    hdd_dlti *c = *out;
    /* A = diag(Ag, Ak) + [Bu; 0] Cu + [0; Bk] Cyc */
    hdd_dlti_blockdiag(c->A, g->A, ng, k->A, nk);
    hdd_dlti_gemm(ng, N, nu, 1.0, g->B, ng, Cu, nu, 1.0, c->A, N);
    hdd_dlti_gemm(nk, N, ny, 1.0, k->B, nk, Cyc, ny, 1.0, c->A + ng, N);
    /* B = [0, Bw; 0, 0] + [Bu; 0] Du + [0; Bk] Dyc */
    for (size_t j = 0; j < nw; j++)
        for (size_t i = 0; i < ng; i++)
            c->B[i + N * (nu + j)] = g->B[i + ng * (nu + j)];
    hdd_dlti_gemm(ng, m, nu, 1.0, g->B, ng, Du, nu, 1.0, c->B, N);
    hdd_dlti_gemm(nk, m, ny, 1.0, k->B, nk, Dyc, ny, 1.0, c->B + ng, N);
    /* outputs: y rows from Cyc, Dyc; z rows = [Cz, 0] + Dzu Cu, [0, Dzw] + Dzu Du */
    for (size_t j = 0; j < N; j++)
        for (size_t i = 0; i < ny; i++)
            c->C[i + p * j] = Cyc[i + ny * j];
    for (size_t j = 0; j < m; j++)
        for (size_t i = 0; i < ny; i++)
            c->D[i + p * j] = Dyc[i + ny * j];
    for (size_t j = 0; j < ng; j++)
        for (size_t i = 0; i < nz; i++)
            c->C[ny + i + p * j] = g->C[ny + i + gp * j];
    for (size_t j = 0; j < nw; j++)
        for (size_t i = 0; i < nz; i++)
            c->D[ny + i + p * (nu + j)] = g->D[ny + i + gp * (nu + j)];
    hdd_dlti_gemm(nz, N, nu, 1.0, g->D + ny, gp, Cu, nu, 1.0, c->C + ny, p);
    hdd_dlti_gemm(nz, m, nu, 1.0, g->D + ny, gp, Du, nu, 1.0, c->D + ny, p);
    rc = HDD_OK;
done:
    HDD_MEM_FREE_ALL(al, Mw, Cyc, Dyc, Cu, Du, ipiv);
    return rc;
}
