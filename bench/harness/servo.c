/* servo.c: `hddyn bench servo`, the performance figures of issue 13 in one run.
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
 *  - with the clearance on (the pivot plant of the thesis's actuator, pivot.c): each run's
 *    samples, contact transitions and CPU, and the fit of the cost per sample and per transition.
 * Timings are never asserted: tests/cli/servo_bench.sh checks that the figures are written.
 * Results in OUT/servo/bench_servo.json. */
#define _DEFAULT_SOURCE
#include "harness.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"

#define REPS 3

/* The peer's spec: the timing, case 1's plant (modes, input gain, delay, loop gain) and the
 * controller's blocks as transfer functions. 0, or -1 (a block without one: the peer takes
 * transfer functions only). */
static int peer_spec(const hdd_servo_job *job, const char *spec)
{
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    const hdd_servo_controller *c = hdd_servo_job_controller(job);
    const hdd_servo_timing *t = hdd_servo_job_timing(job);
    hdd_servo_case cs;
    hdd_servo_mode md[HDD_SERVO_MAX_MODES];
    hdd_servo_family_case(&p->modal, 0, &cs, md);
    for (size_t k = 0; k < c->nblocks; k++)
        if (!c->blocks[k].nnum) return -1;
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
        fprintf(f, "%s{\"rate\": \"%s\", \"num\": [", k ? ", " : "", b->rate == HDD_SERVO_FAST ? "fast" : "slow");
        for (size_t i = 0; i < b->nnum; i++)
            fprintf(f, "%s%.17g", i ? ", " : "", b->num[i]);
        fprintf(f, "], \"den\": [");
        for (size_t i = 0; i < b->nden; i++)
            fprintf(f, "%s%.17g", i ? ", " : "", b->den[i]);
        fprintf(f, "]}");
    }
    fprintf(f, "]}\n");
    return fclose(f) ? -1 : 0;
}

/* The peer on case 1 in tmpdir over the same disturbance sequences (the output disturbances
 * summed, the force apart): its CPU seconds and the largest difference of its PES from
 * hddyn's (pes_ref) relative to max |PES|. 0, or -1 when it failed. */
static int run_peer(const char *script, const char *tmpdir, const hdd_servo_job *job, const hdd_servo_dseq *seq,
                    const double *pes_ref, double *cpu, double *rel_diff)
{
    char spec[4200], dout[4200], force[4200], pes[4200], res[4200];
    snprintf(spec, sizeof spec, "%s/spec.json", tmpdir);
    snprintf(dout, sizeof dout, "%s/dout.bin", tmpdir);
    snprintf(force, sizeof force, "%s/force.bin", tmpdir);
    snprintf(pes, sizeof pes, "%s/pes.bin", tmpdir);
    snprintf(res, sizeof res, "%s/result.json", tmpdir);
    const char *const args[] = {spec, dout, force, pes, res};
    double *d = malloc(seq->n * sizeof(double));
    double *pp = malloc(seq->n * sizeof(double));
    int rc = d && pp ? peer_spec(job, spec) : -1;
    for (size_t n = 0; n < seq->n && !rc; n++)
        d[n] = seq->src[HDD_SERVO_SRC_RRO][n] + seq->src[HDD_SERVO_SRC_FLUTTER][n] + seq->src[HDD_SERVO_SRC_NOISE][n];
    if (!rc) rc = hdd_bench_write_raw(dout, d, seq->n);
    if (!rc) rc = hdd_bench_write_raw(force, seq->src[HDD_SERVO_SRC_FORCE], seq->nu);
    if (!rc) rc = hdd_bench_python("", script, args, 5, res, cpu);
    if (!rc) rc = hdd_bench_read_raw(pes, pp, seq->n);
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
    double w = hdd_bench_clock_s(CLOCK_MONOTONIC), c = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    rc = hdd_servo_job_run(job, NULL, threads, err);
    *wall = hdd_bench_clock_s(CLOCK_MONOTONIC) - w;
    *cpu = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c;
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
    double c = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (size_t i = 0; i < ncases; i++) {
        hdd_dlti *pc = NULL;
        hdd_servo_loop *l = NULL;
        double lg;
        int rc = hdd_servo_loop_modal_plant(&p->modal, i, &pc, &lg, err);
        if (!rc)
            rc = hdd_servo_loop_create(pc, p->modal.delay_s, lg, hdd_servo_job_controller(job),
                                       hdd_servo_job_timing(job), hdd_servo_job_dist(job), &o, &l, err);
        hdd_servo_loop_free(l);
        hdd_dlti_free(pc);
        if (rc) return rc;
    }
    *per_case = (hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c) / (double)ncases;
    return HDD_OK;
}

/* The state of one `bench servo` run, shared by its steps below. */
typedef struct servo_bench {
    int quick, reps;
    size_t revs;
    hdd_error *err;
    hdd_scenario *sc;
    hdd_servo_job *job;
    hdd_servo_dseq *seq;
    hdd_servo_budget *bud; /* per case */
    double *pes;           /* case 1's PES, for the peer */
    const hdd_servo_plant *p;
    const hdd_servo_controller *c;
    const hdd_servo_timing *t;
    size_t ncases, skip;
    double load0, load1; /* NAN: not read */
    double dseq_cpu;
    double cpu1[REPS], wall2[REPS], cpu2[REPS]; /* sorted: [0] best */
    double cpu1_med, wall2_med, per_case;
    double nr_mean, nr_worst, rp_mean, rp_worst; /* %TP */
    double fwall[REPS], fcpu[REPS];              /* sorted: [0] best, [reps / 2] median */
    double fd_ms, fd0_ms;
    int have_peer;
    char script[4200];
    struct {
        double cpu, pes_diff, case1_cpu; /* the peer's and this run's case 1 (NAN: not measured) */
    } peer;
    hdd_bench_pivot_row prow[16];
    size_t npr;
    double piv_a, piv_b;
} servo_bench;

/* The IEEJ v1 example beside the binary at the benchmark's revolutions, and its job. */
static int sb_setup(servo_bench *b)
{
    char ini[4200], set[64];
    if (hdd_bench_beside_exe("examples/servo/ieej_v1.ini", ini, sizeof ini))
        return hdd_error_set(b->err, HDD_EUSAGE, NULL, 0, "examples/servo/ieej_v1.ini not found beside the binary");
    b->have_peer =
        hdd_bench_beside_exe("bench/servo_peer.py", b->script, sizeof b->script) == 0 && hdd_bench_have_scipy();
    snprintf(set, sizeof set, "servo.revolutions=%zu", b->revs);
    int rc = hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &b->sc, b->err);
    if (!rc) rc = hdd_scenario_load_file(b->sc, ini, b->err);
    if (!rc) rc = hdd_scenario_set(b->sc, set, b->err);
    if (!rc) rc = hdd_servo_job_create(b->sc, HDD_SERVO_MODELS_ALL, &b->job, b->err);
    if (rc) return rc;
    b->p = hdd_servo_job_plant(b->job);
    b->c = hdd_servo_job_controller(b->job);
    b->t = hdd_servo_job_timing(b->job);
    b->ncases = hdd_servo_family_size(&b->p->modal);
    b->skip = hdd_servo_job_skip(b->job);
    printf("hddyn bench servo: IEEJ v1 example, %zu revolutions x %zu sectors, %ux multirate, %zu cases%s\n", b->revs,
           b->t->sectors, b->t->multirate, b->ncases, b->quick ? " (--quick: reduced sizes)" : "");
    return HDD_OK;
}

/* The disturbance sequences once, then the 30 cases on 1 and on 2 threads, and their budget. */
static int sb_cases(servo_bench *b)
{
    b->load0 = hdd_bench_loadavg();
    double c0 = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    int rc = hdd_servo_dseq_create(hdd_servo_job_dist(b->job), b->t, &b->seq, b->err);
    if (rc) return rc;
    b->dseq_cpu = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    b->bud = hdd_mem_malloc(hdd_error_allocator(b->err), b->ncases * sizeof *b->bud);
    b->pes = hdd_mem_malloc(hdd_error_allocator(b->err), b->seq->n * sizeof(double));
    if (!b->bud || !b->pes) return hdd_error_set(b->err, HDD_ENOMEM, NULL, 0, "out of memory");
    for (int r = 0; r < b->reps; r++) {
        double a = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if ((rc = hdd_servo_run_cases(b->p, b->c, b->t, b->seq, b->ncases, b->skip, 1, b->bud, b->err))) return rc;
        b->cpu1[r] = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
        double w = hdd_bench_clock_s(CLOCK_MONOTONIC);
        a = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
        if ((rc = hdd_servo_run_cases(b->p, b->c, b->t, b->seq, b->ncases, b->skip, 2, b->bud, b->err))) return rc;
        b->wall2[r] = hdd_bench_clock_s(CLOCK_MONOTONIC) - w;
        b->cpu2[r] = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
    }
    b->cpu1_med = hdd_bench_median(b->cpu1, (size_t)b->reps);
    b->wall2_med = hdd_bench_median(b->wall2, (size_t)b->reps);
    b->per_case = b->cpu1[0] / (double)b->ncases;
    const double n = (double)b->ncases, pitch = hdd_servo_job_track_pitch(b->job);
    const double to_pct = 100.0 * (b->p->unit == HDD_SERVO_UNIT_M ? 1.0 / pitch : 1.0);
    for (size_t i = 0; i < b->ncases; i++) {
        b->nr_mean += b->bud[i].nrpe_3sigma * to_pct / n;
        b->rp_mean += b->bud[i].rpe_pp * to_pct / n;
        b->nr_worst = fmax(b->nr_worst, b->bud[i].nrpe_3sigma * to_pct);
        b->rp_worst = fmax(b->rp_worst, b->bud[i].rpe_pp * to_pct);
    }
    printf("  disturbance sequences            %10.4f s CPU\n", b->dseq_cpu);
    printf("  30 cases, 1 thread               %10.4f s CPU (best of %d; median %.4f), %.3g ms per case\n", b->cpu1[0],
           b->reps, b->cpu1_med, b->per_case * 1e3);
    printf("  30 cases, 2 threads              %10.4f s wall (best of %d; median %.4f), CPU %.4f s\n", b->wall2[0],
           b->reps, b->wall2_med, b->cpu2[0]);
    b->load1 = hdd_bench_loadavg();
    if (isfinite(b->load0) && isfinite(b->load1))
        printf("  load average before / after      %10.2f / %.2f (wall-clock figures need an idle machine)\n", b->load0,
               b->load1);
    else
        printf("  load average                     n/a\n");
    printf("  budget: NRPE 3 sigma mean %.4f worst %.4f %%TP, RPE p-p mean %.4f worst %.4f %%TP\n", b->nr_mean,
           b->nr_worst, b->rp_mean, b->rp_worst);
    return HDD_OK;
}

/* The whole per-case analysis of `hddyn servo --models all`, and its frequency domain alone. */
static int sb_full(servo_bench *b)
{
    int rc;
    for (int r = 0; r < b->reps; r++)
        if ((rc = run_full(b->sc, 2, &b->fwall[r], &b->fcpu[r], b->err))) return rc;
    hdd_bench_median(b->fwall, (size_t)b->reps); /* sorts ascending: [0] best, [reps / 2] median */
    hdd_bench_median(b->fcpu, (size_t)b->reps);
    if ((rc = run_fd(b->job, b->ncases, 0, &b->fd_ms, b->err)) ||
        (rc = run_fd(b->job, b->ncases, 1, &b->fd0_ms, b->err)))
        return rc;
    b->fd_ms *= 1e3;
    b->fd0_ms *= 1e3;
    printf("  hddyn servo --models all, 30 cases, 2 threads %8.4f s wall (best of %d; median %.4f), CPU %.4f s:\n"
           "    per case the total run, each of the 4 disturbances' runs, the closed-loop poles and the\n"
           "    frequency domain (no files written)\n",
           b->fwall[0], b->reps, b->fwall[b->reps / 2], b->fcpu[0]);
    printf("  frequency domain alone, 1 thread  %8.2f ms CPU per case (lifted loop, poles, margins on 20000\n"
           "    points + Brent, |S| peak, Lyapunov NRPE, spectral NRPE on 8193 points); %.2f ms without the\n"
           "    spectral cross-check (servo.nrpe_spectral_points = 0)\n",
           b->fd_ms, b->fd0_ms);
    return HDD_OK;
}

/* The numpy peer on case 1 over the same disturbance sequences (skipped without it). */
static int sb_peer(servo_bench *b)
{
    if (!b->have_peer) {
        printf("  numpy peer skipped (no bench/servo_peer.py beside the binary, or no numpy/scipy)\n");
        return HDD_OK;
    }
    hdd_servo_sim *s = NULL;
    int rc = hdd_servo_sim_create(b->p, 0, b->c, b->t, &s, b->err);
    if (rc) return rc;
    double a = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID);
    rc = hdd_servo_sim_run(s, b->seq, (1u << HDD_SERVO_NSRC) - 1, b->pes, NULL, NULL, b->err);
    b->peer.case1_cpu = hdd_bench_clock_s(CLOCK_PROCESS_CPUTIME_ID) - a;
    hdd_servo_sim_free(s);
    char tmpdir[4096];
    if (rc || (rc = hdd_bench_tmpdir(tmpdir, sizeof tmpdir, b->err))) return rc;
    if (run_peer(b->script, tmpdir, b->job, b->seq, b->pes, &b->peer.cpu, &b->peer.pes_diff)) {
        printf("  numpy peer failed\n");
        b->peer.cpu = b->peer.pes_diff = NAN;
    }
    rmdir(tmpdir);
    if (isfinite(b->peer.cpu))
        printf("  numpy peer, case 1               %10.4f s CPU; hddyn %.4f s (this run's case 1: %.4f s): %.0fx\n"
               "  peer PES - hddyn PES             %10.3g of max |PES|\n",
               b->peer.cpu, b->per_case, b->peer.case1_cpu, b->peer.cpu / b->per_case, b->peer.pes_diff);
    return HDD_OK;
}

/* With the clearance on: the pivot plant's cost per sample and per contact transition
 * (pivot.c, the same measurement as `hddyn bench pivot`). */
static int sb_pivot(servo_bench *b)
{
    int rc = hdd_bench_pivot_measure(b->quick, b->prow, &b->npr, &b->piv_a, &b->piv_b, b->err);
    if (rc) return rc;
    printf("  pivot plant (thesis arm) under the PD law, the cost against the contact transitions:\n");
    printf("    %-10s %10s %12s %12s %14s %16s\n", "r_m", "samples", "transitions", "cpu_s", "ns_per_sample",
           "fit_cpu_s");
    for (size_t i = 0; i < b->npr; i++) {
        const hdd_bench_pivot_row *r = &b->prow[i];
        char fit[32] = "-"; /* the fit is over the runs with clearance */
        if (r->r_m > 0) snprintf(fit, sizeof fit, "%.4f", b->piv_a * r->samples + b->piv_b * r->transitions);
        printf("    %-10.3g %10.0f %12.0f %12.4f %14.1f %16s\n", r->r_m, r->samples, r->transitions, r->cpu_s,
               r->ns_per_sample, fit);
    }
    printf("  pivot plant (thesis arm), r = 0  %10.1f ns per sample (the linear plant)\n", b->prow[0].ns_per_sample);
    printf("  pivot plant with clearance       %10.1f ns per sample + %.1f ns per contact transition (fit over r = "
           "1e-10..1e-7 m; hddyn bench pivot)\n",
           1e9 * b->piv_a, 1e9 * b->piv_b);
    return HDD_OK;
}

/* bench_servo.json: a figure that was not measured is null */
static int sb_json(const servo_bench *b, hdd_outset *os)
{
    FILE *f;
    int rc = hdd_outset_fopen(os, "bench_servo.json", &f, b->err);
    if (rc) return rc;
    char fg[4][32];
    fprintf(
        f,
        "{\n  \"quick\": %s,\n  \"revolutions\": %zu,\n  \"sectors\": %zu,\n  \"multirate\": %u,\n  \"cases\": %zu,\n",
        b->quick ? "true" : "false", b->revs, b->t->sectors, b->t->multirate, b->ncases);
    fprintf(f, "  \"disturbances_cpu_s\": %.6g,\n", b->dseq_cpu);
    fprintf(f, "  \"cases_1_thread_cpu_s\": {\"best\": %.6g, \"median\": %.6g},\n", b->cpu1[0], b->cpu1_med);
    fprintf(f, "  \"cpu_s_per_case\": %.6g,\n", b->per_case);
    fprintf(f, "  \"cases_2_threads_wall_s\": {\"best\": %.6g, \"median\": %.6g},\n", b->wall2[0], b->wall2_med);
    if (isfinite(b->load0) && isfinite(b->load1))
        fprintf(f, "  \"load_average\": [%.3g, %.3g],\n", b->load0, b->load1);
    else
        fprintf(f, "  \"load_average\": null,\n");
    fprintf(f,
            "  \"servo_models_all_2_threads\": {\"wall_s\": {\"best\": %.6g, \"median\": %.6g}, \"cpu_s\": %.6g,\n"
            "    \"contains\": \"per case: the total run, each disturbance's run, the closed-loop poles, the frequency "
            "domain\"},\n",
            b->fwall[0], b->fwall[b->reps / 2], b->fcpu[0]);
    fprintf(f, "  \"frequency_domain_ms_per_case\": {\"with_spectral\": %.6g, \"without_spectral\": %.6g},\n", b->fd_ms,
            b->fd0_ms);
    fprintf(f, "  \"nrpe_3sigma_pct\": {\"mean\": %.9g, \"worst\": %.9g},\n", b->nr_mean, b->nr_worst);
    fprintf(f, "  \"rpe_pp_pct\": {\"mean\": %.9g, \"worst\": %.9g},\n", b->rp_mean, b->rp_worst);
    fprintf(f, "  \"peer\": %s,\n  \"peer_cpu_s_case1\": %s,\n  \"peer_ratio_per_case\": %s,\n",
            b->have_peer ? "true" : "false", hdd_bench_figure(fg[0], sizeof fg[0], "%.6g", b->peer.cpu, 1),
            hdd_bench_figure(fg[1], sizeof fg[1], "%.6g", b->peer.cpu / b->per_case, 1));
    fprintf(f, "  \"peer_pes_rel_diff\": %s,\n", hdd_bench_figure(fg[0], sizeof fg[0], "%.6g", b->peer.pes_diff, 1));
    fprintf(f,
            "  \"pivot\": {\"linear_ns_per_sample\": %.6g, \"ns_per_sample\": %s, \"ns_per_transition\": %s,\n    "
            "\"runs\": [",
            b->prow[0].ns_per_sample, hdd_bench_figure(fg[2], sizeof fg[2], "%.6g", 1e9 * b->piv_a, 1),
            hdd_bench_figure(fg[3], sizeof fg[3], "%.6g", 1e9 * b->piv_b, 1));
    for (size_t i = 0; i < b->npr; i++)
        fprintf(f, "%s{\"r_m\": %.6g, \"samples\": %.0f, \"transitions\": %.0f, \"cpu_s\": %.6g}", i ? ", " : "",
                b->prow[i].r_m, b->prow[i].samples, b->prow[i].transitions, b->prow[i].cpu_s);
    fprintf(f, "]}\n}\n");
    return HDD_OK;
}

int hdd_bench_servo(const hdd_bench_opts *o, hdd_error *err)
{
    servo_bench b = {.quick = o->quick,
                     .reps = o->quick ? 1 : REPS,
                     .revs = o->quick ? 20 : 1000,
                     .err = err,
                     .peer = {NAN, NAN, NAN}};
    char dir[4200];
    hdd_outset *os = NULL;
    int rc = hdd_bench_outset(o, "servo", dir, sizeof dir, &os, err);
    if (!rc) rc = sb_setup(&b);
    if (!rc) rc = sb_cases(&b);
    if (!rc) rc = sb_full(&b);
    if (!rc) rc = sb_peer(&b);
    if (!rc) rc = sb_pivot(&b);
    if (!rc) rc = sb_json(&b, os);
    if (!rc) rc = hdd_bench_commit(os, NULL, err);
    hdd_outset_free(os);
    hdd_mem_free(hdd_error_allocator(err), b.pes);
    hdd_mem_free(hdd_error_allocator(err), b.bud);
    hdd_servo_dseq_free(b.seq);
    hdd_servo_job_free(b.job);
    hdd_scenario_free(b.sc);
    return rc;
}
