/* write.c: output files of the spindle job: frequencies.csv, modes_whirl.csv,
 * modes_torsion.csv, response.csv, summary.json and the plots (Figs. 4.4-4.19 style mode
 * shapes, response against speed). All through the caller's hdd_outset (atomic). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/io.h"
#include "hddyn/plot.h"
#include "hddyn/rotor.h"
#include "job_internal.h"

static const char *chain_name(int c) { return c == 0 ? "whirl" : "torsion"; }

static int write_frequencies(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "frequencies.csv", &f, err);
    if (rc) return rc;
    const hdd_rotor_modes *mw = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_TORSION);
    fprintf(f, "mode,whirl_hz,torsion_hz\n");
    for (size_t k = 0; k < mw->n; k++) {
        char a[40], b[40];
        hdd_fmt_real(a, sizeof a, mw->freq_hz[k]);
        hdd_fmt_real(b, sizeof b, mt->freq_hz[k]);
        fprintf(f, "%zu,%s,%s\n", k + 1, a, b);
    }
    return HDD_OK;
}

static int write_modes(const hdd_spindle_job *job, hdd_outset *os, int c, hdd_error *err)
{
    char name[64];
    snprintf(name, sizeof name, "modes_%s.csv", chain_name(c));
    FILE *f;
    int rc = hdd_outset_fopen(os, name, &f, err);
    if (rc) return rc;
    const hdd_rotor_modes *m = hdd_rotor_plan_modes(job->plan, (hdd_rotor_chain)c);
    size_t n = m->n;
    /* mass-normalised: whirl in m/sqrt(kg), torsion in rad/sqrt(kg m^2) */
    fprintf(f, "station,z_m");
    for (size_t k = 0; k < n; k++) fprintf(f, ",mode%zu", k + 1);
    fprintf(f, "\n");
    for (size_t i = 0; i < n; i++) {
        char b[40];
        hdd_fmt_real(b, sizeof b, job->model->z[i]);
        fprintf(f, "%zu,%s", i + 1, b);
        for (size_t k = 0; k < n; k++) {
            hdd_fmt_real(b, sizeof b, m->shapes[i + n * k]);
            fprintf(f, ",%s", b);
        }
        fprintf(f, "\n");
    }
    return HDD_OK;
}

static int write_response(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "response.csv", &f, err);
    if (rc) return rc;
    size_t n = job->model->n;
    const double deg = 180.0 / acos(-1.0);
    fprintf(f, "speed_rpm,station,whirl_amp_m,whirl_phase_deg,torsion_amp_rad,torsion_phase_deg\n");
    for (size_t p = 0; p < job->npoints; p++) {
        const double *r = job->resp + p * n * 4;
        char s[40], a[40], b[40], c[40], d[40];
        hdd_fmt_real(s, sizeof s, job->speeds[p]);
        for (size_t i = 0; i < n; i++) {
            hdd_fmt_real(a, sizeof a, hypot(r[i], r[n + i]));
            hdd_fmt_real(b, sizeof b, atan2(r[n + i], r[i]) * deg);
            hdd_fmt_real(c, sizeof c, hypot(r[2 * n + i], r[3 * n + i]));
            hdd_fmt_real(d, sizeof d, atan2(r[3 * n + i], r[2 * n + i]) * deg);
            fprintf(f, "%s,%zu,%s,%s,%s,%s\n", s, i + 1, a, b, c, d);
        }
    }
    return HDD_OK;
}

static json_t *array_of(const double *v, size_t n)
{
    json_t *a = json_array();
    for (size_t i = 0; i < n; i++) json_array_append_new(a, json_real(v[i]));
    return a;
}

/* lowest natural frequency over both chains, and which chain */
static void lowest(const hdd_spindle_job *job, double *f, int *chain)
{
    const hdd_rotor_modes *mw = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_TORSION);
    *chain = mt->freq_hz[0] < mw->freq_hz[0];
    *f = *chain ? mt->freq_hz[0] : mw->freq_hz[0];
}

static void conclusion7(const hdd_spindle_job *job, char *buf, size_t len, int *holds)
{
    double f;
    int c;
    lowest(job, &f, &c);
    double fop = job->rpm / 60.0;
    *holds = f > fop * (1.0 + job->margin_required);
    snprintf(buf, len,
             "The lowest critical speed is the first %s mode at %.1f Hz, %.1f times the operating speed of %.4g Hz "
             "(%.0f rpm); the required separation is %.0f%%, so conclusion 7 (critical speeds much higher than the "
             "operating speed) %s.",
             chain_name(c), f, f / fop, fop, job->rpm, 100.0 * job->margin_required, *holds ? "holds" : "does NOT hold");
}

static void peak(const hdd_spindle_job *job, int c, double *amp, double *rpm, size_t *station)
{
    size_t n = job->model->n;
    *amp = -1;
    *rpm = 0;
    *station = 0;
    for (size_t p = 0; p < job->npoints; p++) {
        const double *r = job->resp + p * n * 4 + 2 * (size_t)c * n;
        for (size_t i = 0; i < n; i++) {
            double a = hypot(r[i], r[n + i]);
            if (a > *amp) {
                *amp = a;
                *rpm = job->speeds[p];
                *station = i + 1;
            }
        }
    }
}

static int write_summary(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err)
{
    size_t n = job->model->n;
    json_t *root = json_object();
    json_object_set_new(root, "hddyn_version", json_string(HDD_VERSION_STRING));
    json_object_set_new(root, "analysis", json_string("spindle"));
    json_t *warn = json_array();
    for (size_t i = 0; i < job->nwarnings; i++) json_array_append_new(warn, json_string(job->warnings[i]));
    json_object_set_new(root, "warnings", warn);
    json_t *model = json_object();
    json_object_set_new(model, "stations", json_integer((json_int_t)n));
    json_object_set_new(model, "source", json_string(job->from_geometry ? "geometry" : "stations"));
    json_object_set_new(model, "mass_kg", array_of(job->model->mass, n));
    json_object_set_new(model, "inertia_kg_m2", array_of(job->model->inertia, n));
    json_object_set_new(model, "k_whirl_N_per_m", array_of(job->model->k_whirl, n));
    json_object_set_new(model, "k_torsion_N_m_per_rad", array_of(job->model->k_torsion, n));
    json_object_set_new(model, "k9_whirl_N_per_m", json_real(job->model->k9_whirl));
    json_object_set_new(model, "k9_torsion_N_m_per_rad", json_real(job->model->k9_torsion));
    json_object_set_new(root, "model", model);

    json_t *fr = json_object();
    json_t *mg = json_object();
    for (int c = 0; c < 2; c++) {
        const hdd_rotor_modes *m = hdd_rotor_plan_modes(job->plan, (hdd_rotor_chain)c);
        char key[32];
        snprintf(key, sizeof key, "%s_hz", chain_name(c));
        json_object_set_new(fr, key, array_of(m->freq_hz, n));
        json_t *arr = json_array();
        for (size_t k = 0; k < n; k++) {
            json_t *o = json_object();
            json_object_set_new(o, "mode", json_integer((json_int_t)(k + 1)));
            json_object_set_new(o, "freq_hz", json_real(job->margin[c][k].freq_hz));
            json_object_set_new(o, "ratio_to_operating", json_real(job->margin[c][k].ratio));
            json_object_set_new(o, "margin_pct", json_real(job->margin[c][k].margin_pct));
            json_array_append_new(arr, o);
        }
        json_object_set_new(mg, chain_name(c), arr);
    }
    json_object_set_new(root, "frequencies", fr);
    json_object_set_new(mg, "operating_rpm", json_real(job->rpm));
    json_object_set_new(mg, "operating_hz", json_real(job->rpm / 60.0));
    json_object_set_new(mg, "margin_required", json_real(job->margin_required));
    double f;
    int c0, holds;
    lowest(job, &f, &c0);
    json_object_set_new(mg, "lowest_critical_hz", json_real(f));
    json_object_set_new(mg, "lowest_critical_chain", json_string(chain_name(c0)));
    char stmt[600];
    conclusion7(job, stmt, sizeof stmt, &holds);
    json_object_set_new(mg, "conclusion_7_holds", json_boolean(holds));
    json_object_set_new(mg, "conclusion_7", json_string(stmt));
    json_object_set_new(root, "critical_speeds", mg);

    json_t *pk = json_object();
    json_object_set_new(pk, "rpm_min", json_real(job->rpm_min));
    json_object_set_new(pk, "rpm_max", json_real(job->rpm_max));
    json_object_set_new(pk, "points", json_integer((json_int_t)job->npoints));
    json_object_set_new(pk, "amplitudes", json_string("0-to-peak"));
    for (int c = 0; c < 2; c++) {
        double amp, rpm;
        size_t st;
        peak(job, c, &amp, &rpm, &st);
        json_t *o = json_object();
        json_object_set_new(o, c == 0 ? "amp_m" : "amp_rad", json_real(amp));
        json_object_set_new(o, "speed_rpm", json_real(rpm));
        json_object_set_new(o, "station", json_integer((json_int_t)st));
        json_object_set_new(pk, c == 0 ? "peak_whirl" : "peak_torsion", o);
    }
    json_object_set_new(pk, "torque_amplitude_N_m", json_real(job->ex.torque_amp));
    if (job->ex.torque_order > 0) json_object_set_new(pk, "torque_order", json_real(job->ex.torque_order));
    else json_object_set_new(pk, "torque_freq_hz", json_real(job->ex.torque_freq_hz));
    json_object_set_new(pk, "unbalance_me_kg_m", array_of(job->me, n));
    json_object_set_new(pk, "unbalance_phase_deg", array_of(job->phase, n));
    json_object_set_new(pk, "zeta_whirl", array_of(job->zw, n));
    json_object_set_new(pk, "zeta_torsion", array_of(job->zt, n));
    json_object_set_new(root, "response", pk);

    json_t *ver = json_object();
    const hdd_rotor_modes *mw = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_TORSION);
    json_object_set_new(ver, "whirl_residual", json_real(mw->residual));
    json_object_set_new(ver, "torsion_residual", json_real(mt->residual));
    json_object_set_new(ver, "whirl_orthonormality_error", json_real(mw->orth_error));
    json_object_set_new(ver, "torsion_orthonormality_error", json_real(mt->orth_error));
    json_object_set_new(ver, "modal_vs_direct_max_rel_diff", json_real(job->modal_direct_diff));
    json_object_set_new(root, "verification", ver);

    int rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    return rc;
}

static int plot_both(const hdd_spindle_job *job, hdd_outset *os, const char *stem, const hdd_plot_spec *spec,
                     const hdd_series *s, size_t ns, hdd_error *err)
{
    return hdd_plot_lines_formats(os, stem, job->plot_png, job->plot_svg, spec, s, ns, err);
}

static int write_plots(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return HDD_OK;
    size_t n = job->model->n;
    size_t nplot = n < 16 ? n : 16;
    double zero[2] = {0, 0}, zr[2] = {job->model->z[0], job->model->z[n - 1]};
    for (int c = 0; c < 2; c++) {
        const hdd_rotor_modes *m = hdd_rotor_plan_modes(job->plan, (hdd_rotor_chain)c);
        for (size_t k = 0; k < nplot; k++) {
            char title[160], stem[64], f[48];
            hdd_fmt_real_plain(f, sizeof f, m->freq_hz[k], 5);
            snprintf(title, sizeof title, "%s mode shape %zu: f = %s Hz (points are disk stations)",
                     c == 0 ? "Bending (whirl)" : "Torsion", k + 1, f);
            snprintf(stem, sizeof stem, "mode_%s_%zu", chain_name(c), k + 1);
            hdd_series s[2] = {{m->shapes + n * k, job->model->z, n, NULL, 2}, {zero, zr, 2, NULL, 0}};
            hdd_plot_spec spec = {title, c == 0 ? "bending deflection (mass-normalised)" : "torsional deflection (mass-normalised)",
                                  job->from_geometry ? "axial position z (m)" : "station position", 0, 0, 600, 600};
            int rc = plot_both(job, os, stem, &spec, s, 2, err);
            if (rc) return rc;
        }
    }
    /* response against speed: up to 8 stations, evenly chosen */
    size_t nsel = n < 8 ? n : 8;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    double *amp = hdd_mem_malloc(ta, nsel * job->npoints * sizeof(double));
    if (!amp) return hdd_error_nomem(err);
    char labels[8][32];
    hdd_series s[8];
    for (int c = 0; c < 2; c++) {
        int positive = 1;
        for (size_t q = 0; q < nsel; q++) {
            size_t i = nsel == 1 ? 0 : q * (n - 1) / (nsel - 1);
            for (size_t p = 0; p < job->npoints; p++) {
                const double *r = job->resp + p * n * 4 + 2 * (size_t)c * n;
                amp[q * job->npoints + p] = hypot(r[i], r[n + i]);
                if (!(amp[q * job->npoints + p] > 0)) positive = 0;
            }
            snprintf(labels[q], sizeof labels[q], "disk %zu", i + 1);
            s[q].x = job->speeds;
            s[q].y = amp + q * job->npoints;
            s[q].n = job->npoints;
            s[q].label = labels[q];
            s[q].style = 0;
        }
        char title[200];
        if (c == 0)
            snprintf(title, sizeof title, "Whirl response to unbalance (0-to-peak), zeta = %g", job->zw[0]);
        else if (job->ex.torque_order > 0)
            snprintf(title, sizeof title, "Torsion response to motor torque %g N m at order %g, zeta = %g",
                     job->ex.torque_amp, job->ex.torque_order, job->zt[0]);
        else
            snprintf(title, sizeof title, "Torsion response to motor torque %g N m at %g Hz, zeta = %g",
                     job->ex.torque_amp, job->ex.torque_freq_hz, job->zt[0]);
        hdd_plot_spec spec = {title, "running speed (rpm)", c == 0 ? "whirl amplitude (m)" : "torsion amplitude (rad)",
                              0, positive, 0, 0};
        int rc = plot_both(job, os, c == 0 ? "response_whirl" : "response_torsion", &spec, s, nsel, err);
        if (rc) {
            hdd_mem_free(ta, amp);
            return rc;
        }
    }
    hdd_mem_free(ta, amp);
    return HDD_OK;
}

int hdd_spindle_job_write(const hdd_spindle_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plan) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: job was not run");
    int rc;
    if ((rc = write_frequencies(job, os, err)) || (rc = write_modes(job, os, 0, err)) ||
        (rc = write_modes(job, os, 1, err)) || (rc = write_response(job, os, err)) ||
        (rc = write_summary(job, os, err)) || (rc = write_plots(job, os, err)))
        return rc;
    return HDD_OK;
}

void hdd_spindle_job_print(const hdd_spindle_job *job, FILE *f)
{
    const hdd_rotor_modes *mw = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_rotor_plan_modes(job->plan, HDD_ROTOR_TORSION);
    fprintf(f, "spindle: %zu stations (%s)\n  mode     whirl (Hz)   torsion (Hz)\n", job->model->n,
            job->from_geometry ? "from geometry" : "from station arrays");
    for (size_t k = 0; k < mw->n && k < 16; k++)
        fprintf(f, "  %4zu  %12.6g  %12.6g\n", k + 1, mw->freq_hz[k], mt->freq_hz[k]);
    if (mw->n > 16) fprintf(f, "  ... (%zu modes in frequencies.csv)\n", mw->n);
    char stmt[600];
    int holds;
    conclusion7(job, stmt, sizeof stmt, &holds);
    fprintf(f, "  %s\n", stmt);
    fprintf(f, "  modal superposition vs direct solve: max relative difference %.2e\n", job->modal_direct_diff);
}
