/* update.h: finite-element model updating (experimental modal analysis, step four): the
 * uncertain parameters of a deck (a material's E, nu or density, a beam section's dimensions, a
 * shell's thickness, a point mass, a rotary inertia, a spring's stiffness) are changed within
 * bounds until the FE modes match target modes (identified by `hddyn identify`, or another FE
 * set): the paired frequency residuals plus a weighted (1 - MAC) term, in the least-squares
 * sense. Minimised by Levenberg-Marquardt (Gauss-Newton regularised by a damping term; the
 * sensitivities by central finite differences of the eigensolution, with the modes tracked by
 * MAC), or derivative-free by NLopt's BOBYQA. The updated values are written back into the
 * deck's own lines, so the updated deck runs unchanged in `hddyn modal` and CalculiX. The
 * equations are in docs/theory.md section 9.7 (Friswell & Mottershead, Finite Element Model
 * Updating in Structural Dynamics, 1995); user documentation in docs/ema.md.
 */
#ifndef HDDYN_UPDATE_H
#define HDDYN_UPDATE_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/fe.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The target modes (hddyn/ema.h); declared here so that this header does not pull <complex.h>,
 * whose macro I clashes with the field I of fe.h's hdd_fe_rotary_prop. */
typedef struct hdd_mode_set hdd_mode_set;

#define HDD_UPDATE_MAX_PARAMS 64
#define HDD_UPDATE_NAME_MAX 200

typedef enum hdd_update_kind {
    HDD_UPD_E = 0,     /* material.NAME.E */
    HDD_UPD_NU,        /* material.NAME.nu */
    HDD_UPD_DENSITY,   /* material.NAME.density */
    HDD_UPD_BEAM_DIM,  /* beam.ELSET.<dim>: a, b (RECT), r (CIRC), r, t (PIPE), a, b, t1..t4 (BOX); or dim1..dim6 */
    HDD_UPD_THICKNESS, /* shell.ELSET.thickness */
    HDD_UPD_MASS,      /* mass.ELSET (or mass.ELSET.mass) */
    HDD_UPD_ROTARY,    /* rotary.ELSET.I11 .. I23 */
    HDD_UPD_SPRING     /* spring.ELSET.k */
} hdd_update_kind;

/* One uncertain parameter: which value of the model it is, its bounds, and where it sits in the deck. */
typedef struct hdd_update_param {
    char name[HDD_UPDATE_NAME_MAX + 1]; /* as given, without the bounds: "material.ALUMINIUM.E" */
    hdd_update_kind kind;
    size_t item;    /* index into the model's materials, beams, shells, masses, rotary or springs */
    int sub;        /* beam dimension or inertia component (0-based), else 0 */
    double lo, hi;  /* bounds, 0 < lo <= start <= hi (nu: -1 < lo, hi < 0.5) */
    double start;   /* the deck's value */
    hdd_fe_loc loc; /* the deck line holding the value */
    size_t field;   /* its field on that line (0-based) */
} hdd_update_param;

/* Parses "NAME" or "NAME=LO:HI" (bounds in the parameter's unit; without them the start value
 * divided and multiplied by bound_factor, nu excepted: (-1, 0.5) intersected) against the model,
 * and fills *p. Errors, HDD_EPARSE with a message that names the parameter and lists what the deck
 * has ("no *MATERIAL named STEL; the deck has STEEL"): an unknown kind, set, material or
 * dimension; bounds that are not numbers, are not increasing, exclude the deck's value or leave the
 * physical range; a value defined by no deck line (a model built in memory). */
int hdd_update_param_parse(const hdd_fe_model *m, const char *spec, double bound_factor, hdd_update_param *p,
                           hdd_error *err);
/* The parameter's current value in m, and setting it (no checks: bounds are the caller's). */
double hdd_update_param_get(const hdd_fe_model *m, const hdd_update_param *p);
void hdd_update_param_set(hdd_fe_model *m, const hdd_update_param *p, double v);

typedef enum hdd_update_method {
    HDD_UPDATE_LM = 0, /* Levenberg-Marquardt on finite-difference sensitivities */
    HDD_UPDATE_BOBYQA  /* NLopt's BOBYQA: derivative-free, bounded (Powell 2009) */
} hdd_update_method;

typedef struct hdd_update_options {
    hdd_update_method method;
    double mac_weight;     /* w in r = [(f - f_t) / f_t; sqrt(w) (1 - MAC)]; default 0.1 (0: frequencies only) */
    double min_mac;        /* target and FE modes pair when their MAC is at least this; default 0.5 */
    double regularisation; /* alpha: rows sqrt(alpha) (p / p0 - 1) added (Tikhonov, towards the deck's values); 0 */
    size_t max_iter;       /* LM iterations (BOBYQA: 20 (n + 1) x this evaluations); default 100 */
    double xtol;           /* stop when no relative parameter change exceeds this; default 1e-10 */
    double ftol;           /* stop when an accepted step lowers the cost by less than ftol (relative); 1e-10 */
    double fd_step;        /* relative finite-difference step for the sensitivities; default 1e-5 */
    size_t fe_modes;       /* FE modes computed per solve; 0 (default): targets + 6, at least 10 */
    hdd_fe_options fe;     /* the eigensolver's options (nmodes is set from fe_modes) */
} hdd_update_options;

void hdd_update_options_default(hdd_update_options *o);

/* The pairing and residuals at one parameter point. */
typedef struct hdd_update_state {
    double *p;       /* nparam values */
    double *f_fe;    /* npairs: frequency of each pair's FE mode, Hz */
    size_t *fe_mode; /* npairs: the FE mode (0-based among the modes computed) */
    double *mac;     /* npairs: MAC with the target (NAN when the target has no shapes) */
    double cost;     /* sum of squared residuals */
    double freq_rms; /* rms of the relative frequency residuals */
    double *sens;    /* sens[i + npairs * j]: (p_j / f_i) d f_i / d p_j of pair i (normalised) */
} hdd_update_state;

typedef struct hdd_update_result {
    size_t nparam, npairs;
    size_t *target_mode; /* npairs: target mode (0-based) of each pair, ascending */
    double *f_target;    /* npairs */
    int shapes;          /* 1 when the MAC term is used (the target has shapes on >= 2 FE DOFs) */
    size_t ncommon;      /* target DOFs matched to FE DOFs */
    hdd_update_state start, final;
    size_t iterations, evaluations; /* LM steps (BOBYQA: 0) and eigensolutions */
    double *history;                /* (iterations + 1) x (1 + nparam): cost then the parameters, per iterate */
    int at_bound;                   /* number of parameters on a bound at the end */
    char stop[160];                 /* why the iteration stopped */
    char method[64];
    hdd_allocator alloc; /* the allocator its arrays (the states' too) came from (set by the library; read-only) */
} hdd_update_result;

/* Updates m (its parameters are left at the final values) against the target modes (the result and
 * the temporaries from err's allocator). Pairs at the
 * start: by MAC (hdd_correlate, down to min_mac) when the target has shapes at two or more DOFs
 * of the model's nodes, else target mode k with the k-th elastic FE mode; during the iteration
 * each pair follows its FE mode by MAC to the previous iterate. Codes: HDD_EINVAL (options, no
 * parameter, more than HDD_UPDATE_MAX_PARAMS), HDD_EPARSE when no target mode pairs (err names
 * the target's source `target_name` and line 1), HDD_ENOCONV (max_iter reached without meeting a
 * stopping test: the message gives the cost reached), the codes of hdd_fe_modal, HDD_ESOLVER
 * (NLopt), HDD_ENOMEM. */
int hdd_update_run(hdd_fe_model *m, const hdd_mode_set *target, const char *target_name, const hdd_update_param *p,
                   size_t np, const hdd_update_options *o, hdd_update_result **out, hdd_error *err);
void hdd_update_result_free(hdd_update_result *r);

/* Writes the deck `path` (which m was read from) to f with every parameter's field replaced by its
 * value in m (shortest round-trip digits), every other byte kept. HDD_EPARSE when a parameter's
 * line lies in an *INCLUDE'd file (the message names it), HDD_EIO when the deck cannot be read. */
int hdd_update_write_deck(FILE *f, const char *path, const hdd_fe_model *m, const hdd_update_param *p, size_t np,
                          hdd_error *err);

/* ---- the `hddyn update` job ---- */
extern const hdd_key_spec hdd_update_keys[];
extern const size_t hdd_update_nkeys;

typedef struct hdd_update_job hdd_update_job;
/* Reads the deck, the target (modes.csv or a `hddyn modal` directory) and the parameters: the
 * `specs` (command-line --param values, may be empty) and the update.params key. Errors name the
 * file and line, the key, or the parameter. */
int hdd_update_job_create(const hdd_scenario *sc, const char *deck, const char *target, const char *const *specs,
                          size_t nspecs, hdd_update_job **out, hdd_error *err);
/* Runs the update (hdd_update_run). cancel (caller-owned, may be NULL: never) is polled before the
 * start and by every eigensolution: nonzero stops the run with HDD_EINTR and no result
 * (hdd_update_job_write: HDD_EINVAL, as before a run). */
int hdd_update_job_run(hdd_update_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* updated.inp, parameters.csv, sensitivity.csv, pairs.csv, history.csv, frequencies.png, summary.json */
int hdd_update_job_write(const hdd_update_job *job, hdd_outset *os, hdd_error *err);
const hdd_update_result *hdd_update_job_result(const hdd_update_job *job);
/* The parameters (*n of them) with their bounds and start values, owned by the job. */
const hdd_update_param *hdd_update_job_params(const hdd_update_job *job, size_t *n);
/* The updated deck (updated.inp: the deck with every parameter's final value) on f. After run;
 * the codes of hdd_update_write_deck, HDD_EINVAL before run. */
int hdd_update_job_write_deck(const hdd_update_job *job, FILE *f, hdd_error *err);
void hdd_update_job_print(const hdd_update_job *job, FILE *f);
void hdd_update_job_free(hdd_update_job *job);

#ifdef __cplusplus
}
#endif
#endif
