/* reproduce_ch2.c: Chapter 2 of the report: Table 2.1 with its nondimensional groups computed
 * beside printed, Figs. 2.3-2.31 regenerated with the exact (event-located matrix-exponential)
 * method, and conclusions 1-5 checked against computed numbers. Each figure's run is exactly
 * `hddyn actuator --set ...` with the settings shown in its caption. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/actuator.h"
#include "hddyn/eig.h"
#include "hddyn/plot.h"
#include "reproduce_internal.h"

/* One parameter set of the figure captions (docs/theory.md section 0.1). */
typedef struct figset {
    int fig_yp, fig_eh;      /* figure numbers (0: none) */
    double R, Omega1, zeta, Omega2, eta2;
    int successive;          /* figures 2.14-2.31: seeks one after the other */
} figset;

#define BASE_O1 149.93
#define BASE_O2 11.90
#define BASE_E2 5.64
#define SEEK_INTERVAL_REV 2.0 /* not given in the thesis */

static const figset sets[] = {
    {3, 4, 0, BASE_O1, 0, BASE_O2, BASE_E2, 0},        {5, 6, 1e-4, BASE_O1, 0, BASE_O2, BASE_E2, 0},
    {7, 8, 1e-3, BASE_O1, 0, BASE_O2, BASE_E2, 0},     {9, 10, 1e-1, BASE_O1, 0, BASE_O2, BASE_E2, 0},
    {11, 0, 1e-1, BASE_O1, 0.1, BASE_O2, BASE_E2, 0},  {12, 0, 1e-1, BASE_O1, 0.2, BASE_O2, BASE_E2, 0},
    {13, 0, 1e-3, BASE_O1, 0.1, BASE_O2, BASE_E2, 0},  {14, 15, 1e-2, BASE_O1, 0, BASE_O2, BASE_E2, 1},
    {16, 17, 1e-3, BASE_O1, 0, BASE_O2, BASE_E2, 1},   {18, 19, 1e-2, 104.95, 0, BASE_O2, BASE_E2, 1},
    {20, 21, 1e-2, 224.90, 0, BASE_O2, BASE_E2, 1},    {22, 23, 1e-3, BASE_O1, 0.1, BASE_O2, BASE_E2, 1},
    {24, 25, 1e-2, BASE_O1, 0, 8.33, BASE_E2, 1},      {26, 27, 1e-2, BASE_O1, 0, 15.47, BASE_E2, 1},
    {28, 29, 1e-2, BASE_O1, 0, BASE_O2, 3.95, 1},      {30, 31, 1e-2, BASE_O1, 0, BASE_O2, 7.33, 1},
};
#define NSETS (sizeof sets / sizeof sets[0])

typedef struct figrun {
    hdd_actuator_summary s;
    double zeta;
    double f_bearing_hz, f_servo_hz; /* contact-regime eigenfrequencies */
    char sets[512];                  /* the --set arguments */
    int unstable;                    /* the motion grows without bound: no numbers, the reason instead */
    char why[HDD_ERROR_MSG_MAX];
} figrun;

/* Natural frequencies (Hz) of the contact regime's two modes, from the eigenvalues of A. */
static int contact_freqs(const hdd_actuator_params *p, double *fhi, double *flo, hdd_error *err)
{
    hdd_actuator_regime g;
    int rc = hdd_actuator_regime_get(p, +1, &g, err);
    if (rc) return rc;
    double wr[4], wi[4];
    rc = hdd_eig_values(4, g.A, wr, wi, err);
    if (rc) return rc;
    /* |lambda| per revolution -> Hz: undamped natural frequency of each complex pair */
    double f[4];
    for (int i = 0; i < 4; i++) f[i] = hypot(wr[i], wi[i]) / (2 * M_PI) * p->dim.rpm / 60.0;
    double a = fmax(fmax(f[0], f[1]), fmax(f[2], f[3])), b = fmin(fmin(f[0], f[1]), fmin(f[2], f[3]));
    *fhi = a;
    *flo = b;
    return HDD_OK;
}

static int run_set(const figset *fs, double base_zeta, figrun *out, hdd_actuator_work **wout,
                   hdd_actuator_plan **pout, hdd_error *err)
{
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    hdd_scenario *sc;
    int rc = hdd_scenario_create(keys, nk, &sc, err);
    if (rc) return rc;
    double zeta = fs->zeta > 0 ? fs->zeta : base_zeta;
    char a[7][80];
    snprintf(a[0], 80, "bearing.R=%g", fs->R);
    snprintf(a[1], 80, "bearing.Omega1=%g", fs->Omega1);
    snprintf(a[2], 80, "bearing.zeta=%.6g", zeta);
    snprintf(a[3], 80, "servo.Omega2=%g", fs->Omega2);
    snprintf(a[4], 80, "servo.eta2=%g", fs->eta2);
    snprintf(a[5], 80, "track.seek_interval=%g", fs->successive ? SEEK_INTERVAL_REV : 0.0);
    out->sets[0] = '\0';
    for (int i = 0; i < 6 && !rc; i++) {
        rc = hdd_scenario_set(sc, a[i], err);
        size_t l = strlen(out->sets);
        snprintf(out->sets + l, sizeof out->sets - l, "%s--set %s", i ? " " : "", a[i]);
    }
    hdd_actuator_params p;
    hdd_actuator_options o;
    if (!rc) rc = hdd_actuator_params_from_scenario(sc, &p, &o, NULL, err);
    hdd_scenario_free(sc);
    if (rc) return rc;
    o.keep_history = 1;
    o.reference = 1;
    out->zeta = zeta;
    out->unstable = 0;
    rc = contact_freqs(&p, &out->f_bearing_hz, &out->f_servo_hz, err);
    hdd_error ex;
    hdd_error_init(&ex, hdd_error_allocator(err));
    if (!rc) rc = hdd_actuator_plan_create(&p, &o, pout, err);
    if (!rc) rc = hdd_actuator_work_create(*pout, wout, err);
    if (!rc) rc = hdd_actuator_execute(*pout, *wout, NULL, NULL, &ex);
    if (rc == HDD_EUNSTABLE) { /* the report says so instead of printing numbers */
        out->unstable = 1;
        memset(&out->s, 0, sizeof out->s);
        snprintf(out->why, sizeof out->why, "%s", ex.msg);
        return HDD_OK;
    }
    if (rc) return ex.code ? hdd_error_set(err, ex.code, NULL, 0, "%s", ex.msg) : rc;
    out->s = hdd_actuator_work_result(*wout)->summary;
    return HDD_OK;
}

/* Checks that use run indices ix[0..n): when one of them is unstable, the check is reported
 * as not passed with the reason (never with the unstable run's numbers). Returns 1 then. */
static int unstable_check(hdd_report *r, const figrun *runs, const size_t *ix, size_t n, const char *statement)
{
    for (size_t k = 0; k < n; k++)
        if (runs[ix[k]].unstable) {
            char ev[HDD_ERROR_MSG_MAX + 600];
            snprintf(ev, sizeof ev, "not checked: the run %s is unstable: %s", runs[ix[k]].sets, runs[ix[k]].why);
            hdd_report_check(r, 0, statement, ev);
            return 1;
        }
    return 0;
}

/* hdd_report_check for a check over runs ix[0..n), unless one of them is unstable. */
static void check_runs(hdd_report *r, const figrun *runs, const size_t *ix, size_t n, int passed, const char *statement,
                       const char *ev)
{
    if (!unstable_check(r, runs, ix, n, statement)) hdd_report_check(r, passed, statement, ev);
}

static int plot_fig(hdd_outset *os, const hdd_actuator_result *res, int fig, int col, const figset *fs,
                    const figrun *fr, hdd_report *r, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = res->nhistory;
    double *x = hdd_mem_malloc(al, n * sizeof(double)), *y = hdd_mem_malloc(al, n * sizeof(double));
    if (!x || !y) {
        hdd_mem_free(al, x);
        hdd_mem_free(al, y);
        return hdd_error_nomem(err);
    }
    for (size_t i = 0; i < n; i++) {
        x[i] = res->history[i * HDD_ACTUATOR_HIST_COLS];
        y[i] = res->history[i * HDD_ACTUATOR_HIST_COLS + (size_t)col];
    }
    const char *what = col == 1 ? "Bearing displacement" : "Head positioning error";
    char title[256], file[64], cap[1024];
    snprintf(title, sizeof title, "Fig. 2.%d (R = %g, #gW#d1#u = %.2f, #gW#d2#u = %.2f, #gz = %.3g, #gy#d2#u = %.2f)",
             fig, fs->R, fs->Omega1, fs->Omega2, fr->zeta, fs->eta2);
    snprintf(file, sizeof file, "ch2/fig2_%02d.png", fig);
    hdd_series s = {x, y, n, NULL, 0};
    hdd_plot_spec spec = {title, "#gt (revolutions)", col == 1 ? "Y#dp#u = y#dp#u/a" : "E#dh#u = (y#dtr#u - y#dh#u)/a",
                          0, 0, 800, 420};
    const char *tmp;
    int rc = hdd_outset_path(os, file, &tmp, err);
    if (!rc) rc = hdd_plot_lines(tmp, &spec, &s, 1, err);
    hdd_mem_free(al, x);
    hdd_mem_free(al, y);
    if (rc) return rc;
    snprintf(cap, sizeof cap,
             "Fig. 2.%d: %s variation with time (R = %g, Omega1 = %.2f, Omega2 = %.2f, zeta = %.3g, eta2 = %.2f%s). "
             "Computed: %s vibration, %.2f impacts per revolution, max |E_h| = %.4g, max |Y_p| = %.4g in the steady "
             "window. Command: hddyn actuator %s",
             fig, what, fs->R, fs->Omega1, fs->Omega2, fr->zeta, fs->eta2,
             fs->successive ? ", successive seeks every 2 revolutions" : ", one seek at tau = 0",
             hdd_actuator_vibration_name(fr->s.vibration_type), fr->s.impacts_per_rev, fr->s.max_abs_Eh,
             fr->s.max_abs_Yp, fr->sets);
    hdd_report_figure(r, file + 0, cap);
    return HDD_OK;
}

/* Conclusions 3 and 5 (K1): a contact mode's frequency (servo: the servo mode, else the bearing
 * mode) rises as one parameter is stepped up through runs lo, mid, hi. The evidence, by fmt
 * (three frequencies, then three impact counts per revolution), states the values. */
static void check_freq_rises(hdd_report *r, const figrun *lo, const figrun *mid, const figrun *hi, int servo,
                             const char *fmt, const char *statement)
{
    const figrun *run[3] = {lo, mid, hi};
    for (int i = 0; i < 3; i++)
        if (run[i]->unstable) {
            char ev[HDD_ERROR_MSG_MAX + 600];
            snprintf(ev, sizeof ev, "not checked: the run %s is unstable: %s", run[i]->sets, run[i]->why);
            hdd_report_check(r, 0, statement, ev);
            return;
        }
    double f[3];
    for (int i = 0; i < 3; i++) f[i] = servo ? run[i]->f_servo_hz : run[i]->f_bearing_hz;
    char ev[768];
    snprintf(ev, sizeof ev, fmt, f[0], f[1], f[2], lo->s.impacts_per_rev, mid->s.impacts_per_rev,
             hi->s.impacts_per_rev);
    hdd_report_check(r, f[0] < f[1] && f[1] < f[2], statement, ev);
}

static void table21(hdd_report *r, const hdd_actuator_params *p)
{
    char v[16][48];
    snprintf(v[0], 48, "%.4f", p->nd.Omega1);
    snprintf(v[1], 48, "%.3f", p->nd.eta1);
    snprintf(v[2], 48, "%.4f", p->nd.zeta);
    snprintf(v[3], 48, "%.3f", p->nd.Omega2);
    snprintf(v[4], 48, "%.3f", p->nd.eta2);
    snprintf(v[5], 48, "%.4f", p->nd.alpha);
    snprintf(v[6], 48, "%.3f, %.3f, %.3f", p->nd.L1, p->nd.L2, p->nd.L3);
    double fb = sqrt(p->dim.k * (1 / p->dim.M + p->dim.l2 * p->dim.l2 / p->dim.J)) / (2 * M_PI);
    snprintf(v[7], 48, "%.1f", fb);
    const char *cells[] = {
        "M", "0.5 kg", "0.5 kg", "", "J", "1e-3 kg m^2", "1e-3 kg m^2", "", "l1", "0.1 m", "0.1 m", "",
        "l2", "0.005 m", "0.005 m", "", "l3", "0.09 m", "0.09 m", "",
        "k", "28.1e6 'KN/m' (typo: N/m)", "28.1e6 N/m", "",
        "Omega1 = sqrt(4 pi^2 k/(M w^2))", "149.93", v[0], "(2.14), w = 2 pi 50 rad/s",
        "c", "370 N s/m", "370 N s/m", "", "eta1 = 2 pi c/(M w)", "14.8", v[1], "(2.20)",
        "zeta = c/(2 sqrt(k M))", "0.05", v[2], "printed rounded",
        "K1", "177e3", "177e3 N/m", "", "Omega2 = sqrt(4 pi^2 K1/(M w^2))", "11.90", v[3], "(2.17)",
        "K2", "141 N s/m", "141 N s/m", "", "eta2 = 2 pi K2/(M w)", "5.64", v[4], "(2.23)",
        "d/a", "0.1", "step = 10 a", "runout = 0.1 x seek step", "R = r/a", "1e-2", "1e-2", "(2.22)",
        "alpha = J/(M l^2), l = l1", "(not printed)", v[5], "(2.25)", "L1, L2, L3", "(not printed)", v[6], "(2.13) etc.",
        "rigid-arm bearing frequency", "1200 Hz (section 3.5)", v[7], "sqrt(k (1/M + l2^2/J)) / 2 pi",
    };
    const char *hdr[] = {"quantity", "printed", "computed", "note"};
    hdd_report_table(r, "Table 2.1: base configuration of the rotary actuator, printed beside computed", 4, hdr,
                     sizeof cells / sizeof cells[0] / 4, cells);
}

int hdd_repro_chapter2(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_report_section(r, "ch2", "Chapter 2: rotary actuator with pivot clearance");
    hdd_report_text(r, "Rigid arm on an elastic, damped pivot bearing with radial clearance, PD servo following a "
                       "seek step of 10 runout amplitudes plus sinusoidal track runout, eqs. (2.1)-(2.35). Solved by "
                       "the exact method: within each contact regime the system is linear, so it is propagated by "
                       "matrix exponentials, and every contact transition is located inside the step. The "
                       "successive-seek figures (2.14-2.31) seek every 2 revolutions (the thesis does not give the "
                       "interval). Metrics are over the last 4 of 10 revolutions.");
    hdd_actuator_params base;
    hdd_actuator_params_default(&base);
    table21(r, &base);
    figrun runs[NSETS];
    hdd_report_subsection(r, "Figures 2.3-2.31");
    int rc = HDD_OK;
    for (size_t i = 0; i < NSETS && !rc; i++) {
        hdd_actuator_plan *plan = NULL;
        hdd_actuator_work *w = NULL;
        rc = run_set(&sets[i], base.nd.zeta, &runs[i], &w, &plan, err);
        if (!rc && runs[i].unstable) {
            hdd_report_text(r, "Fig. 2.%d%s is not drawn: the run (hddyn actuator %s) is unstable: %s", sets[i].fig_yp,
                            sets[i].fig_eh ? " and its E_h companion" : "", runs[i].sets, runs[i].why);
        } else {
            if (!rc && sets[i].fig_yp)
                rc = plot_fig(os, hdd_actuator_work_result(w), sets[i].fig_yp, 1, &sets[i], &runs[i], r, err);
            if (!rc && sets[i].fig_eh)
                rc = plot_fig(os, hdd_actuator_work_result(w), sets[i].fig_eh, 2, &sets[i], &runs[i], r, err);
        }
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(plan);
    }
    if (rc) return rc;
    /* summary table */
    char cell[NSETS][8][96];
    const char *cells[NSETS * 8];
    for (size_t i = 0; i < NSETS; i++) {
        const figset *f = &sets[i];
        if (f->fig_eh) snprintf(cell[i][0], 96, "2.%d, 2.%d", f->fig_yp, f->fig_eh);
        else snprintf(cell[i][0], 96, "2.%d", f->fig_yp);
        snprintf(cell[i][1], 96, "R=%g O1=%.2f z=%.3g O2=%.2f e2=%.2f%s", f->R, f->Omega1, runs[i].zeta, f->Omega2, f->eta2,
                 f->successive ? " seeks" : "");
        if (runs[i].unstable) { /* the reason is in the text above the table */
            snprintf(cell[i][2], 96, "unstable (unbounded)");
            for (int c = 3; c <= 6; c++) snprintf(cell[i][c], 96, "-");
        } else {
            snprintf(cell[i][2], 96, "%s", hdd_actuator_vibration_name(runs[i].s.vibration_type));
            snprintf(cell[i][3], 96, "%.2f", runs[i].s.impacts_per_rev);
            snprintf(cell[i][4], 96, "%.4g", runs[i].s.max_abs_Yp);
            snprintf(cell[i][5], 96, "%.4g", runs[i].s.max_abs_Eh);
            if (isfinite(runs[i].s.eh_amplification))
                snprintf(cell[i][6], 96, "%.4g", runs[i].s.eh_amplification);
            else
                snprintf(cell[i][6], 96, "n/a");
        }
        snprintf(cell[i][7], 96, "%.0f / %.0f", runs[i].f_bearing_hz, runs[i].f_servo_hz);
        for (size_t c = 0; c < 8; c++) cells[i * 8 + c] = cell[i][c];
    }
    const char *hdr[] = {"figures", "parameters", "vibration type", "impacts/rev", "max |Y_p|", "max |E_h|",
                         "E_h amplification", "contact modes (Hz)"};
    hdd_report_table(r, "Computed metrics of every figure (steady window)", 8, hdr, NSETS, cells);

    /* Section 2.4.1: the three kinds of vibration */
    char ev[768];
    int types_ok = runs[0].s.vibration_type == HDD_ACTUATOR_SINUSOIDAL &&
                   runs[1].s.vibration_type == HDD_ACTUATOR_FUNDAMENTAL_IMPACT &&
                   runs[2].s.vibration_type == HDD_ACTUATOR_FUNDAMENTAL_IMPACT &&
                   runs[3].s.vibration_type == HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT;
    snprintf(ev, sizeof ev, "R = 0: %s; R = 1e-4: %s; R = 1e-3: %s; R = 1e-1: %s",
             hdd_actuator_vibration_name(runs[0].s.vibration_type), hdd_actuator_vibration_name(runs[1].s.vibration_type),
             hdd_actuator_vibration_name(runs[2].s.vibration_type), hdd_actuator_vibration_name(runs[3].s.vibration_type));
    check_runs(r, runs, (const size_t[]){0, 1, 2, 3}, 4, types_ok,
                     "Section 2.4.1: R = 0 gives sinusoidal vibration, R = 1e-4 and 1e-3 fundamental impact vibration, "
                     "R = 1e-1 high-frequency impact vibration.",
                     ev);
    /* conclusion 1a */
    snprintf(ev, sizeof ev, "E_h amplification over R = 0: %.4f at R = 1e-4, %.4f at R = 1e-3, %.4f at R = 1e-1",
             runs[1].s.eh_amplification, runs[2].s.eh_amplification, runs[3].s.eh_amplification);
    check_runs(r, runs, (const size_t[]){1, 2, 3}, 3, runs[1].s.eh_amplification <= 1.05 && runs[3].s.eh_amplification > 1.05,
                     "Conclusion 1a: with a small clearance the head positioning error is that of no clearance; with a "
                     "larger clearance it grows.",
                     ev);
    /* conclusion 1b: damping reduces the number of impacts (R = 1e-1, zeta 0.049 / 0.1 / 0.2) */
    snprintf(ev, sizeof ev, "impacts per revolution at R = 1e-1: %.2f (zeta %.3g), %.2f (zeta 0.1), %.2f (zeta 0.2)",
             runs[3].s.impacts_per_rev, runs[3].zeta, runs[4].s.impacts_per_rev, runs[5].s.impacts_per_rev);
    check_runs(r, runs, (const size_t[]){3, 4, 5}, 3, runs[5].s.impacts_per_rev <= runs[4].s.impacts_per_rev &&
                            runs[4].s.impacts_per_rev <= runs[3].s.impacts_per_rev &&
                            runs[5].s.impacts_per_rev < runs[3].s.impacts_per_rev,
                     "Conclusion 1b: pivot bearing damping reduces the number of impacts on the pivot shaft.", ev);
    /* conclusion 2: amplitude falls with the clearance (successive seeks, R = 1e-2 vs 1e-3) */
    snprintf(ev, sizeof ev, "max |Y_p| with successive seeks: %.4g at R = 1e-2, %.4g at R = 1e-3; single seek: %.4g at R = 1e-1, %.4g at R = 1e-3, %.4g at R = 1e-4",
             runs[7].s.max_abs_Yp, runs[8].s.max_abs_Yp, runs[3].s.max_abs_Yp, runs[2].s.max_abs_Yp, runs[1].s.max_abs_Yp);
    check_runs(r, runs, (const size_t[]){1, 2, 3, 7, 8}, 5, runs[8].s.max_abs_Yp < runs[7].s.max_abs_Yp && runs[2].s.max_abs_Yp < runs[3].s.max_abs_Yp &&
                            runs[1].s.max_abs_Yp <= runs[2].s.max_abs_Yp,
                     "Conclusion 2: the vibration amplitude falls as the radial clearance is decreased.", ev);
    /* conclusion 3: frequency rises with bearing stiffness */
    check_freq_rises(r, &runs[9], &runs[7], &runs[10], 0,
                     "contact bearing-mode frequency %.0f Hz (Omega1 104.95), %.0f Hz (149.93), %.0f Hz (224.90); "
                     "impacts/rev %.2f, %.2f, %.2f",
                     "Conclusion 3: the frequency of the arm's response increases with the (bearing) stiffness.");
    /* conclusion 4: damping reduces amplitude (R = 1e-3, successive seeks, zeta 0.049 vs 0.1) */
    snprintf(ev, sizeof ev, "max |Y_p| at R = 1e-3 with successive seeks: %.4g (zeta %.3g), %.4g (zeta 0.1); max |E_h| %.4g, %.4g",
             runs[8].s.max_abs_Yp, runs[8].zeta, runs[11].s.max_abs_Yp, runs[8].s.max_abs_Eh, runs[11].s.max_abs_Eh);
    check_runs(r, runs, (const size_t[]){8, 11}, 2, runs[11].s.max_abs_Yp < runs[8].s.max_abs_Yp,
                     "Conclusion 4: the damping reduces the vibration amplitude.", ev);
    /* conclusion 5: frequency rises with the servo constants */
    check_freq_rises(r, &runs[12], &runs[7], &runs[13], 1,
                     "contact servo-mode natural frequency %.1f / %.1f / %.1f Hz for Omega2 = 8.33 / 11.90 / 15.47; "
                     "impacts per revolution %.2f / %.2f / %.2f",
                     "Conclusion 5 (K1): the frequency of the response goes up as the position gain K1 increases.");
    snprintf(ev, sizeof ev,
             "contact servo-mode natural frequency %.1f / %.1f / %.1f Hz for eta2 = 3.95 / 5.64 / 7.33 (K2 is a "
             "damping term: it barely moves the natural frequency); impacts per revolution %.2f / %.2f / %.2f; "
             "max |Y_p| %.4g / %.4g / %.4g",
             runs[14].f_servo_hz, runs[7].f_servo_hz, runs[15].f_servo_hz, runs[14].s.impacts_per_rev,
             runs[7].s.impacts_per_rev, runs[15].s.impacts_per_rev, runs[14].s.max_abs_Yp, runs[7].s.max_abs_Yp,
             runs[15].s.max_abs_Yp);
    check_runs(r, runs, (const size_t[]){7, 14, 15}, 3, runs[14].s.impacts_per_rev < runs[7].s.impacts_per_rev &&
                            runs[7].s.impacts_per_rev < runs[15].s.impacts_per_rev,
                     "Conclusion 5 (K2): the frequency of the response (here: of the impacts) goes up as the velocity "
                     "gain K2 increases.",
                     ev);
    return HDD_OK;
}
