/* job_bif.c: the stability job's bifurcation diagram: Poincare samples of Y_p and E_h once per
 * revolution after the transient at every point of a grid of one key
 * (hdd_stability_bifurcation, docs/theory.md 4.4), as bifurcation.csv and two scatter plots.
 * A point that fails leaves empty cells and is counted in the job's notes. */
#include <math.h>
#include <string.h>

#include "hddyn/plot.h"
#include "job_internal.h"

int stj_bif_run(hdd_stability_job *job, hdd_error *err)
{
    const char *spec = job->spec[STJ_BIF];
    int rc = stj_make_plan(&job->alloc, &spec, 1, &job->bif_plan, err);
    size_t n = rc ? 0 : hdd_sweep_plan_npoints(job->bif_plan), ns = job->opt.bif_samples;
    if (!rc) {
        job->Yp = hdd_mem_malloc(&job->alloc, n * ns * sizeof *job->Yp);
        job->Eh = hdd_mem_malloc(&job->alloc, n * ns * sizeof *job->Eh);
        job->bif_status = hdd_mem_malloc(&job->alloc, n * sizeof *job->bif_status);
        if (!job->Yp || !job->Eh || !job->bif_status) rc = hdd_error_nomem(err);
    }
    hdd_error perr;
    hdd_error_init(&perr, hdd_error_allocator(err));
    hdd_stability_bif_opts bo;
    hdd_stability_bif_opts_default(&bo);
    bo.transient_revs = (size_t)job->opt.bif_transient_revs;
    bo.nsamples = ns;
    bo.threads = job->opt.threads;
    bo.cancel = job->cancel;
    bo.progress = stj_progress_fn;
    bo.progress_ud = job;
    if (!rc) rc = hdd_stability_bifurcation(job->act, job->bif_plan, &bo, job->Yp, job->Eh, job->bif_status, &perr, err);
    if (rc) return rc;
    job->bif_failed = 0;
    for (size_t i = 0; i < n; i++)
        job->bif_failed += job->bif_status[i] != 0;
    json_t *b = json_object();
    json_object_set_new(b, "parameter", json_string(spec));
    json_object_set_new(b, "transient_revs", json_real(job->opt.bif_transient_revs));
    json_object_set_new(b, "samples_per_point", json_integer((json_int_t)ns));
    json_object_set_new(b, "failed_points", json_integer((json_int_t)job->bif_failed));
    json_object_set_new(job->sum, "bifurcation", b);
    if (job->bif_failed) {
        char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(&perr, buf, sizeof buf);
        rc = stj_note(job, err, "bifurcation: %zu of %zu points failed (empty cells); first: %s", job->bif_failed, n,
                      buf);
    }
    return rc;
}

static int write_csv(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_sweep_plan *p = job->bif_plan;
    size_t n = hdd_sweep_plan_npoints(p), ns = job->opt.bif_samples;
    FILE *f;
    int rc = hdd_outset_fopen(os, "bifurcation.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "%s,sample,Yp,Eh\n", hdd_sweep_plan_key(p, 0));
    char b[64];
    for (size_t i = 0; i < n; i++) {
        hdd_sweep_plan_text(p, i, 0, b, sizeof b);
        for (size_t k = 0; k < ns; k++) {
            fprintf(f, "%s,%zu,", b, k);
            stj_csv_real(f, job->Yp[i * ns + k], ",");
            stj_csv_real(f, job->Eh[i * ns + k], "\n");
        }
    }
    return HDD_OK;
}

/* One scatter plot of v (Yp or Eh) against the key; failed points (NAN) are left out. x, y:
 * scratch of n * ns each. */
static int plot_samples(const hdd_stability_job *job, hdd_outset *os, const char *name, const double *v,
                        const char *ylabel, double *x, double *y, hdd_error *err)
{
    const hdd_sweep_plan *p = job->bif_plan;
    size_t n = hdd_sweep_plan_npoints(p), ns = job->opt.bif_samples, k = 0;
    const char *path;
    int rc = hdd_outset_path(os, name, &path, err);
    if (rc) return rc;
    for (size_t i = 0; i < n; i++)
        for (size_t s = 0; s < ns; s++)
            if (isfinite(v[i * ns + s])) {
                x[k] = hdd_sweep_plan_value(p, i, 0);
                y[k++] = v[i * ns + s];
            }
    char title[200];
    snprintf(title, sizeof title, "Poincare samples once per revolution after %.0f revolutions",
             job->opt.bif_transient_revs);
    hdd_plot_spec s;
    memset(&s, 0, sizeof s);
    s.title = title;
    s.xlabel = hdd_sweep_plan_key(p, 0);
    s.ylabel = ylabel;
    s.logx = hdd_sweep_plan_kind(p, 0) == HDD_SWEEP_LOG && hdd_sweep_plan_value(p, 0, 0) > 0;
    hdd_series ser = {x, y, k, NULL, 1};
    return hdd_plot_lines(path, &s, &ser, 1, err);
}

int stj_bif_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    size_t m = hdd_sweep_plan_npoints(job->bif_plan) * job->opt.bif_samples;
    int rc = write_csv(job, os, err);
    const hdd_allocator *al = hdd_error_allocator(err);
    double *x = rc ? NULL : hdd_mem_malloc(al, (m ? m : 1) * sizeof *x),
           *y = rc ? NULL : hdd_mem_malloc(al, (m ? m : 1) * sizeof *y);
    if (!rc && (!x || !y)) rc = hdd_error_nomem(err);
    if (!rc) rc = plot_samples(job, os, "bifurcation_Yp.png", job->Yp, "Y_p (Poincare)", x, y, err);
    if (!rc) rc = plot_samples(job, os, "bifurcation_Eh.png", job->Eh, "E_h (Poincare)", x, y, err);
    hdd_mem_free(al, x);
    hdd_mem_free(al, y);
    return rc;
}
