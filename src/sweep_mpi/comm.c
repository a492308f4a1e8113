/* comm.c: the sweep's communicator over MPI_COMM_WORLD (sweep_mpi.h), built as the separate
 * library libhddyn_mpi. Every rank runs the same job; the collectives below are what the job
 * needs: an elementwise minimum (statuses, the fresh-start decision, the owners of done
 * points), a broadcast from rank 0, a barrier, and the gather of every point to rank 0 (each
 * point sent by exactly the rank that answers for it: its index, status and metrics). */
#include <stdlib.h>
#include <string.h>

#include <mpi.h>

#include "hddyn/sweep_mpi.h"

int hdd_sweep_mpi_launched(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK") || getenv("PMI_SIZE");
}

static int mpi_min_int(void *ctx, int *v, size_t n)
{
    (void)ctx;
    if (n > (size_t)INT32_MAX) return HDD_ELIMIT;
    return MPI_Allreduce(MPI_IN_PLACE, v, (int)n, MPI_INT, MPI_MIN, MPI_COMM_WORLD) == MPI_SUCCESS ? HDD_OK : HDD_EIO;
}

static int mpi_bcast_int(void *ctx, int *v, size_t n)
{
    (void)ctx;
    if (n > (size_t)INT32_MAX) return HDD_ELIMIT;
    return MPI_Bcast(v, (int)n, MPI_INT, 0, MPI_COMM_WORLD) == MPI_SUCCESS ? HDD_OK : HDD_EIO;
}

static void mpi_barrier(void *ctx)
{
    (void)ctx;
    MPI_Barrier(MPI_COMM_WORLD);
}

/* Rank 0 stores what the ranks sent: tot points, all_ix[q] their indices. */
static void store(hdd_sweep_results *r, int tot, const unsigned long long *all_ix, const int *all_st,
                  const double *all_met)
{
    size_t nm = r->nmetrics;
    for (int q = 0; q < tot; q++) {
        size_t i = (size_t)all_ix[q];
        r->status[i] = all_st[q];
        memcpy(r->metrics + i * nm, all_met + (size_t)q * nm, nm * sizeof *all_met);
        r->done[i] = 1;
    }
}

static int mpi_gather(void *ctx, const int *owner, hdd_sweep_results *r, hdd_error *err)
{
    (void)ctx;
    const hdd_allocator *al = hdd_error_allocator(err);
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    size_t nm = r->nmetrics, mine = 0;
    for (size_t i = 0; i < r->npoints; i++)
        mine += owner[i] == rank;
    unsigned long long *ix = hdd_mem_malloc(al, (mine ? mine : 1) * sizeof *ix);
    int *st = hdd_mem_malloc(al, (mine ? mine : 1) * sizeof *st);
    double *met = hdd_mem_malloc(al, (mine ? mine : 1) * nm * sizeof *met);
    int *counts = NULL, *displs = NULL, *mcounts = NULL, *mdispls = NULL;
    unsigned long long *all_ix = NULL;
    int *all_st = NULL;
    double *all_met = NULL;
    if (rank == 0) {
        counts = hdd_mem_malloc(al, (size_t)size * sizeof *counts);
        displs = hdd_mem_malloc(al, (size_t)size * sizeof *displs);
        mcounts = hdd_mem_malloc(al, (size_t)size * sizeof *mcounts);
        mdispls = hdd_mem_malloc(al, (size_t)size * sizeof *mdispls);
    }
    int ok = ix && st && met && (rank != 0 || (counts && displs && mcounts && mdispls)), all_ok;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    int rc = HDD_OK;
    if (!all_ok) goto nomem;
    size_t k = 0;
    for (size_t i = 0; i < r->npoints; i++) {
        if (owner[i] != rank) continue;
        ix[k] = i;
        st[k] = r->status[i];
        memcpy(met + k * nm, r->metrics + i * nm, nm * sizeof *met);
        k++;
    }
    int cnt = (int)mine;
    MPI_Gather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        int tot = 0;
        for (int q = 0; q < size; q++) {
            displs[q] = tot;
            mcounts[q] = counts[q] * (int)nm;
            mdispls[q] = tot * (int)nm;
            tot += counts[q];
        }
        all_ix = hdd_mem_malloc(al, ((size_t)tot + 1) * sizeof *all_ix);
        all_st = hdd_mem_malloc(al, ((size_t)tot + 1) * sizeof *all_st);
        all_met = hdd_mem_malloc(al, ((size_t)tot + 1) * nm * sizeof *all_met);
        all_ok = all_ix && all_st && all_met;
    }
    MPI_Bcast(&all_ok, 1, MPI_INT, 0, MPI_COMM_WORLD); /* rank 0's receive buffers */
    if (!all_ok) goto nomem;
    MPI_Gatherv(ix, cnt, MPI_UNSIGNED_LONG_LONG, all_ix, counts, displs, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    MPI_Gatherv(st, cnt, MPI_INT, all_st, counts, displs, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Gatherv(met, cnt * (int)nm, MPI_DOUBLE, all_met, mcounts, mdispls, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank == 0) store(r, displs[size - 1] + counts[size - 1], all_ix, all_st, all_met);
    goto done;
nomem:
    rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory gathering results");
done:
    HDD_MEM_FREE_ALL(al, counts, displs, mcounts, mdispls, all_ix, all_st, all_met, ix, st, met);
    return rc;
}

int hdd_sweep_mpi_init(int *argc, char ***argv, hdd_sweep_comm *c, int *on, hdd_error *err)
{
    memset(c, 0, sizeof *c);
    *on = 0;
    c->size = 1;
    c->min_int = mpi_min_int;
    c->bcast_int = mpi_bcast_int;
    c->barrier = mpi_barrier;
    c->gather = mpi_gather;
    if (!hdd_sweep_mpi_launched()) return HDD_OK; /* the collectives are never called with one rank */
    int provided;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return hdd_error_set(err, HDD_EIO, NULL, 0, "MPI_Init failed");
    *on = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &c->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &c->size);
    return HDD_OK;
}

void hdd_sweep_mpi_finalize(int on)
{
    if (on) MPI_Finalize();
}
