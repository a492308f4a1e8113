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

/* Bifurcation diagram: at every point of p, run transient_revs revolutions from rest, then
 * take nsamples Poincare samples, one per revolution at whole revolutions, of Y_p and E_h:
 * Yp[i * nsamples + k], Eh[...]. status[i] is 0 or the point's failure (its samples NAN); the
 * first failure's message goes to point_err (may be NULL). OpenMP threads (0: default; 1 when
 * the BLAS is not thread-safe, hdd_blas_thread_safe). */
int hdd_stability_bifurcation(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, size_t transient_revs,
                              size_t nsamples, int threads, double *Yp, double *Eh, int *status, hdd_error *point_err,
                              hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
