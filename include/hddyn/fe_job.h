/* fe_job.h: the `hddyn modal` command as a library job (docs/api.md rule 6): a deck and the
 * command's options in, the deck read and validated, the modes solved (fe.h hdd_fe_modal), FRFs
 * synthesised from them on request (fe_frf.h), the output set written (fe_write.h) and the human
 * summary printed. The program (cli/cmd_modal.c) and the Python package only map their
 * arguments to hdd_modal_job_opts.
 *
 *     hdd_modal_job_opts o;
 *     hdd_modal_job_opts_default(&o);
 *     o.modes = "6";
 *     o.frf = "11y";
 *     hdd_modal_job *job = NULL;
 *     if (hdd_modal_job_create("arm.inp", &o, &job, &err) == 0 &&
 *         hdd_modal_job_run(job, &cancel, &err) == 0) {
 *         const hdd_fe_modes *r = hdd_modal_job_modes(job);   (r->freq_hz[0 .. r->nmodes))
 *         hdd_modal_job_write(job, os, &err);                 (then hdd_outset_commit(os))
 *     }
 *     hdd_modal_job_free(job);
 */
#ifndef HDDYN_FE_JOB_H
#define HDDYN_FE_JOB_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/fe.h" /* before frf.h: complex.h's macro I is a field name of fe.h */
#include "hddyn/frf.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The options, as the text the command takes (NULL: not given, the default). Each is checked
 * by hdd_modal_job_create, whose messages name the option ("--modes wants an integer in [1,
 * 100000], got '0'"; the hdd_error's file is the option's name). */
typedef struct hdd_modal_job_opts {
    const char *modes;     /* --modes N, 1..100000 (default: the deck's *FREQUENCY, else 10) */
    const char *dofs;      /* --dofs LIST: DOFs kept at every node, "ux,uy" or "1,2,6" (default all six) */
    const char *solver;    /* --solver auto|dense|sparse (default auto) */
    const char *maxiter;   /* --maxiter N, ARPACK restarts, 1..1000000 (default 1000) */
    const char *plots;     /* --plots N, mode-shape plots of the first N modes, 0..1000 (default 6) */
    const char *units;     /* --units SI|mm-t-s|in-lbf-s|consistent: labels only (default consistent) */
    const char *frf;       /* --frf IN: synthesise receptance FRFs with forces at these DOF labels ("11y,9-y") */
    const char *frf_out;   /* --frf-out OUT: response DOFs (default: IN); needs frf */
    const char *damping;   /* --damping Z or Z1,Z2,...: modal damping ratios in [0, 1), up to
                              HDD_MODAL_JOB_ZETA_MAX, the last repeating (default 0.01); needs frf */
    const char *frf_band;  /* --frf-band LO:HI in Hz, 0 <= LO < HI (default 0 to 1.25 x the highest mode); needs frf */
    const char *frf_lines; /* --frf-lines N, 1..10000000 (default 2000); needs frf */
} hdd_modal_job_opts;

#define HDD_MODAL_JOB_ZETA_MAX 256

/* Every option NULL (not given). */
void hdd_modal_job_opts_default(hdd_modal_job_opts *o);

typedef struct hdd_modal_job hdd_modal_job;

/* Checks the options (in the order of the fields' groups: the FRF options first, then modes,
 * plots, maxiter, dofs, units, solver; HDD_EUSAGE or HDD_EINVAL naming the option), then reads
 * and validates the deck at `deck` (HDD_EPARSE with file:line, HDD_ELIMIT, HDD_EIO). Nothing is
 * solved yet. o may be NULL (all defaults); its texts and deck are read here, not kept. The job
 * and everything it holds, the results of later runs included, come from err's allocator and
 * are freed through it by hdd_modal_job_free; a run's and a write's temporaries come from the
 * allocator of the context each is given. */
int hdd_modal_job_create(const char *deck, const hdd_modal_job_opts *o, hdd_modal_job **out, hdd_error *err);
/* What the deck reader remarked about a deck it read ("arm.inp:40: *NODE FILE (an output
 * request) ignored: ..."), then, after a run, what the user should know of the result ("6 plots
 * asked, 4 written (one per mode found)"): *notes receives the sentences, in order; returns their
 * number (the notes of create come first, so a caller can print them before the run). */
size_t hdd_modal_job_notes(const hdd_modal_job *job, const char *const **notes);
/* Solves the modes and, with --frf, synthesises the FRFs. cancel (may be NULL) is polled before
 * each step and by the sparse eigensolver at every Lanczos iteration: HDD_EINTR, and nothing to
 * write. Errors of the analysis (HDD_ESINGULAR, HDD_ENOCONV, HDD_EINVAL, ... of hdd_fe_modal; a
 * --frf DOF the modes do not move, HDD_EPARSE) carry the deck as their file when they have no
 * line of their own. */
int hdd_modal_job_run(hdd_modal_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* Writes frequencies.csv, mode_shapes.csv, nodes.csv, modes.vtu, summary.json, mode_K.png and,
 * with --frf, frf.csv and frf.uff into os, which the caller commits. After a run that returned
 * 0; HDD_EINVAL otherwise. */
int hdd_modal_job_write(const hdd_modal_job *job, hdd_outset *os, hdd_error *err);
/* The human summary (model counts, mass, inertia, the table of modes, the FRFs) to f; nothing
 * before a run. */
void hdd_modal_job_print(const hdd_modal_job *job, FILE *f);
/* After a run: NULL, or, when fewer modes were computed than requested because the model has
 * no more finite modes (hdd_fe_modes_limited), the sentence that says so ("200 modes requested,
 * but the model has only 51 finite modes (...): 51 computed"), which a caller must report. */
const char *hdd_modal_job_limit(const hdd_modal_job *job);

/* Results, owned by the job: the model read (after create), the modes (NULL before a run) and
 * the FRF set (NULL before a run or without --frf). */
const hdd_fe_model *hdd_modal_job_model(const hdd_modal_job *job);
const hdd_fe_modes *hdd_modal_job_modes(const hdd_modal_job *job);
const hdd_frf_set *hdd_modal_job_frf(const hdd_modal_job *job);
/* Frees the job and everything it owns; NULL is allowed. */
void hdd_modal_job_free(hdd_modal_job *job);

#ifdef __cplusplus
}
#endif
#endif
