/* write.c: the servo job's files: pes.csv (the PES case's time history with each disturbance),
 * budget.csv (every case: RPE p-p, NRPE 3 sigma, TPE p-p, PES 3 sigma in nm and % of the track
 * pitch, and each disturbance alone), margins.csv (stability and budget per case; the margin
 * columns come with servo_loop.h), rpe.csv, spectrum.csv (Welch PSD of the PES case's NRPE
 * part), summary.json (settings, mean and worst over the cases), the plots and the text table. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "hddyn/servo_loop.h"
#include "servo_internal.h"

#define NFFT 16384 /* as the benchmark's PES_FFT.m */

static double pct(const hdd_servo_job *job, double v) { return 100.0 * v * job->unit_m / job->pitch; }
static double nm(const hdd_servo_job *job, double v) { return 1e9 * v * job->unit_m; }
/* the modes of the plant: the modal table's, or the pivot arm's flexible (clamped-pivot) modes */
static size_t plant_modes(const hdd_servo_job *job)
{
    return job->plant.ops == &hdd_servo_pivot_ops ? job->pivot.params.nmodes : job->plant.modal.nmodes;
}

/* The budget's RPE[k] is sector k counted from the first kept sample (the benchmark reshapes from
 * there); these give it for a sample index and for an absolute sector number. */
static double rpe_at_sample(const hdd_servo_job *job, size_t n)
{
    return job->rpe[(n - job->skip) % job->timing.sectors];
}
static double rpe_of_sector(const hdd_servo_job *job, size_t s)
{
    size_t ns = job->timing.sectors;
    return job->rpe[(s + ns - job->skip % ns) % ns];
}

static void put(FILE *f, double v, const char *sep)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    fputs(b, f);
    fputs(sep, f);
}

static int write_pes(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "pes.csv", &f, err);
    if (rc) return rc;
    const hdd_servo_dseq *s = job->seq;
    size_t ns = job->timing.sectors, m = job->timing.multirate;
    double ts = hdd_servo_ts(&job->timing);
    fprintf(f, "time_s,revolution,sector,pes_m,pes_track,u,y_track,rro_track,flutter_track,noise_track,force\n");
    for (size_t n = 0; n < s->n; n++) {
        double p = job->pes[n];
        fprintf(f, "%.9g,%zu,%zu,", (double)n * ts, n / ns + 1, n % ns);
        double um = job->unit_m, tr = um / job->pitch;
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", p * um, p * tr, job->u[n * m], job->y[n] * tr,
                s->src[HDD_SERVO_SRC_RRO][n] * tr, s->src[HDD_SERVO_SRC_FLUTTER][n] * tr,
                s->src[HDD_SERVO_SRC_NOISE][n] * tr, s->src[HDD_SERVO_SRC_FORCE][n * m]);
    }
    return HDD_OK;
}

static int write_budget(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "budget.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "case,model,loopgain,rpe_pp_nm,rpe_pp_pct,nrpe_3sigma_nm,nrpe_3sigma_pct,tpe_pp_nm,tpe_pp_pct,"
               "pes_3sigma_nm,pes_3sigma_pct");
    for (int k = 0; k < HDD_SERVO_NSRC; k++)
        fprintf(f, ",%s_rpe_pp_pct,%s_nrpe_3sigma_pct", hdd_servo_source_name((hdd_servo_source)k),
                hdd_servo_source_name((hdd_servo_source)k));
    fprintf(f, "\n");
    for (size_t i = 0; i < job->ncases; i++) {
        const servo_case_result *r = &job->res[i];
        const hdd_servo_budget *b = &r->v.total;
        fprintf(f, "%zu,%zu,", r->v.cs.index + 1, r->v.cs.model);
        put(f, r->v.cs.loopgain, ",");
        put(f, nm(job, b->rpe_pp), ",");
        put(f, pct(job, b->rpe_pp), ",");
        put(f, nm(job, b->nrpe_3sigma), ",");
        put(f, pct(job, b->nrpe_3sigma), ",");
        put(f, nm(job, b->tpe_pp), ",");
        put(f, pct(job, b->tpe_pp), ",");
        put(f, nm(job, b->pes_3sigma), ",");
        put(f, pct(job, b->pes_3sigma), "");
        for (int k = 0; k < HDD_SERVO_NSRC; k++) {
            if (r->v.have_parts) {
                fputc(',', f);
                put(f, pct(job, r->v.part[k].rpe_pp), ",");
                put(f, pct(job, r->v.part[k].nrpe_3sigma), "");
            } else {
                fprintf(f, ",,");
            }
        }
        fprintf(f, "\n");
    }
    return HDD_OK;
}

/* margins.csv: the stability and budget columns; the frequency-domain margin columns
 * (gain_margin_db, phase_margin_deg, crossover_hz, peak_sensitivity_db) are added by the call
 * into servo_loop.h (job.c), not estimated here. */
static int write_margins(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "margins.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "model,loopgain,gain_margin_db,phase_margin_deg,crossover_hz,peak_sensitivity_db,stable,"
               "closed_loop_pole_modulus,rpe_pp_pct,nrpe_3sigma_pct\n");
    for (size_t i = 0; i < job->ncases; i++) {
        const servo_case_result *r = &job->res[i];
        fprintf(f, "%zu,", r->v.cs.model);
        put(f, r->v.cs.loopgain, ",");
        char mf[160] = ",,,";
        if (r->loop) hdd_servo_loop_margin_fields(r->loop, mf, sizeof mf);
        fprintf(f, "%s,", mf);
        fprintf(f, "%s,", r->v.stable > 0 ? "true" : (r->v.stable == 0 ? "false" : ""));
        if (r->v.stable >= 0)
            put(f, r->v.rho, ",");
        else fputc(',', f);
        put(f, pct(job, r->v.total.rpe_pp), ",");
        put(f, pct(job, r->v.total.nrpe_3sigma), "\n");
    }
    return HDD_OK;
}

static int write_rpe(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "rpe.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "sector,rpe_nm,rpe_pct\n");
    for (size_t k = 0; k < job->timing.sectors; k++) {
        fprintf(f, "%zu,", k);
        put(f, nm(job, rpe_of_sector(job, k)), ",");
        put(f, pct(job, rpe_of_sector(job, k)), "\n");
    }
    return HDD_OK;
}

/* The PES case's NRPE (PES minus its RPE, after the transient): its Welch PSD, and the PSD the
 * closed loop predicts from the disturbance spectra on the same bins (pred; NULL when the case has
 * no stable linear loop to predict from, or no random source), in (%TP)^2/Hz. */
typedef struct nrpe_spectrum {
    size_t nb;
    double *fr, *psd, *pred;
} nrpe_spectrum;

static void spectrum_free(const hdd_allocator *a, nrpe_spectrum *sp)
{
    HDD_MEM_FREE_ALL(a, sp->fr, sp->psd, sp->pred);
    memset(sp, 0, sizeof *sp);
}

static int spectrum(const hdd_servo_job *job, nrpe_spectrum *sp, hdd_error *err)
{
    size_t ns = job->timing.sectors, n = job->seq->n - job->skip;
    n -= n % ns;
    memset(sp, 0, sizeof *sp);
    if (n < NFFT) return HDD_OK;
    const hdd_servo_loop *l = job->res[job->pes_view.index].loop;
    int want_pred = l && l->stable && l->nrpe3_lyap_total > 0;
    const hdd_allocator *a = hdd_error_allocator(err);
    double *x = hdd_mem_malloc(a, n * sizeof(double)), *w = hdd_mem_malloc(a, 2 * NFFT * sizeof(double));
    sp->psd = hdd_mem_malloc(a, (NFFT / 2 + 1) * sizeof(double));
    sp->fr = hdd_mem_malloc(a, (NFFT / 2 + 1) * sizeof(double));
    if (want_pred) sp->pred = hdd_mem_malloc(a, (NFFT / 2 + 1) * sizeof(double));
    int rc = HDD_OK;
    if (!x || !w || !sp->psd || !sp->fr || (want_pred && !sp->pred)) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    const double to_pct = 100.0 * job->unit_m / job->pitch;
    for (size_t i = 0; i < n; i++)
        x[i] = (job->pes[job->skip + i] - rpe_at_sample(job, job->skip + i)) * to_pct;
    double ts = hdd_servo_ts(&job->timing);
    hdd_servo_welch(x, n, ts, NFFT, sp->psd, w);
    for (size_t k = 0; k <= NFFT / 2; k++) sp->fr[k] = (double)k / (NFFT * ts);
    sp->nb = NFFT / 2 + 1;
    if (want_pred) {
        rc = hdd_servo_loop_nrpe_psd(l, sp->fr, sp->nb, sp->pred, NULL, err);
        for (size_t k = 0; !rc && k < sp->nb; k++) sp->pred[k] *= to_pct * to_pct;
    }
done:
    hdd_mem_free(a, x);
    hdd_mem_free(a, w);
    if (rc) spectrum_free(a, sp);
    return rc;
}

static int write_spectrum(const nrpe_spectrum *sp, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "spectrum.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "freq_hz,nrpe_psd_pct2_per_hz,nrpe_psd_pred_pct2_per_hz\n");
    for (size_t k = 1; k < sp->nb; k++) {
        put(f, sp->fr[k], ",");
        put(f, sp->psd[k], ",");
        if (sp->pred) put(f, sp->pred[k], "\n");
        else fputc('\n', f);
    }
    return HDD_OK;
}

static void mean_worst(const hdd_servo_job *job, int which, double *mean, double *worst, size_t *iworst)
{
    double s = 0, w = -1;
    for (size_t i = 0; i < job->ncases; i++) {
        const hdd_servo_budget *b = &job->res[i].v.total;
        double v = which == 0 ? b->rpe_pp : which == 1 ? b->nrpe_3sigma : which == 2 ? b->tpe_pp : b->pes_3sigma;
        v = pct(job, v);
        s += v;
        if (v > w) {
            w = v;
            *iworst = i;
        }
    }
    *mean = s / (double)job->ncases;
    *worst = w;
}

static int write_summary(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "summary.json", &f, err);
    if (rc) return rc;
    const hdd_servo_timing *t = &job->timing;
    double ts = hdd_servo_ts(t);
    fprintf(f, "{\n  \"command\": \"servo\",\n  \"plant_kind\": \"%s\",\n", job->plant.ops->name);
    fprintf(f, "  \"rpm\": %.17g,\n  \"sectors\": %zu,\n  \"multirate\": %u,\n  \"ts_s\": %.17g,\n", t->rpm, t->sectors,
            t->multirate, ts);
    fprintf(f, "  \"revolutions\": %zu,\n  \"skipped_samples\": %zu,\n  \"revolutions_evaluated\": %zu,\n",
            t->revolutions, job->skip, job->res[0].v.total.revolutions);
    fprintf(f, "  \"track_pitch_m\": %.17g,\n  \"unit\": \"%s\",\n  \"modes\": %zu,\n  \"cases\": %zu,\n", job->pitch,
            job->plant.unit == HDD_SERVO_UNIT_M ? "m" : "track", plant_modes(job), job->ncases);
    fprintf(f, "  \"controller_blocks\": [");
    for (size_t k = 0; k < job->ctrl.nblocks; k++)
        fprintf(f, "%s{\"name\": \"%s\", \"rate\": \"%s\", \"order\": %zu}", k ? ", " : "", job->ctrl.blocks[k].name,
                job->ctrl.blocks[k].rate == HDD_SERVO_FAST ? "fast" : "slow", job->ctrl.blocks[k].n);
    fprintf(f, "],\n");
    if (job->whirl_station)
        fprintf(f, "  \"whirl\": {\"station\": %zu, \"amp_nm\": %.9g, \"phase_rad\": %.9g},\n", job->whirl_station,
                nm(job, job->whirl_amp), job->whirl_phase);
    if (job->plant.ops == &hdd_servo_pivot_ops) {
        const hdd_servo_pivot_params *pp = &job->pivot.params;
        fprintf(f, "  \"pivot\": {\"clearance_m\": %.17g, \"k_n_per_m\": %.17g, \"c_ns_per_m\": %.17g, "
                   "\"flexible_modes\": %zu},\n",
                pp->r, pp->k, pp->c, pp->nmodes);
    }
    static const char *names[4] = {"rpe_pp_pct", "nrpe_3sigma_pct", "tpe_pp_pct", "pes_3sigma_pct"};
    for (int w = 0; w < 4; w++) {
        double mean, worst;
        size_t iw = 0;
        mean_worst(job, w, &mean, &worst, &iw);
        fprintf(f, "  \"%s\": {\"mean\": %.9g, \"worst\": %.9g, \"worst_case\": %zu},\n", names[w], mean, worst,
                job->res[iw].v.cs.index + 1);
    }
    const servo_case_result *r = &job->res[job->pes_view.index];
    fprintf(f, "  \"pes_case\": {\"case\": %zu, \"model\": %zu, \"loopgain\": %.17g, \"stable\": %s,\n",
            r->v.cs.index + 1, r->v.cs.model, r->v.cs.loopgain,
            r->v.stable > 0 ? "true" : (r->v.stable == 0 ? "false" : "null"));
    fprintf(f, "    \"rpe_pp_nm\": %.9g, \"nrpe_3sigma_nm\": %.9g, \"tpe_pp_nm\": %.9g,\n", nm(job, r->v.total.rpe_pp),
            nm(job, r->v.total.nrpe_3sigma), nm(job, r->v.total.tpe_pp));
    /* what the simulated NRPE is (the prediction in "margins" covers the random inputs only) */
    const char *origin = hdd_servo_job_nrpe_origin(job);
    fprintf(f, "    \"nrpe_origin\": \"%s\", \"nrpe_note\": \"%s\",\n", origin,
            strcmp(origin, "random") == 0
                ? "random disturbances (force, flutter, sensor noise): margins.nrpe_3sigma_pred_pct predicts them"
                : strcmp(origin, "clearance") == 0
                      ? "no random disturbance is on, so the predicted NRPE is 0; the simulated NRPE is the motion of "
                        "the pivot in its clearance, whose contacts do not repeat from one revolution to the next "
                        "(deterministic, not noise; the linear prediction does not describe it)"
                      : "no random disturbance is on, so the predicted NRPE is 0; the simulated NRPE is the remainder "
                        "of the transient after the skipped time");
    fprintf(f, "    \"contributions\": ");
    if (r->v.have_parts) {
        fprintf(f, "{");
        for (int k = 0; k < HDD_SERVO_NSRC; k++)
            fprintf(f, "%s\"%s\": {\"rpe_pp_pct\": %.9g, \"nrpe_3sigma_pct\": %.9g}", k ? ", " : "",
                    hdd_servo_source_name((hdd_servo_source)k), pct(job, r->v.part[k].rpe_pp),
                    pct(job, r->v.part[k].nrpe_3sigma));
        fprintf(f, "}");
    } else {
        fprintf(f, "null");
    }
    fprintf(f, "},\n  \"margins\": ");
    hdd_servo_job_loop_json(job, 0, f);
    if (job->res[job->pes_view.index].loop_free) {
        fprintf(f, ",\n  \"margins_free\": ");
        hdd_servo_job_loop_json(job, 1, f);
    }
    fprintf(f, "\n}\n");
    return HDD_OK;
}

static int plot_one(const hdd_servo_job *job, hdd_outset *os, const char *stem, const hdd_plot_spec *spec,
                    const hdd_series *s, size_t ns, hdd_error *err)
{
    return hdd_plot_lines_formats(os, stem, job->plot_png, job->plot_svg, spec, s, ns, err);
}

static int write_plots(const hdd_servo_job *job, const nrpe_spectrum *sp, hdd_outset *os, hdd_error *err)
{
    if (!job->plot_png && !job->plot_svg) return HDD_OK;
    size_t ns = job->timing.sectors, n = job->seq->n;
    double ts = hdd_servo_ts(&job->timing);
    /* PES trace: the first 5 revolutions after the transient, and the RPE repeated */
    size_t k0 = job->skip, len = 5 * ns;
    if (k0 + len > n) len = n - k0;
    double *buf = hdd_mem_malloc(hdd_error_allocator(err), 3 * len * sizeof(double));
    if (!buf) return hdd_error_nomem(err);
    double *tx = buf, *py = buf + len, *ry = buf + 2 * len;
    for (size_t i = 0; i < len; i++) {
        tx[i] = (double)(k0 + i) * ts * 1e3;
        py[i] = pct(job, job->pes[k0 + i]);
        ry[i] = pct(job, rpe_at_sample(job, k0 + i));
    }
    char title[200];
    const servo_case_result *r = &job->res[job->pes_view.index];
    snprintf(title, sizeof title, "PES, case %zu (model %zu, loop gain %g): RPE p-p %.3g %%TP, NRPE 3 sigma %.3g %%TP",
             r->v.cs.index + 1, r->v.cs.model, r->v.cs.loopgain, pct(job, r->v.total.rpe_pp),
             pct(job, r->v.total.nrpe_3sigma));
    hdd_plot_spec st = {title, "time [ms]", "PES [% of track pitch]", 0, 0, 0, 0};
    hdd_series s[2] = {{tx, py, len, "PES", 0}, {tx, ry, len, "RPE", 0}};
    int rc = plot_one(job, os, "pes_trace", &st, s, 2, err);
    if (!rc) {
        double sec[4096];
        size_t m = ns < 4096 ? ns : 4096;
        double rp[4096];
        for (size_t k = 0; k < m; k++) {
            sec[k] = (double)k;
            rp[k] = pct(job, rpe_of_sector(job, k));
        }
        hdd_plot_spec s2 = {"Repeatable position error per sector", "sector", "RPE [% of track pitch]", 0, 0, 0, 0};
        hdd_series a = {sec, rp, m, NULL, 2};
        rc = plot_one(job, os, "rpe", &s2, &a, 1, err);
    }
    if (!rc && sp->nb > 2) {
        hdd_plot_spec s3 = {sp->pred ? "NRPE power spectral density: simulated and predicted"
                                     : "NRPE power spectral density (Welch, Hann, 16384 points)",
                            "frequency [Hz]", "PSD [(%TP)^2/Hz]", 1, 1, 0, 0};
        hdd_series a[2] = {{sp->fr + 1, sp->psd + 1, sp->nb - 1, "simulated (Welch, Hann, 16384 points)", 0},
                           {sp->fr + 1, sp->pred ? sp->pred + 1 : NULL, sp->nb - 1,
                            job->plant.linear ? "predicted: disturbance spectra through the closed loop"
                                              : "predicted: the loop in contact, disturbance spectra",
                            0}};
        if (!sp->pred) a[0].label = NULL;
        rc = plot_one(job, os, "pes_spectrum", &s3, a, sp->pred ? 2 : 1, err);
    }
    hdd_mem_free(hdd_error_allocator(err), buf);
    return rc;
}

int hdd_servo_job_write(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->res) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the servo job has not run");
    nrpe_spectrum sp;
    memset(&sp, 0, sizeof sp);
    int rc = HDD_OK;
    if ((job->pes_csv && (rc = write_pes(job, os, err))) || (rc = write_budget(job, os, err)) ||
        (rc = write_margins(job, os, err)) || (rc = hdd_servo_job_loop_write(job, os, err)) ||
        (rc = write_rpe(job, os, err)) || (rc = write_summary(job, os, err)) || (rc = spectrum(job, &sp, err)) ||
        (sp.nb && (rc = write_spectrum(&sp, os, err))) || (rc = write_plots(job, &sp, os, err))) {
    }
    spectrum_free(hdd_error_allocator(err), &sp);
    return rc;
}

void hdd_servo_job_print(const hdd_servo_job *job, FILE *f)
{
    const hdd_servo_timing *t = &job->timing;
    fprintf(f, "servo: %s plant, %zu modes, %.6g rpm, %zu sectors (Ts = %.6g us), %ux multirate, %zu revolutions\n",
            job->plant.ops->name, plant_modes(job), t->rpm, t->sectors, hdd_servo_ts(t) * 1e6, t->multirate,
            t->revolutions);
    fprintf(f, "  %4s %5s %8s %12s %16s %12s\n", "case", "model", "loopgain", "RPE pp %TP", "NRPE 3sigma %TP",
            "TPE pp %TP");
    for (size_t i = 0; i < job->ncases; i++) {
        const servo_case_result *r = &job->res[i];
        fprintf(f, "  %4zu %5zu %8.3g %12.4f %16.4f %12.4f\n", r->v.cs.index + 1, r->v.cs.model, r->v.cs.loopgain,
                pct(job, r->v.total.rpe_pp), pct(job, r->v.total.nrpe_3sigma), pct(job, r->v.total.tpe_pp));
    }
    double m0, w0, m1, w1;
    size_t i0 = 0, i1 = 0;
    mean_worst(job, 0, &m0, &w0, &i0);
    mean_worst(job, 1, &m1, &w1, &i1);
    fprintf(f, "  mean            %12.4f %16.4f\n", m0, m1);
    fprintf(f, "  worst           %12.4f %16.4f   (cases %zu, %zu)\n", w0, w1, job->res[i0].v.cs.index + 1,
            job->res[i1].v.cs.index + 1);
    fprintf(f, "  track pitch %.4g nm: NRPE 3 sigma mean %.4g nm, RPE p-p mean %.4g nm\n", job->pitch * 1e9,
            m1 * job->pitch * 1e7, m0 * job->pitch * 1e7);
    hdd_servo_job_loop_print(job, f);
}
