/* test_servo_sweep.c: `hddyn servo` as a sweep model (src/servo/sweep_model.c). On the thesis
 * scenario (examples/servo/thesis.ini, 5 revolutions) a sweep over the pivot clearance and the
 * notch frequency must give, point by point, exactly the budget and margins of a servo job built
 * from the same file with the point's keys as --set's (bitwise: the same code on the same
 * numbers), evaluated through the model's own worker interface as hdd_sweep_run calls it; a notch moved away from the coupled 939 Hz mode
 * leaves the loop in contact unstable, and that point fails with HDD_EUNSTABLE instead of giving
 * numbers; a point outside a key's rule (a notch above the Nyquist frequency) is refused before
 * anything runs, naming the point; a missing file and a bad key fail with HDD_EPARSE at the file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"
#include "hddyn/sweep.h"

static const char *sets[] = {"servo.revolutions=5", "output.plots=none"};

static void thesis_path(char *buf, size_t len)
{
    const char *src = getenv("HDD_SOURCE_DIR");
    if (!src) src = HDD_SOURCE_DIR;
    snprintf(buf, len, "%s/examples/servo/thesis.ini", src);
}

static int metric(const hdd_sweep_model *m, const char *name)
{
    for (size_t k = 0; k < m->nmetrics; k++)
        if (strcmp(m->metrics[k].name, name) == 0) return (int)k;
    fail_msg("no metric %s", name);
    return -1;
}

/* the reference: one servo job from the file, the base sets and the point's assignments; its
 * budget, and the margins of its loop in contact rebuilt as the job builds it (gm, pm, crossover) */
static int direct(const char *path, const char *const *asg, size_t n, hdd_servo_budget *b, double mg[3],
                  double *pitch)
{
    hdd_scenario *sc;
    assert_int_equal(hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, NULL), 0);
    assert_int_equal(hdd_scenario_load_file(sc, path, NULL), 0);
    for (size_t i = 0; i < 2; i++) assert_int_equal(hdd_scenario_set(sc, sets[i], NULL), 0);
    for (size_t i = 0; i < n; i++) assert_int_equal(hdd_scenario_set(sc, asg[i], NULL), 0);
    hdd_servo_job *job;
    assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, NULL), 0);
    int rc = hdd_servo_job_run(job, NULL, 1, NULL);
    if (!rc) {
        hdd_servo_case cs;
        assert_int_equal(hdd_servo_job_budget(job, 0, &cs, b), 0);
        *pitch = hdd_servo_job_track_pitch(job);
        const hdd_servo_plant *p = hdd_servo_job_plant(job);
        hdd_dlti *pc;
        assert_int_equal(hdd_servo_loop_pivot_plant(&((const hdd_servo_pivot_kind *)p->kind_data)->params, &pc, NULL),
                         0);
        hdd_servo_loop *l;
        hdd_servo_loop_opts o = {0};
        assert_int_equal(hdd_servo_loop_create(pc, p->modal.delay_s, 1.0, hdd_servo_job_controller(job),
                                               hdd_servo_job_timing(job), hdd_servo_job_dist(job), &o, &l, NULL),
                         0);
        mg[0] = l->margins->gm_db;
        mg[1] = l->margins->pm_deg;
        mg[2] = l->margins->gain[0].w / (2 * M_PI);
        hdd_servo_loop_free(l);
        hdd_dlti_free(pc);
    }
    hdd_servo_job_free(job);
    hdd_scenario_free(sc);
    return rc;
}

static void test_sweep_matches_single_runs(void **state)
{
    (void)state;
    char path[1024];
    thesis_path(path, sizeof path);
    hdd_servo_sweep *s;
    hdd_error err;
    hdd_error_clear(&err);
    int rc = hdd_servo_sweep_create(path, sets, 2, &s, &err);
    if (rc) fail_msg("%s", err.msg);
    const hdd_sweep_model *m = hdd_servo_sweep_model(s);
    assert_string_equal(m->name, "servo");
    assert_non_null(strstr(hdd_servo_sweep_base(s), "pivot.r=1e-8\n"));
    hdd_sweep_plan *p;
    assert_int_equal(hdd_sweep_plan_create(hdd_servo_keys, hdd_servo_nkeys, &p, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "pivot.r=0,1e-8", &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "notch.freq_hz=939,2500", &err), 0);
    assert_int_equal(hdd_sweep_plan_finish(p, &err), 0);
    assert_int_equal(hdd_servo_sweep_check(s, p, &err), 0);
    /* the model's own interface, as the sweep runs it: a worker per thread, eval per point */
    void *wk = NULL;
    assert_int_equal(m->worker_create(m->ctx, &wk, &err), 0);
    double rows[4][16];
    int status[4];
    assert_true(m->nmetrics <= 16);
    const int inrpe = metric(m, "nrpe_3sigma_nm"), irpe = metric(m, "rpe_pp_nm"), itot = metric(m, "total_3sigma_nm"),
              ipct = metric(m, "nrpe_3sigma_pct"), igm = metric(m, "gain_margin_db"), ipm = metric(m, "phase_margin_deg"),
              ix = metric(m, "crossover_hz"), ist = metric(m, "stable");
    for (size_t i = 0; i < 4; i++) {
        char buf[4 * HDD_SWEEP_ASSIGN_MAX];
        const char *asg[2];
        hdd_sweep_plan_assign(p, i, buf, asg);
        hdd_error pe;
        hdd_error_clear(&pe);
        status[i] = m->eval(wk, asg, 2, rows[i], &pe);
        hdd_servo_budget b;
        double mg[3] = {NAN, NAN, NAN}, pitch = 0;
        int drc = direct(path, asg, 2, &b, mg, &pitch);
        const double *row = rows[i];
        print_message("point %zu (%s, %s): status %s, NRPE 3 sigma %.6g nm, RPE p-p %.6g nm\n", i, asg[0], asg[1],
                      status[i] ? hdd_strerror(status[i]) : "ok", row[inrpe], row[irpe]);
        if (strstr(asg[1], "2500")) { /* the notch off the coupled mode: unstable in contact */
            assert_int_equal(drc, HDD_EUNSTABLE);
            assert_int_equal(status[i], HDD_EUNSTABLE);
            assert_non_null(strstr(pe.msg, "unstable"));
            continue;
        }
        assert_int_equal(drc, 0);
        assert_int_equal(status[i], 0);
        assert_true(row[inrpe] == 1e9 * b.nrpe_3sigma && row[irpe] == 1e9 * b.rpe_pp &&
                    row[itot] == 1e9 * b.pes_3sigma);
        assert_true(fabs(row[ipct] - 100 * b.nrpe_3sigma / pitch) <= 1e-12 * row[ipct]);
        assert_true(row[igm] == mg[0] && row[ipm] == mg[1] && row[ix] == mg[2]);
        assert_true(row[ist] == 1);
    }
    m->worker_free(wk);
    /* the clearance adds NRPE: r = 1e-8 m against r = 0 (the notch at 939 Hz) */
    assert_true(rows[2][inrpe] > 10 * rows[0][inrpe]);
    hdd_sweep_plan_free(p);

    /* a notch above the Nyquist frequency (10 kHz): refused before anything runs */
    assert_int_equal(hdd_sweep_plan_create(hdd_servo_keys, hdd_servo_nkeys, &p, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "notch.freq_hz=939,12000", &err), 0);
    assert_int_equal(hdd_sweep_plan_finish(p, &err), 0);
    hdd_error_clear(&err);
    assert_int_equal(hdd_servo_sweep_check(s, p, &err), HDD_EPARSE);
    print_message("check: %s\n", err.msg);
    assert_non_null(strstr(err.msg, "point 1 (notch.freq_hz=12000)"));
    assert_non_null(strstr(err.msg, "Nyquist"));
    hdd_sweep_plan_free(p);
    hdd_servo_sweep_free(s);
}

static void test_bad_base(void **state)
{
    (void)state;
    hdd_servo_sweep *s = NULL;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_servo_sweep_create("/nonexistent/servo.ini", NULL, 0, &s, &err), HDD_EPARSE);
    assert_null(s);
    assert_string_equal(err.file, "/nonexistent/servo.ini");
    const char *bad[] = {"pivot.r=-1"};
    hdd_error_clear(&err);
    assert_int_equal(hdd_servo_sweep_create(NULL, bad, 1, &s, &err), HDD_EPARSE);
    assert_string_equal(err.file, "--set");
    char path[1024];
    thesis_path(path, sizeof path);
    assert_int_equal(hdd_servo_sweep_is_servo_file(path), 1);
    assert_int_equal(hdd_servo_sweep_is_servo_file("/nonexistent/servo.ini"), 0);
    hdd_servo_sweep_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_sweep_matches_single_runs),
                                       cmocka_unit_test(test_bad_base)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
