/* fe.h: finite-element model of the actuator arm and its modal analysis (thesis Chapter 3).
 *
 * The model is a set of plain structs the caller can read directly (nodes, elements,
 * materials, sections, properties, sets, boundary conditions, the *FREQUENCY request). It is
 * filled only through the hdd_fe_model_add_* functions, so the model owns all memory. Each
 * item keeps the source location (file index + line) it came from, so that validation can
 * say "arm.inp:42: element 17 refers to node 99, which is not defined".
 *
 * Units: SI or any consistent set (the library never converts). Frequencies are in Hz when
 * the names say _hz, otherwise eigenvalues are omega^2 in (rad/s)^2.
 *
 * Node DOF numbering follows Abaqus: 1 ux, 2 uy, 3 uz, 4 rx, 5 ry, 6 rz.
 *
 * Typical use (the .inp reader does the adds):
 *     hdd_fe_model *m = NULL;
 *     hdd_fe_model_create(&m, &err);
 *     int f; hdd_fe_model_add_source(m, "arm.inp", &f, &err);
 *     hdd_fe_loc at = {f, 12};
 *     hdd_fe_model_add_node(m, 1, (double[3]){0, 0, 0}, at, &err);
 *     ...
 *     hdd_fe_options opt; hdd_fe_options_default(&opt);
 *     hdd_fe_modes *modes = NULL;
 *     hdd_fe_modal(m, &opt, &modes, &err);   (validates, assembles, solves)
 *     hdd_fe_modes_free(modes); hdd_fe_model_free(m);
 */
#ifndef HDDYN_FE_H
#define HDDYN_FE_H

#include <signal.h>
#include <stddef.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Node and element ids are 1 .. HDD_FE_ID_MAX (Abaqus allows up to 9 digits). Ids are
 * kept in a hash map, so a large id costs no memory; an id outside the range is refused
 * with HDD_ELIMIT before anything is allocated. */
#define HDD_FE_ID_MAX 999999999L
/* At most this many items of one kind (nodes, elements, set members) in one model. */
#define HDD_FE_ITEMS_MAX 50000000UL
/* Longest name of a set, material or section. */
#define HDD_FE_NAME_MAX 80

/* Where an item came from: index into model->sources (or -1 for none) and line (0 none). */
typedef struct hdd_fe_loc {
    int file;
    long line;
} hdd_fe_loc;

typedef enum hdd_fe_elem_type {
    HDD_FE_B31 = 0, /* 2-node 3D Timoshenko beam */
    HDD_FE_S3,      /* 3-node shell */
    HDD_FE_S4,      /* 4-node shell (full integration, MITC4 shear) */
    HDD_FE_S4R,     /* 4-node shell, treated like S4 (MITC4 needs no hourglass control) */
    HDD_FE_MASS,    /* 1-node point mass */
    HDD_FE_ROTARYI, /* 1-node rotary inertia */
    HDD_FE_SPRING1, /* 1-node spring to ground in one DOF */
    HDD_FE_SPRING2, /* 2-node spring between a DOF of each node */
    HDD_FE_NTYPES
} hdd_fe_elem_type;

/* Number of nodes of an element type (2, 3, 4, 1, 1, 1, 2); 0 for an invalid type. */
int hdd_fe_elem_nnodes(hdd_fe_elem_type t);
/* Abaqus name ("B31", "S4R", ...); "?" for an invalid type. */
const char *hdd_fe_elem_name(hdd_fe_elem_type t);
/* Type from an Abaqus name, case-insensitive. Returns 0 and sets *t, or HDD_EINVAL. */
int hdd_fe_elem_type_parse(const char *name, hdd_fe_elem_type *t);

typedef struct hdd_fe_node {
    long id;
    double x[3];
    hdd_fe_loc loc;
} hdd_fe_node;

typedef struct hdd_fe_element {
    long id;
    hdd_fe_elem_type type;
    int nnode;    /* hdd_fe_elem_nnodes(type) */
    long node[4]; /* node ids (not indices), first nnode used */
    hdd_fe_loc loc;
} hdd_fe_element;

typedef struct hdd_fe_material {
    char name[HDD_FE_NAME_MAX + 1];
    int has_elastic, has_density;
    double E, nu, rho; /* Young's modulus, Poisson's ratio, density */
    hdd_fe_loc loc;    /* of *MATERIAL */
    hdd_fe_loc loc_elastic, loc_density;
} hdd_fe_material;

typedef enum hdd_fe_beam_shape {
    HDD_FE_RECT = 0, /* dim: a (width along local 1 / n1), b (height along local 2) */
    HDD_FE_CIRC,     /* dim: r */
    HDD_FE_PIPE,     /* dim: r (outer radius), t (wall) */
    HDD_FE_BOX,      /* dim: a, b (outer), t1, t2, t3, t4 (Abaqus order: wall thicknesses
                        at local +1 side, +2 side, -1 side, -2 side) */
    HDD_FE_NSHAPES
} hdd_fe_beam_shape;

/* Number of dimensions a shape takes (2, 1, 2, 6). */
int hdd_fe_beam_shape_ndim(hdd_fe_beam_shape s);
/* Shape from its Abaqus name ("RECT", ...), case-insensitive. 0 or HDD_EINVAL. */
int hdd_fe_beam_shape_parse(const char *name, hdd_fe_beam_shape *s);

typedef struct hdd_fe_beam_section {
    char elset[HDD_FE_NAME_MAX + 1];
    char material[HDD_FE_NAME_MAX + 1];
    hdd_fe_beam_shape shape;
    double dim[6]; /* first hdd_fe_beam_shape_ndim(shape) used */
    int has_n1;    /* 0: default n1 = (0, 0, -1) as in Abaqus */
    double n1[3];  /* approximate direction of the section's local 1 axis */
    hdd_fe_loc loc;
    hdd_fe_loc loc_data; /* the data line holding dim (set by the .inp reader; line 0: none) */
} hdd_fe_beam_section;

typedef struct hdd_fe_shell_section {
    char elset[HDD_FE_NAME_MAX + 1];
    char material[HDD_FE_NAME_MAX + 1];
    double thickness;
    hdd_fe_loc loc;
    hdd_fe_loc loc_data; /* the data line holding the thickness (.inp reader; line 0: none) */
} hdd_fe_shell_section;

/* *MASS: point mass for the MASS elements of elset. */
typedef struct hdd_fe_mass_prop {
    char elset[HDD_FE_NAME_MAX + 1];
    double mass;
    hdd_fe_loc loc;
    hdd_fe_loc loc_data; /* the data line holding the mass (.inp reader; line 0: none) */
} hdd_fe_mass_prop;

/* *ROTARY INERTIA: I11, I22, I33, I12, I13, I23 in global axes for ROTARYI elements. */
typedef struct hdd_fe_rotary_prop {
    char elset[HDD_FE_NAME_MAX + 1];
    double I[6];
    hdd_fe_loc loc;
    hdd_fe_loc loc_data; /* the data line holding I (.inp reader; line 0: none) */
} hdd_fe_rotary_prop;

/* *SPRING: stiffness k for the SPRING1/SPRING2 elements of elset, acting in DOF dof1 of
 * the first node (SPRING1: to ground) and dof2 of the second node (SPRING2). DOFs 1..6. */
typedef struct hdd_fe_spring_prop {
    char elset[HDD_FE_NAME_MAX + 1];
    int dof1, dof2; /* dof2 = 0 for SPRING1 */
    double k;
    hdd_fe_loc loc;
    hdd_fe_loc loc_data; /* the data line holding k (.inp reader; line 0: none) */
} hdd_fe_spring_prop;

typedef enum hdd_fe_set_kind { HDD_FE_NSET = 0, HDD_FE_ELSET = 1 } hdd_fe_set_kind;

typedef struct hdd_fe_set {
    char name[HDD_FE_NAME_MAX + 1]; /* compared case-insensitively */
    hdd_fe_set_kind kind;
    size_t n, cap;
    long *ids;        /* member node or element ids, in order of addition */
    hdd_fe_loc *locs; /* where each member was added */
    hdd_fe_loc loc;   /* where the set was first named */
} hdd_fe_set;

/* *BOUNDARY: fixes DOFs first..last (1..6) of one node (nset[0] == '\0') or of every node
 * of a node set. Only homogeneous (zero) conditions exist in a modal analysis. */
typedef struct hdd_fe_boundary {
    char nset[HDD_FE_NAME_MAX + 1];
    long node; /* used when nset is empty */
    int first, last;
    hdd_fe_loc loc;
} hdd_fe_boundary;

/* *FREQUENCY: number of modes and optional frequency window (Hz). */
typedef struct hdd_fe_frequency {
    int present;
    int nmodes;
    int has_fmin, has_fmax;
    double fmin_hz, fmax_hz;
    hdd_fe_loc loc;
} hdd_fe_frequency;

typedef struct hdd_fe_model_store hdd_fe_model_store; /* opaque: array capacities, id -> index maps */

typedef struct hdd_fe_model {
    char *heading;  /* *HEADING text or NULL */
    char **sources; /* file names, see hdd_fe_model_add_source */
    int nsources;
    hdd_fe_node *nodes;
    size_t nnodes;
    hdd_fe_element *elems;
    size_t nelems;
    hdd_fe_material *materials;
    size_t nmaterials;
    hdd_fe_beam_section *beams;
    size_t nbeams;
    hdd_fe_shell_section *shells;
    size_t nshells;
    hdd_fe_mass_prop *masses;
    size_t nmasses;
    hdd_fe_rotary_prop *rotary;
    size_t nrotary;
    hdd_fe_spring_prop *springs;
    size_t nsprings;
    hdd_fe_set *sets;
    size_t nsets;
    hdd_fe_boundary *bcs;
    size_t nbcs;
    hdd_fe_frequency frequency;
    hdd_fe_model_store *store; /* opaque bookkeeping of model.c; use the functions below */
    hdd_allocator alloc;       /* the allocator its arrays came from: err's of hdd_fe_model_create,
                                  also for what later adds grow (set by the library; read-only) */
} hdd_fe_model;

/* Creates an empty model in *out, whose memory (and that of every later add) comes from
 * err's allocator. HDD_ENOMEM. */
int hdd_fe_model_create(hdd_fe_model **out, hdd_error *err);
/* Frees the model and everything in it; accepts NULL. */
void hdd_fe_model_free(hdd_fe_model *m);

/* Records a source file name (copied) and returns its index in *file for hdd_fe_loc.
 * Adding the same name twice returns the same index. */
int hdd_fe_model_add_source(hdd_fe_model *m, const char *name, int *file, hdd_error *err);
/* Sets (replaces) the heading text (copied). */
int hdd_fe_model_set_heading(hdd_fe_model *m, const char *text, hdd_error *err);

/* The add functions copy their arguments. Errors carry `at` as file:line:
 *   HDD_ELIMIT  id out of 1..HDD_FE_ID_MAX, or too many items (checked before allocating)
 *   HDD_EPARSE  duplicate id / name, non-finite number, invalid type, DOF out of 1..6,
 *               name empty or longer than HDD_FE_NAME_MAX
 *   HDD_ENOMEM
 * Physical checks that need the whole model (missing node, missing section or material,
 * non-positive thickness, area, density, length) are made by hdd_fe_model_validate. */
int hdd_fe_model_add_node(hdd_fe_model *m, long id, const double x[3], hdd_fe_loc at, hdd_error *err);
/* node: the first hdd_fe_elem_nnodes(type) node ids. */
int hdd_fe_model_add_element(hdd_fe_model *m, long id, hdd_fe_elem_type type, const long *node, hdd_fe_loc at,
                             hdd_error *err);

/* Adds a material and returns its index in *idx; then set its constants with the two
 * functions below (each may be called once per material; a second call is HDD_EPARSE). */
int hdd_fe_model_add_material(hdd_fe_model *m, const char *name, hdd_fe_loc at, size_t *idx, hdd_error *err);
int hdd_fe_material_set_elastic(hdd_fe_model *m, size_t idx, double E, double nu, hdd_fe_loc at, hdd_error *err);
int hdd_fe_material_set_density(hdd_fe_model *m, size_t idx, double rho, hdd_fe_loc at, hdd_error *err);

/* n1 may be NULL (default orientation). dim: hdd_fe_beam_shape_ndim(shape) values. */
int hdd_fe_model_add_beam_section(hdd_fe_model *m, const char *elset, const char *material, hdd_fe_beam_shape shape,
                                  const double *dim, const double *n1, hdd_fe_loc at, hdd_error *err);
int hdd_fe_model_add_shell_section(hdd_fe_model *m, const char *elset, const char *material, double thickness,
                                   hdd_fe_loc at, hdd_error *err);
int hdd_fe_model_add_mass(hdd_fe_model *m, const char *elset, double mass, hdd_fe_loc at, hdd_error *err);
/* I: I11, I22, I33, I12, I13, I23 (missing products of inertia are 0). */
int hdd_fe_model_add_rotary_inertia(hdd_fe_model *m, const char *elset, const double I[6], hdd_fe_loc at,
                                    hdd_error *err);
/* dof2 = 0 for SPRING1 elements. */
int hdd_fe_model_add_spring(hdd_fe_model *m, const char *elset, int dof1, int dof2, double k, hdd_fe_loc at,
                            hdd_error *err);

/* Adds id to the node or element set `name` (creating the set, with loc `at`, on first
 * use). GENERATE ranges are expanded by the caller. Use this for *ELEMENT, ELSET= too.
 * A member may be named before it is defined; validation checks it exists. */
int hdd_fe_model_set_add(hdd_fe_model *m, hdd_fe_set_kind kind, const char *name, long id, hdd_fe_loc at,
                         hdd_error *err);
/* Declares an (possibly empty) set. */
int hdd_fe_model_set_declare(hdd_fe_model *m, hdd_fe_set_kind kind, const char *name, hdd_fe_loc at, hdd_error *err);

/* Boundary: nset NULL or "" fixes node `node`; otherwise every node of set nset.
 * 1 <= first <= last <= 6. ENCASTRE is 1..6, PINNED 1..3. */
int hdd_fe_model_add_boundary(hdd_fe_model *m, const char *nset, long node, int first, int last, hdd_fe_loc at,
                              hdd_error *err);
/* *FREQUENCY: nmodes >= 1; fmin_hz / fmax_hz NULL when not given. */
int hdd_fe_model_set_frequency(hdd_fe_model *m, int nmodes, const double *fmin_hz, const double *fmax_hz, hdd_fe_loc at,
                               hdd_error *err);

/* Lookups: index of a node / element by id, or -1. Set by name and kind, or NULL. */
long hdd_fe_model_node_index(const hdd_fe_model *m, long id);
long hdd_fe_model_elem_index(const hdd_fe_model *m, long id);
const hdd_fe_set *hdd_fe_model_find_set(const hdd_fe_model *m, hdd_fe_set_kind kind, const char *name);
/* File name of a loc, or NULL. */
const char *hdd_fe_model_source(const hdd_fe_model *m, hdd_fe_loc at);

/* Checks the whole model: every element's nodes exist; every element has exactly one
 * section/property that applies to its type (beam section for B31, shell section for
 * S3/S4/S4R, *MASS for MASS, *ROTARY INERTIA for ROTARYI, *SPRING for springs); sections
 * name existing sets and materials with positive E, density >= 0 (> 0 for B31 and shells),
 * -1 < nu < 0.5; positive dimensions, thickness, beam length, shell area, non-degenerate
 * n1; boundary sets and nodes exist. Errors are HDD_EPARSE at the offending item's line. */
int hdd_fe_model_validate(const hdd_fe_model *m, hdd_error *err);

/* ---- Modal analysis ------------------------------------------------------------------ */

#define HDD_FE_DOF_ALL 0x3Fu /* bit d-1 set for each kept DOF d */

typedef enum hdd_fe_solver {
    HDD_FE_SOLVER_AUTO = 0, /* dense if free DOFs <= dense_max, else sparse */
    HDD_FE_SOLVER_DENSE,    /* LAPACK dsygvx on the full matrices */
    HDD_FE_SOLVER_SPARSE    /* ARPACK shift-invert Lanczos on a CHOLMOD LDL^T */
} hdd_fe_solver;

typedef struct hdd_fe_options {
    int nmodes;        /* modes wanted; 0: from *FREQUENCY, else 10 */
    unsigned dof_mask; /* DOFs kept at every node (HDD_FE_DOF_ALL default) */
    hdd_fe_solver solver;
    size_t dense_max;                    /* AUTO threshold on free DOFs (default 500) */
    double shift;                        /* sigma in (rad/s)^2 for shift-invert; < 0 (default -1): the
                                            solver picks sigma = -1e-12 lambda_ref (see zero_tol), which
                                            makes K - sigma M positive definite for free structures, and
                                            raises it if the factorisation still fails */
    double tol;                          /* ARPACK relative tolerance (default 1e-10) */
    int maxiter;                         /* ARPACK restarts (default 1000) */
    double zero_tol;                     /* a mode is rigid (zero) when |omega2| < zero_tol * lambda_ref,
                                            lambda_ref = max K_ii / M_ii over the free translational
                                            DOFs (top of the flexural/membrane spectrum); default 1e-13 */
    int has_ref;                         /* reference point for participation and inertia given */
    double ref[3];                       /* default: centroid of the constrained nodes, or the centre
                                            of mass when nothing is constrained */
    const volatile hdd_cancel_flag *cancel; /* polled between iterations; HDD_EINTR */
} hdd_fe_options;

void hdd_fe_options_default(hdd_fe_options *o);
/* Parses a DOF list such as "ux,uy" or "ux,uy,rz" (also "all", or numbers "1,2") into
 * a mask. HDD_EUSAGE with a message on an unknown name or an empty list. */
int hdd_fe_dofs_parse(const char *list, unsigned *mask, hdd_error *err);

typedef struct hdd_fe_modes {
    size_t nmodes;    /* modes found (may be < requested in a frequency window) */
    size_t nnodes;    /* = model->nnodes; shapes are per model node, in model order */
    size_t ndof_free; /* equations solved after constraints and DOF restriction */
    double *omega2;   /* eigenvalues (rad/s)^2, ascending; rigid modes set to 0 */
    double *freq_hz;  /* sqrt(max(omega2, 0)) / (2 pi) */
    int *rigid;       /* 1 for a zero (rigid-body) mode */
    size_t nrigid;
    double *shape;         /* 6*nnodes x nmodes, column-major: ux uy uz rx ry rz per node,
                              0 at constrained or removed DOFs; scaled so the largest
                              translation component is +1 (or rotation when no translation) */
    double *gen_mass;      /* phi^T M phi for the scaled shape */
    double *residual;      /* backward error ||K phi - omega2 M phi|| / ((||K|| + |omega2| ||M||) ||phi||)
                              (1-norms of K, M; 2-norms of vectors) */
    double *partic;        /* 6 x nmodes: Gamma_i,d = phi^T M r_d / gen_mass, d = ux..rz
                              (rotations about ref) */
    double *eff_mass;      /* 6 x nmodes: (phi^T M r_d)^2 / gen_mass */
    double eff_total[6];   /* r_d^T M r_d restricted to the free DOFs (what the effective
                              masses of all modes would add up to) */
    double total_mass;     /* from the unconstrained, unrestricted M */
    double com[3];         /* centre of mass */
    double ref[3];         /* reference point used */
    double inertia[9];     /* 3x3 inertia tensor about ref (column-major) */
    double rigid_mass[36]; /* 6x6 rigid-body mass matrix R^T M R about ref */
    char solver[64];       /* "dense (LAPACK dsygvx)" or "sparse (ARPACK+CHOLMOD)" */
    double shift;          /* shift used by the sparse solver, else 0 */
    size_t nmodes_requested; /* modes asked for: options.nmodes, else *FREQUENCY, else 10 */
    size_t nmodes_finite;    /* free DOFs that carry mass, the rank bound of M: no more finite
                                modes exist. When nmodes_requested exceeds it only these are
                                computed (hdd_fe_modes_limited), which callers must report */
    hdd_allocator alloc;     /* the allocator its arrays came from (set by the library; read-only) */
} hdd_fe_modes;

/* 1 when fewer modes were computed than requested because the model has no more finite
 * modes (nmodes_requested > nmodes_finite); 0 otherwise (a *FREQUENCY window that holds
 * fewer modes is the window's result, not a limit). */
int hdd_fe_modes_limited(const hdd_fe_modes *r);

/* Validates, assembles and solves. *out receives a new result from err's allocator (free with
 * hdd_fe_modes_free), which also gives the call's temporaries (the sparse solver's CHOLMOD
 * factor excepted: eig.h). Codes: HDD_EPARSE (validation, with file:line), HDD_EINVAL (bad
 * options), HDD_ESINGULAR (factorisation failed), HDD_ENOCONV, HDD_ELAPACK, HDD_ESOLVER,
 * HDD_ENUMERIC, HDD_EINTR, HDD_ENOMEM. No free DOF left is HDD_EINVAL. */
int hdd_fe_modal(const hdd_fe_model *m, const hdd_fe_options *opt, hdd_fe_modes **out, hdd_error *err);
void hdd_fe_modes_free(hdd_fe_modes *r);

/* ---- Lower level: assembled system (tests, other analyses) -------------------------- */

/* Sparse symmetric matrix, compressed sparse column, upper triangle (row <= col) stored. */
typedef struct hdd_fe_csc {
    size_t n;
    size_t *colptr; /* n + 1 */
    size_t *rowind; /* colptr[n] */
    double *val;
} hdd_fe_csc;

typedef struct hdd_fe_system {
    size_t nnodes;
    size_t ndof_all; /* 6 * nnodes */
    size_t ndof;     /* free equations */
    long *eq;        /* 6*nnodes: equation number of node DOF, or -1 (constrained
                        or removed) */
    unsigned dof_mask;
    hdd_fe_csc K, M;         /* free equations only */
    hdd_fe_csc K_all, M_all; /* all 6*nnodes DOFs, before constraints */
    hdd_allocator alloc;     /* the allocator its arrays came from (set by the library; read-only) */
} hdd_fe_system;

/* Validates the model and assembles K and M (both the full 6-DOF-per-node matrices and
 * the constrained, restricted ones) into a new system from err's allocator. dof_mask 0 means
 * HDD_FE_DOF_ALL. */
int hdd_fe_assemble(const hdd_fe_model *m, unsigned dof_mask, hdd_fe_system **out, hdd_error *err);
void hdd_fe_system_free(hdd_fe_system *s);
/* y = A x for a symmetric upper-stored CSC matrix. */
void hdd_fe_csc_symv(const hdd_fe_csc *A, const double *x, double *y);

#ifdef __cplusplus
}
#endif
#endif
