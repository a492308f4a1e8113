/* job_grid.c: the stability job's maps over two scenario keys: the least damping ratio of
 * the contact regime (hdd_stability_map; the boundary is its zero contour) and the vibration
 * type of the actuator run at each point (a sweep of the actuator model, hdd_sweep_run), each
 * as a CSV file and a colour map (the vibration types by name, in a legend). */
#include <math.h>
#include <string.h>

#include "hddyn/plot.h"
#include "job_internal.h"

/* Grid of a two-parameter plan as x (first key), y (second key) and z[i + nx j]. */
static void grid_of(const hdd_sweep_plan *p, const double *v, double *x, double *y, double *z)
{
    size_t nx = hdd_sweep_plan_grid_n(p, 0), ny = hdd_sweep_plan_grid_n(p, 1);
    for (size_t i = 0; i < nx; i++)
        x[i] = hdd_sweep_plan_grid_value(p, 0, i);
    for (size_t j = 0; j < ny; j++)
        y[j] = hdd_sweep_plan_grid_value(p, 1, j);
    for (size_t k = 0; k < nx * ny; k++)
        z[hdd_sweep_plan_grid_index(p, k, 0) + nx * hdd_sweep_plan_grid_index(p, k, 1)] = v[k];
}

/* cats, ncat: the names of a categorical v (a legend instead of a colour bar), or NULL, 0 */
static int plot_grid(hdd_outset *os, const char *name, const hdd_sweep_plan *p, const double *v, const char *title,
                     const char *zlabel, int contour, const char *const *cats, size_t ncat, hdd_error *err)
{
    size_t nx = hdd_sweep_plan_grid_n(p, 0), ny = hdd_sweep_plan_grid_n(p, 1);
    const hdd_allocator *al = hdd_error_allocator(err);
    double *x = hdd_mem_malloc(al, nx * sizeof *x), *y = hdd_mem_malloc(al, ny * sizeof *y),
           *z = hdd_mem_malloc(al, nx * ny * sizeof *z);
    int rc = (!x || !y || !z) ? hdd_error_nomem(err) : HDD_OK;
    const char *path;
    if (!rc) rc = hdd_outset_path(os, name, &path, err);
    if (!rc) {
        grid_of(p, v, x, y, z);
        hdd_plot_spec s;
        memset(&s, 0, sizeof s);
        s.title = title;
        s.xlabel = hdd_sweep_plan_key(p, 0);
        s.ylabel = hdd_sweep_plan_key(p, 1);
        s.logx = hdd_sweep_plan_kind(p, 0) == HDD_SWEEP_LOG && x[0] > 0;
        s.logy = hdd_sweep_plan_kind(p, 1) == HDD_SWEEP_LOG && y[0] > 0;
        hdd_plot_extra ex;
        memset(&ex, 0, sizeof ex);
        ex.categories = cats;
        ex.ncategories = ncat;
        rc = hdd_plot_map_ex(path, &s, &ex, x, nx, y, ny, z, zlabel, contour, 0.0, err);
    }
    hdd_mem_free(al, x);
    hdd_mem_free(al, y);
    hdd_mem_free(al, z);
    return rc;
}

/* the two keys of a point, "x,y," */
static void point_keys(FILE *f, const hdd_sweep_plan *p, size_t i)
{
    char b[64];
    for (size_t j = 0; j < 2; j++) {
        hdd_sweep_plan_text(p, i, j, b, sizeof b);
        fprintf(f, "%s,", b);
    }
}

/* ---- stability map ---- */

int stj_map_run(hdd_stability_job *job, hdd_error *err)
{
    const char *specs[2] = {job->spec[STJ_MAP_X], job->spec[STJ_MAP_Y]};
    int rc = stj_make_plan(&job->alloc, specs, 2, &job->map_plan, err);
    size_t n = rc ? 0 : hdd_sweep_plan_npoints(job->map_plan);
    if (!rc && !(job->least = hdd_mem_malloc(&job->alloc, n * sizeof *job->least)))
        rc = hdd_error_nomem(err);
    if (!rc) rc = hdd_stability_map(job->act, job->map_plan, 1, job->least, err);
    if (rc) return rc;
    job->unstable = 0;
    for (size_t i = 0; i < n; i++)
        job->unstable += job->least[i] < 0;
    json_t *m = json_object();
    json_object_set_new(m, "x", json_string(specs[0]));
    json_object_set_new(m, "y", json_string(specs[1]));
    json_object_set_new(m, "points", json_integer((json_int_t)n));
    json_object_set_new(m, "unstable_points", json_integer((json_int_t)job->unstable));
    json_object_set_new(job->sum, "stability_map", m);
    return HDD_OK;
}

int stj_map_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_sweep_plan *p = job->map_plan;
    size_t n = hdd_sweep_plan_npoints(p);
    FILE *f;
    int rc = hdd_outset_fopen(os, "stability_map.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "%s,%s,least_damping_ratio\n", hdd_sweep_plan_key(p, 0), hdd_sweep_plan_key(p, 1));
    for (size_t i = 0; i < n; i++) {
        point_keys(f, p, i);
        stj_csv_real(f, job->least[i], "\n");
    }
    char title[256];
    snprintf(title, sizeof title, "least damping ratio of the contact regime (boundary: 0)%s",
             job->unstable ? "" : " - stable everywhere");
    return plot_grid(os, "stability_map.png", p, job->least, title, "least damping ratio", 1, NULL, 0, err);
}

/* ---- vibration-type map ---- */

static size_t metric_index(const hdd_sweep_model *m, const char *name)
{
    size_t k = 0;
    while (k < m->nmetrics && strcmp(m->metrics[k].name, name) != 0)
        k++;
    return k;
}

/* summary.json's entry: the points of each type */
static void vtype_summary(hdd_stability_job *job, const char *const *specs)
{
    size_t n = job->vt_res->npoints, counts[HDD_ACTUATOR_NVIBRATION] = {0};
    for (size_t i = 0; i < n; i++)
        if (!isnan(job->vt_type[i])) counts[(size_t)job->vt_type[i]]++;
    json_t *o = json_object();
    json_object_set_new(o, "x", json_string(specs[0]));
    json_object_set_new(o, "y", json_string(specs[1]));
    json_object_set_new(o, "sinusoidal", json_integer((json_int_t)counts[0]));
    json_object_set_new(o, "fundamental_impact", json_integer((json_int_t)counts[1]));
    json_object_set_new(o, "high_frequency_impact", json_integer((json_int_t)counts[2]));
    json_object_set_new(o, "no_contact", json_integer((json_int_t)counts[3]));
    json_object_set_new(o, "failed_points", json_integer((json_int_t)job->vt_failed));
    json_object_set_new(job->sum, "vibration_map", o);
}

/* hdd_sweep_run's progress shape */
static void vt_progress(void *ud, size_t done, size_t total, double elapsed_s)
{
    (void)elapsed_s;
    stj_progress_fn(ud, done, total);
}

int stj_vtype_run(hdd_stability_job *job, hdd_error *err)
{
    const char *specs[2] = {job->spec[STJ_VMAP_X], job->spec[STJ_VMAP_Y]};
    const hdd_sweep_model *m = hdd_sweep_actuator_model(job->act);
    int rc = stj_make_plan(&job->alloc, specs, 2, &job->vt_plan, err);
    if (!rc) rc = hdd_sweep_actuator_check(job->act, job->vt_plan, err);
    hdd_error perr; /* the table is the job's; later the first point's error */
    hdd_error_init(&perr, &job->alloc);
    if (!rc)
        rc = stj_pass_error(
            &perr, hdd_sweep_results_create(hdd_sweep_plan_npoints(job->vt_plan), m->nmetrics, &job->vt_res, &perr),
            err);
    if (!rc) {
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = job->opt.threads;
        o.cancel = job->cancel;
        o.progress = job->progress ? vt_progress : NULL;
        o.progress_ud = job;
        o.progress_interval = 0.2;
        o.point_error = &perr;
        rc = hdd_sweep_run(job->vt_plan, m, &o, job->vt_res, err);
    }
    size_t n = rc ? 0 : job->vt_res->npoints;
    if (!rc && !(job->vt_type = hdd_mem_malloc(&job->alloc, (n ? n : 1) * sizeof *job->vt_type)))
        rc = hdd_error_nomem(err);
    if (rc) return rc;
    job->vt_kind = metric_index(m, "vibration_type");
    job->vt_amp = metric_index(m, "eh_amplification");
    job->vt_failed = 0;
    for (size_t i = 0; i < n; i++) {
        job->vt_type[i] = job->vt_res->status[i] ? NAN : job->vt_res->metrics[i * m->nmetrics + job->vt_kind];
        if (isnan(job->vt_type[i])) job->vt_failed++;
    }
    vtype_summary(job, specs);
    if (job->vt_failed) {
        char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(&perr, buf, sizeof buf);
        rc = stj_note(job, err, "vibration map: %zu of %zu points failed; first: %s", job->vt_failed, n, buf);
    }
    return rc;
}

int stj_vtype_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_sweep_plan *p = job->vt_plan;
    const hdd_sweep_model *m = hdd_sweep_actuator_model(job->act);
    const hdd_sweep_metric *kind = &m->metrics[job->vt_kind];
    size_t n = job->vt_res->npoints;
    FILE *f;
    int rc = hdd_outset_fopen(os, "vibration_map.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "%s,%s,vibration_type,eh_amplification\n", hdd_sweep_plan_key(p, 0), hdd_sweep_plan_key(p, 1));
    for (size_t i = 0; i < n; i++) {
        point_keys(f, p, i);
        if (isnan(job->vt_type[i])) {
            fprintf(f, ",\n");
            continue;
        }
        fprintf(f, "%s,", kind->categories[(size_t)job->vt_type[i]]);
        stj_csv_real(f, job->vt_res->metrics[i * m->nmetrics + job->vt_amp], "\n");
    }
    return plot_grid(os, "vibration_map.png", p, job->vt_type, "vibration type", "vibration type", 0, kind->categories,
                     kind->ncategories, err);
}
