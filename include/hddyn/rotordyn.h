/* rotordyn.h: a gyroscopic finite-element rotor (lateral dynamics of a spinning shaft).
 *
 * Model: 2-node Timoshenko shaft elements with 4 lateral DOFs per node (Nelson and McVaugh
 * 1976; Nelson 1980; Friswell, Penny, Garvey and Lees, Dynamics of Rotating Machines, 2010,
 * ch. 5): consistent translational and rotary mass, gyroscopic matrix, bending and shear
 * stiffness with Cowper's shear coefficient for hollow circular sections (Euler-Bernoulli
 * as the shear-free limit); rigid disks; linear bearings with full 2x2 stiffness and
 * damping, speed-dependent by linear interpolation of tables; clamped DOFs.
 *
 * DOF order per node i (Friswell's): 4i+0 u (x), 4i+1 v (y), 4i+2 theta (rotation about x),
 * 4i+3 psi (rotation about y); psi = du/dz and theta = -dv/dz in the shear-free limit. The
 * shaft spins at Omega (rad/s) about +z. Equation of motion:
 *     M q'' + (C(Omega) + Omega G) q' + K(Omega) q = f(t),
 * with M, K symmetric (K(Omega) not, when bearings are cross-coupled) and G skew.
 *
 * Eigenproblem at each speed, in first-order form: eigenvalues s = -zeta wn +/- i wd;
 * LAPACK dgeev on [0 I; -M^-1 K, -M^-1 (C + Omega G)] when M is positive definite, dggev
 * on the pencil ([0 I; -K -(C + Omega G)], diag(I, M)) otherwise (massless DOFs).
 * Units SI throughout; speeds in rad/s unless a name ends in _rpm.
 */
#ifndef HDDYN_ROTORDYN_H
#define HDDYN_ROTORDYN_H

#include <stddef.h>

#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HDD_RD_NDOF_NODE 4
#define HDD_RD_MAX_NODES 100000

/* Rigid disk at a node. */
typedef struct hdd_rd_disk {
    size_t node;
    double m;  /* mass, kg */
    double Ip; /* polar moment of inertia, kg m^2 */
    double Id; /* diametral moment of inertia, kg m^2 */
} hdd_rd_disk;

/* A plain cylindrical journal bearing in the short-bearing (Ocvirk) approximation: the
 * linearised stiffness and damping about the static equilibrium under a load along -y on
 * the journal (the fluid film pushes +y), the journal spinning about +z (docs/theory.md 11.9). */
typedef struct hdd_rd_short_bearing {
    double viscosity; /* lubricant dynamic viscosity, Pa s */
    double length;    /* axial length of the film, m */
    double diameter;  /* journal diameter, m */
    double clearance; /* radial clearance, m */
    double load;      /* static load carried by the bearing, N (> 0) */
} hdd_rd_short_bearing;

typedef enum hdd_rd_bearing_kind { HDD_RD_BEARING_TABLE = 0, HDD_RD_BEARING_SHORT = 1 } hdd_rd_bearing_kind;

/* Linear bearing between a node's translations and ground. kind TABLE: coefficients k[j][p]
 * and c[j][p] for j = 0 xx, 1 xy, 2 yx, 3 yy at speed p of `speeds` (rad/s, strictly
 * increasing); nspeeds = 1: constant. kind SHORT: the coefficients of `journal` at each speed
 * (the tables are then unused but allocated with nspeeds = 1). Force on the shaft:
 * f_x = -kxx u - kxy v - cxx u' - cxy v'. */
typedef struct hdd_rd_bearing {
    size_t node;
    size_t nspeeds;
    double *speeds; /* nspeeds values, rad/s (owned) */
    double *k[4];   /* N/m, nspeeds values each (owned) */
    double *c[4];   /* N s/m (owned) */
    int kind;       /* hdd_rd_bearing_kind */
    hdd_rd_short_bearing journal;
} hdd_rd_bearing;

enum { HDD_RD_XX = 0, HDD_RD_XY = 1, HDD_RD_YX = 2, HDD_RD_YY = 3 };

typedef struct hdd_rotordyn_model {
    size_t nnodes;
    double *z;          /* node positions along the axis, m, strictly increasing (nnodes) */
    double *od, *id;    /* element outer and inner diameters, m (nnodes - 1) */
    double E, G, rho;   /* shaft material: Pa, Pa, kg/m^3 (rho = 0: massless shaft) */
    int shear;          /* 1: Timoshenko with Cowper's coefficient; 0: Euler-Bernoulli */
    int rotary_inertia; /* 1: rotary inertia of the shaft's sections */
    int gyroscopic;     /* 1: gyroscopic matrices (shaft and disks) */
    size_t ndisks;
    hdd_rd_disk *disks;
    size_t nbearings;
    hdd_rd_bearing *bearings;
    unsigned char *fixed;    /* 4 nnodes flags: 1 = DOF clamped (removed) */
    unsigned char *clamp_ta; /* nnodes flags: 1 = the node's twist and axial displacement are clamped
                                (hdd_rotordyn_chain_modes; a support with fixed = all) */
    hdd_allocator alloc;     /* the allocator of the model and its arrays, the bearing tables included (set
                                by the library; read-only) */
} hdd_rotordyn_model;

/* Allocates a model of nnodes nodes, ndisks disks and nbearings bearings with zeroed arrays
 * (bearings get nspeeds = 0 and no tables: see hdd_rotordyn_bearing_alloc), all from err's
 * allocator, which the model records (alloc). Flags default to shear, rotary inertia and
 * gyroscopic on. HDD_EINVAL for nnodes < 2, HDD_ENOMEM. */
int hdd_rotordyn_model_create(size_t nnodes, size_t ndisks, size_t nbearings, hdd_rotordyn_model **out, hdd_error *err);
/* Gives bearing b tables of nspeeds entries (zeroed), from the model's allocator (m->alloc);
 * tables the bearing had are freed (replaced). HDD_EINVAL (b, nspeeds < 1), HDD_ENOMEM (the
 * bearing is then left without tables). */
int hdd_rotordyn_bearing_alloc(hdd_rotordyn_model *m, size_t b, size_t nspeeds, hdd_error *err);
/* Checks sizes, positions, materials, nodes of disks and bearings, finite values.
 * HDD_EINVAL with the reason. */
int hdd_rotordyn_model_validate(const hdd_rotordyn_model *m, hdd_error *err);
void hdd_rotordyn_model_free(hdd_rotordyn_model *m);

/* Total mass (shaft and disks), kg. */
double hdd_rotordyn_model_mass(const hdd_rotordyn_model *m);

/* Rigid-disk properties of an annulus: thickness t, outer and inner diameters, density.
 * m = rho pi (Ro^2 - Ri^2) t, Ip = m (Ro^2 + Ri^2) / 2, Id = Ip / 2 + m t^2 / 12. */
void hdd_rotordyn_disk_annulus(double t, double od, double id, double rho, hdd_rd_disk *d);

/* Cowper's shear coefficient of a hollow circular section with diameter ratio
 * r = id / od and Poisson's ratio nu: 6 (1+nu)(1+r^2)^2 / ((7+6nu)(1+r^2)^2 + (20+12nu) r^2). */
double hdd_rotordyn_cowper(double r, double nu);

/* Element matrices of one shaft element of length L (m), diameters od, id (m): 8 x 8
 * column-major in the DOF order (u1 v1 theta1 psi1 u2 v2 theta2 psi2). Me (translational +
 * rotary), Ge (skew; multiply by Omega), Ke. Flags as in the model. Shear uses Cowper's
 * coefficient with nu = E / (2 G) - 1. */
void hdd_rotordyn_shaft_element(double L, double od, double id, double E, double G, double rho, int shear,
                                int rotary_inertia, double *Me, double *Ge, double *Ke);

/* Bearing coefficients of bearing b at speed omega (rad/s): by linear interpolation of its
 * table, or from the short-bearing model: k[4], c[4] (order xx xy yx yy). HDD_EINVAL when
 * omega is outside the table's range (tables with one speed are constant), or omega <= 0 for
 * a fluid-film bearing (no film without rotation). */
int hdd_rotordyn_bearing_at(const hdd_rd_bearing *b, double omega, double k[4], double c[4]);

/* Short-bearing (Ocvirk) coefficients at speed omega > 0 (rad/s): the eccentricity ratio
 * eps in (0, 1) from the Sommerfeld number S = D omega eta L^3 / (8 W c^2) (the root of
 * (1 - eps^2)^2 = S eps sqrt(pi^2 (1 - eps^2) + 16 eps^2)), then
 * K = (W / c) kbar(eps), C = (W / (c omega)) cbar(eps) (docs/theory.md 11.9). k[4], c[4] in
 * the order xx xy yx yy; *eps may be NULL. HDD_EINVAL for omega <= 0 or a parameter that is
 * not finite and > 0. */
int hdd_rotordyn_short_bearing(const hdd_rd_short_bearing *b, double omega, double k[4], double c[4], double *eps);

/* Assembles the full (4 nnodes)^2 speed-independent matrices (column-major, ld = 4 nnodes):
 * M, G (skew), K (shaft only, no bearings). Any pointer may be NULL. */
void hdd_rotordyn_assemble(const hdd_rotordyn_model *m, double *M, double *G, double *K);
/* Adds every bearing's K and C at speed omega to Kf, Cf (full size, ld = 4 nnodes).
 * HDD_EINVAL when a table does not cover omega. */
int hdd_rotordyn_assemble_bearings(const hdd_rotordyn_model *m, double omega, double *Kf, double *Cf, hdd_error *err);

/* ---- Torsional and axial vibration of the shaft ---- */

typedef enum hdd_rd_chain { HDD_RD_TORSION = 0, HDD_RD_AXIAL = 1 } hdd_rd_chain;

/* The lowest nmodes natural frequencies (Hz, ascending, into freq_hz[nmodes]) of the shaft's
 * torsional or axial chain: linear two-node elements with consistent mass, disks' Ip (torsion)
 * or mass (axial) at their nodes, nodes with clamp_ta removed (docs/theory.md 11.10). Zero
 * frequencies (an unclamped shaft's rigid motion) are left out; *nfound says how many came
 * back (fewer when the chain has fewer inertial DOFs). HDD_EINVAL (model invalid, no inertia),
 * HDD_ENOMEM, HDD_ELAPACK. */
int hdd_rotordyn_chain_modes(const hdd_rotordyn_model *m, hdd_rd_chain kind, size_t nmodes, double *freq_hz,
                             size_t *nfound, hdd_error *err);

/* ---- Eigen-solutions at one speed ---- */

typedef enum hdd_rd_whirl { HDD_RD_FORWARD = 0, HDD_RD_BACKWARD = 1, HDD_RD_MIXED = 2 } hdd_rd_whirl;
const char *hdd_rotordyn_whirl_name(hdd_rd_whirl w); /* "forward" | "backward" | "mixed" */

/* Whirl of one node from complex translation amplitudes U, V (u = Re(U e^{i w t}), w > 0):
 * forward and backward circle radii af = |U + iV| / 2, ab = |U - iV| / 2; the orbit's
 * semi-axes are af + ab and |af - ab|. Returns +1 forward, -1 backward, 0 straight line. */
int hdd_rotordyn_orbit(double Ure, double Uim, double Vre, double Vim, double *major, double *minor);

/* The modes of one speed, ascending by damped frequency wd (the roots that
 * hdd_rotordyn_root_is_mode accepts: real (overdamped), near-real and rigid-body eigenvalues
 * are not vibration modes). */
typedef struct hdd_rd_modes {
    size_t nmodes;               /* reported */
    size_t ndof;                 /* 4 nnodes: the shape length */
    double omega;                /* speed, rad/s */
    double *s_re, *s_im;         /* eigenvalues, 1/s */
    double *wn, *wd;             /* undamped (|s|) and damped (Im s) natural frequencies, rad/s */
    double *zeta;                /* damping ratio -Re(s) / |s| */
    double *logdec;              /* logarithmic decrement -2 pi Re(s) / Im(s) */
    int *whirl;                  /* hdd_rd_whirl */
    double *shape_re, *shape_im; /* ndof x nmodes column-major (clamped DOFs zero), unit 2-norm,
                                    phase so that the largest entry is real and positive */
    double residual; /* max over modes of |(s^2 M + s (C + Omega G) + K) x| / ((|s|^2 |M| + |s| |C+OG| + |K|) |x|) */
    double complete_zeta; /* every mode that belongs among the lowest nmodes by wd and has a damping ratio below
                             this is reported: 1 on the dense path; on the ARPACK path sqrt(1 - (W / R)^2), W the
                             highest wd reported, R the largest |s| computed (a root it did not compute has
                             |s| > R, so with wd <= W its damping ratio exceeds this); 0 when fewer modes than
                             asked came back */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_rd_modes;

/* The whirl orbits of one mode at every node: what the 3D mode pictures (whirl_modes_3d.png)
 * and modes.vtu draw. Node i's orbit is the closed curve of npts points
 *     x[i npts + j] = scale Re(U_i e^{i t_j}),  y[i npts + j] = scale Re(V_i e^{i t_j}),
 * t_j = 2 pi j / npts, U_i, V_i the node's complex x and y translations in the mode (t grows
 * with time, wd > 0). major, minor: the orbit's semi-axes (scaled; the singular values of
 * [Re U, -Im U; Re V, -Im V], from hdd_rotordyn_orbit); dir: +1 forward, -1 backward,
 * 0 a straight line. */
typedef struct hdd_rd_orbits {
    size_t nnodes, npts;
    double scale;          /* drawn = scale * shape (shape units: the unit-norm mode) */
    double *x, *y;         /* nnodes * npts */
    double *major, *minor; /* nnodes */
    int *dir;              /* nnodes */
    hdd_allocator alloc;   /* the allocator its arrays came from (set by the library; read-only) */
} hdd_rd_orbits;
/* Room for nnodes orbits of npts >= 3 points, from err's allocator. HDD_EINVAL, HDD_ENOMEM. */
int hdd_rd_orbits_create(size_t nnodes, size_t npts, hdd_rd_orbits **out, hdd_error *err);
void hdd_rd_orbits_free(hdd_rd_orbits *o); /* NULL is fine */
/* Fills o (made for md's nodes: md->ndof = 4 o->nnodes) with mode k's orbits, scaled so that
 * the largest major semi-axis is `radius` (a mode that does not move: scale 0). Allocates
 * nothing. HDD_EINVAL (k, sizes, radius not finite and >= 0), HDD_ENUMERIC (a shape not finite). */
int hdd_rotordyn_mode_orbits(const hdd_rd_modes *md, size_t k, double radius, hdd_rd_orbits *o, hdd_error *err);

/* Draws the first nplot (at most 6) modes of md in 3D, one panel each: every node's whirl orbit
 * (hdd_rotordyn_mode_orbits, the largest with a radius of 0.12 of the rotor's length) on an
 * oblique view of the shaft, blue forward, red backward, and the deflected shaft at t = 0 and a
 * quarter period later. PNG, or SVG when format_hint (NULL: path) contains ".svg".
 * HDD_EINVAL, HDD_ENUMERIC, HDD_ENOMEM, HDD_EIO (no file written). */
int hdd_rotordyn_plot_orbits(const char *path, const char *format_hint, const hdd_rotordyn_model *m,
                             const hdd_rd_modes *md, size_t nplot, hdd_error *err);

/* A plan: the reduced speed-independent matrices and all workspaces for one model and one
 * number of modes, from the allocator of the context it is created with (which it records and
 * frees through). Solving at a speed allocates nothing. The model must outlive the plan. */
typedef struct hdd_rotordyn_plan hdd_rotordyn_plan;

/* Eigen-solver of the plan: dense LAPACK on the whole first-order problem, or ARPACK
 * shift-invert about 0 with a banded LU of K(Omega) (the modes of least |s|, then ordered by
 * wd; needs K(Omega) nonsingular: a supported rotor). AUTO: hdd_rotordyn_auto_arpack.
 * ARPACK (arpack-ng 3.8) keeps the state of its reverse communication in static (SAVE)
 * variables, so the library's ARPACK runs (these and the sparse modal solver's) take turns on
 * one lock: ARPACK plans may be solved from several threads, one at a time; dense plans solve
 * in any number of threads at once. */
typedef enum hdd_rd_solver { HDD_RD_SOLVER_AUTO = 0, HDD_RD_SOLVER_DENSE = 1, HDD_RD_SOLVER_ARPACK = 2 } hdd_rd_solver;
/* The AUTO rule (measured crossover, docs/rotor.md): 1 (ARPACK) for n free DOFs and nmodes
 * modes when n >= HDD_RD_AUTO_MIN_DOFS, n >= 4 nmodes and 3.5 n >= nmodes^2 (the dense path
 * costs O(n^3) per speed whatever nmodes; ARPACK's cost grows with the eigenvalues it must
 * compute, about 2 nmodes + 6 and up to 4 times that when the search widens), else 0 (dense:
 * small systems, and nmodes near n). AUTO also keeps dense when 2 n < 4 nmodes + 16, and for a
 * rotor that is not supported by its make-up (no clamped DOF and stiff bearings at fewer than
 * two nodes: a free rotor's K is singular, which the ARPACK path cannot shift about). */
#define HDD_RD_AUTO_MIN_DOFS 40
int hdd_rotordyn_auto_arpack(size_t n, size_t nmodes);

typedef struct hdd_rotordyn_opts {
    size_t nmodes;      /* lowest modes reported (default 6) */
    double wd_tol;      /* a mode needs wd > wd_tol * the problem's frequency scale (default 1e-7): drops the
                           round-off roots of rigid-body motion (hdd_rotordyn_root_is_mode) ... */
    double zeta_max;    /* ... and a damping ratio of at most zeta_max (default 0.999, wd > 0.045 wn): drops the
                           real (overdamped) roots and the near-real ones around them */
    double track_mac;   /* Campbell tracking: a mode continues a branch only with MAC >= track_mac (default
                           0.1; a degenerate pair still matches with MAC >= 0.5) ... */
    double track_ratio; /* ... and damped frequencies within this factor of each other (default 2) */
    double track_resolved; /* a step between two speeds is resolved unless two matched pairs, one of them with a
                              MAC below this (default 0.99), swap their order in wd or share their shapes (a cross
                              MAC above 1 - track_resolved): a veering or crossing the grid does not resolve ... */
    size_t track_refine;   /* ... which is bisected (a solve at the midpoint) up to this many times (default 8,
                              at most 30; 0: never) and flagged when still unresolved (hdd_rd_campbell.undecided) */
    int solver;         /* hdd_rd_solver (default AUTO) */
    double arpack_zeta; /* ARPACK: the search widens (up to 4 times the eigenvalues) until every mode among
                           the lowest nmodes by wd with a damping ratio below this is certain to be found
                           (hdd_rd_modes.complete_zeta); default 0.5 */
} hdd_rotordyn_opts;
void hdd_rotordyn_opts_default(hdd_rotordyn_opts *o);

/* Which eigenvalues are vibration modes: the one rule of both solver paths (docs/theory.md 11.4).
 * A root s = s_re + i s_im is a mode when
 *     s_im > o->wd_tol * floor   and   s_im > sqrt(1 - o->zeta_max^2) |s|,
 * decided from the root and the problem alone, never from which other roots a solver computed.
 * floor is hdd_rotordyn_root_floor of the reduced matrices at that speed:
 *     sqrt(|K| / |M|) + |D| / |M|  (infinity norms; 0 when |M| = 0),
 * a scale of the problem's largest |s|, against which round-off places a rigid-body root. */
double hdd_rotordyn_root_floor(double Mnorm, double Dnorm, double Knorm);
int hdd_rotordyn_root_is_mode(const hdd_rotordyn_opts *o, double s_re, double s_im, double floor);

/* HDD_EINVAL (model invalid, no free DOF), HDD_ENOMEM. */
int hdd_rotordyn_plan_create(const hdd_rotordyn_model *m, const hdd_rotordyn_opts *o, hdd_rotordyn_plan **out,
                             hdd_error *err);
void hdd_rotordyn_plan_free(hdd_rotordyn_plan *p);
/* Number of free DOFs, and whether the dense path uses dgeev (M positive definite) or dggev. */
size_t hdd_rotordyn_plan_nfree(const hdd_rotordyn_plan *p);
int hdd_rotordyn_plan_uses_ggev(const hdd_rotordyn_plan *p);
/* The solver the plan uses: "dgeev", "dggev" or "arpack". */
const char *hdd_rotordyn_plan_solver(const hdd_rotordyn_plan *p);
/* The number of modes asked for (opts.nmodes) and the shape length (4 nnodes). */
size_t hdd_rotordyn_plan_nmodes(const hdd_rotordyn_plan *p);
size_t hdd_rotordyn_plan_ndof(const hdd_rotordyn_plan *p);

/* A modes object with room for nmodes modes of ndof DOFs (for hdd_rotordyn_solve), from err's
 * allocator (md->alloc). */
int hdd_rd_modes_create(size_t nmodes, size_t ndof, hdd_rd_modes **out, hdd_error *err);
void hdd_rd_modes_free(hdd_rd_modes *md); /* frees the object and its arrays; NULL is fine */

/* Solves at speed omega (rad/s) into md (allocated for the plan's nmodes and ndof). Fewer
 * modes than asked when the model has fewer: md->nmodes says. The ARPACK path computes the
 * 2 nmodes + 6 roots of least |s| and, while md->complete_zeta stays below opts.arpack_zeta,
 * twice as many, up to four times (a heavily damped mode has a small wd but a large |s|);
 * md->complete_zeta says what it could guarantee. Codes: HDD_EINVAL (bearing table does not
 * cover omega), HDD_ELAPACK, HDD_ENUMERIC (NaN). */
int hdd_rotordyn_solve(hdd_rotordyn_plan *p, double omega, hdd_rd_modes *md, hdd_error *err);

/* ---- Unbalance response ---- */

/* An unbalance me (kg m) at a node, at angle phase_deg from x in the rotating frame. */
typedef struct hdd_rd_unbalance {
    size_t node;
    double me;
    double phase_deg;
} hdd_rd_unbalance;

/* Steady response to the unbalance set at speed omega: the forcing
 * f_x = me Omega^2 cos(Omega t + phase), f_y = me Omega^2 sin(Omega t + phase) is
 * Re(F e^{i Omega t}) with F = me Omega^2 e^{i phase} (1, -i); the response is
 * q = Re(X e^{i Omega t}) with (K - Omega^2 M + i Omega (C + Omega G)) X = F (bearings at
 * omega). Xre, Xim: 4 nnodes values (clamped DOFs 0), caller-owned. Allocates nothing.
 * Codes: HDD_EINVAL (bearing table, unbalance on a missing node), HDD_ESINGULAR (the dynamic
 * stiffness is singular: an undamped resonance, or an unsupported rotor at omega = 0). */
int hdd_rotordyn_unbalance(hdd_rotordyn_plan *p, double omega, size_t nu, const hdd_rd_unbalance *u, double *Xre,
                           double *Xim, hdd_error *err);
/* Static deflection under a force set: K(omega) X = F, for forces Fre + i Fim on the full DOFs
 * (clamped entries ignored); X as above. HDD_ESINGULAR when K is singular. */
int hdd_rotordyn_static(hdd_rotordyn_plan *p, double omega, const double *Fre, const double *Fim, double *Xre,
                        double *Xim, hdd_error *err);

/* ---- Campbell diagram: modes over speeds, tracked ---- */

/* Modal assurance criterion |a^H b|^2 / (|a|^2 |b|^2) of two complex vectors of length n. */
double hdd_rotordyn_mac(size_t n, const double *are, const double *aim, const double *bre, const double *bim);

typedef struct hdd_rd_campbell {
    size_t nspeeds;
    hdd_rd_modes *at; /* nspeeds solutions (owned, with their arrays) */
    size_t *branch;   /* nspeeds x nmodes (row k: speed k): the tracked branch of each mode */
    size_t nmodes;    /* columns of branch (the plan's nmodes) */
    size_t nbranches;
    double mac_min; /* the smallest MAC of an accepted match (1: perfect tracking) */
    unsigned char *undecided; /* nspeeds flags: 1 when the step from speed k-1 to k stayed unresolved after
                                 opts.track_refine bisections (its branches there are the last sub-step's
                                 best match, not a decision); undecided[0] = 0 */
    size_t nundecided;        /* how many steps are flagged */
    size_t nrefine;           /* solves at bisection midpoints (not in `at`) */
    hdd_allocator alloc; /* the allocator it and its arrays (those of `at` too) came from (set by the library;
                            read-only) */
} hdd_rd_campbell;

/* Solves at each of the nspeeds speeds (rad/s, increasing) and tracks the modes: mode j at
 * speed k continues the branch of the mode at speed k-1 with the largest MAC (greedy over
 * the MAC matrix, largest first, pairs with MAC >= opts.track_mac and frequencies within a
 * factor opts.track_ratio only). A step the matching does not resolve (opts.track_resolved) is
 * bisected up to opts.track_refine times, the branches connected through the midpoints' modes,
 * and flagged in undecided[] when that does not resolve it either; an unmatched mode
 * starts a new branch (a mode that enters the reported set, such as a whirl mode that was
 * overdamped at the previous speed) and an unmatched branch ends. Codes as
 * hdd_rotordyn_solve, HDD_ENOMEM, HDD_EINTR (cancel, may be NULL, polled per speed). The
 * diagram and its workspace come from err's allocator (the diagram records it). */
int hdd_rotordyn_campbell(hdd_rotordyn_plan *p, const double *omega, size_t nspeeds,
                          const volatile hdd_cancel_flag *cancel, hdd_rd_campbell **out, hdd_error *err);
void hdd_rd_campbell_free(hdd_rd_campbell *c); /* the object and everything it holds; NULL is fine */

/* A critical speed: branch crossing the line wd = h Omega. */
typedef struct hdd_rd_critical {
    size_t branch;
    int whirl;       /* hdd_rd_whirl of the branch at the crossing */
    double harmonic; /* h */
    double omega;    /* rad/s, linear interpolation between the bracketing speeds */
} hdd_rd_critical;

/* Crossings of every branch with each of nh harmonics h (wd - h Omega changes sign between
 * neighbouring speeds). *out (a raw array owned by the caller, from err's allocator: free it
 * with hdd_mem_free(hdd_error_allocator(err), *out)) holds *ncrit entries sorted by speed.
 * HDD_ENOMEM. */
int hdd_rotordyn_criticals(const hdd_rd_campbell *c, const double *h, size_t nh, hdd_rd_critical **out, size_t *ncrit,
                           hdd_error *err);

/* Onset of instability: the lowest speed where a branch's damping ratio falls below
 * -zeta_tol, interpolated linearly to where it crosses zero (the first speed when it is
 * already unstable there). Returns 1 and *omega, *branch when unstable, 0 when stable over
 * the range. */
int hdd_rotordyn_onset(const hdd_rd_campbell *c, double zeta_tol, double *omega, size_t *branch);

/* ---- The `hddyn rotor` job: scenario -> model -> Campbell, criticals, stability,
 * unbalance response -> files. ---- */

/* The scenario keys (docs/rotor.md); sections "disk.NAME" etc. are families. */
extern const hdd_key_spec hdd_rotordyn_keys[];
extern const size_t hdd_rotordyn_nkeys;
/* The built-in scenario: the thesis spindle (examples/rotor/thesis_spindle.ini). */
extern const char *const hdd_rotordyn_default_name;
const char *hdd_rotordyn_default_text(void);

typedef struct hdd_rotordyn_job hdd_rotordyn_job;

/* Reads the scenario from path (NULL: the built-in thesis spindle) with the --set
 * assignments, builds and validates the model. Every error names file and line (HDD_EPARSE).
 * The job records err's allocator: everything it holds, the results of later runs included,
 * comes from it and is freed through it by hdd_rotordyn_job_free; a later call's temporaries
 * come from that call's context. */
int hdd_rotordyn_job_load(const char *path, const char *const *sets, size_t nsets, hdd_rotordyn_job **out,
                          hdd_error *err);
/* The same from a scenario made by hdd_scenario_create_families over hdd_rotordyn_keys. */
int hdd_rotordyn_job_create(const hdd_scenario *sc, hdd_rotordyn_job **out, hdd_error *err);
/* Campbell diagram, critical speeds, onset of instability, unbalance response (the results of
 * an earlier run are dropped first). An unsupported rotor (singular stiffness) is HDD_EPARSE;
 * numerical trouble HDD_ENOCONV, HDD_ESINGULAR, HDD_ENUMERIC; cancel (may be NULL) gives
 * HDD_EINTR. */
int hdd_rotordyn_job_run(hdd_rotordyn_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* campbell.csv, critical_speeds.csv, unbalance.csv (with unbalance), summary.json, plots. */
int hdd_rotordyn_job_write(const hdd_rotordyn_job *job, hdd_outset *os, hdd_error *err);
void hdd_rotordyn_job_print(const hdd_rotordyn_job *job, FILE *f);
const hdd_rotordyn_model *hdd_rotordyn_job_model(const hdd_rotordyn_job *job);
const hdd_rd_campbell *hdd_rotordyn_job_campbell(const hdd_rotordyn_job *job);
const hdd_rd_critical *hdd_rotordyn_job_criticals(const hdd_rotordyn_job *job, size_t *n);
/* 1 and the onset speed (rad/s) when a branch goes unstable in the range, else 0. */
int hdd_rotordyn_job_onset(const hdd_rotordyn_job *job, double *omega);
void hdd_rotordyn_job_free(hdd_rotordyn_job *job);

/* What else the job computed, as a view (pointers owned by the job, valid until it is freed):
 * for programs that read the results without the files. */
typedef struct hdd_rd_results {
    size_t refine;              /* mesh nodes per input-node interval: input node i is mesh node i refine */
    double operating;           /* analysis.operating_rpm in rad/s (-1: not given) */
    double zeta_tol;            /* the stability threshold on the damping ratio */
    int unstable;               /* 1 when a branch goes unstable in the range: */
    double onset;               /*   its onset speed, rad/s */
    size_t onset_branch;        /*   and that branch (0-based) */
    double max_residual;        /* largest eigen-residual over the speeds */
    size_t nresp, ndof;         /* unbalance response: speeds (0 without unbalance), DOFs (4 nnodes) */
    const double *resp_speeds;  /* nresp, rad/s */
    const double *resp_re, *resp_im; /* complex amplitudes, [k ndof + d] for speed k and DOF d, m and rad */
    int torsion;                /* rotor.torsion: the torsional and axial chains were solved: */
    const double *chain_hz[2];  /*   their frequencies (index hdd_rd_chain), nchain values each */
    size_t nchain[2];
} hdd_rd_results;
/* HDD_EINVAL before hdd_rotordyn_job_run succeeded. */
int hdd_rotordyn_job_results(const hdd_rotordyn_job *job, hdd_rd_results *out);

#ifdef __cplusplus
}
#endif
#endif
