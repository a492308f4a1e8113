/* fake_comm.h: a sweep communicator (hdd_sweep_comm) whose ranks are threads of one test
 * process, for the tests of the sweep's collectives without MPI. Each collective meets at a
 * barrier of all ranks; the minimum, the broadcast and the gather are computed as MPI's are. */
#ifndef HDD_TEST_FAKE_COMM_H
#define HDD_TEST_FAKE_COMM_H

#include <pthread.h>

#include "hddyn/sweep.h"

#define FAKE_COMM_MAX 8

typedef struct fake_world {
    int size;
    pthread_barrier_t bar;
    int *v[FAKE_COMM_MAX];
    hdd_sweep_results *res[FAKE_COMM_MAX];
    const int *owner[FAKE_COMM_MAX];
} fake_world;

typedef struct fake_rank {
    fake_world *w;
    int rank;
} fake_rank;

/* A world of size ranks (2..FAKE_COMM_MAX); fake_world_destroy when the threads are done. */
void fake_world_init(fake_world *w, int size);
void fake_world_destroy(fake_world *w);

/* The communicator of rank `rank` of w: r must outlive it (it is c->ctx). */
void fake_comm(fake_world *w, int rank, fake_rank *r, hdd_sweep_comm *c);

/* Runs fn(rank, arg[rank]) on w->size threads at once and waits for all of them. */
void fake_world_run(fake_world *w, void *(*fn)(void *), void **args);

#endif
