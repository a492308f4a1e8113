/* run.c: evaluates sweep points with OpenMP threads. One model worker per thread, created
 * before the parallel region and reused for every point the thread takes; points are handed
 * out one at a time (dynamic schedule) because their cost varies (an impacting point costs
 * more than a sinusoidal one). Each finished point is stored at its index in the results
 * table and appended to the journal at once. */
#include <math.h>
#include <string.h>
#include <time.h>

#include <omp.h>

#include "hddyn/sweep.h"

#define ASSIGN_MAX HDD_SWEEP_ASSIGN_MAX

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int hdd_sweep_threads(int requested)
{
    if (!hdd_blas_thread_safe()) return 1; /* points call LAPACK (plans: expm, eigenvalues) */
    return requested > 0 ? requested : omp_get_max_threads();
}

int hdd_sweep_run(const hdd_sweep_plan *p, const hdd_sweep_model *m, const hdd_sweep_run_opts *opts,
                  hdd_sweep_results *r, hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p), nm = m->nmetrics;
    /* the run's own arrays from err's allocator; the workers and the points they evaluate, on
     * every thread, from the plan's (sweep.h) */
    const hdd_allocator *al = hdd_error_allocator(err), *pa = hdd_sweep_plan_allocator(p);
    if (r->npoints != hdd_sweep_plan_npoints(p) || r->nmetrics != nm)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep results do not match the plan");
    /* the work list */
    size_t ntodo = 0;
    size_t *todo = NULL;
    if (opts->points) {
        for (size_t k = 0; k < opts->npoints; k++)
            if (opts->points[k] >= r->npoints)
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "point %zu is beyond the sweep", opts->points[k]);
        ntodo = opts->npoints;
    } else {
        todo = hdd_mem_malloc(al, (r->npoints ? r->npoints : 1) * sizeof *todo);
        if (!todo) return hdd_error_nomem(err);
        for (size_t i = 0; i < r->npoints; i++)
            if (!r->done[i]) todo[ntodo++] = i;
    }
    const size_t *list = opts->points ? opts->points : todo;

    int nt = hdd_sweep_threads(opts->threads);
    if ((size_t)nt > ntodo) nt = ntodo ? (int)ntodo : 1;
    void **workers = hdd_mem_calloc(al, (size_t)nt, sizeof *workers);
    char *abuf = hdd_mem_malloc(al, (size_t)nt * (np ? np : 1) * ASSIGN_MAX);
    const char **aptr = hdd_mem_malloc(al, (size_t)nt * (np ? np : 1) * sizeof *aptr);
    int rc = HDD_OK;
    if (!workers || !abuf || !aptr) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (int t = 0; t < nt && !rc; t++) {
        hdd_error werr;
        hdd_error_init(&werr, pa);
        if ((rc = m->worker_create(m->ctx, &workers[t], &werr)))
            hdd_error_set(err, werr.code ? werr.code : rc, werr.file[0] ? werr.file : NULL, werr.line, "%s", werr.msg);
    }
    if (rc) goto done;

    size_t ndone = 0;
    int stop = 0, machine_rc = HDD_OK, have_point_err = 0;
    double t0 = now_s(), last = t0;
    double interval = opts->progress_interval > 0 ? opts->progress_interval : 0.25;

#pragma omp parallel num_threads(nt)
    {
        int t = omp_get_thread_num();
        char *mine = abuf + (size_t)t * np * ASSIGN_MAX;
        const char **ptrs = aptr + (size_t)t * np;
        hdd_error perr;
#pragma omp for schedule(dynamic, 1)
        for (size_t k = 0; k < ntodo; k++) {
            int halt;
#pragma omp atomic read
            halt = stop;
            if (halt || (opts->cancel && *opts->cancel)) continue;
            size_t i = list[k];
            hdd_sweep_plan_assign(p, i, mine, ptrs);
            double *row = r->metrics + i * nm;
            hdd_error_init(&perr, pa);
            int st = m->eval(workers[t], ptrs, np, row, &perr);
            if (st) {
                for (size_t k2 = 0; k2 < nm; k2++)
                    row[k2] = NAN;
                if (opts->point_error) {
#pragma omp critical(hdd_sweep_point_error)
                    if (!have_point_err) {
                        have_point_err = 1; /* the message only: the caller's context keeps its allocator */
                        hdd_error_dismiss(opts->point_error);
                        hdd_error_set(opts->point_error, perr.code ? perr.code : st, perr.file[0] ? perr.file : NULL,
                                      perr.line, "%s", perr.msg);
                    }
                }
            }
            r->status[i] = st;
            int jrc = HDD_OK;
            hdd_error jerr;
            hdd_error_init(&jerr, pa);
            if (opts->journal) jrc = hdd_sweep_journal_append(opts->journal, i, st, row, &jerr);
            if (jrc) {
#pragma omp critical(hdd_sweep_machine_error)
                if (!machine_rc) {
                    machine_rc = jrc;
                    hdd_error_set(err, jerr.code, jerr.file, jerr.line, "%s", jerr.msg);
                }
#pragma omp atomic write
                stop = 1;
                continue; /* not committed, so not done: --resume recomputes it */
            }
            r->done[i] = 1;
            size_t nd;
#pragma omp atomic capture
            nd = ++ndone;
            if (opts->progress) {
                double now = now_s();
#pragma omp critical(hdd_sweep_progress)
                if (now - last >= interval) {
                    last = now;
                    opts->progress(opts->progress_ud, nd, ntodo, now - t0);
                }
            }
        }
    }
    if (opts->progress) opts->progress(opts->progress_ud, ndone, ntodo, now_s() - t0);
    if (machine_rc)
        rc = machine_rc;
    else if (ndone < ntodo)
        rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted after %zu of %zu points", ndone, ntodo);
done:
    if (workers)
        for (int t = 0; t < nt; t++)
            if (workers[t]) m->worker_free(workers[t]);
    hdd_mem_free(al, workers);
    hdd_mem_free(al, abuf);
    hdd_mem_free(al, aptr);
    hdd_mem_free(al, todo);
    return rc;
}
