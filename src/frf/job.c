/* job.c: the `hddyn frf` analysis as a library job: scenario keys, the data file and the
 * references (--ref NAME[@DOF]), the estimate. Writing is in write.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "frf_internal.h"
#include "job_internal.h"

#define INF HUGE_VAL

const hdd_key_spec hdd_frf_keys[] = {
    {"spectra", "nfft", HDD_KEY_INT, "1", "1024", 8, 16777216, 0, NULL, NULL,
     "samples per Welch segment or impact record (the line spacing is fs / nfft)", 0, 0},
    {"spectra", "overlap", HDD_KEY_REAL, "1", "0.5", 0, 0.95, 0, NULL, NULL, "Welch segment overlap fraction", 0, 0},
    {"spectra", "window", HDD_KEY_ENUM, "", "hann", 0, 0, 0, "hann|rectangular", NULL,
     "Welch window (periodic Hann as scipy.signal.get_window); impact records use the [impact] windows", 0, 0},
    {"spectra", "estimator", HDD_KEY_ENUM, "", "h1", 0, 0, 0, "h1|h2|hv", NULL,
     "FRF estimator: H1 = Gxy/Gxx (output noise), H2 = Gyy/Gyx (input noise, one reference), Hv (both)", 0, 0},
    {"spectra", "detrend", HDD_KEY_ENUM, "", "none", 0, 0, 0, "none|mean", NULL,
     "subtract each segment's mean before windowing", 0, 0},
    {"spectra", "fmin_hz", HDD_KEY_REAL, "Hz", "0", 0, INF, 0, NULL, NULL,
     "lowest line kept (0 Hz itself is never kept)", 0, 0},
    {"spectra", "fmax_hz", HDD_KEY_REAL, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "highest line kept (default: the Nyquist frequency)", 0, 0},
    {"impact", "enable", HDD_KEY_BOOL, "", "false", 0, 0, 0, NULL, NULL,
     "impact test: one record per hit of the first reference instead of Welch segments", 0, 0},
    {"impact", "trigger", HDD_KEY_REAL, "1", "0.1", 0, 1, HDD_KEY_MIN_OPEN | HDD_KEY_MAX_OPEN, NULL, NULL,
     "a hit starts where |force| rises through trigger x max|force|", 0, 0},
    {"impact", "pretrigger_s", HDD_KEY_REAL, "s", "0", 0, INF, 0, NULL, NULL,
     "each record starts this long before its hit", 0, 0},
    {"impact", "force_window_s", HDD_KEY_REAL, "s", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "force window: the reference is kept for this long from the record start and zeroed after (default: "
     "whole record)", 0, 0},
    {"impact", "exp_tau_s", HDD_KEY_REAL, "s", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "exponential window exp(-t/tau) on every channel (adds 1/tau to each pole's decay rate; hddyn identify "
     "corrects it from frf.uff)", 0, 0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
    {"output", "uff", HDD_KEY_ENUM, "", "ascii", 0, 0, 0, "ascii|binary|none", NULL, "form of frf.uff", 0, 0},
    {"output", "uff_precision", HDD_KEY_ENUM, "", "double", 0, 0, 0, "double|single", NULL,
     "precision of frf.uff's values", 0, 0},
    {"output", "uff_byte_order", HDD_KEY_ENUM, "", "little", 0, 0, 0, "little|big", NULL,
     "byte order of a binary frf.uff", 0, 0},
    {"output", "spectra", HDD_KEY_BOOL, "", "false", 0, 0, 0, NULL, NULL,
     "also write spectra.csv (the auto and cross spectral densities)", 0, 0},
};
const size_t hdd_frf_nkeys = sizeof hdd_frf_keys / sizeof hdd_frf_keys[0];

void hdd_frf_job_free(hdd_frf_job *job)
{
    if (!job) return;
    const hdd_allocator a = job->alloc;
    hdd_frf_signals_free(job->sig);
    hdd_frf_set_free(job->set);
    HDD_MEM_FREE_ALL(&a, job->ref, job->ref_dof, job->ref_has_dof, job->resp, job->data_path, job);
}

static int is_word(const hdd_scenario *sc, const char *sec, const char *key, const char *w)
{
    const char *t = hdd_scenario_text(sc, sec, key);
    return t && strcmp(t, w) == 0;
}

int hdd_frf_job_create(const hdd_scenario *sc, const char *data_path, const char *const *refs, size_t nrefs,
                       hdd_frf_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_frf_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &job->alloc;
    int rc = 0;
    hdd_frf_options *o = &job->opt;
    hdd_frf_options_default(o);
    o->nfft = (size_t)hdd_scenario_real(sc, "spectra", "nfft");
    o->overlap = hdd_scenario_real(sc, "spectra", "overlap");
    o->window = is_word(sc, "spectra", "window", "rectangular") ? HDD_FRF_WIN_RECT : HDD_FRF_WIN_HANN;
    o->estimator = is_word(sc, "spectra", "estimator", "h2")   ? HDD_FRF_H2
                   : is_word(sc, "spectra", "estimator", "hv") ? HDD_FRF_HV
                                                               : HDD_FRF_H1;
    o->detrend_mean = is_word(sc, "spectra", "detrend", "mean");
    o->fmin_hz = hdd_scenario_real(sc, "spectra", "fmin_hz");
    if (hdd_scenario_source(sc, "spectra", "fmax_hz") != HDD_SRC_NONE)
        o->fmax_hz = hdd_scenario_real(sc, "spectra", "fmax_hz");
    o->impact = hdd_scenario_bool(sc, "impact", "enable") == 1;
    o->trigger = hdd_scenario_real(sc, "impact", "trigger");
    o->pretrigger_s = hdd_scenario_real(sc, "impact", "pretrigger_s");
    if (hdd_scenario_source(sc, "impact", "force_window_s") != HDD_SRC_NONE)
        o->force_window_s = hdd_scenario_real(sc, "impact", "force_window_s");
    if (hdd_scenario_source(sc, "impact", "exp_tau_s") != HDD_SRC_NONE)
        o->exp_tau_s = hdd_scenario_real(sc, "impact", "exp_tau_s");
    const char *pl = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(pl, "png") == 0 || strcmp(pl, "both") == 0;
    job->plot_svg = strcmp(pl, "svg") == 0 || strcmp(pl, "both") == 0;
    job->uff = is_word(sc, "output", "uff", "none") ? 0 : is_word(sc, "output", "uff", "binary") ? 2 : 1;
    job->uff_single = is_word(sc, "output", "uff_precision", "single");
    job->uff_big = is_word(sc, "output", "uff_byte_order", "big");
    job->spectra = hdd_scenario_bool(sc, "output", "spectra") == 1;
    if (o->fmax_hz <= o->fmin_hz) {
        rc = hdd_scenario_fail(sc, "spectra", "fmax_hz", err, "%g Hz is not above spectra.fmin_hz = %g Hz", o->fmax_hz,
                               o->fmin_hz);
        goto fail;
    }
    if (!nrefs) {
        rc = hdd_error_set(err, HDD_EUSAGE, NULL, 0,
                           "no reference: give the excitation channel with --ref NAME (or NAME@DOF, e.g. hammer@1z)");
        goto fail;
    }
    if (o->estimator == HDD_FRF_H2 && nrefs > 1) {
        rc = hdd_scenario_fail(sc, "spectra", "estimator", err,
                               "H2 is defined for one reference; with %zu references use h1 or hv", nrefs);
        goto fail;
    }
    if (!(job->data_path = hdd_mem_strdup(a, data_path))) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    if ((rc = hdd_frf_signals_read(data_path, &job->sig, err))) goto fail;
    const hdd_frf_signals *s = job->sig;
    if (o->nfft > s->ns) {
        rc = hdd_scenario_fail(sc, "spectra", "nfft", err, "%zu samples per record; %s holds %zu", o->nfft, data_path,
                               s->ns);
        goto fail;
    }
    job->ref = hdd_mem_calloc(a, nrefs, sizeof(size_t));
    job->ref_dof = hdd_mem_calloc(a, nrefs, sizeof(hdd_dof));
    job->ref_has_dof = hdd_mem_calloc(a, nrefs, sizeof(int));
    job->resp = hdd_mem_calloc(a, s->nch, sizeof(size_t));
    if (!job->ref || !job->ref_dof || !job->ref_has_dof || !job->resp) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    for (size_t i = 0; i < nrefs; i++) {
        char name[256];
        snprintf(name, sizeof name, "%s", refs[i]);
        char *at = strchr(name, '@');
        if (at) {
            *at = '\0';
            if (hdd_dof_parse(at + 1, &job->ref_dof[i])) {
                rc = hdd_error_set(err, HDD_EPARSE, "--ref", 0,
                                   "'%s': '%s' is not a DOF label (node and direction: 1z, 12y, 7-x)", refs[i], at + 1);
                goto fail;
            }
            job->ref_has_dof[i] = 1;
        }
        long c = hdd_frf_signals_find(s, name);
        if (c < 0) {
            /* every channel (a test file may hold hundreds; the message elides visibly past 1 kB) */
            size_t need = 1;
            for (size_t k = 0; k < s->nch; k++) need += strlen(s->name[k]) + 2;
            char *list = hdd_mem_malloc(a, need);
            if (!list) {
                rc = hdd_error_nomem(err);
                goto fail;
            }
            size_t l = 0;
            list[0] = '\0';
            for (size_t k = 0; k < s->nch; k++)
                l += (size_t)snprintf(list + l, need - l, "%s%s", k ? ", " : "", s->name[k]);
            rc = hdd_error_set(err, HDD_EPARSE, "--ref", 0, "'%s': no channel '%s' in %s (channels: %s)", refs[i], name,
                               data_path, list);
            hdd_mem_free(a, list);
            goto fail;
        }
        for (size_t k = 0; k < i; k++)
            if (job->ref[k] == (size_t)c) {
                rc = hdd_error_set(err, HDD_EPARSE, "--ref", 0, "channel '%s' given twice", name);
                goto fail;
            }
        job->ref[i] = (size_t)c;
    }
    job->nref = nrefs;
    for (size_t c = 0; c < s->nch; c++) {
        int isref = 0;
        for (size_t i = 0; i < nrefs; i++)
            isref |= job->ref[i] == c;
        if (isref) continue;
        if (!s->has_dof[c]) { /* neither a DOF label nor a reference: left out, and said so */
            job->nignored++;
            continue;
        }
        job->resp[job->nresp++] = c;
    }
    if (!job->nresp) {
        rc = hdd_error_set(err, HDD_EPARSE, data_path, 0, "no response channel (columns named by DOF: 3z, 12y, 7-x)");
        goto fail;
    }
    *out = job;
    return 0;
fail:
    hdd_frf_job_free(job);
    return rc;
}

int hdd_frf_job_run(hdd_frf_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    hdd_frf_options o = job->opt;
    o.cancel = cancel;
    hdd_frf_set *set = NULL;
    /* the set is the job's (its allocator), the run's temporaries err's */
    int rc = frf_estimate(job->sig, job->ref, job->ref_dof, job->ref_has_dof, job->nref, job->resp, job->nresp, &o,
                          &job->alloc, &set, err);
    hdd_frf_set_free(job->set);
    job->set = set; /* NULL after a failed or cancelled run: nothing to write */
    if (rc && err && !err->file[0] && rc == HDD_EPARSE) snprintf(err->file, sizeof err->file, "%s", job->data_path);
    return rc;
}

const hdd_frf_set *hdd_frf_job_result(const hdd_frf_job *job)
{
    return job->set;
}

void hdd_frf_job_print(const hdd_frf_job *job, FILE *f)
{
    const hdd_frf_set *s = job->set;
    static const char *const est[] = {"H1", "H2", "Hv"};
    fprintf(f, "hddyn frf: %s: %zu channels, %zu samples at %.6g Hz\n", job->data_path, job->sig->nch, job->sig->ns,
            1.0 / job->sig->dt);
    if (job->nignored) {
        fprintf(f, "  left out (neither a DOF label nor a --ref):");
        for (size_t c = 0; c < job->sig->nch; c++) {
            int used = 0;
            for (size_t i = 0; i < job->nref; i++)
                used |= job->ref[i] == c;
            if (!used && !job->sig->has_dof[c]) fprintf(f, " %s", job->sig->name[c]);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "  %zu x %zu FRFs (%s) on %zu lines %.6g-%.6g Hz, %zu %s averaged", s->nresp, s->nref,
            est[job->opt.estimator], s->nf, s->freq_hz[0], s->freq_hz[s->nf - 1], s->navg,
            job->opt.impact ? "hits" : "segments");
    if (job->opt.impact) fprintf(f, " (%zu double hits rejected, %zu incomplete)", s->rejected_hits, s->skipped_hits);
    fprintf(f, "\n");
    for (size_t i = 0; i < s->nref; i++)
        for (size_t o = 0; o < s->nresp; o++) {
            frf_summary u;
            frf_summarise(s, o, i, &u);
            fprintf(f, "  H_%s_%s: coherence mean %.4f, min %.4f\n", u.resp, u.ref, u.coh_mean, u.coh_min);
            if (o >= 15 && o + 1 < s->nresp) {
                fprintf(f, "  ... %zu more responses\n", s->nresp - o - 1);
                break;
            }
        }
}
