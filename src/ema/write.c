/* write.c: output files of the identify job: modes.csv, stabilisation.csv, summary.json,
 * stabilisation.png (poles against order over the sum of the FRF magnitudes) and
 * synthesis.png (synthesised against measured FRFs). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "frf/frf_internal.h"
#include "job_internal.h"

static void put(FILE *f, double v)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    fprintf(f, ",%s", b);
}

int hdd_ema_write_modes_csv(FILE *f, const hdd_ema_result *r, const hdd_frf_set *frf)
{
    fprintf(f, "mode,freq_hz,damping_ratio");
    for (size_t d = 0; d < r->ndof; d++) {
        char a[64];
        hdd_frf_set_label(frf, 0, d, a, sizeof a);
        fprintf(f, ",%s_re,%s_im", a, a);
    }
    fprintf(f, "\n");
    for (size_t k = 0; k < r->nmodes; k++) {
        fprintf(f, "%zu", k + 1);
        put(f, r->freq_hz[k]);
        put(f, r->damping[k]);
        for (size_t d = 0; d < r->ndof; d++) {
            put(f, creal(r->shape[d + r->ndof * k]));
            put(f, cimag(r->shape[d + r->ndof * k]));
        }
        fprintf(f, "\n");
    }
    return ferror(f) ? HDD_EIO : 0;
}

static const char label_char[] = {'o', 'f', 'd', 'v', 's'};

static int write_stab_csv(const hdd_identify_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "stabilisation.csv", &f, err);
    if (rc) return rc;
    const hdd_ema_result *r = job->res;
    fprintf(f, "order,freq_hz,damping_ratio,label,physical,mode\n");
    for (size_t p = 0; p < r->npoles; p++) {
        const hdd_ema_pole *q = &r->poles[p];
        fprintf(f, "%zu", q->order);
        put(f, q->freq_hz);
        put(f, q->damping);
        fprintf(f, ",%c,%d,%ld\n", label_char[q->label], q->physical, q->cluster >= 0 ? q->cluster + 1 : 0);
    }
    return ferror(f) ? hdd_error_set(err, HDD_EIO, "stabilisation.csv", 0, "write error") : 0;
}

static int write_summary(const hdd_identify_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_ema_result *r = job->res;
    const hdd_ema_options *o = &job->opt;
    json_t *root = json_object();
    json_object_set_new(root, "frf", json_string(job->path));
    json_object_set_new(root, "responses", json_integer((json_int_t)job->frf->nresp));
    json_object_set_new(root, "references", json_integer((json_int_t)job->frf->nref));
    json_object_set_new(root, "band_hz", json_pack("[f,f]", r->freq_fit_hz[0], r->freq_fit_hz[r->nf - 1]));
    json_object_set_new(root, "lines", json_integer((json_int_t)r->nf));
    json_object_set_new(root, "orders",
                        json_pack("{s:I,s:I,s:I,s:I}", "min", (json_int_t)o->order_min, "max", (json_int_t)o->order_max,
                                  "step", (json_int_t)o->order_step, "rank_deficient", (json_int_t)r->rank_deficient));
    json_object_set_new(root, "stabilisation",
                        json_pack("{s:f,s:f,s:f,s:f}", "tol_freq", o->tol_freq, "tol_damp", o->tol_damp, "tol_vec",
                                  o->tol_vec, "max_damping", o->max_damping));
    json_object_set_new(root, "selection",
                        json_pack("{s:s,s:f,s:f}", "method", o->nbands || o->npoles ? "manual" : "automatic",
                                  "cluster_tol", o->cluster_tol, "min_fraction", o->min_fraction));
    json_object_set_new(root, "modes_kind", json_string(o->real_modes ? "real" : "complex"));
    json_object_set_new(root, "residuals", json_boolean(o->residuals));
    json_object_set_new(root, "exp_window_tau_s", o->exp_tau_s > 0 ? json_real(o->exp_tau_s) : json_null());
    json_object_set_new(root, "mass_normalised", json_boolean(r->mass_normalised));
    json_t *ms = json_array();
    for (size_t k = 0; k < r->nmodes; k++)
        json_array_append_new(ms, json_pack("{s:I,s:f,s:f,s:I}", "mode", (json_int_t)(k + 1), "freq_hz", r->freq_hz[k],
                                            "damping_ratio", r->damping[k], "cluster_poles",
                                            (json_int_t)r->cluster_size[k]));
    json_object_set_new(root, "modes", ms);
    json_t *fr = json_array();
    for (size_t j = 0; j < job->frf->nref; j++)
        for (size_t q = 0; q < r->ndof; q++) {
            char a[64], b[64];
            hdd_frf_set_label(job->frf, 0, q, a, sizeof a);
            hdd_frf_set_label(job->frf, 1, j, b, sizeof b);
            json_array_append_new(fr, json_pack("{s:s,s:s,s:f,s:f}", "response", a, "reference", b, "frac",
                                                r->frac[q + r->ndof * j], "rel_error", r->rel_error[q + r->ndof * j]));
        }
    json_object_set_new(root, "synthesis", fr);
    json_object_set_new(root, "cpu_seconds",
                        json_pack("{s:f,s:f}", "poles_and_stabilisation", r->seconds_poles, "lsfd", r->seconds_lsfd));
    int rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    return rc;
}

static int write_plots(const hdd_identify_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return 0;
    const hdd_ema_result *r = job->res;
    const hdd_frf_set *f = job->frf;
    const size_t np = r->npoles, nf = r->nf, nfrf = f->nresp * f->nref;
    const hdd_allocator *ta = hdd_error_allocator(err);
    double *buf = hdd_mem_malloc(ta, (4 * np + 2 * nf + 2 * r->nmodes + 8) * sizeof(double));
    if (!buf) return hdd_error_nomem(err);
    /* stabilisation: new / frequency-stable / fully stable / chosen, over the mode indicator */
    double *x[3];
    size_t n[3] = {0, 0, 0};
    for (int c = 0; c < 3; c++)
        x[c] = buf + (size_t)c * np;
    /* each class contiguously: frequencies in x[c], orders in ord + c np */
    double *ord = hdd_mem_malloc(ta, 3 * np * sizeof(double) + 1);
    if (!ord) {
        hdd_mem_free(ta, buf);
        return hdd_error_nomem(err);
    }
    for (size_t p = 0; p < np; p++) {
        const hdd_ema_pole *q = &r->poles[p];
        int c = q->label == HDD_EMA_STABLE && q->physical ? 2 : q->label == HDD_EMA_NEW ? 0 : 1;
        x[c][n[c]] = q->freq_hz;
        ord[(size_t)c * np + n[c]] = (double)q->order;
        n[c]++;
    }
    double *fi = buf + 4 * np, *mi = fi + nf, *cx = mi + nf, *cy = cx + r->nmodes;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (size_t k = 0; k < nf; k++) {
        double s = 0;
        for (size_t q = 0; q < nfrf; q++)
            s += cabs(f->H[r->line0 + k + f->nf * q]);
        fi[k] = r->freq_fit_hz[k];
        mi[k] = s > 0 ? log10(s) : -300;
        if (mi[k] < lo) lo = mi[k];
        if (mi[k] > hi) hi = mi[k];
    }
    double omin = (double)job->opt.order_min, omax = (double)job->opt.order_max;
    for (size_t k = 0; k < nf; k++)
        mi[k] = hi > lo ? omin + (omax - omin) * (mi[k] - lo) / (hi - lo) : omin;
    for (size_t k = 0; k < r->nmodes; k++) {
        cx[k] = r->freq_hz[k];
        cy[k] = omax + 1;
    }
    hdd_series s[5] = {{fi, mi, nf, "log sum |H| (scaled)", 0},
                       {x[0], ord, n[0], "new", 1},
                       {x[1], ord + np, n[1], "stable in frequency", 2},
                       {x[2], ord + 2 * np, n[2], "stable (f, zeta, vector)", 3},
                       {cx, cy, r->nmodes, "selected modes", 3}};
    char title[200];
    snprintf(title, sizeof title, "Stabilisation diagram (pLSCF, orders %zu-%zu): %zu modes selected",
             job->opt.order_min, job->opt.order_max, r->nmodes);
    hdd_plot_spec spec = {title, "frequency (Hz)", "model order", 0, 0, 1000, 650};
    int rc = hdd_plot_lines_formats(os, "stabilisation", job->plot_png, job->plot_svg, &spec, s, 5, err);
    hdd_mem_free(ta, ord);
    /* synthesis against measured for up to 4 FRFs */
    if (!rc) {
        size_t ns = nfrf < 4 ? nfrf : 4;
        double *mag = hdd_mem_malloc(ta, 2 * ns * nf * sizeof(double));
        if (!mag) rc = hdd_error_nomem(err);
        hdd_series ss[8];
        char lab[8][96];
        int pos = 1;
        for (size_t p = 0; p < ns && !rc; p++) {
            size_t q = ns == nfrf ? p : p * (nfrf - 1) / (ns - 1 ? ns - 1 : 1);
            char a[32], b[32];
            hdd_frf_set_label(f, 0, q % f->nresp, a, sizeof a);
            hdd_frf_set_label(f, 1, q / f->nresp, b, sizeof b);
            for (size_t k = 0; k < nf; k++) {
                mag[2 * p * nf + k] = cabs(f->H[r->line0 + k + f->nf * q]);
                mag[(2 * p + 1) * nf + k] = cabs(r->H_synth[k + nf * q]);
                if (!(mag[2 * p * nf + k] > 0) || !(mag[(2 * p + 1) * nf + k] > 0)) pos = 0;
            }
            snprintf(lab[2 * p], sizeof lab[0], "%s/%s measured", a, b);
            snprintf(lab[2 * p + 1], sizeof lab[0], "%s/%s synthesised (FRAC %.4f)", a, b, r->frac[q]);
            ss[2 * p] = (hdd_series){r->freq_fit_hz, mag + 2 * p * nf, nf, lab[2 * p], 0};
            ss[2 * p + 1] = (hdd_series){r->freq_fit_hz, mag + (2 * p + 1) * nf, nf, lab[2 * p + 1], 1};
        }
        if (!rc) {
            hdd_plot_spec sp = {
                "Synthesised (modes + residuals) against measured FRFs", "frequency (Hz)", "|H|", 0, pos, 1000, 650};
            rc = hdd_plot_lines_formats(os, "synthesis", job->plot_png, job->plot_svg, &sp, ss, 2 * ns, err);
        }
        hdd_mem_free(ta, mag);
    }
    hdd_mem_free(ta, buf);
    return rc;
}

int hdd_identify_job_write(const hdd_identify_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->res) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: job was not run");
    FILE *f;
    int rc = hdd_outset_fopen(os, "modes.csv", &f, err);
    if (!rc && hdd_ema_write_modes_csv(f, job->res, job->frf))
        rc = hdd_error_set(err, HDD_EIO, "modes.csv", 0, "write error");
    if (!rc) rc = write_stab_csv(job, os, err);
    if (!rc) rc = write_summary(job, os, err);
    if (!rc) rc = write_plots(job, os, err);
    return rc;
}
