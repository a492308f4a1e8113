/* job.c: the `hddyn update` analysis as a library job: the scenario (keys in keys.c), the deck,
 * the target modes and the parameters; hdd_update_run; the files are written in write.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "job_internal.h" /* fe.h before ema.h's <complex.h> */
#include "hddyn/ema.h"
#include "update_internal.h"

void hdd_update_job_free(hdd_update_job *job)
{
    if (!job) return;
    const hdd_allocator a = job->alloc;
    hdd_mem_free(&a, job->deck);
    hdd_mem_free(&a, job->target_path);
    hdd_mem_free(&a, job->target_name);
    hdd_fe_model_free(job->m);
    hdd_fe_inp_notes_free(&job->notes);
    hdd_mode_set_free(job->t);
    hdd_update_result_free(job->res);
    hdd_mem_free(&a, job);
}

/* Adds one parameter spec; errors are re-stated at `file:line` (line 0: none) or at the key. */
static int add_param(hdd_update_job *job, const hdd_scenario *sc, const char *spec, hdd_error *err)
{
    if (job->np == HDD_UPDATE_MAX_PARAMS)
        return hdd_error_set(err, HDD_EPARSE, job->deck, 0, "more than %d parameters", HDD_UPDATE_MAX_PARAMS);
    hdd_error e; /* re-stated into err below */
    hdd_error_init(&e, hdd_error_allocator(err));
    hdd_update_param *p = &job->p[job->np];
    int rc = hdd_update_param_parse(job->m, spec, job->bound_factor, p, &e);
    if (!rc)
        for (size_t j = 0; j < job->np; j++)
            if (job->p[j].kind == p->kind && job->p[j].item == p->item && job->p[j].sub == p->sub)
                rc = hdd_error_set(&e, HDD_EPARSE, NULL, 0, "parameter '%s' names the same value as '%s'", p->name,
                                   job->p[j].name);
    if (rc) {
        if (sc) return hdd_scenario_fail(sc, "update", "params", err, "%s", e.msg);
        return hdd_error_set(err, rc, job->deck, 0, "%s (--param)", e.msg);
    }
    job->np++;
    return 0;
}

int hdd_update_job_create(const hdd_scenario *sc, const char *deck, const char *target, const char *const *specs,
                          size_t nspecs, hdd_update_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_update_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &job->alloc;
    int rc = 0;
    hdd_update_options *o = &job->opt;
    hdd_update_options_default(o);
    if ((rc = hdd_scenario_bind(sc, update_option_binds, update_noption_binds, o, err))) goto fail;
    job->bound_factor = hdd_scenario_real(sc, "update", "bound_factor");
    hdd_error de;
    hdd_error_init(&de, hdd_error_allocator(err));
    if (hdd_fe_dofs_parse(hdd_scenario_text(sc, "update", "dofs"), &o->fe.dof_mask, &de)) {
        rc = hdd_scenario_fail(sc, "update", "dofs", err, "%s", de.msg);
        goto fail;
    }
    const char *pl = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(pl, "png") == 0 || strcmp(pl, "both") == 0;
    job->plot_svg = strcmp(pl, "svg") == 0 || strcmp(pl, "both") == 0;
    if (!(job->deck = hdd_mem_strdup(a, deck)) || !(job->target_path = hdd_mem_strdup(a, target))) goto nomem;
    struct stat st;
    char name[4096];
    snprintf(name, sizeof name, "%s%s", target,
             stat(target, &st) == 0 && S_ISDIR(st.st_mode) ? "/mode_shapes.csv" : "");
    if (!(job->target_name = hdd_mem_strdup(a, name))) goto nomem;
    if ((rc = hdd_fe_inp_read(deck, &job->m, &job->notes, err))) goto fail;
    if ((rc = hdd_mode_set_read(target, &job->t, err))) goto fail;
    for (size_t i = 0; i < nspecs; i++)
        if ((rc = add_param(job, NULL, specs[i], err))) goto fail;
    const char *list = hdd_scenario_text(sc, "update", "params");
    if (list) {
        char buf[8192];
        if (strlen(list) >= sizeof buf) {
            rc = hdd_scenario_fail(sc, "update", "params", err, "longer than %zu characters", sizeof buf - 1);
            goto fail;
        }
        snprintf(buf, sizeof buf, "%s", list);
        for (char *s = buf, *e; s; s = e) {
            e = strchr(s, ',');
            if (e) *e++ = '\0';
            while (*s == ' ' || *s == '\t')
                s++;
            if (!*s) continue;
            if ((rc = add_param(job, sc, s, err))) goto fail;
        }
    }
    if (!job->np) {
        rc = hdd_error_set(err, HDD_EPARSE, deck, 0,
                           "no parameter to update: give --param NAME[=LO:HI] or update.params (hddyn help update)");
        goto fail;
    }
    *out = job;
    return 0;
nomem:
    rc = hdd_error_nomem(err);
fail:
    hdd_update_job_free(job);
    return rc;
}

int hdd_update_job_run(hdd_update_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    for (size_t j = 0; j < job->np; j++) /* the deck's values: an earlier run left its last ones */
        hdd_update_param_set(job->m, &job->p[j], job->p[j].start);
    hdd_update_options o = job->opt;
    o.fe.cancel = cancel; /* polled before every eigensolution (and in its iterations) */
    hdd_update_result *res = NULL;
    /* the result is the job's (its allocator), the run's temporaries err's */
    int rc = update_run(job->m, job->t, job->target_name, job->p, job->np, &o, &job->alloc, &res, err);
    hdd_update_result_free(job->res);
    job->res = res; /* NULL after a failed or cancelled run: nothing to write */
    if (rc && err && !err->file[0] && rc != HDD_EPARSE) snprintf(err->file, sizeof err->file, "%s", job->deck);
    return rc;
}

const hdd_update_result *hdd_update_job_result(const hdd_update_job *job)
{
    return job->res;
}

const hdd_update_param *hdd_update_job_params(const hdd_update_job *job, size_t *n)
{
    *n = job->np;
    return job->p;
}

int hdd_update_job_write_deck(const hdd_update_job *job, FILE *f, hdd_error *err)
{
    if (!job->res) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the update job has not run");
    return hdd_update_write_deck(f, job->deck, job->m, job->p, job->np, err);
}

void hdd_update_job_print(const hdd_update_job *job, FILE *f)
{
    const hdd_update_result *r = job->res;
    fprintf(f, "hddyn update: %s against %s (%zu target modes, %zu paired%s); %s, %zu iterations, %zu eigensolutions\n",
            job->deck, job->target_path, job->t->nmodes, r->npairs,
            r->ncommon >= 2 ? (r->shapes ? " by MAC" : " by MAC, frequencies only in the cost") : " in order",
            r->method, r->iterations, r->evaluations);
    fprintf(f, "  stopped: %s\n", r->stop);
    fprintf(f, "  cost %.6g -> %.6g; rms frequency residual %.4g%% -> %.4g%%\n", r->start.cost, r->final.cost,
            100 * r->start.freq_rms, 100 * r->final.freq_rms);
    fprintf(f, "  %-34s %14s %14s %9s  %s\n", "parameter", "start", "final", "change_%", "bounds");
    for (size_t j = 0; j < r->nparam; j++) {
        const hdd_update_param *p = &job->p[j];
        double a = r->start.p[j], b = r->final.p[j];
        int lo = b <= p->lo, hi = b >= p->hi;
        fprintf(f, "  %-34s %14.8g %14.8g %9.4f  %g:%g%s\n", p->name, a, b, 100 * (b - a) / a, p->lo, p->hi,
                lo   ? " (at the lower bound)"
                : hi ? " (at the upper bound)"
                     : "");
    }
    fprintf(f, "  %6s %12s | %5s %12s %9s %8s | %5s %12s %9s %8s\n", "target", "freq_hz", "fe", "start_hz", "diff_%",
            "MAC", "fe", "final_hz", "diff_%", "MAC");
    for (size_t i = 0; i < r->npairs; i++) {
        double ft = r->f_target[i];
        char m0[16] = "-", m1[16] = "-"; /* no MAC without target shapes */
        if (isfinite(r->start.mac[i])) snprintf(m0, sizeof m0, "%.5f", r->start.mac[i]);
        if (isfinite(r->final.mac[i])) snprintf(m1, sizeof m1, "%.5f", r->final.mac[i]);
        fprintf(f, "  %6zu %12.6g | %5zu %12.6g %9.4f %8s | %5zu %12.6g %9.4f %8s\n", r->target_mode[i] + 1, ft,
                r->start.fe_mode[i] + 1, r->start.f_fe[i], 100 * (r->start.f_fe[i] - ft) / ft, m0,
                r->final.fe_mode[i] + 1, r->final.f_fe[i], 100 * (r->final.f_fe[i] - ft) / ft, m1);
    }
}
