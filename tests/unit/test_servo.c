/* test_servo.c: the servo's plant discretisation against closed-form responses and the
 * semigroup property of exp(A t), the fractional input delay, controller blocks (transfer
 * function realisation, design maps against the benchmark's published notch coefficients,
 * stability checks), the budget against hand-computed cases, and the simulated NRPE of a
 * linear loop under white noise against the discrete Lyapunov prediction. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "hddyn/servo.h"
#include "support/tag_alloc.h"

/* A one-mode modal table (no perturbations). The arrays are static: the table is not cleared. */
static hdd_servo_modal one_mode(hdd_servo_mode *md, double kp, double delay)
{
    static double zero[HDD_SERVO_MAX_MODES], one = 1;
    hdd_servo_modal m = {1, md, kp, delay, 1, 1, 1, zero, zero, zero, 1, &one, {0}};
    return m;
}

/* Closed-form response of q'' + 2 z w q' + w^2 q = b (constant), zero initial state, at t >= 0. */
static double step_closed(double f, double z, double b, double t)
{
    if (t <= 0) return 0;
    double w = 2 * M_PI * f;
    if (w == 0) return 0.5 * b * t * t;
    double wd = w * sqrt(1 - z * z);
    return b / (w * w) * (1 - exp(-z * w * t) * (cos(wd * t) + z * w / wd * sin(wd * t)));
}

static void test_dplant_step_closed_form(void **state)
{
    (void)state;
    /* the benchmark's rigid-body mode and a resonance, with the benchmark's 10 us delay at Tu = Ts/2 */
    const double kp = 3.744882e9, tu = 60.0 / (7200.0 * 220.0) / 2;
    const double modes[3][3] = {{90, 0.5, 1}, {4100, 0.02, -1}, {0, 0, 1}};
    const double delays[4] = {0, 10e-6, 0.3 * tu, 2.7 * tu};
    for (int im = 0; im < 3; im++)
        for (int id = 0; id < 4; id++) {
            hdd_servo_mode md = {modes[im][0], modes[im][1], modes[im][2]};
            hdd_servo_modal m = one_mode(&md, kp, delays[id]);
            hdd_servo_dplant *dp = NULL;
            assert_int_equal(hdd_servo_dplant_create(&m, 0, tu, &dp, NULL), HDD_OK);
            assert_int_equal(dp->delay_int, (size_t)floor(delays[id] / tu + 1e-12));
            /* unit step at k = 0: u[k] = 1 for k >= 0, held; the plant sees it from t = Td */
            double x0 = 0, x1 = 0, hist[32] = {0};
            double maxerr = 0, scale = 0;
            for (int k = 0; k < 400; k++) {
                /* hist[j] = u[k - j] */
                for (int j = 31; j > 0; j--) hist[j] = hist[j - 1];
                hist[0] = 1;
                double u1 = hist[dp->delay_int], u0 = hist[dp->delay_int + 1];
                double a = x0, b = x1;
                x0 = dp->phi[0] * a + dp->phi[2] * b + dp->g1[0] * u0 + dp->g0[0] * u1;
                x1 = dp->phi[1] * a + dp->phi[3] * b + dp->g1[1] * u0 + dp->g0[1] * u1;
                double ref = step_closed(md.freq_hz, md.zeta, kp * md.gain, (k + 1) * tu - delays[id]);
                maxerr = fmax(maxerr, fabs(x0 - ref));
                scale = fmax(scale, fabs(ref));
            }
            if (!(maxerr <= 1e-11 * scale)) print_message("mode %d delay %d: err %g scale %g\n", im, id, maxerr, scale);
            assert_true(maxerr <= 1e-11 * scale);
            hdd_servo_dplant_free(dp);
        }
}

static void test_dplant_semigroup(void **state)
{
    (void)state;
    hdd_servo_mode md = {12300, 0.02, -1};
    hdd_servo_modal m = one_mode(&md, 1e9, 0);
    const double t = 1.3e-5, s = 2.9e-5;
    hdd_servo_dplant *a = NULL, *b = NULL, *ab = NULL;
    assert_int_equal(hdd_servo_dplant_create(&m, 0, t, &a, NULL), HDD_OK);
    assert_int_equal(hdd_servo_dplant_create(&m, 0, s, &b, NULL), HDD_OK);
    assert_int_equal(hdd_servo_dplant_create(&m, 0, t + s, &ab, NULL), HDD_OK);
    /* exp(A (t + s)) = exp(A t) exp(A s), and G(t + s) = exp(A s) G(t) + G(s) */
    for (int r = 0; r < 2; r++) {
        for (int c = 0; c < 2; c++) {
            double p = a->phi[r] * b->phi[2 * c] + a->phi[r + 2] * b->phi[2 * c + 1];
            /* entries scale as w^(r - c): compare against that scale */
            double sc = pow(2 * M_PI * md.freq_hz, (double)r - (double)c);
            assert_true(fabs(p - ab->phi[r + 2 * c]) < 1e-13 * sc);
        }
        double g = b->phi[r] * a->g0[0] + b->phi[r + 2] * a->g0[1] + b->g0[r];
        assert_true(fabs(g - ab->g0[r]) < 1e-12 * fabs(ab->g0[r]) + 1e-300);
    }
    hdd_servo_dplant_free(a);
    hdd_servo_dplant_free(b);
    hdd_servo_dplant_free(ab);
}

/* A fine-step reference: RK4 with 2000 steps per period and the input switching exactly at Td. */
static void test_fractional_delay_fine_reference(void **state)
{
    (void)state;
    hdd_servo_mode md = {4100, 0.02, -1};
    const double kp = 3.744882e9, tu = 1.893939e-5, td = 10e-6;
    hdd_servo_modal m = one_mode(&md, kp, td);
    hdd_servo_dplant *dp = NULL;
    assert_int_equal(hdd_servo_dplant_create(&m, 0, tu, &dp, NULL), HDD_OK);
    /* input sequence u[k] = sin(0.7 k) + 0.3 (k % 3) */
    double u[64], x0 = 0, x1 = 0, r0 = 0, r1 = 0, w = 2 * M_PI * md.freq_hz, bb = kp * md.gain;
    for (int k = 0; k < 64; k++) u[k] = sin(0.7 * k) + 0.3 * (k % 3);
    double maxerr = 0, scale = 0;
    for (int k = 0; k < 60; k++) {
        double u1 = u[k], u0 = k > 0 ? u[k - 1] : 0;
        double a = x0, b = x1;
        x0 = dp->phi[0] * a + dp->phi[2] * b + dp->g1[0] * u0 + dp->g0[0] * u1;
        x1 = dp->phi[1] * a + dp->phi[3] * b + dp->g1[1] * u0 + dp->g0[1] * u1;
        /* reference: [k tu, k tu + tau) input u0, then u1 */
        double tau = td;
        for (int part = 0; part < 2; part++) {
            double len = part ? tu - tau : tau, uin = part ? u1 : u0;
            int ns = 2000;
            double h = len / ns;
            for (int i = 0; i < ns; i++) {
#define F0(q, v) (v)
#define F1(q, v) (bb * uin - 2 * md.zeta * w * (v)-w * w * (q))
                double k1q = F0(r0, r1), k1v = F1(r0, r1);
                double k2q = F0(r0 + h / 2 * k1q, r1 + h / 2 * k1v), k2v = F1(r0 + h / 2 * k1q, r1 + h / 2 * k1v);
                double k3q = F0(r0 + h / 2 * k2q, r1 + h / 2 * k2v), k3v = F1(r0 + h / 2 * k2q, r1 + h / 2 * k2v);
                double k4q = F0(r0 + h * k3q, r1 + h * k3v), k4v = F1(r0 + h * k3q, r1 + h * k3v);
                r0 += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
                r1 += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
#undef F0
#undef F1
            }
        }
        maxerr = fmax(maxerr, fabs(x0 - r0));
        scale = fmax(scale, fabs(r0));
    }
    assert_true(maxerr < 1e-9 * scale);
    hdd_servo_dplant_free(dp);
}

static void test_delay_limit(void **state)
{
    (void)state;
    hdd_servo_mode md = {90, 0.5, 1};
    hdd_servo_modal m = one_mode(&md, 1, (HDD_SERVO_MAX_DELAY_PERIODS + 1.5) * 1e-5);
    hdd_servo_dplant *dp = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_dplant_create(&m, 0, 1e-5, &dp, &e), HDD_EINVAL);
    assert_null(dp);
    assert_non_null(strstr(e.msg, "whole input periods"));
}

static void test_family_order(void **state)
{
    (void)state;
    /* the benchmark's 5 dF rows x 2 dG rows x 3 loop gains, evperf order */
    hdd_servo_mode md[2] = {{90, 0.5, 1}, {4100, 0.02, -1}};
    double dF[10] = {0, 0, 0, .15, 0, -.15, 0, .15, 0, -.15}, dZ[2] = {0, 0}, dG[4] = {0, 0, 0, -2};
    double lg[3] = {1, 1.1, 0.9};
    hdd_servo_modal m = {2, md, 1, 0, 5, 1, 2, dF, dZ, dG, 3, lg, {0}};
    assert_int_equal(hdd_servo_family_size(&m), 30);
    for (size_t c = 0; c < 30; c++) {
        hdd_servo_case cs;
        hdd_servo_mode p[2];
        assert_int_equal(hdd_servo_family_case(&m, c, &cs, p), HDD_OK);
        assert_int_equal(c, 10 * cs.igain + cs.model - 1);
        assert_int_equal(cs.iF, (cs.model - 1) / 2);
        assert_int_equal(cs.iG, (cs.model - 1) % 2);
        assert_true(cs.loopgain == lg[cs.igain]);
        assert_true(fabs(p[1].freq_hz - 4100 * (1 + dF[2 * cs.iF + 1])) < 1e-9);
    }
    assert_int_equal(hdd_servo_family_case(&m, 30, NULL, NULL), HDD_EINVAL);
}

static void test_tf_realisation(void **state)
{
    (void)state;
    hdd_servo_controller c = {.multirate = 2};
    const double num[3] = {72 / 1665., -141.95 / 1665., 70 / 1665.}, den[3] = {1, -1, 0};
    assert_int_equal(hdd_servo_controller_add_tf(&c, "pid", HDD_SERVO_SLOW, num, 3, den, 3, NULL), HDD_OK);
    const hdd_servo_block *b = &c.blocks[0];
    /* the state-space realisation gives the same response as the polynomials */
    hdd_servo_block ss = *b;
    ss.nnum = ss.nden = 0;
    for (double th = 0.01; th < M_PI; th += 0.1) {
        double r1, i1, r2, i2;
        hdd_servo_block_freqresp(b, th, &r1, &i1);
        hdd_servo_block_freqresp(&ss, th, &r2, &i2);
        assert_true(hypot(r1 - r2, i1 - i2) < 1e-12 * hypot(r1, i1));
    }
    /* Nyquist gain 0.0853 A/track (facts: 72 + 141.95 + 70 over 1665 / 2) */
    double re, im;
    hdd_servo_block_freqresp(b, M_PI, &re, &im);
    assert_true(fabs(hypot(re, im) - (72 + 141.95 + 70) / 1665. / 2) < 1e-12);
    /* the integrator's pole at 1 is marginal: allowed only when asked */
    assert_int_equal(hdd_servo_controller_validate(&c, 1, NULL), HDD_OK);
    assert_int_equal(hdd_servo_controller_validate(&c, 0, NULL), HDD_EUNSTABLE);
    /* an unstable block */
    const double un[1] = {1}, ud[2] = {1, -1.2};
    assert_int_equal(hdd_servo_controller_add_tf(&c, "bad", HDD_SERVO_FAST, un, 1, ud, 2, NULL), HDD_OK);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_controller_validate(&c, 1, &e), HDD_EUNSTABLE);
    assert_non_null(strstr(e.msg, "bad"));
    /* slow after fast */
    assert_int_equal(hdd_servo_controller_add_tf(&c, "late", HDD_SERVO_SLOW, un, 1, un, 1, NULL), HDD_OK);
    c.blocks[1].A[0] = 0.5; /* make "bad" stable so the order check is what fails */
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_controller_validate(&c, 1, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "late"));
    hdd_servo_controller_clear(&c);
}

static void test_notch_matches_benchmark(void **state)
{
    (void)state;
    /* The benchmark's notches at Ts/2: poles and zeros mapped back with s = ln(z)/T give these
     * damping ratios (3 digits); the published denominators are rounded to 4 digits. */
    const double T = 60.0 / (7200.0 * 220.0) / 2;
    const double tab[4][6] = {{4103, 0.206, 0.065, 1, -1.606, 0.8177},
                              {5002, 0.136, 0.0136, 1, -1.533, 0.8506},
                              {8200, 0.362, 0.0362, 1, -0.8627, 0.4936},
                              {12300, 0.303, 0.0303, 1, -0.2247, 0.4117}};
    for (int i = 0; i < 4; i++) {
        double num[3], den[3];
        assert_int_equal(hdd_servo_design_notch(tab[i][0], 20 * log10(tab[i][2] / tab[i][1]), tab[i][1], T, num,
                                                den, NULL),
                         HDD_OK);
        for (int k = 0; k < 3; k++) assert_true(fabs(den[k] - tab[i][3 + k]) < 5e-4);
        assert_true(fabs((num[0] + num[1] + num[2]) / (den[0] + den[1] + den[2]) - 1) < 1e-12);
        /* depth at the notch frequency: |N/D| at w = 2 pi f is close to the continuous depth */
        hdd_servo_controller c = {.multirate = 1};
        assert_int_equal(hdd_servo_controller_add_tf(&c, "n", HDD_SERVO_FAST, num, 3, den, 3, NULL), HDD_OK);
        double re, im;
        hdd_servo_block_freqresp(&c.blocks[0], 2 * M_PI * tab[i][0] * T, &re, &im);
        assert_true(fabs(20 * log10(hypot(re, im)) - 20 * log10(tab[i][2] / tab[i][1])) < 1.0);
        hdd_servo_controller_clear(&c);
    }
    double n3[3], d3[3];
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_design_notch(30000, -20, 0.1, T, n3, d3, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "Nyquist"));
}

static void test_pid_tustin(void **state)
{
    (void)state;
    /* Tustin maps s = i w to z = e^{i theta} with w = (2/T) tan(theta/2): the discrete response at theta
     * equals the continuous one at that warped frequency */
    const double T = 3.7878e-5, kp = 0.2, ki = 300, kd = 1e-4, fd = 4000;
    double num[3], den[3];
    assert_int_equal(hdd_servo_design_pid(kp, ki, kd, fd, T, num, den, NULL), HDD_OK);
    hdd_servo_controller c = {.multirate = 1};
    assert_int_equal(hdd_servo_controller_add_tf(&c, "pid", HDD_SERVO_SLOW, num, 3, den, 3, NULL), HDD_OK);
    for (double th = 0.05; th < 3; th += 0.3) {
        double w = 2 / T * tan(th / 2), wd = 2 * M_PI * fd;
        /* C(iw) = kp + ki/(iw) + kd iw/(1 + iw/wd) */
        double dr = 1, di = w / wd, nr = 0, ni = kd * w;
        double cr = kp + (nr * dr + ni * di) / (dr * dr + di * di), ci = -ki / w + (ni * dr - nr * di) / (dr * dr + di * di);
        double re, im;
        hdd_servo_block_freqresp(&c.blocks[0], th, &re, &im);
        assert_true(hypot(re - cr, im - ci) < 1e-10 * hypot(cr, ci));
    }
    hdd_servo_controller_clear(&c);
}

static void test_budget_hand_cases(void **state)
{
    (void)state;
    enum { S = 11, R = 40 };
    double pes[S * R + 7], rpe[S];
    /* a pure sector-periodic signal after a 7-sample transient: NRPE 0, RPE p-p = its p-p */
    double sig[S];
    for (int k = 0; k < S; k++) sig[k] = sin(0.9 * k) + 0.1 * k;
    for (int i = 0; i < 7; i++) pes[i] = 1e6;
    for (int i = 0; i < S * R; i++) pes[7 + i] = sig[i % S];
    hdd_servo_budget b;
    assert_int_equal(hdd_servo_budget_compute(pes, S * R + 7, S, 7, rpe, &b, NULL), HDD_OK);
    double mn = 1e9, mx = -1e9;
    for (int k = 0; k < S; k++) {
        mn = fmin(mn, sig[k]);
        mx = fmax(mx, sig[k]);
        assert_true(fabs(rpe[k] - sig[k]) < 1e-14);
    }
    assert_true(b.nrpe_3sigma < 1e-14);
    assert_true(fabs(b.rpe_pp - (mx - mn)) < 1e-14);
    assert_true(fabs(b.tpe_pp - (mx - mn)) < 1e-14);
    assert_int_equal(b.revolutions, R);
    /* two revolutions of +a / -a in one sector: variance 2 a^2, others 0 */
    double two[2 * S];
    memset(two, 0, sizeof two);
    two[3] = 0.5;
    two[S + 3] = -0.5;
    assert_int_equal(hdd_servo_budget_compute(two, 2 * S, S, 0, NULL, &b, NULL), HDD_OK);
    assert_true(fabs(b.nrpe_3sigma - 3 * sqrt(0.5 / S)) < 1e-15);
    assert_true(fabs(b.rpe_pp) < 1e-15);
    assert_true(fabs(b.tpe_pp - 1) < 1e-15);
    /* white noise of sigma 0.7: NRPE 3 sigma within the sampling error (2e5 samples: ~0.2%) */
    size_t n = 220 * 1000;
    double *z = malloc(n * sizeof(double));
    hdd_servo_normals(12345, 7, z, n);
    for (size_t i = 0; i < n; i++) z[i] *= 0.7;
    assert_int_equal(hdd_servo_budget_compute(z, n, 220, 0, NULL, &b, NULL), HDD_OK);
    assert_true(fabs(b.nrpe_3sigma / 2.1 - 1) < 0.01);
    assert_true(fabs(b.pes_3sigma / 2.1 - 1) < 0.01);
    free(z);
    /* too short */
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_budget_compute(pes, S + 3, S, 0, NULL, &b, &e), HDD_EINVAL);
}

static void test_normals(void **state)
{
    (void)state;
    size_t n = 400001;
    double *z = malloc(n * sizeof(double)), *z2 = malloc(n * sizeof(double));
    hdd_servo_normals(1, 0, z, n);
    hdd_servo_normals(1, 0, z2, 1001);
    double m = 0, v = 0, c = 0;
    for (size_t i = 0; i < n; i++) m += z[i];
    m /= (double)n;
    for (size_t i = 0; i < n; i++) v += (z[i] - m) * (z[i] - m);
    v /= (double)(n - 1);
    for (size_t i = 0; i + 1 < n; i++) c += z[i] * z[i + 1];
    c /= (double)(n - 1);
    /* 5 standard errors of the mean, variance, lag-1 correlation */
    assert_true(fabs(m) < 5 / sqrt((double)n));
    assert_true(fabs(v - 1) < 5 * sqrt(2.0 / (double)n));
    assert_true(fabs(c) < 5 / sqrt((double)n));
    /* a prefix is the same numbers */
    assert_memory_equal(z, z2, 1001 * sizeof(double));
    free(z);
    free(z2);
}


/* n x n products for the Lyapunov test (column-major) */
static void matmul(size_t n, const double *A, const double *B, double *C)
{
    for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++) {
            double v = 0;
            for (size_t k = 0; k < n; k++) v += A[i + k * n] * B[k + j * n];
            C[i + j * n] = v;
        }
}

/* A linear loop under white sensor noise and white force: the simulated NRPE 3 sigma of a long run
 * against the stationary variance from the discrete Lyapunov equation P = M P M^T + Q of the
 * closed loop, built here by hand from the discrete plant and the controller's state space. */
static void test_nrpe_against_lyapunov(void **state)
{
    (void)state;
    const double ts = 60.0 / (7200.0 * 220.0), kp = 3.744882e9, sig_n = 0.015, asd_f = 3e-6;
    hdd_servo_mode md = {90, 0.5, 1};
    hdd_servo_modal m = one_mode(&md, kp, 0.4 * ts); /* fractional delay: one history state */
    hdd_servo_plant p = {&hdd_servo_modal_ops, m, HDD_SERVO_UNIT_TRACK, NULL, 1};
    hdd_servo_controller c = {.multirate = 1};
    const double num[3] = {72 / 1665., -141.95 / 1665., 70 / 1665.}, den[3] = {1, -1, 0};
    assert_int_equal(hdd_servo_controller_add_tf(&c, "pid", HDD_SERVO_SLOW, num, 3, den, 3, NULL), HDD_OK);
    hdd_servo_timing t = {7200, 220, 1, 2000, 0.01};
    hdd_servo_dist d;
    memset(&d, 0, sizeof d);
    d.noise_sigma = sig_n;
    d.noise_seed = 11;
    d.force_asd = asd_f;
    d.force_seed = 12;
    hdd_servo_dseq *seq = NULL;
    hdd_servo_sim *sim = NULL;
    assert_int_equal(hdd_servo_dseq_create(&d, &t, &seq, NULL), HDD_OK);
    assert_int_equal(hdd_servo_sim_create(&p, 0, &c, &t, &sim, NULL), HDD_OK);
    double *pes = malloc(seq->n * sizeof(double));
    assert_int_equal(hdd_servo_sim_run(sim, seq, (1u << HDD_SERVO_NSRC) - 1, pes, NULL, NULL, NULL), HDD_OK);
    hdd_servo_budget b;
    size_t skip = (size_t)ceil(0.01 / ts);
    assert_int_equal(hdd_servo_budget_compute(pes, seq->n, 220, skip, NULL, &b, NULL), HDD_OK);

    /* closed loop z = (q, q', h = u[k-1], xc1, xc2) */
    hdd_servo_dplant *dp = NULL;
    assert_int_equal(hdd_servo_dplant_create(&m, 0, ts, &dp, NULL), HDD_OK);
    const hdd_servo_block *bl = &c.blocks[0];
    enum { N = 5 };
    double M[N * N] = {0}, Bn[N], Bf[N];
    /* e = -(q + n); u = Cc xc + Dc e + f */
    double Dc = bl->D;
    double Cp[N] = {1, 0, 0, 0, 0};
    double uz[N] = {-Dc, 0, 0, bl->C[0], bl->C[1]}; /* u as a function of z (noise and force apart) */
    for (int r = 0; r < 2; r++) {
        for (int j = 0; j < N; j++) M[r + j * N] = dp->g0[r] * uz[j];
        M[r + 0 * N] += dp->phi[r];
        M[r + 1 * N] += dp->phi[r + 2];
        M[r + 2 * N] += dp->g1[r];
        Bn[r] = -dp->g0[r] * Dc;
        Bf[r] = dp->g0[r];
    }
    for (int j = 0; j < N; j++) M[2 + j * N] = uz[j];
    Bn[2] = -Dc;
    Bf[2] = 1;
    for (int r = 0; r < 2; r++) {
        for (int j = 0; j < 2; j++) M[3 + r + (3 + j) * N] = bl->A[r + j * 2];
        M[3 + r + 0 * N] = -bl->B[r];
        Bn[3 + r] = -bl->B[r];
        Bf[3 + r] = 0;
    }
    double sf2 = asd_f * asd_f / (2 * ts), Q[N * N], P[N * N], Ak[N * N], T1[N * N], T2[N * N], At[N * N];
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) Q[i + j * N] = Bn[i] * Bn[j] * sig_n * sig_n + Bf[i] * Bf[j] * sf2;
    /* doubling: P_{k+1} = P_k + A_k P_k A_k^T, A_{k+1} = A_k^2 */
    memcpy(P, Q, sizeof P);
    memcpy(Ak, M, sizeof Ak);
    for (int it = 0; it < 40; it++) {
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++) At[i + j * N] = Ak[j + i * N];
        matmul(N, Ak, P, T1);
        matmul(N, T1, At, T2);
        for (int i = 0; i < N * N; i++) P[i] += T2[i];
        matmul(N, Ak, Ak, T1);
        memcpy(Ak, T1, sizeof Ak);
    }
    /* the residual of the Lyapunov equation */
    double MT[N * N], res = 0, pn = 0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) MT[i + j * N] = M[j + i * N];
    matmul(N, M, P, T1);
    matmul(N, T1, MT, T2);
    for (int i = 0; i < N * N; i++) {
        res = fmax(res, fabs(T2[i] + Q[i] - P[i]));
        pn = fmax(pn, fabs(P[i]));
    }
    assert_true(res < 1e-10 * pn);
    (void)Cp;
    /* pes = q + n, and q[k] does not depend on n[k] */
    double pred = 3 * sqrt(P[0] + sig_n * sig_n);
    print_message("NRPE 3 sigma: simulated %.6g, Lyapunov %.6g track (ratio %.4f)\n", b.nrpe_3sigma, pred,
                  b.nrpe_3sigma / pred);
    assert_true(fabs(b.nrpe_3sigma / pred - 1) < 0.03);
    /* the closed-loop poles of the simulation's own transition matrix equal the eigenvalues of M:
     * compare the spectral radius */
    double re[8], im[8], rho;
    assert_int_equal(hdd_servo_sim_nstate(sim), N);
    assert_int_equal(hdd_servo_sim_poles(sim, re, im, &rho, NULL), HDD_OK);
    double Mc[N * N], wr[N], wi[N];
    memcpy(Mc, M, sizeof Mc);
    assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', N, Mc, N, wr, wi, NULL, 1, NULL, 1), 0);
    /* every pole of the simulation's matrix is an eigenvalue of the hand-built M */
    for (int i = 0; i < N; i++) {
        double best = 1e300;
        for (int j = 0; j < N; j++) best = fmin(best, hypot(re[i] - wr[j], im[i] - wi[j]));
        assert_true(best < 1e-9);
    }
    assert_true(rho < 1);
    free(pes);
    hdd_servo_sim_free(sim);
    hdd_servo_dseq_free(seq);
    hdd_servo_dplant_free(dp);
    hdd_servo_controller_clear(&c);
}

/* The time loop allocates nothing: a multirate loop with a fractional delay, slow and fast blocks and
 * every disturbance. The controller, disturbances and simulation are made under the checking
 * allocator A; the run gets a context of another, B: neither may make a block during it. */
static void test_sim_no_alloc(void **state)
{
    (void)state;
    hdd_servo_mode md[2] = {{90, 0.5, 1}, {4100, 0.02, -1}};
    static double zero[2], one = 1;
    hdd_servo_modal m = {2, md, 3.744882e9, 10e-6, 1, 1, 1, zero, zero, zero, 1, &one, {0}};
    hdd_servo_plant p = {&hdd_servo_modal_ops, m, HDD_SERVO_UNIT_TRACK, NULL, 1};
    hdd_servo_controller c = {.multirate = 2};
    tag_three al;
    tag_three_init(&al);
    const double num[3] = {72 / 1665., -141.95 / 1665., 70 / 1665.}, den[3] = {1, -1, 0};
    double nn[3], nd[3];
    assert_int_equal(hdd_servo_controller_add_tf(&c, "pid", HDD_SERVO_SLOW, num, 3, den, 3, &al.ea), HDD_OK);
    assert_int_equal(hdd_servo_design_notch(4100, -20, 0.2, 60.0 / (7200 * 220) / 2, nn, nd, NULL), HDD_OK);
    assert_int_equal(hdd_servo_controller_add_tf(&c, "notch", HDD_SERVO_FAST, nn, 3, nd, 3, &al.ea), HDD_OK);
    hdd_servo_timing t = {7200, 220, 2, 5, 0.001};
    hdd_servo_flutter_mode fm = {900, 0.01, 1e-3};
    double order = 1, amp = 0.1, ph = 0.3;
    hdd_servo_dist d = {1, &order, &amp, &ph, NULL, 1e-6, 0, 0, NULL, NULL, 1, 1, &fm, 3, 0.01, 2, {0}};
    hdd_servo_dseq *seq = NULL;
    hdd_servo_sim *sim = NULL;
    assert_int_equal(hdd_servo_dseq_create(&d, &t, &seq, &al.ea), HDD_OK);
    assert_int_equal(hdd_servo_sim_create(&p, 0, &c, &t, &sim, &al.ea), HDD_OK);
    assert_true(atomic_load(&al.A.nalloc) > 0);
    double *pes = malloc(seq->n * sizeof(double)), *u = malloc(seq->nu * sizeof(double)),
           *y = malloc(seq->n * sizeof(double));
    const long made = atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc);
    int rc = hdd_servo_sim_run(sim, seq, (1u << HDD_SERVO_NSRC) - 1, pes, u, y, &al.eb);
    assert_int_equal(rc, HDD_OK);
    assert_int_equal(atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc), made);
    assert_int_equal(atomic_load(&al.B.nalloc) + atomic_load(&al.B.nrealloc), 0);
    /* two runs from zero state give the same PES */
    double *pes2 = malloc(seq->n * sizeof(double));
    assert_int_equal(hdd_servo_sim_run(sim, seq, (1u << HDD_SERVO_NSRC) - 1, pes2, NULL, NULL, NULL), HDD_OK);
    assert_memory_equal(pes, pes2, seq->n * sizeof(double));
    /* superposition: the sum of the one-source runs is the all-source run */
    double *acc = calloc(seq->n, sizeof(double));
    for (int k = 0; k < HDD_SERVO_NSRC; k++) {
        assert_int_equal(hdd_servo_sim_run(sim, seq, 1u << k, pes2, NULL, NULL, NULL), HDD_OK);
        for (size_t i = 0; i < seq->n; i++) acc[i] += pes2[i];
    }
    double dm = 0, pm = 0;
    for (size_t i = 0; i < seq->n; i++) {
        dm = fmax(dm, fabs(acc[i] - pes[i]));
        pm = fmax(pm, fabs(pes[i]));
    }
    assert_true(dm < 1e-12 * pm);
    free(pes), free(pes2), free(acc), free(u), free(y);
    hdd_servo_sim_free(sim);
    hdd_servo_dseq_free(seq);
    hdd_servo_controller_clear(&c);
    assert_int_equal(atomic_load(&al.A.live), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dplant_step_closed_form),
        cmocka_unit_test(test_dplant_semigroup),
        cmocka_unit_test(test_fractional_delay_fine_reference),
        cmocka_unit_test(test_delay_limit),
        cmocka_unit_test(test_family_order),
        cmocka_unit_test(test_tf_realisation),
        cmocka_unit_test(test_notch_matches_benchmark),
        cmocka_unit_test(test_pid_tustin),
        cmocka_unit_test(test_budget_hand_cases),
        cmocka_unit_test(test_normals),
        cmocka_unit_test(test_nrpe_against_lyapunov),
        cmocka_unit_test(test_sim_no_alloc),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
