/* maps.c: stability maps (least damping ratio of a linear regime over a grid of scenario
 * keys) and bifurcation diagrams (Poincare samples once per revolution after the transient
 * against a swept key). Both evaluate the base scenario with each point's assignments, as
 * hddyn sweep does, so a map's point is the same run as the same sweep point. As in a sweep
 * (docs/theory.md 4.6), each thread makes a point's actuator plan like its previous point's
 * plan (hdd_actuator_plan_create_like: what the point's keys leave unchanged is copied, the
 * plan is the same bits), so a diagram over bearing.R computes its propagators once. */
#include <math.h>
#include <string.h>

#include <omp.h>

#include "hddyn/stability.h"

int hdd_stability_map(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, int side, double *least, hdd_error *err)
{
    size_t n = hdd_sweep_plan_npoints(p), np = hdd_sweep_plan_nparams(p);
    char buf[8 * HDD_SWEEP_ASSIGN_MAX];
    const char *ptrs[8];
    if (np > 8) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stability map: at most 8 parameters");
    for (size_t i = 0; i < n; i++) {
        hdd_sweep_plan_assign(p, i, buf, ptrs);
        hdd_actuator_params ap;
        hdd_actuator_options ao;
        hdd_stability_mode m[4];
        int rc = hdd_sweep_actuator_params(a, ptrs, np, &ap, &ao, err);
        if (!rc) rc = hdd_stability_modes(&ap, side, m, err);
        if (rc) return rc;
        least[i] = hdd_stability_least_damping(m);
    }
    return HDD_OK;
}

/* Point i of the diagram; *last (this thread's previous plan, or NULL) is what the point's
 * plan is made like, and receives the point's plan once it is made. */
static int bif_point(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, size_t i, size_t transient, size_t ns,
                     hdd_actuator_plan **last, double *Yp, double *Eh, hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p);
    char buf[8 * HDD_SWEEP_ASSIGN_MAX];
    const char *ptrs[8];
    hdd_sweep_plan_assign(p, i, buf, ptrs);
    hdd_actuator_params ap;
    hdd_actuator_options ao;
    int rc = hdd_sweep_actuator_params(a, ptrs, np, &ap, &ao, err);
    if (rc) return rc;
    double spr = floor(1.0 / ao.dt + 0.5);
    ao.keep_history = 0;
    ao.reference = 0;
    ao.revolutions = (double)(transient + ns - 1);
    ao.steady_revs = fmin(ao.steady_revs, ao.revolutions); /* (not used: the samples are) */
    ao.sample_every = (size_t)spr;
    ao.sample_offset = (size_t)((double)transient * spr);
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *w = NULL;
    rc = hdd_actuator_plan_create_like(&ap, &ao, *last, &plan, err);
    if (!rc) {
        hdd_actuator_plan_free(*last);
        *last = plan;
    }
    if (!rc) rc = hdd_actuator_work_create(plan, &w, err);
    if (!rc) rc = hdd_actuator_execute(plan, w, NULL, NULL, err);
    if (!rc) {
        const hdd_actuator_result *res = hdd_actuator_work_result(w);
        if (res->nsamples < ns)
            rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "bifurcation: %zu Poincare samples, %zu expected",
                               res->nsamples, ns);
        for (size_t k = 0; !rc && k < ns; k++) {
            const double *row = res->samples + k * HDD_ACTUATOR_SAMPLE_COLS;
            Yp[k] = hdd_actuator_Yp(&ap, row + 1);
            Eh[k] = hdd_actuator_Eh(&ap, row[0], row + 1);
        }
        if (!rc && (!hdd_all_finite(Yp, ns) || !hdd_all_finite(Eh, ns)))
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "bifurcation: samples are not finite");
    }
    hdd_actuator_work_free(w);
    return rc;
}

void hdd_stability_bif_opts_default(hdd_stability_bif_opts *o)
{
    memset(o, 0, sizeof *o);
    o->transient_revs = 60;
    o->nsamples = 16;
}

int hdd_stability_bifurcation(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, const hdd_stability_bif_opts *o,
                              double *Yp, double *Eh, int *status, hdd_error *point_err, hdd_error *err)
{
    size_t n = hdd_sweep_plan_npoints(p), nsamples = o->nsamples, transient_revs = o->transient_revs;
    if (hdd_sweep_plan_nparams(p) > 8)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bifurcation: at most 8 parameters");
    if (nsamples < 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bifurcation: at least one sample");
    const volatile hdd_cancel_flag *cancel = o->cancel;
    int nt = hdd_sweep_threads(o->threads);
    int have = 0;
    size_t done = 0;
    const hdd_allocator *pa = hdd_sweep_plan_allocator(p); /* the points' memory, on every thread */
    if (o->progress) o->progress(o->progress_ud, 0, n);
#pragma omp parallel num_threads(nt)
    {
        hdd_actuator_plan *last = NULL; /* this thread's previous plan */
#pragma omp for schedule(dynamic, 1)
        for (size_t i = 0; i < n; i++) {
            hdd_error e;
            hdd_error_init(&e, pa);
            int rc = cancel && *cancel ? HDD_EINTR
                                       : bif_point(a, p, i, transient_revs, nsamples, &last, Yp + i * nsamples,
                                                   Eh + i * nsamples, &e);
            status[i] = rc;
            if (rc) {
                for (size_t k = 0; k < nsamples; k++)
                    Yp[i * nsamples + k] = Eh[i * nsamples + k] = NAN;
            }
#pragma omp critical(hdd_bif_err)
            {
                if (rc && rc != HDD_EINTR && !have) {
                    have = 1;
                    if (point_err) { /* the message: point_err keeps its allocator */
                        hdd_error_dismiss(point_err);
                        hdd_error_set(point_err, e.code ? e.code : rc, e.file[0] ? e.file : NULL, e.line, "%s", e.msg);
                    }
                }
                if (rc != HDD_EINTR && o->progress) o->progress(o->progress_ud, ++done, n);
            }
        }
        hdd_actuator_plan_free(last);
    }
    if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted");
    return HDD_OK;
}
