/* loop_job.c: the servo job's frequency-domain part (servo_loop.h): for every case the exact
 * PES-rate loop, its crossovers and margins, the peak of |S|, the closed-loop poles and the
 * predicted NRPE; written as freqresp.csv (the PES case), crossovers.csv (every case), the margin
 * columns of margins.csv and summary.json, and the Bode, Nyquist, sensitivity and margins plots.
 * The pivot plant (servo_pivot.h) is analysed in its two linear regimes: in contact (the linear
 * plant of r = 0: bearing stiffness k and damping c acting on the pivot) and, with clearance,
 * free (|y_p| < r: no bearing force, the arm a free body in the plane); crossovers_free.csv and
 * summary.json's "margins_free" hold the second. With contact on one side the bearing's force
 * k (y_p - s r) differs from the r = 0 plant by a constant only, so both contact sides have the
 * in-contact loop's dynamics. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/servo_loop.h"
#include "servo_internal.h"

static int pivot_loop(const hdd_servo_job *job, const hdd_servo_case *cs, int free_regime, hdd_servo_loop **out,
                      hdd_error *err)
{
    hdd_dlti *pc;
    int rc = free_regime ? hdd_servo_loop_pivot_free_plant(&job->pivot.params, &pc, err)
                         : hdd_servo_loop_pivot_plant(&job->pivot.params, &pc, err);
    if (rc) return rc;
    rc = hdd_servo_loop_create(pc, job->plant.modal.delay_s, cs->loopgain, &job->ctrl, &job->timing, &job->dist,
                               &job->loop_opts, out, err);
    hdd_dlti_free(pc);
    return rc;
}

int hdd_servo_job_loop_case(const hdd_servo_job *job, size_t c, servo_case_result *r, hdd_error *err)
{
    r->loop = r->loop_free = NULL;
    if (job->plant.ops == &hdd_servo_pivot_ops) {
        int rc = pivot_loop(job, &r->v.cs, 0, &r->loop, err);
        if (!rc && job->pivot.params.r > 0) rc = pivot_loop(job, &r->v.cs, 1, &r->loop_free, err);
        return rc;
    }
    if (job->plant.ops != &hdd_servo_modal_ops) return HDD_OK;
    hdd_dlti *pc;
    double lg;
    int rc = hdd_servo_loop_modal_plant(&job->plant.modal, c, &pc, &lg, err);
    if (rc) return rc;
    rc = hdd_servo_loop_create(pc, job->plant.modal.delay_s, lg, &job->ctrl, &job->timing, &job->dist,
                               &job->loop_opts, &r->loop, err);
    hdd_dlti_free(pc);
    return rc;
}

static int plot_to(const hdd_servo_job *job, hdd_outset *os, const char *stem, const hdd_servo_loop_fr *fr,
                   const hdd_servo_loop *const *loops, size_t nl, int kind, hdd_error *err)
{
    const char *ext[2] = {".png", ".svg"};
    int want[2] = {job->plot_png, job->plot_svg};
    for (int k = 0; k < 2; k++) {
        if (!want[k]) continue;
        char name[128], title[160];
        snprintf(name, sizeof name, "%s%s", stem, ext[k]);
        const char *tmp;
        int rc = hdd_outset_path(os, name, &tmp, err);
        if (rc) return rc;
        const servo_case_result *r = &job->res[job->pes_view.index];
        snprintf(title, sizeof title, "case %zu (model %zu, loop gain %g)", r->v.cs.index + 1, r->v.cs.model,
                 r->v.cs.loopgain);
        if (kind == 0)
            rc = hdd_servo_loop_plot_bode(tmp, fr, title, err);
        else if (kind == 1)
            rc = hdd_servo_loop_plot_nyquist(tmp, fr, title, err);
        else if (kind == 2)
            rc = hdd_servo_loop_plot_sensitivity(tmp, fr, title, err);
        else
            rc = hdd_servo_loop_plot_margins(tmp, loops, nl, err);
        if (rc) return rc;
    }
    return HDD_OK;
}

int hdd_servo_job_loop_write(const hdd_servo_job *job, hdd_outset *os, hdd_error *err)
{
    const servo_case_result *pr = &job->res[job->pes_view.index];
    if (!pr->loop) return HDD_OK;
    hdd_servo_loop_fr *fr;
    int rc = hdd_servo_loop_freqresp(pr->loop, NULL, &fr, err);
    if (rc) return rc;
    FILE *f;
    if (!(rc = hdd_outset_fopen(os, "freqresp.csv", &f, err))) rc = hdd_servo_loop_write_freqresp(f, fr, err);
    if (!rc && !(rc = hdd_outset_fopen(os, "crossovers.csv", &f, err)))
        for (size_t i = 0; i < job->ncases && !rc; i++)
            if (job->res[i].loop)
                rc = hdd_servo_loop_write_crossovers(f, i == 0, job->res[i].v.cs.model, job->res[i].loop, err);
    if (!rc && pr->loop_free && !(rc = hdd_outset_fopen(os, "crossovers_free.csv", &f, err)))
        for (size_t i = 0; i < job->ncases && !rc; i++)
            if (job->res[i].loop_free)
                rc = hdd_servo_loop_write_crossovers(f, i == 0, job->res[i].v.cs.model, job->res[i].loop_free, err);
    const hdd_servo_loop **loops = NULL;
    if (!rc) {
        loops = hdd_mem_calloc(hdd_error_allocator(err), job->ncases, sizeof *loops);
        if (!loops) rc = hdd_error_nomem(err);
    }
    size_t nl = 0;
    for (size_t i = 0; !rc && i < job->ncases; i++)
        if (job->res[i].loop) loops[nl++] = job->res[i].loop;
    for (int kind = 0; kind < 4 && !rc; kind++) {
        static const char *stems[4] = {"bode", "nyquist", "sensitivity", "margins"};
        rc = plot_to(job, os, stems[kind], fr, (const hdd_servo_loop *const *)loops, nl, kind, err);
    }
    hdd_mem_free(hdd_error_allocator(err), loops);
    hdd_servo_loop_fr_free(fr);
    return rc;
}

void hdd_servo_job_loop_json(const hdd_servo_job *job, int free_regime, FILE *f)
{
    double pitch_units = job->pitch / job->unit_m;
    const servo_case_result *r = &job->res[job->pes_view.index];
    const hdd_servo_loop *l = free_regime ? r->loop_free : r->loop;
    if (!l) {
        fprintf(f, "null");
        return;
    }
    const hdd_margins *mg = l->margins;
    /* each crossover list twice: its frequencies [Hz] and its margins */
    const struct {
        const char *key;
        const hdd_crossover *c;
        size_t n;
        int hz;
    } lists[4] = {{"gain_crossovers_hz", mg->gain, mg->ngain, 1},
                  {"phase_margins_deg", mg->gain, mg->ngain, 0},
                  {"phase_crossovers_hz", mg->phase, mg->nphase, 1},
                  {"gain_margins_db", mg->phase, mg->nphase, 0}};
    for (int k = 0; k < 4; k++) {
        fprintf(f, "%s\"%s\": [", k ? "], " : "{", lists[k].key);
        for (size_t i = 0; i < lists[k].n; i++)
            fprintf(f, "%s%.9g", i ? ", " : "", lists[k].hz ? lists[k].c[i].w / (2 * M_PI) : lists[k].c[i].margin);
    }
    fprintf(f,
            "],\n    \"peak_sensitivity_db\": %.9g, \"peak_sensitivity_hz\": %.9g, \"stable\": %s, "
            "\"closed_loop_pole_modulus\": %.12g,\n",
            mg->peak_s_db, mg->peak_s_w / (2 * M_PI), l->stable ? "true" : "false", l->pole_radius);
    /* predicted NRPE 3 sigma in % of the track pitch (pitch_units: position units per pitch) */
    fprintf(f, "    \"nrpe_3sigma_pred_pct\": {\"lyapunov\": %.9g, \"spectral\": ", 100 * l->nrpe3_lyap_total / pitch_units);
    if (isnan(l->nrpe3_spec_total)) fprintf(f, "null"); /* servo.nrpe_spectral_points = 0 */
    else fprintf(f, "%.9g", 100 * l->nrpe3_spec_total / pitch_units);
    for (int s = 1; s < HDD_SERVO_NSRC; s++)
        fprintf(f, ", \"%s\": %.9g", hdd_servo_source_name((hdd_servo_source)s), 100 * l->nrpe3_lyap[s] / pitch_units);
    fprintf(f, ", \"random_inputs\": %s}}", strcmp(hdd_servo_job_nrpe_origin(job), "random") == 0 ? "true" : "false");
}

const char *hdd_servo_job_nrpe_origin(const hdd_servo_job *job)
{
    const hdd_servo_dist *d = &job->dist;
    int random = d->force_asd > 0 || d->noise_sigma > 0;
    for (size_t k = 0; k < d->nflutter; k++)
        if (d->flutter[k].asd > 0) random = 1;
    if (random) return "random";
    if (job->plant.ops == &hdd_servo_pivot_ops && job->pivot.params.r > 0) return "clearance";
    return "none";
}

/* One line per regime of the PES case: the summary margins, the lowest gain crossover, the peak
 * of |S| and the closed-loop stability. */
static void print_loop(const char *what, const hdd_servo_loop *l, FILE *f)
{
    const hdd_margins *mg = l->margins;
    fprintf(f, "  loop%s: ", what);
    if (mg->ngain)
        fprintf(f, "phase margin %.4g deg (first gain crossover %.5g Hz: %.4g deg)", mg->pm_deg,
                mg->gain[0].w / (2 * M_PI), mg->gain[0].margin);
    else
        fprintf(f, "no gain crossover");
    if (mg->nphase) fprintf(f, ", gain margin %.4g dB", mg->gm_db);
    else fprintf(f, ", no phase crossover");
    fprintf(f, ", |S| peak %.4g dB at %.5g Hz, %s (largest closed-loop |z| = %.9g)\n", mg->peak_s_db,
            mg->peak_s_w / (2 * M_PI), l->stable ? "stable" : "UNSTABLE", l->pole_radius);
}

/* The NRPE predicted from the disturbance spectra beside the simulated one (PES case). */
static void print_prediction(const hdd_servo_job *job, const servo_case_result *r, FILE *f)
{
    const hdd_servo_loop *l = r->loop;
    double to_pct = 100 * job->unit_m / job->pitch;
    const char *origin = hdd_servo_job_nrpe_origin(job);
    if (l && l->stable && strcmp(origin, "random") != 0) {
        /* no random input: the prediction is 0 by construction; say what the simulated NRPE is */
        fprintf(f,
                "  NRPE 3 sigma predicted from the disturbance spectra: 0 (no random disturbance: force, flutter and "
                "sensor noise are off); simulated %.4g nm (%.4f %%TP): %s\n",
                1e9 * job->unit_m * r->v.total.nrpe_3sigma, to_pct * r->v.total.nrpe_3sigma,
                strcmp(origin, "clearance") == 0
                    ? "the motion of the pivot in its clearance, whose contacts do not repeat from one revolution to "
                      "the next (deterministic, not noise; the linear prediction does not describe it)"
                    : "the remainder of the transient after the skipped time (deterministic, not noise)");
        return;
    }
    if (!l || !l->stable || !(l->nrpe3_lyap_total > 0)) return;
    fprintf(f, "  NRPE 3 sigma predicted from the disturbance spectra and |S|^2%s: %.4f %%TP (Lyapunov)",
            job->plant.linear ? "" : " (loop in contact)", to_pct * l->nrpe3_lyap_total);
    if (!isnan(l->nrpe3_spec_total)) fprintf(f, ", %.4f %%TP (spectral)", to_pct * l->nrpe3_spec_total);
    fprintf(f, "; simulated %.4f %%TP\n", to_pct * r->v.total.nrpe_3sigma);
}

void hdd_servo_job_loop_print(const hdd_servo_job *job, FILE *f)
{
    const servo_case_result *r = &job->res[job->pes_view.index];
    const int pivot = job->plant.ops == &hdd_servo_pivot_ops;
    if (r->loop)
        print_loop(pivot && job->pivot.params.r > 0 ? " in contact (the bearing's linear regime, the plant of r = 0)" : "",
                   r->loop, f);
    if (r->loop_free) print_loop(" in free flight (|y_p| < r, no bearing force)", r->loop_free, f);
    print_prediction(job, r, f);
}
