/* job_internal.h: the stability job's state, shared by its steps (job.c: lifecycle, the order
 * of the parts, summary and print; job_modes.c: the regimes' modes and the periodic orbit;
 * job_grid.c: the stability map and the vibration-type map over two keys; job_bif.c: the
 * bifurcation diagram). Not installed. */
#ifndef HDDYN_STABILITY_JOB_INTERNAL_H
#define HDDYN_STABILITY_JOB_INTERNAL_H

#include <stdio.h>

#include <jansson.h>

#include "hddyn/stability.h"

enum { STJ_MAP_X, STJ_MAP_Y, STJ_BIF, STJ_VMAP_X, STJ_VMAP_Y, STJ_NSPECS };

struct hdd_stability_job {
    hdd_sweep_actuator *act;
    hdd_actuator_params p;
    hdd_actuator_options o;
    hdd_stability_job_opts opt;
    char *spec[STJ_NSPECS]; /* the grids (copies; the defaults where not given) */
    int complete;           /* the last run returned 0 */
    json_t *sum;            /* summary.json, built by the run */
    hdd_stability_mode mc[4], mf[4];
    /* stability map */
    hdd_sweep_plan *map_plan;
    double *least;
    size_t unstable;
    /* orbit: -1 not asked, 0 none found, 1 found */
    int orbit;
    hdd_floquet_result fr;
    /* bifurcation diagram */
    hdd_sweep_plan *bif_plan;
    double *Yp, *Eh;
    int *bif_status;
    size_t bif_failed;
    /* vibration-type map */
    hdd_sweep_plan *vt_plan;
    hdd_sweep_results *vt_res;
    double *vt_type;        /* per point: the type's index, NAN for a failed point */
    size_t vt_kind, vt_amp; /* metric indices of vibration_type and eh_amplification */
    size_t vt_failed;
    char **notes;
    size_t nnotes;
    size_t npts[STJ_NSPECS]; /* points of each grid (create checks them) */
    /* progress of the run in points (stj_progress) */
    const volatile hdd_cancel_flag *cancel;
    hdd_sweep_progress_fn progress;
    void *progress_ud;
    size_t pdone, ptotal;  /* points of the parts finished, points of the run */
    double plast;          /* monotonic time of the last report, s */
    hdd_allocator alloc;   /* the creating context's: the job and everything it keeps, the parts'
                              plans, arrays and results made by a run included (so the maps'
                              points, on every thread, allocate from it: hdd_sweep_plan_allocator) */
};

/* job.c */
/* Appends a note "fmt ..." (the program prints it with its name). */
int stj_note(hdd_stability_job *job, hdd_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* A CSV cell: the number in shortest round-trip form, empty when not finite; then sep. */
void stj_csv_real(FILE *f, double v, const char *sep);
/* Tells the progress callback (if any) that `part_done` points of the running part are
 * finished besides the finished parts' (job->pdone): always when force, else at most every
 * 0.2 s. Called from one thread at a time. */
void stj_progress(hdd_stability_job *job, size_t part_done, int force);
/* The same with the hdd_sweep_progress_fn shape (ud: the job; total: unused). */
void stj_progress_fn(void *ud, size_t done, size_t total);
/* A finished plan over the actuator keys from KEY=SPEC arguments, numeric grids only, made
 * with allocator a (the job's); an error is recorded in err. */
int stj_make_plan(const hdd_allocator *a, const char *const *specs, size_t n, hdd_sweep_plan **out, hdd_error *err);
/* rc, after copying the error sub holds (a sub-context's) into err. */
int stj_pass_error(const hdd_error *sub, int rc, hdd_error *err);

/* job_modes.c */
int stj_modes_run(hdd_stability_job *job, hdd_error *err);
int stj_modes_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);
int stj_orbit_run(hdd_stability_job *job, hdd_error *err);

/* job_grid.c */
int stj_map_run(hdd_stability_job *job, hdd_error *err);
int stj_map_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);
int stj_vtype_run(hdd_stability_job *job, hdd_error *err);
int stj_vtype_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);

/* job_bif.c */
int stj_bif_run(hdd_stability_job *job, hdd_error *err);
int stj_bif_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err);

#endif
