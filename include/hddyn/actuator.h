/* actuator.h: the rotary actuator with pivot-bearing clearance under servo control
 * (thesis Chapter 2; docs/theory.md sections 0.1 and 3).
 *
 * Model, in the nondimensional time tau = w t / (2 pi) (revolutions) and the state
 * z = (z1, z2, z3, z4) = (y_g/a, dz1/dtau, l theta/a, dz3/dtau):
 *
 *     dz/dtau = A_s z + f_s(tau),     s = contact side: -1 (y_p <= -r), 0 (|y_p| < r), +1 (y_p >= r)
 *
 * with Y_p = z1 + L2 z3 (bearing displacement / a) and E_h = S(tau) + sin(2 pi tau + phi)
 * - (L1 z3 - z1) (head positioning error / a), S(tau) the seek position in units of a.
 * Within one side the system is linear time-invariant with constant and harmonic forcing;
 * it switches side when |Y_p| crosses R. `contact = hertz` replaces the linear contact
 * spring by k_h * penetration^1.5 (only the cvode method integrates it).
 *
 * Usage (FFTW shape): build parameters (hdd_actuator_params_from_scenario, or fill
 * hdd_actuator_params by hand and call hdd_actuator_params_derive), create a plan once per
 * parameter set (all matrix exponentials are computed there), create one workspace per
 * thread, then call hdd_actuator_execute as often as needed. execute never allocates and
 * touches no global state: many threads may execute one plan concurrently, each with its own
 * workspace.
 */
#ifndef HDDYN_ACTUATOR_H
#define HDDYN_ACTUATOR_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Parameters ---------------------------------------------------------------------- */

typedef enum hdd_actuator_contact {
    HDD_ACTUATOR_CONTACT_LINEAR = 0, /* the thesis's spring k and damper c in contact (2.5) */
    HDD_ACTUATOR_CONTACT_HERTZ = 1   /* k_h * penetration^1.5 + c * penetration rate */
} hdd_actuator_contact;

/* Dimensional (SI) form. */
typedef struct hdd_actuator_dim {
    double M;     /* arm mass, kg */
    double J;     /* arm moment of inertia about its centre of mass, kg m^2 */
    double l1;    /* centre of mass to head, m */
    double l2;    /* centre of mass to pivot bearing, m */
    double l3;    /* centre of mass to the servo force's line of action, m */
    double l;     /* reference length for z3 and alpha, m (default l1) */
    double k;     /* bearing contact stiffness, N/m (linear contact) */
    double kh;    /* Hertz contact coefficient, N/m^1.5 (hertz contact; 0 otherwise) */
    double c;     /* bearing damping in contact, N s/m */
    double r;     /* radial clearance, m */
    double K1;    /* servo position gain, N/m */
    double K2;    /* servo velocity gain, N s/m */
    double rpm;   /* disk speed, rev/min (w = 2 pi rpm / 60) */
    double a;     /* track runout amplitude, m */
} hdd_actuator_dim;

/* Nondimensional form, thesis (2.12)-(2.25). */
typedef struct hdd_actuator_nondim {
    double Omega1; /* sqrt(4 pi^2 k / (M w^2)) */
    double Omegah; /* hertz: sqrt(4 pi^2 kh sqrt(a) / (M w^2)); 0 for linear contact */
    double eta1;   /* 2 pi c / (M w) */
    double zeta;   /* c / (2 sqrt(k M)) = eta1 / (2 Omega1) */
    double Omega2; /* sqrt(4 pi^2 K1 / (M w^2)) */
    double eta2;   /* 2 pi K2 / (M w) */
    double R;      /* r / a */
    double alpha;  /* J / (M l^2) */
    double L1, L2, L3; /* l_i / l */
} hdd_actuator_nondim;

/* Which form hdd_actuator_params_derive reads. */
typedef enum hdd_actuator_form {
    HDD_ACTUATOR_FROM_DIM = 0,   /* dim -> nondim */
    HDD_ACTUATOR_FROM_NONDIM = 1 /* nondim -> dim, keeping dim.M, J, l1, l2, l3, l, rpm, a;
                                    nondim.L1..L3 and alpha are recomputed from those */
} hdd_actuator_form;

typedef struct hdd_actuator_params {
    hdd_actuator_dim dim;
    hdd_actuator_nondim nd;
    hdd_actuator_contact contact;
    /* track */
    double step;             /* seek step, units of a (default 10) */
    double seek_interval;    /* revolutions between successive seeks; 0 = one seek at tau 0 */
    double runout_phase_deg; /* phi in the runout a sin(w t + phi), degrees */
} hdd_actuator_params;

/* Fills p with the base configuration of Table 2.1 (R = 1e-2, one seek, linear contact),
 * both forms consistent. */
void hdd_actuator_params_default(hdd_actuator_params *p);

/* Computes the other form from `from` and validates both (positive masses, lengths, speed;
 * k, c, K1, K2, r >= 0; l2 != l3; finite values). Returns 0 or HDD_EINVAL with a message
 * naming the parameter. */
int hdd_actuator_params_derive(hdd_actuator_params *p, hdd_actuator_form from, hdd_error *err);

/* The parameters that govern the motion, in plain numbers (4-5 significant digits), for
 * titles, captions and summaries: "R = 0.01, Omega1 = 9.2, zeta = 0.05, Omega2 = 1.3,
 * eta2 = 0.9" for linear contact; for Hertz contact the contact law and its coefficient
 * instead of the unused linear Omega1 and zeta ("R = 0.01, Hertz contact kh = 1.3e10 N/m^1.5
 * (Omegah = 41.7), eta1 = 0.12, ..."). markup != 0 writes the Greek names in PLplot's escapes
 * (#gW#d1#u) for plot titles. Returns the length (as snprintf); len >= 256 holds every result. */
int hdd_actuator_params_describe(const hdd_actuator_params *p, int markup, char *buf, size_t len);

/* ---- Run options ----------------------------------------------------------------------- */

typedef enum hdd_actuator_method {
    HDD_ACTUATOR_EXACT = 0,  /* per-regime matrix exponential, event location to machine precision */
    HDD_ACTUATOR_THESIS = 1, /* eqs (2.30)-(2.33) as the thesis states them, fixed step */
    HDD_ACTUATOR_RKGILL = 2, /* Runge-Kutta-Gill, fixed step */
    HDD_ACTUATOR_CVODE = 3   /* SUNDIALS CVODE with root finding and re-initialisation */
} hdd_actuator_method;

/* Name ("exact", ...) of a method; parse returns 0 and the method or HDD_EINVAL. */
const char *hdd_actuator_method_name(hdd_actuator_method m);
int hdd_actuator_method_parse(const char *name, hdd_actuator_method *m);

typedef struct hdd_actuator_options {
    hdd_actuator_method method;
    double dt;           /* output step, revolutions (default 1e-3); 1/dt must be an integer */
    double revolutions;  /* run length, revolutions (default 10); a whole number of steps */
    double rtol, atol;   /* cvode tolerances (defaults 1e-10, 1e-12) */
    double steady_revs;  /* steady window = last steady_revs revolutions (default 4) */
    double fundamental_max_amp; /* eh_amplification <= this: fundamental impact (default 1.05) */
    double settle_tol;   /* settling: |E_h(tau) - E_h(tau - 1)| <= settle_tol (default 1e-2) */
    double max_growth;   /* instability test (docs/theory.md 3.5): the run fails with HDD_EUNSTABLE when
                            the peak of max(|Y_p|, |E_h|) rises in each of at least the last two whole
                            revolutions of the window and by more than this factor in all (default 2) */
    int keep_history;    /* 1 (default): keep every output row in the workspace */
    size_t max_events;   /* events stored (later ones are counted, not stored); default 65536 */
    size_t max_events_per_step; /* chattering bound per output step (default 64): more is an
                                   HDD_ENOCONV failure naming tau */
    size_t sample_every; /* > 0: store the state every sample_every output steps (Poincare */
    size_t sample_offset;/*   samples: sample_every = steps per revolution), first at offset */
    int reference;       /* 1 (default): also run R = 0 (exact) for eh_amplification */
    double reference_max_abs_Eh; /* > 0: max |E_h| of the R = 0 reference, known to the caller
                                    (a sweep over R): used instead of running it; 0 (default):
                                    not given */
} hdd_actuator_options;

void hdd_actuator_options_default(hdd_actuator_options *o);

/* Whether a run with (p, o) makes its own R = 0 reference run for eh_amplification (1: o asks
 * for a reference, there is clearance, and o.reference_max_abs_Eh does not give the value),
 * and that run's settings (docs/theory.md 3.7): *pr = *p without the clearance
 * (dim.r = nd.R = 0), *orf = *o with the exact method for linear contact (o's method for hertz
 * contact), no reference of its own, no history, samples or stored events. A plan's reference
 * companion is planned from these, and a sweep keys its cache of references on them. */
int hdd_actuator_reference_settings(const hdd_actuator_params *p, const hdd_actuator_options *o,
                                    hdd_actuator_params *pr, hdd_actuator_options *orf);

/* ---- Scenario binding ------------------------------------------------------------------ */

/* The scenario key table of `hddyn actuator` (sections actuator, bearing, servo, track,
 * solver, metrics, output); `hddyn sweep` can bind any section.key of it. Never NULL. */
const hdd_key_spec *hdd_actuator_keys(size_t *n);
/* The same table as an array, for static initialisers (cli/main.c). */
extern const hdd_key_spec hdd_actuator_key_table[];
extern const size_t hdd_actuator_nkeys;

/* Builds parameters and options from a scenario created over hdd_actuator_keys() (either
 * form of each parameter; the form given wins). Errors name the key's file:line
 * (HDD_EPARSE). `out_history` (may be NULL) receives output.history (1/0). */
int hdd_actuator_params_from_scenario(const hdd_scenario *sc, hdd_actuator_params *p, hdd_actuator_options *o,
                                      int *out_history, hdd_error *err);

/* ---- Regime matrices --------------------------------------------------------------------- */

/* dz/dtau = A z + f0 + S(tau) fs + sin(2 pi tau + phi) fsin + cos(2 pi tau + phi) fcos
 * in contact side `side` (-1, 0, +1) of the linear contact model. A is column-major 4x4. */
typedef struct hdd_actuator_regime {
    double A[16];
    double f0[4];   /* constant: the clearance offset -delta lambda R Omega1^2 (2.5) */
    double fs[4];   /* multiplies the seek position S (units of a) */
    double fsin[4], fcos[4];
} hdd_actuator_regime;

/* Returns 0, or HDD_EINVAL for a side other than -1, 0, +1. Valid for linear contact; for
 * hertz contact only side 0 is linear (sides +-1 give HDD_EINVAL). */
int hdd_actuator_regime_get(const hdd_actuator_params *p, int side, hdd_actuator_regime *out, hdd_error *err);

/* Damping ratios within this of zero are undamped (neutral), not unstable: far above the rounding
 * of the eigenvalues (about 1e-13 for Table 2.1's regimes), far below any physical damping (a
 * mode at -1e-9 would take some 1e7 revolutions to double). */
#define HDD_ACTUATOR_NEUTRAL_DAMPING 1e-9

/* Eigenvalues (per revolution) of regime `side`'s matrix A and their damping ratios
 * -Re/|lambda|, NAN for the zero eigenvalues of free flight's neutral rigid drift
 * (|lambda| <= 1e-6 max|A_ij|; docs/theory.md 4.3). Unsorted. Returns 0 or the errors of
 * hdd_actuator_regime_get, HDD_ENUMERIC (A not finite), HDD_ELAPACK. */
int hdd_actuator_regime_eig(const hdd_actuator_params *p, int side, double re[4], double im[4], double damping[4],
                            hdd_error *err);

/* Seek position S(tau) in units of a (step, 2 step, ... after each seek). */
double hdd_actuator_seek_position(const hdd_actuator_params *p, double tau);

/* Vector field dz/dtau at (tau, z) evaluated in side `side` (either contact model), for
 * saltation matrices and Floquet analysis. */
void hdd_actuator_field(const hdd_actuator_params *p, int side, double tau, const double z[4], double dz[4]);

/* Contact side the state z belongs to: sign(Y_p) when |Y_p| >= R, else 0; at |Y_p| = R the
 * direction of motion decides. With R = 0 the bearing is always in contact (+1 or -1). */
int hdd_actuator_side_of(const hdd_actuator_params *p, const double z[4]);

/* Y_p and E_h of state z at tau. */
double hdd_actuator_Yp(const hdd_actuator_params *p, const double z[4]);
double hdd_actuator_Eh(const hdd_actuator_params *p, double tau, const double z[4]);

/* ---- Plan / workspace / execute ------------------------------------------------------------ */

typedef struct hdd_actuator_plan hdd_actuator_plan;
typedef struct hdd_actuator_work hdd_actuator_work;

/* Plans a run: validates p and o, computes every per-regime propagator for the output step.
 * p and o are copied. Returns 0, HDD_EINVAL (bad parameter or option, message names it),
 * HDD_ENOMEM, or a numerical failure code. */
int hdd_actuator_plan_create(const hdd_actuator_params *p, const hdd_actuator_options *o, hdd_actuator_plan **out,
                             hdd_error *err);
/* The same plan (bit for bit), copying from `like` (may be NULL; any plan, only read during
 * the call) whatever does not depend on what differs: the sine table when dt, the sub-step
 * and the runout phase agree, and each regime's propagators when its matrices agree (a sweep
 * of bearing.R or of the servo gains recomputes only what the swept key changes). */
int hdd_actuator_plan_create_like(const hdd_actuator_params *p, const hdd_actuator_options *o,
                                  const hdd_actuator_plan *like, hdd_actuator_plan **out, hdd_error *err);
void hdd_actuator_plan_free(hdd_actuator_plan *plan);
const hdd_actuator_params *hdd_actuator_plan_params(const hdd_actuator_plan *plan);
const hdd_actuator_options *hdd_actuator_plan_options(const hdd_actuator_plan *plan);
/* Output steps of a full run (excluding the initial row) and steps per revolution. */
size_t hdd_actuator_plan_steps(const hdd_actuator_plan *plan);
size_t hdd_actuator_plan_steps_per_rev(const hdd_actuator_plan *plan);

/* Allocates everything one run needs (history if kept, events, samples, solver memory). */
int hdd_actuator_work_create(const hdd_actuator_plan *plan, hdd_actuator_work **out, hdd_error *err);
void hdd_actuator_work_free(hdd_actuator_work *w);

/* Optional start state; NULL in execute means rest at tau = 0 (z = 0). */
typedef struct hdd_actuator_start {
    double tau0; /* must be a whole number of output steps */
    double z[4];
} hdd_actuator_start;

/* Runs the plan into w: revolutions from start->tau0. Allocates nothing. `cancel` (may be
 * NULL) is polled; nonzero stops the run with HDD_EINTR. Returns 0, HDD_ENOCONV (chattering
 * beyond max_events_per_step, or cvode failure), HDD_ENUMERIC, HDD_EINTR, or HDD_EUNSTABLE: the
 * motion grows without bound (docs/theory.md 3.5; the message names the regime and its damping
 * ratio, and the result is not valid). */
int hdd_actuator_execute(const hdd_actuator_plan *plan, hdd_actuator_work *w, const hdd_actuator_start *start,
                         const volatile hdd_cancel_flag *cancel, hdd_error *err);

/* docs/theory.md section 3.5 */
typedef enum hdd_actuator_vibration {
    HDD_ACTUATOR_SINUSOIDAL = 0,            /* touches and never separates in the steady window */
    HDD_ACTUATOR_FUNDAMENTAL_IMPACT = 1,    /* separates; eh_amplification <= fundamental_max_amp, or at
                                               most 2 impacts per revolution (the runout's rhythm) */
    HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT = 2, /* separates; more than 2 impacts per revolution and a
                                               larger head positioning error */
    HDD_ACTUATOR_NO_CONTACT = 3             /* never in contact in the steady window: the arm floats */
} hdd_actuator_vibration;
#define HDD_ACTUATOR_NVIBRATION 4
const char *hdd_actuator_vibration_name(hdd_actuator_vibration v); /* "sinusoidal", ... */

/* Summary metrics; steady-window quantities over the last steady_revs revolutions. */
typedef struct hdd_actuator_summary {
    double max_abs_Yp, max_abs_Eh;  /* steady window */
    double impacts_per_rev;         /* contact onsets per revolution, steady window */
    double contact_fraction;        /* fraction of output steps in contact, steady window */
    double ref_max_abs_Eh;          /* same scenario with R = 0 (NAN if options.reference = 0) */
    double eh_amplification;        /* max_abs_Eh / ref_max_abs_Eh (NAN if no reference) */
    hdd_actuator_vibration vibration_type;
    size_t events;                  /* contact transitions in the whole run (stored or not) */
    size_t onsets;                  /* contact onsets in the whole run */
    size_t separations_steady;      /* separations in the steady window */
    size_t max_events_in_step;      /* most transitions found inside one output step */
    size_t grazings;                /* crossing pairs found inside one step (touch and turn back) */
    int reference_unbounded;        /* 1: the R = 0 reference grows without bound (its contact regime is
                                       unstable), so there is no ref_max_abs_Eh nor eh_amplification */
} hdd_actuator_summary;

typedef enum hdd_actuator_event_kind {
    HDD_ACTUATOR_ONSET = 1,      /* contact begins: |Y_p| reaches R from inside */
    HDD_ACTUATOR_SEPARATION = 0  /* contact ends */
} hdd_actuator_event_kind;

typedef struct hdd_actuator_event {
    double tau;               /* revolutions */
    hdd_actuator_event_kind kind;
    int side;                 /* -1 or +1: which side of the clearance */
    double impact_velocity;   /* dY_p/dtau at the event (units of a per revolution) */
    double z[4];              /* state at the event */
} hdd_actuator_event;

/* History rows: HDD_ACTUATOR_HIST_COLS doubles each, columns tau,Yp,Eh,z1,z2,z3,z4,contact. */
#define HDD_ACTUATOR_HIST_COLS 8
/* Sample rows: tau, z1, z2, z3, z4, contact. */
#define HDD_ACTUATOR_SAMPLE_COLS 6

typedef struct hdd_actuator_result {
    hdd_actuator_summary summary;
    const double *history;  size_t nhistory;   /* rows (0 when keep_history = 0) */
    const hdd_actuator_event *events; size_t nevents; /* stored events (<= summary.events) */
    const double *samples;  size_t nsamples;   /* sample rows */
    const double *settling_rev; size_t nseeks; /* per seek: revolutions to settle, NAN = did not */
    double z_final[4];      /* state at the end of the run */
    double tau_final;
} hdd_actuator_result;

/* Classification (docs/theory.md 3.5) from a summary's steady-window fields
 * (separations_steady, contact_fraction, max_abs_Eh) and the R = 0 reference's max |E_h|
 * (NAN or <= 0: unknown): sets s->ref_max_abs_Eh, s->eh_amplification and s->vibration_type
 * exactly as execute does. */
void hdd_actuator_classify(const hdd_actuator_options *o, double ref_max_abs_Eh, hdd_actuator_summary *s);

/* The result of the last execute on w that returned 0 (owned by w, valid until the next execute or free). */
const hdd_actuator_result *hdd_actuator_work_result(const hdd_actuator_work *w);

/* ---- Writers ---------------------------------------------------------------------------- */

/* history.csv: header `tau,Yp,Eh,z1,z2,z3,z4,contact`, one row per output step, reals by
 * hdd_fmt_real (io.h: shortest text that reads back; a million rows take about 0.5 s). */
int hdd_actuator_write_history(FILE *f, const hdd_actuator_result *r, hdd_error *err);
/* events.csv: `tau,kind,side,impact_velocity,z1,z2,z3,z4` (kind onset|separation). */
int hdd_actuator_write_events(FILE *f, const hdd_actuator_result *r, hdd_error *err);
/* summary.json: metrics, classification, settling per seek, method, options, every parameter in
 * dimensional and nondimensional form, and `warnings`: the nwarnings sentences given (for example
 * the scenario's plausibility warnings, hdd_scenario_warnings; may be NULL when 0) followed by the
 * run's own (events not all stored, an unbounded R = 0 reference). NaN is written as null. */
int hdd_actuator_write_summary(FILE *f, const hdd_actuator_plan *plan, const hdd_actuator_result *r,
                               const char *const *warnings, size_t nwarnings, hdd_error *err);

/* Writes history.csv (if history), events.csv, summary.json and (if plots) Yp.png and Eh.png
 * (Y_p and E_h against tau, captioned with the parameters) into the output set. */
int hdd_actuator_write_outputs(hdd_outset *os, const hdd_actuator_plan *plan, const hdd_actuator_result *r,
                               int history, int plots, const char *const *warnings, size_t nwarnings, hdd_error *err);


/* ---- The actuator job (`hddyn actuator`): scenario -> parameters, options, plan -> the run
 * -> history.csv, events.csv, summary.json, plots ---- */
typedef struct hdd_actuator_job hdd_actuator_job;

/* Builds parameters and options from the scenario (the keys of hdd_actuator_key_table;
 * output.history and output.plots say what write writes), records its plausibility warnings
 * (for summary.json), and makes the plan and workspace. Errors name the key's file and line
 * (HDD_EPARSE, also for a run larger than the plan's limits, named at solver.revolutions),
 * HDD_ENOMEM. Computes nothing yet; sc may be freed afterwards. */
int hdd_actuator_job_create(const hdd_scenario *sc, hdd_actuator_job **out, hdd_error *err);
/* Runs the propagation (hdd_actuator_execute). cancel (may be NULL) is polled: HDD_EINTR.
 * Returns 0 or the execute's failure (HDD_EUNSTABLE, HDD_ENUMERIC, ...). */
int hdd_actuator_job_run(hdd_actuator_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* Writes history.csv (output.history), events.csv, summary.json (with the warnings) and
 * Yp.png, Eh.png (output.plots) into os, which the caller commits. After a run that returned 0;
 * HDD_EINVAL otherwise. */
int hdd_actuator_job_write(const hdd_actuator_job *job, hdd_outset *os, hdd_error *err);
/* The human summary (method, parameters, steady-window metrics, classification) to f. */
void hdd_actuator_job_print(const hdd_actuator_job *job, FILE *f);
/* What the run found that the user must know (an unbounded R = 0 reference, events.csv holding
 * fewer transitions than the run had): *notes receives the sentences; returns their number. */
size_t hdd_actuator_job_notes(const hdd_actuator_job *job, const char *const **notes);
/* The inputs and the result, owned by the job (the result after a run that returned 0, else NULL). */
const hdd_actuator_params *hdd_actuator_job_params(const hdd_actuator_job *job);
const hdd_actuator_options *hdd_actuator_job_options(const hdd_actuator_job *job);
const hdd_actuator_plan *hdd_actuator_job_plan(const hdd_actuator_job *job);
const hdd_actuator_result *hdd_actuator_job_result(const hdd_actuator_job *job);
/* Frees the job and everything it owns; NULL is allowed. */
void hdd_actuator_job_free(hdd_actuator_job *job);

#ifdef __cplusplus
}
#endif
#endif
