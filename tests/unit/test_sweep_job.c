/* test_sweep_job.c: the sweep job (sweep.h, hdd_sweep_job) driven from C as a program would:
 * create / run / write / free over a target of our own (a closed-form model, so every metric
 * is known), cancellation before the start (HDD_EINTR, nothing written), a run cancelled
 * midway and resumed from its journal (the same table as an uninterrupted run, no point run
 * twice), the refusal of a fresh start over an unfinished sweep, the progress callback's
 * counts, and the actuator's job (the default target) against the actuator run directly. */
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
#include "hddyn/sweep.h"
#include "support/files.h"
#include "support/toy_sweep.h"

/* the model: support/toy_sweep.h (f = a^2 + b, n = the assignments; f > 1e3 fails) */

static const char *scratch(const char *name)
{
    static char dir[512];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hddyn_test_sweep_job_%s_%ld", base ? base : "/tmp", name, (long)getpid());
    return dir;
}

static void rm_dir(const char *dir)
{
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

typedef struct progress_log {
    size_t calls, first, last, total, backwards;
} progress_log;

static void log_progress(void *ud, size_t done, size_t total)
{
    progress_log *l = ud;
    if (l->calls == 0) l->first = done;
    if (l->calls && done < l->last) l->backwards++;
    l->calls++;
    l->last = done;
    l->total = total;
}

/* create, run in memory, results, write into an output set, free */
static void test_job_in_memory(void **state)
{
    (void)state;
    toy_ctx c = {0};
    hdd_sweep_model m = toy_model(&c);
    hdd_sweep_target t = toy_target(&m);
    const char *params[] = {"p.a=lin:0:4:5", "p.b=0,10,2000"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 2;
    o.threads = 2;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = NULL;
    assert_int_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), 0);
    assert_int_equal(hdd_sweep_job_npoints(job), 15);
    assert_non_null(strstr(hdd_sweep_job_identity(job), "model toy"));
    /* write before a run: refused */
    assert_int_equal(hdd_sweep_job_write(job, NULL, &err), HDD_EINVAL);
    hdd_error_clear(&err);
    progress_log pl = {0, 0, 0, 0, 0};
    assert_int_equal(hdd_sweep_job_run(job, NULL, log_progress, &pl, &err), 0);
    assert_int_equal(c.evals, 15);
    /* progress: first before any point (0 done), never backwards, last = total = 15 */
    assert_true(pl.calls >= 2);
    assert_int_equal(pl.first, 0);
    assert_int_equal(pl.backwards, 0);
    assert_int_equal(pl.last, 15);
    assert_int_equal(pl.total, 15);
    const hdd_sweep_results *r = hdd_sweep_job_results(job);
    const hdd_sweep_plan *p = hdd_sweep_job_plan(job);
    size_t failed = 0;
    for (size_t i = 0; i < 15; i++) {
        double a = hdd_sweep_plan_value(p, i, 0), b = hdd_sweep_plan_value(p, i, 1);
        assert_true(r->done[i]);
        if (b == 2000) {
            assert_int_equal(r->status[i], HDD_ENOCONV);
            failed++;
        } else {
            assert_int_equal(r->status[i], 0);
            assert_true(r->metrics[i * 2] == a * a + b);
        }
    }
    assert_int_equal(hdd_sweep_job_nfailed(job), failed);
    assert_int_equal(hdd_sweep_job_point_error(job)->code, HDD_ENOCONV);
    assert_int_equal(hdd_sweep_job_resumed(job), 0);
    /* written: results.csv and the colour map of f over a and b */
    const char *dir = scratch("mem");
    rm_dir(dir);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &err), 0);
    assert_int_equal(hdd_sweep_job_write(job, os, &err), 0);
    assert_int_equal(hdd_outset_commit(os, &err), 0);
    hdd_outset_free(os);
    char path[600];
    snprintf(path, sizeof path, "%s/results.csv", dir);
    char *csv = test_slurp(path, NULL);
    assert_non_null(csv);
    assert_true(strncmp(csv, "point,p.a,p.b,f,n,status\n0,0,0,0,2,ok\n", 38) == 0);
    assert_non_null(strstr(csv, "\n14,4,2000,,,no convergence\n")); /* a failed point: empty cells, its status */
    free(csv);
    snprintf(path, sizeof path, "%s/f.png", dir);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    /* in memory: no manifest, no journal */
    snprintf(path, sizeof path, "%s/sweep.json", dir);
    assert_int_not_equal(stat(path, &st), 0);
    hdd_sweep_job_free(job);
    hdd_sweep_job_free(NULL);
    rm_dir(dir);
}

/* cancelled before the start: HDD_EINTR, no point run, the directory not even made */
static void test_job_cancel_before_start(void **state)
{
    (void)state;
    toy_ctx c = {0};
    hdd_sweep_model m = toy_model(&c);
    hdd_sweep_target t = toy_target(&m);
    const char *params[] = {"p.a=lin:0:1:10"};
    const char *dir = scratch("cancel");
    rm_dir(dir);
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    o.dir = dir;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = NULL;
    assert_int_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), 0);
    /* the table exists before any run: every point not done, its metrics NAN */
    const hdd_sweep_results *r = hdd_sweep_job_results(job);
    assert_non_null(r);
    assert_int_equal(r->npoints, 10);
    assert_int_equal(r->nmetrics, 2);
    assert_int_equal(hdd_sweep_results_count_done(r), 0);
    for (size_t i = 0; i < 10; i++) assert_true(isnan(r->metrics[2 * i]) && r->status[i] == 0);
    volatile hdd_cancel_flag flag = 1;
    progress_log pl = {0, 0, 0, 0, 0};
    assert_int_equal(hdd_sweep_job_run(job, &flag, log_progress, &pl, &err), HDD_EINTR);
    assert_int_equal(err.code, HDD_EINTR);
    assert_int_equal(c.evals, 0);
    assert_int_equal(pl.calls, 0);
    assert_ptr_equal(hdd_sweep_job_results(job), r); /* the same table, still empty */
    assert_int_equal(hdd_sweep_results_count_done(r), 0);
    struct stat st;
    assert_int_not_equal(stat(dir, &st), 0); /* nothing written */
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_write(job, NULL, &err), HDD_EINVAL);
    hdd_sweep_job_free(job);
}

static hdd_sweep_job *dir_job(const hdd_sweep_target *t, const char *dir, int resume, int threads, hdd_error *err)
{
    static const char *params[] = {"p.a=lin:0:9:10", "p.b=0,1,2"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 2;
    o.dir = dir;
    o.resume = resume;
    o.threads = threads;
    o.sync_interval = 0;
    o.plots = "none";
    hdd_sweep_job *job = NULL;
    assert_int_equal(hdd_sweep_job_create_target(t, &o, &job, err), 0);
    return job;
}

/* cancelled midway, then resumed from the journal: the same table as an uninterrupted run,
 * each point run once; a fresh start over the unfinished sweep is refused */
static void test_job_resume(void **state)
{
    (void)state;
    volatile hdd_cancel_flag flag = 0;
    toy_ctx c = {.cancel_after = 7, .cancel = &flag};
    hdd_sweep_model m = toy_model(&c);
    hdd_sweep_target t = toy_target(&m);
    const char *dir = scratch("resume");
    rm_dir(dir);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = dir_job(&t, dir, 0, 1, &err);
    assert_int_equal(hdd_sweep_job_run(job, &flag, NULL, NULL, &err), HDD_EINTR);
    int first = c.evals;
    assert_true(first >= 7 && first < 30);
    /* the partial table: exactly the points run (one thread, each journaled), each f = a^2 + b */
    const hdd_sweep_results *part = hdd_sweep_job_results(job);
    assert_int_equal(hdd_sweep_results_count_done(part), (size_t)first);
    for (size_t i = 0; i < part->npoints; i++) {
        const double a = hdd_sweep_plan_value(hdd_sweep_job_plan(job), i, 0);
        const double b = hdd_sweep_plan_value(hdd_sweep_job_plan(job), i, 1);
        if (part->done[i]) assert_true(part->metrics[2 * i] == a * a + b);
        else assert_true(isnan(part->metrics[2 * i]));
    }
    hdd_sweep_job_free(job);
    char path[600];
    snprintf(path, sizeof path, "%s/results.csv", dir);
    struct stat st;
    assert_int_not_equal(stat(path, &st), 0);

    /* a fresh start over it: refused, nothing touched */
    hdd_error_clear(&err);
    job = dir_job(&t, dir, 0, 1, &err);
    assert_int_equal(hdd_sweep_job_run(job, NULL, NULL, NULL, &err), HDD_EUSAGE);
    assert_non_null(strstr(err.msg, "unfinished sweep"));
    hdd_sweep_job_free(job);
    assert_int_equal(c.evals, first);

    /* resumed: the rest only */
    flag = 0;
    c.cancel = NULL;
    hdd_error_clear(&err);
    job = dir_job(&t, dir, 1, 2, &err);
    progress_log pl = {0, 0, 0, 0, 0};
    assert_int_equal(hdd_sweep_job_run(job, &flag, log_progress, &pl, &err), 0);
    assert_int_equal(hdd_sweep_job_resumed(job), (size_t)first);
    assert_int_equal(c.evals, 30); /* no point twice */
    assert_int_equal(pl.first, (size_t)first);
    assert_int_equal(pl.last, 30);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &err), 0);
    assert_int_equal(hdd_sweep_job_write(job, os, &err), 0);
    assert_int_equal(hdd_outset_commit(os, &err), 0);
    hdd_outset_free(os);
    hdd_sweep_job_free(job);
    char *resumed = test_slurp(path, NULL);

    /* an uninterrupted run in memory gives the same file */
    hdd_sweep_job *whole = dir_job(&t, NULL, 0, 1, &err);
    assert_int_equal(hdd_sweep_job_run(whole, NULL, NULL, NULL, &err), 0);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(hdd_sweep_write_csv(f, hdd_sweep_job_plan(whole), hdd_sweep_job_model(whole),
                                         hdd_sweep_job_results(whole), &err),
                     0);
    fclose(f);
    assert_string_equal(resumed, buf);
    free(buf);
    free(resumed);
    hdd_sweep_job_free(whole);

    /* a resume with other settings: refused as a different sweep */
    hdd_sweep_target t2 = t;
    t2.base = "p.a=1\np.b=1\n";
    hdd_error_clear(&err);
    job = dir_job(&t2, dir, 1, 1, &err);
    assert_int_equal(hdd_sweep_job_run(job, NULL, NULL, NULL, &err), HDD_EPARSE);
    assert_non_null(strstr(err.msg, "different sweep"));
    hdd_sweep_job_free(job);
    rm_dir(dir);
}

/* bad options and plot lists are refused at create */
static void test_job_bad_options(void **state)
{
    (void)state;
    toy_ctx c = {0};
    hdd_sweep_model m = toy_model(&c);
    hdd_sweep_target t = toy_target(&m);
    const char *params[] = {"p.a=lin:0:1:3"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = (hdd_sweep_job *)&c;
    o.plots = "f,nope";
    assert_int_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), HDD_EUSAGE);
    assert_null(job);
    assert_non_null(strstr(err.msg, "unknown metric 'nope' (metrics: f, n; or none)"));
    o.plots = NULL;
    o.resume = 1; /* a resume without a directory */
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), HDD_EINVAL);
    o.resume = 0;
    o.nparams = 0; /* no parameter */
    hdd_error_clear(&err);
    assert_int_not_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), 0);
    /* words cannot be plotted: a note, no plots */
    const hdd_key_spec wk[] = {{"p", "a", HDD_KEY_ENUM, "", "x", 0, 0, 0, "x|y", NULL, "a", 0, 0}};
    t.keys = wk;
    t.nkeys = 1;
    const char *words[] = {"p.a=x,y"};
    o.params = words;
    o.nparams = 1;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_create_target(&t, &o, &job, &err), 0);
    const char *const *notes;
    assert_int_equal(hdd_sweep_job_notes(job, &notes), 1);
    assert_string_equal(notes[0], "p.a takes words: no plots");
    hdd_sweep_job_free(job);
}

/* the default target: each point is the actuator run with the point's keys */
static void test_job_actuator(void **state)
{
    (void)state;
    const char *sets[] = {"solver.revolutions=4", "metrics.steady_revs=2"};
    const char *params[] = {"bearing.R=0,1e-3,1e-1"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    o.threads = 2;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = NULL;
    assert_int_equal(hdd_sweep_job_create(NULL, sets, 2, &o, &job, &err), 0);
    assert_int_equal(hdd_sweep_job_run(job, NULL, NULL, NULL, &err), 0);
    assert_int_equal(hdd_sweep_job_nfailed(job), 0);
    const hdd_sweep_results *r = hdd_sweep_job_results(job);
    const hdd_sweep_model *m = hdd_sweep_job_model(job);
    assert_string_equal(m->metrics[1].name, "max_abs_Eh");
    /* the same run through the actuator's own API */
    hdd_sweep_actuator *a = NULL;
    assert_int_equal(hdd_sweep_actuator_create(NULL, sets, 2, &a, &err), 0);
    const char *rs[] = {"bearing.R=0", "bearing.R=0.001", "bearing.R=0.1"};
    for (size_t i = 0; i < 3; i++) {
        hdd_actuator_params p;
        hdd_actuator_options ao;
        assert_int_equal(hdd_sweep_actuator_params(a, &rs[i], 1, &p, &ao, &err), 0);
        ao.keep_history = 0;
        hdd_actuator_plan *plan = NULL;
        hdd_actuator_work *w = NULL;
        assert_int_equal(hdd_actuator_plan_create(&p, &ao, &plan, &err), 0);
        assert_int_equal(hdd_actuator_work_create(plan, &w, &err), 0);
        assert_int_equal(hdd_actuator_execute(plan, w, NULL, NULL, &err), 0);
        const hdd_actuator_summary *s = &hdd_actuator_work_result(w)->summary;
        assert_true(r->metrics[i * m->nmetrics + 0] == s->max_abs_Yp);
        assert_true(r->metrics[i * m->nmetrics + 1] == s->max_abs_Eh);
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(plan);
    }
    /* R = 0: the bearing never leaves contact */
    assert_true(r->metrics[0 * m->nmetrics + 3] == 1.0);
    hdd_sweep_actuator_free(a);
    hdd_sweep_job_free(job);
    /* a bad point is refused at create, naming it */
    const char *bad[] = {"bearing.R=1e-3,-1"};
    o.params = bad;
    hdd_error_clear(&err);
    assert_int_not_equal(hdd_sweep_job_create(NULL, sets, 2, &o, &job, &err), 0);
    assert_null(job);
}

/* The base scenario as INI text: the same sweep as from a file holding the text (bit for
 * bit, and the same identity), and a bad line is named "name:line" as a file's would be. */
static void test_job_text(void **state)
{
    (void)state;
    const char *text = "# base\n[solver]\nrevolutions = 4\n[metrics]\nsteady_revs = 2\n";
    const char *base = getenv("TMPDIR");
    char path[512];
    snprintf(path, sizeof path, "%s/hddyn_test_sweep_text_%ld.ini", base ? base : "/tmp", (long)getpid());
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    const char *params[] = {"bearing.R=0,1e-3,1e-1"};
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 1;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *jf = NULL, *jt = NULL;
    assert_int_equal(hdd_sweep_job_create(path, NULL, 0, &o, &jf, &err), 0);
    assert_int_equal(hdd_sweep_job_create_text(path, text, NULL, 0, &o, &jt, &err), 0);
    assert_string_equal(hdd_sweep_job_identity(jf), hdd_sweep_job_identity(jt));
    assert_int_equal(hdd_sweep_job_run(jf, NULL, NULL, NULL, &err), 0);
    assert_int_equal(hdd_sweep_job_run(jt, NULL, NULL, NULL, &err), 0);
    const hdd_sweep_results *rf = hdd_sweep_job_results(jf), *rt = hdd_sweep_job_results(jt);
    assert_int_equal(rf->npoints, 3);
    assert_memory_equal(rf->metrics, rt->metrics, rf->npoints * rf->nmetrics * sizeof(double));
    hdd_sweep_job_free(jf);
    hdd_sweep_job_free(jt);
    remove(path);
    /* errors name the text's name and line */
    const char *bad = "[solver]\nrevolutions = 4\n[bearing]\nR = abc\n";
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_create_text("base.ini", bad, NULL, 0, &o, &jt, &err), HDD_EPARSE);
    assert_null(jt);
    assert_string_equal(err.file, "base.ini");
    assert_int_equal(err.line, 4);
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_create_text(NULL, bad, NULL, 0, &o, &jt, &err), HDD_EPARSE);
    assert_string_equal(err.file, "<text>");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_job_in_memory), cmocka_unit_test(test_job_cancel_before_start),
        cmocka_unit_test(test_job_resume),    cmocka_unit_test(test_job_bad_options),
        cmocka_unit_test(test_job_actuator),  cmocka_unit_test(test_job_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
