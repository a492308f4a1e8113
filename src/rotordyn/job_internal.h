/* job_internal.h: the `hddyn rotor` job object, shared by job.c (scenario -> model ->
 * analysis) and write.c (files and plots). */
#ifndef HDD_ROTORDYN_JOB_INTERNAL_H
#define HDD_ROTORDYN_JOB_INTERNAL_H

#include <stdio.h>

#include "hddyn/rotordyn.h"

struct hdd_rotordyn_job {
    hdd_allocator alloc; /* of the context it was created with: the job, its model, inputs and results */
    char source[512]; /* the scenario's name, for summary.json */
    hdd_rotordyn_model *model;
    hdd_rotordyn_opts opts;
    hdd_rotordyn_plan *plan;
    size_t nin;     /* input nodes (nodes_z) */
    double *speeds; /* Campbell speeds, rad/s */
    size_t nspeeds;
    double *harmonics;
    size_t nh;
    double mode_speed; /* rad/s: the mode-shape outputs show the Campbell speed nearest it (-1: the last) */
    size_t mode_plots; /* modes drawn in whirl_modes_3d.png (0: none) */
    hdd_rd_unbalance *unb;
    size_t nunb;
    double *rspeeds; /* response speeds, rad/s */
    size_t nresp;
    int plot_png, plot_svg;
    /* the view hdd_rotordyn_job_results gives, kept here as create and run fill it: refine (mesh
     * nodes per input node interval), operating (rad/s, -1: not given) and zeta_tol from the
     * scenario; the onset, max_residual, torsion (rotor.torsion), nchain and the views of
     * rspeeds, resp_re, resp_im, chain_hz below */
    hdd_rd_results res;
    /* results */
    hdd_rd_campbell *camp;
    hdd_rd_critical *crit;
    size_t ncrit;
    double *resp_re, *resp_im; /* nresp x 4 nnodes */
    double complete_zeta; /* the least hdd_rd_modes.complete_zeta over the Campbell speeds (1: dense) */
    double complete_zeta_rpm; /* the speed where it is least, rpm */
    double *chain_hz[2];      /* HDD_RD_TORSION, HDD_RD_AXIAL: opts.nmodes values each (res.torsion) */
};

/* modes.vtu (write_vtu.c): the index of the Campbell speed that it and the mode plots show
 * (the one nearest output.modes_rpm, else the operating speed, else the last), and the writer. */
size_t rd_vtu_speed(const hdd_rotordyn_job *job);
int rd_write_vtu(const hdd_rotordyn_job *job, FILE *f, hdd_error *err);

#endif
