/* test_alloc_servo.c: the servo modules and the report builder take their memory from the
 * caller's context (docs/api.md "Memory", issue 16), held to the rules by the checking allocator
 * (support/tag_alloc.h: a block freed or grown through another allocator aborts the test).
 *
 * Every object is created under allocator A and then used with contexts of other allocators
 * B and C: after each later call those hold nothing (their temporaries came back; a new object a
 * call returns is theirs, and its _free gives it back), after the _free A holds nothing. The
 * inputs are small real ones: the IEEJ benchmark deck (examples/servo/ieej_v1.ini) cut to 4
 * revolutions and a family of 4 cases (one frequency row, the two gain rows, loop gains 1 and
 * 1.1), with the spindle-whirl harmonic and a controller block read from a CSV file; the thesis
 * deck (the pivot plant with clearance) at 4 revolutions; the pivot plan and work; the import of
 * an FE arm; the loop analysis of one case; the sweep model; the HTML report. Out of memory at
 * every allocation of a job's creation and run, of the pivot plan, of the FE reader and of the
 * report builder fails cleanly (HDD_ENOMEM) and leaks nothing. Two threads run the same job at
 * once under two allocators. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/fe.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_write.h"
#include "hddyn/io.h"
#include "hddyn/report.h"
#include "hddyn/servo.h"
#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"
#include "hddyn/sweep.h"
#include "support/tag_alloc.h"
#include "support/threads.h"

static long live(tag_alloc *t) { return atomic_load(&t->live); }

static void src_path(const char *rel, char *buf, size_t len)
{
    const char *src = getenv("HDD_SOURCE_DIR");
    if (!src) src = HDD_SOURCE_DIR;
    snprintf(buf, len, "%s/%s", src, rel);
}

/* a scratch directory of this test (removed by the test) */
static char g_tmp[512];

static int setup_tmp(void **state)
{
    (void)state;
    const char *base = getenv("TMPDIR");
    snprintf(g_tmp, sizeof g_tmp, "%s/test_alloc_servo.XXXXXX", base && *base ? base : "/tmp");
    return mkdtemp(g_tmp) ? 0 : -1;
}

static int teardown_tmp(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_tmp);
    return system(cmd) == 0 ? 0 : -1;
}

/* The IEEJ deck, small: 4 revolutions (10 ms skipped, 2 whole revolutions kept and more), 4 cases,
 * the whirl of spindle station 1 as one more RRO harmonic (the job grows its harmonic arrays), a
 * unit-gain fast block from a CSV file (the reader hands its arrays to the job), no plots. */
static hdd_scenario *ieej_small(void)
{
    char path[1024], csv[700], set[800];
    src_path("examples/servo/ieej_v1.ini", path, sizeof path);
    snprintf(csv, sizeof csv, "%s/unit_tf.csv", g_tmp);
    FILE *f = fopen(csv, "w");
    assert_non_null(f);
    fprintf(f, "num,den\n1,1\n");
    fclose(f);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_load_file(sc, path, NULL), HDD_OK);
    static const char *const sets[] = {"servo.revolutions=4",   "plant.dF_pct=0",     "plant.loopgain=1,1.1",
                                       "servo.nrpe_spectral_points=64", "output.plots=none", "rro.whirl_station=1",
                                       "tf6.rate=fast"};
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++) assert_int_equal(hdd_scenario_set(sc, sets[i], NULL), 0);
    snprintf(set, sizeof set, "tf6.csv=%s", csv);
    assert_int_equal(hdd_scenario_set(sc, set, NULL), HDD_OK);
    return sc;
}

/* ---- the servo job ---------------------------------------------------------------------- */

static void test_job(void **state)
{
    (void)state;
    hdd_scenario *sc = ieej_small();
    tag_three al;
    tag_three_init(&al);

    hdd_servo_job *job = NULL;
    assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_ALL, &job, &al.ea), HDD_OK);
    assert_true(atomic_load(&al.A.nalloc) > 0);
    const long after_create = live(&al.A);
    /* the descriptions are the job's: their arrays are A's blocks */
    const hdd_servo_plant *p = hdd_servo_job_plant(job);
    const hdd_servo_controller *c = hdd_servo_job_controller(job);
    const hdd_servo_dist *d = hdd_servo_job_dist(job);
    assert_int_equal(tag_alloc_owner(p->modal.modes), 1);
    assert_int_equal(tag_alloc_owner(p->modal.loopgain), 1);
    assert_int_equal(tag_alloc_owner(c->blocks), 1);
    assert_int_equal(tag_alloc_owner(c->blocks[0].A), 1);
    assert_int_equal(d->nharm, 4); /* three harmonics and the whirl */
    assert_int_equal(tag_alloc_owner(d->harm_amp), 1);
    assert_int_equal(tag_alloc_owner(d->rro_seq), 1);
    assert_int_equal(tag_alloc_owner(d->flutter), 1);
    assert_int_equal(hdd_servo_family_size(&p->modal), 4);

    /* run with B's context, on one thread: the results are the job's (A), B holds nothing */
    assert_int_equal(hdd_servo_job_run(job, NULL, 1, &al.eb), HDD_OK);
    assert_int_equal(live(&al.B), 0);
    assert_int_equal(atomic_load(&al.B.nalloc), 0);
    assert_true(live(&al.A) > after_create);
    hdd_servo_budget b1[4];
    for (size_t i = 0; i < 4; i++) assert_int_equal(hdd_servo_job_budget(job, i, NULL, &b1[i]), HDD_OK);
    hdd_servo_pes_view pv;
    assert_int_equal(hdd_servo_job_pes(job, &pv), HDD_OK);
    assert_int_equal(tag_alloc_owner(pv.pes), 1);
    hdd_servo_case_view cv;
    assert_int_equal(hdd_servo_job_case(job, 0, &cv), HDD_OK);
    assert_non_null(cv.loop);
    assert_ptr_equal(cv.loop->alloc.ud, &al.A);
    assert_int_equal(tag_alloc_owner(cv.loop), 1);

    /* again with threads (the OpenMP workers allocate from the job's allocator), C's context:
     * the earlier results are dropped through A, the budgets come out the same */
    assert_int_equal(hdd_servo_job_run(job, NULL, 2, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    for (size_t i = 0; i < 4; i++) {
        hdd_servo_budget b;
        assert_int_equal(hdd_servo_job_budget(job, i, NULL, &b), HDD_OK);
        assert_memory_equal(&b, &b1[i], sizeof b);
    }

    /* a new object from a call is the call's: the responses of case 1 are B's */
    hdd_servo_loop_fr *fr = NULL;
    assert_int_equal(hdd_servo_job_freqresp(job, 0, 0, &fr, &al.eb), HDD_OK);
    assert_true(fr->n > 0);
    assert_int_equal(tag_alloc_owner(fr), 2);
    assert_int_equal(tag_alloc_owner(fr->freq_hz), 2);
    assert_true(live(&al.B) > 0);
    hdd_servo_loop_fr_free(fr);
    assert_int_equal(live(&al.B), 0);

    /* the files (PES trace and plots on: every writer's temporaries) with C's context */
    char dir[700];
    snprintf(dir, sizeof dir, "%s/job_out", g_tmp);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    const long nA_write = atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc), nC_write = atomic_load(&al.C.nalloc);
    assert_int_equal(hdd_servo_job_write(job, os, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    assert_true(atomic_load(&al.C.nalloc) > nC_write); /* the writers' temporaries are the call's */
    assert_int_equal(atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc), nA_write);
    assert_int_equal(hdd_outset_commit(os, NULL), HDD_OK);
    hdd_outset_free(os);
    FILE *null = fopen("/dev/null", "w");
    hdd_servo_job_print(job, null);
    fclose(null);

    const long nA = atomic_load(&al.A.nalloc);
    hdd_servo_job_free(job);
    assert_int_equal(live(&al.A), 0);
    assert_int_equal(atomic_load(&al.A.nalloc), nA); /* the free made nothing */
    tag_three_assert_bc_empty(&al);
    hdd_scenario_free(sc);
}

/* the thesis deck: the pivot plant with clearance (its plan and work per case, made by the
 * workers from the job's allocator), the loops in contact and in free flight */
static void test_job_pivot(void **state)
{
    (void)state;
    char path[1024];
    src_path("examples/servo/thesis.ini", path, sizeof path);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_load_file(sc, path, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_set(sc, "servo.revolutions=4", NULL), HDD_OK);
    assert_int_equal(hdd_scenario_set(sc, "output.plots=none", NULL), HDD_OK);
    tag_three al;
    tag_three_init(&al);
    hdd_servo_job *job = NULL;
    assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, &al.ea), HDD_OK);
    assert_ptr_equal(hdd_servo_job_plant(job)->ops, &hdd_servo_pivot_ops);
    assert_int_equal(tag_alloc_owner(hdd_servo_job_plant(job)->modal.loopgain), 1);
    assert_int_equal(hdd_servo_job_run(job, NULL, 1, &al.eb), HDD_OK);
    assert_int_equal(live(&al.B), 0);
    hdd_servo_case_view cv;
    assert_int_equal(hdd_servo_job_case(job, 0, &cv), HDD_OK);
    assert_non_null(cv.loop_free);
    assert_int_equal(tag_alloc_owner(cv.loop_free), 1);
    hdd_servo_loop_fr *fr = NULL;
    assert_int_equal(hdd_servo_job_freqresp(job, 0, 1, &fr, &al.eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(fr->sens), 2);
    hdd_servo_loop_fr_free(fr);
    assert_int_equal(live(&al.B), 0);
    hdd_servo_job_free(job);
    assert_int_equal(live(&al.A), 0);
    hdd_scenario_free(sc);
}

/* out of memory at the n-th allocation of the job's creation, then of its run (its results and
 * its workers' temporaries are the job's allocator's), for every n until the call succeeds:
 * HDD_ENOMEM each time, nothing left behind */
typedef struct job_arg {
    const hdd_scenario *sc;
    hdd_servo_job *job;
    const hdd_servo_budget *ref; /* the budget of a run without failures */
    tag_alloc *A, *B;            /* the job's allocator, the run's */
    int rc;
} job_arg;

static int job_create(void *ud, hdd_error *e)
{
    job_arg *a = ud;
    int rc = hdd_servo_job_create(a->sc, HDD_SERVO_MODELS_NOMINAL, &a->job, e);
    if (rc) assert_null(a->job);
    return rc;
}

static void job_free(void *ud)
{
    job_arg *a = ud;
    hdd_servo_job_free(a->job);
    a->job = NULL;
}

/* a job created under A (the failing allocator, no failure armed yet) */
static void job_setup(void *ud)
{
    job_arg *a = ud;
    hdd_error ea;
    tag_alloc_context(a->A, &ea);
    assert_int_equal(hdd_servo_job_create(a->sc, HDD_SERVO_MODELS_NOMINAL, &a->job, &ea), HDD_OK);
}

static int job_run(void *ud, hdd_error *e)
{
    job_arg *a = ud;
    a->rc = hdd_servo_job_run(a->job, NULL, 1, e);
    return a->rc;
}

/* after a failed run the job stays usable: a run without the failure gives the result; either
 * way its budget is the reference's */
static void job_rerun_free(void *ud)
{
    job_arg *a = ud;
    assert_int_equal(atomic_load(&a->B->live), 0);
    if (a->rc == HDD_ENOMEM) {
        hdd_error eb;
        tag_alloc_context(a->B, &eb);
        assert_int_equal(hdd_servo_job_run(a->job, NULL, 1, &eb), HDD_OK);
    }
    hdd_servo_budget b;
    assert_int_equal(hdd_servo_job_budget(a->job, 0, NULL, &b), HDD_OK);
    assert_memory_equal(&b, a->ref, sizeof b);
    job_free(ud);
}

static void test_job_out_of_memory(void **state)
{
    (void)state;
    hdd_scenario *sc = ieej_small();
    assert_int_equal(hdd_scenario_set(sc, "plant.loopgain=1", NULL), HDD_OK);
    assert_int_equal(hdd_scenario_set(sc, "plant.dG_pct=0", NULL), HDD_OK);
    tag_alloc A, B;
    tag_alloc_init(&A, 1);
    tag_alloc_init(&B, 2);
    /* every failure is HDD_ENOMEM (no request is one the creation or the run could go without) */
    job_arg ja = {sc, NULL, NULL, &A, &B, 0};
    tag_fail fc = {.call = job_create, .undo = job_free, .ud = &ja};
    tag_alloc_fail_each_with(&A, &fc);
    assert_true(fc.failed >= 10);
    hdd_servo_budget ref;
    {
        hdd_servo_job *job = NULL;
        assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, NULL), HDD_OK);
        assert_int_equal(hdd_servo_job_run(job, NULL, 1, NULL), HDD_OK);
        assert_int_equal(hdd_servo_job_budget(job, 0, NULL, &ref), HDD_OK);
        hdd_servo_job_free(job);
    }
    ja.ref = &ref;
    tag_fail fr = {.call = job_run, .undo = job_rerun_free, .setup = job_setup, .ud = &ja, .ctx = &B};
    tag_alloc_fail_each_with(&A, &fr);
    assert_true(fr.failed >= 10);
    hdd_scenario_free(sc);
}

/* two threads run the same job at once, each under its own allocator */
typedef struct job_thread {
    const hdd_scenario *sc;
    tag_alloc t;
    int rc;
    hdd_servo_budget b;
} job_thread;

static void *run_job_thread(void *arg)
{
    job_thread *jt = arg;
    hdd_error e;
    tag_alloc_context(&jt->t, &e);
    hdd_servo_job *job = NULL;
    jt->rc = hdd_servo_job_create(jt->sc, HDD_SERVO_MODELS_ALL, &job, &e);
    if (!jt->rc) jt->rc = hdd_servo_job_run(job, NULL, 1, &e);
    if (!jt->rc) jt->rc = hdd_servo_job_budget(job, 3, NULL, &jt->b);
    hdd_servo_job_free(job);
    return NULL;
}

static void test_job_two_threads(void **state)
{
    (void)state;
    hdd_scenario *sc = ieej_small();
    job_thread jt[2];
    for (int k = 0; k < 2; k++) {
        jt[k].sc = sc;
        tag_alloc_init(&jt[k].t, 11u + (unsigned)k);
    }
    test_threads_run(2, run_job_thread, jt, sizeof jt[0]);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(jt[k].rc, HDD_OK);
        assert_true(atomic_load(&jt[k].t.nalloc) > 0);
        assert_int_equal(live(&jt[k].t), 0);
    }
    assert_memory_equal(&jt[0].b, &jt[1].b, sizeof jt[0].b);
    hdd_scenario_free(sc);
}

/* ---- the descriptions, the plant, the disturbances, the simulation, the loop -------------- */

static void test_descriptions_sim_loop(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);

    /* a modal table a caller builds: its arrays from its own allocator, freed by the clear */
    hdd_servo_modal m = {0};
    m.alloc = al.A.a;
    m.nmodes = 2;
    m.modes = hdd_mem_calloc(&m.alloc, 2, sizeof *m.modes);
    m.modes[0] = (hdd_servo_mode){90, 0.5, 1};
    m.modes[1] = (hdd_servo_mode){4100, 0.02, -1};
    m.kp = 3.744882e9;
    m.delay_s = 10e-6;
    m.nf = m.nz = m.ng = 1;
    m.dF = hdd_mem_calloc(&m.alloc, 2, sizeof(double));
    m.dZ = hdd_mem_calloc(&m.alloc, 2, sizeof(double));
    m.dG = hdd_mem_calloc(&m.alloc, 2, sizeof(double));
    m.ngains = 2;
    m.loopgain = hdd_mem_malloc(&m.alloc, 2 * sizeof(double));
    m.loopgain[0] = 1;
    m.loopgain[1] = 1.1;
    hdd_servo_plant p = {&hdd_servo_modal_ops, m, HDD_SERVO_UNIT_TRACK, NULL, 1};

    /* the controller: the first block takes the context's allocator, later ones grow the chain
     * through it whatever context they pass */
    hdd_servo_controller c = {.multirate = 2};
    const double num[3] = {72 / 1665., -141.95 / 1665., 70 / 1665.}, den[3] = {1, -1, 0};
    double nn[3], nd[3];
    assert_int_equal(hdd_servo_controller_add_tf(&c, "pid", HDD_SERVO_SLOW, num, 3, den, 3, &al.ea), HDD_OK);
    assert_int_equal(hdd_servo_design_notch(4100, -20, 0.2, 60.0 / (7200 * 220) / 2, nn, nd, NULL), HDD_OK);
    assert_int_equal(hdd_servo_controller_add_tf(&c, "notch", HDD_SERVO_FAST, nn, 3, nd, 3, &al.eb), HDD_OK);
    const double As[4] = {0.5, 0, 0, 0.25}, Bs[2] = {1, 1}, Cs[2] = {0, 0};
    assert_int_equal(hdd_servo_controller_add_ss(&c, "ss", HDD_SERVO_FAST, 2, As, Bs, Cs, 1.0, &al.ec), HDD_OK);
    tag_three_assert_bc_empty(&al);
    assert_int_equal(tag_alloc_owner(c.blocks), 1);
    assert_int_equal(tag_alloc_owner(c.blocks[1].num), 1);
    assert_int_equal(tag_alloc_owner(c.blocks[2].A), 1);
    assert_int_equal(hdd_servo_controller_validate(&c, 1, &al.eb), HDD_OK);

    /* disturbances a caller builds, through their own allocator */
    hdd_servo_dist d = {0};
    d.alloc = al.A.a;
    d.nharm = 1;
    d.harm_order = hdd_mem_malloc(&d.alloc, sizeof(double));
    d.harm_amp = hdd_mem_malloc(&d.alloc, sizeof(double));
    d.harm_phase = hdd_mem_malloc(&d.alloc, sizeof(double));
    d.harm_order[0] = 1, d.harm_amp[0] = 0.1, d.harm_phase[0] = 0.3;
    d.force_asd = 1e-6;
    d.force_seed = 1;
    d.nflutter = 1;
    d.flutter = hdd_mem_malloc(&d.alloc, sizeof *d.flutter);
    d.flutter[0] = (hdd_servo_flutter_mode){900, 0.01, 1e-3};
    d.flutter_seed = 3;
    d.noise_sigma = 0.01;
    d.noise_seed = 2;

    hdd_servo_timing t = {7200, 220, 2, 5, 0.001};
    /* objects of later calls are those calls' */
    hdd_servo_dplant *dp = NULL;
    assert_int_equal(hdd_servo_dplant_create(&p.modal, 1, hdd_servo_ts(&t) / 2, &dp, &al.eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(dp->phi), 2);
    hdd_servo_dplant_free(dp);
    assert_int_equal(live(&al.B), 0);
    hdd_servo_dseq *seq = NULL;
    assert_int_equal(hdd_servo_dseq_create(&d, &t, &seq, &al.eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(seq->src[HDD_SERVO_SRC_FORCE]), 2);
    assert_ptr_equal(seq->alloc.ud, &al.B);
    const long b_seq = live(&al.B); /* the sequences' blocks, until their free */
    assert_int_equal(b_seq, 1 + HDD_SERVO_NSRC);
    hdd_servo_sim *sim = NULL;
    assert_int_equal(hdd_servo_sim_create(&p, 0, &c, &t, &sim, &al.ec), HDD_OK);
    assert_int_equal(tag_alloc_owner(sim), 3);
    const long c_made = atomic_load(&al.C.nalloc);
    double *pes = malloc(seq->n * sizeof(double));
    tag_alloc D;
    tag_alloc_init(&D, 4);
    hdd_error ed;
    tag_alloc_context(&D, &ed);
    assert_int_equal(hdd_servo_sim_run(sim, seq, (1u << HDD_SERVO_NSRC) - 1, pes, NULL, NULL, &ed), HDD_OK);
    size_t N = hdd_servo_sim_nstate(sim);
    double *re = malloc(2 * N * sizeof(double)), rho;
    assert_int_equal(hdd_servo_sim_poles(sim, re, re + N, &rho, &ed), HDD_OK);
    assert_true(rho < 1);
    assert_int_equal(atomic_load(&D.nalloc), 0);
    assert_int_equal(atomic_load(&al.C.nalloc), c_made);
    hdd_servo_sim_free(sim);
    assert_int_equal(live(&al.C), 0);

    /* many cases on threads: the workers' temporaries come from the call's allocator */
    hdd_servo_budget out[2];
    assert_int_equal(hdd_servo_run_cases(&p, &c, &t, seq, 2, 40, 2, out, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    assert_true(atomic_load(&al.C.nalloc) > c_made);

    /* the loop of case 2: its systems and margins are A's (the constructor's context); its
     * responses B's; the NRPE spectrum and the plot take temporaries only */
    hdd_dlti *pc = NULL;
    double lg = 0;
    assert_int_equal(hdd_servo_loop_modal_plant(&p.modal, 1, &pc, &lg, &al.ec), HDD_OK);
    assert_true(lg == 1.1);
    hdd_servo_loop *l = NULL;
    hdd_servo_loop_opts lo = {0};
    lo.nspectral = 64;
    assert_int_equal(hdd_servo_loop_create(pc, p.modal.delay_s, lg, &c, &t, &d, &lo, &l, &al.ea), HDD_OK);
    hdd_dlti_free(pc);
    assert_int_equal(live(&al.C), 0);
    assert_ptr_equal(l->alloc.ud, &al.A);
    assert_int_equal(tag_alloc_owner(l), 1);
    assert_true(l->stable);
    hdd_servo_loop_fr *fr = NULL;
    lo.nfreq = 50;
    assert_int_equal(hdd_servo_loop_freqresp(l, &lo, &fr, &al.eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(fr->comp), 2);
    double f[3] = {100, 1000, 5000}, psd[3];
    assert_int_equal(hdd_servo_loop_nrpe_psd(l, f, 3, psd, NULL, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    char path[700];
    snprintf(path, sizeof path, "%s/bode.svg", g_tmp);
    assert_int_equal(hdd_servo_loop_plot_bode(path, fr, "t", &al.ec), HDD_OK);
    snprintf(path, sizeof path, "%s/nyquist.svg", g_tmp);
    assert_int_equal(hdd_servo_loop_plot_nyquist(path, fr, "t", &al.ec), HDD_OK);
    snprintf(path, sizeof path, "%s/sens.svg", g_tmp);
    assert_int_equal(hdd_servo_loop_plot_sensitivity(path, fr, "t", &al.ec), HDD_OK);
    const hdd_servo_loop *ls[1] = {l};
    snprintf(path, sizeof path, "%s/margins.svg", g_tmp);
    assert_int_equal(hdd_servo_loop_plot_margins(path, ls, 1, &al.ec), HDD_OK);
    FILE *null = fopen("/dev/null", "w");
    assert_int_equal(hdd_servo_loop_write_freqresp(null, fr, &al.ec), HDD_OK);
    assert_int_equal(hdd_servo_loop_write_crossovers(null, 1, 2, l, &al.ec), HDD_OK);
    fclose(null);
    assert_int_equal(live(&al.C), 0);
    hdd_servo_loop_fr_free(fr);
    assert_int_equal(live(&al.B), b_seq);
    hdd_servo_loop_free(l);

    free(pes), free(re);
    hdd_servo_dseq_free(seq);
    assert_int_equal(live(&al.B), 0);
    hdd_servo_controller_clear(&c);
    hdd_servo_dist_clear(&d);
    hdd_servo_modal_clear(&p.modal);
    assert_int_equal(live(&al.A), 0);
    assert_int_equal(live(&al.C), 0);
}

/* ---- the pivot plant's plan and work ------------------------------------------------------ */

typedef struct pivot_arg {
    const hdd_servo_pivot_params *p;
    hdd_servo_pivot_plan *pl;
    hdd_servo_pivot_work *w;
} pivot_arg;

static int pivot_create(void *ud, hdd_error *e)
{
    pivot_arg *a = ud;
    int rc = hdd_servo_pivot_plan_create(a->p, 5e-5, 1e-5, NULL, &a->pl, e);
    if (!rc) rc = hdd_servo_pivot_work_create(a->pl, &a->w, e);
    if (rc) assert_null(a->w);
    return rc;
}

static void pivot_free(void *ud)
{
    pivot_arg *a = ud;
    hdd_servo_pivot_work_free(a->w);
    hdd_servo_pivot_plan_free(a->pl);
    a->w = NULL;
    a->pl = NULL;
}

static void test_pivot_plan_work(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.02);
    hdd_servo_pivot_plan *pl = NULL;
    hdd_servo_pivot_work *w = NULL;
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 5e-5, 1e-5, NULL, &pl, &al.ea), HDD_OK);
    assert_int_equal(tag_alloc_owner(pl), 1);
    assert_int_equal(hdd_servo_pivot_work_create(pl, &w, &al.eb), HDD_OK); /* the work is B's */
    assert_int_equal(tag_alloc_owner(w), 2);
    const long made = atomic_load(&al.A.nalloc) + atomic_load(&al.B.nalloc);
    for (int k = 0; k < 200; k++) {
        const double u = k < 100 ? 2.0 : -2.0;
        assert_int_equal(hdd_servo_pivot_step(pl, w, u, u, &al.ec), HDD_OK);
    }
    assert_true(hdd_servo_pivot_events_total(w) > 0);
    assert_int_equal(atomic_load(&al.C.nalloc), 0);
    assert_int_equal(atomic_load(&al.A.nalloc) + atomic_load(&al.B.nalloc), made);
    hdd_servo_pivot_work_free(w);
    assert_int_equal(live(&al.B), 0);
    hdd_servo_pivot_plan_free(pl);
    assert_int_equal(live(&al.A), 0);

    /* out of memory at each allocation of the plan and of the work */
    pivot_arg pa = {&p, NULL, NULL};
    tag_fail f = {.call = pivot_create, .undo = pivot_free, .ud = &pa};
    tag_alloc_fail_each_with(&al.A, &f);
    assert_true(f.failed >= 10);
}

typedef struct read_fe_arg {
    const char *dir;
    const hdd_servo_pivot_fe_spec *spec;
    hdd_servo_pivot_params *p;
} read_fe_arg;

static int read_fe(void *ud, hdd_error *e)
{
    read_fe_arg *a = ud;
    return hdd_servo_pivot_read_fe(a->dir, a->spec, a->p, e);
}

/* the import of an FE arm (from the model in memory, and from the files of `hddyn modal`):
 * temporaries only; out of memory at each of the reader's allocations is HDD_ENOMEM, no leak;
 * a servo job on that arm (pivot.arm = fe) under A */
static void test_pivot_fe(void **state)
{
    (void)state;
    char deck[1024], dir[700];
    src_path("examples/thesis/arm.inp", deck, sizeof deck);
    snprintf(dir, sizeof dir, "%s/arm_modal", g_tmp);
    hdd_fe_model *fm = NULL;
    hdd_fe_modes *fr = NULL;
    assert_int_equal(hdd_fe_inp_read(deck, &fm, NULL, NULL), HDD_OK);
    hdd_fe_options fo;
    hdd_fe_options_default(&fo);
    assert_int_equal(hdd_fe_modal(fm, &fo, &fr, NULL), HDD_OK);
    hdd_outset *os = NULL;
    hdd_fe_write_opts wo;
    hdd_fe_write_opts_default(&wo);
    wo.nplots = 0;
    assert_int_equal(hdd_outset_create(dir, &os, NULL), HDD_OK);
    assert_int_equal(hdd_fe_write_results(os, fm, fr, &wo, NULL), HDD_OK);
    assert_int_equal(hdd_outset_commit(os, NULL), HDD_OK);
    hdd_outset_free(os);

    tag_three al;
    tag_three_init(&al);
    const hdd_servo_pivot_fe_spec spec = {17, 2, 11, 2, 0.02, 0.0, 1e-9};
    hdd_servo_pivot_params p1, p2;
    hdd_servo_pivot_params_default(&p1);
    hdd_servo_pivot_params_default(&p2);
    assert_int_equal(hdd_servo_pivot_from_fe(fm, fr, &spec, &p1, &al.eb), HDD_OK);
    assert_true(atomic_load(&al.B.nalloc) > 0);
    assert_int_equal(live(&al.B), 0);
    assert_int_equal(hdd_servo_pivot_read_fe(dir, &spec, &p2, &al.ec), HDD_OK);
    assert_true(atomic_load(&al.C.nalloc) > 0);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(p1.nmodes, p2.nmodes);
    assert_true(p1.nmodes > 0);
    read_fe_arg ra = {dir, &spec, &p2};
    tag_fail f = {.call = read_fe, .ud = &ra};
    tag_alloc_fail_each_with(&al.C, &f);
    assert_true(f.failed >= 7); /* the seven growing arrays */
    hdd_fe_modes_free(fr);
    hdd_fe_model_free(fm);

    /* the servo job on the imported arm */
    char path[1024], set[800];
    src_path("examples/servo/thesis.ini", path, sizeof path);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_load_file(sc, path, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_set(sc, "pivot.arm=fe", NULL), HDD_OK);
    snprintf(set, sizeof set, "pivot.fe_dir=%s", dir);
    assert_int_equal(hdd_scenario_set(sc, set, NULL), HDD_OK);
    hdd_servo_job *job = NULL;
    assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, &al.ea), HDD_OK);
    assert_true(live(&al.A) > 0);
    hdd_servo_job_free(job);
    assert_int_equal(live(&al.A), 0);
    hdd_scenario_free(sc);
}

/* ---- the sweep model ---------------------------------------------------------------------- */

typedef struct sweep_thread {
    const hdd_sweep_model *m;
    tag_alloc t;
    int rc;
    double metrics[64];
} sweep_thread;

static void *sweep_point(void *arg)
{
    sweep_thread *st = arg;
    hdd_error e;
    tag_alloc_context(&st->t, &e);
    void *w = NULL;
    static const char *const asg[] = {"servo.rpm=7100"};
    st->rc = st->m->worker_create(st->m->ctx, &w, &e);
    if (!st->rc) st->rc = st->m->eval(w, asg, 1, st->metrics, &e);
    st->m->worker_free(w);
    return NULL;
}

static void test_sweep_model(void **state)
{
    (void)state;
    char path[1024];
    src_path("examples/servo/ieej_v1.ini", path, sizeof path);
    static const char *const sets[] = {"servo.revolutions=4", "plant.dF_pct=0", "plant.loopgain=1",
                                       "servo.nrpe_spectral_points=0", "output.plots=none"};
    tag_three al;
    tag_three_init(&al);
    hdd_servo_sweep *s = NULL;
    assert_int_equal(hdd_servo_sweep_create(path, sets, 5, &s, &al.ea), HDD_OK);
    const long after_create = live(&al.A);
    assert_true(after_create > 0);
    assert_int_equal(tag_alloc_owner(hdd_servo_sweep_base(s)), 1);
    /* the base text grows through the sweep's allocator */
    assert_int_equal(hdd_servo_sweep_set_models(s, HDD_SERVO_MODELS_ALL, &al.eb), HDD_OK);
    assert_int_equal(live(&al.B), 0);
    assert_int_equal(tag_alloc_owner(hdd_servo_sweep_base(s)), 1);
    assert_int_equal(live(&al.A), after_create);
    const hdd_sweep_model *m = hdd_servo_sweep_model(s);
    /* a worker is a new object of the call that makes it; a point's run takes temporaries only */
    void *w = NULL;
    assert_int_equal(m->worker_create(m->ctx, &w, &al.eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(w), 2);
    assert_true(m->nmetrics <= 64);
    double met[64];
    static const char *const asg[] = {"servo.rpm=7100"};
    assert_int_equal(m->eval(w, asg, 1, met, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    m->worker_free(w);
    assert_int_equal(live(&al.B), 0);
    /* the point check of a plan */
    hdd_sweep_plan *plan = NULL;
    assert_int_equal(hdd_sweep_plan_create(hdd_servo_keys, hdd_servo_nkeys, &plan, NULL), HDD_OK);
    assert_int_equal(hdd_sweep_plan_add(plan, "servo.rpm=lin:7000:7200:2", NULL), HDD_OK);
    assert_int_equal(hdd_sweep_plan_finish(plan, NULL), HDD_OK);
    assert_int_equal(hdd_servo_sweep_check(s, plan, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    hdd_sweep_plan_free(plan);

    /* two points at once on two threads, each under its own allocator */
    sweep_thread st[2];
    for (int k = 0; k < 2; k++) {
        st[k].m = m;
        tag_alloc_init(&st[k].t, 21u + (unsigned)k);
    }
    test_threads_run(2, sweep_point, st, sizeof st[0]);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(st[k].rc, HDD_OK);
        assert_true(atomic_load(&st[k].t.nalloc) > 0);
        assert_int_equal(live(&st[k].t), 0);
        assert_memory_equal(st[k].metrics, met, m->nmetrics * sizeof(double));
    }
    assert_int_equal(live(&al.A), after_create);
    hdd_servo_sweep_free(s);
    assert_int_equal(live(&al.A), 0);
}

/* ---- the report builder --------------------------------------------------------------------- */

static void build_report(hdd_report *r)
{
    hdd_report_section(r, "s1", "Section <one>");
    hdd_report_subsection(r, "sub");
    for (int k = 0; k < 200; k++) hdd_report_text(r, "paragraph %d: %s", k, "a & b");
    const char *hdr[2] = {"x", "y"};
    const char *cells[4] = {hdd_report_strf(r, "%d", 1), hdd_report_strf(r, "%.3f", 2.5), "3", "4"};
    hdd_report_table(r, "a table", 2, hdr, 2, cells);
    hdd_report_figure(r, "fig.png", "a figure");
    hdd_report_check(r, 1, "a statement", "evidence");
    hdd_report_missing(r, "a part", "why");
    hdd_report_code(r, "hddyn servo");
}

typedef struct report_arg {
    tag_alloc *A; /* the report's allocator */
    hdd_report *r;
    FILE *out;
} report_arg;

static int report_create(void *ud, hdd_error *e)
{
    report_arg *a = ud;
    int rc = hdd_report_create("title", &a->r, e);
    if (rc) assert_null(a->r);
    return rc;
}

static void report_free(void *ud)
{
    report_arg *a = ud;
    hdd_report_free(a->r);
    a->r = NULL;
}

static void report_setup(void *ud)
{
    report_arg *a = ud;
    hdd_error ea;
    tag_alloc_context(a->A, &ea);
    assert_int_equal(hdd_report_create("title", &a->r, &ea), HDD_OK);
}

/* the builder's calls have no context: a failure is the report's, and its write's status */
static int report_build_write(void *ud, hdd_error *e)
{
    report_arg *a = ud;
    build_report(a->r);
    const int failed = hdd_report_failed(a->r);
    int rc = hdd_report_write(a->r, a->out, e);
    assert_int_equal(rc, failed ? HDD_ENOMEM : HDD_OK);
    return rc;
}

static void test_report(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);
    hdd_report *r = NULL;
    assert_int_equal(hdd_report_create("title", &r, &al.ea), HDD_OK);
    assert_int_equal(tag_alloc_owner(r), 1);
    build_report(r); /* the builder's calls have no context: everything is the report's */
    assert_false(hdd_report_failed(r));
    assert_int_equal(live(&al.B), 0);
    FILE *null = fopen("/dev/null", "w");
    assert_int_equal(hdd_report_write(r, null, &al.eb), HDD_OK);
    assert_int_equal(live(&al.B), 0);
    hdd_report_free(r);
    assert_int_equal(live(&al.A), 0);

    /* out of memory: at each allocation of the creation, then of the builder calls (which
     * record the failure in the report: its write says HDD_ENOMEM) */
    report_arg ra = {&al.A, NULL, null};
    assert_true(tag_alloc_fail_each(&al.A, report_create, report_free, &ra) >= 1);
    tag_fail f = {.call = report_build_write, .undo = report_free, .setup = report_setup, .ud = &ra, .ctx = &al.B};
    tag_alloc_fail_each_with(&al.A, &f);
    assert_true(f.failed >= 5);
    fclose(null);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_job),
        cmocka_unit_test(test_job_pivot),
        cmocka_unit_test(test_job_out_of_memory),
        cmocka_unit_test(test_job_two_threads),
        cmocka_unit_test(test_descriptions_sim_loop),
        cmocka_unit_test(test_pivot_plan_work),
        cmocka_unit_test(test_pivot_fe),
        cmocka_unit_test(test_sweep_model),
        cmocka_unit_test(test_report),
    };
    return cmocka_run_group_tests(tests, setup_tmp, teardown_tmp);
}
