/* job.c: the `hddyn spindle` analysis as a library job: scenario keys (thesis Table 4.1 and
 * the reconstruction of docs/theory.md section 0.3 as defaults), model construction and validation, modal analysis,
 * critical-speed margins and the forced response over a speed range. Writing is in write.c. */
#include <math.h>
#include <string.h>

#include "hddyn/rotor.h"
#include "job_internal.h"

#define INF HUGE_VAL

const hdd_key_spec hdd_spindle_keys[] = {
    {"spindle", "n", HDD_KEY_INT, "1", "8", 1, HDD_ROTOR_MAX_STATIONS, 0, NULL, NULL, "number of disk stations", 0, 0},
    {"spindle", "model", HDD_KEY_ENUM, "", "auto", 0, 0, 0, "auto|geometry|stations", NULL,
     "build the chains from [geometry] or from the [stations] arrays; auto: stations when stations.mass is given", 0,
     0},
    {"spindle", "rpm", HDD_KEY_REAL, "rpm", "3000", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "operating speed", 500,
     30000},
    {"spindle", "margin_required", HDD_KEY_REAL, "1", "0.2", 0, INF, 0, NULL, NULL,
     "required separation of every natural frequency above the operating speed, as a fraction (0.2 = 20%)", 0, 0},
    {"spindle", "k9_whirl", HDD_KEY_REAL, "N/m", "0", 0, INF, 0, NULL, NULL,
     "free-end stiffness K9 tying station n to ground in whirl (thesis: 0)", 0, 0},
    {"spindle", "k9_torsion", HDD_KEY_REAL, "N m/rad", "0", 0, INF, 0, NULL, NULL,
     "free-end stiffness tying station n to ground in torsion", 0, 0},
    {"geometry", "D", HDD_KEY_REAL, "m", "0.0635", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "shaft diameter", 0.001, 0.2},
    {"geometry", "E", HDD_KEY_REAL, "Pa", "68.6e9", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "shaft Young's modulus",
     1e+09, 1e+12},
    {"geometry", "G", HDD_KEY_REAL, "Pa", "26.5e9", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "shaft shear modulus", 1e+09,
     5e+11},
    {"geometry", "L1", HDD_KEY_REAL, "m", "0.032", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "length of segment 1 (support to disk 1)", 0.001, 0.2},
    {"geometry", "L2", HDD_KEY_REAL, "m", "0.028", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "length of segments 2..n (disk to disk)", 0.001, 0.2},
    {"geometry", "R", HDD_KEY_REAL, "m", "0.105", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "disk radius", 0.01, 0.2},
    {"geometry", "thickness", HDD_KEY_REAL, "m", "0.00066", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "disk thickness",
     0.0001, 0.005},
    {"geometry", "rho", HDD_KEY_REAL, "kg/m^3", "2710", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL, "disk density", 500,
     25000},
    {"stations", "mass", HDD_KEY_REAL_LIST, "kg", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "disk masses, one per station (whirl)", 0.0001, 5},
    {"stations", "inertia", HDD_KEY_REAL_LIST, "kg m^2", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "disk polar moments of inertia, one per station (torsion)", 1e-08, 0.1},
    {"stations", "k_whirl", HDD_KEY_REAL_LIST, "N/m", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "whirl segment stiffnesses: ground-disk 1, then disk i-1 to disk i", 1000, 1e+11},
    {"stations", "k_torsion", HDD_KEY_REAL_LIST, "N m/rad", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "torsion segment stiffnesses, same layout", 1, 1e+08},
    {"stations", "z", HDD_KEY_REAL_LIST, "m", NULL, -INF, INF, 0, NULL, NULL,
     "axial station positions for plots (default 1, 2, ..., n)", 0, 0},
    {"damping", "zeta", HDD_KEY_REAL_LIST, "1", "0.01", 0, 1, HDD_KEY_MAX_OPEN, NULL, NULL,
     "modal damping ratio of the whirl modes: one value, or one per mode", 0, 0},
    {"damping", "zeta_torsion", HDD_KEY_REAL_LIST, "1", NULL, 0, 1, HDD_KEY_MAX_OPEN, NULL, NULL,
     "modal damping ratio of the torsion modes (default: damping.zeta)", 0, 0},
    {"unbalance", "me", HDD_KEY_REAL_LIST, "kg m", "5e-7", 0, INF, 0, NULL, NULL,
     "unbalance m_i e_i of each disk: one value for all, or one per disk (5e-7 ~ ISO G2.5 at 3000 rpm)", 0, 0.001},
    {"unbalance", "phase_deg", HDD_KEY_REAL_LIST, "deg", "0", -INF, INF, 0, NULL, NULL,
     "angular position of each disk's unbalance: one value for all, or one per disk", 0, 0},
    {"torque", "amplitude", HDD_KEY_REAL, "N m", "0.01", 0, INF, 0, NULL, NULL,
     "motor torque fluctuation amplitude at station 1 (0-to-peak)", 0, 10},
    {"torque", "order", HDD_KEY_REAL, "1", "1", 0, INF, HDD_KEY_MIN_OPEN, NULL, "torque_freq",
     "torque fluctuation frequency as a multiple of the running speed", 0, 0},
    {"torque", "freq_hz", HDD_KEY_REAL, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, "torque_freq",
     "fixed torque fluctuation frequency", 0, 0},
    {"response", "rpm_min", HDD_KEY_REAL, "rpm", "300", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "lowest running speed of the response sweep", 0, 0},
    {"response", "rpm_max", HDD_KEY_REAL, "rpm", "30000", 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "highest running speed of the response sweep", 0, 0},
    {"response", "points", HDD_KEY_INT, "1", "200", 1, 1000000, 0, NULL, NULL, "number of speeds (linear spacing)", 0,
     0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
};
const size_t hdd_spindle_nkeys = sizeof hdd_spindle_keys / sizeof hdd_spindle_keys[0];

/* Reads a per-station list: 1 value (broadcast) or n values when allow_one, else exactly n. */
static int station_list(const hdd_scenario *sc, const char *sec, const char *key, size_t n, int allow_one, double *dst,
                        hdd_error *err)
{
    const double *v;
    size_t k;
    hdd_scenario_list(sc, sec, key, &v, &k);
    if (k == n) {
        memcpy(dst, v, n * sizeof(double));
        return HDD_OK;
    }
    if (allow_one && k == 1) {
        for (size_t i = 0; i < n; i++)
            dst[i] = v[0];
        return HDD_OK;
    }
    if (k == 0) return hdd_scenario_fail(sc, sec, key, err, "is required (%zu values, one per station)", n);
    return hdd_scenario_fail(sc, sec, key, err, "has %zu values; the model has %zu stations%s", k, n,
                             allow_one ? " (give one value for all, or one per station)" : "");
}

/* Frees what a run made (the job is as created again: no result to write). */
static void drop_results(hdd_spindle_job *job)
{
    const hdd_allocator *a = &job->alloc;
    hdd_rotor_plan_free(job->plan);
    HDD_MEM_FREE_ALL(a, job->speeds, job->resp, job->margin[0], job->margin[1]);
    job->plan = NULL;
    job->speeds = job->resp = NULL;
    job->margin[0] = job->margin[1] = NULL;
}

void hdd_spindle_job_free(hdd_spindle_job *job)
{
    if (!job) return;
    const hdd_allocator a = job->alloc;
    hdd_rotor_model_free(job->model);
    drop_results(job);
    HDD_MEM_FREE_ALL(&a, job->me, job->phase, job->zw, job->zt);
    hdd_mem_free_strings(&a, job->warnings, job->nwarnings);
    hdd_mem_free(&a, job);
}

int hdd_spindle_job_create(const hdd_scenario *sc, hdd_spindle_job **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    hdd_spindle_job *job = hdd_mem_calloc(ta, 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *ta;
    const hdd_allocator *a = &job->alloc; /* what the job keeps */
    int rc = HDD_OK;
    size_t n = (size_t)hdd_scenario_real(sc, "spindle", "n");
    const char *model = hdd_scenario_text(sc, "spindle", "model");
    int use_stations = strcmp(model, "stations") == 0 ||
                       (strcmp(model, "auto") == 0 && hdd_scenario_source(sc, "stations", "mass") != HDD_SRC_NONE);
    static const char *geo_keys[] = {"D", "E", "G", "L1", "L2", "R", "thickness", "rho"};
    static const char *st_keys[] = {"mass", "inertia", "k_whirl", "k_torsion", "z"};
    if (use_stations) {
        for (size_t i = 0; i < 8; i++) {
            hdd_key_source s = hdd_scenario_source(sc, "geometry", geo_keys[i]);
            if (s == HDD_SRC_FILE || s == HDD_SRC_SET) {
                rc = hdd_scenario_fail(sc, "geometry", geo_keys[i], err,
                                       "the model is built from [stations]; remove [geometry] keys or set "
                                       "spindle.model = geometry");
                goto fail;
            }
        }
        rc = hdd_rotor_model_create(n, &job->model, err);
        if (rc) goto fail;
        if ((rc = station_list(sc, "stations", "mass", n, 0, job->model->mass, err)) ||
            (rc = station_list(sc, "stations", "inertia", n, 0, job->model->inertia, err)) ||
            (rc = station_list(sc, "stations", "k_whirl", n, 0, job->model->k_whirl, err)) ||
            (rc = station_list(sc, "stations", "k_torsion", n, 0, job->model->k_torsion, err)))
            goto fail;
        if (hdd_scenario_source(sc, "stations", "z") != HDD_SRC_NONE) {
            if ((rc = station_list(sc, "stations", "z", n, 0, job->model->z, err))) goto fail;
        } else {
            for (size_t i = 0; i < n; i++)
                job->model->z[i] = (double)(i + 1);
        }
        job->from_geometry = 0;
    } else {
        for (size_t i = 0; i < 5; i++) {
            if (hdd_scenario_source(sc, "stations", st_keys[i]) != HDD_SRC_NONE) {
                rc = hdd_scenario_fail(sc, "stations", st_keys[i], err,
                                       "spindle.model = geometry: [stations] arrays are not used; remove them or set "
                                       "spindle.model = stations");
                goto fail;
            }
        }
        hdd_rotor_geometry g = {n,
                                hdd_scenario_real(sc, "geometry", "D"),
                                hdd_scenario_real(sc, "geometry", "E"),
                                hdd_scenario_real(sc, "geometry", "G"),
                                hdd_scenario_real(sc, "geometry", "L1"),
                                hdd_scenario_real(sc, "geometry", "L2"),
                                hdd_scenario_real(sc, "geometry", "R"),
                                hdd_scenario_real(sc, "geometry", "thickness"),
                                hdd_scenario_real(sc, "geometry", "rho")};
        rc = hdd_rotor_model_from_geometry(&g, &job->model, err);
        if (rc) goto fail;
        job->from_geometry = 1;
        job->geometry = g;
    }
    job->model->k9_whirl = hdd_scenario_real(sc, "spindle", "k9_whirl");
    job->model->k9_torsion = hdd_scenario_real(sc, "spindle", "k9_torsion");

    job->me = hdd_mem_malloc(a, n * sizeof(double));
    job->phase = hdd_mem_malloc(a, n * sizeof(double));
    job->zw = hdd_mem_malloc(a, n * sizeof(double));
    job->zt = hdd_mem_malloc(a, n * sizeof(double));
    if (!job->me || !job->phase || !job->zw || !job->zt) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    if ((rc = station_list(sc, "unbalance", "me", n, 1, job->me, err)) ||
        (rc = station_list(sc, "unbalance", "phase_deg", n, 1, job->phase, err)) ||
        (rc = station_list(sc, "damping", "zeta", n, 1, job->zw, err)))
        goto fail;
    if (hdd_scenario_source(sc, "damping", "zeta_torsion") != HDD_SRC_NONE) {
        if ((rc = station_list(sc, "damping", "zeta_torsion", n, 1, job->zt, err))) goto fail;
    } else {
        memcpy(job->zt, job->zw, n * sizeof(double));
    }
    job->ex.me = job->me;
    job->ex.phase_deg = job->phase;
    job->ex.zeta_whirl = job->zw;
    job->ex.zeta_torsion = job->zt;
    job->ex.torque_amp = hdd_scenario_real(sc, "torque", "amplitude");
    job->ex.torque_order =
        hdd_scenario_source(sc, "torque", "order") != HDD_SRC_NONE ? hdd_scenario_real(sc, "torque", "order") : 0.0;
    job->ex.torque_freq_hz =
        hdd_scenario_source(sc, "torque", "freq_hz") != HDD_SRC_NONE ? hdd_scenario_real(sc, "torque", "freq_hz") : 0.0;
    job->rpm = hdd_scenario_real(sc, "spindle", "rpm");
    job->margin_required = hdd_scenario_real(sc, "spindle", "margin_required");
    job->rpm_min = hdd_scenario_real(sc, "response", "rpm_min");
    job->rpm_max = hdd_scenario_real(sc, "response", "rpm_max");
    job->npoints = (size_t)hdd_scenario_real(sc, "response", "points");
    if (job->rpm_max < job->rpm_min) {
        rc = hdd_scenario_fail(sc, "response", "rpm_max", err, "%g is below response.rpm_min = %g", job->rpm_max,
                               job->rpm_min);
        goto fail;
    }
    if (job->npoints > 1 && job->rpm_max == job->rpm_min) {
        rc = hdd_scenario_fail(sc, "response", "points", err, "%zu points over an empty speed range", job->npoints);
        goto fail;
    }
    if ((double)job->npoints * (double)n > 1.0e7) {
        rc = hdd_scenario_fail(sc, "response", "points", err,
                               "%zu speeds x %zu stations = %.3g response rows exceeds the limit of 1e7", job->npoints,
                               n, (double)job->npoints * (double)n);
        goto fail;
    }
    const char *plots = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(plots, "png") == 0 || strcmp(plots, "both") == 0;
    job->plot_svg = strcmp(plots, "svg") == 0 || strcmp(plots, "both") == 0;
    rc = hdd_rotor_model_validate(job->model, err);
    if (rc) goto fail;
    /* plausibility warnings (values far outside real drives) go into summary.json */
    if ((rc = hdd_scenario_warnings_copy(sc, a, &job->warnings, &job->nwarnings, err))) goto fail;
    *out = job;
    return HDD_OK;
fail:
    hdd_spindle_job_free(job);
    return rc;
}

#define INTERRUPTED(err) hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted")

/* The run: what it keeps in the job comes from the job's allocator (the plan through the context
 * own), the temporaries (the direct solve's vector and the workspace) from the caller's err. */
static int spindle_solve(hdd_spindle_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *own,
                         hdd_error *err)
{
    size_t n = job->model->n;
    const hdd_allocator *a = &job->alloc, *ta = hdd_error_allocator(err);
    if (cancel && *cancel) return INTERRUPTED(err);
    int rc = hdd_rotor_plan_create(job->model, &job->ex, &job->plan, own);
    if (rc) return hdd_error_set(err, rc, own->file[0] ? own->file : NULL, own->line, "%s", own->msg);
    const hdd_rotor_modes *mw = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_TORSION);
    /* Verification the user can see: residuals at round-off, M-orthonormal modes. */
    const double tol = 1e-8; /* far above round-off (~1e-15 n), far below any modelling error */
    if (mw->residual > tol || mt->residual > tol || mw->orth_error > tol || mt->orth_error > tol)
        return hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                             "eigen solution failed its check: residual %.3g / %.3g, orthonormality %.3g / %.3g",
                             mw->residual, mt->residual, mw->orth_error, mt->orth_error);
    job->margin[0] = hdd_mem_malloc(a, n * sizeof(hdd_rotor_margin));
    job->margin[1] = hdd_mem_malloc(a, n * sizeof(hdd_rotor_margin));
    if (!job->margin[0] || !job->margin[1]) return hdd_error_nomem(err);
    for (size_t k = 0; k < n; k++) {
        hdd_rotor_margin_compute(mw->freq_hz[k], job->rpm, &job->margin[0][k]);
        hdd_rotor_margin_compute(mt->freq_hz[k], job->rpm, &job->margin[1][k]);
    }
    job->speeds = hdd_mem_malloc(a, job->npoints * sizeof(double));
    job->resp = hdd_mem_malloc(a, job->npoints * n * 4 * sizeof(double));
    double *d = hdd_mem_malloc(ta, 4 * n * sizeof(double));
    hdd_rotor_work *w = NULL;
    if (!job->speeds || !job->resp || !d || hdd_rotor_work_create(job->plan, &w, err)) {
        hdd_mem_free(ta, d);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for the response");
    }
    job->modal_direct_diff = 0;
    for (size_t p = 0; p < job->npoints; p++) {
        if (cancel && *cancel) { /* per speed of the response */
            hdd_mem_free(ta, d);
            hdd_rotor_work_free(w);
            return INTERRUPTED(err);
        }
        double s = job->npoints == 1
                       ? job->rpm_min
                       : job->rpm_min + (job->rpm_max - job->rpm_min) * (double)p / (double)(job->npoints - 1);
        job->speeds[p] = s;
        double *r = job->resp + p * n * 4;
        rc = hdd_rotor_response_modal(job->plan, w, s, r, r + n, r + 2 * n, r + 3 * n);
        if (rc) {
            hdd_mem_free(ta, d);
            hdd_rotor_work_free(w);
            if (rc == HDD_ESINGULAR)
                return hdd_error_set(err, rc, NULL, 0,
                                     "response at %.10g rpm: singular dynamic stiffness: a forcing frequency is a "
                                     "natural frequency of an undamped mode (undamped resonance; give that mode a "
                                     "damping ratio above 0 or move the speed)",
                                     s);
            return hdd_error_set(err, rc, NULL, 0, "response at %g rpm: %s", s, hdd_strerror(rc));
        }
        /* check against the direct solve */
        rc = hdd_rotor_response_direct(job->plan, w, s, d, d + n, d + 2 * n, d + 3 * n);
        if (rc == HDD_OK) {
            for (size_t c = 0; c < 2; c++) {
                double num = 0, den = 0;
                for (size_t i = 0; i < n; i++) {
                    double dr = r[2 * c * n + i] - d[2 * c * n + i],
                           di = r[(2 * c + 1) * n + i] - d[(2 * c + 1) * n + i];
                    num = fmax(num, hypot(dr, di));
                    den = fmax(den, hypot(d[2 * c * n + i], d[(2 * c + 1) * n + i]));
                }
                if (den > 0) job->modal_direct_diff = fmax(job->modal_direct_diff, num / den);
            }
        }
        rc = HDD_OK;
    }
    hdd_mem_free(ta, d);
    hdd_rotor_work_free(w);
    return HDD_OK;
}

int hdd_spindle_job_run(hdd_spindle_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    drop_results(job);
    hdd_error own;
    hdd_error_init(&own, &job->alloc);
    int rc = spindle_solve(job, cancel, &own, err);
    if (rc) drop_results(job);
    return rc;
}

const hdd_rotor_model *hdd_spindle_job_model(const hdd_spindle_job *job)
{
    return job->model;
}
const hdd_rotor_modes *hdd_spindle_job_modes(const hdd_spindle_job *job, hdd_rotor_chain chain)
{
    return job->plan ? hdd_rotor_plan_modes(job->plan, chain) : NULL;
}
double hdd_spindle_job_modal_direct_diff(const hdd_spindle_job *job)
{
    return job->modal_direct_diff;
}
