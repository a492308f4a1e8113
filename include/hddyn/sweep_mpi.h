/* sweep_mpi.h: an MPI communicator for the sweep job (hdd_sweep_comm, sweep.h), in the
 * separate library libhddyn_mpi (link it, and MPI, after libhddyn; libhddyn itself does not
 * link MPI, so that programs and the Python package that never use MPI do not load it).
 *
 * MPI is initialised only when the program was started by mpirun (Open MPI's
 * OMPI_COMM_WORLD_SIZE, or the PMI/PMIx variables); otherwise it is never touched and the
 * communicator is one process, so the same binary runs anywhere. Ranks are MPI_COMM_WORLD's;
 * MPI is initialised with MPI_THREAD_FUNNELED (only the calling thread talks to MPI; the
 * sweep's OpenMP workers never do). */
#ifndef HDDYN_SWEEP_MPI_H
#define HDDYN_SWEEP_MPI_H

#include "hddyn/core.h"
#include "hddyn/sweep.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when the environment says the program was started by mpirun. */
int hdd_sweep_mpi_launched(void);

/* Fills c: MPI's world communicator when launched by mpirun (MPI_Init_thread on argc, argv,
 * which may be NULL), else one process (rank 0 of 1). *on receives 1 when MPI was
 * initialised. Returns 0, or HDD_EIO when MPI_Init fails. */
int hdd_sweep_mpi_init(int *argc, char ***argv, hdd_sweep_comm *c, int *on, hdd_error *err);

/* MPI_Finalize when hdd_sweep_mpi_init initialised MPI (on != 0); nothing otherwise. */
void hdd_sweep_mpi_finalize(int on);

#ifdef __cplusplus
}
#endif
#endif
