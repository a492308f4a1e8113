/* job.c: the `hddyn identify` analysis as a library job: the scenario (keys in identify_keys.c),
 * the FRF file (frf.csv or UFF 58), hdd_ema_identify; the files are written in write.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ema_internal.h"
#include "job_internal.h"

void hdd_identify_job_free(hdd_identify_job *job)
{
    if (!job) return;
    const hdd_allocator a = job->alloc;
    hdd_frf_set_free(job->frf_owned);
    hdd_ema_result_free(job->res);
    hdd_mem_free(&a, job->bands);
    hdd_mem_free(&a, job->poles);
    hdd_mem_free(&a, job->path);
    hdd_mem_free(&a, job);
}

/* The options of the scenario into job->opt (everything but the data). */
static int job_options(const hdd_scenario *sc, hdd_identify_job *job, hdd_error *err)
{
    int rc = 0;
    hdd_ema_options *o = &job->opt;
    hdd_ema_options_default(o);
    if ((rc = hdd_scenario_bind(sc, ema_option_binds, ema_noption_binds, o, err))) goto fail;
    const char *pl = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(pl, "png") == 0 || strcmp(pl, "both") == 0;
    job->plot_svg = strcmp(pl, "svg") == 0 || strcmp(pl, "both") == 0;
    if (o->order_max < o->order_min) {
        rc = hdd_scenario_fail(sc, "identify", "order_max", err, "%zu is below identify.order_min = %zu", o->order_max,
                               o->order_min);
        goto fail;
    }
    if (o->fmax_hz <= o->fmin_hz) {
        rc = hdd_scenario_fail(sc, "identify", "fmax_hz", err, "%g Hz is not above identify.fmin_hz", o->fmax_hz);
        goto fail;
    }
    const double *v;
    size_t n;
    if (hdd_scenario_source(sc, "selection", "bands_hz") != HDD_SRC_NONE) {
        hdd_scenario_list(sc, "selection", "bands_hz", &v, &n);
        if (n % 2) {
            rc = hdd_scenario_fail(sc, "selection", "bands_hz", err, "has %zu values; give pairs lo, hi", n);
            goto fail;
        }
        for (size_t b = 0; b < n; b += 2)
            if (!(v[b] < v[b + 1])) {
                rc = hdd_scenario_fail(sc, "selection", "bands_hz", err, "band %g-%g Hz is not increasing", v[b],
                                       v[b + 1]);
                goto fail;
            }
        if (!(job->bands = hdd_mem_malloc(&job->alloc, n * sizeof(double)))) goto nomem;
        memcpy(job->bands, v, n * sizeof(double));
        o->bands_hz = job->bands;
        o->nbands = n / 2;
    }
    if (hdd_scenario_source(sc, "selection", "poles_hz") != HDD_SRC_NONE) {
        hdd_scenario_list(sc, "selection", "poles_hz", &v, &n);
        if (!(job->poles = hdd_mem_malloc(&job->alloc, n * sizeof(double)))) goto nomem;
        memcpy(job->poles, v, n * sizeof(double));
        o->poles_hz = job->poles;
        o->npoles = n;
    }
    return 0;
nomem:
    return hdd_error_nomem(err);
fail:
    return rc;
}

/* The FRFs' exponential window and the band against the data (job->frf set; frf_path names them). */
static int job_data(const hdd_scenario *sc, hdd_identify_job *job, const char *frf_path, hdd_error *err)
{
    int rc;
    hdd_ema_options *o = &job->opt;
    o->exp_tau_s = job->frf->exp_tau_s;
    if (hdd_scenario_source(sc, "window", "exp_tau_s") != HDD_SRC_NONE)
        o->exp_tau_s = hdd_scenario_real(sc, "window", "exp_tau_s");
    /* the band against the data: the highest order needs order_max + 1 lines */
    size_t nl = 0;
    for (size_t k = 0; k < job->frf->nf; k++)
        nl += job->frf->freq_hz[k] >= o->fmin_hz && job->frf->freq_hz[k] <= o->fmax_hz && job->frf->freq_hz[k] > 0;
    if (nl < 2) {
        rc = hdd_scenario_fail(sc, "identify", "fmin_hz", err, "the band %g-%g Hz holds %zu lines of %s", o->fmin_hz,
                               o->fmax_hz, nl, frf_path);
        goto fail;
    }
    if (o->order_max + 1 > nl) {
        rc =
            hdd_scenario_fail(sc, "identify", "order_max", err,
                              "model order %zu exceeds the data: the band holds %zu spectral lines of %s, at least %zu "
                              "are needed",
                              o->order_max, nl, frf_path, o->order_max + 1);
        goto fail;
    }
    return 0;
fail:
    return rc;
}

int hdd_identify_job_create(const hdd_scenario *sc, const char *frf_path, hdd_identify_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_identify_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    int rc = job_options(sc, job, err);
    if (!rc && !(job->path = hdd_mem_strdup(&job->alloc, frf_path)))
        rc = hdd_error_nomem(err);
    if (!rc && !(rc = hdd_frf_set_read(frf_path, &job->frf_owned, err))) job->frf = job->frf_owned;
    if (!rc) rc = job_data(sc, job, frf_path, err);
    if (rc) {
        hdd_identify_job_free(job);
        return rc;
    }
    *out = job;
    return 0;
}

int hdd_identify_job_create_set(const hdd_scenario *sc, const hdd_frf_set *frf, const char *name,
                                hdd_identify_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_identify_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    int rc = job_options(sc, job, err);
    if (!rc && !(job->path = hdd_mem_strdup(&job->alloc, name)))
        rc = hdd_error_nomem(err);
    job->frf = frf;
    if (!rc) rc = job_data(sc, job, name, err);
    if (rc) {
        hdd_identify_job_free(job);
        return rc;
    }
    *out = job;
    return 0;
}

const hdd_frf_set *hdd_identify_job_frf(const hdd_identify_job *job)
{
    return job->frf;
}

int hdd_identify_job_run(hdd_identify_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    hdd_ema_options o = job->opt;
    o.cancel = cancel;
    hdd_ema_result *res = NULL;
    int rc = cancel && *cancel ? hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted")
                               : ema_identify(job->frf, &o, &job->alloc, &res, err); /* the result: the job's */
    hdd_ema_result_free(job->res);
    job->res = res; /* NULL after a failed or cancelled run: nothing to write */
    return rc;
}

const hdd_ema_result *hdd_identify_job_result(const hdd_identify_job *job)
{
    return job->res;
}

void hdd_identify_job_print(const hdd_identify_job *job, FILE *f)
{
    const hdd_ema_result *r = job->res;
    fprintf(f, "hddyn identify: %s: %zu x %zu FRFs, %zu lines %.6g-%.6g Hz; pLSCF orders %zu-%zu, %zu poles\n",
            job->path, job->frf->nresp, job->frf->nref, r->nf, r->freq_fit_hz[0], r->freq_fit_hz[r->nf - 1],
            job->opt.order_min, job->opt.order_max, r->npoles);
    if (job->opt.exp_tau_s > 0)
        fprintf(f, "  damping corrected for an exponential window, tau = %g s\n", job->opt.exp_tau_s);
    fprintf(f, "  %4s %12s %10s %8s\n", "mode", "freq_hz", "damping", "poles");
    for (size_t k = 0; k < r->nmodes; k++)
        fprintf(f, "  %4zu %12.6g %10.5f %8zu\n", k + 1, r->freq_hz[k], r->damping[k], r->cluster_size[k]);
    double fm = 0, fmin = 1;
    for (size_t q = 0; q < r->ndof * job->frf->nref; q++) {
        fm += r->frac[q];
        if (r->frac[q] < fmin) fmin = r->frac[q];
    }
    fprintf(f, "  shapes %s; synthesis vs measured FRAC mean %.5f, min %.5f\n",
            r->mass_normalised ? "mass-normalised (driving point)" : "scaled to a unit largest component",
            fm / (double)(r->ndof * job->frf->nref), fmin);
}
