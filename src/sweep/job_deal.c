/* job_deal.c: which rank runs which point, and the collection of the points on rank 0. A
 * point already done (found in a journal) belongs to the lowest rank that holds it; the
 * remaining points are dealt round-robin in index order, so every rank computes the same
 * deal without a message. At the end each rank sends the points it answers for, exactly
 * once, to rank 0 (hdd_sweep_comm.gather), whose table is then complete. */
#include <limits.h>

#include "job_internal.h"

int sj_deal(hdd_sweep_job *job, int *owner, size_t *todo, size_t *ntodo, size_t *already, hdd_error *err)
{
    const hdd_sweep_results *r = job->res;
    size_t npoints = r->npoints, size = (size_t)job->comm.size;
    int rank = job->comm.rank;
    if (npoints > (size_t)INT_MAX && size > 1)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0, "sweep: %zu points are too many to share between ranks",
                             npoints);
    for (size_t i = 0; i < npoints; i++)
        owner[i] = r->done[i] ? rank : INT_MAX;
    if (size > 1) {
        int rc = job->comm.min_int(job->comm.ctx, owner, npoints);
        if (rc) return hdd_error_set(err, rc, NULL, 0, "sweep: the ranks could not share the points");
    }
    size_t pending = 0;
    *ntodo = *already = 0;
    for (size_t i = 0; i < npoints; i++) {
        if (owner[i] != INT_MAX) {
            (*already)++;
            continue;
        }
        if ((int)(pending % size) == rank) todo[(*ntodo)++] = i;
        owner[i] = (int)(pending % size);
        pending++;
    }
    return HDD_OK;
}

int sj_collect(hdd_sweep_job *job, const int *owner, hdd_error *err)
{
    int rc = HDD_OK;
    if (job->comm.size > 1) {
        rc = job->comm.gather(job->comm.ctx, owner, job->res, err);
        rc = sj_all_status(job, rc);
        if (rc) return rc;
    }
    int nfailed = 0;
    if (job->comm.rank == 0)
        for (size_t i = 0; i < job->res->npoints; i++)
            nfailed += job->res->status[i] != 0;
    if (job->comm.size > 1 && (rc = job->comm.bcast_int(job->comm.ctx, &nfailed, 1)))
        return hdd_error_set(err, rc, NULL, 0, "sweep: the ranks could not share the failed count");
    job->nfailed = (size_t)nfailed;
    return HDD_OK;
}
