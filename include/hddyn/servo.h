/* servo.h: the sampled-data head-positioning servo (track following) and its position-error
 * budget, after the IEEJ/NSS HDD benchmark (Ver. 3.1, 2007) and the thesis's actuator.
 *
 * The loop, per PES sample n (period Ts = 60 / (rpm x sectors)):
 *
 *     pes[n] = y(n Ts) + rro[n] + flutter[n] + noise[n]         (all at the output)
 *     v      = slow chain(-pes[n])                             (blocks at Ts)
 *     for j = 0 .. m-1 (the plant-input period Tu = Ts / m):
 *         w = fast chain(v)        (blocks at Tu; v is held over the m sub-steps)
 *         u[n m + j] = loopgain x (w + force[n m + j])
 *         plant: one period Tu with the input delayed by Td
 *
 * Every controller block has direct feedthrough; there is no computation delay beyond Td.
 *
 * The three objects of this header are plain descriptions (caller-visible structs, SI units
 * unless a field says otherwise); the other servo modules build on them:
 *   - hdd_servo_plant: the modal table (a rigid-body mode and N resonances, input gain,
 *     input delay, perturbation tables giving a family of models) and a pluggable kind
 *     (hdd_servo_plant_ops) that steps the plant over one input period. The modal kind is
 *     here (src/servo/plant.c); the pivot with clearance lives in servo_pivot.h.
 *   - hdd_servo_controller: a chain of discrete SISO blocks, each a small state space (and,
 *     when it was given as one, its transfer function in z^-1), each tagged with its rate.
 *   - hdd_servo_dist: the disturbances (RRO, force, flutter, sensor noise).
 * The frequency-domain module (servo_loop.h) forms the exact lifted loop from the same
 * objects the simulation runs (hdd_servo_dplant, the blocks' state spaces).
 *
 * Output units: the plant's output is in "position units" (pos_unit: track or m); every
 * position-valued input (RRO, flutter, noise) is in the same unit; results are converted to
 * metres and % of the track pitch with the pitch.
 */
#ifndef HDDYN_SERVO_H
#define HDDYN_SERVO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/expm.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HDD_SERVO_MAX_MODES 256
#define HDD_SERVO_MAX_BLOCKS 64
#define HDD_SERVO_MAX_ORDER 32       /* states of one controller block */
#define HDD_SERVO_MAX_MULTIRATE 16   /* m */
#define HDD_SERVO_MAX_DELAY_PERIODS 16 /* whole input periods Tu of the input delay */

typedef enum hdd_servo_pos_unit { HDD_SERVO_UNIT_TRACK = 0, HDD_SERVO_UNIT_M = 1 } hdd_servo_pos_unit;

/* ---------------------------------------------------------------------------------------
 * Plant
 * ------------------------------------------------------------------------------------- */

/* One mode of the modal plant: q'' + 2 zeta w q' + w^2 q = kp gain u(t - Td), y = sum q.
 * freq_hz = 0 is a rigid-body mode (1/s^2). */
typedef struct hdd_servo_mode {
    double freq_hz;
    double zeta;
    double gain; /* modal gain g_i, sign included (output units per input unit, times kp) */
} hdd_servo_mode;

/* The modal table with its perturbations. The family of models is the product
 *     loop gains x dF rows x dZ rows x dG rows
 * enumerated with the loop gain slowest and the dG row fastest:
 *     case c = ((ig nf + iF) nz + iZ) ng + iG,
 * which is the benchmark's evperf order for 5 dF rows, 1 dZ row, 2 dG rows and loop gains
 * (1, 1.1, 0.9): case 10 (gain - 1) + model, model 2k-1 = (dF k, dG 1), 2k = (dF k, dG 2).
 * Perturbations multiply: f = f0 (1 + dF), zeta = zeta0 (1 + dZ), g = g0 (1 + dG) (fractions,
 * not %). Row r of a table is table[r * nmodes + i]. */
typedef struct hdd_servo_modal {
    size_t nmodes;
    hdd_servo_mode *modes; /* nominal table, nmodes entries */
    double kp;             /* input gain: output units per (s^2 x input unit) */
    double delay_s;        /* input delay Td >= 0 */
    size_t nf, nz, ng;     /* rows of the tables (>= 1; a single row of zeros: no perturbation) */
    double *dF, *dZ, *dG;  /* nf x nmodes, nz x nmodes, ng x nmodes, row-major as above */
    size_t ngains;         /* loop-gain perturbations (>= 1) */
    double *loopgain;      /* multipliers of the plant input, e.g. 1, 1.1, 0.9 */
    hdd_allocator alloc;   /* the allocator its arrays came from (set by the library when it builds
                              the table; a caller that builds one allocates through it; read-only) */
} hdd_servo_modal;

/* One member of the family: the perturbed modes (caller-owned array of nmodes) and its gain. */
typedef struct hdd_servo_case {
    size_t index;               /* c */
    size_t iF, iZ, iG, igain;   /* its rows */
    size_t model;               /* 1-based model number within one loop gain ((iF nz + iZ) ng + iG + 1) */
    double loopgain;
} hdd_servo_case;

typedef struct hdd_servo_plant hdd_servo_plant;

/* A plant kind: how one member of the family is stepped in time. The simulation loop owns
 * the integer part of the input delay (a ring of past inputs) and calls step() once per input
 * period Tu. Over that period the plant's input is u0 for the first `tau` seconds and u1 for
 * the remaining Tu - tau (tau = the fractional part of the delay, fixed at creation; u0 is the
 * older input). step writes the plant output (position units) at the end of the period and
 * must not allocate. */
typedef struct hdd_servo_plant_ops {
    const char *name; /* "modal", "pivot" */
    /* Creates the stepping state of case `icase` for input period tu and split tau (0 <= tau < tu).
     * Zero initial state. Returns 0 or a negative status. */
    int (*create)(const hdd_servo_plant *p, size_t icase, double tu, double tau, void **state, hdd_error *err);
    /* Zero state again (for another run of the same case). */
    void (*reset)(void *state);
    /* One period. 0, or a negative status with the detail in err (e.g. a contact search failed). */
    int (*step)(void *state, double u0, double u1, double *y, hdd_error *err);
    /* Linear kinds only (NULL otherwise): the state dimension and the state vector itself, so
     * that the loop can form its one-sample transition matrix (closed-loop poles) by stepping
     * basis vectors through step(). */
    size_t (*nstate)(const void *state);
    double *(*state_vector)(void *state);
    double (*output)(const void *state); /* the output of the current state */
    void (*destroy)(void *state);
} hdd_servo_plant_ops;

struct hdd_servo_plant {
    const hdd_servo_plant_ops *ops; /* &hdd_servo_modal_ops for the modal kind */
    hdd_servo_modal modal;          /* the modal table (for the pivot kind: the arm's flexible modes) */
    hdd_servo_pos_unit unit;        /* unit of the output */
    const void *kind_data;          /* kind-specific description (not owned), NULL for modal */
    int linear;                     /* 1 if the kind is linear (superposition holds) */
};

extern const hdd_servo_plant_ops hdd_servo_modal_ops;

/* Number of members of the family (ngains nf nz ng). */
size_t hdd_servo_family_size(const hdd_servo_modal *m);
/* Member c: fills *cs and (if modes != NULL) the nmodes perturbed modes. HDD_EINVAL if c is out of range. */
int hdd_servo_family_case(const hdd_servo_modal *m, size_t c, hdd_servo_case *cs, hdd_servo_mode *modes);

/* Checks the modal table: 1 <= nmodes <= HDD_SERVO_MAX_MODES, finite f >= 0, 0 <= zeta, zeta > 0 unless f = 0,
 * kp > 0 finite, 0 <= delay, every perturbed frequency >= 0 and damping >= 0, gains finite. HDD_EINVAL. */
int hdd_servo_modal_validate(const hdd_servo_modal *m, hdd_error *err);
/* Frees the arrays of a modal table (not the struct) through m->alloc; zeroes it. */
void hdd_servo_modal_clear(hdd_servo_modal *m);

/* The exact discretisation of one case of the modal plant at input period tu with zero-order
 * hold and input delay Td = d tu + tau (d whole periods, 0 <= tau < tu). Per mode i, state
 * x_i = (q_i, q_i'):
 *     x_i[k+1] = Phi_i x_i[k] + G1_i u[k-d-1] + G0_i u[k-d],     y[k] = sum_i q_i[k]
 *     Phi_i = exp(A_i tu),  G0_i = int_0^{tu-tau} exp(A_i s) ds b_i,
 *     G1_i = exp(A_i (tu - tau)) int_0^{tau} exp(A_i s) ds b_i,
 * A_i = [0 1; -w_i^2 -2 zeta_i w_i], b_i = (0, kp g_i) (the loop gain is NOT included: it is a
 * gain of the loop, hdd_servo_case.loopgain). Block-diagonal: a step costs O(N). */
typedef struct hdd_servo_dplant {
    size_t nmodes;
    double tu;         /* input period, s */
    size_t delay_int;  /* d */
    double tau;        /* fractional part of the delay, s (0 <= tau < tu) */
    double *phi;       /* 4 per mode, column-major 2x2: phi[4 i + r + 2 c] */
    double *g0, *g1;   /* 2 per mode */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_servo_dplant;

/* One mode's Phi = exp(A t) (2x2 column-major) and G = int_0^t exp(A s) ds (0, bgain) for
 * A = [0 1; -w^2 -2 zeta w], w = 2 pi freq_hz, computed in balanced coordinates. */
int hdd_servo_mode_expm(hdd_expm_work *w, double freq_hz, double zeta, double bgain, double t, double Phi[4],
                        double G[2], hdd_error *err);

/* Discretises case icase. Returns 0, HDD_EINVAL (bad table, tu <= 0, more than
 * HDD_SERVO_MAX_DELAY_PERIODS whole periods of delay), HDD_ENOMEM, or an expm status. */
int hdd_servo_dplant_create(const hdd_servo_modal *m, size_t icase, double tu, hdd_servo_dplant **out,
                            hdd_error *err);
void hdd_servo_dplant_free(hdd_servo_dplant *dp);

/* ---------------------------------------------------------------------------------------
 * Controller
 * ------------------------------------------------------------------------------------- */

typedef enum hdd_servo_rate { HDD_SERVO_SLOW = 0, HDD_SERVO_FAST = 1 } hdd_servo_rate;

/* One discrete SISO block at its rate (period Ts for SLOW, Ts/m for FAST):
 *     x[k+1] = A x[k] + B e[k],   out[k] = C x[k] + D e[k].
 * A block given as a transfer function num(z^-1)/den(z^-1) (den[0] = 1) is realised in the
 * transposed direct form II (observer canonical form), and keeps num/den (nnum = nden = n + 1);
 * a block given as a state space has nnum = nden = 0. */
typedef struct hdd_servo_block {
    char name[48];        /* "pid", "notch1", "NF_4100", ... */
    hdd_servo_rate rate;
    size_t n;             /* states */
    double *A;            /* n x n column-major */
    double *B, *C;        /* n each */
    double D;
    size_t nnum, nden;
    double *num, *den;    /* coefficients of z^0, z^-1, ... */
} hdd_servo_block;

/* The chain in signal order (error -> plant input): every SLOW block comes before every FAST one. */
typedef struct hdd_servo_controller {
    size_t nblocks;
    hdd_servo_block *blocks;
    unsigned multirate; /* m >= 1: FAST blocks run at Ts/m; with m = 1 FAST equals SLOW */
    hdd_allocator alloc; /* the allocator its blocks came from (set by the library: the first add takes
                            the allocator of its context, later adds grow the chain through it; read-only) */
} hdd_servo_controller;

/* Appends a block from a transfer function in z^-1 (num nb coefficients, den na coefficients,
 * den[0] != 0; both are normalised by den[0]). Copies everything. HDD_EINVAL, HDD_ELIMIT, HDD_ENOMEM. */
int hdd_servo_controller_add_tf(hdd_servo_controller *c, const char *name, hdd_servo_rate rate, const double *num,
                                size_t nb, const double *den, size_t na, hdd_error *err);
/* Appends a block from a state space (A n x n column-major, B, C n, D). Copies. */
int hdd_servo_controller_add_ss(hdd_servo_controller *c, const char *name, hdd_servo_rate rate, size_t n,
                                const double *A, const double *B, const double *C, double D, hdd_error *err);
/* Frees every block (not the struct) through c->alloc; zeroes it. */
void hdd_servo_controller_clear(hdd_servo_controller *c);
/* Checks order (SLOW before FAST), finiteness, and that every block is stable (spectral radius
 * of A below 1, LAPACK dgeev; a pole on the unit circle, as the PID's integrator, is allowed
 * when allow_marginal). HDD_EUNSTABLE names the block and its pole. */
int hdd_servo_controller_validate(const hdd_servo_controller *c, int allow_marginal, hdd_error *err);
/* Frequency response of one block at z = exp(i theta) (theta = 2 pi f T of the block's rate). */
void hdd_servo_block_freqresp(const hdd_servo_block *b, double theta, double *re, double *im);

/* Designs (all return 0 or HDD_EINVAL with a message; T is the block's sampling period):
 * PID with filtered derivative: C(s) = kp + ki/s + kd s/(1 + s/(2 pi fd)), Tustin (bilinear);
 *   num/den 3 coefficients each. fd must be below the Nyquist frequency 1/(2T). */
int hdd_servo_design_pid(double kp, double ki, double kd, double fd_hz, double T, double num[3], double den[3],
                         hdd_error *err);
/* Notch (s^2 + 2 zz w s + w^2)/(s^2 + 2 zp w s + w^2), w = 2 pi f: depth_db (< 0) is the gain at f, so
 * zz = zp 10^(depth/20); width is the pole damping zp. Matched pole-zero (poles and zeros mapped by
 * z = exp(s T), DC gain kept at 1), as the benchmark's notches are. f must be below 1/(2T). */
int hdd_servo_design_notch(double f_hz, double depth_db, double zp, double T, double num[3], double den[3],
                           hdd_error *err);
/* Lead-lag k (1 + s/(2 pi fz)) / (1 + s/(2 pi fp)), matched pole-zero with the DC gain k kept. */
int hdd_servo_design_leadlag(double k, double fz_hz, double fp_hz, double T, double num[2], double den[2],
                             hdd_error *err);
/* Second-order low-pass w^2/(s^2 + 2 zeta w s + w^2), matched pole-zero (two zeros at z = -1, DC gain 1). */
int hdd_servo_design_lowpass(double f_hz, double zeta, double T, double num[3], double den[3], hdd_error *err);
/* The thesis's PD law (eq. 2.6: control torque = -K1 (theta - theta_ref) - K2 theta') digitised at T by the
 * backward difference for the velocity: C(z^-1) = K1 + K2 (1 - z^-1)/T. */
void hdd_servo_design_pd(double k1, double k2, double T, double num[2], double den[2]);

/* ---------------------------------------------------------------------------------------
 * Disturbances
 * ------------------------------------------------------------------------------------- */

/* Lightly damped mode driven by white noise of one-sided PSD 1 per Hz (held over each sample
 * Ts): H(s) = asd 2 zeta w^2 / (s^2 + 2 zeta w s + w^2), |H| ~ asd at f. */
typedef struct hdd_servo_flutter_mode {
    double freq_hz, zeta, asd; /* asd: position units / sqrt(Hz) */
} hdd_servo_flutter_mode;

/* Everything is optional (zero counts / zero amplitudes switch a source off). Position values in
 * the plant's output unit; the force in the controller's output unit (the plant's input). */
typedef struct hdd_servo_dist {
    /* RRO, repeated exactly every revolution: sum_k amp_k sin(2 pi order_k f_rot t + phase_k), plus a
     * per-sector sequence (sectors values, or NULL). The spindle whirl enters as one more harmonic. */
    size_t nharm;
    double *harm_order, *harm_amp, *harm_phase; /* phase in rad */
    double *rro_seq;                            /* sectors values or NULL */
    /* Force disturbance: white noise at Tu with one-sided ASD force_asd (per-sample sigma
     * force_asd / sqrt(2 Tu)), optionally through a shaping filter (transfer function in z^-1 at Tu). */
    double force_asd;
    size_t force_nnum, force_nden;
    double *force_num, *force_den;
    uint64_t force_seed;
    /* Flutter: a sum of independent modes, each driven by its own stream */
    size_t nflutter;
    hdd_servo_flutter_mode *flutter;
    uint64_t flutter_seed;
    /* Sensor noise: white, per-sample sigma, at Ts */
    double noise_sigma;
    uint64_t noise_seed;
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library when it builds the
                            description; a caller that builds one allocates through it; read-only) */
} hdd_servo_dist;

void hdd_servo_dist_clear(hdd_servo_dist *d); /* frees the arrays through d->alloc, zeroes */

/* Standard normal numbers of stream `stream` under `seed`, count n starting at index 0: pair j is
 * Box-Muller on hdd_sweep_uniform2(seed, j, stream) (Philox4x32-10), both outputs used
 * (z[2j] = r cos, z[2j+1] = r sin). Pure: the same (seed, stream, index) always gives the same number. */
void hdd_servo_normals(uint64_t seed, uint64_t stream, double *z, size_t n);

/* ---------------------------------------------------------------------------------------
 * The time simulation and the budget
 * ------------------------------------------------------------------------------------- */

typedef enum hdd_servo_source {
    HDD_SERVO_SRC_RRO = 0,
    HDD_SERVO_SRC_FORCE,
    HDD_SERVO_SRC_FLUTTER,
    HDD_SERVO_SRC_NOISE,
    HDD_SERVO_NSRC
} hdd_servo_source;

const char *hdd_servo_source_name(hdd_servo_source s); /* "rro", "force", "flutter", "noise" */

/* The timing of a run. */
typedef struct hdd_servo_timing {
    double rpm;
    size_t sectors;        /* PES samples per revolution */
    unsigned multirate;    /* m */
    size_t revolutions;    /* simulated */
    double skip_s;         /* transient dropped from the budget (the benchmark: 10 ms) */
} hdd_servo_timing;

double hdd_servo_ts(const hdd_servo_timing *t); /* 60 / (rpm sectors) */

/* The disturbance sequences of one run (shared by every case of the family: the same seeds give
 * the same realisation, as the benchmark's evaluation does). out[n] at Ts (n = revolutions sectors)
 * for RRO, flutter, noise; force at Tu (n m values). Owned by the object. */
typedef struct hdd_servo_dseq {
    size_t n, nu;
    double *src[HDD_SERVO_NSRC]; /* force has nu values, the others n */
    hdd_allocator alloc;         /* the allocator its arrays came from (set by the library; read-only) */
} hdd_servo_dseq;

int hdd_servo_dseq_create(const hdd_servo_dist *d, const hdd_servo_timing *t, hdd_servo_dseq **out, hdd_error *err);
void hdd_servo_dseq_free(hdd_servo_dseq *s);

/* The simulation plan of one case: plant state (through its ops), delay ring, controller states,
 * workspaces. Create once; run many times (allocation-free). */
typedef struct hdd_servo_sim hdd_servo_sim;

int hdd_servo_sim_create(const hdd_servo_plant *p, size_t icase, const hdd_servo_controller *c,
                         const hdd_servo_timing *t, hdd_servo_sim **out, hdd_error *err);
void hdd_servo_sim_free(hdd_servo_sim *s);

/* Runs from zero state over seq->n PES samples. mask: bit s includes source s (all: (1u << HDD_SERVO_NSRC) - 1).
 * pes (n values) required; u (nu values, plant input after the loop gain) and y (n values, plant
 * output at the PES instants) may be NULL. HDD_ENUMERIC when the response stops being finite
 * (a diverging loop), or the plant step's status. Allocates nothing. */
int hdd_servo_sim_run(hdd_servo_sim *s, const hdd_servo_dseq *seq, unsigned mask, double *pes, double *u, double *y,
                      hdd_error *err);
/* Polls *cancel (may be NULL: never) once per revolution of a run: nonzero stops it with HDD_EINTR. */
void hdd_servo_sim_set_cancel(hdd_servo_sim *s, const volatile hdd_cancel_flag *cancel);

/* Closed-loop poles of a linear case at the PES rate: the eigenvalues of the one-sample transition
 * matrix of the whole loop (plant, delay ring, controller), formed column by column by stepping basis
 * vectors through the same code the simulation runs. re/im sized hdd_servo_sim_nstate(). Returns 0,
 * HDD_EINVAL (nonlinear kind), HDD_ELAPACK. *rho = largest modulus. */
size_t hdd_servo_sim_nstate(const hdd_servo_sim *s);
int hdd_servo_sim_poles(hdd_servo_sim *s, double *re, double *im, double *rho, hdd_error *err);

/* The benchmark's budget (PES_PlotTD.m): drop the first `skip` samples, keep rd = floor((n - skip) /
 * sectors) whole revolutions; RPE[k] = mean over revolutions of sector k; NRPE 3 sigma =
 * 3 sqrt(mean_k var_k) with var_k the sample variance (N - 1) of sector k; RPE p-p = max - min of RPE;
 * TPE p-p = max - min of the kept PES; PES 3 sigma = 3 x the standard deviation (N - 1) of the kept PES.
 * In the units of pes. */
typedef struct hdd_servo_budget {
    double rpe_pp, nrpe_3sigma, tpe_pp, pes_3sigma;
    size_t revolutions; /* rd */
} hdd_servo_budget;

/* rpe (sectors values) receives the RPE per sector; may be NULL. HDD_EINVAL if fewer than 2 whole
 * revolutions remain. */
int hdd_servo_budget_compute(const double *pes, size_t n, size_t sectors, size_t skip, double *rpe,
                             hdd_servo_budget *out, hdd_error *err);

/* The budgets of cases 0 .. ncases-1 under the disturbances seq (all sources), on `threads` OpenMP
 * threads (0: OpenMP's default), skip samples dropped: out[i] for case i. No stability check (a
 * diverging case gives HDD_ENUMERIC); returns the lowest failing case's status. */
int hdd_servo_run_cases(const hdd_servo_plant *p, const hdd_servo_controller *c, const hdd_servo_timing *t,
                        const hdd_servo_dseq *seq, size_t ncases, size_t skip, int threads, hdd_servo_budget *out,
                        hdd_error *err);

/* ---------------------------------------------------------------------------------------
 * The servo job (`hddyn servo`): scenario keys -> plant, controller, disturbances -> the
 * family's simulations and budgets -> pes.csv, budget.csv, margins.csv, rpe.csv, spectrum.csv,
 * summary.json, plots.
 * ------------------------------------------------------------------------------------- */

extern const hdd_key_spec hdd_servo_keys[];
extern const size_t hdd_servo_nkeys;

typedef enum hdd_servo_models { HDD_SERVO_MODELS_NOMINAL = 0, HDD_SERVO_MODELS_ALL = 1 } hdd_servo_models;

typedef struct hdd_servo_job hdd_servo_job;

/* Builds and validates plant, controller and disturbances; every error names the key's file:line
 * (HDD_EPARSE). Computes nothing yet. NOMINAL runs case 1 of the family only, ALL every case. */
int hdd_servo_job_create(const hdd_scenario *sc, hdd_servo_models models, hdd_servo_job **out, hdd_error *err);
/* Runs every selected case (OpenMP over cases; threads 0: OpenMP's default). Each case's closed-loop
 * poles are checked before it is simulated: an unstable closed loop is HDD_EUNSTABLE naming the case,
 * the model and the pole (the lowest such case), and no budget. cancel (caller-owned, may be NULL:
 * never) is polled before each case and once per simulated revolution: nonzero stops the run with
 * HDD_EINTR and no result (hdd_servo_job_write: HDD_EINVAL, as before a run). */
int hdd_servo_job_run(hdd_servo_job *job, const volatile hdd_cancel_flag *cancel, int threads, hdd_error *err);
/* Writes the output files into os (committed by the caller). */
int hdd_servo_job_write(const hdd_servo_job *job, hdd_outset *os, hdd_error *err);
/* The table of cases with mean and worst, on f. */
void hdd_servo_job_print(const hdd_servo_job *job, FILE *f);
void hdd_servo_job_free(hdd_servo_job *job);

/* Access for callers that do not want files (valid after create; budgets after run). */
const hdd_servo_plant *hdd_servo_job_plant(const hdd_servo_job *job);
const hdd_servo_controller *hdd_servo_job_controller(const hdd_servo_job *job);
const hdd_servo_timing *hdd_servo_job_timing(const hdd_servo_job *job);
const hdd_servo_dist *hdd_servo_job_dist(const hdd_servo_job *job);
double hdd_servo_job_track_pitch(const hdd_servo_job *job); /* m */
size_t hdd_servo_job_ncases(const hdd_servo_job *job);      /* cases run */
size_t hdd_servo_job_skip(const hdd_servo_job *job);        /* samples dropped before the budget */
/* Budget of the i-th case run (position units) and its case; HDD_EINVAL out of range or before run. */
int hdd_servo_job_budget(const hdd_servo_job *job, size_t i, hdd_servo_case *cs, hdd_servo_budget *b);

/* Everything the job computed for one case (a view: the pointers belong to the job and live
 * until hdd_servo_job_free). */
struct hdd_servo_loop;    /* servo_loop.h */
struct hdd_servo_loop_fr; /* servo_loop.h */
typedef struct hdd_servo_case_view {
    hdd_servo_case cs;
    int stable;                   /* 1 stable, 0 unstable, -1 not determined (nonlinear plant) */
    double rho, pole_re, pole_im; /* the largest closed-loop pole at Ts (stable >= 0) */
    hdd_servo_budget total;       /* all sources, position units */
    int have_parts;               /* 1: part[] holds each source alone (linear plants) */
    hdd_servo_budget part[HDD_SERVO_NSRC];
    const struct hdd_servo_loop *loop;      /* the frequency-domain analysis (servo_loop.h), NULL if none;
                                               the pivot plant: its linear regime in contact */
    const struct hdd_servo_loop *loop_free; /* the pivot plant with clearance: its free regime, else NULL */
} hdd_servo_case_view;
/* Case i of those run (0 .. ncases-1). HDD_EINVAL out of range or before run. */
int hdd_servo_job_case(const hdd_servo_job *job, size_t i, hdd_servo_case_view *out);

/* The time history of the PES case (servo.pes_case), as pes.csv holds it (a view, owned by the job). */
typedef struct hdd_servo_pes_view {
    size_t index;                      /* the PES case's position among the cases run */
    size_t n, nu;                      /* PES samples at Ts; plant-input samples at Tu = Ts / m */
    const double *pes;                 /* n, position units */
    const double *u;                   /* nu, the plant input after the loop gain */
    const double *y;                   /* n, the plant output at the PES instants, position units */
    const double *rpe;                 /* sectors values: RPE of sector k counted from the first kept sample */
    const double *src[HDD_SERVO_NSRC]; /* the disturbances (hdd_servo_dseq: force nu values, the others n) */
    double unit_m;                     /* metres per position unit */
} hdd_servo_pes_view;
/* HDD_EINVAL before run. */
int hdd_servo_job_pes(const hdd_servo_job *job, hdd_servo_pes_view *out);
/* The responses of case i's loop (free_regime 1: the pivot's free regime) on the grid freqresp.csv
 * uses; free *out with hdd_servo_loop_fr_free (servo_loop.h). HDD_EINVAL when the case has no such
 * loop or before run; the codes of hdd_servo_loop_freqresp. */
int hdd_servo_job_freqresp(const hdd_servo_job *job, size_t i, int free_regime, struct hdd_servo_loop_fr **out,
                           hdd_error *err);

/* ---------------------------------------------------------------------------------------
 * The servo as a sweep model (sweep.h, `hddyn sweep` over a servo scenario): a point is the
 * nominal case (case 1) of the servo job of the base scenario plus the point's assignments, run
 * as `hddyn servo FILE --set <base sets> --set <point's keys>` runs it. Metrics: rpe_pp_nm,
 * nrpe_3sigma_nm, total_3sigma_nm (the PES 3 sigma), the same in % of the track pitch
 * (rpe_pp_pct, nrpe_3sigma_pct, total_3sigma_pct), nrpe_3sigma_pred_nm (the NRPE predicted by
 * the Lyapunov equation), gain_margin_db, phase_margin_deg, crossover_hz (the lowest gain
 * crossover), peak_sensitivity_db (for the pivot plant: of the loop in contact) and stable (1).
 * A point whose closed loop is unstable fails with HDD_EUNSTABLE (no numbers); a bad value
 * fails with the job's HDD_EPARSE.
 * ------------------------------------------------------------------------------------- */
struct hdd_sweep_model;
struct hdd_sweep_plan;
typedef struct hdd_servo_sweep hdd_servo_sweep;

/* Reads the base scenario: `file` (NULL: the built-in thesis scenario of `hddyn servo`) and the
 * --set overrides (nsets, copied), and checks that it is a valid servo job. Errors name the
 * file:line or --set (HDD_EPARSE, HDD_EIO), HDD_ENOMEM. */
int hdd_servo_sweep_create(const char *file, const char *const *sets, size_t nsets, hdd_servo_sweep **out,
                           hdd_error *err);
void hdd_servo_sweep_free(hdd_servo_sweep *s); /* accepts NULL */
/* A point runs the nominal case (HDD_SERVO_MODELS_NOMINAL, the default) or every case of the family
 * (HDD_SERVO_MODELS_ALL, as `hddyn servo --models all`): then the metrics are each budget figure's
 * _mean and _worst over the cases (rpe_pp_nm_mean, rpe_pp_nm_worst, nrpe_3sigma_nm_*, total_3sigma_nm_*,
 * the same in %TP, nrpe_3sigma_pred_nm_*), gain_margin_db_worst, phase_margin_deg_worst (the smallest),
 * peak_sensitivity_db_worst (the largest), stable, nrpe_worst_case (1-based), cases; the base text
 * gets a "models=all" line (a resumed sweep must match). Call before the model or the target is used.
 * Returns 0, HDD_EINVAL, HDD_ENOMEM. */
int hdd_servo_sweep_set_models(hdd_servo_sweep *s, hdd_servo_models models, hdd_error *err);
/* The model (owned by s; its workers are thread-safe, one scenario each). */
const struct hdd_sweep_model *hdd_servo_sweep_model(const hdd_servo_sweep *s);
/* The canonical text of the base scenario (one "section.key=value" line per servo key). */
const char *hdd_servo_sweep_base(const hdd_servo_sweep *s);
/* Checks that every point of the plan builds a valid servo job (nothing runs): HDD_EPARSE naming
 * the first bad point, its settings and the job's message. */
int hdd_servo_sweep_check(const hdd_servo_sweep *s, const struct hdd_sweep_plan *p, hdd_error *err);
/* 1 if the INI file at path has a [plant] section (every servo scenario has one; the actuator's
 * scenarios have none), 0 otherwise or when it cannot be read. */
int hdd_servo_sweep_is_servo_file(const char *path);
/* The sweep job's target (sweep.h: hdd_sweep_job_create_target) of this model: the servo's key
 * table, the base text, the point check and the default plots "nrpe_3sigma_nm,rpe_pp_nm"; all
 * owned by s, which must outlive the job. */
struct hdd_sweep_target;
void hdd_servo_sweep_target(const hdd_servo_sweep *s, struct hdd_sweep_target *t);

#ifdef __cplusplus
}
#endif
#endif
