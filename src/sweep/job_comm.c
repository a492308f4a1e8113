/* job_comm.c: the communicator of a sweep that runs in one process (rank 0 of 1: every
 * collective is the identity), the combination of a status over the ranks, and the ranks'
 * agreement that every one of them could start (hdd_sweep_comm_agree). */
#include "job_internal.h"

static int solo_min_int(void *ctx, int *v, size_t n)
{
    (void)ctx;
    (void)v;
    (void)n;
    return HDD_OK;
}

static void solo_barrier(void *ctx)
{
    (void)ctx;
}

static int solo_gather(void *ctx, const int *owner, hdd_sweep_results *r, hdd_error *err)
{
    (void)ctx;
    (void)owner;
    (void)r;
    (void)err;
    return HDD_OK; /* rank 0 holds every point already */
}

void sj_comm_solo(hdd_sweep_comm *c)
{
    c->rank = 0;
    c->size = 1;
    c->ctx = NULL;
    c->min_int = solo_min_int;
    c->bcast_int = solo_min_int; /* the identity, as the minimum over one rank */
    c->barrier = solo_barrier;
    c->gather = solo_gather;
}

int sj_all_status(const hdd_sweep_job *job, int rc)
{
    int worst = rc;
    if (job->comm.size > 1 && job->comm.min_int(job->comm.ctx, &worst, 1) != HDD_OK && !worst) worst = HDD_EIO;
    return worst;
}

int hdd_sweep_comm_agree(const hdd_sweep_comm *c, int code, int *lead_code)
{
    if (lead_code) *lead_code = code;
    if (!c || c->size <= 1) return code;
    int v[1] = {-code}; /* the minimum of -code: the largest code */
    if (c->min_int(c->ctx, v, 1) != HDD_OK) return code > 1 ? code : 1;
    int lead[1] = {code};
    if (c->bcast_int(c->ctx, lead, 1) != HDD_OK) return code > 1 ? code : 1;
    if (lead_code) *lead_code = lead[0];
    return -v[0];
}
