/* sweep.h: parameter studies. A sweep is a plan (which scenario keys take which values at
 * which point), a model (what one point computes: a vector of named metrics), a results
 * table, and an append-only journal that commits every finished point to disk so that an
 * interrupted sweep can be resumed with no point lost or repeated.
 *
 * Plan. Each --param KEY=SPEC adds one parameter:
 *   v1,v2,...        list (numbers, or words for enum keys such as solver.method)
 *   lin:a:b:n        n values from a to b, evenly spaced (n >= 1; n = 1 gives a)
 *   log:a:b:n        n values from a to b, evenly spaced in log (a, b same sign, nonzero)
 *   normal:mean:sd   Monte Carlo: one normal draw per sample (sd >= 0)
 *   uniform:a:b      Monte Carlo: one uniform draw in [a, b) per sample (a < b)
 * A list-valued key (a servo's notch.freq_hz) takes one number per point: the list of that value.
 * Grid parameters (list, lin, log) form their Cartesian product, the first parameter varying
 * slowest. Monte Carlo parameters need `samples`; each grid point then has `samples` points,
 * the sample index varying fastest: point p has grid index p / samples, sample s = p % samples.
 * The draws of sample s depend only on (seed, s, parameter position): the same sample set at
 * every grid point (common random numbers), and the same numbers whatever the threads or
 * ranks. The generator is Philox4x32-10 (Salmon et al., SC'11), a counter-based RNG.
 *
 * Execution (hdd_sweep_run) evaluates a list of point indices with OpenMP threads; every
 * finished point is appended to the journal. Results are stored by point index, so output
 * files written from the table do not depend on the order points finished in.
 *
 * The sweep job (hdd_sweep_job, the `hddyn sweep` command) puts these together: plan, model,
 * the resume policy of an output directory (manifest and journals), the points' distribution
 * over OpenMP threads and, through a communicator (hdd_sweep_comm), over processes, then
 * results.csv and the plots. This library does not link MPI: an MPI communicator comes from
 * the separate libhddyn_mpi (include/hddyn/sweep_mpi.h), or from the caller.
 */
#ifndef HDDYN_SWEEP_H
#define HDDYN_SWEEP_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hddyn/actuator.h"
#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

#define HDD_SWEEP_KEY_MAX 96
#define HDD_SWEEP_MAX_POINTS ((size_t)100000000) /* larger sweeps: HDD_ELIMIT */

typedef enum hdd_sweep_kind {
    HDD_SWEEP_LIST = 0,
    HDD_SWEEP_LIN,
    HDD_SWEEP_LOG,
    HDD_SWEEP_NORMAL,
    HDD_SWEEP_UNIFORM
} hdd_sweep_kind;

/* ---- Counter-based random numbers ---- */

/* Philox4x32-10 block function: out = philox(ctr, key). Pure; thread-safe. */
void hdd_philox4x32_10(const uint32_t ctr[4], const uint32_t key[2], uint32_t out[4]);
/* Two uniform numbers in the open interval (0, 1), 53 random bits each, for counter
 * (c0, c1) under a 64-bit seed. */
void hdd_sweep_uniform2(uint64_t seed, uint64_t c0, uint64_t c1, double u[2]);
/* One standard normal number (Box-Muller on hdd_sweep_uniform2). */
double hdd_sweep_normal(uint64_t seed, uint64_t c0, uint64_t c1);

/* ---- Plan ---- */

typedef struct hdd_sweep_plan hdd_sweep_plan;

/* Creates an empty plan. `specs` (n entries, outliving the plan) is the key table of the
 * scenario the sweep drives: every swept key must be in it, list words must be valid for
 * enum keys, numbers must lie in the key's range; two keys of one form group (bearing.k and
 * bearing.Omega1) cannot both be swept. Returns 0 or HDD_ENOMEM. */
int hdd_sweep_plan_create(const hdd_key_spec *specs, size_t n, hdd_sweep_plan **out, hdd_error *err);
void hdd_sweep_plan_free(hdd_sweep_plan *p);
/* The allocator the plan was created with (recorded; never NULL). What runs the plan's points
 * on threads (hdd_sweep_run, hdd_stability_bifurcation) takes the points' memory from it, so
 * it must be thread-safe when they run with threads > 1. */
const hdd_allocator *hdd_sweep_plan_allocator(const hdd_sweep_plan *p);

/* Adds "KEY=SPEC". HDD_EPARSE (error file "--param") for a malformed spec, an unknown or
 * repeated key, n < 1, a log range through zero, a value outside the key's range. */
int hdd_sweep_plan_add(hdd_sweep_plan *p, const char *arg, hdd_error *err);
/* Sets the Monte Carlo sample count and seed (samples 0: not given). */
void hdd_sweep_plan_set_samples(hdd_sweep_plan *p, size_t samples, uint64_t seed);
/* Validates the whole plan: at least one parameter; Monte Carlo parameters iff samples > 0;
 * the point count fits HDD_SWEEP_MAX_POINTS (HDD_ELIMIT). Call before the queries below. */
int hdd_sweep_plan_finish(hdd_sweep_plan *p, hdd_error *err);

size_t hdd_sweep_plan_npoints(const hdd_sweep_plan *p);
size_t hdd_sweep_plan_nparams(const hdd_sweep_plan *p);
const char *hdd_sweep_plan_key(const hdd_sweep_plan *p, size_t j); /* "bearing.R" */
hdd_sweep_kind hdd_sweep_plan_kind(const hdd_sweep_plan *p, size_t j);
/* Grid parameter j: number of values and value i (NAN for a word of a list). Monte Carlo
 * parameters have no grid values (0). */
size_t hdd_sweep_plan_grid_n(const hdd_sweep_plan *p, size_t j);
double hdd_sweep_plan_grid_value(const hdd_sweep_plan *p, size_t j, size_t i);
/* Numeric value of parameter j at point `index` (NAN for a word). */
double hdd_sweep_plan_value(const hdd_sweep_plan *p, size_t index, size_t j);
/* Text of parameter j at point `index`: the word, or the number in shortest round-trip form
 * (so "KEY=<text>" sets exactly the double the plan computed). */
void hdd_sweep_plan_text(const hdd_sweep_plan *p, size_t index, size_t j, char *buf, size_t len);
/* Grid index of parameter j at point `index` (0 for Monte Carlo parameters). */
size_t hdd_sweep_plan_grid_index(const hdd_sweep_plan *p, size_t index, size_t j);
/* Canonical description of the plan ("param bearing.R=log:1e-05:0.1:5\n..."), for the sweep
 * identity. Owned by the plan. */
const char *hdd_sweep_plan_describe(const hdd_sweep_plan *p);

/* ---- Model: what one point computes ---- */

typedef enum hdd_sweep_metric_kind {
    HDD_METRIC_REAL = 0, /* written in shortest round-trip form */
    HDD_METRIC_INT,      /* an integer held in a double */
    HDD_METRIC_CATEGORY  /* index into `categories`, written as the word */
} hdd_sweep_metric_kind;

typedef struct hdd_sweep_metric {
    const char *name;
    hdd_sweep_metric_kind kind;
    const char *const *categories; /* HDD_METRIC_CATEGORY: names by index */
    size_t ncategories;
} hdd_sweep_metric;

/* A model evaluates points. Workers are created once per thread and reused across points.
 * eval() receives the point's assignments "section.key=value" (nassign of them) and writes
 * the model's nmetrics values; it returns 0, or a negative status for a point that failed
 * (the sweep records the status and goes on). eval() must be reentrant across workers. */
typedef struct hdd_sweep_model {
    const char *name; /* part of the sweep identity, e.g. "actuator" */
    const hdd_sweep_metric *metrics;
    size_t nmetrics;
    void *ctx;
    int (*worker_create)(void *ctx, void **worker, hdd_error *err);
    void (*worker_free)(void *worker);
    int (*eval)(void *worker, const char *const *assign, size_t nassign, double *metrics, hdd_error *err);
} hdd_sweep_model;

/* ---- Results table ---- */

/* A results object: created with hdd_sweep_results_create, freed as a whole (the struct and
 * its arrays) with hdd_sweep_results_free. The fields may be read (and are written by
 * hdd_sweep_run and hdd_sweep_journal_load_dir); the arrays are the object's. */
typedef struct hdd_sweep_results {
    size_t npoints, nmetrics;
    double *metrics;     /* npoints x nmetrics, row-major: metrics[i * nmetrics + k] */
    int *status;         /* per point: 0 ok, negative: the point failed */
    unsigned char *done; /* per point: 1 when evaluated (or loaded from the journal) */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_sweep_results;

/* A table of npoints rows of nmetrics metrics, every point not done (metrics NAN, status 0).
 * Returns 0 or HDD_ENOMEM (*out NULL). */
int hdd_sweep_results_create(size_t npoints, size_t nmetrics, hdd_sweep_results **out, hdd_error *err);
/* Frees the object and its arrays; NULL is allowed. */
void hdd_sweep_results_free(hdd_sweep_results *r);
size_t hdd_sweep_results_count_done(const hdd_sweep_results *r);

/* Writes results.csv: header "point,<keys>,<metrics>,status", one row per point in index
 * order. Every point must be done (HDD_EINVAL otherwise). Failed points have empty metric
 * cells and the status word (hdd_strerror) in the last column; "ok" otherwise. */
int hdd_sweep_write_csv(FILE *f, const hdd_sweep_plan *p, const hdd_sweep_model *m, const hdd_sweep_results *r,
                        hdd_error *err);

/* ---- Journal: crash-safe record of finished points ----
 * DIR/journal.<tag> holds a header (magic, sweep fingerprint, metric count) and one
 * fixed-size record per finished point (index, status, metrics, checksum). A record is
 * written with one write(2) the moment its point finishes, so killing the process loses no
 * finished point; the file is fdatasync'ed at least every `sync_interval` seconds (0: after
 * every point) and on close, which bounds what a power failure can lose. A torn last record
 * (killed mid-write) fails its checksum and is dropped when the journal is reopened. */
typedef struct hdd_sweep_journal hdd_sweep_journal;

/* FNV-1a 64-bit hash (the sweep fingerprint is this hash of the identity text). */
uint64_t hdd_sweep_hash(const void *data, size_t n, uint64_t h);
#define HDD_SWEEP_HASH_INIT UINT64_C(0xcbf29ce484222325)

/* Opens DIR/journal.<tag> for appending. fresh != 0 truncates it; otherwise an existing
 * journal must carry this fingerprint and metric count (HDD_EPARSE otherwise) and its torn
 * tail, if any, is cut off. */
int hdd_sweep_journal_open(const char *dir, const char *tag, uint64_t fingerprint, size_t nmetrics, int fresh,
                           double sync_interval, hdd_sweep_journal **out, hdd_error *err);
/* Appends one record; thread-safe. */
int hdd_sweep_journal_append(hdd_sweep_journal *j, size_t index, int status, const double *metrics, hdd_error *err);
/* fdatasync now. */
int hdd_sweep_journal_sync(hdd_sweep_journal *j, hdd_error *err);
/* Syncs and closes; NULL allowed. Returns the first write/sync error seen (0 if none). */
int hdd_sweep_journal_close(hdd_sweep_journal *j, hdd_error *err);

/* Loads every DIR/journal.* file into r (points already done are kept: the first record of a
 * point wins). Records of a different fingerprint or metric count: HDD_EPARSE, r unchanged
 * for that file. *loaded (may be NULL) receives the number of points newly marked done. */
int hdd_sweep_journal_load_dir(const char *dir, uint64_t fingerprint, hdd_sweep_results *r, size_t *loaded,
                               hdd_error *err);
/* Removes every DIR/journal.* file (a fresh start). */
int hdd_sweep_journal_remove_all(const char *dir, hdd_error *err);

/* ---- Manifest: identifies the sweep a directory holds ----
 * DIR/sweep.json (written atomically) records the identity text (model, base scenario,
 * parameters, samples, seed, metrics), its fingerprint, and the point count. */

/* Builds the identity text: "hddyn-sweep 1\nmodel <name>\nmetrics ...\n<plan>\nbase:\n<base>".
 * `base` is the canonical text of the base scenario (every key=value). Caller frees with
 * hdd_mem_free(hdd_error_allocator(err), *out). */
int hdd_sweep_identity(const hdd_sweep_plan *p, const hdd_sweep_model *m, const char *base, char **out, hdd_error *err);
int hdd_sweep_manifest_write(const char *dir, const char *identity, size_t npoints, hdd_error *err);
/* *present = 0 when DIR/sweep.json does not exist. When it exists and records another
 * identity: HDD_EPARSE ("DIR holds a different sweep"). */
int hdd_sweep_manifest_check(const char *dir, const char *identity, int *present, hdd_error *err);

/* ---- Execution ---- */

/* The number of OpenMP threads a sweep over points runs on when `requested` are asked for
 * (0: the OpenMP default): 1 whatever is asked when the BLAS is not thread-safe
 * (hdd_blas_thread_safe), since every point calls LAPACK. hdd_sweep_run and the stability
 * maps use it. */
int hdd_sweep_threads(int requested);

typedef struct hdd_sweep_run_opts {
    int threads;          /* OpenMP threads; 0 = the OpenMP default; 1 whatever is asked when the
                           * BLAS is not thread-safe (hdd_blas_thread_safe) */
    const size_t *points; /* indices to evaluate; NULL: every point not yet done */
    size_t npoints;
    hdd_sweep_journal *journal; /* NULL: keep results in memory only */
    /* Called from one thread at a time, at most every `progress_interval` s (and at the end). */
    void (*progress)(void *ud, size_t done, size_t total, double elapsed_s);
    void *progress_ud;
    double progress_interval;
    const volatile hdd_cancel_flag *cancel; /* when *cancel != 0, stops after the points in flight */
    hdd_error *point_error;              /* receives the message of the first failed point (may be NULL) */
} hdd_sweep_run_opts;

/* Evaluates the points into r (created for the plan's points and the model's metrics) and journals them.
 * The model's workers and every point's evaluation, on every thread, take their memory from the
 * plan's allocator (hdd_sweep_plan_allocator: worker_create and eval get a context of it); the
 * run's own arrays come from err's. *opts->point_error keeps its allocator (the message is copied).
 * Returns 0 when every requested point was evaluated (some may have failed: see r->status),
 * HDD_EINTR when cancelled, or a negative status for a failure of the machinery (worker
 * creation, journal I/O). */
int hdd_sweep_run(const hdd_sweep_plan *p, const hdd_sweep_model *m, const hdd_sweep_run_opts *opts,
                  hdd_sweep_results *r, hdd_error *err);

/* ---- The actuator (hddyn actuator) as a sweep model ----
 * A point runs exactly what `hddyn actuator FILE --set <base sets> --set <point's keys>`
 * runs (same scenario binding, parameters, options and method), without the history. */
typedef struct hdd_sweep_actuator hdd_sweep_actuator;

/* Reads the base scenario: `file` (may be NULL: the built-in base configuration) and the
 * --set overrides (nsets of them, copied). Errors name the file:line or --set (HDD_EPARSE,
 * HDD_EIO). */
int hdd_sweep_actuator_create(const char *file, const char *const *sets, size_t nsets, hdd_sweep_actuator **out,
                              hdd_error *err);
/* The same from the INI text of the base scenario (copied; NULL: the built-in base), read as
 * the file `name` for file:line messages (NULL: "<text>"). */
int hdd_sweep_actuator_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                                   hdd_sweep_actuator **out, hdd_error *err);
void hdd_sweep_actuator_free(hdd_sweep_actuator *a);
/* The model (metrics named as in `hddyn actuator`'s summary.json). Owned by a. */
const hdd_sweep_model *hdd_sweep_actuator_model(const hdd_sweep_actuator *a);
/* The canonical text of the base scenario (one "section.key=value" line per key). */
const char *hdd_sweep_actuator_base(const hdd_sweep_actuator *a);
/* The base scenario's plausibility warnings (hdd_scenario_warnings): *w receives the sentences
 * (owned by a); returns their number. */
size_t hdd_sweep_actuator_warnings(const hdd_sweep_actuator *a, const char *const **w);
/* Checks that every point of the plan gives valid actuator parameters and options, before
 * anything runs. HDD_EPARSE naming the first bad point and its settings. */
int hdd_sweep_actuator_check(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, hdd_error *err);
/* Parameters and options of the base scenario with `n` further "section.key=value"
 * assignments (a fresh scenario per call: thread-safe). Errors as hdd_scenario_set and
 * hdd_actuator_params_from_scenario give them. */
int hdd_sweep_actuator_params(const hdd_sweep_actuator *a, const char *const *assign, size_t n, hdd_actuator_params *p,
                              hdd_actuator_options *o, hdd_error *err);
/* The assignments of point `index` of plan p: "key=value" strings written into buf (nparams
 * slots of HDD_SWEEP_ASSIGN_MAX chars) with ptrs[j] pointing at slot j. */
#define HDD_SWEEP_ASSIGN_MAX (HDD_SWEEP_KEY_MAX + 64)
void hdd_sweep_plan_assign(const hdd_sweep_plan *p, size_t index, char *buf, const char **ptrs);


/* ---- What a sweep job drives: a model and its scenario ----
 * A target is the model (what one point computes) together with what the job needs to know of
 * the scenario behind it. Everything it points at is the caller's and must outlive the job.
 * hdd_sweep_actuator_target gives the actuator's (the default of hdd_sweep_job_create); any
 * other model (a servo loop, ...) plugs in through hdd_sweep_job_create_target. */
typedef struct hdd_sweep_target {
    const hdd_sweep_model *model;
    const hdd_key_spec *keys; /* the key table the plan's KEY=SPEC refer to (nkeys entries) */
    size_t nkeys;
    const char *base;          /* canonical text of the base scenario: part of the sweep identity */
    const char *default_plots; /* metrics plotted when the job's opts.plots is NULL ("a,b"); NULL: none */
    /* Checks that every point of the finished plan is a valid run, before anything runs; NULL:
     * no check. Returns 0 or a status (HDD_EPARSE naming the point). */
    int (*check)(const void *ctx, const hdd_sweep_plan *p, hdd_error *err);
    const void *check_ctx;
    const char *const *warnings; /* the base scenario's plausibility warnings (nwarnings) */
    size_t nwarnings;
} hdd_sweep_target;

/* The actuator's target: model, hdd_actuator_keys, base text, default plots
 * "max_abs_Eh,max_abs_Yp", hdd_sweep_actuator_check, warnings; all owned by a. */
void hdd_sweep_actuator_target(const hdd_sweep_actuator *a, hdd_sweep_target *t);

/* ---- Distribution over processes ----
 * A communicator joins the processes (ranks) that run one sweep together: every rank makes
 * the same job, the points are dealt round-robin over the ranks, each rank journals its own
 * points (DIR/journal.<rank>), and rank 0 collects every point and writes the results. The
 * functions are collective: every rank calls them in the same order. libhddyn_mpi's
 * hdd_sweep_comm_mpi (sweep_mpi.h) is the MPI one. */
typedef struct hdd_sweep_comm {
    int rank, size; /* this process's rank in [0, size) and the number of ranks */
    void *ctx;      /* the communicator's own, passed to every function */
    /* v[0..n) := the elementwise minimum over the ranks. Returns 0 or a negative status. */
    int (*min_int)(void *ctx, int *v, size_t n);
    /* v[0..n) := rank 0's v[0..n). Returns 0 or a negative status. */
    int (*bcast_int)(void *ctx, int *v, size_t n);
    /* Waits until every rank has called it. */
    void (*barrier)(void *ctx);
    /* Sends every point i with owner[i] == rank (its metrics and status) to rank 0, which
     * stores them in r and marks them done. Returns the same status on every rank. */
    int (*gather)(void *ctx, const int *owner, hdd_sweep_results *r, hdd_error *err);
} hdd_sweep_comm;

/* Collective: the ranks agree on whether all of them could start. `code` is this rank's exit
 * code so far (0: ready; 2: bad input or usage; 1: any other failure). Returns the largest
 * code over the ranks (1 if the collective itself fails), so that a rank which failed alone,
 * before the sweep's first collective (a file or directory that differs between hosts),
 * stops every rank instead of leaving the others waiting in the next collective. *lead_code
 * (may be NULL) receives rank 0's code, so that a rank which failed can tell whether rank 0
 * already reports a failure. c NULL or of one rank: returns code. */
int hdd_sweep_comm_agree(const hdd_sweep_comm *c, int code, int *lead_code);

/* ---- The sweep job (`hddyn sweep`): plan + target -> points run, resumable -> results.csv
 * and plots ---- */
typedef struct hdd_sweep_job hdd_sweep_job;

typedef struct hdd_sweep_job_opts {
    const char *const *params; /* "KEY=SPEC" (hdd_sweep_plan_add), nparams of them (at least one) */
    size_t nparams;
    size_t samples;        /* Monte Carlo samples per grid point (0: no Monte Carlo parameter) */
    uint64_t seed;         /* of the Monte Carlo draws (default 1) */
    int threads;           /* OpenMP threads per rank (0: the OpenMP default; hdd_sweep_threads) */
    const char *plots;     /* metrics to plot, "a,b" (at most 16), "none"; NULL: the target's default */
    /* The directory of the resume policy: DIR/sweep.json (the sweep's identity) and
     * DIR/journal.* (every finished point, committed as it finishes). NULL: the sweep runs in
     * memory (no manifest, no journal, no resume). A fresh start removes DIR's old journals and
     * results.csv, and is refused (HDD_EUSAGE) when DIR holds an unfinished sweep (a manifest
     * and no results.csv), so that a forgotten resume cannot throw work away. */
    const char *dir;
    int resume;            /* continue the sweep in dir: it must be the same sweep (HDD_EPARSE otherwise) */
    double sync_interval;  /* seconds between fdatasync of the journal (default 0.1; 0: every point) */
    const hdd_sweep_comm *comm; /* NULL: one process. Copied; comm->ctx must outlive the job */
} hdd_sweep_job_opts;

/* The defaults: no parameters, seed 1, sync_interval 0.1, everything else 0 / NULL. */
void hdd_sweep_job_opts_default(hdd_sweep_job_opts *o);

/* Progress of a run: `done` of the sweep's `total` points are finished (those found in the
 * journal included; under several ranks, an estimate: rank 0's count times the rank count).
 * Called on the calling thread or one worker thread at a time: once before the first point
 * runs, then at most every 0.2 s, and at the end. */
typedef void (*hdd_sweep_progress_fn)(void *ud, size_t done, size_t total);

/* Makes the job of `hddyn sweep FILE --set ... --param ...` over the actuator: reads the base
 * scenario (file may be NULL: the built-in base; nsets --set overrides, copied), builds and
 * checks the plan (every point a valid actuator run), the plot list and the identity. Touches
 * no file. Errors: HDD_EPARSE (file:line, --set, --param, a bad point), HDD_EUSAGE (--plot: an
 * unknown or repeated metric), HDD_ELIMIT (too many points), HDD_EIO, HDD_ENOMEM. */
int hdd_sweep_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_sweep_job_opts *o,
                         hdd_sweep_job **out, hdd_error *err);
/* The same from the INI text of the base scenario (copied; NULL: the built-in base), read as
 * the file `name` for file:line messages (NULL: "<text>"), so that a program need not write a
 * file first. The text is an actuator scenario (a servo one is swept from a file). */
int hdd_sweep_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                              const hdd_sweep_job_opts *o, hdd_sweep_job **out, hdd_error *err);
/* The same over any target (borrowed: it and what it points at must outlive the job). */
int hdd_sweep_job_create_target(const hdd_sweep_target *t, const hdd_sweep_job_opts *o, hdd_sweep_job **out,
                                hdd_error *err);
/* Runs the sweep: the resume policy of opts.dir (above), the journal of what is already done,
 * the remaining points on opts.threads threads (and the ranks), every finished point
 * journaled, and rank 0 collects them. cancel (may be NULL; a signal handler may set it) is
 * polled: when it is set before the run, nothing is touched; during the run the points in
 * flight finish and are journaled. progress may be NULL. Returns 0 when every point ran (some
 * may have failed: hdd_sweep_job_nfailed), HDD_EINTR when cancelled (resume it), the resume
 * policy's errors (HDD_EUSAGE, HDD_EPARSE: nothing touched), HDD_EIO, HDD_ENOMEM; under several
 * ranks, the worst status of any rank on every rank (err holds this rank's message, if any). */
int hdd_sweep_job_run(hdd_sweep_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                      void *progress_ud, hdd_error *err);
/* Writes results.csv (hdd_sweep_write_csv) and a plot <metric>.png per plotted metric (against
 * the one varying grid parameter, or a colour map over two) into os, which the caller commits.
 * A Monte Carlo sweep, more than two varying parameters or a parameter of words get no plots
 * (hdd_sweep_job_notes says so). On ranks other than 0 it writes nothing. After a run that
 * returned 0; HDD_EINVAL otherwise. */
int hdd_sweep_job_write(const hdd_sweep_job *job, hdd_outset *os, hdd_error *err);

/* Results and what the caller reports. Owned by the job. */
const hdd_sweep_plan *hdd_sweep_job_plan(const hdd_sweep_job *job);
const hdd_sweep_model *hdd_sweep_job_model(const hdd_sweep_job *job);
/* The table, never NULL: made with the job (every point not done: done[i] 0, metrics NAN)
 * and refilled in place by each run, so the pointer stays valid until hdd_sweep_job_free.
 * Complete on rank 0 after a run that returned 0; after HDD_EINTR it holds the points this
 * rank finished or found in the journal (done[i] 1), the others not done. */
const hdd_sweep_results *hdd_sweep_job_results(const hdd_sweep_job *job);
size_t hdd_sweep_job_npoints(const hdd_sweep_job *job);
/* Points found done in the journal when the run started (a resume). */
size_t hdd_sweep_job_resumed(const hdd_sweep_job *job);
/* Points whose evaluation failed (status column), on every rank after a run that returned 0. */
size_t hdd_sweep_job_nfailed(const hdd_sweep_job *job);
/* The message of this rank's first failed point (code 0 when none failed here). */
const hdd_error *hdd_sweep_job_point_error(const hdd_sweep_job *job);
/* Why plots asked for are not drawn (a Monte Carlo sweep, ...): *notes receives the sentences
 * (without the program's name); returns their number (0 or 1). */
size_t hdd_sweep_job_notes(const hdd_sweep_job *job, const char *const **notes);
/* The base scenario's plausibility warnings (the target's). */
size_t hdd_sweep_job_warnings(const hdd_sweep_job *job, const char *const **w);
/* The identity text recorded in sweep.json (hdd_sweep_identity). */
const char *hdd_sweep_job_identity(const hdd_sweep_job *job);
/* Frees the job and everything it owns; NULL is allowed. */
void hdd_sweep_job_free(hdd_sweep_job *job);

#ifdef __cplusplus
}
#endif
#endif
