/* bench_servo.c: `hddyn bench servo`, the performance figures of issue 13 in one run.
 *
 * The IEEJ/NSS HDD benchmark example (examples/servo/ieej_v1.ini beside the binary's source tree):
 * 1000 revolutions (--quick: 20) of 220 sectors, 2x multirate, all 30 cases, all disturbances.
 *  - the disturbance sequences once (CPU seconds);
 *  - the 30 cases on 1 thread (CPU seconds per case) and on 2 threads (wall clock for all 30),
 *    best and median of 3 repetitions (--quick: 1), through hdd_servo_run_cases;
 *  - the numpy/scipy peer (bench/servo_peer.py, Debian's /usr/bin/python3), an independent loop of
 *    the same simulation, on case 1 over the same disturbance sequences: its CPU seconds, the
 *    ratio to hddyn's per case, and the largest difference of the two PES sequences relative to
 *    the PES's largest value (the peer discretises the whole plant at once with scipy's expm, so
 *    the two agree to round-off);
 *  - the whole per-case analysis of `hddyn servo --models all` (hdd_servo_job_run, no files: the
 *    total run, each disturbance's run, the closed-loop poles, the frequency domain), 30 cases on 2
 *    threads (wall clock and CPU), best and median of 3 (--quick: 1);
 *  - the frequency domain alone, per case on 1 thread (hdd_servo_loop_create: the lifted loop, its
 *    poles, every crossover on the 20000-point grid refined by Brent, the |S| peak, the Lyapunov
 *    NRPE and the spectral cross-check on 8193 frequencies), with and without the cross-check;
 *  - with the clearance on (the pivot plant of the thesis's actuator, bench_pivot.c): each run's
 *    samples, contact transitions and CPU, and the fit of the cost per sample and per transition.
 * Timings are never asserted: tests/cli/servo_bench.sh checks that the figures are written.
 * Results in OUT/servo/bench_servo.json. */
#define _DEFAULT_SOURCE
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"

#define REPS 3


/* the 1-minute load average, or -1 when it cannot be read (printed as n/a) */
static double loadavg(void)
{
    FILE *f = fopen("/proc/loadavg", "r");
    double l = -1;
    if (f) {
        if (fscanf(f, "%lf", &l) != 1) l = -1;
        fclose(f);
    }
    return l;
}

static int write_raw(const char *path, const double *v, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    size_t w = fwrite(v, sizeof(double), n, f);
    return (fclose(f) == 0 && w == n) ? 0 : -1;
}

/* The peer on case 1: writes its inputs into tmpdir, runs it, reads its PES. 0 ok. */
static int run_peer(const char *script, const char *tmpdir, const hdd_servo_job *job, const hdd_servo_dseq *seq,
                    const double *pes_ref, double *cpu, double *rel_diff)
{
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    const hdd_servo_controller *c = hdd_servo_job_controller(job);
    const hdd_servo_timing *t = hdd_servo_job_timing(job);
    char spec[4200], dout[4200], force[4200], pes[4200], res[4200], cmd[30000];
    snprintf(spec, sizeof spec, "%s/spec.json", tmpdir);
    snprintf(dout, sizeof dout, "%s/dout.bin", tmpdir);
    snprintf(force, sizeof force, "%s/force.bin", tmpdir);
    snprintf(pes, sizeof pes, "%s/pes.bin", tmpdir);
    snprintf(res, sizeof res, "%s/result.json", tmpdir);
    hdd_servo_case cs;
    hdd_servo_mode md[HDD_SERVO_MAX_MODES];
    hdd_servo_family_case(&p->modal, 0, &cs, md);
    FILE *f = fopen(spec, "w");
    if (!f) return -1;
    fprintf(f, "{\"ts\": %.17g, \"multirate\": %u, \"kp\": %.17g, \"delay_s\": %.17g, \"loopgain\": %.17g,\n",
            hdd_servo_ts(t), t->multirate, p->modal.kp, p->modal.delay_s, cs.loopgain);
    fprintf(f, " \"modes\": [");
    for (size_t i = 0; i < p->modal.nmodes; i++)
        fprintf(f, "%s[%.17g, %.17g, %.17g]", i ? ", " : "", md[i].freq_hz, md[i].zeta, md[i].gain);
    fprintf(f, "],\n \"blocks\": [");
    for (size_t k = 0; k < c->nblocks; k++) {
        const hdd_servo_block *b = &c->blocks[k];
        if (!b->nnum) {
            fclose(f);
            return -1; /* the peer takes transfer functions */
        }
        fprintf(f, "%s{\"rate\": \"%s\", \"num\": [", k ? ", " : "", b->rate == HDD_SERVO_FAST ? "fast" : "slow");
        for (size_t i = 0; i < b->nnum; i++) fprintf(f, "%s%.17g", i ? ", " : "", b->num[i]);
        fprintf(f, "], \"den\": [");
        for (size_t i = 0; i < b->nden; i++) fprintf(f, "%s%.17g", i ? ", " : "", b->den[i]);
        fprintf(f, "]}");
    }
    fprintf(f, "]}\n");
    if (fclose(f)) return -1;
    double *d = malloc(seq->n * sizeof(double));
    double *pp = malloc(seq->n * sizeof(double));
    if (!d || !pp) {
        free(d), free(pp);
        return -1;
    }
    for (size_t n = 0; n < seq->n; n++)
        d[n] = seq->src[HDD_SERVO_SRC_RRO][n] + seq->src[HDD_SERVO_SRC_FLUTTER][n] + seq->src[HDD_SERVO_SRC_NOISE][n];
    int rc = write_raw(dout, d, seq->n) || write_raw(force, seq->src[HDD_SERVO_SRC_FORCE], seq->nu) ? -1 : 0;
    if (!rc) {
        if ((size_t)snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s' '%s' '%s' '%s'", script, spec, dout, force, pes,
                             res) >= sizeof cmd)
            rc = -1;
        else
            rc = system(cmd) == 0 ? 0 : -1;
    }
    if (!rc) {
        FILE *r = fopen(res, "r");
        rc = -1;
        if (r) {
            char buf[1024];
            size_t got = fread(buf, 1, sizeof buf - 1, r);
            buf[got] = '\0';
            fclose(r);
            char *q = strstr(buf, "\"cpu_s\":");
            if (q && sscanf(q + 8, "%lf", cpu) == 1) rc = 0;
        }
    }
    if (!rc) {
        FILE *r = fopen(pes, "rb");
        rc = -1;
        if (r) {
            if (fread(pp, sizeof(double), seq->n, r) == seq->n) rc = 0;
            fclose(r);
        }
    }
    if (!rc) {
        double dm = 0, pm = 0;
        for (size_t n = 0; n < seq->n; n++) {
            dm = fmax(dm, fabs(pp[n] - pes_ref[n]));
            pm = fmax(pm, fabs(pes_ref[n]));
        }
        *rel_diff = dm / pm;
    }
    remove(spec), remove(dout), remove(force), remove(pes), remove(res);
    free(d), free(pp);
    return rc;
}

/* The whole `hddyn servo --models all` analysis (without its files) of a fresh job on `threads`
 * threads: *wall and *cpu seconds of hdd_servo_job_run. 0 ok. */
static int run_full(const hdd_scenario *sc, int threads, double *wall, double *cpu, hdd_error *err)
{
    hdd_servo_job *job = NULL;
    int rc = hdd_servo_job_create(sc, HDD_SERVO_MODELS_ALL, &job, err);
    if (rc) return rc;
    double w = hdd_cli_clock_s(CLOCK_MONOTONIC), c = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    rc = hdd_servo_job_run(job, threads, err);
    *wall = hdd_cli_clock_s(CLOCK_MONOTONIC) - w;
    *cpu = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c;
    hdd_servo_job_free(job);
    return rc;
}

/* The frequency-domain analysis of every case on this thread (servo_loop.h), the spectral
 * cross-check on (no_spectral 0) or off: CPU seconds per case into *per_case. 0 ok. */
static int run_fd(const hdd_servo_job *job, size_t ncases, int no_spectral, double *per_case, hdd_error *err)
{
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    hdd_servo_loop_opts o = {0};
    o.no_spectral = no_spectral;
    double c = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (size_t i = 0; i < ncases; i++) {
        hdd_dlti *pc = NULL;
        hdd_servo_loop *l = NULL;
        double lg;
        int rc = hdd_servo_loop_modal_plant(&p->modal, i, &pc, &lg, err);
        if (!rc)
            rc = hdd_servo_loop_create(pc, p->modal.delay_s, lg, hdd_servo_job_controller(job), hdd_servo_job_timing(job),
                                       hdd_servo_job_dist(job), &o, &l, err);
        hdd_servo_loop_free(l);
        hdd_dlti_free(pc);
        if (rc) return rc;
    }
    *per_case = (hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c) / (double)ncases;
    return HDD_OK;
}

int hdd_bench_servo(const char *out_dir, int quick)
{
    hdd_error err;
    hdd_error_clear(&err);
    char ini[4200], script[4200];
    if (hdd_cli_beside_exe("examples/servo/ieej_v1.ini", ini, sizeof ini)) {
        fprintf(stderr, "hddyn bench servo: examples/servo/ieej_v1.ini not found beside the binary\n");
        return 2;
    }
    int have_script = hdd_cli_beside_exe("bench/servo_peer.py", script, sizeof script) == 0;
    int have_peer = have_script && system("/usr/bin/python3 -c 'import numpy, scipy' 2>/dev/null") == 0;
    hdd_scenario *sc = NULL;
    hdd_servo_job *job = NULL;
    hdd_servo_dseq *seq = NULL;
    hdd_servo_budget *bud = NULL;
    hdd_outset *os = NULL;
    double *pes = NULL;
    int code = 1;
    const size_t revs = quick ? 20 : 1000;
    char set[64];
    snprintf(set, sizeof set, "servo.revolutions=%zu", revs);
    if (hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, &err) || hdd_scenario_load_file(sc, ini, &err) ||
        hdd_scenario_set(sc, set, &err) || hdd_servo_job_create(sc, HDD_SERVO_MODELS_ALL, &job, &err))
        goto fail;
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    const hdd_servo_controller *c = hdd_servo_job_controller(job);
    const hdd_servo_timing *t = hdd_servo_job_timing(job);
    size_t ncases = hdd_servo_family_size(&p->modal), skip = hdd_servo_job_skip(job);
    printf("hddyn bench servo: IEEJ v1 example, %zu revolutions x %zu sectors, %ux multirate, %zu cases%s\n", revs,
           t->sectors, t->multirate, ncases, quick ? " (--quick: reduced sizes)" : "");

    double load0 = loadavg();
    double c0 = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    if (hdd_servo_dseq_create(hdd_servo_job_dist(job), t, &seq, &err)) goto fail;
    double dseq_cpu = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    bud = hdd_malloc(ncases * sizeof *bud);
    pes = hdd_malloc(seq->n * sizeof(double));
    if (!bud || !pes) {
        hdd_error_set(&err, HDD_ENOMEM, NULL, 0, "out of memory");
        goto fail;
    }
    int reps = quick ? 1 : REPS;
    double cpu1[REPS], wall2[REPS], cpu2[REPS];
    for (int r = 0; r < reps; r++) {
        double a = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if (hdd_servo_run_cases(p, c, t, seq, ncases, skip, 1, bud, &err)) goto fail;
        cpu1[r] = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
        double w = hdd_cli_clock_s(CLOCK_MONOTONIC);
        a = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if (hdd_servo_run_cases(p, c, t, seq, ncases, skip, 2, bud, &err)) goto fail;
        wall2[r] = hdd_cli_clock_s(CLOCK_MONOTONIC) - w;
        cpu2[r] = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
    }
    const double cpu1_med = hdd_cli_median(cpu1, (size_t)reps), wall2_med = hdd_cli_median(wall2, (size_t)reps);
    double per_case = cpu1[0] / (double)ncases;
    double nr_mean = 0, nr_worst = 0, rp_mean = 0, rp_worst = 0, pitch = hdd_servo_job_track_pitch(job);
    double to_pct = 100.0 * (p->unit == HDD_SERVO_UNIT_M ? 1.0 / pitch : 1.0);
    for (size_t i = 0; i < ncases; i++) {
        nr_mean += bud[i].nrpe_3sigma * to_pct / (double)ncases;
        rp_mean += bud[i].rpe_pp * to_pct / (double)ncases;
        nr_worst = fmax(nr_worst, bud[i].nrpe_3sigma * to_pct);
        rp_worst = fmax(rp_worst, bud[i].rpe_pp * to_pct);
    }
    printf("  disturbance sequences            %10.4f s CPU\n", dseq_cpu);
    printf("  30 cases, 1 thread               %10.4f s CPU (best of %d; median %.4f), %.3g ms per case\n", cpu1[0],
           reps, cpu1_med, per_case * 1e3);
    printf("  30 cases, 2 threads              %10.4f s wall (best of %d; median %.4f), CPU %.4f s\n", wall2[0], reps,
           wall2_med, cpu2[0]);
    double load1 = loadavg();
    if (load0 >= 0 && load1 >= 0)
        printf("  load average before / after      %10.2f / %.2f (wall-clock figures need an idle machine)\n", load0,
               load1);
    else
        printf("  load average                     n/a\n");
    printf("  budget: NRPE 3 sigma mean %.4f worst %.4f %%TP, RPE p-p mean %.4f worst %.4f %%TP\n", nr_mean, nr_worst,
           rp_mean, rp_worst);

    /* the whole per-case analysis of `hddyn servo --models all`, and its frequency domain alone */
    double fwall[REPS], fcpu[REPS];
    for (int r = 0; r < reps; r++)
        if (run_full(sc, 2, &fwall[r], &fcpu[r], &err)) goto fail;
    hdd_cli_median(fwall, (size_t)reps); /* sorts ascending: [0] best, [reps / 2] median */
    hdd_cli_median(fcpu, (size_t)reps);
    double fd_ms = NAN, fd0_ms = NAN;
    if (run_fd(job, ncases, 0, &fd_ms, &err) || run_fd(job, ncases, 1, &fd0_ms, &err)) goto fail;
    fd_ms *= 1e3;
    fd0_ms *= 1e3;
    printf("  hddyn servo --models all, 30 cases, 2 threads %8.4f s wall (best of %d; median %.4f), CPU %.4f s:\n"
           "    per case the total run, each of the 4 disturbances' runs, the closed-loop poles and the\n"
           "    frequency domain (no files written)\n",
           fwall[0], reps, fwall[reps / 2], fcpu[0]);
    printf("  frequency domain alone, 1 thread  %8.2f ms CPU per case (lifted loop, poles, margins on 20000\n"
           "    points + Brent, |S| peak, Lyapunov NRPE, spectral NRPE on 8193 points); %.2f ms without the\n"
           "    spectral cross-check (servo.nrpe_spectral_points = 0)\n",
           fd_ms, fd0_ms);

    /* the peer, on case 1 */
    double peer_cpu = NAN, peer_diff = NAN, case1_cpu = NAN;
    if (have_peer) {
        hdd_servo_sim *s = NULL;
        if (hdd_servo_sim_create(p, 0, c, t, &s, &err)) goto fail;
        double a = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        int rc = hdd_servo_sim_run(s, seq, (1u << HDD_SERVO_NSRC) - 1, pes, NULL, NULL, &err);
        case1_cpu = hdd_cli_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
        hdd_servo_sim_free(s);
        if (rc) goto fail;
        char tmpdir[4096];
        if (hdd_cli_bench_tmpdir(tmpdir, sizeof tmpdir)) {
            hdd_error_set(&err, HDD_EIO, NULL, 0, "cannot create a temporary directory");
            goto fail;
        }
        if (run_peer(script, tmpdir, job, seq, pes, &peer_cpu, &peer_diff)) {
            printf("  numpy peer failed\n");
            peer_cpu = peer_diff = NAN;
        }
        rmdir(tmpdir);
    } else {
        printf("  numpy peer skipped (no bench/servo_peer.py beside the binary, or no numpy/scipy)\n");
    }
    double ratio = peer_cpu / per_case;
    if (isfinite(peer_cpu))
        printf("  numpy peer, case 1               %10.4f s CPU; hddyn %.4f s (this run's case 1: %.4f s): %.0fx\n"
               "  peer PES - hddyn PES             %10.3g of max |PES|\n",
               peer_cpu, per_case, case1_cpu, ratio, peer_diff);

    /* with the clearance on: the pivot plant's cost per sample and per contact transition
     * (bench_pivot.c, the same measurement as `hddyn bench pivot`) */
    hdd_bench_pivot_row prow[16];
    size_t npr = 0;
    double piv_a = NAN, piv_b = NAN;
    if (hdd_bench_pivot_measure(quick, prow, &npr, &piv_a, &piv_b, &err)) goto fail;
    printf("  pivot plant (thesis arm) under the PD law, the cost against the contact transitions:\n");
    printf("    %-10s %10s %12s %12s %14s %16s\n", "r_m", "samples", "transitions", "cpu_s", "ns_per_sample",
           "fit_cpu_s");
    for (size_t i = 0; i < npr; i++) {
        char fit[32] = "-"; /* the fit is over the runs with clearance */
        if (prow[i].r_m > 0) snprintf(fit, sizeof fit, "%.4f", piv_a * prow[i].samples + piv_b * prow[i].transitions);
        printf("    %-10.3g %10.0f %12.0f %12.4f %14.1f %16s\n", prow[i].r_m, prow[i].samples, prow[i].transitions,
               prow[i].cpu_s, prow[i].ns_per_sample, fit);
    }
    printf("  pivot plant (thesis arm), r = 0  %10.1f ns per sample (the linear plant)\n", prow[0].ns_per_sample);
    printf("  pivot plant with clearance       %10.1f ns per sample + %.1f ns per contact transition (fit over r = "
           "1e-10..1e-7 m; hddyn bench pivot)\n",
           1e9 * piv_a, 1e9 * piv_b);

    char dir[4200];
    snprintf(dir, sizeof dir, "%s/servo", out_dir);
    if (hdd_outset_create(dir, &os, &err)) goto fail;
    FILE *f;
    if (hdd_outset_fopen(os, "bench_servo.json", &f, &err)) goto fail;
    char na[2][32];
    fprintf(f, "{\n  \"quick\": %s,\n  \"revolutions\": %zu,\n  \"sectors\": %zu,\n  \"multirate\": %u,\n  \"cases\": %zu,\n",
            quick ? "true" : "false", revs, t->sectors, t->multirate, ncases);
    fprintf(f, "  \"disturbances_cpu_s\": %.6g,\n", dseq_cpu);
    fprintf(f, "  \"cases_1_thread_cpu_s\": {\"best\": %.6g, \"median\": %.6g},\n", cpu1[0], cpu1_med);
    fprintf(f, "  \"cpu_s_per_case\": %.6g,\n", per_case);
    fprintf(f, "  \"cases_2_threads_wall_s\": {\"best\": %.6g, \"median\": %.6g},\n", wall2[0], wall2_med);
    if (load0 >= 0 && load1 >= 0) fprintf(f, "  \"load_average\": [%.3g, %.3g],\n", load0, load1);
    else fprintf(f, "  \"load_average\": null,\n");
    fprintf(f, "  \"servo_models_all_2_threads\": {\"wall_s\": {\"best\": %.6g, \"median\": %.6g}, \"cpu_s\": %.6g,\n"
               "    \"contains\": \"per case: the total run, each disturbance's run, the closed-loop poles, the frequency domain\"},\n",
            fwall[0], fwall[reps / 2], fcpu[0]);
    fprintf(f, "  \"frequency_domain_ms_per_case\": {\"with_spectral\": %.6g, \"without_spectral\": %.6g},\n", fd_ms,
            fd0_ms);
    fprintf(f, "  \"nrpe_3sigma_pct\": {\"mean\": %.9g, \"worst\": %.9g},\n", nr_mean, nr_worst);
    fprintf(f, "  \"rpe_pp_pct\": {\"mean\": %.9g, \"worst\": %.9g},\n", rp_mean, rp_worst);
    if (isfinite(peer_cpu)) {
        snprintf(na[0], sizeof na[0], "%.6g", peer_cpu);
        snprintf(na[1], sizeof na[1], "%.6g", ratio);
    } else {
        strcpy(na[0], "null");
        strcpy(na[1], "null");
    }
    fprintf(f, "  \"peer\": %s,\n  \"peer_cpu_s_case1\": %s,\n  \"peer_ratio_per_case\": %s,\n",
            have_peer ? "true" : "false", na[0], na[1]);
    if (isfinite(peer_diff)) fprintf(f, "  \"peer_pes_rel_diff\": %.6g,\n", peer_diff);
    else fprintf(f, "  \"peer_pes_rel_diff\": null,\n");
    char pa[32], pb[32];
    fprintf(f, "  \"pivot\": {\"linear_ns_per_sample\": %.6g, \"ns_per_sample\": %s, \"ns_per_transition\": %s,\n    \"runs\": [",
            prow[0].ns_per_sample, hdd_cli_figure(pa, sizeof pa, "%.6g", 1e9 * piv_a, 1),
            hdd_cli_figure(pb, sizeof pb, "%.6g", 1e9 * piv_b, 1));
    for (size_t i = 0; i < npr; i++)
        fprintf(f, "%s{\"r_m\": %.6g, \"samples\": %.0f, \"transitions\": %.0f, \"cpu_s\": %.6g}", i ? ", " : "",
                prow[i].r_m, prow[i].samples, prow[i].transitions, prow[i].cpu_s);
    fprintf(f, "]}\n}\n");
    if (hdd_outset_commit(os, &err)) goto fail;
    printf("  results in %s/\n", dir);
    code = 0;
fail:
    if (code) code = hdd_cli_report("bench", &err);
    hdd_outset_free(os);
    hdd_free(pes);
    hdd_free(bud);
    hdd_servo_dseq_free(seq);
    hdd_servo_job_free(job);
    hdd_scenario_free(sc);
    return code;
}
