/* test_servo_loop.c: the servo's frequency-domain analysis (src/servo/loop*.c) on the IEEJ/NSS
 * HDD benchmark (Ver. 3.1, 2007) as examples/servo/ieej_v1.ini describes it (read by the servo
 * job: the same plant, controller and disturbances the simulation runs):
 *   - the nominal loop's crossovers: the main one near 1 kHz, a second just above 4 kHz; its
 *     largest closed-loop pole equals the simulation's (hdd_servo_sim_poles) to 1e-9;
 *   - the alias term: the lifted L against the non-lifted (fast chain at the PES frequency)
 *     differs by more than 10 dB between 9 and 10 kHz;
 *   - the Octave peer (tests/peer/ieej_loop.m, independent: per-mode expm, alias sum, fzero)
 *     on all 30 cases: L to 1e-6 relative, every crossover, margins to 0.01 deg / 0.01 dB;
 *   - the NRPE prediction: Lyapunov against the spectral integral (1e-6), and against the
 *     simulated NRPE 3 sigma of a long run (force, flutter and noise; no RRO) within 3 %;
 *   - the predicted NRPE's PSD integrates (Simpson on its own grid) to each source's Lyapunov
 *     variance to 1e-9, its parts add up, bad frequencies and an unstable loop are refused;
 *   - an unstable loop (loop gain x 40) reported as unstable with no prediction. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/io.h"
#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"
#include "support/peer.h"

#include <complex.h>

static hdd_servo_job *load_job(hdd_servo_models models)
{
    const char *src = getenv("HDD_SOURCE_DIR");
    if (!src) src = HDD_SOURCE_DIR;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/servo/ieej_v1.ini", src);
    hdd_scenario *sc;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, &e), 0);
    assert_int_equal(hdd_scenario_load_file(sc, path, &e), 0);
    hdd_servo_job *job;
    int rc = hdd_servo_job_create(sc, models, &job, &e);
    if (rc) print_error("%s\n", e.msg);
    assert_int_equal(rc, 0);
    hdd_scenario_free(sc);
    return job;
}

static hdd_servo_loop *loop_of(const hdd_servo_job *job, size_t icase, double gain_scale)
{
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    hdd_dlti *pc;
    double lg;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_loop_modal_plant(&p->modal, icase, &pc, &lg, &e), 0);
    hdd_servo_loop *l;
    int rc = hdd_servo_loop_create(pc, p->modal.delay_s, lg * gain_scale, hdd_servo_job_controller(job),
                                   hdd_servo_job_timing(job), hdd_servo_job_dist(job), NULL, &l, &e);
    if (rc) print_error("%s\n", e.msg);
    assert_int_equal(rc, 0);
    hdd_dlti_free(pc);
    return l;
}

static void test_nominal_crossovers(void **state)
{
    (void)state;
    hdd_servo_job *job = load_job(HDD_SERVO_MODELS_NOMINAL);
    hdd_servo_loop *l = loop_of(job, 0, 1.0);
    assert_int_equal(l->stable, 1);
    const hdd_margins *mg = l->margins;
    assert_true(mg->ngain >= 2);
    double f1 = mg->gain[0].w / (2 * M_PI), f2 = mg->gain[1].w / (2 * M_PI);
    print_message(
        "nominal: gain crossovers at %.1f Hz (PM %.2f deg) and %.1f Hz; GM %.2f dB; peak |S| %.2f dB at %.0f Hz\n", f1,
        mg->gain[0].margin, f2, mg->gm_db, mg->peak_s_db, mg->peak_s_w / (2 * M_PI));
    assert_true(f1 > 900 && f1 < 1100);
    assert_true(f2 > 4000 && f2 < 4300);
    /* the closed-loop poles against the simulation's own one-sample transition matrix
     * (hdd_servo_sim_poles: basis vectors stepped through the time-domain code) */
    hdd_servo_sim *sim;
    assert_int_equal(hdd_servo_sim_create(hdd_servo_job_plant(job), 0, hdd_servo_job_controller(job),
                                          hdd_servo_job_timing(job), &sim, NULL),
                     0);
    size_t N = hdd_servo_sim_nstate(sim);
    double *pr = malloc(2 * N * sizeof(double)), rho;
    assert_non_null(pr);
    assert_int_equal(hdd_servo_sim_poles(sim, pr, pr + N, &rho, NULL), 0);
    print_message("largest closed-loop pole: |z| = %.12f (lifted loop), %.12f (simulation)\n", l->pole_radius, rho);
    assert_true(fabs(rho - l->pole_radius) < 1e-9);
    free(pr);
    hdd_servo_sim_free(sim);
    /* the alias term */
    double worst = 0;
    for (int i = 0; i <= 1000; i++) {
        double w = 2 * M_PI * (9000 + (double)i);
        double complex L, Cs, F, P;
        assert_int_equal(hdd_dlti_freqresp(l->open_loop, &w, 1, &L, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(l->slow, &w, 1, &Cs, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(l->fast, &w, 1, &F, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(l->plant_tu, &w, 1, &P, NULL), 0);
        double complex zeta = cexp(I * w * l->tu);
        double complex Lna = Cs * F * P * 0.5 * (1 + 1 / zeta);
        double d = fabs(20 * log10(cabs(L) / cabs(Lna)));
        if (d > worst) worst = d;
    }
    print_message("alias term: %.2f dB between 9 and 10 kHz\n", worst);
    assert_true(worst > 10);
    /* the response grid and its writer */
    hdd_servo_loop_fr *fr;
    assert_int_equal(hdd_servo_loop_freqresp(l, NULL, &fr, NULL), 0);
    assert_int_equal(fr->n, 1000);
    for (size_t k = 0; k < fr->n; k++) {
        assert_true(cabs(fr->sens[k] + fr->comp[k] - 1) < 1e-12);
    }
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(hdd_servo_loop_write_freqresp(f, fr, NULL), 0);
    rewind(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "freq_hz,plant_mag_db,plant_phase_deg,controller_mag_db,controller_phase_deg,"
                              "open_loop_mag_db,open_loop_phase_deg,sensitivity_mag_db\n");
    fclose(f);
    hdd_servo_loop_fr_free(fr);
    hdd_servo_loop_free(l);
    hdd_servo_job_free(job);
}

static void test_nrpe_prediction(void **state)
{
    (void)state;
    hdd_servo_job *job = load_job(HDD_SERVO_MODELS_NOMINAL);
    hdd_servo_loop *l = loop_of(job, 0, 1.0);
    for (int s = 0; s < HDD_SERVO_NSRC; s++) {
        double a = l->nrpe3_lyap[s], b = l->nrpe3_spec[s];
        print_message("NRPE 3 sigma predicted, %s: Lyapunov %.6g, spectral %.6g track\n",
                      hdd_servo_source_name((hdd_servo_source)s), a, b);
        assert_true(fabs(a - b) <= 1e-6 * fmax(a, 1e-300));
    }
    assert_true(l->nrpe3_lyap[HDD_SERVO_SRC_FORCE] > 0 && l->nrpe3_lyap[HDD_SERVO_SRC_NOISE] > 0 &&
                l->nrpe3_lyap[HDD_SERVO_SRC_FLUTTER] > 0);
    /* simulation of the same linear loop without the RRO, 2000 revolutions */
    hdd_servo_timing t = *hdd_servo_job_timing(job);
    t.revolutions = 2000;
    hdd_servo_dseq *seq;
    assert_int_equal(hdd_servo_dseq_create(hdd_servo_job_dist(job), &t, &seq, NULL), 0);
    hdd_servo_sim *sim;
    assert_int_equal(hdd_servo_sim_create(hdd_servo_job_plant(job), 0, hdd_servo_job_controller(job), &t, &sim, NULL),
                     0);
    double *pes = malloc(seq->n * sizeof(double));
    assert_non_null(pes);
    size_t skip = (size_t)ceil(t.skip_s / hdd_servo_ts(&t));
    for (int s = -1; s < HDD_SERVO_NSRC; s++) {
        if (s == HDD_SERVO_SRC_RRO) continue;
        unsigned mask = s < 0 ? ((1u << HDD_SERVO_NSRC) - 1) & ~(1u << HDD_SERVO_SRC_RRO) : 1u << s;
        assert_int_equal(hdd_servo_sim_run(sim, seq, mask, pes, NULL, NULL, NULL), 0);
        hdd_servo_budget b;
        assert_int_equal(hdd_servo_budget_compute(pes, seq->n, t.sectors, skip, NULL, &b, NULL), 0);
        double pred = s < 0 ? l->nrpe3_lyap_total : l->nrpe3_lyap[s];
        double rel = (b.nrpe_3sigma - pred) / pred;
        print_message("NRPE 3 sigma, %s: simulated %.6g, predicted %.6g track (%+.2f %%)\n",
                      s < 0 ? "all random sources" : hdd_servo_source_name((hdd_servo_source)s), b.nrpe_3sigma, pred,
                      100 * rel);
        assert_true(fabs(rel) < 0.03);
    }
    free(pes);
    hdd_servo_sim_free(sim);
    hdd_servo_dseq_free(seq);
    hdd_servo_loop_free(l);
    hdd_servo_job_free(job);
}

/* The predicted NRPE's PSD (hdd_servo_loop_nrpe_psd): on a grid of its own (Simpson, 3 x 20000
 * intervals in frequency, not the cross-check's grid) it integrates to the Lyapunov variance of
 * each source and of the total; the sources' parts add up to the total at every frequency; a
 * frequency outside [0, 1/(2 Ts)] and an unstable loop are refused. */
static void test_nrpe_psd(void **state)
{
    (void)state;
    hdd_servo_job *job = load_job(HDD_SERVO_MODELS_NOMINAL);
    hdd_servo_loop *l = loop_of(job, 0, 1.0);
    const size_t N = 60000;
    double *f = malloc((N + 1) * sizeof(double)), *p = malloc((N + 1) * sizeof(double)),
           *ps = malloc((N + 1) * HDD_SERVO_NSRC * sizeof(double));
    assert_true(f && p && ps);
    double nyq = 0.5 / l->ts;
    for (size_t k = 0; k <= N; k++) f[k] = nyq * (double)k / (double)N;
    assert_int_equal(hdd_servo_loop_nrpe_psd(l, f, N + 1, p, ps, NULL), 0);
    double tot[HDD_SERVO_NSRC + 1] = {0}, h = nyq / (double)N;
    for (size_t k = 0; k <= N; k++) {
        double wk = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        double sum = 0;
        for (int s = 0; s < HDD_SERVO_NSRC; s++) {
            tot[s] += wk * ps[k * HDD_SERVO_NSRC + (size_t)s];
            sum += ps[k * HDD_SERVO_NSRC + (size_t)s];
        }
        tot[HDD_SERVO_NSRC] += wk * p[k];
        assert_true(fabs(sum - p[k]) <= 1e-14 * p[k]);
    }
    for (int s = 0; s <= HDD_SERVO_NSRC; s++) {
        double v = tot[s] * h / 3.0;
        double ref = s < HDD_SERVO_NSRC ? l->nrpe3_lyap[s] : l->nrpe3_lyap_total;
        ref = ref * ref / 9.0;
        print_message("NRPE variance from the PSD, %s: %.12g, Lyapunov %.12g track^2\n",
                      s < HDD_SERVO_NSRC ? hdd_servo_source_name((hdd_servo_source)s) : "total", v, ref);
        if (ref == 0) assert_true(v == 0);
        else assert_true(fabs(v / ref - 1) < 1e-9);
    }
    hdd_error e;
    hdd_error_clear(&e);
    double bad = 1.01 * nyq;
    assert_int_equal(hdd_servo_loop_nrpe_psd(l, &bad, 1, p, NULL, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "outside"));
    bad = -1;
    assert_int_equal(hdd_servo_loop_nrpe_psd(l, &bad, 1, p, NULL, &e), HDD_EINVAL);
    hdd_servo_loop *u = loop_of(job, 0, 40.0);
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_loop_nrpe_psd(u, f, 1, p, NULL, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "unstable"));
    hdd_servo_loop_free(u);
    free(f);
    free(p);
    free(ps);
    hdd_servo_loop_free(l);
    hdd_servo_job_free(job);
}

static void test_unstable(void **state)
{
    (void)state;
    hdd_servo_job *job = load_job(HDD_SERVO_MODELS_NOMINAL);
    hdd_servo_loop *l = loop_of(job, 0, 40.0);
    assert_int_equal(l->stable, 0);
    assert_true(l->pole_radius >= 1.0);
    assert_true(l->nrpe3_lyap_total == 0 && l->nrpe3_spec_total == 0);
    char buf[256];
    hdd_servo_loop_margin_fields(l, buf, sizeof buf);
    assert_int_equal(strchr(buf, ',') != NULL, 1);
    hdd_servo_loop_free(l);
    hdd_servo_job_free(job);
}

static void test_octave_peer(void **state)
{
    (void)state;
    char dir[256], cmd[1024], path[512], line[256];
    peer_octave("ieej_loop.m", dir, sizeof dir); /* support/peer.h: skips without Octave */
    hdd_servo_job *job = load_job(HDD_SERVO_MODELS_ALL);
    hdd_servo_loop *loops[31] = {0};
    for (size_t c = 0; c < 30; c++)
        loops[c + 1] = loop_of(job, c, 1.0);
    snprintf(path, sizeof path, "%s/octave_fr.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    int model;
    double fhz, re, im, maxrel = 0;
    size_t npts = 0;
    while (fscanf(f, "%d,%lf,%lf,%lf", &model, &fhz, &re, &im) == 4) {
        double w = 2 * M_PI * fhz;
        double complex L, Lo = re + I * im;
        assert_int_equal(hdd_dlti_freqresp(loops[model]->open_loop, &w, 1, &L, NULL), 0);
        double rel = cabs(L - Lo) / cabs(Lo);
        if (rel > maxrel) maxrel = rel;
        npts++;
    }
    fclose(f);
    assert_int_equal(npts, 9000);
    snprintf(path, sizeof path, "%s/octave_xover.csv", dir);
    f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    size_t cnt[31][2] = {{0}}, total = 0;
    double maxpm = 0, maxgm = 0;
    char kind[16];
    double marg;
    while (fscanf(f, "%d,%15[a-z],%lf,%lf", &model, kind, &fhz, &marg) == 4) {
        const hdd_margins *mg = loops[model]->margins;
        int isg = strcmp(kind, "gain") == 0;
        size_t idx = cnt[model][isg ? 0 : 1]++;
        assert_true(idx < (isg ? mg->ngain : mg->nphase));
        const hdd_crossover *x = isg ? &mg->gain[idx] : &mg->phase[idx];
        assert_true(fabs(x->w / (2 * M_PI) - fhz) < 1e-6 * fhz);
        double dm = fabs(x->margin - marg);
        if (isg && dm > maxpm) maxpm = dm;
        if (!isg && dm > maxgm) maxgm = dm;
        total++;
    }
    fclose(f);
    for (int k = 1; k <= 30; k++) {
        assert_int_equal(cnt[k][0], loops[k]->margins->ngain);
        assert_int_equal(cnt[k][1], loops[k]->margins->nphase);
        assert_int_equal(loops[k]->stable, 1);
    }
    print_message("servo loop vs Octave, 30 cases: max |dL|/|L| = %.3g over %zu points; %zu crossovers, max |dPM| = "
                  "%.3g deg, max |dGM| = %.3g dB\n",
                  maxrel, npts, total, maxpm, maxgm);
    assert_true(maxrel < 1e-6);
    assert_true(maxpm < 0.01 && maxgm < 0.01);
    for (int k = 1; k <= 30; k++)
        hdd_servo_loop_free(loops[k]);
    hdd_servo_job_free(job);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* The pivot's free regime (servo_loop.h): the thesis's FE arm with k = c = 0 has two rigid DOFs
 * and one input; the reduced plant drops the unreachable drift: two states fewer, no pole at
 * s = 0 left beyond the reachable double integrator (two of |s| < 1e-5 max |s|, four unreduced), the same
 * frequency response as the free plant's second-order form c1 (s^2 - s A2 - A1)^-1 b2
 * (hdd_servo_pivot_linear with k = c = 0) to 1e-10 from 10 Hz to 20 kHz. */
static void test_pivot_free_plant(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.02);
    hdd_dlti *red = NULL, *full = NULL;
    assert_int_equal(hdd_servo_loop_pivot_free_plant(&p, &red, NULL), 0);
    const size_t n = hdd_servo_pivot_nstate(&p);
    assert_int_equal(red->n, n - 2);
    hdd_servo_pivot_params q = p;
    q.k = q.c = 0.0;
    assert_int_equal(hdd_servo_loop_pivot_plant(&q, &full, NULL), 0);
    double re[64], im[64];
    assert_int_equal(hdd_dlti_poles(red, re, im, NULL), 0);
    /* a Jordan block at 0 comes out of dgeev as a pair of size sqrt(eps) x the matrix's scale:
     * "at 0" is below 1e-5 of the largest pole */
    size_t nzero = 0;
    double big = 0.0;
    for (size_t i = 0; i < red->n; i++) big = fmax(big, hypot(re[i], im[i]));
    for (size_t i = 0; i < red->n; i++) nzero += hypot(re[i], im[i]) < 1e-5 * big;
    assert_int_equal(nzero, 2);
    assert_int_equal(hdd_dlti_poles(full, re, im, NULL), 0);
    nzero = 0;
    for (size_t i = 0; i < full->n; i++) nzero += hypot(re[i], im[i]) < 1e-5 * big;
    assert_int_equal(nzero, 4);
    /* the reference: H(s) = c1 (s^2 I - s A2 - A1)^-1 b2 from the second-order blocks of the
     * unreduced plant (A = [[0, I], [A1, A2]], B = (0, b2), C = (c1, 0)), a d x d complex solve */
    const size_t d = n / 2;
    double dmax = 0.0, dfull = 0.0;
    for (int k = 0; k <= 60; k++) {
        double w = 2 * M_PI * 10.0 * pow(2000.0, k / 60.0);
        double _Complex a, b, G[24 * 24], x[24], s = I * w;
        for (size_t j = 0; j < d; j++) {
            x[j] = full->B[d + j];
            for (size_t i = 0; i < d; i++)
                G[i + j * d] = (i == j ? s * s : 0) - s * full->A[d + i + (d + j) * n] - full->A[d + i + j * n];
        }
        for (size_t c = 0; c < d; c++) { /* Gaussian elimination with partial pivoting */
            size_t piv = c;
            for (size_t i = c + 1; i < d; i++)
                if (cabs(G[i + c * d]) > cabs(G[piv + c * d])) piv = i;
            for (size_t j = 0; j < d; j++) {
                double _Complex t = G[c + j * d];
                G[c + j * d] = G[piv + j * d];
                G[piv + j * d] = t;
            }
            double _Complex t = x[c];
            x[c] = x[piv];
            x[piv] = t;
            for (size_t i = c + 1; i < d; i++) {
                double _Complex f = G[i + c * d] / G[c + c * d];
                for (size_t j = c; j < d; j++) G[i + j * d] -= f * G[c + j * d];
                x[i] -= f * x[c];
            }
        }
        for (size_t c = d; c-- > 0;) {
            for (size_t j = c + 1; j < d; j++) x[c] -= G[c + j * d] * x[j];
            x[c] /= G[c + c * d];
        }
        double _Complex h = 0;
        for (size_t i = 0; i < d; i++) h += full->C[i] * x[i];
        assert_int_equal(hdd_dlti_freqresp(red, &w, 1, &a, NULL), 0);
        assert_int_equal(hdd_dlti_freqresp(full, &w, 1, &b, NULL), 0);
        dmax = fmax(dmax, cabs(a - h) / cabs(h));
        dfull = fmax(dfull, cabs(b - h) / cabs(h));
    }
    print_message("pivot free regime: %zu -> %zu states; against c1 (s^2 - s A2 - A1)^-1 b2 from 10 Hz to 20 kHz: "
                  "reduced %.2g, unreduced %.2g (relative)\n",
                  n, red->n, dmax, dfull);
    assert_true(dmax < 1e-10);
    hdd_dlti_free(red);
    hdd_dlti_free(full);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal_crossovers),
        cmocka_unit_test(test_nrpe_prediction),
        cmocka_unit_test(test_nrpe_psd),
        cmocka_unit_test(test_unstable),
        cmocka_unit_test(test_octave_peer),
        cmocka_unit_test(test_pivot_free_plant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
