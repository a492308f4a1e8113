/* job_internal.h: the frf job's state, shared by job.c (analysis) and write.c (files). */
#ifndef HDDYN_FRF_JOB_INTERNAL_H
#define HDDYN_FRF_JOB_INTERNAL_H

#include "hddyn/frf.h"

struct hdd_frf_job {
    hdd_allocator alloc; /* the creating context's: the job, its members and its result */
    char *data_path;
    hdd_frf_options opt;
    hdd_frf_signals *sig;
    size_t *ref, *resp, nref, nresp;
    size_t nignored; /* channels neither a reference nor a DOF label */
    hdd_dof *ref_dof;
    int *ref_has_dof;
    int plot_png, plot_svg;
    int uff; /* 0 none, 1 ascii, 2 binary */
    int uff_single, uff_big;
    int spectra;
    hdd_frf_set *set; /* result */
};

#endif
