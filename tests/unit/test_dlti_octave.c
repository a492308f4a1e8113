/* test_dlti_octave.c: the peer check of the discrete-LTI module on the IEEJ/NSS HDD benchmark's
 * multirate track-following loop (Ver. 3.1, 2007: v1 plant of 7 modes with the 10 us input
 * delay, 10 perturbed models x 3 loop gains; PID at Ts, four notches at Tu = Ts/2).
 *
 * Here the loop is built with hddyn's dlti functions: the modal plant discretised with its
 * fractional delay (hdd_dlti_c2d_zoh), the notches in series at Tu, the hold-2 / decimate-2
 * lifting (hdd_dlti_lift), the PID in series at Ts, then hdd_dlti_freqresp and
 * hdd_dlti_margins. GNU Octave (tests/peer/ieej_loop.m, control package) computes the same loop
 * independently: per-mode expm for the delay, the alias sum for the multirate connection, a
 * dense grid with fzero for the crossovers. Agreement required (issue 13): 1e-6 relative in
 * L, 0.01 deg in every phase margin and 0.01 dB in every gain margin, with the same crossovers.
 * Skips (cmocka skip) when octave or its control package is absent. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/dlti.h"
#include "support/peer.h"

static const double f0[7] = {90, 4100, 8200, 12300, 16400, 3000, 5000};
static const double z0[7] = {0.5, 0.02, 0.02, 0.02, 0.02, 0.005, 0.001};
static const double g0[7] = {1, -1, 1, -1, 1, 0.01, 0.03};
static const double dF[5][7] = {{0, 0, 0, 0, 0, 0, 0},
                                {0, 15, 15, 10, 10, 5, 5},
                                {0, -15, -15, -10, -10, -5, -5},
                                {0, 15, -15, -10, 10, 5, 5},
                                {0, -15, 15, 10, -10, -5, -5}};
static const double dG[2][7] = {{0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, -200, -200}};
static const double loopgain[3] = {1.0, 1.1, 0.9};
static const double notch[4][2][3] = {{{0.935, -1.6006265, 0.8773105}, {1, -1.606, 0.8177}},
                                      {{0.7434, -0.8051765, 0.6927001}, {1, -0.8627, 0.4936}},
                                      {{0.6945, -0.1429489, 0.6354675}, {1, -0.2247, 0.4117}},
                                      {{0.9308, -1.5290252, 0.9158141}, {1, -1.533, 0.8506}}};

/* the open loop of case `model` (1..30, evperf.m order) at the PES rate; fast_out / pid_out (may
 * be NULL) receive the Tu-rate chain (notches and delayed plant) and the PID */
static hdd_dlti *ieej_loop_parts(int model, hdd_dlti **fast_out, hdd_dlti **pid_out)
{
    const double Kp = 0.9512 / (1e-3 * 0.254e-6), Ts = 60.0 / (7200 * 220), Tu = Ts / 2, Td = 10e-6;
    int gi = (model - 1) / 10, mi = (model - 1) % 10, kk = mi / 2, gg = mi % 2;
    hdd_dlti *pc, *pd, *nf = NULL, *t, *fast, *lift, *pid, *l;
    assert_int_equal(hdd_dlti_create(14, 1, 1, 0.0, &pc, NULL), 0);
    for (size_t i = 0; i < 7; i++) {
        double w = 2 * M_PI * f0[i] * (1 + dF[kk][i] / 100), z = z0[i], g = g0[i] * (1 + dG[gg][i] / 100);
        size_t a = 2 * i;
        pc->A[a + 14 * (a + 1)] = 1;
        pc->A[a + 1 + 14 * a] = -w * w;
        pc->A[a + 1 + 14 * (a + 1)] = -2 * z * w;
        pc->B[a + 1] = Kp * g * loopgain[gi];
        pc->C[a] = 1;
    }
    assert_int_equal(hdd_dlti_c2d_zoh(pc, Tu, Td, &pd, NULL), 0);
    for (int i = 0; i < 4; i++) {
        hdd_dlti *n1;
        assert_int_equal(hdd_dlti_from_tf(notch[i][0], 3, notch[i][1], 3, Tu, &n1, NULL), 0);
        if (!nf)
            nf = n1;
        else {
            assert_int_equal(hdd_dlti_series(nf, n1, &t, NULL), 0);
            hdd_dlti_free(nf);
            hdd_dlti_free(n1);
            nf = t;
        }
    }
    assert_int_equal(hdd_dlti_series(nf, pd, &fast, NULL), 0);
    assert_int_equal(hdd_dlti_lift(fast, 2, NULL, &lift, NULL), 0);
    const double cn[] = {72.0 / 1665, -141.95 / 1665, 70.0 / 1665}, cd[] = {1, -1, 0};
    assert_int_equal(hdd_dlti_from_tf(cn, 3, cd, 3, Ts, &pid, NULL), 0);
    assert_int_equal(hdd_dlti_series(pid, lift, &l, NULL), 0);
    hdd_dlti_free(pc);
    hdd_dlti_free(pd);
    hdd_dlti_free(nf);
    if (fast_out)
        *fast_out = fast;
    else
        hdd_dlti_free(fast);
    hdd_dlti_free(lift);
    if (pid_out)
        *pid_out = pid;
    else
        hdd_dlti_free(pid);
    return l;
}

static hdd_dlti *ieej_loop(int model)
{
    return ieej_loop_parts(model, NULL, NULL);
}

/* The alias term (the benchmark's facts, section 7): at the PES rate the lifted loop is
 * L = C(z) (1/2) sum_{k=0,1} F(zeta_k) (1 + zeta_k^-1). A model that keeps only k = 0 (the
 * fast chain evaluated at the PES frequency, as if no folding happened) misses the 16.4 kHz
 * mode folded to 26.4 - 16.4 = 10.0 kHz: the lifted |L| has a resonance peak there (and a dip
 * near 9.3 kHz where the folded and direct terms cancel) that the non-lifted model lacks. The
 * benchmark's notes quote "up to 14 dB"; on a 1 Hz grid with the hold's factor kept the
 * largest difference is 15.9 dB at the dip (9.28 kHz) and 8.7 dB at 10 kHz. This needs no peer:
 * it fails if hdd_dlti_lift dropped the alias (the difference would be zero). */
static void test_alias_term(void **state)
{
    (void)state;
    hdd_dlti *fast, *pid, *l = ieej_loop_parts(1, &fast, &pid);
    const double Tu = fast->ts;
    double worst = 0, fworst = 0, peak = 0, fpeak = 0;
    for (int i = 0; i <= 1500; i++) {
        double fhz = 9000 + (double)i, w = 2 * M_PI * fhz;
        double complex L, F, Cz;
        assert_int_equal(hdd_dlti_freqresp(l, &w, 1, &L, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(fast, &w, 1, &F, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(pid, &w, 1, &Cz, NULL), 0);
        double complex zeta = cexp(I * w * Tu);
        double complex Lna = Cz * 0.5 * F * (1 + 1 / zeta);
        double d = fabs(20 * log10(cabs(L)) - 20 * log10(cabs(Lna)));
        if (fhz <= 10000 && d > worst) {
            worst = d;
            fworst = fhz;
        }
        if (fhz >= 9800 && cabs(L) > peak) {
            peak = cabs(L);
            fpeak = fhz;
        }
    }
    print_message("alias term: max ||L_lifted| - |L_no_alias|| over 9-10 kHz = %.2f dB at %.0f Hz\n", worst, fworst);
    print_message("alias term: lifted |L| peaks at %.0f Hz over 9.8-10.5 kHz (the 16.4 kHz mode folded)\n", fpeak);
    assert_true(worst > 10);
    assert_true(fpeak > 9900 && fpeak < 10200); /* 10.1 kHz: the rest of the loop tilts the folded peak */
    hdd_dlti_free(fast);
    hdd_dlti_free(pid);
    hdd_dlti_free(l);
}

static char dir[256];

/* Runs tests/peer/<script> into a fresh directory `dir` (support/peer.h; skips the test
 * without Octave). */
static void run_peer(const char *script)
{
    peer_octave(script, dir, sizeof dir);
}

static void test_octave_peer(void **state)
{
    (void)state;
    run_peer("ieej_loop.m");
    char cmd[1024];

    char path[512];
    snprintf(path, sizeof path, "%s/octave_fr.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    hdd_dlti *loops[31] = {0};
    double maxrel = 0;
    size_t npts = 0;
    int model;
    double fhz, re, im;
    while (fscanf(f, "%d,%lf,%lf,%lf", &model, &fhz, &re, &im) == 4) {
        assert_true(model >= 1 && model <= 30);
        if (!loops[model]) loops[model] = ieej_loop(model);
        double w = 2 * M_PI * fhz;
        double complex L;
        assert_int_equal(hdd_dlti_freqresp(loops[model], &w, 1, &L, NULL), 0);
        double complex Lo = re + I * im;
        double rel = cabs(L - Lo) / cabs(Lo);
        if (rel > maxrel) maxrel = rel;
        npts++;
    }
    fclose(f);
    assert_int_equal(npts, 30 * 300);
    print_message("Octave peer, 30 models x 300 frequencies: max |L - L_octave| / |L_octave| = %.3g\n", maxrel);
    assert_true(maxrel < 1e-6);

    /* crossovers: same set, margins within 0.01 deg / 0.01 dB */
    hdd_margins *mg[31] = {0};
    for (int k = 1; k <= 30; k++) {
        assert_int_equal(hdd_dlti_margins(loops[k], NULL, &mg[k], NULL), 0);
    }
    snprintf(path, sizeof path, "%s/octave_xover.csv", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    size_t cnt[31][2] = {{0}};
    double maxpm = 0, maxgm = 0, maxfr = 0;
    char kind[16];
    double marg;
    while (fscanf(f, "%d,%15[a-z],%lf,%lf", &model, kind, &fhz, &marg) == 4) {
        int isg = strcmp(kind, "gain") == 0;
        hdd_crossover *xs = isg ? mg[model]->gain : mg[model]->phase;
        size_t nx = isg ? mg[model]->ngain : mg[model]->nphase;
        size_t idx = cnt[model][isg ? 0 : 1]++;
        assert_true(idx < nx);
        hdd_crossover *x = &xs[idx];
        double fr = fabs(x->w / (2 * M_PI) - fhz) / fhz;
        if (fr > maxfr) maxfr = fr;
        double dm = fabs(x->margin - marg);
        if (isg && dm > maxpm) maxpm = dm;
        if (!isg && dm > maxgm) maxgm = dm;
    }
    fclose(f);
    size_t total = 0;
    for (int k = 1; k <= 30; k++) {
        assert_int_equal(cnt[k][0], mg[k]->ngain);
        assert_int_equal(cnt[k][1], mg[k]->nphase);
        total += cnt[k][0] + cnt[k][1];
    }
    print_message("Octave peer, %zu crossovers: max |dPM| = %.3g deg, max |dGM| = %.3g dB, max rel. freq. diff %.3g\n",
                  total, maxpm, maxgm, maxfr);
    assert_true(maxpm < 0.01);
    assert_true(maxgm < 0.01);
    /* the benchmark's facts: the nominal loop's crossover near 1 kHz and a second crossing
     * just above 4 kHz (the 4.1 kHz mode behind its -10 dB notch) */
    assert_true(mg[1]->ngain >= 2);
    double fc = mg[1]->gain[0].w / (2 * M_PI), f2 = mg[1]->gain[1].w / (2 * M_PI);
    assert_true(fc > 900 && fc < 1100);
    assert_true(f2 > 4000 && f2 < 4300);
    for (int k = 1; k <= 30; k++) {
        hdd_margins_free(mg[k]);
        hdd_dlti_free(loops[k]);
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}


/* Loops that start as a pure double integrator (tests/peer/di_margins.m builds the same four
 * with the control package: ZOH kp/s^2 at T = 50 us under the thesis's PD law, the PD law with a
 * one-sample delay, a PID, and a plain gain). arg L tends to -180 deg as w -> 0 without crossing
 * it, so the low end holds no phase crossover even when the search starts at 1e-6 rad/s, where
 * Im L is at the rounding level of |L|; and L(-1) = 0 (the ZOH double integrator's zero at
 * z = -1) is no phase crossover at the Nyquist frequency. Every crossover must match one of
 * Octave's (the roots on the unit circle of margin.m's polynomials; those with |L| outside
 * [1e-6, 1e6], i.e. margins beyond 120 dB, are rounded zeros and poles and are not crossings)
 * one to one: frequency 1e-6 relative, phase margin 0.01 deg, gain margin 0.01 dB; and
 * margin()'s summary where it has one (Octave's margin misses crossings where |z| - 1 of a root
 * exceeds its sqrt(eps) test after the division by T, the PID's gain crossover here; and it
 * takes the rounded L(-1) of the plain gain loop for a 383 dB gain margin). */
static hdd_dlti *di_loop(int k)
{
    const double T = 50e-6, kp = 7, K1 = 177e3, K2 = 141;
    hdd_dlti *pc, *pd, *c, *l;
    assert_int_equal(hdd_dlti_create(2, 1, 1, 0.0, &pc, NULL), 0);
    pc->A[0 + 2 * 1] = 1;
    pc->B[1] = kp;
    pc->C[0] = 1;
    assert_int_equal(hdd_dlti_c2d_zoh(pc, T, k == 2 ? T : 0.0, &pd, NULL), 0);
    if (k == 3) {
        /* Tustin PID with filtered derivative (as margins' peer: kd s / (1 + s / wd)) */
        double ki = K1 * 2 * M_PI * 20, wd = 2 * M_PI * 5000, a = 2 / T;
        /* C(s) = K1 + ki / s + K2 s wd / (s + wd), s = a (z - 1) / (z + 1) */
        /* expand over the common denominator s (s + wd) with s = a (z - 1)/(z + 1):
         * num(z) = K1 a (z - 1) (a (z - 1) + wd (z + 1)) + ki (z + 1) (a (z - 1) + wd (z + 1))
         *          + K2 wd a^2 (z - 1)^2,  den(z) = a (z - 1) (a (z - 1) + wd (z + 1)) */
        double p[3], q[3]; /* a (z - 1) + wd (z + 1) = (a + wd) z + (wd - a) */
        double c1 = a + wd, c0 = wd - a;
        /* (z - 1)(c1 z + c0) = c1 z^2 + (c0 - c1) z - c0 ; (z + 1)(c1 z + c0) = c1 z^2 + (c0 + c1) z + c0 */
        p[0] = K1 * a * c1 + ki * c1 + K2 * wd * a * a;
        p[1] = K1 * a * (c0 - c1) + ki * (c0 + c1) - 2 * K2 * wd * a * a;
        p[2] = -K1 * a * c0 + ki * c0 + K2 * wd * a * a;
        q[0] = a * c1;
        q[1] = a * (c0 - c1);
        q[2] = -a * c0;
        assert_int_equal(hdd_dlti_from_tf(p, 3, q, 3, T, &c, NULL), 0);
    } else if (k == 4) {
        const double num[1] = {K1}, den[1] = {1};
        assert_int_equal(hdd_dlti_from_tf(num, 1, den, 1, T, &c, NULL), 0);
    } else {
        const double num[2] = {K1 + K2 / T, -K2 / T}, den[2] = {1, 0};
        assert_int_equal(hdd_dlti_from_tf(num, 2, den, 2, T, &c, NULL), 0);
    }
    assert_int_equal(hdd_dlti_series(c, pd, &l, NULL), 0);
    hdd_dlti_free(pc);
    hdd_dlti_free(pd);
    hdd_dlti_free(c);
    return l;
}

static double wrap180(double d)
{
    while (d > 180) d -= 360;
    while (d <= -180) d += 360;
    return d;
}

static void test_double_integrator_margins(void **state)
{
    (void)state;
    run_peer("di_margins.m");
    char cmd[1024], path[512], line[512];
    snprintf(path, sizeof path, "%s/di_margins.csv", dir);
    for (int k = 1; k <= 4; k++) {
        hdd_dlti *l = di_loop(k);
        for (int pass = 0; pass < 2; pass++) {
            hdd_margin_opts o = {0};
            if (pass == 1) o.wmin = 1e-6; /* deep into the double integrator's -180 deg asymptote */
            hdd_margins *m;
            assert_int_equal(hdd_dlti_margins(l, &o, &m, NULL), 0);
            size_t matched_g = 0, matched_p = 0;
            double dpm = 0, dgm = 0, dfr = 0;
            FILE *f = fopen(path, "r");
            assert_non_null(f);
            assert_non_null(fgets(line, sizeof line, f));
            int lk;
            char kind[16];
            double fhz, re, im;
            double oct_pm = NAN, oct_wpm = NAN, oct_gm = NAN, oct_wgm = NAN;
            while (fscanf(f, "%d,%15[a-z_],%lf,%lf,%lf", &lk, kind, &fhz, &re, &im) == 5) {
                if (lk != k) continue;
                if (strcmp(kind, "margin") == 0) {
                    oct_wpm = fhz;
                    oct_gm = re;
                    oct_pm = im;
                    continue;
                }
                if (strcmp(kind, "margin_wgm") == 0) {
                    oct_wgm = re;
                    continue;
                }
                double mag = hypot(re, im);
                int isg = strcmp(kind, "pm_root") == 0;
                if (!isg && (re >= 0 || mag < 1e-6 || mag > 1e6)) continue; /* not a crossing of -180 deg */
                const hdd_crossover *xs = isg ? m->gain : m->phase;
                size_t nx = isg ? m->ngain : m->nphase, hit = SIZE_MAX;
                for (size_t i = 0; i < nx; i++)
                    if (fabs(xs[i].w / (2 * M_PI) / fhz - 1) < 1e-6) hit = i;
                if (hit == SIZE_MAX) print_error("loop %d: Octave's %s at %.9g Hz not found\n", k, kind, fhz);
                assert_true(hit != SIZE_MAX);
                double fr = fabs(xs[hit].w / (2 * M_PI) / fhz - 1);
                if (fr > dfr) dfr = fr;
                if (isg) {
                    matched_g++;
                    double d = fabs(wrap180(xs[hit].margin - (180 + atan2(im, re) * 180 / M_PI)));
                    if (d > dpm) dpm = d;
                } else {
                    matched_p++;
                    double d = fabs(xs[hit].margin + 20 * log10(mag));
                    if (d > dgm) dgm = d;
                }
            }
            fclose(f);
            print_message("double integrator loop %d (search from %g rad/s): %zu gain and %zu phase crossovers, "
                          "Octave's %zu and %zu: max |dPM| %.3g deg, |dGM| %.3g dB, rel. freq. %.3g\n",
                          k, pass ? 1e-6 : 0.0, m->ngain, m->nphase, matched_g, matched_p, dpm, dgm, dfr);
            for (size_t i = 0; i < m->nphase; i++)
                print_message("  phase crossover %.9g Hz, gain margin %.6g dB\n", m->phase[i].w / (2 * M_PI),
                              m->phase[i].margin);
            assert_int_equal(m->ngain, matched_g);
            assert_int_equal(m->nphase, matched_p);
            assert_true(dpm < 0.01 && dgm < 0.01 && dfr < 1e-6);
            /* margin()'s summary: the phase margin where Octave found its crossover, the gain
             * margin where it is not Octave's rounded L(-1) */
            if (isfinite(oct_wpm)) {
                assert_true(m->ngain >= 1);
                assert_true(fabs(m->gain[0].w / (2 * M_PI) / oct_wpm - 1) < 1e-6);
                assert_true(fabs(wrap180(m->pm_deg - oct_pm)) < 0.01);
            }
            if (isfinite(oct_gm) && fabs(oct_gm) < 120) {
                int found = 0;
                for (size_t i = 0; i < m->nphase; i++)
                    if (fabs(m->phase[i].w / (2 * M_PI) / oct_wgm - 1) < 1e-6 && fabs(m->phase[i].margin - oct_gm) < 0.01)
                        found = 1;
                assert_true(found);
            }
            hdd_margins_free(m);
        }
        hdd_dlti_free(l);
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_alias_term), cmocka_unit_test(test_octave_peer),
                                       cmocka_unit_test(test_double_integrator_margins)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
