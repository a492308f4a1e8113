/* test_alloc_dlti.c: the caller's-context allocator (docs/api.md "Memory") in the discrete LTI
 * systems (dlti.h), the actuator (plan, workspace, job: actuator.h), the sweep (plan, results,
 * journal, job: sweep.h) and the stability job (stability.h).
 *
 * Each object is created under a checking allocator A (support/tag_alloc.h), used by later
 * calls whose contexts carry other allocators B and C, and freed: A made blocks, every block a
 * later call made for itself came back to B or C before the call returned, a new object a call
 * returns is its context's (its blocks carry that allocator's tag), and after the frees no
 * allocator holds a block. A block freed through the wrong allocator aborts inside tag_alloc.
 * Where the sweep and the stability maps run points on two threads, the points' memory comes
 * from the job's allocator (the one its plans were made with). Failure injection (the n-th
 * block request of an allocator fails, n = 1, 2, ... until the call succeeds) shows that every
 * failing path returns HDD_ENOMEM (or the error it maps to) and leaks nothing. Results made
 * under a tag allocator equal, bit for bit, those made under the default one. */
#include <complex.h>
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
#include "hddyn/dlti.h"
#include "hddyn/io.h"
#include "hddyn/stability.h"
#include "hddyn/sweep.h"
#include "support/tag_alloc.h"
#include "support/threads.h"

#define LIVE(t) atomic_load(&(t).live)
#define NALLOC(t) (atomic_load(&(t).nalloc) + atomic_load(&(t).nrealloc))

static const char *scratch(const char *name)
{
    static char dir[512];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hddyn_test_alloc_dlti_%s_%ld", base ? base : "/tmp", name, (long)getpid());
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    return dir;
}

static void rm_dir(const char *dir)
{
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* ---- dlti ---- */

#define TS (1.0 / 20000.0)

/* the continuous plant: a 500 Hz resonance of damping 0.05, unit static gain */
static int make_plant(hdd_dlti **out, hdd_error *err)
{
    const double w0 = 2 * M_PI * 500, z = 0.05;
    const double num[1] = {w0 * w0}, den[3] = {1, 2 * z * w0, w0 * w0};
    return hdd_dlti_from_tf(num, 1, den, 3, 0.0, out, err);
}

/* the discrete controller: a lag 0.5 (z - 0.9) / (z - 0.95) */
static int make_controller(hdd_dlti **out, hdd_error *err)
{
    const double num[2] = {0.5, -0.45}, den[2] = {1, -0.95};
    return hdd_dlti_from_tf(num, 2, den, 2, TS, out, err);
}

/* a static gain 0.05 below 1 / max |plant| = 0.1: the loop closed with it is stable */
static int make_small_gain(hdd_dlti **out, hdd_error *err)
{
    const double num[1] = {0.05}, den[1] = {1};
    return hdd_dlti_from_tf(num, 1, den, 1, TS, out, err);
}

/* the whole chain under one context: ZOH with a fractional delay, the loop, its margins */
static int margins_chain(hdd_margins **out, hdd_error *err)
{
    hdd_dlti *gc = NULL, *gd = NULL, *k = NULL, *l = NULL;
    *out = NULL;
    int rc = make_plant(&gc, err);
    if (!rc) rc = hdd_dlti_c2d_zoh(gc, TS, 0.3 * TS, &gd, err);
    if (!rc) rc = make_controller(&k, err);
    if (!rc) rc = hdd_dlti_series(gd, k, &l, err);
    hdd_margin_opts mo = {0};
    mo.ngrid = 2000;
    if (!rc) rc = hdd_dlti_margins(l, &mo, out, err);
    hdd_dlti_free(gc);
    hdd_dlti_free(gd);
    hdd_dlti_free(k);
    hdd_dlti_free(l);
    return rc;
}

static void same_margins(const hdd_margins *a, const hdd_margins *b)
{
    assert_int_equal(a->ngain, b->ngain);
    assert_int_equal(a->nphase, b->nphase);
    for (size_t i = 0; i < a->ngain; i++) assert_true(a->gain[i].w == b->gain[i].w);
    for (size_t i = 0; i < a->nphase; i++) assert_true(a->phase[i].w == b->phase[i].w);
    assert_true(a->peak_s_db == b->peak_s_db);
}

static void test_dlti_objects(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);

    /* created under A: the object and its arrays are A's, and it records A */
    hdd_dlti *gc = NULL, *k = NULL, *ks = NULL;
    assert_int_equal(make_plant(&gc, &al.ea), 0);
    assert_int_equal(make_controller(&k, &al.ea), 0);
    assert_int_equal(make_small_gain(&ks, &al.ea), 0);
    assert_true(NALLOC(al.A) > 0);
    assert_int_equal(tag_alloc_owner(gc), 1);
    assert_int_equal(tag_alloc_owner(gc->A), 1);
    assert_ptr_equal(gc->alloc.ud, &al.A);
    const long a_live = LIVE(al.A);

    /* c2d under B: a new object of B's; its temporaries (and expm's) came back */
    hdd_dlti *gd = NULL;
    assert_int_equal(hdd_dlti_c2d_zoh(gc, TS, 0.3 * TS, &gd, &al.eb), 0);
    assert_int_equal(gd->n, 3); /* two states and the fractional delay's held input */
    assert_int_equal(tag_alloc_owner(gd), 2);
    assert_int_equal(tag_alloc_owner(gd->D), 2);
    assert_ptr_equal(gd->alloc.ud, &al.B);
    const long b_gd = LIVE(al.B);
    assert_int_equal(b_gd, 5); /* the struct and its four arrays */
    assert_int_equal(LIVE(al.A), a_live);

    /* connections under C: new objects of C's, freed through C */
    hdd_dlti *l = NULL, *par = NULL, *join = NULL, *cl = NULL, *lift = NULL, *cp = NULL;
    assert_int_equal(hdd_dlti_series(gd, k, &l, &al.ec), 0);
    assert_int_equal(hdd_dlti_parallel(gd, gd, &par, &al.ec), 0);
    assert_int_equal(hdd_dlti_join(gd, k, &join, &al.ec), 0);
    assert_int_equal(hdd_dlti_feedback(gd, ks, &cl, &al.ec), 0);
    assert_int_equal(hdd_dlti_lift(gd, 4, NULL, &lift, &al.ec), 0);
    assert_int_equal(hdd_dlti_copy(l, &cp, &al.ec), 0);
    assert_int_equal(LIVE(al.C), 6 * 5); /* six systems; feedback's temporaries came back */
    assert_int_equal(tag_alloc_owner(cl->A), 3);
    assert_int_equal(LIVE(al.B), b_gd);

    /* calls that return no object: every block they made is back when they return */
    double w[5] = {10, 100, 1000, 3000, 9000};
    double _Complex H[5];
    assert_int_equal(hdd_dlti_freqresp(l, w, 5, H, &al.eb), 0);
    assert_int_equal(LIVE(al.B), b_gd);
    double re[8], im[8], Y[1], X[16], resid;
    int stable;
    double rad;
    assert_int_equal(hdd_dlti_poles(cl, re, im, &al.eb), 0);
    assert_int_equal(hdd_dlti_stable(cl, HDD_DLTI_STABLE_TOL, &stable, &rad, &al.eb), 0);
    assert_true(stable);
    assert_int_equal(hdd_dlti_covariance(cl, NULL, Y, X, &resid, &al.eb), 0);
    assert_true(resid < 1e-10);
    assert_true(Y[0] > 0);
    assert_int_equal(LIVE(al.B), b_gd);
    assert_true(NALLOC(al.B) > b_gd); /* they did allocate, through B */

    /* margins under B: a result of B's, the same as the default allocator's */
    hdd_margins *m = NULL;
    hdd_margin_opts mo = {0};
    mo.ngrid = 2000;
    assert_int_equal(hdd_dlti_margins(l, &mo, &m, &al.eb), 0);
    assert_ptr_equal(m->alloc.ud, &al.B);
    assert_int_equal(tag_alloc_owner(m), 2);
    assert_int_equal(tag_alloc_owner(m->gain), 2);
    assert_true(m->ngain >= 2); /* the resonance peak crosses |L| = 1 twice */
    assert_int_equal(LIVE(al.B), b_gd + 3);
    hdd_margins *md = NULL;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    assert_int_equal(margins_chain(&md, &e0), 0);
    same_margins(m, md);
    hdd_margins_free(md);
    hdd_margins_free(m);
    assert_int_equal(LIVE(al.B), b_gd);

    /* evaluators under C; evaluating allocates nothing */
    hdd_dlti_fr *fh = NULL, *fm = NULL;
    const long c0 = LIVE(al.C);
    assert_int_equal(hdd_dlti_fr_create(l, &fh, &al.ec), 0);
    assert_int_equal(hdd_dlti_fr_create_modal(l, 0, 0, &fm, &al.ec), 0);
    assert_true(LIVE(al.C) > c0);
    long na = NALLOC(al.A), nb = NALLOC(al.B), nc = NALLOC(al.C);
    for (int i = 0; i < 5; i++) {
        double _Complex h1, h2;
        assert_int_equal(hdd_dlti_fr_eval(fh, w[i], &h1), 0);
        assert_int_equal(hdd_dlti_fr_eval(fm, w[i], &h2), 0);
        assert_true(h1 == H[i]);
        assert_true(cabs(h2 - h1) <= 1e-9 * cabs(h1));
    }
    assert_true(NALLOC(al.A) == na && NALLOC(al.B) == nb && NALLOC(al.C) == nc);
    hdd_dlti_fr_free(fh);
    hdd_dlti_fr_free(fm);
    assert_int_equal(LIVE(al.C), c0);

    hdd_dlti_free(l);
    hdd_dlti_free(par);
    hdd_dlti_free(join);
    hdd_dlti_free(cl);
    hdd_dlti_free(lift);
    hdd_dlti_free(cp);
    hdd_dlti_free(gd);
    hdd_dlti_free(gc);
    hdd_dlti_free(k);
    hdd_dlti_free(ks);
    tag_three_assert_empty(&al);
}

/* one dlti operation under context err; *obj receives what it made (freed by drop) */
typedef int (*dlti_op)(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err);
static int op_c2d(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    (void)k;
    return hdd_dlti_c2d_zoh(g, TS, 2.3 * TS, (hdd_dlti **)obj, err);
}
static int op_feedback(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    return hdd_dlti_feedback(g, k, (hdd_dlti **)obj, err);
}
static int op_lift(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    (void)k;
    int held[1] = {0};
    return hdd_dlti_lift(g, 3, held, (hdd_dlti **)obj, err);
}
static int op_covariance(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    hdd_dlti *cl = NULL;
    *obj = NULL;
    int rc = hdd_dlti_feedback(g, k, &cl, err);
    double Y[1];
    if (!rc) rc = hdd_dlti_covariance(cl, NULL, Y, NULL, NULL, err);
    hdd_dlti_free(cl);
    return rc;
}
static int op_stable(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    (void)k;
    *obj = NULL;
    int st;
    return hdd_dlti_stable(g, HDD_DLTI_STABLE_TOL, &st, NULL, err);
}
static int op_modal(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    (void)k;
    return hdd_dlti_fr_create_modal(g, 0, 0, (hdd_dlti_fr **)obj, err);
}
static int op_freqresp(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    (void)k;
    *obj = NULL;
    double w[2] = {100, 2000};
    double _Complex H[2];
    return hdd_dlti_freqresp(g, w, 2, H, err);
}
static int op_margins(const hdd_dlti *g, const hdd_dlti *k, void **obj, hdd_error *err)
{
    hdd_dlti *l = NULL;
    *obj = NULL;
    int rc = hdd_dlti_series(g, k, &l, err);
    hdd_margin_opts mo = {0};
    mo.ngrid = 500;
    if (!rc) rc = hdd_dlti_margins(l, &mo, (hdd_margins **)obj, err);
    hdd_dlti_free(l);
    return rc;
}

/* one operation with the n-th block request of its context failing, n = 1, 2, ...
 * (tag_alloc_fail_each): every failure is HDD_ENOMEM and leaves no object and no block */
typedef struct op_arg {
    dlti_op op;
    int kind; /* what op makes: 0 a system, 1 an evaluator, 2 margins */
    const hdd_dlti *g, *k;
    void *obj;
} op_arg;

static int op_call(void *ud, hdd_error *err)
{
    op_arg *a = ud;
    a->obj = NULL;
    int rc = a->op(a->g, a->k, &a->obj, err);
    if (rc) assert_null(a->obj);
    return rc;
}

static void op_undo(void *ud)
{
    op_arg *a = ud;
    if (a->kind == 0) hdd_dlti_free(a->obj);
    if (a->kind == 1) hdd_dlti_fr_free(a->obj);
    if (a->kind == 2) hdd_margins_free(a->obj);
    a->obj = NULL;
}

static void fail_each(dlti_op op, int kind, const hdd_dlti *g, const hdd_dlti *k)
{
    tag_alloc D;
    tag_alloc_init(&D, 4);
    op_arg a = {op, kind, g, k, NULL};
    assert_true(tag_alloc_fail_each(&D, op_call, op_undo, &a) > 0); /* the call allocates: failures were injected */
}

static void test_dlti_out_of_memory(void **state)
{
    (void)state;
    hdd_dlti *gc = NULL, *gd = NULL, *k = NULL, *ks = NULL;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    assert_int_equal(make_plant(&gc, &e0), 0);
    assert_int_equal(hdd_dlti_c2d_zoh(gc, TS, 0.3 * TS, &gd, &e0), 0);
    assert_int_equal(make_controller(&k, &e0), 0);
    assert_int_equal(make_small_gain(&ks, &e0), 0);
    fail_each(op_c2d, 0, gc, k);
    fail_each(op_feedback, 0, gd, k);
    fail_each(op_feedback, 0, gd, ks);
    fail_each(op_lift, 0, gd, k);
    fail_each(op_covariance, 0, gd, ks);
    fail_each(op_stable, 0, gd, k);
    fail_each(op_modal, 1, gd, k);
    fail_each(op_freqresp, 0, gd, k);
    fail_each(op_margins, 2, gd, k);
    hdd_dlti_free(gc);
    hdd_dlti_free(gd);
    hdd_dlti_free(k);
    hdd_dlti_free(ks);
}

/* ---- actuator ---- */

static void test_actuator_plan_work(void **state)
{
    (void)state;
    const hdd_actuator_method ms[4] = {HDD_ACTUATOR_EXACT, HDD_ACTUATOR_THESIS, HDD_ACTUATOR_RKGILL,
                                       HDD_ACTUATOR_CVODE};
    for (int q = 0; q < 4; q++) {
        tag_three al;
        tag_three_init(&al);
        hdd_actuator_params p;
        hdd_actuator_options o;
        hdd_actuator_params_default(&p);
        hdd_actuator_options_default(&o);
        o.method = ms[q];
        o.revolutions = 3;
        o.steady_revs = 2;
        o.keep_history = 1;
        o.sample_every = 100;
        hdd_actuator_plan *pl = NULL;
        hdd_actuator_work *w = NULL;
        assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, &al.ea), 0);
        assert_int_equal(hdd_actuator_work_create(pl, &w, &al.ea), 0);
        assert_true(NALLOC(al.A) > 0);
        const long a_live = LIVE(al.A);
        /* executed under B, twice: nothing allocated, the result is the workspace's (A's) */
        assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, &al.eb), 0);
        assert_int_equal(hdd_actuator_execute(pl, w, NULL, NULL, &al.ec), 0);
        assert_int_equal(NALLOC(al.B), 0);
        assert_int_equal(NALLOC(al.C), 0);
        assert_int_equal(LIVE(al.A), a_live);
        const hdd_actuator_result *r = hdd_actuator_work_result(w);
        assert_true(r->nhistory > 0);
        assert_int_equal(tag_alloc_owner(r->history), 1);
        /* a plan made like pl under B: B's, the same plan (its run equals pl's) */
        hdd_actuator_plan *p2 = NULL;
        hdd_actuator_work *w2 = NULL;
        assert_int_equal(hdd_actuator_plan_create_like(&p, &o, pl, &p2, &al.eb), 0);
        assert_int_equal(hdd_actuator_work_create(p2, &w2, &al.eb), 0);
        assert_true(LIVE(al.B) > 0);
        assert_int_equal(LIVE(al.A), a_live);
        assert_int_equal(hdd_actuator_execute(p2, w2, NULL, NULL, &al.ec), 0);
        assert_int_equal(NALLOC(al.C), 0);
        const hdd_actuator_result *r2 = hdd_actuator_work_result(w2);
        assert_true(r2->summary.max_abs_Eh == r->summary.max_abs_Eh);
        assert_int_equal(r2->summary.events, r->summary.events);
        assert_int_equal(r2->nhistory, r->nhistory);
        assert_memory_equal(r2->history, r->history, r->nhistory * HDD_ACTUATOR_HIST_COLS * sizeof(double));
        hdd_actuator_work_free(w2);
        hdd_actuator_plan_free(p2);
        assert_int_equal(LIVE(al.B), 0);
        hdd_actuator_work_free(w);
        hdd_actuator_plan_free(pl);
        assert_int_equal(LIVE(al.A), 0);
    }
}

/* an actuator run from scratch: plan, workspace, execution */
typedef struct act_arg {
    const hdd_actuator_params *p;
    const hdd_actuator_options *o;
    hdd_actuator_plan *pl;
    hdd_actuator_work *w;
} act_arg;

static int act_call(void *ud, hdd_error *e)
{
    act_arg *a = ud;
    int rc = hdd_actuator_plan_create(a->p, a->o, &a->pl, e);
    if (!rc) rc = hdd_actuator_work_create(a->pl, &a->w, e);
    if (!rc) rc = hdd_actuator_execute(a->pl, a->w, NULL, NULL, e);
    if (rc) assert_null(a->w);
    return rc;
}

static void act_undo(void *ud)
{
    act_arg *a = ud;
    hdd_actuator_work_free(a->w);
    hdd_actuator_plan_free(a->pl);
    a->w = NULL;
    a->pl = NULL;
}

static void test_actuator_out_of_memory(void **state)
{
    (void)state;
    const hdd_actuator_method ms[2] = {HDD_ACTUATOR_EXACT, HDD_ACTUATOR_CVODE};
    for (int q = 0; q < 2; q++) {
        hdd_actuator_params p;
        hdd_actuator_options o;
        hdd_actuator_params_default(&p);
        hdd_actuator_options_default(&o);
        o.method = ms[q];
        o.revolutions = 2;
        o.steady_revs = 1;
        o.keep_history = 1;
        o.sample_every = 50;
        tag_alloc D;
        tag_alloc_init(&D, 4);
        act_arg a = {&p, &o, NULL, NULL};
        assert_true(tag_alloc_fail_each(&D, act_call, act_undo, &a) > 2); /* plan, trig table, workspace arrays */
    }
}

static hdd_scenario *actuator_scenario(const char *const *sets, size_t n)
{
    hdd_scenario *sc = NULL;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    assert_int_equal(hdd_scenario_create(hdd_actuator_key_table, hdd_actuator_nkeys, &sc, &e0), 0);
    for (size_t i = 0; i < n; i++) assert_int_equal(hdd_scenario_set(sc, sets[i], &e0), 0);
    return sc;
}

static int exists(const char *dir, const char *name)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

typedef struct job_arg {
    const hdd_scenario *sc;
    void *job;
} job_arg;

static int act_job_create(void *ud, hdd_error *e)
{
    job_arg *a = ud;
    int rc = hdd_actuator_job_create(a->sc, (hdd_actuator_job **)&a->job, e);
    if (rc) assert_null(a->job);
    return rc;
}

static void act_job_free(void *ud)
{
    job_arg *a = ud;
    hdd_actuator_job_free(a->job);
    a->job = NULL;
}

static void test_actuator_job(void **state)
{
    (void)state;
    const char *sets[] = {"solver.revolutions=4", "metrics.steady_revs=2", "bearing.R=1e-3", "output.plots=true"};
    hdd_scenario *sc = actuator_scenario(sets, 4);
    tag_three al;
    tag_three_init(&al);
    hdd_actuator_job *job = NULL;
    assert_int_equal(hdd_actuator_job_create(sc, &job, &al.ea), 0);
    hdd_scenario_free(sc); /* the job keeps what it needs */
    assert_true(NALLOC(al.A) > 0);
    const long a_live = LIVE(al.A);
    assert_int_equal(hdd_actuator_job_run(job, NULL, &al.eb), 0);
    assert_int_equal(LIVE(al.B), 0);
    assert_int_equal(LIVE(al.A), a_live);
    const char *dir = scratch("act");
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &e0), 0);
    assert_int_equal(hdd_actuator_job_write(job, os, &al.ec), 0);
    assert_true(NALLOC(al.C) > 0); /* the plots' buckets */
    assert_int_equal(LIVE(al.C), 0);
    assert_int_equal(hdd_outset_commit(os, &e0), 0);
    hdd_outset_free(os);
    assert_true(exists(dir, "summary.json") && exists(dir, "history.csv") && exists(dir, "Yp.png"));
    rm_dir(dir);
    hdd_actuator_job_free(job);
    assert_int_equal(LIVE(al.A), 0);

    /* creation failing at every block: HDD_ENOMEM, nothing left */
    sc = actuator_scenario(sets, 4);
    tag_alloc D;
    tag_alloc_init(&D, 4);
    job_arg ja = {sc, NULL};
    assert_true(tag_alloc_fail_each(&D, act_job_create, act_job_free, &ja) > 2);
    hdd_scenario_free(sc);
}

/* ---- two threads at once, two allocators ---- */

typedef struct thread_arg {
    tag_alloc t;
    int rc;
    double pm, eh;
} thread_arg;

static void *thread_body(void *ud)
{
    thread_arg *a = ud;
    hdd_error e;
    tag_alloc_context(&a->t, &e);
    hdd_margins *m = NULL;
    a->rc = margins_chain(&m, &e);
    if (!a->rc) a->pm = m->pm_deg;
    hdd_margins_free(m);
    hdd_actuator_params p;
    hdd_actuator_options o;
    hdd_actuator_params_default(&p);
    hdd_actuator_options_default(&o);
    o.revolutions = 3;
    o.steady_revs = 2;
    hdd_actuator_plan *pl = NULL;
    hdd_actuator_work *w = NULL;
    if (!a->rc) a->rc = hdd_actuator_plan_create(&p, &o, &pl, &e);
    if (!a->rc) a->rc = hdd_actuator_work_create(pl, &w, &e);
    if (!a->rc) a->rc = hdd_actuator_execute(pl, w, NULL, NULL, &e);
    if (!a->rc) a->eh = hdd_actuator_work_result(w)->summary.max_abs_Eh;
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
    return NULL;
}

static void test_two_threads(void **state)
{
    (void)state;
    thread_arg a[2];
    for (int i = 0; i < 2; i++) {
        memset(&a[i], 0, sizeof a[i]);
        tag_alloc_init(&a[i].t, (unsigned)(10 + i));
    }
    test_threads_run(2, thread_body, a, sizeof a[0]);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(a[i].rc, 0);
        assert_true(NALLOC(a[i].t) > 10);
        assert_int_equal(LIVE(a[i].t), 0);
    }
    assert_true(a[0].pm == a[1].pm && isfinite(a[0].pm));
    assert_true(a[0].eh == a[1].eh && a[0].eh > 0);
}

/* ---- sweep ---- */

/* the actuator's model with a counter that raises a cancel flag after `cancel_after`
 * evaluations (a run stopped midway) */
typedef struct wrap_ctx {
    const hdd_sweep_model *inner;
    int evals, cancel_after;
    volatile hdd_cancel_flag *cancel;
} wrap_ctx;

static wrap_ctx g_wrap;

static int wrap_create(void *ctx, void **w, hdd_error *err)
{
    const wrap_ctx *c = ctx;
    return c->inner->worker_create(c->inner->ctx, w, err);
}
static void wrap_free(void *w)
{
    g_wrap.inner->worker_free(w);
}
static int wrap_eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    int rc = g_wrap.inner->eval(w, assign, n, m, err);
    int k = __atomic_add_fetch(&g_wrap.evals, 1, __ATOMIC_SEQ_CST);
    if (g_wrap.cancel && k == g_wrap.cancel_after) *g_wrap.cancel = 1;
    return rc;
}

static const char *const sweep_sets[] = {"solver.revolutions=4", "metrics.steady_revs=2"};
static const char *const sweep_params[] = {"bearing.R=0,1e-4,1e-3,1e-2,1e-1,0.3", "servo.eta2=10,20"};

static hdd_sweep_job *sweep_job(const hdd_sweep_target *t, const char *dir, int resume, hdd_error *err)
{
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = sweep_params;
    o.nparams = 2;
    o.threads = 2;
    o.dir = dir;
    o.resume = resume;
    o.sync_interval = 0;
    o.plots = "max_abs_Eh";
    hdd_sweep_job *job = NULL;
    assert_int_equal(hdd_sweep_job_create_target(t, &o, &job, err), 0);
    return job;
}

typedef struct sweep_arg {
    const hdd_sweep_job_opts *o;
    hdd_sweep_job *job;
} sweep_arg;

static int sweep_create(void *ud, hdd_error *e)
{
    sweep_arg *a = ud;
    int rc = hdd_sweep_job_create(NULL, sweep_sets, 2, a->o, &a->job, e);
    if (rc) assert_null(a->job);
    return rc;
}

static void sweep_free(void *ud)
{
    sweep_arg *a = ud;
    hdd_sweep_job_free(a->job);
    a->job = NULL;
}

static int sweep_run(void *ud, hdd_error *e)
{
    sweep_arg *a = ud;
    return hdd_sweep_job_run(a->job, NULL, NULL, NULL, e);
}

static void test_sweep_job(void **state)
{
    (void)state;
    /* the reference table: the same sweep in memory on one thread, default allocator */
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = sweep_params;
    o.nparams = 2;
    o.threads = 1;
    o.plots = "none";
    hdd_sweep_job *ref = NULL;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    assert_int_equal(hdd_sweep_job_create(NULL, sweep_sets, 2, &o, &ref, &e0), 0);
    assert_int_equal(hdd_sweep_job_run(ref, NULL, NULL, NULL, &e0), 0);
    const hdd_sweep_results *rr = hdd_sweep_job_results(ref);

    tag_three al;
    tag_three_init(&al);
    hdd_sweep_actuator *act = NULL;
    assert_int_equal(hdd_sweep_actuator_create(NULL, sweep_sets, 2, &act, &al.ea), 0);
    hdd_sweep_target t;
    hdd_sweep_actuator_target(act, &t);
    hdd_sweep_model wm = *t.model;
    volatile hdd_cancel_flag flag = 0;
    memset(&g_wrap, 0, sizeof g_wrap);
    g_wrap.inner = t.model;
    g_wrap.cancel = &flag;
    g_wrap.cancel_after = 5;
    wm.ctx = &g_wrap;
    wm.worker_create = wrap_create;
    wm.worker_free = wrap_free;
    wm.eval = wrap_eval;
    t.model = &wm;
    const char *dir = scratch("sweep");
    char dirc[600];
    snprintf(dirc, sizeof dirc, "%s", dir);

    /* created under A, run under B on two threads, stopped midway: every block the points
     * made (plans, workspaces, on both threads) is A's, the run's own came back to B */
    hdd_sweep_job *job = sweep_job(&t, dirc, 0, &al.ea);
    assert_ptr_equal(hdd_sweep_plan_allocator(hdd_sweep_job_plan(job))->ud, &al.A);
    assert_int_equal(tag_alloc_owner(hdd_sweep_job_results(job)->metrics), 1);
    long a_live = LIVE(al.A), a_n = NALLOC(al.A);
    assert_int_equal(hdd_sweep_job_run(job, &flag, NULL, NULL, &al.eb), HDD_EINTR);
    assert_int_equal(LIVE(al.B), 0);
    assert_true(NALLOC(al.B) > 0);
    assert_int_equal(LIVE(al.A), a_live);
    assert_true(NALLOC(al.A) > a_n + 5); /* the points' plans and workspaces */
    hdd_sweep_job_free(job);

    /* resumed under C by a job created under A: the journal's points are kept, the rest run */
    flag = 0;
    g_wrap.cancel = NULL;
    g_wrap.evals = 0;
    job = sweep_job(&t, dirc, 1, &al.ea);
    a_live = LIVE(al.A);
    assert_int_equal(hdd_sweep_job_run(job, NULL, NULL, NULL, &al.ec), 0);
    assert_int_equal(LIVE(al.C), 0);
    assert_int_equal(LIVE(al.A), a_live);
    size_t resumed = hdd_sweep_job_resumed(job);
    assert_true(resumed >= 5 && resumed < 12);
    assert_int_equal((size_t)g_wrap.evals, 12 - resumed);
    const hdd_sweep_results *r = hdd_sweep_job_results(job);
    assert_int_equal(r->npoints, 12);
    assert_memory_equal(r->metrics, rr->metrics, 12 * r->nmetrics * sizeof(double));
    assert_memory_equal(r->status, rr->status, 12 * sizeof(int));

    /* written under B: results.csv and the plot; the temporaries came back */
    hdd_outset *os = NULL;
    char out[800];
    snprintf(out, sizeof out, "%s/out", dirc);
    assert_int_equal(hdd_outset_create(out, &os, &e0), 0);
    assert_int_equal(hdd_sweep_job_write(job, os, &al.eb), 0);
    assert_int_equal(hdd_outset_commit(os, &e0), 0);
    hdd_outset_free(os);
    assert_int_equal(LIVE(al.B), 0);
    assert_true(exists(out, "results.csv") && exists(out, "max_abs_Eh.png"));
    hdd_sweep_job_free(job);
    hdd_sweep_actuator_free(act);
    tag_three_assert_empty(&al);
    rm_dir(dirc);
    hdd_sweep_job_free(ref);

    /* the sweep job's creation and an in-memory run failing at every block of their own
     * context: HDD_ENOMEM (or a point that failed, recorded), nothing left */
    hdd_sweep_job_opts om = o;
    om.threads = 2;
    tag_alloc D;
    tag_alloc_init(&D, 4);
    sweep_arg sa = {&om, NULL};
    assert_true(tag_alloc_fail_each(&D, sweep_create, sweep_free, &sa) > 4);
    assert_int_equal(hdd_sweep_job_create(NULL, sweep_sets, 2, &om, &sa.job, &e0), 0);
    assert_true(tag_alloc_fail_each(&D, sweep_run, NULL, &sa) > 0);
    hdd_sweep_job_free(sa.job);
}

/* ---- stability ---- */

static void stability_opts(hdd_stability_job_opts *o)
{
    hdd_stability_job_opts_default(o);
    o->map_x = "servo.Omega2=lin:2:40:3";
    o->map_y = "servo.eta2=0,30";
    o->bif = "bearing.R=0,1e-3,1e-1";
    o->vmap_x = "bearing.R=0,1e-1";
    o->vmap_y = "bearing.zeta=0.05,0.2";
    o->bif_transient_revs = 5;
    o->bif_samples = 2;
    o->orbit_transient_revs = 10;
    o->orbit_max_period = 2;
    o->threads = 2;
}

typedef struct stab_arg {
    const hdd_stability_job_opts *o;
    hdd_stability_job *job;
} stab_arg;

static int stab_create(void *ud, hdd_error *e)
{
    stab_arg *a = ud;
    int rc = hdd_stability_job_create(NULL, NULL, 0, a->o, &a->job, e);
    if (rc) assert_null(a->job);
    return rc;
}

static void stab_free(void *ud)
{
    stab_arg *a = ud;
    hdd_stability_job_free(a->job);
    a->job = NULL;
}

static void test_stability_job(void **state)
{
    (void)state;
    hdd_stability_job_opts o;
    stability_opts(&o);
    hdd_stability_job *ref = NULL;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    assert_int_equal(hdd_stability_job_create(NULL, NULL, 0, &o, &ref, &e0), 0);
    assert_int_equal(hdd_stability_job_run(ref, NULL, NULL, NULL, &e0), 0);

    tag_three al;
    tag_three_init(&al);
    hdd_stability_job *job = NULL;
    assert_int_equal(hdd_stability_job_create(NULL, NULL, 0, &o, &job, &al.ea), 0);
    assert_true(NALLOC(al.A) > 0);
    const long a_n = NALLOC(al.A);
    /* run under B on two threads: what the job keeps (the parts' plans, arrays, the
     * vibration map's table) and the points' memory are A's; B's temporaries came back */
    assert_int_equal(hdd_stability_job_run(job, NULL, NULL, NULL, &al.eb), 0);
    assert_int_equal(LIVE(al.B), 0);
    assert_true(NALLOC(al.B) > 0);
    assert_true(NALLOC(al.A) > a_n + 10);
    const double *least, *lref, *Yp, *Eh, *Ypr, *Ehr, *type, *typer;
    const int *st, *str;
    size_t ns, nsr;
    const hdd_sweep_results *res, *resr;
    const hdd_sweep_model *model;
    const hdd_sweep_plan *mp = hdd_stability_job_map(job, &least);
    assert_non_null(mp);
    assert_ptr_equal(hdd_sweep_plan_allocator(mp)->ud, &al.A);
    assert_int_equal(tag_alloc_owner(least), 1);
    hdd_stability_job_map(ref, &lref);
    assert_memory_equal(least, lref, 6 * sizeof *least);
    const hdd_sweep_plan *bp = hdd_stability_job_bifurcation(job, &ns, &Yp, &Eh, &st);
    hdd_stability_job_bifurcation(ref, &nsr, &Ypr, &Ehr, &str);
    assert_int_equal(tag_alloc_owner(Yp), 1);
    assert_memory_equal(Yp, Ypr, hdd_sweep_plan_npoints(bp) * ns * sizeof *Yp);
    assert_memory_equal(Eh, Ehr, hdd_sweep_plan_npoints(bp) * ns * sizeof *Eh);
    const hdd_sweep_plan *vp = hdd_stability_job_vibration_map(job, &type, &res, &model);
    hdd_stability_job_vibration_map(ref, &typer, &resr, &model);
    assert_int_equal(tag_alloc_owner(res->metrics), 1);
    assert_memory_equal(res->metrics, resr->metrics, hdd_sweep_plan_npoints(vp) * model->nmetrics * sizeof(double));
    /* written under C */
    const char *dir = scratch("stab");
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &e0), 0);
    assert_int_equal(hdd_stability_job_write(job, os, &al.ec), 0);
    assert_int_equal(hdd_outset_commit(os, &e0), 0);
    hdd_outset_free(os);
    assert_int_equal(LIVE(al.C), 0);
    assert_true(exists(dir, "summary.json") && exists(dir, "stability_map.png") && exists(dir, "bifurcation.csv"));
    rm_dir(dir);
    /* a second run under C replaces the parts' results: still A's, nothing of C's kept */
    assert_int_equal(hdd_stability_job_run(job, NULL, NULL, NULL, &al.ec), 0);
    assert_int_equal(LIVE(al.C), 0);
    hdd_stability_job_free(job);
    assert_int_equal(LIVE(al.A), 0);
    hdd_stability_job_free(ref);

    /* creation failing at every block: HDD_ENOMEM, nothing left */
    tag_alloc D;
    tag_alloc_init(&D, 4);
    stab_arg sa = {&o, NULL};
    assert_true(tag_alloc_fail_each(&D, stab_create, stab_free, &sa) > 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dlti_objects),      cmocka_unit_test(test_dlti_out_of_memory),
        cmocka_unit_test(test_actuator_plan_work), cmocka_unit_test(test_actuator_out_of_memory),
        cmocka_unit_test(test_actuator_job),      cmocka_unit_test(test_two_threads),
        cmocka_unit_test(test_sweep_job),         cmocka_unit_test(test_stability_job),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
