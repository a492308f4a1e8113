/* fake_comm.c: a sweep communicator over threads (fake_comm.h). */
#include "fake_comm.h"

#include <stdlib.h>
#include <string.h>

static void meet(fake_rank *r) { pthread_barrier_wait(&r->w->bar); }

static int f_min_int(void *ctx, int *v, size_t n)
{
    fake_rank *r = ctx;
    fake_world *w = r->w;
    w->v[r->rank] = v;
    meet(r);
    int *tmp = malloc((n ? n : 1) * sizeof *tmp);
    if (!tmp) abort();
    for (size_t i = 0; i < n; i++) {
        tmp[i] = v[i];
        for (int q = 0; q < w->size; q++)
            if (w->v[q][i] < tmp[i]) tmp[i] = w->v[q][i];
    }
    meet(r); /* every rank has read before any writes */
    memcpy(v, tmp, n * sizeof *v);
    free(tmp);
    meet(r);
    return HDD_OK;
}

static int f_bcast_int(void *ctx, int *v, size_t n)
{
    fake_rank *r = ctx;
    r->w->v[r->rank] = v;
    meet(r);
    if (r->rank) memcpy(v, r->w->v[0], n * sizeof *v);
    meet(r);
    return HDD_OK;
}

static void f_barrier(void *ctx) { meet(ctx); }

static int f_gather(void *ctx, const int *owner, hdd_sweep_results *res, hdd_error *err)
{
    (void)err;
    fake_rank *r = ctx;
    fake_world *w = r->w;
    w->res[r->rank] = res;
    w->owner[r->rank] = owner;
    meet(r);
    if (r->rank == 0)
        for (int q = 1; q < w->size; q++) {
            const hdd_sweep_results *o = w->res[q];
            for (size_t i = 0; i < res->npoints; i++) {
                if (owner[i] != q) continue;
                res->status[i] = o->status[i];
                memcpy(res->metrics + i * res->nmetrics, o->metrics + i * res->nmetrics,
                       res->nmetrics * sizeof *res->metrics);
                res->done[i] = 1;
            }
        }
    meet(r);
    return HDD_OK;
}

void fake_world_init(fake_world *w, int size)
{
    if (size < 2 || size > FAKE_COMM_MAX) abort();
    memset(w, 0, sizeof *w);
    w->size = size;
    pthread_barrier_init(&w->bar, NULL, (unsigned)size);
}

void fake_world_destroy(fake_world *w) { pthread_barrier_destroy(&w->bar); }

void fake_comm(fake_world *w, int rank, fake_rank *r, hdd_sweep_comm *c)
{
    r->w = w;
    r->rank = rank;
    memset(c, 0, sizeof *c);
    c->rank = rank;
    c->size = w->size;
    c->ctx = r;
    c->min_int = f_min_int;
    c->bcast_int = f_bcast_int;
    c->barrier = f_barrier;
    c->gather = f_gather;
}

void fake_world_run(fake_world *w, void *(*fn)(void *), void **args)
{
    pthread_t t[FAKE_COMM_MAX];
    for (int q = 0; q < w->size; q++)
        if (pthread_create(&t[q], NULL, fn, args[q]) != 0) abort();
    for (int q = 0; q < w->size; q++) pthread_join(t[q], NULL);
}
