/* servo_loop.h: the head-positioning servo's sampled loop in the frequency domain (issue 13):
 * the exact PES-rate (Ts) equivalent of the multirate loop of servo.h, its responses, every
 * crossover with its margin, the peak of |S|, the closed-loop poles, and the NRPE predicted from
 * the disturbance spectra (by the discrete Lyapunov equation and by the spectral integral), to
 * set beside the simulated budget. Built on dlti.h; equations in docs/theory.md section 8.
 *
 * The loop (servo.h): pes = y + flutter + noise (+ RRO); v = slow(-pes) at Ts; over each of the
 * m sub-periods Tu = Ts/m: u = loopgain (fast(v) + force), the plant driven through a ZOH with
 * its input delay. Formed exactly at Ts:
 *   - plant at Tu: hdd_dlti_c2d_zoh of the continuous plant with its delay;
 *   - fast part [v; force] -> y at Tu, lifted (hdd_dlti_lift): v held over the m sub-periods,
 *     the force kept as m inputs, one per phase (white per Tu sample, so its PES contribution is
 *     exact, not folded);
 *   - flutter modes discretised at Ts (ZOH, input white with one-sided PSD 1/Hz held per sample:
 *     variance 1/(2 Ts)), sensor noise white at Ts;
 *   - the slow chain closes the loop (hdd_dlti_feedback).
 * The open loop L = slow(z) x lift(fast x loopgain x plant) is exact, alias terms included.
 * For the clearance plant the analysis uses its two linear regimes: in contact (the plant of
 * r = 0, hdd_servo_pivot_linear) and free (hdd_servo_loop_pivot_free_plant): the clearance makes
 * the real plant nonlinear, and each loop describes it only while it stays in that regime.
 */
#ifndef HDDYN_SERVO_LOOP_H
#define HDDYN_SERVO_LOOP_H

#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/dlti.h"
#include "hddyn/servo.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The continuous plant of case icase of the modal family (servo.h): per mode the states (q, q'),
 * q'' + 2 zeta w q' + w^2 q = kp g u, y = sum q; the loop gain of the case is NOT included (it
 * goes into *loopgain, may be NULL). SISO, ts = 0; the caller frees *out. */
int hdd_servo_loop_modal_plant(const hdd_servo_modal *m, size_t icase, hdd_dlti **out, double *loopgain,
                               hdd_error *err);

/* The continuous linear in-contact plant (r = 0) of the pivot with clearance (servo_pivot.h),
 * input the voice-coil force [N], output the head position [m]: hdd_servo_pivot_linear. */
struct hdd_servo_pivot_params; /* servo_pivot.h */
int hdd_servo_loop_pivot_plant(const struct hdd_servo_pivot_params *p, hdd_dlti **out, hdd_error *err);
/* The continuous plant of the pivot's free regime (|y_p| < r: no bearing force), restricted to
 * the states the voice-coil force reaches: the free arm's rigid drift that the force cannot
 * drive (z = x_c (M_f p)_1 - (M_f p)_2, z'' = 0) is removed, n - 2 states (docs/theory.md 7.8). */
int hdd_servo_loop_pivot_free_plant(const struct hdd_servo_pivot_params *p, hdd_dlti **out, hdd_error *err);

/* Default number of intervals of the spectral NRPE cross-check (hdd_servo_loop_opts.nspectral). */
#define HDD_SERVO_LOOP_NSPECTRAL 8192

typedef struct hdd_servo_loop_opts {
    double fmin_hz;         /* first frequency of the response grid; 0 = 10 Hz */
    size_t nfreq;           /* log-spaced points from fmin_hz to the PES Nyquist frequency; 0 = 1000 */
    size_t nspectral;       /* intervals on [0, pi] of the spectral NRPE integral (N + 1 points, at least
                               16); 0 = HDD_SERVO_LOOP_NSPECTRAL */
    int no_spectral;        /* 1: skip the spectral cross-check (nrpe3_spec* are NAN); the Lyapunov
                               prediction is always computed */
    hdd_margin_opts margin; /* crossover search (dlti.h); zeros = defaults */
} hdd_servo_loop_opts;

/* The analysis of one case. Every system is at Ts unless said otherwise; position units are
 * the plant's output unit, the plant input the controller's output unit. */
typedef struct hdd_servo_loop {
    double ts, tu;
    unsigned m;
    double loopgain;
    hdd_dlti *plant_tu;  /* the delayed ZOH plant at Tu, loop gain included */
    hdd_dlti *plant;     /* its exact Ts-rate equivalent through the m-times hold (lifted, held) */
    hdd_dlti *slow;      /* the SLOW blocks in series at Ts (a unit gain if none) */
    hdd_dlti *fast;      /* the FAST blocks in series at Tu (a unit gain if none) */
    hdd_dlti *open_loop; /* L = slow x lift(fast x plant_tu) at Ts (SISO) */
    hdd_dlti *closed;    /* the closed loop at Ts, inputs [r; force phase 0..m-1; noise;
                            flutter 1..K], output pes; v = r - slow(pes) */
    size_t nflutter;
    double w_force, w_noise, w_flutter; /* per-sample input variances of the closed loop's inputs */
    hdd_margins *margins;               /* every crossover of L (dlti.h) */
    int stable;                         /* 1 if every closed-loop pole has |z| < 1 - HDD_DLTI_STABLE_TOL */
    double pole_radius;                 /* the largest |pole| */
    double pole_re, pole_im;            /* that pole */
    /* NRPE 3 sigma predicted per source (index hdd_servo_source; RRO is deterministic: 0) and
     * in total (the sources are independent), in position units, by the Lyapunov equation
     * (SLICOT SB03MD) and by the spectral integral (1/pi) int_0^pi sum_j |H_j|^2 W_j dtheta
     * (trapezoid on nspectral intervals; NAN when opts.no_spectral). Zero when the loop is unstable. */
    double nrpe3_lyap[HDD_SERVO_NSRC], nrpe3_spec[HDD_SERVO_NSRC];
    double nrpe3_lyap_total, nrpe3_spec_total;
    hdd_allocator alloc; /* the allocator its members came from (set by the library; read-only) */
} hdd_servo_loop;

/* Analyses one case: plant_c is the continuous SISO plant (ts = 0, without the loop gain),
 * delay_s its input delay, loopgain the case's gain, c the controller, t the timing (rpm,
 * sectors, multirate; t->multirate must equal c->multirate), d the disturbances (may be NULL:
 * no prediction). An unstable closed loop is not an error: *out is filled with stable = 0 and
 * no prediction. Returns 0, HDD_EINVAL (a bad controller chain or timing), HDD_ENOMEM, or a
 * numerical status (HDD_ESINGULAR, HDD_ELAPACK, HDD_ENUMERIC) with detail in err. */
int hdd_servo_loop_create(const hdd_dlti *plant_c, double delay_s, double loopgain, const hdd_servo_controller *c,
                          const hdd_servo_timing *t, const hdd_servo_dist *d, const hdd_servo_loop_opts *opts,
                          hdd_servo_loop **out, hdd_error *err);
void hdd_servo_loop_free(hdd_servo_loop *l);

/* The predicted NRPE's one-sided power spectral density at n frequencies freq_hz (each in
 * [0, 1 / (2 Ts)]): psd[k] = 2 Ts sum_j |H_j(e^{j 2 pi f_k Ts})|^2 W_j over the closed loop's
 * random inputs j (position units^2 / Hz), so that int_0^{1/(2 Ts)} psd df is the predicted
 * NRPE variance (nrpe3_*_total / 3 squared); psd_src (may be NULL; n x HDD_SERVO_NSRC, row k
 * at psd_src[k HDD_SERVO_NSRC]) receives each source's part. Allocates a workspace; does not
 * modify l. Returns 0, HDD_EINVAL (an unstable loop, a frequency outside the band),
 * HDD_ENOMEM, HDD_ESINGULAR. */
int hdd_servo_loop_nrpe_psd(const hdd_servo_loop *l, const double *freq_hz, size_t n, double *psd, double *psd_src,
                            hdd_error *err);

/* The responses on the log grid of the options: nf points (*nf set), arrays owned by the
 * object (free with hdd_servo_loop_fr_free). plant: the lifted plant; controller: slow(z) x
 * fast(e^{j w Tu}) (the controller's response at the fundamental, no alias); open_loop: the
 * exact L, which for m > 1 also holds the folded terms and so differs from plant x controller
 * near and above Nyquist / m; S = 1 / (1 + L), T = L / (1 + L). */
typedef struct hdd_servo_loop_fr {
    size_t n;
    double *freq_hz;
    double _Complex *plant, *controller, *open_loop, *sens, *comp;
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_servo_loop_fr;

int hdd_servo_loop_freqresp(const hdd_servo_loop *l, const hdd_servo_loop_opts *opts, hdd_servo_loop_fr **out,
                            hdd_error *err);
void hdd_servo_loop_fr_free(hdd_servo_loop_fr *fr);

/* freqresp.csv: freq_hz,plant_mag_db,plant_phase_deg,controller_mag_db,controller_phase_deg,
 * open_loop_mag_db,open_loop_phase_deg,sensitivity_mag_db (phases unwrapped along the grid). */
int hdd_servo_loop_write_freqresp(FILE *f, const hdd_servo_loop_fr *fr, hdd_error *err);

/* crossovers.csv rows of one model (header written when model == first): model,loopgain,kind,
 * freq_hz,mag_db,phase_deg,margin,direction (kind gain: margin = phase margin [deg]; kind phase:
 * margin = gain margin [dB]; direction rising/falling of |L| resp. Im L). */
int hdd_servo_loop_write_crossovers(FILE *f, int header, size_t model, const hdd_servo_loop *l, hdd_error *err);

/* The margin fields of one margins.csv row, as text fields joined by commas (no newline):
 * gain_margin_db,phase_margin_deg,crossover_hz,peak_sensitivity_db. The margins are the
 * summary ones (the smallest |margin| of each kind); crossover_hz is the lowest gain crossover;
 * "nan" where a loop has none of a kind. */
void hdd_servo_loop_margin_fields(const hdd_servo_loop *l, char *buf, size_t len);

/* Plots (PNG or SVG by the path's extension): Bode of plant, controller and open loop; Nyquist
 * of L with the unit circle and -1; |S| and |T|. */
int hdd_servo_loop_plot_bode(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err);
int hdd_servo_loop_plot_nyquist(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err);
int hdd_servo_loop_plot_sensitivity(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err);
/* The margins of every model: phase margin of the first gain crossover and the summary gain
 * margin against the model number. */
int hdd_servo_loop_plot_margins(const char *path, const hdd_servo_loop *const *loops, size_t nloops, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
