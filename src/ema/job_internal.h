/* job_internal.h: the identify job's state, shared by job.c and write.c. */
#ifndef HDDYN_EMA_JOB_INTERNAL_H
#define HDDYN_EMA_JOB_INTERNAL_H

#include "hddyn/ema.h"

struct hdd_identify_job {
    hdd_allocator alloc; /* the creating context's: the job, its members and its result */
    char *path;
    hdd_ema_options opt;
    double *bands, *poles; /* owned copies of the manual selection */
    int plot_png, plot_svg;
    const hdd_frf_set *frf; /* the FRFs: frf_owned (read from path), or the caller's (create_set) */
    hdd_frf_set *frf_owned;
    hdd_ema_result *res;
};

#endif
