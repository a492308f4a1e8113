/* reproduce_beyond.c: the parts of the report that go past the thesis: the work-precision
 * diagram of the four integrators on the base case (R = 1e-2, one seek, 10 revolutions), and
 * (when the stability module is present) the bifurcation diagram and stability maps. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hddyn/actuator.h"
#include "hddyn/plot.h"
#include "reproduce_internal.h"

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct wp_point {
    double err, cpu_per_rev;
    int unstable; /* the run grew without bound (HDD_EUNSTABLE): no numbers, not plotted */
} wp_point;

/* Runs one configuration; error = max over the reference grid of |Y_p - Y_p,ref| and
 * |E_h - E_h,ref| (normalised), CPU seconds per simulated revolution (best of repeats). */
static int wp_run(const hdd_actuator_params *p, hdd_actuator_method m, double dt, double rtol, const double *ref,
                  size_t nref, double ref_dt, wp_point *out, hdd_error *err)
{
    hdd_actuator_options o;
    hdd_actuator_options_default(&o);
    o.method = m;
    o.dt = dt;
    o.revolutions = 10;
    o.rtol = rtol;
    o.atol = rtol * 1e-2;
    o.reference = 0;
    o.keep_history = 1;
    o.max_events_per_step = 100000;
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *w = NULL;
    int rc = hdd_actuator_plan_create(p, &o, &plan, err);
    if (!rc) rc = hdd_actuator_work_create(plan, &w, err);
    double best = HUGE_VAL, spent = 0;
    out->unstable = 0;
    for (int rep = 0; !rc && rep < 50 && (rep < 2 || spent < 0.05); rep++) {
        double t0 = cpu_now();
        hdd_error ex;
        hdd_error_init(&ex, hdd_error_allocator(err));
        rc = hdd_actuator_execute(plan, w, NULL, NULL, &ex);
        if (rc == HDD_EUNSTABLE) {
            out->unstable = 1;
            out->err = out->cpu_per_rev = NAN;
            hdd_actuator_work_free(w);
            hdd_actuator_plan_free(plan);
            return HDD_OK;
        }
        if (rc) hdd_error_set(err, rc, NULL, 0, "%s", ex.msg);
        double t = cpu_now() - t0;
        spent += t;
        if (t < best) best = t;
    }
    if (!rc) {
        const hdd_actuator_result *res = hdd_actuator_work_result(w);
        double e = 0;
        /* compare at times common to both grids */
        size_t stride_run = dt < ref_dt ? (size_t)llround(ref_dt / dt) : 1;
        size_t stride_ref = dt > ref_dt ? (size_t)llround(dt / ref_dt) : 1;
        for (size_t i = 0, j = 0; i < res->nhistory && j < nref; i += stride_run, j += stride_ref) {
            const double *a = res->history + i * HDD_ACTUATOR_HIST_COLS, *b = ref + j * HDD_ACTUATOR_HIST_COLS;
            e = fmax(e, fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
        }
        out->err = e;
        out->cpu_per_rev = best / o.revolutions;
    }
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(plan);
    return rc;
}

/* The error and CPU cells of a point: its numbers, or "unstable" (never an unbounded run's numbers). */
static void wp_cells(const wp_point *p, char err_cell[48], char cpu_cell[48])
{
    if (p->unstable) {
        snprintf(err_cell, 48, "unstable (unbounded)");
        snprintf(cpu_cell, 48, "-");
        return;
    }
    snprintf(err_cell, 48, "%.3g", p->err);
    snprintf(cpu_cell, 48, "%.3g", p->cpu_per_rev);
}

static int work_precision(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_actuator_params p;
    hdd_actuator_params_default(&p);
    /* reference: the exact method (independent of its output step) */
    hdd_actuator_options o;
    hdd_actuator_options_default(&o);
    o.reference = 0;
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *w = NULL;
    int rc = hdd_actuator_plan_create(&p, &o, &plan, err);
    if (!rc) rc = hdd_actuator_work_create(plan, &w, err);
    if (!rc) rc = hdd_actuator_execute(plan, w, NULL, NULL, err);
    if (rc) {
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(plan);
        return rc;
    }
    const hdd_actuator_result *ref = hdd_actuator_work_result(w);
    static const double dts[] = {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4};
    static const double tols[] = {1e-4, 1e-6, 1e-8, 1e-10};
    enum { NDT = sizeof dts / sizeof dts[0], NTOL = sizeof tols / sizeof tols[0] };
    wp_point th[NDT], rk[NDT], cv[NTOL], ex[3];
    static const double exdts[3] = {1e-2, 1e-3, 1e-4};
    for (size_t i = 0; i < NDT && !rc; i++) rc = wp_run(&p, HDD_ACTUATOR_THESIS, dts[i], 0, ref->history, ref->nhistory, o.dt, &th[i], err);
    for (size_t i = 0; i < NDT && !rc; i++) rc = wp_run(&p, HDD_ACTUATOR_RKGILL, dts[i], 0, ref->history, ref->nhistory, o.dt, &rk[i], err);
    for (size_t i = 0; i < NTOL && !rc; i++) rc = wp_run(&p, HDD_ACTUATOR_CVODE, 1e-3, tols[i], ref->history, ref->nhistory, o.dt, &cv[i], err);
    /* the exact method against itself at another output step: its error is round-off */
    for (size_t i = 0; i < 3 && !rc; i++) rc = wp_run(&p, HDD_ACTUATOR_EXACT, exdts[i], 0, ref->history, ref->nhistory, o.dt, &ex[i], err);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(plan);
    if (rc) return rc;
    double x[4][NDT], y[4][NDT];
    size_t n[4] = {NDT, NDT, NTOL, 3};
    n[0] = n[1] = n[2] = 0; /* unstable runs are left out of the plot (the table says why) */
    for (size_t i = 0; i < NDT; i++) {
        if (!th[i].unstable) {
            x[0][n[0]] = th[i].cpu_per_rev;
            y[0][n[0]++] = fmax(th[i].err, 1e-16);
        }
        if (!rk[i].unstable) {
            x[1][n[1]] = rk[i].cpu_per_rev;
            y[1][n[1]++] = fmax(rk[i].err, 1e-16);
        }
    }
    for (size_t i = 0; i < NTOL; i++) {
        if (cv[i].unstable) continue;
        x[2][n[2]] = cv[i].cpu_per_rev;
        y[2][n[2]++] = fmax(cv[i].err, 1e-16);
    }
    /* the exact method at the reference's own step has error 0 by construction: not plotted */
    n[3] = 0;
    for (size_t i = 0; i < 3; i++) {
        if (exdts[i] == o.dt || ex[i].unstable) continue;
        x[3][n[3]] = ex[i].cpu_per_rev;
        y[3][n[3]++] = fmax(ex[i].err, 1e-16);
    }
    hdd_series s[4] = {{x[0], y[0], n[0], "thesis (2.30-2.33), dt 1e-2..1e-4", 2},
                       {x[1], y[1], n[1], "Runge-Kutta-Gill, dt 1e-2..1e-4", 2},
                       {x[2], y[2], n[2], "CVODE + root finding, rtol 1e-4..1e-10", 2},
                       {x[3], y[3], n[3], "exact (matrix exponential + events)", 2}};
    hdd_plot_spec spec = {"Work-precision: base case R = 1e-2, one seek, 10 revolutions",
                          "CPU seconds per simulated revolution", "max error in Y#dp#u, E#dh#u (normalised)", 1, 1,
                          800, 520};
    const char *tmp;
    rc = hdd_outset_path(os, "beyond/work_precision.png", &tmp, err);
    if (!rc) rc = hdd_plot_lines(tmp, &spec, s, 4, err);
    if (rc) return rc;
    hdd_report_subsection(r, "Work-precision diagram of the integrators");
    hdd_report_text(r, "Error against the exact solution (the exact method at dt = 1e-3, which does not depend on its "
                       "output step) over 10 revolutions of the base case, against CPU time per simulated revolution "
                       "(best of repeated runs, this machine). Neither fixed-step method locates the contact "
                       "transitions (the thesis's method also holds the forcing at the start of each step), so both "
                       "converge slowly and irregularly at this clearance; the table gives the numbers.");
    hdd_report_figure(r, "beyond/work_precision.png", "Work-precision diagram: error against CPU time for the four methods");
    char cells[2 * NDT + NTOL + 3][4][48];
    const char *cp[(2 * NDT + NTOL + 3) * 4];
    size_t row = 0;
    for (size_t i = 0; i < NDT; i++, row++) {
        snprintf(cells[row][0], 48, "thesis");
        snprintf(cells[row][1], 48, "dt = %g", dts[i]);
        wp_cells(&th[i], cells[row][2], cells[row][3]);
    }
    for (size_t i = 0; i < NDT; i++, row++) {
        snprintf(cells[row][0], 48, "rkgill");
        snprintf(cells[row][1], 48, "dt = %g", dts[i]);
        wp_cells(&rk[i], cells[row][2], cells[row][3]);
    }
    for (size_t i = 0; i < NTOL; i++, row++) {
        snprintf(cells[row][0], 48, "cvode");
        snprintf(cells[row][1], 48, "rtol = %g", tols[i]);
        wp_cells(&cv[i], cells[row][2], cells[row][3]);
    }
    for (size_t i = 0; i < 3; i++, row++) {
        snprintf(cells[row][0], 48, "exact");
        snprintf(cells[row][1], 48, exdts[i] == o.dt ? "dt = %g (the reference)" : "dt = %g", exdts[i]);
        wp_cells(&ex[i], cells[row][2], cells[row][3]);
    }
    for (size_t i = 0; i < row; i++)
        for (size_t c = 0; c < 4; c++) cp[i * 4 + c] = cells[i][c];
    const char *hdr[] = {"method", "setting", "max error", "CPU s / revolution"};
    hdd_report_table(r, "Work-precision data", 4, hdr, row, cp);
    return HDD_OK;
}

int hdd_repro_beyond(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_report_section(r, "beyond", "Beyond the thesis");
    int rc = work_precision(r, os, err);
    if (rc) return rc;
    return hdd_repro_beyond_stability(r, os, err);
}
