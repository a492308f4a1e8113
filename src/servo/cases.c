/* cases.c: the budget of many cases of the family at once, on OpenMP threads (one simulation
 * plan per case, one PES buffer per thread): the loop the benchmark's evaluation runs over its
 * 30 cases, without the job's files and per-source runs. */
#include <math.h>
#include <omp.h>

#include "hddyn/servo.h"

int hdd_servo_run_cases(const hdd_servo_plant *p, const hdd_servo_controller *c, const hdd_servo_timing *t,
                        const hdd_servo_dseq *seq, size_t ncases, size_t skip, int threads, hdd_servo_budget *out,
                        hdd_error *err)
{
    if (ncases > hdd_servo_family_size(&p->modal))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "%zu cases: the family has %zu", ncases,
                             hdd_servo_family_size(&p->modal));
    int nt = threads > 0 ? threads : omp_get_max_threads();
    int rc_all = HDD_OK;
    long bad = -1;
    /* the workers' temporaries come from the call's allocator (thread-safe, core.h) */
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_error e_bad;
    hdd_error_init(&e_bad, a);
#pragma omp parallel num_threads(nt)
    {
        double *pes = hdd_mem_malloc(a, seq->n * sizeof(double));
#pragma omp for schedule(dynamic, 1)
        for (long i = 0; i < (long)ncases; i++) {
            hdd_error e;
            hdd_error_init(&e, a);
            hdd_servo_sim *s = NULL;
            int rc = pes ? hdd_servo_sim_create(p, (size_t)i, c, t, &s, &e)
                         : hdd_error_nomem(&e);
            if (!rc) rc = hdd_servo_sim_run(s, seq, (1u << HDD_SERVO_NSRC) - 1, pes, NULL, NULL, &e);
            if (!rc) rc = hdd_servo_budget_compute(pes, seq->n, t->sectors, skip, NULL, &out[i], &e);
            hdd_servo_sim_free(s);
            if (rc) {
#pragma omp critical(servo_cases_error)
                if (bad < 0 || i < bad) {
                    bad = i;
                    rc_all = rc;
                    e_bad = e;
                }
            }
        }
        hdd_mem_free(a, pes);
    }
    if (bad >= 0)
        return hdd_error_set(err, rc_all, NULL, 0, "case %ld: %s", bad + 1, e_bad.msg);
    return HDD_OK;
}
