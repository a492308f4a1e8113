/* rotor.h: the disk spindle of thesis Chapter 4: n disk stations on a shaft, a whirl
 * (flexural) chain and a torsion chain, eqs. (4.1)-(4.24); natural frequencies and
 * mass-normalised mode shapes (LAPACK dsygvd); critical-speed margins; forced response to
 * disk unbalance and motor-torque fluctuation by modal superposition, eqs. (4.26)-(4.40).
 *
 * Chain convention (docs/theory.md section 0.3): station 1 is tied to ground by segment 1,
 * segment i (i = 2..n) joins stations i-1 and i, and station n is free unless an end
 * stiffness (K9) ties it to ground. Units SI: kg, kg m^2, N/m, N m/rad.
 */
#ifndef HDDYN_ROTOR_H
#define HDDYN_ROTOR_H

#include <stddef.h>

#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HDD_ROTOR_MAX_STATIONS 4096

typedef enum hdd_rotor_chain { HDD_ROTOR_WHIRL = 0, HDD_ROTOR_TORSION = 1 } hdd_rotor_chain;

/* Geometry of Table 4.1: identical disks on a uniform shaft. */
typedef struct hdd_rotor_geometry {
    size_t n;         /* number of disk stations */
    double D;         /* shaft diameter, m */
    double E, G;      /* shaft Young's and shear moduli, Pa */
    double L1, L2;    /* segment 1 length (support to disk 1), other segments, m */
    double R;         /* disk radius, m */
    double t;         /* disk thickness, m */
    double rho;       /* disk density, kg/m^3 */
} hdd_rotor_geometry;

/* The lumped model. Arrays have n entries and are owned by the model. */
typedef struct hdd_rotor_model {
    size_t n;
    double *mass;     /* disk masses (whirl inertia), kg */
    double *inertia;  /* disk polar moments of inertia (torsion), kg m^2 */
    double *k_whirl;  /* k_whirl[0]: ground-station 1; k_whirl[i]: station i-station i+1, N/m */
    double *k_torsion;/* same layout, N m/rad */
    double *z;        /* axial position of each station from the support, m (for plots) */
    double k9_whirl;  /* free-end stiffness to ground at station n, N/m (default 0) */
    double k9_torsion;/* N m/rad */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_rotor_model;

/* Allocates a model of n stations with zeroed arrays, from err's allocator (m->alloc). */
int hdd_rotor_model_create(size_t n, hdd_rotor_model **out, hdd_error *err);
/* Builds the model from geometry (disk m = rho pi R^2 t, I = m R^2 / 2, torsion segment
 * G J / L with J = pi D^4 / 32, whirl segment 12 E I / L^3 with I = pi D^4 / 64). */
int hdd_rotor_model_from_geometry(const hdd_rotor_geometry *g, hdd_rotor_model **out, hdd_error *err);
/* Checks every value is finite and positive (k9 may be 0). */
int hdd_rotor_model_validate(const hdd_rotor_model *m, hdd_error *err);
void hdd_rotor_model_free(hdd_rotor_model *m);

/* Assembles the n x n mass and stiffness matrices (column-major, ld = n) of one chain. */
void hdd_rotor_assemble(const hdd_rotor_model *m, hdd_rotor_chain chain, double *M, double *K);

/* Modes of one chain, ascending. shapes: n x n column-major, column j is mode j,
 * mass-normalised (phi^T M phi = I), sign fixed so the largest component is positive. */
typedef struct hdd_rotor_modes {
    size_t n;
    double *omega;      /* rad/s */
    double *freq_hz;
    double *shapes;
    double residual;    /* max_j |K x_j - w_j^2 M x_j|_inf / (|K|_inf |x_j|_inf) */
    double orth_error;  /* max |phi^T M phi - I| */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_rotor_modes;

/* Solves one chain; *out receives a new result (NULL on failure) from err's allocator, freed
 * with hdd_rotor_modes_free. Codes: HDD_EINVAL (invalid model, message names the field),
 * HDD_ESINGULAR (a chain not restrained, or mass not positive definite), HDD_ELAPACK,
 * HDD_ENOMEM. */
int hdd_rotor_modes_solve(const hdd_rotor_model *m, hdd_rotor_chain chain, hdd_rotor_modes **out, hdd_error *err);
void hdd_rotor_modes_free(hdd_rotor_modes *modes); /* frees the result and its arrays; NULL is fine */

/* Excitation for the forced response. */
typedef struct hdd_rotor_excitation {
    const double *me;        /* unbalance m_i e_i per disk, kg m (n values) */
    const double *phase_deg; /* unbalance phase per disk, degrees (n values) */
    const double *zeta_whirl;   /* modal damping ratio per whirl mode (n values) */
    const double *zeta_torsion; /* per torsion mode (n values) */
    double torque_amp;       /* motor torque fluctuation amplitude at station 1, N m (0-to-peak) */
    double torque_order;     /* torque frequency = order x running speed, when > 0 */
    double torque_freq_hz;   /* fixed torque frequency, used when torque_order <= 0 */
} hdd_rotor_excitation;

/* Steady-state harmonic response at one running speed. Complex amplitudes: the physical
 * response is Im(X e^{i w t}) for forcing Im(F e^{i w t}) (thesis eq. 4.26-4.27), so
 * |X| is the 0-to-peak amplitude and arg X the phase relative to sin(w t). */
typedef struct hdd_rotor_response_point {
    double speed_rpm;
    double whirl_freq_hz, torsion_freq_hz; /* forcing frequencies */
} hdd_rotor_response_point;

/* Plan, workspace, execute (docs/api.md rule 4). The plan holds both chains' modes, matrices
 * and forcing patterns; it is immutable once created, so any number of threads may compute
 * responses from one plan, each with its own workspace (hdd_rotor_work_create; the plan must
 * outlive it). The plan and each workspace come from the allocator of the context they are
 * created with. A response call allocates nothing. Codes of the create functions: HDD_ENOMEM,
 * HDD_EINVAL (a damping ratio, unbalance or torque that is negative or not finite), and those
 * of hdd_rotor_modes_solve. */
typedef struct hdd_rotor_plan hdd_rotor_plan;
typedef struct hdd_rotor_work hdd_rotor_work;

int hdd_rotor_plan_create(const hdd_rotor_model *m, const hdd_rotor_excitation *ex, hdd_rotor_plan **out,
                          hdd_error *err);
void hdd_rotor_plan_free(hdd_rotor_plan *p);
const hdd_rotor_modes *hdd_rotor_plan_modes(const hdd_rotor_plan *p, hdd_rotor_chain chain);
int hdd_rotor_work_create(const hdd_rotor_plan *p, hdd_rotor_work **out, hdd_error *err);
void hdd_rotor_work_free(hdd_rotor_work *w);

/* Response at speed_rpm by modal superposition (eqs. 4.36-4.40), with w a workspace of p.
 * xw_re/xw_im: whirl displacement (m), xt_re/xt_im: torsion angle (rad), n values each
 * (caller-owned). HDD_EINVAL when w was made for another plan's size.
 * HDD_ESINGULAR at an undamped resonance: a modal denominator |w_k^2 - w^2 + 2i zeta_k w_k w|
 * no larger than the uncertainty of the computed w_k^2 (64 n max(residual, eps) w_max^2). */
int hdd_rotor_response_modal(const hdd_rotor_plan *p, hdd_rotor_work *w, double speed_rpm, double *xw_re,
                             double *xw_im, double *xt_re, double *xt_im);
/* The same response by a direct complex solve of (K - w^2 M + i w C) X = F, with C built
 * from the modal damping (C = M Phi diag(2 zeta_k w_k) Phi^T M). For verification.
 * Returns HDD_ESINGULAR when the dynamic stiffness is singular (undamped resonance). */
int hdd_rotor_response_direct(const hdd_rotor_plan *p, hdd_rotor_work *w, double speed_rpm, double *xw_re,
                              double *xw_im, double *xt_re, double *xt_im);

/* Critical-speed check of one frequency against the operating speed. */
typedef struct hdd_rotor_margin {
    double freq_hz;
    double ratio;       /* freq / operating frequency */
    double margin_pct;  /* 100 (freq - f_op) / f_op */
} hdd_rotor_margin;
void hdd_rotor_margin_compute(double freq_hz, double operating_rpm, hdd_rotor_margin *out);

/* ---- The spindle job: scenario keys -> model -> analysis -> output files. ---- */

/* The scenario keys of `hddyn spindle` (documented in docs/spindle.md). */
extern const hdd_key_spec hdd_spindle_keys[];
extern const size_t hdd_spindle_nkeys;

typedef struct hdd_spindle_job hdd_spindle_job;

/* Builds and validates the model and excitation from a scenario; every error names the key's
 * file and line (HDD_EPARSE). Computes nothing yet. The job records err's allocator: all it
 * holds, the results of later runs included, comes from it and is freed through it by
 * hdd_spindle_job_free; a later call's temporaries come from that call's context. */
int hdd_spindle_job_create(const hdd_scenario *sc, hdd_spindle_job **out, hdd_error *err);
/* Solves both chains, the margins and the response over the speed range. cancel (caller-owned,
 * may be NULL: never) is polled before the eigensolution and at each speed of the response:
 * nonzero stops the run with HDD_EINTR. A failed or cancelled run leaves no result
 * (hdd_spindle_job_write: HDD_EINVAL, as before a run). */
int hdd_spindle_job_run(hdd_spindle_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* Writes frequencies.csv, modes_whirl.csv, modes_torsion.csv, response.csv, summary.json and
 * the plots into the output set (committed by the caller). */
int hdd_spindle_job_write(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err);
/* Results, for callers that do not want files. */
const hdd_rotor_model *hdd_spindle_job_model(const hdd_spindle_job *job);
const hdd_rotor_modes *hdd_spindle_job_modes(const hdd_spindle_job *job, hdd_rotor_chain chain);
/* Max relative difference between modal superposition and the direct solve over the speed range. */
double hdd_spindle_job_modal_direct_diff(const hdd_spindle_job *job);
/* Prints a short human summary (frequencies, margins, conclusion 7) to f. */
void hdd_spindle_job_print(const hdd_spindle_job *job, FILE *f);
void hdd_spindle_job_free(hdd_spindle_job *job);

#ifdef __cplusplus
}
#endif
#endif
