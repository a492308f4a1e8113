/* job_internal.h: the sweep job's state, shared by its steps (job.c: lifecycle and the order
 * of the steps; job_dir.c: the resume policy of the output directory; job_deal.c: the points'
 * distribution over ranks and their collection on rank 0; job_plots.c: the plot list and the
 * plots; job_comm.c: the one-process communicator). Not installed. */
#ifndef HDDYN_SWEEP_JOB_INTERNAL_H
#define HDDYN_SWEEP_JOB_INTERNAL_H

#include "hddyn/sweep.h"

#define SJ_MAX_PLOTS 16

/* What the plots of a sweep will be, decided when the job is made. */
typedef enum sj_plot_shape { SJ_PLOT_NONE = 0, SJ_PLOT_LINE, SJ_PLOT_MAP } sj_plot_shape;

struct hdd_sweep_job {
    hdd_sweep_actuator *act; /* the default target's actuator (owned), or NULL */
    hdd_sweep_target target; /* a copy: what it points at is act's or the caller's */
    hdd_sweep_plan *plan;
    char *identity;
    uint64_t fingerprint;
    char *dir; /* NULL: in memory */
    int resume, threads;
    double sync_interval;
    hdd_sweep_comm comm; /* the caller's, or the one-process communicator (job_comm.c) */
    int plot_idx[SJ_MAX_PLOTS];
    size_t nplot;
    sj_plot_shape shape;
    size_t grid[2]; /* the varying grid parameters of a plot */
    char *note;     /* why the plots asked for are not drawn, or NULL */
    hdd_sweep_results *res;
    size_t resumed, nfailed;
    hdd_error point_err;
    int complete; /* the last run returned 0 */
    hdd_allocator alloc; /* the creating context's: the job, dir, identity, note, plan, results, act;
                            the points' workers on every thread (hdd_sweep_run takes the plan's) */
};

/* job_comm.c */
void sj_comm_solo(hdd_sweep_comm *c);
/* The worst (most negative) of rc over the ranks, the same on every rank. */
int sj_all_status(const hdd_sweep_job *job, int rc);

/* job_dir.c: the resume policy. Decides fresh start or resume (touching nothing when it
 * refuses), makes DIR, clears a fresh start's journals and results.csv, writes the manifest,
 * and loads the journals of a resume into job->res. Collective. */
int sj_dir_prepare(hdd_sweep_job *job, hdd_error *err);

/* job_deal.c: who runs what. owner[i] receives the rank that answers for point i (a done point
 * belongs to the lowest rank that holds it; the others are dealt round-robin), todo the points
 * this rank runs (*ntodo of them); *already the points done before. Collective. */
int sj_deal(hdd_sweep_job *job, int *owner, size_t *todo, size_t *ntodo, size_t *already, hdd_error *err);
/* Collects every point on rank 0 and counts the failed ones into job->nfailed on every rank.
 * Collective. */
int sj_collect(hdd_sweep_job *job, const int *owner, hdd_error *err);

/* job_plots.c: parses the plot list (NULL: the target's default) and decides the shape. */
int sj_plots_setup(hdd_sweep_job *job, const char *list, hdd_error *err);
/* Writes the plots into os. */
int sj_plots_write(const hdd_sweep_job *job, hdd_outset *os, hdd_error *err);

#endif
