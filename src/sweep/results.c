/* results.c: the sweep's results table (one row of metrics per point, by point index; an object
 * created and freed as a whole) and
 * its CSV writer. Rows are written in point order from the table, so the file's bytes do not
 * depend on the order in which points finished, on the thread count or on the MPI ranks. */
#include <math.h>
#include <string.h>

#include "hddyn/sweep.h"

int hdd_sweep_results_create(size_t npoints, size_t nmetrics, hdd_sweep_results **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_sweep_results *r = hdd_mem_calloc(al, 1, sizeof *r);
    if (!r) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sweep results: out of memory (%zu points)", npoints);
    r->alloc = *al;
    r->npoints = npoints;
    r->nmetrics = nmetrics;
    r->metrics = hdd_mem_malloc(al, (npoints * nmetrics > 0 ? npoints * nmetrics : 1) * sizeof *r->metrics);
    r->status = hdd_mem_calloc(al, npoints ? npoints : 1, sizeof *r->status);
    r->done = hdd_mem_calloc(al, npoints ? npoints : 1, 1);
    if (!r->metrics || !r->status || !r->done) {
        hdd_sweep_results_free(r);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "sweep results: out of memory (%zu points)", npoints);
    }
    for (size_t i = 0; i < npoints * nmetrics; i++)
        r->metrics[i] = NAN;
    *out = r;
    return HDD_OK;
}

void hdd_sweep_results_free(hdd_sweep_results *r)
{
    if (!r) return;
    hdd_allocator al = r->alloc;
    hdd_mem_free(&al, r->metrics);
    hdd_mem_free(&al, r->status);
    hdd_mem_free(&al, r->done);
    hdd_mem_free(&al, r);
}

size_t hdd_sweep_results_count_done(const hdd_sweep_results *r)
{
    size_t n = 0;
    for (size_t i = 0; i < r->npoints; i++)
        n += r->done[i] != 0;
    return n;
}

static void fmt_metric(const hdd_sweep_metric *m, double v, char *buf, size_t len)
{
    buf[0] = '\0';
    if (!isfinite(v)) return; /* never print a non-number as a number: leave the cell empty */
    switch (m->kind) {
    case HDD_METRIC_REAL:
        hdd_fmt_real(buf, len, v);
        break;
    case HDD_METRIC_INT:
        snprintf(buf, len, "%.0f", v);
        break;
    case HDD_METRIC_CATEGORY:
        if (v >= 0 && v < (double)m->ncategories && v == floor(v)) snprintf(buf, len, "%s", m->categories[(size_t)v]);
        break;
    }
}

int hdd_sweep_write_csv(FILE *f, const hdd_sweep_plan *p, const hdd_sweep_model *m, const hdd_sweep_results *r,
                        hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p);
    if (r->npoints != hdd_sweep_plan_npoints(p) || r->nmetrics != m->nmetrics)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep results do not match the plan");
    for (size_t i = 0; i < r->npoints; i++)
        if (!r->done[i]) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep point %zu has not been evaluated", i);
    fputs("point", f);
    for (size_t j = 0; j < np; j++)
        fprintf(f, ",%s", hdd_sweep_plan_key(p, j));
    for (size_t k = 0; k < m->nmetrics; k++)
        fprintf(f, ",%s", m->metrics[k].name);
    fputs(",status\n", f);
    char buf[64];
    for (size_t i = 0; i < r->npoints; i++) {
        fprintf(f, "%zu", i);
        for (size_t j = 0; j < np; j++) {
            hdd_sweep_plan_text(p, i, j, buf, sizeof buf);
            fprintf(f, ",%s", buf);
        }
        const double *row = r->metrics + i * r->nmetrics;
        for (size_t k = 0; k < m->nmetrics; k++) {
            if (r->status[i] == 0)
                fmt_metric(&m->metrics[k], row[k], buf, sizeof buf);
            else
                buf[0] = '\0';
            fprintf(f, ",%s", buf);
        }
        fprintf(f, ",%s\n", r->status[i] == 0 ? "ok" : hdd_strerror(r->status[i]));
    }
    if (ferror(f)) return hdd_error_set(err, HDD_EIO, NULL, 0, "results.csv: write error");
    return HDD_OK;
}
