/* servo_internal.h: what the servo job's files share (not installed). */
#ifndef HDDYN_SERVO_INTERNAL_H
#define HDDYN_SERVO_INTERNAL_H

#include "hddyn/rotor.h"
#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"

/* Result of one case of the family. */
typedef struct servo_case_result {
    hdd_servo_case_view v;       /* what hdd_servo_job_case gives, kept here as run_case fills it: the case,
                                    stable (1, 0, or -1: not determined, nonlinear kind), the largest
                                    closed-loop pole at Ts, the budget and each source alone (linear kinds);
                                    its loop, loop_free stay NULL: the view points at the two below */
    struct hdd_servo_loop *loop; /* the frequency-domain analysis (loop_job.c); NULL if none. For the
                                    pivot plant: its linear regime in contact (the plant of r = 0) */
    struct hdd_servo_loop *loop_free; /* pivot plant with r > 0: the free regime (no bearing force,
                                         |y_p| < r); NULL otherwise */
    const char *regime;               /* the regime whose poles decide `stable` ("" or " in contact") */
} servo_case_result;

struct hdd_servo_job {
    hdd_allocator alloc;    /* of the context that created it: every member comes from it */
    hdd_servo_plant plant;
    hdd_servo_pivot_kind pivot; /* servo-pivot: plant.kind = pivot (plant.kind_data points here) */
    hdd_servo_controller ctrl;
    hdd_servo_dist dist;
    hdd_servo_timing timing;
    double pitch;           /* m */
    double unit_m;          /* metres per position unit */
    size_t skip;            /* samples dropped */
    size_t pes_case;        /* index into the family */
    int pes_csv, plot_png, plot_svg;
    struct hdd_servo_loop_opts loop_opts; /* the frequency-domain options (servo.nrpe_spectral_points) */
    hdd_servo_models models;
    char source[512];       /* scenario file or "defaults" */
    double whirl_amp, whirl_phase; /* the whirl harmonic added (position units, rad), amp 0: none */
    size_t whirl_station;
    /* results */
    size_t ncases;
    servo_case_result *res;
    hdd_servo_dseq *seq;
    double *pes, *u, *y;    /* the pes case's run (n, nu, n) */
    double *rpe;            /* its RPE per sector */
    hdd_servo_pes_view pes_view; /* what hdd_servo_job_pes gives, set by run where it makes the arrays
                                    above: index (the pes case's position in res), seq's sizes and
                                    sources, these arrays, unit_m */
};

/* Welch PSD (Hann window, 50 % overlap, nfft a power of two) of x (n samples at period T):
 * one-sided, units^2/Hz, nfft/2 + 1 bins at k / (nfft T). psd must hold nfft/2 + 1 values;
 * work 2 nfft doubles. Returns the number of segments averaged (0: n < nfft). */
size_t hdd_servo_welch(const double *x, size_t n, double T, size_t nfft, double *psd, double *work);

/* A user's controller block from a CSV file (ctrl_csv.c; keys tfN.csv, ssN.csv): a header line,
 * then rows "num_k,den_k" (coefficients of z^-k; an empty cell ends a shorter list), or the n + 1
 * rows of [[A, B], [C, D]] (n <= nmax; A column-major n x n). HDD_EPARSE with the file and line;
 * the tf arrays come from the allocator of err (free them with hdd_mem_free(hdd_error_allocator(err), p)). */
int hdd_servo_read_tf_csv(const char *path, double **num, size_t *nb, double **den, size_t *na, hdd_error *err);
int hdd_servo_read_ss_csv(const char *path, size_t nmax, size_t *n, double *A, double *B, double *C, double *D,
                          hdd_error *err);

/* The frequency-domain part of the job (loop_job.c, servo_loop.h): the analysis of case c into
 * r->loop (the modal plant; for the pivot plant its linear regime in contact) and, for the pivot
 * plant with clearance, r->loop_free (its free regime); the files and plots, the summary's
 * "margins" and "margins_free", and the printed loop lines. */
int hdd_servo_job_loop_case(const hdd_servo_job *job, size_t c, servo_case_result *r, hdd_error *err);
int hdd_servo_job_loop_write(const hdd_servo_job *job, hdd_outset *os, hdd_error *err);
void hdd_servo_job_loop_json(const hdd_servo_job *job, int free_regime, FILE *f);
void hdd_servo_job_loop_print(const hdd_servo_job *job, FILE *f);

/* What the simulated NRPE consists of (loop_job.c), for the summary beside the predicted one:
 * "random" (a random disturbance is on: force, flutter or sensor noise; the frequency-domain
 * prediction describes it), "clearance" (none is on and the pivot has a clearance r > 0: the NRPE is
 * the motion of the pivot's contacts that does not repeat from one revolution to the next, which the
 * linear prediction, 0, does not describe), "none" (none is on and the plant is linear: what remains
 * is the transient after the skipped time). */
const char *hdd_servo_job_nrpe_origin(const hdd_servo_job *job);

/* Records in err the error that a sub-call recorded in sub (a context with another allocator):
 * its code rc, file, line and message. Returns rc. */
static inline int hdd_servo_error_forward(hdd_error *err, const hdd_error *sub, int rc)
{
    if (!rc) return rc;
    return hdd_error_set(err, rc, sub->file[0] ? sub->file : NULL, sub->line, "%s", sub->msg);
}

#endif
