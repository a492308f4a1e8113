/* job_internal.h: the spindle job's state, shared by job.c (analysis) and write.c (files). */
#ifndef HDDYN_ROTOR_JOB_INTERNAL_H
#define HDDYN_ROTOR_JOB_INTERNAL_H

#include "hddyn/rotor.h"

struct hdd_spindle_job {
    hdd_allocator alloc; /* of the context it was created with: the job, its model, inputs and results */
    hdd_rotor_model *model;
    int from_geometry;
    hdd_rotor_geometry geometry;
    hdd_rotor_excitation ex;
    double *me, *phase, *zw, *zt;     /* per-station / per-mode inputs (n) */
    double rpm, margin_required;
    double rpm_min, rpm_max;
    size_t npoints;
    int plot_png, plot_svg;
    /* results */
    hdd_rotor_plan *plan;
    hdd_rotor_margin *margin[2];      /* per chain, n each */
    double *speeds;                   /* npoints */
    double *resp;                     /* per speed: whirl re, whirl im, torsion re, torsion im (n each) */
    double modal_direct_diff;
    char **warnings;                  /* the scenario's plausibility warnings (copied), summary.json */
    size_t nwarnings;
};

#endif
