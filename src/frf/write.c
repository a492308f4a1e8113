/* write.c: output files of the frf job: frf.csv, frf.uff, spectra.csv (on request),
 * summary.json and the Bode (magnitude, phase) and coherence plots. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "frf_internal.h"
#include "hddyn/plot.h"
#include "job_internal.h"

#define MAX_PLOTTED 8

static int write_plots(const hdd_frf_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return 0;
    const hdd_frf_set *s = job->set;
    size_t nfrf = s->nresp * s->nref, np = nfrf < MAX_PLOTTED ? nfrf : MAX_PLOTTED, nf = s->nf;
    double *buf = hdd_mem_malloc(hdd_error_allocator(err), 3 * np * nf * sizeof(double));
    if (!buf) return hdd_error_nomem(err);
    char labels[MAX_PLOTTED][136];
    hdd_series mag[MAX_PLOTTED], ph[MAX_PLOTTED], co[MAX_PLOTTED];
    int positive = 1;
    const double deg = 180.0 / acos(-1.0);
    for (size_t p = 0; p < np; p++) {
        size_t q = np == nfrf ? p : p * (nfrf - 1) / (np - 1 ? np - 1 : 1);
        size_t o = q % s->nresp, i = q / s->nresp;
        char a[64], b[64];
        hdd_frf_set_label(s, 0, o, a, sizeof a);
        hdd_frf_set_label(s, 1, i, b, sizeof b);
        snprintf(labels[p], sizeof labels[p], "%s/%s", a, b);
        double *m = buf + 3 * p * nf, *f = m + nf, *c = f + nf;
        for (size_t k = 0; k < nf; k++) {
            double complex h = s->H[k + nf * q];
            m[k] = cabs(h);
            if (!(m[k] > 0)) positive = 0;
            f[k] = carg(h) * deg;
            c[k] = s->coh ? s->coh[k + nf * q] : 0;
        }
        mag[p] = (hdd_series){s->freq_hz, m, nf, labels[p], 0};
        ph[p] = (hdd_series){s->freq_hz, f, nf, labels[p], 0};
        co[p] = (hdd_series){s->freq_hz, c, nf, labels[p], 0};
    }
    char title[200];
    snprintf(title, sizeof title, "FRF magnitude (%zu of %zu FRFs), %zu averages", np, nfrf, s->navg);
    hdd_plot_spec spec = {title, "frequency (Hz)", "|H| (response / reference)", 0, positive, 0, 0};
    int rc = hdd_plot_lines_formats(os, "frf_mag", job->plot_png, job->plot_svg, &spec, mag, np, err);
    if (!rc) {
        snprintf(title, sizeof title, "FRF phase (%zu of %zu FRFs)", np, nfrf);
        hdd_plot_spec sp = {title, "frequency (Hz)", "phase (deg)", 0, 0, 0, 0};
        rc = hdd_plot_lines_formats(os, "frf_phase", job->plot_png, job->plot_svg, &sp, ph, np, err);
    }
    if (!rc) {
        snprintf(title, sizeof title, "%s coherence (%zu of %zu FRFs)", s->nref > 1 ? "Multiple" : "Ordinary", np,
                 nfrf);
        hdd_plot_spec sp = {title, "frequency (Hz)", "coherence", 0, 0, 0, 0};
        rc = hdd_plot_lines_formats(os, "coherence", job->plot_png, job->plot_svg, &sp, co, np, err);
    }
    hdd_mem_free(hdd_error_allocator(err), buf);
    return rc;
}

static int write_summary(const hdd_frf_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_frf_set *s = job->set;
    const hdd_frf_options *o = &job->opt;
    static const char *const est[] = {"H1", "H2", "Hv"};
    json_t *root = json_object();
    json_object_set_new(root, "data", json_string(job->data_path));
    json_object_set_new(root, "sample_rate_hz", json_real(1.0 / job->sig->dt));
    json_object_set_new(root, "samples", json_integer((json_int_t)job->sig->ns));
    json_object_set_new(root, "nfft", json_integer((json_int_t)o->nfft));
    json_object_set_new(root, "line_spacing_hz", json_real(1.0 / (job->sig->dt * (double)o->nfft)));
    json_object_set_new(root, "lines", json_integer((json_int_t)s->nf));
    json_object_set_new(root, "estimator", json_string(est[o->estimator]));
    json_object_set_new(root, "averages", json_integer((json_int_t)s->navg));
    if (o->impact) {
        json_t *im = json_object();
        json_object_set_new(im, "hits", json_integer((json_int_t)s->navg));
        json_object_set_new(im, "double_hits_rejected", json_integer((json_int_t)s->rejected_hits));
        json_object_set_new(im, "incomplete_records", json_integer((json_int_t)s->skipped_hits));
        json_object_set_new(im, "trigger", json_real(o->trigger));
        json_object_set_new(im, "pretrigger_s", json_real(o->pretrigger_s));
        if (o->force_window_s > 0) json_object_set_new(im, "force_window_s", json_real(o->force_window_s));
        if (o->exp_tau_s > 0) json_object_set_new(im, "exp_tau_s", json_real(o->exp_tau_s));
        json_object_set_new(root, "impact", im);
    } else {
        json_object_set_new(root, "window", json_string(o->window == HDD_FRF_WIN_HANN ? "hann" : "rectangular"));
        json_object_set_new(root, "overlap", json_real(o->overlap));
    }
    json_t *fr = json_array();
    for (size_t i = 0; i < s->nref; i++)
        for (size_t q = 0; q < s->nresp; q++) {
            frf_summary u;
            frf_summarise(s, q, i, &u);
            json_t *e = json_object();
            json_object_set_new(e, "response", json_string(u.resp));
            json_object_set_new(e, "reference", json_string(u.ref));
            json_object_set_new(e, "coherence_mean", json_real(u.coh_mean));
            json_object_set_new(e, "coherence_min", json_real(u.coh_min));
            json_array_append_new(fr, e);
        }
    json_object_set_new(root, "frfs", fr);
    int rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    return rc;
}

int hdd_frf_job_write(const hdd_frf_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->set) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: job was not run");
    FILE *f;
    int rc = hdd_outset_fopen(os, "frf.csv", &f, err);
    if (!rc && hdd_frf_write_csv(f, job->set)) rc = hdd_error_set(err, HDD_EIO, "frf.csv", 0, "write error");
    if (!rc && job->uff) {
        rc = hdd_outset_fopen(os, "frf.uff", &f, err);
        if (!rc) rc = hdd_frf_write_uff(f, job->set, job->uff == 2, job->uff_single, job->uff_big, err);
    }
    if (!rc && job->spectra) {
        rc = hdd_outset_fopen(os, "spectra.csv", &f, err);
        if (!rc && hdd_frf_write_spectra_csv(f, job->set))
            rc = hdd_error_set(err, HDD_EIO, "spectra.csv", 0, "write error");
    }
    if (!rc) rc = write_summary(job, os, err);
    if (!rc) rc = write_plots(job, os, err);
    return rc;
}
