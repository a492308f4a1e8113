/* sweep_mpi_run.c: the parameter study of sweep_run.c over processes: libhddyn_mpi's
 * communicator (sweep_mpi.h) deals the points over the ranks of `mpirun -n N`, each rank runs
 * its points, and rank 0 gathers them and prints the table (the same numbers as one process).
 * Started without mpirun it is one process and never touches MPI. Build with the pkg-config
 * module hddyn-mpi or CMake's find_package(hddyn COMPONENTS mpi) and hddyn::hddyn_mpi:
 *     cc sweep_mpi_run.c $(pkg-config --cflags --libs hddyn-mpi) -o sweep_mpi_run
 *     mpirun -n 2 ./sweep_mpi_run */
#include <stdio.h>
#include <string.h>

#include <hddyn/core.h>
#include <hddyn/sweep.h>
#include <hddyn/sweep_mpi.h>

/* The index of a metric by name, or -1. */
static int metric(const hdd_sweep_model *m, const char *name)
{
    for (size_t k = 0; k < m->nmetrics; k++)
        if (strcmp(m->metrics[k].name, name) == 0) return (int)k;
    return -1;
}

int main(int argc, char **argv)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_comm comm;
    int on = 0;
    int rc = hdd_sweep_mpi_init(&argc, &argv, &comm, &on, &err);
    const char *params[] = {"bearing.R=0,1e-3,1e-1"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    o.threads = 1;
    o.comm = comm.size > 1 ? &comm : NULL; /* the ranks share the points */
    hdd_sweep_job *job = NULL;
    if (rc == 0) rc = hdd_sweep_job_create(NULL, NULL, 0, &o, &job, &err);
    if (rc == 0) rc = hdd_sweep_job_run(job, NULL, NULL, NULL, &err);
    if (rc == 0 && comm.rank == 0) { /* rank 0 holds every point */
        const hdd_sweep_plan *p = hdd_sweep_job_plan(job);
        const hdd_sweep_model *m = hdd_sweep_job_model(job);
        const hdd_sweep_results *r = hdd_sweep_job_results(job);
        int eh = metric(m, "max_abs_Eh"), vt = metric(m, "vibration_type");
        printf("%10s %14s %s\n", "R", "max_abs_Eh", "vibration_type");
        for (size_t i = 0; i < r->npoints; i++) {
            const double *row = r->metrics + i * r->nmetrics;
            if (r->status[i] != 0) {
                printf("%10g %14s %s\n", hdd_sweep_plan_value(p, i, 0), "-", hdd_strerror(r->status[i]));
                continue;
            }
            printf("%10g %14.6g %s\n", hdd_sweep_plan_value(p, i, 0), row[eh],
                   m->metrics[vt].categories[(size_t)row[vt]]);
        }
        fprintf(stderr, "sweep_mpi_run: %d rank(s)\n", comm.size);
    } else if (rc != 0) {
        char msg[1024];
        hdd_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "sweep_mpi_run (rank %d): %s\n", comm.rank, msg);
    }
    hdd_sweep_job_free(job);
    hdd_sweep_mpi_finalize(on);
    return hdd_status_exit_code(rc);
}
