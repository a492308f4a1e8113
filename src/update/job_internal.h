/* job_internal.h: the update job's state, shared by job.c and write.c. */
#ifndef HDDYN_UPDATE_JOB_INTERNAL_H
#define HDDYN_UPDATE_JOB_INTERNAL_H

#include "hddyn/fe_inp.h"
#include "hddyn/update.h"

struct hdd_update_job {
    hdd_allocator alloc;                    /* the creating context's: the job, its members and its result */
    char *deck, *target_path, *target_name; /* target_name: the file (DIR/mode_shapes.csv for a directory) */
    hdd_update_options opt;
    double bound_factor;
    int plot_png, plot_svg;
    hdd_fe_model *m;
    hdd_fe_inp_notes notes;
    hdd_mode_set *t;
    hdd_update_param p[HDD_UPDATE_MAX_PARAMS];
    size_t np;
    hdd_update_result *res;
};

#endif
