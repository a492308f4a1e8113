/* job.c: the sweep job (`hddyn sweep`, sweep.h): what it holds, and the order of its steps.
 *   create: target (the actuator's by default), plan, the target's check of every point, the
 *           plot list, the identity and its fingerprint; no file is touched.
 *   run:    the resume policy of DIR (job_dir.c), the deal of the points over the ranks
 *           (job_deal.c), the points on OpenMP threads with the journal (hdd_sweep_run), and
 *           their collection on rank 0 (job_deal.c).
 *   write:  results.csv and the plots (job_plots.c) into the caller's output set.
 * Under several ranks every step is collective and its status is combined over the ranks, so
 * that every rank takes the same path. */
#include <math.h>
#include <string.h>

#include "job_internal.h"

void hdd_sweep_job_opts_default(hdd_sweep_job_opts *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
    o->sync_interval = 0.1;
}

void hdd_sweep_job_free(hdd_sweep_job *job)
{
    if (!job) return;
    hdd_allocator al = job->alloc;
    hdd_sweep_results_free(job->res);
    hdd_mem_free(&al, job->note);
    hdd_mem_free(&al, job->dir);
    hdd_mem_free(&al, job->identity);
    hdd_sweep_plan_free(job->plan);
    hdd_sweep_actuator_free(job->act);
    hdd_mem_free(&al, job);
}

/* The plan of opts over the target's keys, finished and checked point by point. */
static int build_plan(hdd_sweep_job *job, const hdd_sweep_job_opts *o, hdd_error *err)
{
    int rc = hdd_sweep_plan_create(job->target.keys, job->target.nkeys, &job->plan, err);
    for (size_t i = 0; !rc && i < o->nparams; i++)
        rc = hdd_sweep_plan_add(job->plan, o->params[i], err);
    if (!rc) {
        hdd_sweep_plan_set_samples(job->plan, o->samples, o->seed);
        rc = hdd_sweep_plan_finish(job->plan, err);
    }
    if (!rc && job->target.check) rc = job->target.check(job->target.check_ctx, job->plan, err);
    return rc;
}

static int job_setup(hdd_sweep_job *job, const hdd_sweep_job_opts *o, hdd_error *err)
{
    if (!job->target.model || !job->target.keys || !job->target.base)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep: the target needs a model, a key table and a base");
    if (o->resume && !o->dir) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep: a resume needs a directory");
    if (!(o->sync_interval >= 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep: the sync interval must be >= 0 s");
    if (o->comm && (o->comm->size < 1 || o->comm->rank < 0 || o->comm->rank >= o->comm->size || !o->comm->min_int ||
                    !o->comm->bcast_int || !o->comm->barrier || !o->comm->gather))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep: an incomplete communicator");
    if (o->comm)
        job->comm = *o->comm;
    else
        sj_comm_solo(&job->comm);
    job->resume = o->resume;
    job->threads = o->threads;
    job->sync_interval = o->sync_interval;
    if (o->dir && !(job->dir = hdd_mem_strdup(&job->alloc, o->dir))) return hdd_error_nomem(err);
    int rc = build_plan(job, o, err);
    if (!rc) rc = sj_plots_setup(job, o->plots, err);
    if (!rc) rc = hdd_sweep_identity(job->plan, job->target.model, job->target.base, &job->identity, err);
    if (!rc) job->fingerprint = hdd_sweep_hash(job->identity, strlen(job->identity), HDD_SWEEP_HASH_INIT);
    /* the table exists from the start (every point not done), so hdd_sweep_job_results is
     * never NULL and a run refills it in place */
    if (!rc)
        rc = hdd_sweep_results_create(hdd_sweep_plan_npoints(job->plan), job->target.model->nmetrics, &job->res, err);
    return rc;
}

int hdd_sweep_job_create_target(const hdd_sweep_target *t, const hdd_sweep_job_opts *o, hdd_sweep_job **out,
                                hdd_error *err)
{
    *out = NULL;
    hdd_sweep_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    job->target = *t;
    int rc = job_setup(job, o, err);
    if (rc) {
        hdd_sweep_job_free(job);
        return rc;
    }
    *out = job;
    return HDD_OK;
}

/* the actuator's job over the base scenario `a` (the job takes it) */
static int actuator_job(hdd_sweep_actuator *a, const hdd_sweep_job_opts *o, hdd_sweep_job **out, hdd_error *err)
{
    hdd_sweep_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) {
        hdd_sweep_actuator_free(a);
        return hdd_error_nomem(err);
    }
    job->alloc = *hdd_error_allocator(err);
    job->act = a;
    hdd_sweep_actuator_target(job->act, &job->target);
    int rc = job_setup(job, o, err);
    if (rc) {
        hdd_sweep_job_free(job);
        return rc;
    }
    *out = job;
    return HDD_OK;
}

int hdd_sweep_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_sweep_job_opts *o,
                         hdd_sweep_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_sweep_actuator *a = NULL;
    int rc = hdd_sweep_actuator_create(file, sets, nsets, &a, err);
    return rc ? rc : actuator_job(a, o, out, err);
}

int hdd_sweep_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                              const hdd_sweep_job_opts *o, hdd_sweep_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_sweep_actuator *a = NULL;
    int rc = hdd_sweep_actuator_create_text(name, text, sets, nsets, &a, err);
    return rc ? rc : actuator_job(a, o, out, err);
}

/* ---- run ---- */

typedef struct progress_relay {
    hdd_sweep_progress_fn fn;
    void *ud;
    size_t base, total, scale;
} progress_relay;

/* hdd_sweep_run's progress (points of this run on this rank) as points of the whole sweep */
static void relay(void *ud, size_t done, size_t todo, double elapsed)
{
    const progress_relay *p = ud;
    (void)todo;
    (void)elapsed;
    size_t d = p->base + done * p->scale;
    p->fn(p->ud, d > p->total ? p->total : d, p->total);
}

/* The points of todo on this rank's threads, each journaled (under DIR) as it finishes. */
static int run_points(hdd_sweep_job *job, const size_t *todo, size_t ntodo, size_t already,
                      const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress, void *ud, hdd_error *err)
{
    hdd_sweep_journal *journal = NULL;
    int rc = HDD_OK;
    if (job->dir) {
        char tag[32];
        snprintf(tag, sizeof tag, "%d", job->comm.rank);
        rc = hdd_sweep_journal_open(job->dir, tag, job->fingerprint, job->target.model->nmetrics, 0, job->sync_interval,
                                    &journal, err);
        if (rc) return rc;
    }
    progress_relay pr = {progress, ud, already, job->res->npoints, (size_t)job->comm.size};
    if (progress) progress(ud, already, job->res->npoints);
    hdd_sweep_run_opts ro;
    memset(&ro, 0, sizeof ro);
    ro.threads = job->threads;
    ro.points = todo;
    ro.npoints = ntodo;
    ro.journal = journal;
    ro.progress = progress ? relay : NULL;
    ro.progress_ud = &pr;
    ro.progress_interval = 0.2;
    ro.cancel = cancel;
    ro.point_error = &job->point_err;
    rc = hdd_sweep_run(job->plan, job->target.model, &ro, job->res, err);
    int crc = hdd_sweep_journal_close(journal, rc ? NULL : err);
    return rc ? rc : crc;
}

/* Every point back to not done (metrics NAN, status 0), as hdd_sweep_results_create makes it. */
static void clear_results(hdd_sweep_results *r)
{
    for (size_t i = 0; i < r->npoints * r->nmetrics; i++) r->metrics[i] = NAN;
    memset(r->status, 0, r->npoints * sizeof *r->status);
    memset(r->done, 0, r->npoints);
}

int hdd_sweep_job_run(hdd_sweep_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                      void *progress_ud, hdd_error *err)
{
    job->complete = 0;
    job->resumed = job->nfailed = 0;
    hdd_error_init(&job->point_err, &job->alloc);
    clear_results(job->res);
    /* cancelled before the start: nothing touched */
    int rc =
        cancel && *cancel ? hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted before the sweep started") : HDD_OK;
    rc = sj_all_status(job, rc);
    if (rc) return rc;
    size_t npoints = hdd_sweep_plan_npoints(job->plan);
    if (job->dir) rc = sj_dir_prepare(job, err);
    if (rc) return rc;
    const hdd_allocator *al = hdd_error_allocator(err);
    int *owner = hdd_mem_malloc(al, (npoints ? npoints : 1) * sizeof *owner);
    size_t *todo = hdd_mem_malloc(al, (npoints ? npoints : 1) * sizeof *todo);
    size_t ntodo = 0;
    rc = owner && todo ? HDD_OK : hdd_error_nomem(err);
    rc = sj_all_status(job, rc);
    if (!rc) rc = sj_all_status(job, sj_deal(job, owner, todo, &ntodo, &job->resumed, err));
    if (!rc) rc = sj_all_status(job, run_points(job, todo, ntodo, job->resumed, cancel, progress, progress_ud, err));
    if (!rc) rc = sj_collect(job, owner, err);
    hdd_mem_free(al, owner);
    hdd_mem_free(al, todo);
    job->complete = rc == HDD_OK;
    return rc;
}

/* ---- write ---- */

int hdd_sweep_job_write(const hdd_sweep_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->complete)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "sweep: write needs a run that finished every point");
    if (job->comm.rank != 0) return HDD_OK;
    FILE *f;
    int rc = hdd_outset_fopen(os, "results.csv", &f, err);
    if (!rc) rc = hdd_sweep_write_csv(f, job->plan, job->target.model, job->res, err);
    if (!rc) rc = sj_plots_write(job, os, err);
    return rc;
}

/* ---- accessors ---- */

const hdd_sweep_plan *hdd_sweep_job_plan(const hdd_sweep_job *job)
{
    return job->plan;
}
const hdd_sweep_model *hdd_sweep_job_model(const hdd_sweep_job *job)
{
    return job->target.model;
}
const hdd_sweep_results *hdd_sweep_job_results(const hdd_sweep_job *job)
{
    return job->res;
}
size_t hdd_sweep_job_npoints(const hdd_sweep_job *job)
{
    return hdd_sweep_plan_npoints(job->plan);
}
size_t hdd_sweep_job_resumed(const hdd_sweep_job *job)
{
    return job->resumed;
}
size_t hdd_sweep_job_nfailed(const hdd_sweep_job *job)
{
    return job->nfailed;
}
const hdd_error *hdd_sweep_job_point_error(const hdd_sweep_job *job)
{
    return &job->point_err;
}
size_t hdd_sweep_job_notes(const hdd_sweep_job *job, const char *const **notes)
{
    *notes = job->note ? (const char *const *)&job->note : NULL;
    return job->note ? 1 : 0;
}
size_t hdd_sweep_job_warnings(const hdd_sweep_job *job, const char *const **w)
{
    *w = job->target.warnings;
    return job->target.nwarnings;
}
const char *hdd_sweep_job_identity(const hdd_sweep_job *job)
{
    return job->identity;
}
