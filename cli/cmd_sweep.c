/* cmd_sweep.c: `hddyn sweep [FILE] --param KEY=SPEC ... [--samples N --seed S] [-j N]
 * [--out DIR] [--resume] [--quiet]`: a parameter study of `hddyn actuator` (or, for a FILE with a
 * [plant] section, of `hddyn servo`: the servo's sweep model) on OpenMP threads and, under mpirun,
 * MPI ranks. The work is the library's sweep job (sweep.h:
 * hdd_sweep_job); the MPI communicator is libhddyn_mpi's (sweep_mpi.h), which initialises MPI
 * only when the program was started by mpirun. This file maps the arguments to the job's
 * options, shows progress on a terminal, and maps the outcome to messages and exit codes. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "hddyn/actuator.h"
#include "hddyn/servo.h"
#include "hddyn/sweep.h"
#include "hddyn/sweep_mpi.h"

#define CMD "sweep"

void hdd_cmd_sweep_help(void)
{
    printf("usage: hddyn sweep [FILE] --param KEY=SPEC [--param ...] [--set section.key=value ...]\n"
           "                   [--samples N --seed S] [-j N] [--out DIR] [--resume] [--quiet]\n"
           "                   [--plot METRIC[,METRIC...]|none] [--sync-interval SECONDS]\n"
           "                   [--models nominal|all]\n\n"
           "Runs `hddyn actuator` (same scenario FILE and --set overrides) at every point of a parameter\n"
           "study. KEY is any scenario key below (bearing.R, servo.Omega2, solver.method, ...). SPEC:\n"
           "  v1,v2,...        the listed values (numbers, or words for keys such as solver.method)\n"
           "  lin:a:b:n        n values from a to b, evenly spaced\n"
           "  log:a:b:n        n values from a to b, evenly spaced in log (a, b nonzero, same sign)\n"
           "  normal:mean:sd   Monte Carlo: a normal draw per sample (needs --samples N, --seed S)\n"
           "  uniform:a:b      Monte Carlo: a uniform draw in [a, b) per sample\n"
           "Grid parameters form their Cartesian product (first --param slowest); with Monte Carlo\n"
           "parameters each grid point has N samples, the same draws at every grid point.\n\n"
           "  -j N             OpenMP threads (default: all cores)\n"
           "  --resume         continue an interrupted sweep in DIR (it must be the same sweep)\n"
           "  --plot LIST      metrics to plot (default max_abs_Eh,max_abs_Yp; 'none': no plots)\n"
           "  --sync-interval  seconds between fdatasync of the journal (default 0.1; 0: every point)\n"
           "  mpirun -n N hddyn sweep ...   splits the points across N ranks (docs/sweep.md)\n\n"
           "outputs in DIR (default out/sweep): results.csv (point, swept keys, the summary metrics of\n"
           "hddyn actuator, status), sweep.json (the sweep's identity), journal.* (finished points),\n"
           "<metric>.png (against one swept parameter, or a colour map over two).\n\n"
           "A FILE with a [plant] section is a servo scenario: the sweep runs `hddyn servo` (the nominal case)\n"
           "at every point instead, KEY is any key of `hddyn help servo` (pivot.r, notch.freq_hz, pd.k1, ...;\n"
           "a list-valued key takes one value per point), and the metrics are rpe_pp_nm, nrpe_3sigma_nm,\n"
           "total_3sigma_nm, the same in %% of the track (_pct), nrpe_3sigma_pred_nm, gain_margin_db,\n"
           "phase_margin_deg, crossover_hz, peak_sensitivity_db, stable (default plots nrpe_3sigma_nm,rpe_pp_nm);\n"
           "an unstable closed loop is a failed point (status unstable). --models all runs every case of the\n"
           "servo's model family at each point (`hddyn servo --models all`): the metrics are then the mean and\n"
           "worst over the cases (rpe_pp_nm_mean, rpe_pp_nm_worst, nrpe_3sigma_nm_mean/_worst,\n"
           "total_3sigma_nm_mean/_worst, the same in %% of the track, nrpe_3sigma_pred_nm_mean/_worst),\n"
           "gain_margin_db_worst, phase_margin_deg_worst, peak_sensitivity_db_worst, stable, nrpe_worst_case,\n"
           "cases (default plots nrpe_3sigma_nm_worst,rpe_pp_nm_worst); one unstable case fails the point.\n"
           "exit codes: 0 every point ran, 1 a point failed or the sweep was interrupted (resume it),\n"
           "2 bad usage or input.\n\n"
           "scenario keys:\n");
    size_t n;
    const hdd_key_spec *keys = hdd_actuator_keys(&n);
    hdd_scenario_write_doc(keys, n, stdout, 0);
}

/* ---- progress on a terminal ---- */
typedef struct progress_ctx {
    int first, shown;
    int tty, resume_note, threads;
    size_t base; /* points done when the run started */
    double t0;
} progress_ctx;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The first call comes before the first point runs: the resume and thread notes; then the
 * progress line on a terminal. */
static void progress(void *ud, size_t done, size_t total)
{
    progress_ctx *c = ud;
    if (c->first) {
        c->first = 0;
        c->base = done;
        c->t0 = now_s();
        if (c->resume_note && done)
            fprintf(stderr, "hddyn sweep: resuming: %zu of %zu points already done\n", done, total);
        if (c->threads >= 0) hdd_cli_note_blas_threads("sweep", c->threads);
        return;
    }
    if (!c->tty) return;
    double elapsed = now_s() - c->t0;
    double rate = elapsed > 0 ? (double)(done - c->base) / elapsed : 0.0;
    double left = rate > 0 ? (double)(total - done) / rate : 0.0;
    fprintf(stderr, "\rhddyn sweep: %zu of %zu points (%.1f%%), %.0f points/s, %d:%02d left   ", done, total,
            total ? 100.0 * (double)done / (double)total : 100.0, rate, (int)(left / 60), (int)fmod(left, 60.0));
    c->shown = 1;
}

typedef struct sweep_args {
    hdd_cli_opts o;
    const char **params;
    size_t nparams;
    size_t samples;
    unsigned long long seed;
    int threads, resume;
    hdd_servo_models models; /* --models (a servo FILE only) */
    double sync_interval;
    const char *dir;
} sweep_args;

static int parse_uint(const char *opt, const char *v, unsigned long long max, unsigned long long *out, hdd_error *err)
{
    if (!v || !*v) return hdd_error_set(err, HDD_EUSAGE, opt, 0, "needs a value");
    int rc = hdd_parse_unsigned(v, max, out);
    if (rc == HDD_EPARSE) return hdd_error_set(err, HDD_EUSAGE, opt, 0, "'%s' is not a non-negative integer", v);
    if (rc) return hdd_error_set(err, HDD_EUSAGE, opt, 0, "'%s' is too large (at most %llu)", v, max);
    return HDD_OK;
}

static int parse_args(int argc, char **argv, sweep_args *a, hdd_error *err)
{
    static const char *const valued[] = {"--param", "--samples", "--seed",          "-j",      "--jobs",
                                         "--plot",  "--models",  "--sync-interval", NULL};
    static const char *const flags[] = {"--resume", NULL};
    memset(a, 0, sizeof *a);
    int code = hdd_cli_parse(argc, argv, valued, flags, &a->o);
    if (code) return code;
    a->params = calloc(a->o.nrest + 1, sizeof *a->params);
    if (!a->params) return 1;
    for (size_t i = 0; i + 1 < a->o.nrest; i++) {
        if (strcmp(a->o.rest[i], "--param") == 0)
            a->params[a->nparams++] = a->o.rest[++i];
        else if (strcmp(a->o.rest[i], "--resume") != 0)
            i++;
    }
    unsigned long long v;
    const char *s = hdd_cli_opt(&a->o, "--samples");
    int rc = HDD_OK;
    if (s) {
        rc = parse_uint("--samples", s, HDD_SWEEP_MAX_POINTS, &v, err);
        if (!rc && v == 0) rc = hdd_error_set(err, HDD_EUSAGE, "--samples", 0, "must be at least 1");
        a->samples = (size_t)v;
    }
    a->seed = 1;
    if (!rc && (s = hdd_cli_opt(&a->o, "--seed"))) rc = parse_uint("--seed", s, ULLONG_MAX, &a->seed, err);
    if (!rc && hdd_cli_opt(&a->o, "--seed") && !hdd_cli_opt(&a->o, "--samples"))
        rc = hdd_error_set(err, HDD_EUSAGE, "--seed", 0, "--seed needs --samples (Monte Carlo)");
    const char *j = hdd_cli_opt(&a->o, "-j");
    if (!j) j = hdd_cli_opt(&a->o, "--jobs");
    if (!rc && j) {
        rc = parse_uint("-j", j, 4096, &v, err);
        if (!rc && v == 0) rc = hdd_error_set(err, HDD_EUSAGE, "-j", 0, "must be at least 1");
        a->threads = (int)v;
    }
    a->sync_interval = 0.1;
    if (!rc && (s = hdd_cli_opt(&a->o, "--sync-interval"))) {
        if (hdd_parse_real(s, &a->sync_interval) || a->sync_interval < 0)
            rc = hdd_error_set(err, HDD_EUSAGE, "--sync-interval", 0, "'%s' is not a number of seconds >= 0", s);
    }
    a->models = HDD_SERVO_MODELS_NOMINAL;
    if (!rc && (s = hdd_cli_opt(&a->o, "--models"))) {
        if (strcmp(s, "all") == 0) a->models = HDD_SERVO_MODELS_ALL;
        else if (strcmp(s, "nominal") != 0)
            rc = hdd_error_set(err, HDD_EUSAGE, "--models", 0, "'%s' is not nominal or all", s);
        if (!rc && !(a->o.file && hdd_servo_sweep_is_servo_file(a->o.file)))
            rc = hdd_error_set(err, HDD_EUSAGE, "--models", 0, "needs a servo FILE (one with a [plant] section)");
    }
    a->resume = hdd_cli_flag(&a->o, "--resume");
    a->dir = a->o.out_dir ? a->o.out_dir : "out/sweep";
    return rc ? 2 : 0;
}

static void args_free(sweep_args *a)
{
    free(a->params);
    hdd_cli_opts_free(&a->o);
}

/* The exit code of a failed run step: this rank's message when it has one. */
static int fail_code(int rc, const hdd_error *err)
{
    return err->code ? hdd_cli_report(CMD, err) : hdd_status_exit_code(rc);
}

/* results.csv and the plots (rank 0), then what the user must know about them. */
static int write_results(const sweep_args *a, const hdd_sweep_job *job)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_outset *os = NULL;
    int rc = hdd_outset_create(a->dir, &os, &err);
    if (!rc) rc = hdd_sweep_job_write(job, os, &err);
    if (!rc) rc = hdd_outset_commit(os, &err);
    hdd_outset_free(os);
    if (rc) return hdd_cli_report(CMD, &err);
    const char *const *w;
    size_t n = hdd_sweep_job_notes(job, &w);
    for (size_t i = 0; i < n && !a->o.quiet; i++)
        fprintf(stderr, "hddyn sweep: %s\n", w[i]);
    n = hdd_sweep_job_warnings(job, &w); /* the base scenario's values far outside real drives */
    for (size_t i = 0; i < n; i++)
        fprintf(stderr, "hddyn sweep: warning: %s\n", w[i]);
    size_t npoints = hdd_sweep_job_npoints(job), failed = hdd_sweep_job_nfailed(job);
    if (failed) {
        const hdd_error *perr = hdd_sweep_job_point_error(job);
        char buf[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
        hdd_error_format(perr, buf, sizeof buf);
        fprintf(stderr, "hddyn sweep: %zu of %zu points failed (status column of results.csv)%s%s\n", failed, npoints,
                perr->code ? "; first: " : "", perr->code ? buf : "");
    }
    if (!a->o.quiet)
        printf("hddyn sweep: %zu points, %zu failed; results in %s/results.csv\n", npoints, failed, a->dir);
    return failed ? 1 : 0;
}

/* The ranks agree on `code` (this rank's exit code so far; hdd_sweep_comm_agree) and the
 * failure is said once: by rank 0 when it failed (every rank found the same fault), else by
 * each rank that failed alone, naming itself, and rank 0 says that nothing was run. */
static int start_agreed(const hdd_sweep_comm *comm, int code, const hdd_error *err, int *lead_code)
{
    int all = hdd_sweep_comm_agree(comm, code, lead_code);
    if (!all) return 0;
    if (code && err->code && (comm->rank == 0 || *lead_code == 0)) {
        char who[48];
        if (comm->rank == 0) snprintf(who, sizeof who, "%s", CMD);
        else snprintf(who, sizeof who, "%s (rank %d of %d)", CMD, comm->rank, comm->size);
        hdd_cli_report(who, err);
    } else if (!code && comm->rank == 0 && *lead_code == 0) {
        fprintf(stderr, "hddyn %s: another rank could not start (its message above); no point was run\n", CMD);
    }
    return all;
}

static int run_sweep(const sweep_args *a, const hdd_sweep_comm *comm)
{
    hdd_error err;
    hdd_error_clear(&err);
    int lead = comm->rank == 0;
    hdd_sweep_job_opts jo;
    hdd_sweep_job_opts_default(&jo);
    jo.params = a->params;
    jo.nparams = a->nparams;
    jo.samples = a->samples;
    jo.seed = (uint64_t)a->seed;
    jo.threads = a->threads;
    jo.plots = hdd_cli_opt(&a->o, "--plot");
    jo.dir = a->dir;
    jo.resume = a->resume;
    jo.sync_interval = a->sync_interval;
    jo.comm = comm->size > 1 ? comm : NULL;
    hdd_sweep_job *job = NULL;
    hdd_servo_sweep *servo = NULL; /* a servo scenario (a [plant] section): the servo's model */
    hdd_sweep_target st;
    int rc = a->o.file && hdd_servo_sweep_is_servo_file(a->o.file)
                 ? hdd_servo_sweep_create(a->o.file, a->o.sets, a->o.nsets, &servo, &err)
                 : hdd_sweep_job_create(a->o.file, a->o.sets, a->o.nsets, &jo, &job, &err);
    if (!rc && servo) rc = hdd_servo_sweep_set_models(servo, a->models, &err);
    if (!rc && servo) {
        hdd_servo_sweep_target(servo, &st);
        rc = hdd_sweep_job_create_target(&st, &jo, &job, &err);
    }
    /* every rank agrees that every one could start before the first collective of the run */
    int lead_code, all = start_agreed(comm, rc ? hdd_status_exit_code(err.code ? err.code : rc) : 0, &err, &lead_code);
    if (all) {
        hdd_sweep_job_free(job);
        hdd_servo_sweep_free(servo);
        return all;
    }
    progress_ctx pc = {
        1, 0, !a->o.quiet && isatty(2) && lead, lead && a->resume && !a->o.quiet, lead ? a->threads : -1, 0, 0.0};
    rc = hdd_sweep_job_run(job, &hdd_cli_interrupted, progress, &pc, &err);
    if (pc.shown) fputc('\n', stderr);
    int code;
    if (rc == HDD_EINTR) {
        if (lead)
            fprintf(stderr, "hddyn sweep: interrupted; finished points are in %s/journal.*: continue with --resume\n",
                    a->dir);
        code = 1;
    } else if (rc) {
        code = fail_code(rc, &err);
    } else {
        code = lead ? write_results(a, job) : hdd_sweep_job_nfailed(job) ? 1 : 0;
    }
    hdd_sweep_job_free(job);
    hdd_servo_sweep_free(servo);
    return code;
}

int hdd_cmd_sweep(int argc, char **argv)
{
    hdd_sweep_comm comm;
    hdd_error err;
    hdd_error_clear(&err);
    int on = 0;
    if (hdd_sweep_mpi_init(&argc, &argv, &comm, &on, &err)) {
        hdd_cli_report(CMD, &err);
        return 1;
    }
    sweep_args a;
    int code = parse_args(argc, argv, &a, &err), lead_code;
    code = start_agreed(&comm, code, &err, &lead_code);
    if (!code) code = run_sweep(&a, &comm);
    args_free(&a);
    hdd_sweep_mpi_finalize(on);
    return code;
}
