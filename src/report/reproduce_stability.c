/* reproduce_stability.c: the stability part of "Beyond the thesis": the linear regimes'
 * modes, the servo stability map (least damping ratio of the contact regime over Omega2 x
 * eta2 with the stability boundary), the bifurcation diagram against R (Poincare samples once
 * per revolution), and Floquet multipliers of periodic orbits. The same library calls as
 * `hddyn stability`, on the same default grids. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "hddyn/stability.h"
#include "reproduce_internal.h"

static int make_plan(const char *const *specs, size_t n, hdd_sweep_plan **out, hdd_error *err)
{
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_plan_create(keys, nk, out, err);
    for (size_t i = 0; !rc && i < n; i++) rc = hdd_sweep_plan_add(*out, specs[i], err);
    if (!rc) rc = hdd_sweep_plan_finish(*out, err);
    return rc;
}

static int modes_table(hdd_report *r, hdd_error *err)
{
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    hdd_stability_mode mc[4], mf[4];
    int rc = hdd_stability_modes(&p, 1, mc, err);
    if (!rc) rc = hdd_stability_modes(&p, 0, mf, err);
    if (rc) return rc;
    char c[8][5][40];
    const char *cells[8 * 5];
    for (size_t i = 0; i < 8; i++) {
        const hdd_stability_mode *m = i < 4 ? &mc[i] : &mf[i - 4];
        snprintf(c[i][0], 40, "%s", i < 4 ? "contact" : "free flight");
        snprintf(c[i][1], 40, "%.4g %+.4gi", m->re, m->im);
        snprintf(c[i][2], 40, "%.1f", m->freq_hz);
        snprintf(c[i][3], 40, "%.1f", m->damped_freq_hz);
        if (isnan(m->damping_ratio)) snprintf(c[i][4], 40, "- (rigid drift)");
        else snprintf(c[i][4], 40, "%.4f", m->damping_ratio);
        for (size_t k = 0; k < 5; k++)
            if (k < 4 || rc == HDD_OK) cells[i * 5 + k] = c[i][k];
    }
    const char *hdr[] = {"regime", "eigenvalue (1/rev)", "natural frequency (Hz)", "damped frequency (Hz)",
                         "damping ratio"};
    hdd_report_table(r, "Linear regimes of the base configuration: eigenvalues of the state matrices", 5, hdr, 8, cells);
    return HDD_OK;
}

static int stability_map(hdd_report *r, hdd_outset *os, const hdd_sweep_actuator *act, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    const char *specs[2] = {"servo.Omega2=lin:1:40:79", "servo.eta2=lin:0:30:61"};
    hdd_sweep_plan *p = NULL;
    int rc = make_plan(specs, 2, &p, err);
    if (rc) return rc;
    size_t nx = hdd_sweep_plan_grid_n(p, 0), ny = hdd_sweep_plan_grid_n(p, 1), n = nx * ny;
    double *least = hdd_mem_malloc(al, n * sizeof(double)), *z = hdd_mem_malloc(al, n * sizeof(double));
    double *x = hdd_mem_malloc(al, nx * sizeof(double)), *y = hdd_mem_malloc(al, ny * sizeof(double));
    if (!least || !z || !x || !y) rc = hdd_error_nomem(err);
    if (!rc) rc = hdd_stability_map(act, p, 1, least, err);
    size_t unstable = 0;
    double lmin = HUGE_VAL;
    if (!rc) {
        for (size_t i = 0; i < nx; i++) x[i] = hdd_sweep_plan_grid_value(p, 0, i);
        for (size_t j = 0; j < ny; j++) y[j] = hdd_sweep_plan_grid_value(p, 1, j);
        for (size_t k = 0; k < n; k++) {
            z[hdd_sweep_plan_grid_index(p, k, 0) + nx * hdd_sweep_plan_grid_index(p, k, 1)] = least[k];
            unstable += least[k] < 0;
            lmin = fmin(lmin, least[k]);
        }
        const char *tmp;
        hdd_plot_spec s = {"least damping ratio of the contact regime (black line: 0, the stability boundary)",
                           "#gW#d2#u (servo position gain)", "#gy#d2#u (servo velocity gain)", 0, 0, 800, 560};
        rc = hdd_outset_path(os, "beyond/stability_map.png", &tmp, err);
        if (!rc) rc = hdd_plot_map(tmp, &s, x, nx, y, ny, z, "least damping ratio", 1, 0.0, err);
    }
    if (!rc) {
        hdd_report_subsection(r, "Servo stability map");
        hdd_report_text(r,
                        "Least damping ratio over the modes of the contact regime for Omega2 = 1..40 and eta2 = 0..30 "
                        "(%zu points; command: hddyn stability --parts map). %zu points are unstable; the smallest "
                        "least damping ratio on the map is %.4f. The base design (Omega2 = 11.90, eta2 = 5.64) has "
                        "least damping ratio 0.0322 (the bearing mode).",
                        n, unstable, lmin);
        hdd_report_figure(r, "beyond/stability_map.png",
                          "Servo stability map: least damping ratio of the contact regime over the servo gains");
    }
    hdd_mem_free(al, least);
    hdd_mem_free(al, z);
    hdd_mem_free(al, x);
    hdd_mem_free(al, y);
    hdd_sweep_plan_free(p);
    return rc;
}

static int bifurcation(hdd_report *r, hdd_outset *os, const hdd_sweep_actuator *act, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    const char *spec = "bearing.R=log:1e-5:1e-1:81";
    const size_t transient = 60, ns = 16;
    hdd_sweep_plan *p = NULL;
    int rc = make_plan(&spec, 1, &p, err);
    if (rc) return rc;
    size_t n = hdd_sweep_plan_npoints(p);
    double *Yp = hdd_mem_malloc(al, n * ns * sizeof(double)), *Eh = hdd_mem_malloc(al, n * ns * sizeof(double));
    double *x = hdd_mem_malloc(al, n * ns * sizeof(double)), *yy = hdd_mem_malloc(al, n * ns * sizeof(double));
    int *st = hdd_mem_malloc(al, n * sizeof(int));
    if (!Yp || !Eh || !x || !yy || !st) rc = hdd_error_nomem(err);
    hdd_error perr;
    hdd_error_init(&perr, hdd_error_allocator(err));
    hdd_stability_bif_opts bo;
    hdd_stability_bif_opts_default(&bo);
    bo.transient_revs = transient;
    bo.nsamples = ns;
    if (!rc) rc = hdd_stability_bifurcation(act, p, &bo, Yp, Eh, st, &perr, err);
    size_t failed = 0;
    for (size_t q = 0; !rc && q < 2; q++) {
        const double *v = q ? Eh : Yp;
        size_t k = 0;
        for (size_t i = 0; i < n; i++) {
            if (q == 0) failed += st[i] != 0;
            for (size_t j = 0; j < ns; j++)
                if (isfinite(v[i * ns + j])) {
                    x[k] = hdd_sweep_plan_value(p, i, 0);
                    yy[k++] = v[i * ns + j];
                }
        }
        const char *tmp;
        hdd_plot_spec s = {"Poincare samples once per revolution after 60 revolutions", "R = r/a",
                           q ? "E#dh#u (Poincare)" : "Y#dp#u (Poincare)", 1, 0, 800, 480};
        hdd_series ser = {x, yy, k, NULL, 1};
        rc = hdd_outset_path(os, q ? "beyond/bifurcation_Eh.png" : "beyond/bifurcation_Yp.png", &tmp, err);
        if (!rc) rc = hdd_plot_lines(tmp, &s, &ser, 1, err);
    }
    if (!rc) {
        hdd_report_subsection(r, "Bifurcation diagram against the clearance");
        hdd_report_text(r,
                        "For 81 clearances R = 1e-5..1e-1 (log-spaced), 60 revolutions from rest, then 16 Poincare "
                        "samples once per revolution of Y_p and E_h (command: hddyn stability --parts bifurcation). "
                        "One point per sample value: a single dot per R is a 1-periodic response, several dots a "
                        "subharmonic or aperiodic one.%s",
                        failed ? " Some points failed and are left out." : "");
        hdd_report_figure(r, "beyond/bifurcation_Yp.png", "Bifurcation diagram: Poincare samples of Y_p against R");
        hdd_report_figure(r, "beyond/bifurcation_Eh.png", "Bifurcation diagram: Poincare samples of E_h against R");
    }
    HDD_MEM_FREE_ALL(al, Yp, Eh, x, yy, st);
    hdd_sweep_plan_free(p);
    return rc;
}

static int floquet(hdd_report *r, hdd_error *err)
{
    static const double Rs[] = {0.0, 1e-4, 1e-3, 1e-2};
    char c[4][5][96];
    const char *cells[4 * 5];
    for (size_t i = 0; i < 4; i++) {
        hdd_actuator_params p;
        hdd_actuator_params_default(&p);
        p.nd.R = Rs[i];
        p.dim.r = Rs[i] * p.dim.a;
        int rc = hdd_actuator_params_derive(&p, HDD_ACTUATOR_FROM_DIM, err);
        if (rc) return rc;
        hdd_actuator_options o;
        hdd_actuator_options_default(&o);
        o.reference = 0;
        hdd_floquet_opts fo;
        hdd_floquet_opts_default(&fo);
        hdd_floquet_result fr;
        hdd_error e2;
        hdd_error_init(&e2, hdd_error_allocator(err));
        snprintf(c[i][0], 96, "%g", Rs[i]);
        rc = hdd_stability_floquet(&p, &o, &fo, &fr, &e2);
        if (rc == HDD_OK) {
            snprintf(c[i][1], 96, "%zu", fr.period_rev);
            snprintf(c[i][2], 96, "%zu", fr.transitions);
            snprintf(c[i][3], 96, "%.6f (%.4g%+.4gi)", fr.max_modulus, fr.mult_re[0], fr.mult_im[0]);
            snprintf(c[i][4], 96, "%s", fr.stable ? "stable" : "unstable");
        } else if (rc == HDD_ENOCONV || rc == HDD_ENUMERIC) {
            snprintf(c[i][1], 96, "none found");
            snprintf(c[i][2], 96, "-");
            snprintf(c[i][3], 96, "-");
            cells[i * 5 + 4] = hdd_report_strf(r, "%s", e2.msg); /* the whole reason */
        } else {
            return hdd_error_set(err, rc, NULL, 0, "Floquet analysis at R = %g: %s", Rs[i], e2.msg);
        }
        for (size_t k = 0; k < 5; k++)
            if (k < 4 || rc == HDD_OK) cells[i * 5 + k] = c[i][k];
    }
    const char *hdr[] = {"R", "orbit period (rev)", "transitions per period", "largest Floquet multiplier |mu|",
                         "verdict"};
    hdd_report_subsection(r, "Periodic steady state and Floquet multipliers");
    hdd_report_text(r, "The periodic orbit after the seek is found by shooting; its Floquet multipliers are the "
                       "eigenvalues of the monodromy matrix, built from the regime exponentials and a saltation "
                       "matrix at each contact transition (docs/theory.md section 4). At R = 0 they equal "
                       "exp(lambda_i T) of the contact regime (a unit test asserts it).");
    hdd_report_table(r, "Floquet analysis of the base configuration at four clearances", 5, hdr, 4, cells);
    return HDD_OK;
}

int hdd_repro_beyond_stability(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_sweep_actuator *act = NULL;
    int rc = hdd_sweep_actuator_create(NULL, NULL, 0, &act, err);
    if (!rc) rc = modes_table(r, err);
    if (!rc) rc = stability_map(r, os, act, err);
    if (!rc) rc = bifurcation(r, os, act, err);
    if (!rc) rc = floquet(r, err);
    hdd_sweep_actuator_free(act);
    return rc;
}
