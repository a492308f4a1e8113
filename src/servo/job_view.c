/* job_view.c: what a program (the Python package, a C caller) reads from a servo job after
 * run without going through its files: each case's budget, poles and loops, the PES case's
 * time history, and the loop's responses on the grid of freqresp.csv. Views only: every
 * pointer belongs to the job (docs/api.md rule 3). */
#include "hddyn/servo_loop.h"
#include "servo_internal.h"

int hdd_servo_job_case(const hdd_servo_job *job, size_t i, hdd_servo_case_view *out)
{
    if (!job->res || i >= job->ncases) return HDD_EINVAL;
    const servo_case_result *r = &job->res[i];
    *out = r->v;
    out->loop = r->loop;
    out->loop_free = r->loop_free;
    return HDD_OK;
}

int hdd_servo_job_pes(const hdd_servo_job *job, hdd_servo_pes_view *out)
{
    if (!job->res || !job->seq) return HDD_EINVAL;
    *out = job->pes_view;
    return HDD_OK;
}

int hdd_servo_job_freqresp(const hdd_servo_job *job, size_t i, int free_regime, hdd_servo_loop_fr **out,
                           hdd_error *err)
{
    *out = NULL;
    if (!job->res || i >= job->ncases)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "case %zu: the servo job ran %zu cases", i + 1, job->ncases);
    const hdd_servo_loop *l = free_regime ? job->res[i].loop_free : job->res[i].loop;
    if (!l)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "case %zu has no %s loop analysis", i + 1,
                             free_regime ? "free-regime" : "linear");
    return hdd_servo_loop_freqresp(l, NULL, out, err); /* the grid of hdd_servo_job_loop_write */
}
