/* test_jobs.c: the actuator and stability jobs (actuator.h hdd_actuator_job, stability.h
 * hdd_stability_job) driven from C as a program would: create / run / write / free; their
 * results against the same computation through the lower-level API (the actuator's plan and
 * execute, hdd_stability_modes at each map point, the monodromy's eigenvalues); cancellation
 * before the start gives HDD_EINTR and nothing to write; bad options are refused at create. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "hddyn/actuator.h"
#include "hddyn/eig.h"
#include "hddyn/stability.h"
#include "support/sweep_point.h"

static const char *scratch(const char *name)
{
    static char dir[512];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hddyn_test_jobs_%s_%ld", base ? base : "/tmp", name, (long)getpid());
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    return dir;
}

static int exists(const char *dir, const char *name)
{
    char path[700];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

static hdd_scenario *actuator_scenario(const char *const *sets, size_t n)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(hdd_actuator_key_table, hdd_actuator_nkeys, &sc, &err), 0);
    for (size_t i = 0; i < n; i++)
        assert_int_equal(hdd_scenario_set(sc, sets[i], &err), 0);
    return sc;
}

/* A run too long for its history is refused at solver.revolutions, with a context (the message
 * names the key) and without one (NULL: the status alone, no crash). */
static void test_actuator_job_limit(void **state)
{
    (void)state;
    const char *sets[] = {"solver.revolutions=100000"};
    hdd_scenario *sc = actuator_scenario(sets, 1);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_job *job = NULL;
    assert_int_equal(hdd_actuator_job_create(sc, &job, &err), HDD_EPARSE);
    assert_null(job);
    assert_non_null(strstr(err.msg, "solver.revolutions"));
    assert_non_null(strstr(err.msg, "GiB of memory"));
    assert_int_equal(hdd_actuator_job_create(sc, &job, NULL), HDD_EPARSE);
    assert_null(job);
    hdd_scenario_free(sc);
}

static void test_actuator_job(void **state)
{
    (void)state;
    const char *sets[] = {"solver.revolutions=6", "metrics.steady_revs=3", "bearing.R=1e-3", "output.plots=false"};
    hdd_scenario *sc = actuator_scenario(sets, 4);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_job *job = NULL;
    assert_int_equal(hdd_actuator_job_create(sc, &job, &err), 0);
    assert_null(hdd_actuator_job_result(job));
    assert_int_equal(hdd_actuator_job_write(job, NULL, &err), HDD_EINVAL); /* before a run */
    hdd_error_clear(&err);
    /* the same run through params / plan / work / execute */
    hdd_actuator_params p;
    hdd_actuator_options o;
    assert_int_equal(hdd_actuator_params_from_scenario(sc, &p, &o, NULL, &err), 0);
    hdd_scenario_free(sc); /* the job keeps what it needs */
    assert_true(hdd_actuator_job_params(job)->nd.R == p.nd.R);
    o.keep_history = 1;
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *w = NULL;
    assert_int_equal(hdd_actuator_plan_create(&p, &o, &plan, &err), 0);
    assert_int_equal(hdd_actuator_work_create(plan, &w, &err), 0);
    assert_int_equal(hdd_actuator_execute(plan, w, NULL, NULL, &err), 0);
    assert_int_equal(hdd_actuator_job_run(job, NULL, &err), 0);
    const hdd_actuator_result *a = hdd_actuator_job_result(job), *b = hdd_actuator_work_result(w);
    assert_non_null(a);
    assert_true(a->summary.max_abs_Eh == b->summary.max_abs_Eh);
    assert_true(a->summary.max_abs_Yp == b->summary.max_abs_Yp);
    assert_int_equal(a->summary.events, b->summary.events);
    assert_int_equal(a->summary.vibration_type, HDD_ACTUATOR_FUNDAMENTAL_IMPACT);
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(plan);
    /* written */
    const char *dir = scratch("act");
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &err), 0);
    assert_int_equal(hdd_actuator_job_write(job, os, &err), 0);
    assert_int_equal(hdd_outset_commit(os, &err), 0);
    hdd_outset_free(os);
    assert_true(exists(dir, "summary.json") && exists(dir, "history.csv") && exists(dir, "events.csv"));
    assert_false(exists(dir, "Yp.png")); /* output.plots = false */
    char buf[4096];
    FILE *m = fmemopen(buf, sizeof buf, "w");
    hdd_actuator_job_print(job, m);
    fclose(m);
    assert_non_null(strstr(buf, "fundamental_impact"));
    /* cancelled before the start: HDD_EINTR, no result to write */
    volatile hdd_cancel_flag flag = 1;
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_job_run(job, &flag, &err), HDD_EINTR);
    assert_null(hdd_actuator_job_result(job));
    hdd_error_clear(&err);
    assert_int_equal(hdd_actuator_job_write(job, NULL, &err), HDD_EINVAL);
    hdd_actuator_job_free(job);
    hdd_actuator_job_free(NULL);
    /* a run larger than the limits: refused at create as bad input, named at solver.revolutions */
    const char *big[] = {"solver.revolutions=1e6", "solver.dt=1e-6"};
    sc = actuator_scenario(big, 2);
    hdd_error_clear(&err);
    job = (hdd_actuator_job *)sc;
    assert_int_equal(hdd_actuator_job_create(sc, &job, &err), HDD_EPARSE);
    assert_null(job);
    assert_non_null(strstr(err.msg, "revolutions"));
    hdd_scenario_free(sc);
}

/* progress of a stability run: (done, total) seen by the callback, and a cancel it may raise */
typedef struct stab_progress {
    size_t calls, last, total, stop_at;
    int monotonic;
    volatile hdd_cancel_flag *cancel;
} stab_progress;

static void stab_progress_fn(void *ud, size_t done, size_t total)
{
    stab_progress *p = ud;
    p->monotonic &= done >= p->last && (p->calls == 0 || total == p->total) && done <= total;
    p->calls++;
    p->last = done;
    p->total = total;
    if (p->cancel && done >= p->stop_at) *p->cancel = 1;
}

/* The job's map, bifurcation and vibration-map views against the computation they come from
 * (hdd_stability_modes at each map point; the bifurcation's samples at whole revolutions of
 * the point's own run, hdd_stability_bifurcation); the progress callback's points add up to
 * the parts' points (6 map + 1 orbit + 3 bifurcation + 4 vibration map); a cancel raised from
 * the callback during the bifurcation stops the run with HDD_EINTR and nothing to write. */
static void test_stability_job_views(void **state)
{
    (void)state;
    hdd_stability_job_opts o;
    hdd_stability_job_opts_default(&o);
    o.map_x = "servo.Omega2=lin:2:40:3";
    o.map_y = "servo.eta2=0,30";
    o.bif = "bearing.R=0,1e-3,1e-1";
    o.vmap_x = "bearing.R=0,1e-1";
    o.vmap_y = "bearing.zeta=0.05,0.2";
    o.bif_transient_revs = 5;
    o.bif_samples = 2;
    o.orbit_transient_revs = 10;
    o.orbit_max_period = 2;
    o.threads = 2;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_stability_job *job = NULL;
    assert_int_equal(hdd_stability_job_create(NULL, NULL, 0, &o, &job, &err), 0);
    const double *least, *Yp, *Eh, *type;
    const int *status;
    size_t ns;
    const hdd_sweep_results *res;
    const hdd_sweep_model *model;
    assert_null(hdd_stability_job_map(job, &least)); /* before a run */
    stab_progress pr = {0, 0, 0, 0, 1, NULL};
    assert_int_equal(hdd_stability_job_run(job, NULL, stab_progress_fn, &pr, &err), 0);
    assert_true(pr.monotonic && pr.calls >= 2);
    assert_int_equal(pr.total, 6 + 1 + 3 + 4);
    assert_int_equal(pr.last, pr.total);
    const hdd_sweep_plan *mp = hdd_stability_job_map(job, &least);
    assert_non_null(mp);
    assert_int_equal(hdd_sweep_plan_npoints(mp), 6);
    hdd_sweep_actuator *act = NULL;
    assert_int_equal(hdd_sweep_actuator_create(NULL, NULL, 0, &act, &err), 0);
    for (size_t i = 0; i < 6; i++) {
        hdd_actuator_params p;
        hdd_actuator_options ao;
        sweep_point_params(act, mp, i, &p, &ao);
        hdd_stability_mode m[4];
        assert_int_equal(hdd_stability_modes(&p, 1, m, &err), 0);
        assert_true(hdd_stability_least_damping(m) == least[i]);
    }
    const hdd_sweep_plan *bp = hdd_stability_job_bifurcation(job, &ns, &Yp, &Eh, &status);
    assert_non_null(bp);
    assert_int_equal(ns, 2);
    assert_int_equal(hdd_sweep_plan_npoints(bp), 3);
    double y2[6], e2[6];
    int st2[3];
    hdd_stability_bif_opts bo;
    hdd_stability_bif_opts_default(&bo);
    bo.transient_revs = 5;
    bo.nsamples = 2;
    bo.threads = 1;
    assert_int_equal(hdd_stability_bifurcation(act, bp, &bo, y2, e2, st2, NULL, &err), 0);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(status[i], 0);
        assert_int_equal(st2[i], 0);
    }
    assert_memory_equal(Yp, y2, sizeof y2);
    assert_memory_equal(Eh, e2, sizeof e2);
    const hdd_sweep_plan *vp = hdd_stability_job_vibration_map(job, &type, &res, &model);
    assert_non_null(vp);
    assert_int_equal(res->npoints, 4);
    assert_int_equal(res->nmetrics, model->nmetrics);
    for (size_t i = 0; i < 4; i++) {
        /* bearing.R = 0 never leaves contact: sinusoidal */
        if (hdd_sweep_plan_value(vp, i, 0) == 0) assert_true(type[i] == (double)HDD_ACTUATOR_SINUSOIDAL);
    }
    /* the diagram cancelled from its own callback after its first point (one thread): that
     * point's samples stand, the others are NAN with HDD_EINTR, and so is the return */
    volatile hdd_cancel_flag flag = 0;
    stab_progress pb = {0, 0, 0, 1, 1, &flag};
    bo.cancel = &flag;
    bo.progress = stab_progress_fn;
    bo.progress_ud = &pb;
    assert_int_equal(hdd_stability_bifurcation(act, bp, &bo, y2, e2, st2, NULL, &err), HDD_EINTR);
    assert_true(pb.monotonic && pb.last == 1 && pb.total == 3);
    assert_int_equal(st2[0], 0);
    assert_true(y2[0] == Yp[0] && y2[1] == Yp[1]);
    assert_true(st2[1] == HDD_EINTR && st2[2] == HDD_EINTR && isnan(y2[2]) && isnan(e2[5]));
    /* the job cancelled from its callback (at its first call): HDD_EINTR after the part that
     * runs, nothing to write */
    flag = 0;
    stab_progress pc = {0, 0, 0, 0, 1, &flag};
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_job_run(job, &flag, stab_progress_fn, &pc, &err), HDD_EINTR);
    assert_true(pc.last < pc.total);
    assert_null(hdd_stability_job_map(job, &least));
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_job_write(job, NULL, &err), HDD_EINVAL);
    hdd_sweep_actuator_free(act);
    hdd_stability_job_free(job);
}

static void test_stability_job(void **state)
{
    (void)state;
    const char *sets[] = {"bearing.R=1e-3"};
    hdd_stability_job_opts o;
    hdd_stability_job_opts_default(&o);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_parts_parse("modes,map,orbit", &o.parts, &err), 0);
    assert_int_equal(o.parts, HDD_STABILITY_MODES | HDD_STABILITY_MAP | HDD_STABILITY_ORBIT);
    o.map_x = "servo.Omega2=lin:2:40:4";
    o.map_y = "servo.eta2=0,30";
    o.orbit_transient_revs = 20;
    o.orbit_max_period = 2;
    hdd_stability_job *job = NULL;
    assert_int_equal(hdd_stability_job_create(NULL, sets, 1, &o, &job, &err), 0);
    /* cancelled before the start */
    volatile hdd_cancel_flag flag = 1;
    assert_int_equal(hdd_stability_job_run(job, &flag, NULL, NULL, &err), HDD_EINTR);
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_job_write(job, NULL, &err), HDD_EINVAL);
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_job_run(job, NULL, NULL, NULL, &err), 0);
    /* the contact regime's two modes: about 1201 and 199 Hz (docs/theory.md 0.1) */
    const hdd_stability_mode *mc = hdd_stability_job_modes(job, 1);
    assert_true(fabs(mc[0].freq_hz - 1201) < 2 && fabs(mc[2].freq_hz - 199) < 2);
    /* the orbit at R = 1e-3: period 1, stable; its multipliers are the monodromy's eigenvalues */
    const hdd_floquet_result *fr = hdd_stability_job_orbit(job);
    assert_non_null(fr);
    assert_false(hdd_stability_job_orbit_failed(job));
    assert_int_equal(fr->period_rev, 1);
    assert_true(fr->stable && fr->max_modulus < 1);
    double re[4], im[4];
    assert_int_equal(hdd_eig_values(4, fr->monodromy, re, im, &err), 0);
    for (int i = 0; i < 4; i++) {
        int match = 0;
        for (int k = 0; k < 4; k++)
            match |= hypot(re[k] - fr->mult_re[i], im[k] - fr->mult_im[i]) < 1e-12 * (1 + fr->max_modulus);
        assert_true(match);
    }
    /* written: the map's CSV holds least damping ratios that hdd_stability_modes gives at its points */
    const char *dir = scratch("stab");
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &err), 0);
    assert_int_equal(hdd_stability_job_write(job, os, &err), 0);
    assert_int_equal(hdd_outset_commit(os, &err), 0);
    hdd_outset_free(os);
    assert_true(exists(dir, "summary.json") && exists(dir, "modes.csv") && exists(dir, "stability_map.csv") &&
                exists(dir, "stability_map.png"));
    assert_false(exists(dir, "bifurcation.csv"));
    char path[700];
    snprintf(path, sizeof path, "%s/stability_map.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[256];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "servo.Omega2,servo.eta2,least_damping_ratio\n");
    size_t rows = 0;
    hdd_sweep_actuator *act = NULL;
    assert_int_equal(hdd_sweep_actuator_create(NULL, sets, 1, &act, &err), 0);
    while (fgets(line, sizeof line, f)) {
        double w2, e2, least;
        assert_int_equal(sscanf(line, "%lf,%lf,%lf", &w2, &e2, &least), 3);
        char a1[64], a2[64];
        snprintf(a1, sizeof a1, "servo.Omega2=%.17g", w2);
        snprintf(a2, sizeof a2, "servo.eta2=%.17g", e2);
        const char *as[] = {a1, a2};
        hdd_actuator_params p;
        hdd_actuator_options ao;
        assert_int_equal(hdd_sweep_actuator_params(act, as, 2, &p, &ao, &err), 0);
        hdd_stability_mode m[4];
        assert_int_equal(hdd_stability_modes(&p, 1, m, &err), 0);
        assert_true(hdd_stability_least_damping(m) == least);
        rows++;
    }
    fclose(f);
    assert_int_equal(rows, 8);
    hdd_sweep_actuator_free(act);
    hdd_stability_job_free(job);
    hdd_stability_job_free(NULL);
    /* bad options: refused at create */
    hdd_stability_job_opts_default(&o);
    o.bif_samples = 0;
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_job_create(NULL, NULL, 0, &o, &job, &err), HDD_EINVAL);
    assert_null(job);
    hdd_stability_job_opts_default(&o);
    o.vmap_y = "solver.method=exact,cvode"; /* words: no map */
    hdd_error_clear(&err);
    assert_int_not_equal(hdd_stability_job_create(NULL, NULL, 0, &o, &job, &err), 0);
    assert_null(job);
    hdd_error_clear(&err);
    assert_int_equal(hdd_stability_parts_parse("modes,foo", &o.parts, &err), HDD_EUSAGE);
    assert_non_null(strstr(err.msg, "unknown part 'foo'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_actuator_job), cmocka_unit_test(test_actuator_job_limit), cmocka_unit_test(test_stability_job),
                                       cmocka_unit_test(test_stability_job_views)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
