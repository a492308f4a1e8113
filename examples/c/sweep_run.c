/* sweep_run.c: a parameter study of the actuator (Table 2.1) through libhddyn's sweep job, the
 * steps `hddyn sweep --param bearing.R=0,1e-3,1e-1` takes: options, create, run (with a
 * progress callback and a cancel flag that Ctrl-C sets), read the results table, and, when a
 * directory is given, write results.csv and the plots there (resumable: run it again after
 * Ctrl-C with a second argument "resume"). Prints one row per clearance: R, max |E_h| in the
 * steady window, and the vibration type. Build as actuator_run.c. */
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include <hddyn/core.h>
#include <hddyn/io.h>
#include <hddyn/sweep.h>

static volatile hdd_cancel_flag interrupted = 0;

static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

static void progress(void *ud, size_t done, size_t total)
{
    (void)ud;
    fprintf(stderr, "\r%zu of %zu points", done, total);
    if (done == total) fputc('\n', stderr);
}

/* The index of a metric by name, or -1. */
static int metric(const hdd_sweep_model *m, const char *name)
{
    for (size_t k = 0; k < m->nmetrics; k++)
        if (strcmp(m->metrics[k].name, name) == 0) return (int)k;
    return -1;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : NULL;
    const char *params[] = {"bearing.R=0,1e-3,1e-1"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    o.dir = dir; /* NULL: in memory */
    o.resume = argc > 2 && strcmp(argv[2], "resume") == 0;
    signal(SIGINT, on_sigint);

    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = NULL;
    hdd_outset *os = NULL;
    int rc = hdd_sweep_job_create(NULL, NULL, 0, &o, &job, &err); /* NULL: the built-in base scenario */
    if (rc == 0) rc = hdd_sweep_job_run(job, &interrupted, progress, NULL, &err);
    if (rc == 0 && dir) {
        rc = hdd_outset_create(dir, &os, &err);
        if (rc == 0) rc = hdd_sweep_job_write(job, os, &err);
        if (rc == 0) rc = hdd_outset_commit(os, &err);
    }
    if (rc == 0) {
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
    } else {
        char msg[1024];
        hdd_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "sweep_run: %s\n", msg);
    }
    hdd_outset_free(os);
    hdd_sweep_job_free(job);
    return hdd_status_exit_code(rc); /* 0, 1 analysis failed or interrupted, 2 bad input */
}
