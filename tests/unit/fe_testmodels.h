/* fe_testmodels.h: small FE models built through the fe.h API for the unit tests
 * (header-only, static functions; each test file uses a subset). */
#ifndef HDDYN_FE_TESTMODELS_H
#define HDDYN_FE_TESTMODELS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "hddyn/fe.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define FE_OK(call)                                                                                                    \
    do {                                                                                                               \
        hdd_error e_;                                                                                                  \
        hdd_error_clear(&e_);                                                                                          \
        int rc_ = (call);                                                                                              \
        (void)e_;                                                                                                      \
        if (rc_ != 0) {                                                                                                \
            fprintf(stderr, "%s:%d: %s failed: %d\n", __FILE__, __LINE__, #call, rc_);                                 \
            abort();                                                                                                   \
        }                                                                                                              \
    } while (0)

static inline hdd_fe_loc fe_at(long line)
{
    return (hdd_fe_loc){0, line};
}

static inline hdd_fe_model *fe_new(void)
{
    hdd_fe_model *m = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int f;
    if (hdd_fe_model_create(&m, &e) != 0 || hdd_fe_model_add_source(m, "test.inp", &f, &e) != 0) abort();
    return m;
}

static inline void fe_material(hdd_fe_model *m, const char *name, double E, double nu, double rho)
{
    size_t idx;
    FE_OK(hdd_fe_model_add_material(m, name, fe_at(1), &idx, NULL));
    FE_OK(hdd_fe_material_set_elastic(m, idx, E, nu, fe_at(2), NULL));
    FE_OK(hdd_fe_material_set_density(m, idx, rho, fe_at(3), NULL));
}

/* Straight beam from the origin along direction dir (unit), nel B31 elements, nodes 1..nel+1,
 * elset "BEAM", rectangle a x b, n1 given. clamp: fix node 1. */
static inline hdd_fe_model *fe_beam(int nel, double L, const double dir[3], hdd_fe_beam_shape shape, const double *dim,
                                    const double n1[3], double E, double nu, double rho, int clamp)
{
    hdd_fe_model *m = fe_new();
    fe_material(m, "STEEL", E, nu, rho);
    for (int i = 0; i <= nel; i++) {
        double s = L * i / nel;
        double x[3] = {s * dir[0], s * dir[1], s * dir[2]};
        FE_OK(hdd_fe_model_add_node(m, i + 1, x, fe_at(10 + i), NULL));
    }
    for (int i = 0; i < nel; i++) {
        long nd[2] = {i + 1, i + 2};
        FE_OK(hdd_fe_model_add_element(m, i + 1, HDD_FE_B31, nd, fe_at(1000 + i), NULL));
        FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "BEAM", i + 1, fe_at(1000 + i), NULL));
    }
    FE_OK(hdd_fe_model_add_beam_section(m, "BEAM", "STEEL", shape, dim, n1, fe_at(5), NULL));
    if (clamp) FE_OK(hdd_fe_model_add_boundary(m, NULL, 1, 1, 6, fe_at(6), NULL));
    return m;
}

/* Rectangular plate lx x ly in the plane spanned by unit vectors ex, ey (through the
 * origin), nx x ny S4 elements (or 2 S3 per cell when tri), thickness t, elset "PLATE".
 * Node id of grid point (i, j) is 1 + i + j (nx + 1). */
static inline hdd_fe_model *fe_plate(int nx, int ny, double lx, double ly, const double ex[3], const double ey[3],
                                     double t, double E, double nu, double rho, int tri)
{
    hdd_fe_model *m = fe_new();
    fe_material(m, "AL", E, nu, rho);
    for (int j = 0; j <= ny; j++)
        for (int i = 0; i <= nx; i++) {
            double a = lx * i / nx, b = ly * j / ny;
            double x[3] = {a * ex[0] + b * ey[0], a * ex[1] + b * ey[1], a * ex[2] + b * ey[2]};
            FE_OK(hdd_fe_model_add_node(m, 1 + i + j * (nx + 1), x, fe_at(10), NULL));
        }
    long id = 1;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            long n1 = 1 + i + j * (nx + 1), n2 = n1 + 1, n3 = n2 + nx + 1, n4 = n1 + nx + 1;
            if (tri) {
                long a[3] = {n1, n2, n3}, b[3] = {n1, n3, n4};
                FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S3, a, fe_at(20), NULL));
                FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "PLATE", id++, fe_at(20), NULL));
                FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S3, b, fe_at(20), NULL));
                FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "PLATE", id++, fe_at(20), NULL));
            } else {
                long q[4] = {n1, n2, n3, n4};
                FE_OK(hdd_fe_model_add_element(m, id, HDD_FE_S4, q, fe_at(20), NULL));
                FE_OK(hdd_fe_model_set_add(m, HDD_FE_ELSET, "PLATE", id++, fe_at(20), NULL));
            }
        }
    FE_OK(hdd_fe_model_add_shell_section(m, "PLATE", "AL", t, fe_at(7), NULL));
    return m;
}

#endif
