/* write.c: output files of an actuator run: history.csv, events.csv, summary.json and the
 * plots of Y_p and E_h against tau (Figs. 2.3-2.31 of the thesis), through an hdd_outset.
 * Every real is written by hdd_fmt_real (shortest text that reads back the same double;
 * its integer fast path keeps history.csv's millions of rows cheap). */
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "internal.h"

int hdd_actuator_write_history(FILE *f, const hdd_actuator_result *r, hdd_error *err)
{
    if (fputs("tau,Yp,Eh,z1,z2,z3,z4,contact\n", f) == EOF)
        return hdd_error_set(err, HDD_EIO, NULL, 0, "history.csv: write failed");
    /* rows are formatted into a 64 KiB block and written a block at a time */
    enum { BLOCK = 1 << 16, ROWMAX = 8 * 32 + 8 };
    char block[BLOCK];
    size_t used = 0;
    for (size_t i = 0; i < r->nhistory; i++) {
        const double *row = r->history + (size_t)HDD_ACTUATOR_HIST_COLS * i;
        if (used + ROWMAX > BLOCK) {
            if (fwrite(block, 1, used, f) != used) return hdd_error_set(err, HDD_EIO, NULL, 0, "history.csv: write failed");
            used = 0;
        }
        char *p = block + used;
        for (int c = 0; c < 7; c++) {
            p += hdd_fmt_real(p, 32, row[c]);
            *p++ = ',';
        }
        int side = (int)row[7];
        if (side < 0) *p++ = '-';
        *p++ = (char)('0' + (side < 0 ? -side : side));
        *p++ = '\n';
        used = (size_t)(p - block);
    }
    if (used && fwrite(block, 1, used, f) != used)
        return hdd_error_set(err, HDD_EIO, NULL, 0, "history.csv: write failed");
    return HDD_OK;
}

int hdd_actuator_write_events(FILE *f, const hdd_actuator_result *r, hdd_error *err)
{
    fputs("tau,kind,side,impact_velocity,z1,z2,z3,z4\n", f);
    for (size_t k = 0; k < r->nevents; k++) {
        const hdd_actuator_event *e = &r->events[k];
        char b[6][32];
        hdd_fmt_real(b[0], sizeof b[0], e->tau);
        hdd_fmt_real(b[1], sizeof b[0], e->impact_velocity);
        for (int i = 0; i < 4; i++) hdd_fmt_real(b[2 + i], sizeof b[0], e->z[i]);
        fprintf(f, "%s,%s,%d,%s,%s,%s,%s,%s\n", b[0], e->kind == HDD_ACTUATOR_ONSET ? "onset" : "separation", e->side,
                b[1], b[2], b[3], b[4], b[5]);
    }
    if (ferror(f)) return hdd_error_set(err, HDD_EIO, NULL, 0, "events.csv: write failed");
    return HDD_OK;
}

static json_t *num(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int set(json_t *o, const char *k, json_t *v) { return json_object_set_new(o, k, v); }

int hdd_actuator_write_summary(FILE *f, const hdd_actuator_plan *pl, const hdd_actuator_result *r,
                               const char *const *warnings, size_t nwarnings, hdd_error *err)
{
    const hdd_actuator_params *p = &pl->p;
    const hdd_actuator_options *o = &pl->o;
    const hdd_actuator_summary *s = &r->summary;
    json_t *root = json_object(), *dim = json_object(), *nd = json_object(), *opt = json_object(),
           *track = json_object(), *settle = json_array();
    if (!root || !dim || !nd || !opt || !track || !settle) {
        json_decref(root), json_decref(dim), json_decref(nd), json_decref(opt), json_decref(track),
            json_decref(settle);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "summary.json: out of memory");
    }
    set(root, "method", json_string(hdd_actuator_method_name(o->method)));
    set(root, "max_abs_Yp", num(s->max_abs_Yp));
    set(root, "max_abs_Eh", num(s->max_abs_Eh));
    set(root, "impacts_per_rev", num(s->impacts_per_rev));
    set(root, "contact_fraction", num(s->contact_fraction));
    set(root, "eh_amplification", num(s->eh_amplification));
    set(root, "ref_max_abs_Eh", num(s->ref_max_abs_Eh));
    set(root, "vibration_type", json_string(hdd_actuator_vibration_name(s->vibration_type)));
    for (size_t k = 0; k < r->nseeks; k++) json_array_append_new(settle, num(r->settling_rev[k]));
    set(root, "settling_rev", settle);
    set(root, "events", json_integer((json_int_t)s->events));
    set(root, "events_written", json_integer((json_int_t)r->nevents));
    set(root, "onsets", json_integer((json_int_t)s->onsets));
    set(root, "separations_steady", json_integer((json_int_t)s->separations_steady));
    set(root, "grazings", json_integer((json_int_t)s->grazings));
    set(root, "max_events_in_step", json_integer((json_int_t)s->max_events_in_step));
    set(root, "steady_window_rev", json_real(o->steady_revs));
    set(root, "tau_final", json_real(r->tau_final));
    json_t *warn = json_array();
    for (size_t i = 0; i < nwarnings; i++) json_array_append_new(warn, json_string(warnings[i]));
    if (r->nevents < s->events) {
        char w[160];
        snprintf(w, sizeof w, "events.csv holds the first %zu of the run's %zu contact transitions (output.max_events)",
                 r->nevents, s->events);
        json_array_append_new(warn, json_string(w));
    }
    if (s->reference_unbounded)
        json_array_append_new(warn, json_string("the R = 0 reference grows without bound (its contact regime is "
                                                "unstable), so eh_amplification is not defined (null)"));
    set(root, "warnings", warn);
    set(root, "reference_unbounded", json_boolean(s->reference_unbounded));
    set(dim, "M_kg", json_real(p->dim.M));
    set(dim, "J_kg_m2", json_real(p->dim.J));
    set(dim, "l1_m", json_real(p->dim.l1));
    set(dim, "l2_m", json_real(p->dim.l2));
    set(dim, "l3_m", json_real(p->dim.l3));
    set(dim, "l_m", json_real(p->dim.l));
    set(dim, "k_N_per_m", json_real(p->dim.k));
    set(dim, "kh_N_per_m1.5", json_real(p->dim.kh));
    set(dim, "c_N_s_per_m", json_real(p->dim.c));
    set(dim, "r_m", json_real(p->dim.r));
    set(dim, "K1_N_per_m", json_real(p->dim.K1));
    set(dim, "K2_N_s_per_m", json_real(p->dim.K2));
    set(dim, "rpm", json_real(p->dim.rpm));
    set(dim, "a_m", json_real(p->dim.a));
    set(nd, "Omega1", json_real(p->nd.Omega1));
    set(nd, "Omegah", json_real(p->nd.Omegah));
    set(nd, "eta1", json_real(p->nd.eta1));
    set(nd, "zeta", json_real(p->nd.zeta));
    set(nd, "Omega2", json_real(p->nd.Omega2));
    set(nd, "eta2", json_real(p->nd.eta2));
    set(nd, "R", json_real(p->nd.R));
    set(nd, "alpha", json_real(p->nd.alpha));
    set(nd, "L1", json_real(p->nd.L1));
    set(nd, "L2", json_real(p->nd.L2));
    set(nd, "L3", json_real(p->nd.L3));
    set(track, "contact", json_string(p->contact == HDD_ACTUATOR_CONTACT_HERTZ ? "hertz" : "linear"));
    set(track, "step_a", json_real(p->step));
    set(track, "seek_interval_rev", json_real(p->seek_interval));
    set(track, "runout_phase_deg", json_real(p->runout_phase_deg));
    set(opt, "dt_rev", json_real(o->dt));
    set(opt, "revolutions", json_real(o->revolutions));
    set(opt, "substeps", json_integer((json_int_t)pl->msub));
    set(opt, "rtol", json_real(o->rtol));
    set(opt, "atol", json_real(o->atol));
    set(opt, "steady_revs", json_real(o->steady_revs));
    set(opt, "fundamental_max_amp", json_real(o->fundamental_max_amp));
    set(opt, "settle_tol", json_real(o->settle_tol));
    set(opt, "max_events_per_step", json_integer((json_int_t)o->max_events_per_step));
    set(root, "dimensional", dim);
    set(root, "nondimensional", nd);
    set(root, "model", track);
    set(root, "solver", opt);
    int rc = hdd_json_dumpf(root, f);
    json_decref(root);
    fputc('\n', f);
    if (rc != 0 || ferror(f)) return hdd_error_set(err, HDD_EIO, NULL, 0, "summary.json: write failed");
    return HDD_OK;
}

/* Plots: at most 2 points per pixel column bucket (min and max), so a million rows plot fast
 * and keep the envelope of the impacts. */
enum { PLOT_BUCKETS = 4000 };

static int plot_column(hdd_outset *os, const hdd_actuator_plan *pl, const hdd_actuator_result *r, int col,
                       const char *name, const char *ylabel, double *xb, double *yb, hdd_error *err)
{
    size_t n = r->nhistory, m = 0;
    if (n <= 2 * PLOT_BUCKETS) {
        for (size_t i = 0; i < n; i++) {
            xb[m] = r->history[8 * i];
            yb[m++] = r->history[8 * i + (size_t)col];
        }
    } else {
        for (size_t b = 0; b < PLOT_BUCKETS; b++) {
            size_t i0 = b * n / PLOT_BUCKETS, i1 = (b + 1) * n / PLOT_BUCKETS;
            size_t imin = i0, imax = i0;
            for (size_t i = i0; i < i1; i++) {
                double v = r->history[8 * i + (size_t)col];
                if (v < r->history[8 * imin + (size_t)col]) imin = i;
                if (v > r->history[8 * imax + (size_t)col]) imax = i;
            }
            size_t a = imin < imax ? imin : imax, c = imin < imax ? imax : imin;
            xb[m] = r->history[8 * a];
            yb[m++] = r->history[8 * a + (size_t)col];
            xb[m] = r->history[8 * c];
            yb[m++] = r->history[8 * c + (size_t)col];
        }
    }
    char title[320];
    size_t tn = (size_t)hdd_actuator_params_describe(&pl->p, 1, title, sizeof title - 24);
    if (tn > sizeof title - 24) tn = sizeof title - 24; /* not reached: 256 bytes hold every description */
    snprintf(title + tn, sizeof title - tn, " (%s)", hdd_actuator_method_name(pl->o.method));
    hdd_series s = {xb, yb, m, NULL, 0};
    hdd_plot_spec spec = {title, "#gt (revolutions)", ylabel, 0, 0, 900, 500};
    const char *path;
    int rc = hdd_outset_path(os, name, &path, err);
    if (rc) return rc;
    return hdd_plot_lines(path, &spec, &s, 1, err);
}

int hdd_actuator_write_outputs(hdd_outset *os, const hdd_actuator_plan *pl, const hdd_actuator_result *r,
                               int history, int plots, const char *const *warnings, size_t nwarnings, hdd_error *err)
{
    FILE *f;
    int rc;
    if (history) {
        if ((rc = hdd_outset_fopen(os, "history.csv", &f, err))) return rc;
        if ((rc = hdd_actuator_write_history(f, r, err))) return rc;
    }
    if ((rc = hdd_outset_fopen(os, "events.csv", &f, err))) return rc;
    if ((rc = hdd_actuator_write_events(f, r, err))) return rc;
    if ((rc = hdd_outset_fopen(os, "summary.json", &f, err))) return rc;
    if ((rc = hdd_actuator_write_summary(f, pl, r, warnings, nwarnings, err))) return rc;
    if (plots && r->nhistory > 1) {
        size_t cap = r->nhistory <= 2 * PLOT_BUCKETS ? r->nhistory : 2 * PLOT_BUCKETS;
        const hdd_allocator *al = hdd_error_allocator(err);
        double *xb = hdd_mem_malloc(al, cap * sizeof(double)), *yb = hdd_mem_malloc(al, cap * sizeof(double));
        if (!xb || !yb) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "plots: out of memory");
        if (!rc) rc = plot_column(os, pl, r, 1, "Yp.png", "Y#dp#u = y#dp#u / a", xb, yb, err);
        if (!rc) rc = plot_column(os, pl, r, 2, "Eh.png", "E#dh#u = (y#dtr#u - y#dh#u) / a", xb, yb, err);
        hdd_mem_free(al, xb);
        hdd_mem_free(al, yb);
        if (rc) return rc;
    }
    return HDD_OK;
}
