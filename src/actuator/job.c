/* job.c: the actuator job (`hddyn actuator`, actuator.h): scenario -> parameters, options,
 * plan and workspace (create), the propagation (run), the output files (write) and the human
 * summary (print). The run's own warnings (an unbounded R = 0 reference, events not all
 * stored) are kept as notes for the caller, and summary.json records them too. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/actuator.h"

struct hdd_actuator_job {
    hdd_actuator_params p;
    hdd_actuator_options opt;
    int history, plots;
    hdd_actuator_plan *plan;
    hdd_actuator_work *work;
    char **warnings; /* the scenario's plausibility warnings, for summary.json */
    size_t nwarnings;
    char note[2][256];
    const char *notes[2];
    size_t nnotes;
    int complete;
    hdd_allocator alloc; /* the creating context's: the job, its warnings, plan and work */
};

void hdd_actuator_job_free(hdd_actuator_job *job)
{
    if (!job) return;
    hdd_actuator_work_free(job->work);
    hdd_actuator_plan_free(job->plan);
    hdd_allocator al = job->alloc;
    hdd_mem_free_strings(&al, job->warnings, job->nwarnings);
    hdd_mem_free(&al, job);
}

static int job_setup(hdd_actuator_job *job, const hdd_scenario *sc, hdd_error *err)
{
    job->history = 1;
    int rc = hdd_actuator_params_from_scenario(sc, &job->p, &job->opt, &job->history, err);
    if (rc) return rc;
    job->plots = hdd_scenario_bool(sc, "output", "plots") == 1;
    /* copies of the scenario's plausibility warnings (the scenario may go before the job) */
    if ((rc = hdd_scenario_warnings_copy(sc, &job->alloc, &job->warnings, &job->nwarnings, err))) return rc;
    job->opt.keep_history = job->history || job->plots;
    hdd_error pe; /* the plan's error, named at the key that asked for the size (HDD_ELIMIT) */
    hdd_error_init(&pe, hdd_error_allocator(err));
    rc = hdd_actuator_plan_create(&job->p, &job->opt, &job->plan, &pe);
    if (rc == HDD_ELIMIT) return hdd_scenario_fail(sc, "solver", "revolutions", err, "%s", pe.msg);
    if (rc) {
        if (err) *err = pe;
        return rc;
    }
    return hdd_actuator_work_create(job->plan, &job->work, err);
}

int hdd_actuator_job_create(const hdd_scenario *sc, hdd_actuator_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_actuator_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    int rc = job_setup(job, sc, err);
    if (rc) {
        hdd_actuator_job_free(job);
        return rc;
    }
    *out = job;
    return HDD_OK;
}

int hdd_actuator_job_run(hdd_actuator_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    job->complete = 0;
    job->nnotes = 0;
    int rc = hdd_actuator_execute(job->plan, job->work, NULL, cancel, err);
    if (rc) return rc;
    const hdd_actuator_result *res = hdd_actuator_work_result(job->work);
    if (res->summary.reference_unbounded)
        snprintf(job->note[job->nnotes++], sizeof job->note[0],
                 "the R = 0 reference grows without bound (its contact regime is unstable): eh_amplification is "
                 "not defined");
    if (res->nevents < res->summary.events) /* also in summary.json's warnings */
        snprintf(job->note[job->nnotes++], sizeof job->note[0],
                 "events.csv holds the first %zu of the run's %zu contact transitions (output.max_events raises "
                 "the limit)",
                 res->nevents, res->summary.events);
    for (size_t i = 0; i < job->nnotes; i++)
        job->notes[i] = job->note[i];
    job->complete = 1;
    return HDD_OK;
}

int hdd_actuator_job_write(const hdd_actuator_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->complete) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: write needs a finished run");
    return hdd_actuator_write_outputs(os, job->plan, hdd_actuator_work_result(job->work), job->history, job->plots,
                                      (const char *const *)job->warnings, job->nwarnings, err);
}

void hdd_actuator_job_print(const hdd_actuator_job *job, FILE *f)
{
    const hdd_actuator_options *opt = &job->opt;
    const hdd_actuator_summary *s = &hdd_actuator_work_result(job->work)->summary;
    char par[320];
    hdd_actuator_params_describe(&job->p, 0, par, sizeof par);
    fprintf(f, "hddyn actuator (%s): %s\n", hdd_actuator_method_name(opt->method), par);
    fprintf(f,
            "  steady window (last %g rev): max|Yp| = %.6g, max|Eh| = %.6g, impacts/rev = %.4g, contact "
            "fraction = %.4f\n",
            opt->steady_revs, s->max_abs_Yp, s->max_abs_Eh, s->impacts_per_rev, s->contact_fraction);
    char amp[160];
    if (isfinite(s->eh_amplification))
        snprintf(amp, sizeof amp, "%.6g", s->eh_amplification);
    else
        snprintf(amp, sizeof amp, "n/a (%s)",
                 s->reference_unbounded ? "the R = 0 reference grows without bound" : "no R = 0 reference");
    fprintf(f, "  eh_amplification = %s -> %s; %zu transitions (%zu grazing pairs)\n", amp,
            hdd_actuator_vibration_name(s->vibration_type), s->events, s->grazings);
}

size_t hdd_actuator_job_notes(const hdd_actuator_job *job, const char *const **notes)
{
    *notes = job->notes;
    return job->nnotes;
}
const hdd_actuator_params *hdd_actuator_job_params(const hdd_actuator_job *job)
{
    return &job->p;
}
const hdd_actuator_options *hdd_actuator_job_options(const hdd_actuator_job *job)
{
    return &job->opt;
}
const hdd_actuator_plan *hdd_actuator_job_plan(const hdd_actuator_job *job)
{
    return job->plan;
}
const hdd_actuator_result *hdd_actuator_job_result(const hdd_actuator_job *job)
{
    return job->complete ? hdd_actuator_work_result(job->work) : NULL;
}
