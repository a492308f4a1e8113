/* reproduce_servo.c: the report's section on the head-positioning servo (hddyn servo, issue 13):
 * the thesis's actuator with its flexible FE arm on the pivot with clearance under the sampled PD
 * law (the built-in scenario, examples/servo/thesis.ini), its position-error budget against the
 * pivot clearance, and the IEEJ/NSS HDD benchmark's 30-model table (examples/servo/ieej_v1.ini,
 * built into the library with its RRO sequence) with its mean and worst. The runs are shortened
 * (REVS_THESIS, REVS_IEEJ revolutions; the spectral NRPE cross-check off) to keep the report's
 * cost to about a second; docs/servo.md gives the full-length numbers. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/plot.h"
#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"
#include "reproduce_internal.h"

#define REVS_THESIS 12 /* 0.24 s of the 3000 rpm drive: past the 10 ms transient, 11 whole revolutions kept */
#define REVS_IEEJ 100  /* the benchmark evaluates 1000; 100 keep the 30 cases at a fraction of a second */

extern const unsigned char hdd_ieej_v1_ini[];  /* examples/servo/ieej_v1.ini (generated/ieej_v1.c) */
extern const unsigned char hdd_ieej_rro_csv[]; /* examples/servo/ieej_rro_sequence.csv */

/* A servo job from `text` (named `name`) with the --set's, run on every core. */
static int servo_run(const char *name, const char *text, const char *const *sets, size_t nsets, hdd_servo_models mo,
                     hdd_servo_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_scenario *sc = NULL;
    int rc = hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, err);
    if (!rc) rc = hdd_scenario_load_string(sc, name, text, err);
    for (size_t i = 0; !rc && i < nsets; i++) rc = hdd_scenario_set(sc, sets[i], err);
    if (!rc) rc = hdd_servo_job_create(sc, mo, out, err);
    if (!rc) rc = hdd_servo_job_run(*out, NULL, 0, err);
    hdd_scenario_free(sc);
    if (rc) {
        hdd_servo_job_free(*out);
        *out = NULL;
    }
    return rc;
}

static int thesis_part(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    static const double rs[] = {0, 1e-10, 1e-9, 3e-9, 1e-8, 3e-8, 1e-7};
    enum { NR = sizeof rs / sizeof rs[0] };
    hdd_report_subsection(r, "The thesis's actuator under a sampled servo: the budget against the pivot clearance");
    hdd_report_text(r,
                    "The actuator of Table 2.1 on its pivot bearing (k = 28.1e6 N/m, c = 370 N s/m) with the clearance "
                    "of Chapter 2, the arm's four in-plane FE modes (the deck of Chapter 3 with the pivot clamped, "
                    "modal damping 0.02) in place of the rigid arm, under the thesis's PD law (K1 = 177e3 N/m, "
                    "K2 = 141 N s/m) digitised at 3000 rpm x 400 sectors (Ts = 50 us) with a notch at the coupled "
                    "939 Hz mode, following the 1 um runout of (2.8) and the spindle's unbalance whirl (the thesis's "
                    "future work, section 5.2, items 1 and 3). Between samples the plant is integrated exactly in "
                    "each contact regime with every transition located (docs/theory.md sections 7 and 10). Command: "
                    "hddyn servo --set pivot.r=R --set servo.revolutions=%d (the default runs 50 revolutions).",
                    REVS_THESIS);
    char revs[48];
    snprintf(revs, sizeof revs, "servo.revolutions=%d", REVS_THESIS);
    double rpe[NR], nrpe[NR], pes[NR], pitch = 0;
    hdd_servo_job *job = NULL;
    int rc = HDD_OK;
    for (size_t i = 0; i < NR && !rc; i++) {
        char rset[64];
        snprintf(rset, sizeof rset, "pivot.r=%.17g", rs[i]);
        const char *sets[] = {revs, rset, "output.pes_csv=false", "output.plots=png"};
        rc = servo_run("built-in thesis scenario", hdd_servo_pivot_default_scenario(), sets, 4,
                       HDD_SERVO_MODELS_NOMINAL, &job, err);
        if (rc) break;
        hdd_servo_case cs;
        hdd_servo_budget b;
        hdd_servo_job_budget(job, 0, &cs, &b);
        pitch = hdd_servo_job_track_pitch(job);
        rpe[i] = 1e9 * b.rpe_pp; /* the thesis scenario's unit is m */
        nrpe[i] = 1e9 * b.nrpe_3sigma;
        pes[i] = 1e9 * b.pes_3sigma;
        if (rs[i] == 1e-8) { /* the default clearance: its files and plots */
            hdd_outset_set_prefix(os, "servo/");
            rc = hdd_servo_job_write(job, os, err);
            hdd_outset_set_prefix(os, "");
        }
        hdd_servo_job_free(job);
        job = NULL;
    }
    if (rc) return rc;
    char c[NR][6][40];
    const char *cells[NR * 6];
    for (size_t i = 0; i < NR; i++) {
        snprintf(c[i][0], 40, "%g", rs[i]);
        snprintf(c[i][1], 40, "%g", rs[i] / 1e-6);
        snprintf(c[i][2], 40, "%.1f", rpe[i]);
        snprintf(c[i][3], 40, "%.3g", nrpe[i]);
        snprintf(c[i][4], 40, "%.3g", pes[i]);
        snprintf(c[i][5], 40, "%.2f", 100 * nrpe[i] * 1e-9 / pitch);
        for (size_t k = 0; k < 6; k++) cells[i * 6 + k] = c[i][k];
    }
    const char *hdr[] = {"clearance r (m)", "R = r/a", "RPE p-p (nm)", "NRPE 3 sigma (nm)", "PES 3 sigma (nm)",
                         "NRPE 3 sigma (% of the 254 nm track)"};
    hdd_report_table(r, "Head position error against the pivot clearance (PES case 1, first 10 ms dropped)", 6, hdr,
                     NR, cells);
    /* the plot: r > 0 on a log axis */
    double x[NR], y1[NR], y2[NR];
    size_t n = 0;
    for (size_t i = 0; i < NR; i++)
        if (rs[i] > 0) {
            x[n] = rs[i];
            y1[n] = nrpe[i];
            y2[n++] = rpe[i];
        }
    hdd_series s[2] = {{x, y1, n, "NRPE 3 sigma", 2}, {x, y2, n, "RPE peak to peak", 2}};
    hdd_plot_spec spec = {"Thesis actuator, flexible arm, sampled PD law: head error against the pivot clearance",
                          "pivot clearance r [m]", "head position error [nm]", 1, 1, 800, 480};
    const char *tmp;
    rc = hdd_outset_path(os, "servo/error_vs_clearance.png", &tmp, err);
    if (!rc) rc = hdd_plot_lines(tmp, &spec, s, 2, err);
    if (rc) return rc;
    hdd_report_figure(r, "servo/error_vs_clearance.png",
                      "Head position error (NRPE 3 sigma and RPE peak to peak, nm) against the pivot clearance r");
    hdd_report_figure(r, "servo/pes_trace.png", "PES of the default clearance r = 10 nm (five revolutions)");
    hdd_report_figure(r, "servo/bode.png", "The sampled loop in contact: plant, controller and open loop (r = 10 nm)");
    /* the clearance sets the NRPE: growing with r, about in proportion from 1 nm */
    int grows = 1;
    for (size_t i = 3; i < NR; i++) grows &= nrpe[i] > nrpe[i - 1];
    double ratio = nrpe[NR - 1] / nrpe[4];
    char ev[320];
    snprintf(ev, sizeof ev,
             "NRPE 3 sigma %.3g nm at r = 0 (the transient left after the 10 ms skip), %.3g nm at r = 1e-8 m, %.3g nm "
             "at r = 1e-7 m: ratio %.2f for a tenfold clearance; the RPE stays %.0f-%.0f nm (the runout the PD law "
             "does not follow)",
             nrpe[0], nrpe[4], nrpe[NR - 1], ratio, fmin(rpe[0], rpe[NR - 1]), fmax(rpe[0], rpe[NR - 1]));
    hdd_report_check(r, grows && ratio > 5 && ratio < 20 && nrpe[NR - 1] > 20 * nrpe[0],
                     "The pivot clearance, not the controller, sets the NRPE: from r = 1 nm on the head error grows "
                     "with the clearance, about in proportion to it.",
                     ev);
    return HDD_OK;
}

/* the 220 values of the benchmark's RRO sequence as an rro.sequence assignment (from a) */
static char *rro_sequence_set(const hdd_allocator *a)
{
    const char *t = (const char *)hdd_ieej_rro_csv;
    size_t cap = strlen(t) + 32, at = 0;
    char *s = hdd_mem_malloc(a, cap);
    if (!s) return NULL;
    at += (size_t)snprintf(s, cap, "rro.sequence=");
    const char *line = strchr(t, '\n'); /* after the header */
    int first = 1;
    while (line && *++line) {
        const char *comma = strchr(line, ',');
        const char *nl = strchr(line, '\n');
        if (!comma || (nl && comma > nl)) break;
        size_t len = nl ? (size_t)(nl - comma - 1) : strlen(comma + 1);
        while (len && (comma[len] == '\r' || comma[len] == ' ')) len--;
        if (at + len + 2 >= cap) break;
        if (!first) s[at++] = ',';
        memcpy(s + at, comma + 1, len);
        at += len;
        s[at] = '\0';
        first = 0;
        line = nl;
    }
    return s;
}

static int ieej_part(hdd_report *r, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_report_subsection(r, "The IEEJ/NSS HDD benchmark: the 30-model table");
    hdd_report_text(r,
                    "The benchmark's version-1 plant (rigid body and six resonances with a 10 us input delay), its "
                    "10 perturbed models x 3 loop gains, its disturbances (RRO, force, disk flutter, sensor noise) "
                    "and its example controller (PID at Ts, four notches at Ts/2: a 2x multirate loop) at 7200 rpm "
                    "x 220 sectors. Command: hddyn servo examples/servo/ieej_v1.ini --models all --set "
                    "servo.revolutions=%d (the benchmark's evaluation runs 1000; docs/servo.md compares those with "
                    "its published procedure). The predicted NRPE is the closed loop's response to the disturbance "
                    "spectra (Lyapunov equation, docs/theory.md 8.10).",
                    REVS_IEEJ);
    char revs[48];
    snprintf(revs, sizeof revs, "servo.revolutions=%d", REVS_IEEJ);
    char *seq = rro_sequence_set(al);
    if (!seq) return hdd_error_nomem(err);
    const char *sets[] = {revs, seq, "servo.nrpe_spectral_points=0", "output.pes_csv=false", "output.plots=none"};
    hdd_servo_job *job = NULL;
    /* a quick report (--quick, the valgrind stage's smoke run) runs the nominal case: the 30 cases'
     * loop analyses (every crossover on a 20000-point grid) would take minutes under valgrind, and
     * `hddyn servo --models all` runs the same code on each case */
    const int reduced = hdd_report_quick(r);
    int rc = servo_run("built-in examples/servo/ieej_v1.ini", (const char *)hdd_ieej_v1_ini, sets, 5,
                       reduced ? HDD_SERVO_MODELS_NOMINAL : HDD_SERVO_MODELS_ALL, &job, err);
    hdd_mem_free(al, seq);
    if (rc) return rc;
    size_t nc = hdd_servo_job_ncases(job);
    if (reduced) {
        hdd_servo_case_view v;
        hdd_servo_job_case(job, 0, &v);
        const hdd_servo_budget b = v.total;
        const hdd_servo_loop *l = v.loop;
        hdd_report_text(r, "Nominal model: RPE p-p %.3f %%TP, NRPE 3 sigma %.3f %%TP (predicted %.3f), %s.",
                        100 * b.rpe_pp, 100 * b.nrpe_3sigma, l ? 100 * l->nrpe3_lyap_total : NAN,
                        l && l->stable ? "stable" : "not stable");
        hdd_servo_job_free(job);
        hdd_report_missing(r, "The benchmark's 30-model table",
                           "a quick report (hddyn reproduce --quick) runs the nominal model only");
        return HDD_OK;
    }
    const double to_pct = 100.0; /* the benchmark's unit is the track */
    double rp[30], nr[30], pred[30];
    int stable = nc == 30;
    for (size_t i = 0; i < nc && i < 30; i++) {
        hdd_servo_case_view v;
        hdd_servo_job_case(job, i, &v);
        rp[i] = to_pct * v.total.rpe_pp;
        nr[i] = to_pct * v.total.nrpe_3sigma;
        const hdd_servo_loop *l = v.loop;
        pred[i] = l ? to_pct * l->nrpe3_lyap_total : NAN;
        stable &= l && l->stable;
    }
    hdd_servo_job_free(job);
    if (nc != 30) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the benchmark example has %zu cases, not 30", nc);
    /* rows: model 1..10, mean, worst; columns: RPE and NRPE at loop gains 1, 1.1, 0.9, predicted NRPE at 1 */
    char c[12][8][32];
    const char *cells[12 * 8];
    double mean[7] = {0}, worst[7] = {0};
    for (size_t m = 0; m < 10; m++) {
        snprintf(c[m][0], 32, "%zu", m + 1);
        for (size_t g = 0; g < 3; g++) {
            double a = rp[10 * g + m], b = nr[10 * g + m];
            snprintf(c[m][1 + g], 32, "%.3f", a);
            snprintf(c[m][4 + g], 32, "%.3f", b);
            mean[g] += a / 10;
            mean[3 + g] += b / 10;
            worst[g] = fmax(worst[g], a);
            worst[3 + g] = fmax(worst[3 + g], b);
        }
        snprintf(c[m][7], 32, "%.3f", pred[m]);
        mean[6] += pred[m] / 10;
        worst[6] = fmax(worst[6], pred[m]);
    }
    for (size_t k = 0; k < 2; k++) {
        snprintf(c[10 + k][0], 32, "%s", k ? "worst" : "mean");
        for (size_t q = 0; q < 7; q++) snprintf(c[10 + k][1 + q], 32, "%.3f", k ? worst[q] : mean[q]);
    }
    for (size_t i = 0; i < 12; i++)
        for (size_t k = 0; k < 8; k++) cells[i * 8 + k] = c[i][k];
    const char *hdr[] = {"model",       "RPE p-p, gain 1", "RPE p-p, gain 1.1", "RPE p-p, gain 0.9", "NRPE 3 sigma, gain 1",
                         "NRPE 3 sigma, gain 1.1", "NRPE 3 sigma, gain 0.9", "NRPE 3 sigma predicted, gain 1"};
    hdd_report_table(r, "The benchmark's 30 cases (% of the track pitch): RPE peak to peak and NRPE 3 sigma", 8, hdr,
                     12, cells);
    double all_rp = 0, all_nr = 0, w_rp = 0, w_nr = 0;
    for (size_t i = 0; i < 30; i++) {
        all_rp += rp[i] / 30;
        all_nr += nr[i] / 30;
        w_rp = fmax(w_rp, rp[i]);
        w_nr = fmax(w_nr, nr[i]);
    }
    char ev[320];
    snprintf(ev, sizeof ev,
             "over the 30 cases: NRPE 3 sigma mean %.3f, worst %.3f %%TP; RPE p-p mean %.3f, worst %.3f %%TP; "
             "every closed loop %s",
             all_nr, w_nr, all_rp, w_rp, stable ? "stable" : "NOT stable");
    hdd_report_check(r, stable && all_nr >= 7 && w_nr <= 10 && all_rp >= 10 && w_rp <= 14,
                     "The benchmark's example controller keeps all 30 cases stable with the budget its evaluation "
                     "expects: NRPE 3 sigma 7-10 %TP and RPE 10-14 %TP (mean and worst).",
                     ev);
    return HDD_OK;
}

int hdd_repro_servo(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_report_section(r, "servo", "Beyond the thesis: the head-positioning servo and its position-error budget");
    hdd_report_text(r, "How far the head misses its track under a sampled track-following servo: the repeatable "
                       "position error (RPE, peak to peak) and the non-repeatable one (NRPE, 3 sigma) of the position "
                       "error signal, as a drive engineer states the budget (docs/servo.md).");
    int rc = thesis_part(r, os, err);
    return rc ? rc : ieej_part(r, err);
}
