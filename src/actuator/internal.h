/* internal.h: shared internals of the actuator module: the plan and workspace layouts, the
 * recorder every method writes its output steps and events through, and the field with the
 * seek position held fixed (integrators hold S constant within a step, seeks fall on step
 * boundaries). */
#ifndef HDDYN_ACTUATOR_INTERNAL_H
#define HDDYN_ACTUATOR_INTERNAL_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "hddyn/actuator.h"
#include "hddyn/io.h"

/* The hdd_actuator_options members that keys of hdd_actuator_key_table set (keys.c): their
 * defaults are the table's (hdd_actuator_options_default) and the scenario's reader takes them
 * in one call. */
extern const hdd_key_bind act_option_binds[];
extern const size_t act_noption_binds;

#define HDD_TWO_PI 6.283185307179586476925286766559

/* Taylor terms for the in-step event search: with rho h <= HDD_ACT_RHO_H (rho the largest
 * eigenvalue modulus of any regime), the remainder (rho h)^K / K! is far below roundoff. */
#define HDD_ACT_TAYLOR 28
#define HDD_ACT_RHO_H 0.5
/* length of the series coefficient arrays of exact.c: a multiple of 4 >= HDD_ACT_TAYLOR + 2 */
#define HDD_ACT_NP ((HDD_ACT_TAYLOR + 5) / 4 * 4)

/* Taylor terms n (4 <= n <= cap) for the remainder (rate h)^n / n! to fall below 1e-22
 * (roundoff with a margin of 1e6 for the non-normal growth of the scaled terms), x = rate h:
 * the criterion of the plan (all regimes) and of act_exact_prepare (each regime). */
static inline int act_taylor_terms(double x, int cap)
{
    double term = 1.0;
    int n = 0;
    while (n < cap && term > 1e-22) term *= x / (double)(++n);
    return n < 4 ? 4 : n;
}

/* Eigen-analysis of one linear regime (eig.c): eigenvalues per revolution, damping ratios
 * (NAN for the zero eigenvalues of the neutral drift), and the least damped mode. */
typedef struct act_regime_eig {
    double re[4], im[4], damping[4];
    double rho;           /* largest |lambda|, 1/rev */
    double least_damping; /* least damping ratio over the nonzero eigenvalues (NAN if none); < 0: unstable */
    double least_freq_hz; /* natural frequency of that mode */
    double least_re;      /* its real part, 1/rev: the mode grows by exp(least_re) per revolution */
} act_regime_eig;
int act_regime_eig_A(const double A[16], double rpm, act_regime_eig *out, hdd_error *err);

/* Propagators of one regime over the sub-step h (exact) and output step dt (thesis). */
typedef struct act_regime_prop {
    hdd_actuator_regime reg;
    double Phi[16];   /* exp(A h) */
    double Gsc[8];    /* 4x2: harmonic response, z(h) += Gsc (sin th, cos th) at the step start */
    double Gam[16];   /* int_0^h exp(A s) ds */
} act_regime_prop;

struct hdd_actuator_plan {
    hdd_actuator_params p;
    hdd_actuator_options o;
    size_t nsteps;        /* output steps of a full run */
    size_t steps_per_rev; /* 1 / dt */
    size_t seek_steps;    /* output steps between seeks; 0: one seek at tau 0 */
    size_t nseeks;
    size_t msub;          /* exact: sub-steps per output step */
    double h;             /* exact: sub-step, revolutions */
    double rho;           /* largest eigenvalue modulus over the regimes, 1/rev */
    double rho_s[3];      /* linear contact: that of each regime (index side + 1) */
    act_regime_eig eig[3]; /* each regime's eigen-analysis (index side + 1); hertz: side 0 only */
    int have_eig[3];       /* 1 where eig[] holds one (hertz contact sides have no linear matrix) */
    int taylor_terms;     /* exact: Taylor terms with remainder (rate h)^n / n! <= 1e-22 */
    act_regime_prop prop[3];       /* exact: index side + 1, over h */
    act_regime_prop prop_dt[3];    /* thesis only: over dt */
    /* exact with R > 0 (act_exact_prepare, exact.c): the velocities over the sub-step from rows
     * of the augmented system: with w = (z, sin th, cos th, 1, S) and M its matrix in regime
     * q = side + 1, (z[1], z[3])(t + x h) = sum_k x^k (rv[q][k][.][0] w, rv[q][k][.][1] w),
     * rv[q][k] = (e2, e4)^T (M h)^k / k!, k <= nq[q] (the terms for rho_s[q]: <= taylor_terms) */
    double rv[3][HDD_ACT_TAYLOR + 1][8][2];
    int nq[3];
    double hk[HDD_ACT_NP];         /* h / k (0 at k = 0) */
    double cosc[HDD_ACT_NP], sinc[HDD_ACT_NP]; /* cos, sin of 2 pi h x as coefficients of x^k */
    act_regime_prop jump; /* R = 0 reference (exact): contact regime over jump_T = jump_steps dt */
    int reference_run;    /* the R = 0 reference of a plan, exact method: reference.c runs it */
    size_t jump_steps;    /* 0: no jump (every step is taken) */
    double jump_T;
    double *trig;         /* (sin, cos) of 2 pi tau + phi at every sub-step of one revolution */
    size_t ntrig;
    hdd_actuator_plan *ref; /* R = 0 companion for eh_amplification (or NULL) */
    int ref_unbounded;      /* its contact regime is unstable: it is not run (no eh_amplification) */
    hdd_allocator alloc;    /* the creating context's: trig and the plan itself (and ref's) */
};

/* Recorder: metric accumulators and output storage. */
typedef struct act_recorder act_recorder;
struct act_recorder {
    const hdd_actuator_plan *plan;
    /* the run's result as hdd_actuator_work_result gives it: the summary and the counts are kept
     * here as the run records them; its array views are the arrays below (set by work_create) */
    hdd_actuator_result res;
    double *history;
    size_t cap_history;         /* res.nhistory rows */
    hdd_actuator_event *events; /* res.nevents stored */
    double *samples;
    size_t cap_samples;   /* res.nsamples rows */
    double *settling;     /* res.nseeks values */
    double *last_exceed;  /* per seek */
    double *ring; size_t nring; /* E_h over the last revolution */
    size_t i_steady;      /* first output step index in the steady window */
    double tau_steady;
    size_t steps_total; /* output steps of this run */
    size_t steady_steps, steady_contact, onsets_steady;
    size_t events_this_step;
    size_t i0;            /* global index of this run's first output step */
    size_t cap_seeks;
    size_t k_seek, next_seek_i, slot; /* settling counters */
    /* growth test: peaks of max(|Y_p|, |E_h|) over the whole revolutions after output step
     * g_first (the window's, at least the run's last three; (size_t)-1: too short a run) */
    size_t g_first, g_left;
    double g_cur, g_prev, g_start; /* this revolution's peak, the last one's, the first of the rise */
    size_t g_rises, g_nrev;        /* revolutions the peak rose in a row at the end; revolutions seen */
};

struct hdd_actuator_work {
    const hdd_actuator_plan *plan;
    act_recorder rec; /* rec.res: the result of the last execute */
    hdd_actuator_work *ref;
    void *cvode;          /* cvode method: solver state (cvode.c) */
    hdd_allocator alloc;  /* the creating context's: every array of rec, cvode, ref and w itself */
};

/* Field with S held fixed and (sin, cos) of the runout phase given. */
void act_field_s(const hdd_actuator_params *p, int side, double S, double sn, double cs, const double z[4],
                 double dz[4]);

/* Seek level S of the output step that starts at step index i (seeks on step boundaries). */
static inline double act_seek_level(const hdd_actuator_plan *pl, size_t i)
{
    if (pl->seek_steps == 0) return pl->p.step;
    return pl->p.step * (double)(i / pl->seek_steps + 1);
}

/* Gam (f0 + S fs) of a regime over its step: the constant-forcing term of the exact step at
 * seek level S (exact.c's set_seek, reference.c). */
static inline void act_gamma_b(const act_regime_prop *rp, double S, double gb[4])
{
    double b[4];
    for (int i = 0; i < 4; i++) b[i] = rp->reg.f0[i] + S * rp->reg.fs[i];
    for (int i = 0; i < 4; i++) {
        double v = 0;
        for (int k = 0; k < 4; k++) v += rp->Gam[i + 4 * k] * b[k];
        gb[i] = v;
    }
}

/* Recorder API (record.c; the per-step call is inline: it runs at every output step). */
void act_rec_rev_end(act_recorder *r); /* the growth test's end of a revolution */
void act_rec_begin(act_recorder *r, size_t i0, double tau0, size_t nsteps);
/* A contact transition. Returns 0, or HDD_ENOCONV when the per-step chattering bound is exceeded. */
int act_rec_event(act_recorder *r, double tau, hdd_actuator_event_kind kind, int side, double v, const double z[4],
                  hdd_error *err);
/* Output step i (0 = initial state) at tau with state z, side, seek level S and sin(2 pi tau + phi). */
__attribute__((always_inline)) static inline void act_rec_step(act_recorder *r, size_t i, double tau,
                                                               const double z[4], int side, double S, double sn)
{
    const hdd_actuator_plan *pl = r->plan;
    const double Yp = z[0] + pl->p.nd.L2 * z[2];
    const double Eh = S + sn - (pl->p.nd.L1 * z[2] - z[0]);
    if (r->history) {
        double *row = r->history + (size_t)HDD_ACTUATOR_HIST_COLS * i;
        row[0] = tau;
        row[1] = Yp;
        row[2] = Eh;
        memcpy(row + 3, z, 4 * sizeof *z); /* z1 .. z4 */
        row[7] = (double)side;
        r->res.nhistory = i + 1;
    }
    if (i >= r->i_steady) {
        if (fabs(Yp) > r->res.summary.max_abs_Yp) r->res.summary.max_abs_Yp = fabs(Yp);
        if (fabs(Eh) > r->res.summary.max_abs_Eh) r->res.summary.max_abs_Eh = fabs(Eh);
        r->steady_steps++;
        r->steady_contact += side != 0;
    }
    if (r->samples && i >= pl->o.sample_offset && (i - pl->o.sample_offset) % pl->o.sample_every == 0 &&
        r->res.nsamples < r->cap_samples) {
        double *row = r->samples + (size_t)HDD_ACTUATOR_SAMPLE_COLS * r->res.nsamples++;
        row[0] = tau;
        memcpy(row + 1, z, 4 * sizeof *z);
        row[5] = (double)side;
    }
    /* settling: |E_h(tau) - E_h(tau - 1)| against the ring of the last revolution */
    /* counters instead of divisions: this runs at every output step */
    if (i == r->next_seek_i) {
        if (i > 0 && r->k_seek + 1 < r->cap_seeks) r->k_seek++;
        r->next_seek_i = pl->seek_steps ? i + pl->seek_steps : (size_t)-1;
    }
    const size_t slot = r->slot;
    if (i < r->nring || fabs(Eh - r->ring[slot]) > pl->o.settle_tol) r->last_exceed[r->k_seek] = tau;
    r->ring[slot] = Eh;
    r->slot = slot + 1 == r->nring ? 0 : slot + 1;
    if (r->events_this_step > r->res.summary.max_events_in_step)
        r->res.summary.max_events_in_step = r->events_this_step;
    r->events_this_step = 0;
    if (i > r->g_first) {
        const double a = fmax(fabs(Yp), fabs(Eh));
        if (a > r->g_cur) r->g_cur = a;
        if (--r->g_left == 0) act_rec_rev_end(r);
    }
}
void act_rec_finish(act_recorder *r, double ref_max_eh);

/* Methods (one file each). Each runs nsteps output steps from (tau0, z0). */
int act_run_exact(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                  size_t nsteps, const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err);
int act_run_fixed(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                  size_t nsteps, const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err);
int act_cvode_create(const hdd_actuator_plan *pl, void **out, hdd_error *err);
void act_cvode_free(void *cv);
int act_run_cvode(const hdd_actuator_plan *pl, void *cv, act_recorder *r, size_t i0, double tau0,
                  const double z0[4], size_t nsteps, const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err);

/* The R = 0 reference run of a plan with reference_run set (reference.c): the rows before
 * the steady window in one jump (jump_steps), then the rest stepped. Sets r->res.summary.max_abs_Eh
 * (steady window) only: nothing else of the recorder is meaningful afterwards. */
int act_run_reference(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                      const volatile hdd_cancel_flag *cancel, hdd_error *err);

/* Plan-time helpers */
/* exact: the series data of the sub-step (rv, nq, hk, cosc, sinc) from prop[].reg, h, rho_s */
void act_exact_prepare(hdd_actuator_plan *pl);
/* The instability test of docs/theory.md section 3.5 on a finished recorder: 0, or
 * HDD_EUNSTABLE with the reason (the regime, its damping ratio, the growth seen). */
int act_check_bounded(const hdd_actuator_plan *pl, const act_recorder *r, hdd_error *err);

#endif
