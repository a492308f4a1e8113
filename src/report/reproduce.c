/* reproduce.c: `hddyn reproduce`: runs every analysis of the thesis on its built-in default
 * and writes an HTML report, each table beside the published values and each figure
 * regenerated. A part whose analysis is not available is listed as missing, never faked. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hddyn/io.h"
#include "hddyn/report.h"
#include "hddyn/rotor.h"
#include "reproduce_internal.h"

static const double table42_whirl[8] = {19310, 57670, 94930, 129800, 160700, 186300, 205400, 217200};
static const double table42_torsion[8] = {1921, 5705, 9315, 12630, 15540, 17930, 19700, 20800};

int hdd_repro_chapter4(hdd_report *r, hdd_outset *os, hdd_error *err)
{
    hdd_report_section(r, "ch4", "Chapter 4: the eight-disk spindle");
    hdd_report_text(r, "Whirl and torsion chains of eight disk stations on the shaft of Table 4.1, eqs. (4.1)-(4.24), "
                       "modes from LAPACK dsygvd; command: hddyn spindle (defaults).");
    hdd_scenario *sc = NULL;
    hdd_spindle_job *job = NULL;
    int rc = hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, err);
    if (!rc) rc = hdd_spindle_job_create(sc, &job, err);
    if (!rc) rc = hdd_spindle_job_run(job, NULL, err);
    if (!rc) {
        hdd_outset_set_prefix(os, "ch4/");
        rc = hdd_spindle_job_write(job, os, err);
        hdd_outset_set_prefix(os, "");
    }
    if (rc) {
        hdd_spindle_job_free(job);
        hdd_scenario_free(sc);
        return rc;
    }
    const hdd_rotor_modes *mw = hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL);
    const hdd_rotor_modes *mt = hdd_spindle_job_modes(job, HDD_ROTOR_TORSION);
    /* Table 4.1 */
    {
        const char *hdr[] = {"quantity", "value"};
        const char *cells[] = {"shaft diameter D", "0.0635 m", "E", "68.6e9 Pa", "G", "26.5e9 Pa",
                               "L1 (support to disk 1)", "0.032 m", "L2 (disk to disk)", "0.028 m", "disk radius R",
                               "0.105 m", "density", "2710 kg/m^3", "disk thickness", "0.00066 m"};
        hdd_report_table(r, "Table 4.1: details of the disk rotating mechanism (inputs)", 2, hdr, 8, cells);
    }
    /* Table 4.2 beside computed */
    char buf[8][7][32];
    const char *cells[8 * 7];
    double worst = 0;
    for (int k = 0; k < 8; k++) {
        double dw = 100 * (mw->freq_hz[k] / table42_whirl[k] - 1), dt = 100 * (mt->freq_hz[k] / table42_torsion[k] - 1);
        worst = fmax(worst, fmax(fabs(dw), fabs(dt)));
        snprintf(buf[k][0], 32, "%d", k + 1);
        snprintf(buf[k][1], 32, "%.0f", table42_whirl[k]);
        snprintf(buf[k][2], 32, "%.1f", mw->freq_hz[k]);
        snprintf(buf[k][3], 32, "%+.3f", dw);
        snprintf(buf[k][4], 32, "%.0f", table42_torsion[k]);
        snprintf(buf[k][5], 32, "%.2f", mt->freq_hz[k]);
        snprintf(buf[k][6], 32, "%+.3f", dt);
        for (int c = 0; c < 7; c++) cells[k * 7 + c] = buf[k][c];
    }
    const char *hdr[] = {"mode", "whirl printed (Hz)", "whirl computed (Hz)", "diff (%)", "torsion printed (Hz)",
                         "torsion computed (Hz)", "diff (%)"};
    hdd_report_table(r, "Table 4.2: natural frequencies of the flexible rotor, printed beside computed", 7, hdr, 8,
                     cells);
    char ev[512];
    snprintf(ev, sizeof ev, "largest difference %.3f%% (the thesis prints four significant digits)", worst);
    hdd_report_check(r, worst < 0.1, "All 16 frequencies of Table 4.2 are reproduced within 0.1%.", ev);
    /* conclusion 7 */
    double fop = 3000.0 / 60.0, flow = fmin(mw->freq_hz[0], mt->freq_hz[0]);
    snprintf(ev, sizeof ev,
             "lowest critical speed %.1f Hz (first torsion mode) = %.1f x the operating speed of %.0f Hz; margin %.0f%%",
             flow, flow / fop, fop, 100 * (flow - fop) / fop);
    hdd_report_check(r, flow > 1.2 * fop,
                     "Conclusion 7: the critical speeds in whirling and torsion are much higher than the operating "
                     "speed of 50 Hz.",
                     ev);
    hdd_report_subsection(r, "Mode shapes (Figs. 4.4-4.19)");
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < 8; k++) {
            char file[64], cap[200], f[48], ft[48];
            const hdd_rotor_modes *m = c == 0 ? mw : mt;
            snprintf(file, sizeof file, "ch4/mode_%s_%d.png", c == 0 ? "whirl" : "torsion", k + 1);
            hdd_fmt_real_plain(f, sizeof f, m->freq_hz[k], 5);
            hdd_fmt_real_plain(ft, sizeof ft, c == 0 ? table42_whirl[k] : table42_torsion[k], 5);
            snprintf(cap, sizeof cap, "Fig. 4.%d: %s mode shape of the rotor, mode %d (f = %s Hz; thesis %s Hz)",
                     4 + c * 8 + k, c == 0 ? "bending" : "torsion", k + 1, f, ft);
            hdd_report_figure(r, file, cap);
        }
    hdd_report_subsection(r, "Beyond the thesis: response to unbalance and motor torque");
    snprintf(ev, sizeof ev,
             "Modal superposition (eqs. 4.36-4.40) with modal damping 0.01, unbalance 5e-7 kg m on every disk and a "
             "0.01 N m torque fluctuation at station 1; it agrees with a direct complex solve to %.1e (relative). "
             "Amplitudes are 0-to-peak.",
             hdd_spindle_job_modal_direct_diff(job));
    hdd_report_text(r, "%s", ev);
    hdd_report_figure(r, "ch4/response_whirl.png", "Whirl amplitude against running speed");
    hdd_report_figure(r, "ch4/response_torsion.png", "Torsion amplitude against running speed");
    hdd_spindle_job_free(job);
    hdd_scenario_free(sc);
    return HDD_OK;
}

typedef struct stage {
    const char *name;
    int (*run)(hdd_report *r, hdd_outset *os, hdd_error *err);
} stage;

int hdd_reproduce_run(hdd_outset *os, const hdd_reproduce_options *opt, hdd_error *err)
{
    const stage stages[] = {
        {"Chapter 2: actuator with pivot clearance", hdd_repro_chapter2},
        {"Chapter 3: finite-element arm", hdd_repro_chapter3},
        {"Chapter 4: spindle", hdd_repro_chapter4},
        {"Beyond the thesis: the spindle as an FE rotor", hdd_repro_rotor},
        {"Beyond the thesis: the arm updated to Table 3.1", hdd_repro_ema},
        {"Beyond the thesis", hdd_repro_beyond},
        {"Beyond the thesis: the head-positioning servo", hdd_repro_servo},
    };
    const int nst = (int)(sizeof stages / sizeof stages[0]);
    hdd_report *r;
    int rc = hdd_report_create("hddyn: the thesis reproduced", &r, err);
    if (rc) return rc;
    hdd_report_set_quick(r, opt && opt->quick);
    time_t now = time(NULL);
    char when[64];
    strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", gmtime(&now));
    hdd_report_text(r,
                    "Every table and figure of M. B. Khan, Vibration Analysis of Rotary Arm Actuator and Rotor in "
                    "Computer Hard Disk Drive (Concordia University), regenerated by hddyn %s on %s, beside the "
                    "published values where the thesis prints them. The model follows the thesis with its typos "
                    "resolved as docs/theory.md section 0 of the hddyn sources explains; the equations are in "
                    "docs/theory.md.",
                    HDD_VERSION_STRING, when);
    hdd_report_code(r, opt && opt->command_line ? opt->command_line : "hddyn reproduce");
    for (int i = 0; i < nst; i++) {
        if (opt && opt->cancel && *opt->cancel) {
            hdd_report_free(r);
            return hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted; nothing written");
        }
        if (opt && opt->progress) opt->progress(opt->progress_ud, i + 1, nst, stages[i].name);
        rc = stages[i].run(r, os, err);
        if (rc) {
            hdd_report_free(r);
            return rc;
        }
    }
    FILE *f;
    rc = hdd_outset_fopen(os, "index.html", &f, err);
    if (!rc) rc = hdd_report_write(r, f, err);
    hdd_report_free(r);
    return rc;
}
