/* fe_internal.h: declarations shared by the files of src/fe (not public). */
#ifndef HDDYN_FE_INTERNAL_H
#define HDDYN_FE_INTERNAL_H

#include <stdio.h>

#include "hddyn/fe.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define HDD_FE_SRC(m, at) hdd_fe_model_source((m), (at)), (at).line

/* The model with every reference resolved to an index (hdd_fe_resolve). */
typedef struct hdd_fe_resolved {
    hdd_allocator alloc; /* the allocator of the hdd_fe_resolve call: its arrays */
    size_t nelems;
    size_t *enode; /* 4 per element: node indices */
    long *prop;    /* index into the property array of the element's type */
    long *mat;     /* material index for beams and shells, else -1 */
} hdd_fe_resolved;

/* Validates the model (see hdd_fe_model_validate) and resolves references. */
int hdd_fe_resolve(const hdd_fe_model *m, hdd_fe_resolved *r, hdd_error *err);
void hdd_fe_resolved_free(hdd_fe_resolved *r);

/* Section properties in the beam's local axes y = n1 (section axis 1), z = n2 = t x n1. */
typedef struct hdd_fe_beam_props {
    double A;        /* area */
    double Iyy;      /* int z^2 dA: bending in the x-z plane (deflection along z = n2) */
    double Izz;      /* int y^2 dA: bending in the x-y plane (deflection along y = n1) */
    double J;        /* St Venant torsion constant */
    double Ip;       /* polar moment Iyy + Izz (rotary inertia of torsion) */
    double Asy, Asz; /* shear areas for shear along y and along z */
} hdd_fe_beam_props;

/* Section properties of a beam section for Poisson ratio nu (shear coefficients).
 * Returns HDD_EPARSE with a reason in *why for impossible dimensions. */
int hdd_fe_beam_section_props(const hdd_fe_beam_section *s, double nu, hdd_fe_beam_props *p, const char **why);

/* Local frame of a beam: rows of lam (3x3, row-major: lam[3*i+j]) are t, n1', n2.
 * Returns HDD_EPARSE when the length is zero or n1 is parallel to the axis. */
int hdd_fe_beam_frame(const double x1[3], const double x2[3], const double n1[3], double lam[9], double *L);

/* 12x12 global stiffness and consistent mass (column-major) of a B31 Timoshenko beam. */
int hdd_fe_beam_matrices(const double x1[3], const double x2[3], const double n1[3], const hdd_fe_beam_props *p,
                         double E, double G, double rho, double *K, double *M);

/* Shell element matrices in global coordinates, 6 DOFs per node (column-major,
 * 6*nn x 6*nn). nn = 3 (membrane CST + MITC3 bending/shear) or 4 (QM6 membrane + MITC4).
 * Return HDD_EPARSE for a degenerate (zero area, inverted) element. */
int hdd_fe_shell_matrices(int nn, const double (*x)[3], double t, double E, double nu, double rho, double *K,
                          double *M);
/* Area of a shell element (for validation and mass checks). */
double hdd_fe_shell_area(int nn, const double (*x)[3]);

/* hdd_fe_modal with the result from allocator res (NULL: err's) and the call's temporaries from
 * err's: for an object (hdd_modal_job) whose results are its members, made from its own
 * allocator whichever context runs it. */
int hdd_fe_modal_into(const hdd_fe_model *m, const hdd_fe_options *opt, const hdd_allocator *res, hdd_fe_modes **out,
                      hdd_error *err);

/* hdd_fe_frf_synthesise likewise: the set (and its names) from res, the temporaries from err's. */
struct hdd_fe_frf_options;
struct hdd_frf_set;
int hdd_fe_frf_synthesise_into(const hdd_fe_model *m, const hdd_fe_modes *r, const struct hdd_fe_frf_options *o,
                               const hdd_allocator *res, struct hdd_frf_set **out, hdd_error *err);

/* Drilling stiffness factor: k_drill = HDD_FE_DRILL * G * t * area (see theory.md 5.3). */
#define HDD_FE_DRILL 1e-3

/* A walk over the nodes the boundary conditions constrain: every member of each condition's
 * node set, or its one node. Start from hdd_fe_bc_iter it = {0}; each hdd_fe_bc_next gives the
 * next one's condition (*b) and node index into m->nodes (*ni), and returns 0 after the last.
 * Nodes that are not defined are passed over (hdd_fe_model_validate reports them). */
typedef struct hdd_fe_bc_iter {
    size_t next;                 /* the next condition to start */
    const hdd_fe_boundary *cur;  /* the condition being walked */
    const long *ids;             /* its node ids ... */
    size_t k, n;                 /* ... of which k have been given, of n */
} hdd_fe_bc_iter;

static inline int hdd_fe_bc_next(const hdd_fe_model *m, hdd_fe_bc_iter *it, const hdd_fe_boundary **b, long *ni)
{
    for (;;) {
        while (it->k == it->n) {
            if (it->next == m->nbcs) return 0;
            const hdd_fe_boundary *c = &m->bcs[it->next++];
            const hdd_fe_set *s = c->nset[0] ? hdd_fe_model_find_set(m, HDD_FE_NSET, c->nset) : NULL;
            it->cur = c;
            it->ids = s ? s->ids : &c->node;
            it->n = s ? s->n : 1;
            it->k = 0;
        }
        *b = it->cur;
        *ni = hdd_fe_model_node_index(m, it->ids[it->k++]);
        if (*ni >= 0) return 1;
    }
}

#endif
