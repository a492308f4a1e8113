/* stability.h: stability of the clearance actuator (docs/theory.md section 4).
 *
 * - Linear regimes: eigenvalues of the contact (side +-1) and free-flight (side 0) state
 *   matrices A_s of actuator.h, with natural frequencies and damping ratios.
 * - Periodic steady state under runout: a periodic orbit of period m revolutions found by
 *   shooting (Newton on z -> Phi_m(z) - z), and its Floquet multipliers, the eigenvalues of
 *   the monodromy matrix
 *       M = E_K S_K ... E_2 S_1 E_1,   E_k = exp(A_{s_k} dtau_k),
 *       S  = I + (f+ - f-) n^T / (n^T f-)    (saltation matrix at a transition),
 *   with n = grad Y_p = (1, 0, L2, 0) the normal of the switching surface |Y_p| = R and f-, f+
 *   the vector fields just before and after it (Leine and Nijmeijer, Dynamics and Bifurcations
 *   of Non-Smooth Mechanical Systems, 2004, ch. 7; Aizerman and Gantmakher 1958).
 *
 * Eigenvalues are per revolution (time tau); frequencies in Hz use the disk speed (rpm / 60
 * revolutions per second).
 */
#ifndef HDDYN_STABILITY_H
#define HDDYN_STABILITY_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/actuator.h"
#include "hddyn/core.h"
#include "hddyn/sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_stability_mode {
    double re, im;         /* eigenvalue of A_s, 1/rev */
    double freq_hz;        /* undamped natural frequency |lambda| / (2 pi) * rev/s */
    double damped_freq_hz; /* |im| / (2 pi) * rev/s */
    double damping_ratio;  /* -re / |lambda|; NAN for lambda = 0 (the free-flight drift mode) */
} hdd_stability_mode;

/* The four modes of regime `side` (-1, 0, +1), sorted by natural frequency, descending.
 * Returns 0 or the error of hdd_actuator_regime_get / dgeev. */
int hdd_stability_modes(const hdd_actuator_params *p, int side, hdd_stability_mode m[4], hdd_error *err);

/* Least damping ratio over the modes with lambda != 0 (NAN if none). Negative: unstable. */
double hdd_stability_least_damping(const hdd_stability_mode m[4]);

/* Monodromy (state transition) matrix over [tau0, tau0 + T] of the orbit that starts at z0,
 * given its transitions ev[0..nev) (from hdd_actuator_execute, in time order), as the product
 * of regime exponentials and saltation matrices above. M is column-major 4x4. Returns 0,
 * HDD_ENUMERIC for a grazing transition (n^T f- = 0: the saltation matrix does not exist), or
 * an expm error. */
int hdd_stability_monodromy(const hdd_actuator_params *p, double tau0, const double z0[4], double T,
                            const hdd_actuator_event *ev, size_t nev, double M[16], hdd_error *err);

typedef struct hdd_floquet_opts {
    double transient_revs; /* revolutions from rest before the search (default 60) */
    size_t max_period;     /* longest period tried, revolutions (default 16) */
    double tol;            /* Newton: |Phi_m(z) - z| <= tol (1 + |z|) (default 1e-10) */
    int max_iter;          /* Newton iterations per period (default 30) */
} hdd_floquet_opts;

void hdd_floquet_opts_default(hdd_floquet_opts *o);

typedef struct hdd_floquet_result {
    size_t period_rev;  /* m */
    int detected;       /* 1 when the period was seen in the Poincare samples before Newton */
    double tau0, z0[4]; /* a point of the orbit (tau0 a whole revolution) */
    double monodromy[16];
    double mult_re[4], mult_im[4]; /* Floquet multipliers, by modulus, descending */
    double max_modulus;
    int stable;         /* max_modulus < 1 */
    size_t transitions; /* contact transitions per period */
    int iterations;     /* Newton iterations */
    double residual;    /* |Phi_m(z0) - z0| at the end */
} hdd_floquet_result;

/* Finds the periodic orbit of the scenario (one seek at tau = 0, so that the forcing is
 * 1-periodic after it; seek_interval must be 0: HDD_EINVAL otherwise) and its multipliers.
 * The period m is the smallest with Poincare samples (once per revolution after the
 * transient) repeating to 1e-6; Newton then refines the orbit. When the samples do not repeat
 * (high-frequency impact responses drift slowly across the clearance and are aperiodic),
 * periods 1..4 are tried. The exact method is used whatever o->method says. Returns 0,
 * HDD_ENOCONV (no orbit found), HDD_ENUMERIC (grazing orbit), or the actuator's errors. */
int hdd_stability_floquet(const hdd_actuator_params *p, const hdd_actuator_options *o, const hdd_floquet_opts *fo,
                          hdd_floquet_result *out, hdd_error *err);

/* ---- Maps over scenario keys (plans of hddyn sweep's KEY=SPEC grids) ---- */

/* Least damping ratio of regime `side` at every point of plan p over the base scenario a:
 * least[i] for point i. A point whose parameters are invalid: its error, nothing else. */
int hdd_stability_map(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, int side, double *least, hdd_error *err);

/* What a bifurcation diagram computes and how it runs (hdd_stability_bif_opts_default). */
typedef struct hdd_stability_bif_opts {
    size_t transient_revs; /* whole revolutions from rest before the first sample (default 60) */
    size_t nsamples;       /* Poincare samples per point, at least 1 (default 16) */
    int threads;           /* OpenMP threads (0: default; 1 when the BLAS is not thread-safe, hdd_blas_thread_safe) */
    const volatile hdd_cancel_flag *cancel; /* polled before each point (NULL: never): HDD_EINTR once the
                                             * points in flight finish, the others' samples NAN */
    hdd_sweep_progress_fn progress;         /* (ud, points finished, points) after each point, from one
                                             * thread at a time; NULL: none */
    void *progress_ud;
} hdd_stability_bif_opts;

void hdd_stability_bif_opts_default(hdd_stability_bif_opts *o);

/* Bifurcation diagram: at every point of p, run o->transient_revs revolutions from rest, then
 * take o->nsamples Poincare samples, one per revolution at whole revolutions, of Y_p and E_h:
 * Yp[i * nsamples + k], Eh[...]. status[i] is 0 or the point's failure (its samples NAN); the
 * first failure's message goes to point_err (may be NULL; it keeps its allocator). Returns 0
 * (failed points are results), HDD_EINTR (cancelled) or HDD_EINVAL (a bad option). The points,
 * on every thread, take their memory from p's allocator (hdd_sweep_plan_allocator). */
int hdd_stability_bifurcation(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, const hdd_stability_bif_opts *o,
                              double *Yp, double *Eh, int *status, hdd_error *point_err, hdd_error *err);


/* ---- The stability job (`hddyn stability`): scenario -> modes of both regimes, and the parts
 * asked for: a stability map, the periodic orbit and its Floquet multipliers, a bifurcation
 * diagram, a vibration-type map -> summary.json, CSV files and plots ---- */

typedef enum hdd_stability_part {
    HDD_STABILITY_MODES = 1, /* eigenvalues of both regimes (always computed: the others refer to them) */
    HDD_STABILITY_MAP = 2,   /* least damping ratio of the contact regime over two keys */
    HDD_STABILITY_ORBIT = 4, /* the periodic orbit under runout and its Floquet multipliers */
    HDD_STABILITY_BIFURCATION = 8, /* Poincare samples against one key */
    HDD_STABILITY_VTYPE = 16       /* vibration type over two keys (a sweep of the actuator) */
} hdd_stability_part;
#define HDD_STABILITY_ALL 31u

/* The default grids (hddyn sweep's KEY=SPEC). */
#define HDD_STABILITY_DEF_MAP_X "servo.Omega2=lin:1:40:79"
#define HDD_STABILITY_DEF_MAP_Y "servo.eta2=lin:0:30:61"
#define HDD_STABILITY_DEF_BIF "bearing.R=log:1e-5:1e-1:81"
#define HDD_STABILITY_DEF_VMAP_X "bearing.R=log:1e-5:1e-1:17"
#define HDD_STABILITY_DEF_VMAP_Y "bearing.zeta=lin:0.02:0.3:8"

typedef struct hdd_stability_job_opts {
    unsigned parts; /* hdd_stability_part bits (default HDD_STABILITY_ALL) */
    /* the grids, "KEY=SPEC" with numeric values (lin:, log:, a list of numbers); NULL: the defaults above */
    const char *map_x, *map_y, *bif, *vmap_x, *vmap_y;
    double bif_transient_revs;   /* whole revolutions before the Poincare samples, [0, 1e6] (default 60) */
    size_t bif_samples;          /* samples per point, [1, 1e5] (default 16) */
    double orbit_transient_revs; /* whole revolutions before the orbit search, [1, 1e6] (default 60) */
    size_t orbit_max_period;     /* longest period tried, [1, 256] revolutions (default 16) */
    int threads;                 /* OpenMP threads of the bifurcation and vibration maps (0: default) */
} hdd_stability_job_opts;

void hdd_stability_job_opts_default(hdd_stability_job_opts *o);
/* Parses "modes,map,orbit,bifurcation,vtype" (any of them) into hdd_stability_part bits.
 * HDD_EUSAGE (error file "--parts") for an unknown part. */
int hdd_stability_parts_parse(const char *list, unsigned *parts, hdd_error *err);

typedef struct hdd_stability_job hdd_stability_job;

/* Reads the actuator scenario (file may be NULL: the built-in base; nsets --set overrides) and
 * checks the options and every grid (whether its part is asked for or not) before anything
 * runs. Errors: HDD_EPARSE (file:line, --set, a bad grid), HDD_EUSAGE (a grid that is not
 * numeric), HDD_EINVAL (an option out of its range), HDD_EIO, HDD_ENOMEM. */
int hdd_stability_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_stability_job_opts *o,
                             hdd_stability_job **out, hdd_error *err);
/* The same from the INI text of the actuator scenario (copied; NULL: the built-in base), read
 * as the file `name` for file:line messages (NULL: "<text>"). */
int hdd_stability_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                                  const hdd_stability_job_opts *o, hdd_stability_job **out, hdd_error *err);
/* Computes the modes and the parts asked for. No periodic orbit (HDD_ENOCONV, HDD_ENUMERIC,
 * HDD_ESINGULAR, HDD_EUNSTABLE of hdd_stability_floquet) is an outcome, not a failure: the
 * summary says so (orbit_found false, stable null, or false when the motion grows without
 * bound), hdd_stability_job_orbit returns NULL and the run goes on. Points of a map that fail
 * are recorded (empty cells) and counted in the notes. cancel (may be NULL) is polled per
 * point of the maps and between the parts: HDD_EINTR. progress (may be NULL) is told the
 * points finished of the run's total (the map's, the bifurcation's and the vibration map's
 * points asked for, the orbit as one), from one thread at a time: once before the first part,
 * then at most every 0.2 s, and at the end. Returns 0 or the status of a failure. */
int hdd_stability_job_run(hdd_stability_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                          void *progress_ud, hdd_error *err);
/* Writes modes.csv, summary.json and each part's files (stability_map.csv/.png,
 * bifurcation.csv, bifurcation_Yp.png, bifurcation_Eh.png, vibration_map.csv/.png) into os,
 * which the caller commits. After a run that returned 0; HDD_EINVAL otherwise. */
int hdd_stability_job_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);
/* The human summary (regime frequencies and damping, the orbit) to f. */
void hdd_stability_job_print(const hdd_stability_job *job, FILE *f);

/* Results, owned by the job. The modes of regime `side` (1 contact, 0 free flight), four. */
const hdd_stability_mode *hdd_stability_job_modes(const hdd_stability_job *job, int side);
/* The stability map (NULL before a run that computed it): its plan over the two keys (point i's
 * values: hdd_sweep_plan_value(plan, i, 0 or 1); grid indices: hdd_sweep_plan_grid_index) and
 * *least the least damping ratio of the contact regime at each point, npoints of them. */
const hdd_sweep_plan *hdd_stability_job_map(const hdd_stability_job *job, const double **least);
/* The bifurcation diagram (NULL before a run that computed it): its plan over the one key,
 * *nsamples samples per point, *Yp and *Eh [point * nsamples + k] (NAN for a failed point) and
 * *status per point (0 or the point's failure). */
const hdd_sweep_plan *hdd_stability_job_bifurcation(const hdd_stability_job *job, size_t *nsamples, const double **Yp,
                                                    const double **Eh, const int **status);
/* The vibration-type map (NULL before a run that computed it): its plan over the two keys,
 * *type the vibration type per point (an hdd_actuator_vibration as a double, NAN for a failed
 * point) and *res the actuator run's metrics per point (those of hdd_sweep_actuator_model,
 * whose table *model receives; status per point). */
const hdd_sweep_plan *hdd_stability_job_vibration_map(const hdd_stability_job *job, const double **type,
                                                      const hdd_sweep_results **res, const hdd_sweep_model **model);
/* The orbit and its multipliers, or NULL when none was found or the part was not asked for. */
const hdd_floquet_result *hdd_stability_job_orbit(const hdd_stability_job *job);
/* 1 when the orbit part was asked for and found no periodic orbit (the command's exit 1). */
int hdd_stability_job_orbit_failed(const hdd_stability_job *job);
/* What the caller should report from the run (no orbit and why, failed map points), in
 * order: *notes receives the sentences; returns their number. */
size_t hdd_stability_job_notes(const hdd_stability_job *job, const char *const **notes);
/* The scenario's plausibility warnings. */
size_t hdd_stability_job_warnings(const hdd_stability_job *job, const char *const **w);
/* Frees the job and everything it owns; NULL is allowed. */
void hdd_stability_job_free(hdd_stability_job *job);

#ifdef __cplusplus
}
#endif
#endif
