/* ema.h: experimental modal analysis, step two: modal parameters from FRFs.
 *
 * Poles by the polyreference least-squares complex frequency-domain estimator (pLSCF,
 * "PolyMAX": Guillaume, Verboven, Vanlanduit, Van der Auweraer & Peeters, IMAC 2003; Peeters,
 * Van der Auweraer, Guillaume & Leuridan, Shock and Vibration 11, 2004) over a range of model
 * orders, with the numerator coefficients eliminated from the normal equations (the reduced
 * equations of the papers) and the orders nested through one Cholesky factor (docs/theory.md
 * 9.4); a stabilisation diagram; automatic selection of the physical poles by clustering over
 * the orders, or bands / frequencies given by hand; mode shapes and residues by least-squares
 * frequency-domain fitting (LSFD) with lower and upper residuals; complex or real (normal)
 * modes, mass-normalised from a driving point when the FRFs hold one. User documentation in
 * docs/ema.md.
 */
#ifndef HDDYN_EMA_H
#define HDDYN_EMA_H

#ifndef __cplusplus
#include <complex.h> /* for the sources; the prototypes use C99 double _Complex */
#endif
#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/frf.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HDD_EMA_MAX_ORDER 400

typedef struct hdd_ema_options {
    size_t order_min, order_max, order_step; /* model orders n (n m poles each, m references); 4, 40, 1 */
    double fmin_hz, fmax_hz;                 /* band fitted (default the FRFs' whole band: 0, HUGE_VAL) */
    /* stabilisation, against the nearest pole of the previous order: */
    double tol_freq;    /* |df| / f; default 0.01 */
    double tol_damp;    /* |dzeta| / zeta; default 0.05 */
    double tol_vec;     /* 1 - MAC of the participation vectors; default 0.02 */
    double max_damping; /* physical poles have 0 < zeta <= this; default 0.3 */
    /* automatic selection: */
    double cluster_tol;  /* stable poles closer than this relative frequency gap join a cluster; 0.003 */
    double min_fraction; /* a cluster is a mode when its poles come from at least this fraction
                            of the orders computed; default 0.3 */
    /* manual selection (either, or none for automatic): */
    const double *bands_hz; /* nbands pairs (lo, hi): the largest cluster in each band */
    size_t nbands;
    const double *poles_hz; /* npoles frequencies: the largest cluster nearest to each */
    size_t npoles;
    int real_modes;     /* 1: normal modes (purely imaginary residues); default 0: complex */
    int residuals;      /* lower and upper residual terms in LSFD; default 1 */
    int line_weighting; /* pLSCF equations weighted per line by 1 / mean |H|^2 (for errors proportional
                           to the FRF, as at constant coherence); default 0: uniform */
    double exp_tau_s;   /* exponential window to correct for (Re lambda += 1/tau); <= 0: none */
    const volatile hdd_cancel_flag *cancel; /* polled per model order and before LSFD (NULL: never):
                                               nonzero stops hdd_ema_identify with HDD_EINTR, no result */
} hdd_ema_options;

void hdd_ema_options_default(hdd_ema_options *o);

/* One pole of the stabilisation diagram. */
typedef enum hdd_ema_stab_label {
    HDD_EMA_NEW = 0,   /* not stable against the previous order */
    HDD_EMA_FREQ,      /* stable in frequency */
    HDD_EMA_FREQ_DAMP, /* frequency and damping */
    HDD_EMA_FREQ_VEC,  /* frequency and participation vector */
    HDD_EMA_STABLE     /* frequency, damping and participation */
} hdd_ema_stab_label;

typedef struct hdd_ema_pole {
    size_t order;
    double _Complex lambda;   /* rad/s, as fitted (before the exponential-window correction) */
    double freq_hz, damping; /* |lambda| / 2 pi and -Re lambda / |lambda|, corrected */
    hdd_ema_stab_label label;
    int physical; /* 0 < zeta <= max_damping */
    long cluster; /* selected cluster (mode index) it belongs to, or -1 */
} hdd_ema_pole;

typedef struct hdd_ema_result {
    /* stabilisation diagram */
    size_t npoles, nref;
    hdd_ema_pole *poles;
    double _Complex *participation; /* participation[m * p + j]: pole p, reference j (unit norm) */
    size_t norders;
    size_t rank_deficient; /* orders whose reduced equations were rank deficient (solved min-norm) */
    /* identified modes */
    size_t nmodes, ndof;
    double *freq_hz, *damping; /* corrected for the exponential window */
    double _Complex *lambda;    /* corrected */
    double _Complex *shape;     /* shape[d + ndof * k]: mode k at response DOF d */
    size_t *cluster_size;      /* poles in each mode's cluster */
    int mass_normalised;       /* 1: scaled from a driving point, R = phi phi^T / (2 i w_d) */
    double _Complex *residue;   /* residue[o + ndof * (j + nref * k)] */
    double *lower, *upper;     /* residual terms [o + ndof * j] (real) */
    /* synthesis: */
    size_t nf;                          /* lines in the band fitted */
    double *freq_fit_hz;                /* nf */
    double _Complex *H_synth;            /* H_synth[k + nf * (o + ndof * j)] on freq_fit_hz */
    double *frac;                       /* per FRF [o + ndof * j]: frequency response assurance criterion */
    double *rel_error;                  /* per FRF: |H_s - H_m| / |H_m| (2-norms over the band) */
    size_t line0;                       /* index of the first fitted line in the FRF set */
    double seconds_poles, seconds_lsfd; /* CPU time (for the benchmark) */
    hdd_allocator alloc;                /* the allocator its arrays came from (set by the library; read-only) */
} hdd_ema_result;

/* Identifies the modes of frf (the result and the temporaries from err's allocator). Errors:
 * HDD_EINVAL (options: orders, tolerances, bands), HDD_EPARSE-class HDD_ELIMIT when the highest
 * order exceeds the data (more coefficients than spectral lines: the message says how many lines
 * the band holds), HDD_ESINGULAR (normal equations or LSFD singular), HDD_ENOCONV (no physical
 * pole found, or a manual band without one: the message names it), HDD_ELAPACK. */
int hdd_ema_identify(const hdd_frf_set *frf, const hdd_ema_options *o, hdd_ema_result **out, hdd_error *err);
void hdd_ema_result_free(hdd_ema_result *r);

/* Synthesises the receptance FRF sum_k [R_k / (i w - l_k) + conj(R_k) / (i w - conj l_k)] of modes
 * with residues R_k (for a chosen response and reference) at nf frequencies. */
void hdd_ema_synthesise(size_t nmodes, const double _Complex *lambda, const double _Complex *res, size_t res_stride,
                        double lower, double upper, const double *freq_hz, size_t nf, double _Complex *H);

/* ---- the `hddyn identify` job ---- */
extern const hdd_key_spec hdd_identify_keys[];
extern const size_t hdd_identify_nkeys;

typedef struct hdd_identify_job hdd_identify_job;
/* Reads the FRFs (frf.csv or UFF 58) and the options; errors name the file and line or the key. */
int hdd_identify_job_create(const hdd_scenario *sc, const char *frf_path, hdd_identify_job **out, hdd_error *err);
/* The same on FRFs held in memory (hdd_frf_job_result, or a set a program filled in; frf.h):
 * frf is not copied and must outlive the job; name stands for the data in
 * messages and summary.json. */
int hdd_identify_job_create_set(const hdd_scenario *sc, const hdd_frf_set *frf, const char *name,
                                hdd_identify_job **out, hdd_error *err);
/* The FRFs the job fits (valid until the job is freed). */
const hdd_frf_set *hdd_identify_job_frf(const hdd_identify_job *job);
/* Fits the FRFs (hdd_ema_identify). cancel (caller-owned, may be NULL: never) is polled per model
 * order and before LSFD: nonzero stops the run with HDD_EINTR and no result
 * (hdd_identify_job_write: HDD_EINVAL, as before a run). */
int hdd_identify_job_run(hdd_identify_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* modes.csv, stabilisation.csv, stabilisation.png, synthesis.png, summary.json */
int hdd_identify_job_write(const hdd_identify_job *job, hdd_outset *os, hdd_error *err);
const hdd_ema_result *hdd_identify_job_result(const hdd_identify_job *job);
void hdd_identify_job_print(const hdd_identify_job *job, FILE *f);
void hdd_identify_job_free(hdd_identify_job *job);

/* modes.csv: mode,freq_hz,damping_ratio, then <dof>_re,<dof>_im per response DOF. */
int hdd_ema_write_modes_csv(FILE *f, const hdd_ema_result *r, const hdd_frf_set *frf);

/* ---- correlation of two mode sets (`hddyn correlate`) ---- */

/* A set of modes at DOFs: identified (modes.csv) or computed (a `hddyn modal` output directory). */
typedef struct hdd_mode_set {
    size_t nmodes, ndof;
    double *freq_hz;
    hdd_dof *dof;          /* ndof */
    double _Complex *shape; /* shape[d + ndof * k] */
    hdd_allocator alloc;    /* the allocator its arrays came from (set by the library; read-only; all zero, the
                               default, in a set a program fills in itself with hdd_mem_*(NULL, ...)) */
} hdd_mode_set;

/* Reads modes.csv (mode,freq_hz[,damping_ratio], then <dof>_re,<dof>_im or <dof> columns) or, when
 * path is a directory, the mode_shapes.csv of `hddyn modal` (node translations and rotations as
 * DOFs node+ux..rz); the set from err's allocator. Errors name the file and line: HDD_EPARSE. */
int hdd_mode_set_read(const char *path, hdd_mode_set **out, hdd_error *err);
void hdd_mode_set_free(hdd_mode_set *s);

typedef struct hdd_correlation {
    size_t na, nb, ndof; /* modes of A and B, DOFs in common */
    hdd_dof *dof;        /* the common DOFs (A's labels) */
    double *mac;         /* mac[i + na * j]: MAC of A's mode i and B's mode j on the common DOFs */
    size_t npairs;
    size_t *pa, *pb;                  /* pairs (0-based), each A and B mode at most once, in A's order */
    double *pair_mac, *freq_diff_pct; /* 100 (f_b - f_a) / f_a */
    double *comac;                    /* per common DOF, over the pairs */
    hdd_allocator alloc;              /* the allocator its arrays came from (set by the library; read-only) */
} hdd_correlation;

/* MAC matrix on the DOFs of A that B also has (same node and axis; an opposite sense flips B's
 * component), pairs chosen greedily by decreasing MAC down to min_mac, COMAC over the pairs.
 * b == NULL gives A's auto-MAC. The correlation comes from err's allocator. Errors: HDD_EINVAL
 * (fewer than 2 common DOFs: the message says how many), HDD_ENOMEM. */
int hdd_correlate(const hdd_mode_set *a, const hdd_mode_set *b, double min_mac, hdd_correlation **out, hdd_error *err);
/* The same with A's DOFs taken at other nodes of B: a_node[i] (A's ndof values) is the B node that
 * A's DOF i is compared with (hdd_correlate_nearest); NULL: A's own nodes. The labels of c->dof
 * stay A's. cancel (may be NULL: never) is polled per mode of B in the MAC matrix and per pair
 * chosen: nonzero stops it with HDD_EINTR and no correlation. */
int hdd_correlate_map(const hdd_mode_set *a, const long *a_node, const hdd_mode_set *b, double min_mac,
                      const volatile hdd_cancel_flag *cancel, hdd_correlation **out, hdd_error *err);
void hdd_correlation_free(hdd_correlation *c);

/* Node coordinates: node,x_m,y_m,z_m (the nodes.csv of hddyn modal, or a test's geometry). */
typedef struct hdd_node_table {
    size_t n;
    long *id;
    double *x; /* x[3 q + k] */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_node_table;
/* The table from err's allocator. Errors with file and line: HDD_EPARSE (header, fields, numbers, a node twice,
 * no nodes), HDD_EIO. */
int hdd_node_table_read(const char *path, hdd_node_table **out, hdd_error *err);
void hdd_node_table_free(hdd_node_table *t);
/* DOF matching by nearest coordinates: for each of A's DOFs, b_node[i] is the node of B's DOFs
 * nearest to A's node (ta, tb: the coordinates of A's and B's nodes, in the same axes and unit) and
 * dist[i] its distance; the direction is kept. Errors, HDD_EPARSE naming ta_name or tb_name: a node
 * without coordinates; a distance over max_dist (max_dist < 0: no limit). */
int hdd_correlate_nearest(const hdd_mode_set *a, const hdd_node_table *ta, const char *ta_name,
                          const hdd_mode_set *b, const hdd_node_table *tb, const char *tb_name, double max_dist,
                          long *b_node, double *dist, hdd_error *err);

extern const hdd_key_spec hdd_correlate_keys[];
extern const size_t hdd_correlate_nkeys;
typedef struct hdd_correlate_job hdd_correlate_job;
/* path_b NULL: the auto-MAC of A. */
int hdd_correlate_job_create(const hdd_scenario *sc, const char *path_a, const char *path_b, hdd_correlate_job **out,
                             hdd_error *err);
/* MAC, pairs and COMAC (hdd_correlate_map). cancel (caller-owned, may be NULL: never) is polled per
 * mode of B and per pair: nonzero stops the run with HDD_EINTR and no result
 * (hdd_correlate_job_write: HDD_EINVAL, as before a run). */
int hdd_correlate_job_run(hdd_correlate_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* mac.csv (a_mode,b_mode,mac), pairs.csv, comac.csv, mac.png, summary.json */
int hdd_correlate_job_write(const hdd_correlate_job *job, hdd_outset *os, hdd_error *err);
const hdd_correlation *hdd_correlate_job_result(const hdd_correlate_job *job);
/* The mode sets correlated: A (b = 0) and B (b = 1; NULL for an auto-MAC), owned by the job. */
const hdd_mode_set *hdd_correlate_job_modes(const hdd_correlate_job *job, int b);
void hdd_correlate_job_print(const hdd_correlate_job *job, FILE *f);
void hdd_correlate_job_free(hdd_correlate_job *job);

#ifdef __cplusplus
}
#endif
#endif
