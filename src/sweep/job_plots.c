/* job_plots.c: the plots of a sweep. One metric per plot, against the one grid parameter
 * that varies (a line), or as a colour map over the two that vary; a categorical metric is
 * drawn with its names (on the axis or in a legend). Failed points and non-finite values are
 * left out (a gap in the map). A Monte Carlo sweep, more than two varying parameters or a
 * parameter of words give no plots (results.csv has the points), and the job says why. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "job_internal.h"

static int metric_index(const hdd_sweep_model *m, const char *name)
{
    for (size_t k = 0; k < m->nmetrics; k++)
        if (strcmp(m->metrics[k].name, name) == 0) return (int)k;
    return -1;
}

/* "a, b, c": the metric names of the model, for the message of a bad plot list. */
static void metric_names(const hdd_sweep_model *m, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < m->nmetrics && at < len; k++)
        at += (size_t)snprintf(buf + at, len - at, "%s%s", k ? ", " : "", m->metrics[k].name);
}

/* The plot list into metric indices; HDD_EUSAGE for an unknown metric (the message lists the
 * metrics). */
static int plot_list(const char *arg, const hdd_sweep_model *m, int *idx, size_t *n, hdd_error *err)
{
    char known[HDD_ERROR_MSG_MAX / 2];
    metric_names(m, known, sizeof known);
    *n = 0;
    if (!arg || strcmp(arg, "none") == 0) return HDD_OK;
    const char *c = arg;
    while (*c) {
        const char *e = strchr(c, ',');
        size_t l = e ? (size_t)(e - c) : strlen(c);
        char name[64];
        if (l == 0 || l >= sizeof name)
            return hdd_error_set(err, HDD_EUSAGE, "--plot", 0, "bad metric list '%s' (metrics: %s; or none)", arg,
                                 known);
        memcpy(name, c, l);
        name[l] = '\0';
        int k = metric_index(m, name);
        if (k < 0)
            return hdd_error_set(err, HDD_EUSAGE, "--plot", 0, "unknown metric '%s' (metrics: %s; or none)", name,
                                 known);
        for (size_t q = 0; q < *n; q++) /* (a repeat used to be plotted twice, and the 17th dropped) */
            if (idx[q] == k) return hdd_error_set(err, HDD_EUSAGE, "--plot", 0, "metric '%s' is listed twice", name);
        if (*n >= SJ_MAX_PLOTS) return hdd_error_set(err, HDD_EUSAGE, "--plot", 0, "at most 16 metrics");
        idx[(*n)++] = k;
        c = e ? e + 1 : c + l;
    }
    return HDD_OK;
}

static int set_note(hdd_sweep_job *job, const char *text, hdd_error *err)
{
    if (!(job->note = hdd_mem_strdup(&job->alloc, text))) return hdd_error_nomem(err);
    return HDD_OK;
}

int sj_plots_setup(hdd_sweep_job *job, const char *list, hdd_error *err)
{
    const hdd_sweep_plan *p = job->plan;
    job->shape = SJ_PLOT_NONE;
    int rc = plot_list(list ? list : job->target.default_plots, job->target.model, job->plot_idx, &job->nplot, err);
    if (rc || job->nplot == 0) return rc;
    size_t np = hdd_sweep_plan_nparams(p), ng = 0;
    for (size_t j = 0; j < np; j++) {
        if (hdd_sweep_plan_grid_n(p, j) == 0)
            return set_note(job, "no plots for a Monte Carlo sweep (results.csv has the samples)", err);
        if (hdd_sweep_plan_grid_n(p, j) > 1) {
            if (ng == 2) return set_note(job, "plots need one or two varying parameters; none written", err);
            job->grid[ng++] = j;
        }
    }
    if (ng == 0) return HDD_OK;
    for (size_t g = 0; g < ng; g++)
        if (isnan(hdd_sweep_plan_grid_value(p, job->grid[g], 0))) {
            char note[HDD_SWEEP_KEY_MAX + 32];
            snprintf(note, sizeof note, "%s takes words: no plots", hdd_sweep_plan_key(p, job->grid[g]));
            return set_note(job, note, err);
        }
    job->shape = ng == 1 ? SJ_PLOT_LINE : SJ_PLOT_MAP;
    return HDD_OK;
}

/* Metric k of point i, NAN for a failed point. */
static double value_of(const hdd_sweep_results *r, size_t i, size_t k)
{
    return r->status[i] == 0 ? r->metrics[i * r->nmetrics + k] : NAN;
}

/* The metric against the one varying parameter; the other parameters hold one value each, so
 * every point is on the line. x, y: npoints each. */
static int plot_line(const hdd_sweep_job *job, const char *path, const hdd_sweep_metric *met, size_t k, double *x,
                     double *y, const hdd_plot_extra *ex, hdd_error *err)
{
    const hdd_sweep_plan *p = job->plan;
    const hdd_sweep_results *r = job->res;
    size_t g = job->grid[0], n = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        double v = value_of(r, i, k);
        if (!isfinite(v)) continue;
        x[n] = hdd_sweep_plan_value(p, i, g);
        y[n++] = v;
    }
    if (n == 0) return HDD_OK;
    char title[256];
    snprintf(title, sizeof title, "hddyn sweep: %s against %s", met->name, hdd_sweep_plan_key(p, g));
    hdd_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.title = title;
    spec.xlabel = hdd_sweep_plan_key(p, g);
    spec.ylabel = met->name;
    spec.logx = hdd_sweep_plan_kind(p, g) == HDD_SWEEP_LOG && x[0] > 0;
    hdd_series s = {x, y, n, NULL, 2};
    return hdd_plot_lines_ex(path, &spec, ex, &s, 1, err);
}

/* The metric as a colour map over the two varying parameters. x: the two grids, z: npoints. */
static int plot_map(const hdd_sweep_job *job, const char *path, const hdd_sweep_metric *met, size_t k, double *x,
                    double *z, const hdd_plot_extra *ex, hdd_error *err)
{
    const hdd_sweep_plan *p = job->plan;
    const hdd_sweep_results *r = job->res;
    size_t ga = job->grid[0], gb = job->grid[1];
    size_t nx = hdd_sweep_plan_grid_n(p, ga), ny = hdd_sweep_plan_grid_n(p, gb);
    double *gx = x, *gy = x + nx;
    for (size_t i = 0; i < nx; i++)
        gx[i] = hdd_sweep_plan_grid_value(p, ga, i);
    for (size_t j = 0; j < ny; j++)
        gy[j] = hdd_sweep_plan_grid_value(p, gb, j);
    for (size_t i = 0; i < r->npoints; i++)
        z[hdd_sweep_plan_grid_index(p, i, ga) + nx * hdd_sweep_plan_grid_index(p, i, gb)] = value_of(r, i, k);
    char title[256];
    snprintf(title, sizeof title, "hddyn sweep: %s over %s and %s", met->name, hdd_sweep_plan_key(p, ga),
             hdd_sweep_plan_key(p, gb));
    hdd_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.title = title;
    spec.xlabel = hdd_sweep_plan_key(p, ga);
    spec.ylabel = hdd_sweep_plan_key(p, gb);
    spec.logx = hdd_sweep_plan_kind(p, ga) == HDD_SWEEP_LOG && gx[0] > 0;
    spec.logy = hdd_sweep_plan_kind(p, gb) == HDD_SWEEP_LOG && gy[0] > 0;
    return hdd_plot_map_ex(path, &spec, ex, gx, nx, gy, ny, z, met->name, 0, 0.0, err);
}

int sj_plots_write(const hdd_sweep_job *job, hdd_outset *os, hdd_error *err)
{
    if (job->shape == SJ_PLOT_NONE) return HDD_OK;
    size_t n = job->res->npoints;
    const hdd_allocator *al = hdd_error_allocator(err);
    double *x = hdd_mem_malloc(al, n * sizeof *x), *y = hdd_mem_malloc(al, n * sizeof *y);
    int rc = (!x || !y) ? hdd_error_nomem(err) : HDD_OK;
    for (size_t q = 0; !rc && q < job->nplot; q++) {
        size_t k = (size_t)job->plot_idx[q];
        const hdd_sweep_metric *met = &job->target.model->metrics[k];
        char name[96];
        snprintf(name, sizeof name, "%s.png", met->name);
        const char *path;
        if ((rc = hdd_outset_path(os, name, &path, err))) break;
        hdd_plot_extra ex; /* a categorical metric: its names on the axis or in a legend, not 0, 1, 2 */
        memset(&ex, 0, sizeof ex);
        if (met->kind == HDD_METRIC_CATEGORY) {
            ex.categories = met->categories;
            ex.ncategories = met->ncategories;
        }
        rc = job->shape == SJ_PLOT_LINE ? plot_line(job, path, met, k, x, y, &ex, err)
                                        : plot_map(job, path, met, k, x, y, &ex, err);
    }
    hdd_mem_free(al, x);
    hdd_mem_free(al, y);
    return rc;
}
