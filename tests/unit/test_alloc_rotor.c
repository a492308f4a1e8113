/* test_alloc_rotor.c: the caller's-context allocator (docs/api.md, "Memory") in the rotor
 * modules: rotordyn.h (the gyroscopic FE rotor: model, plan on the dense and the ARPACK path,
 * modes, Campbell diagram, critical speeds, unbalance and static response, orbits and their
 * plot, torsional and axial chains, fluid-film bearings, the `hddyn rotor` job) and rotor.h
 * (the lumped spindle: model, modes, plan and workspaces, the `hddyn spindle` job).
 *
 * Each object is made under the checking allocator A (id 1); the later calls get contexts of
 * other allocators B (2) and C (3). The rules held: A made blocks; every later call gives all
 * of its temporaries back (B.live == 0, C.live == 0 when it returns); what a call makes for an
 * object it was not given a context for (a job's results) comes from the object's own
 * allocator; a new object or raw array a call returns comes from the call's allocator; after
 * the _free, A.live == 0. A block freed through the wrong allocator aborts inside tag_alloc.
 * Failure injection (fail_after = 1, 2, ... until a run succeeds) shows that every failed
 * allocation comes back as HDD_ENOMEM with nothing leaked. Two threads run the same job at
 * once with two allocators. */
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
#include "hddyn/rotor.h"
#include "hddyn/rotordyn.h"
#include "support/tag_alloc.h"
#include "support/threads.h"

#define ROTOR_DIR HDD_SOURCE_DIR "/examples/rotor/"

/* the thesis spindle with fewer speeds */
static const char *const thesis_small[] = {"analysis.speed_range_rpm=0,60000,13", "response.speed_range_rpm=300,60000,9"};

static long live(tag_alloc *t)
{
    return atomic_load(&t->live);
}
static long made(tag_alloc *t)
{
    return atomic_load(&t->nalloc);
}

/* a scenario of the rotor keys, made with the default allocator (io.h's own) */
static hdd_scenario *rotor_scenario(const char *file, const char *const *sets, size_t nsets)
{
    hdd_error d;
    hdd_error_init(&d, NULL);
    hdd_scenario *sc = NULL;
    char path[4200];
    snprintf(path, sizeof path, "%s%s", ROTOR_DIR, file);
    int rc = hdd_scenario_create_families(hdd_rotordyn_keys, hdd_rotordyn_nkeys, path, NULL, sets, nsets, &sc, &d);
    if (rc) fprintf(stderr, "%s\n", d.msg);
    assert_int_equal(rc, HDD_OK);
    return sc;
}

static char *temp_dir(char *buf, size_t len)
{
    const char *base = getenv("TMPDIR");
    snprintf(buf, len, "%s/hddyn-alloc-rotor-XXXXXX", base && *base ? base : "/tmp");
    assert_non_null(mkdtemp(buf));
    return buf;
}

static void remove_tree(const char *dir)
{
    char cmd[4300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* ---- the `hddyn rotor` job ---- */

/* Loads (A), runs (B), runs again (C: the first run's results go back to A), writes (C), reads
 * and frees one rotor job. */
static void rotor_job_cycle(const char *file, const char *const *sets, size_t nsets)
{
    tag_three al;
    tag_three_init(&al);
    hdd_scenario *sc = rotor_scenario(file, sets, nsets);
    hdd_rotordyn_job *job = NULL;
    assert_int_equal(hdd_rotordyn_job_create(sc, &job, &al.ea), HDD_OK);
    hdd_scenario_free(sc);
    assert_true(made(&al.A) > 0);
    assert_int_equal(tag_alloc_owner(job), 1);
    assert_int_equal(tag_alloc_owner(hdd_rotordyn_job_model(job)), 1);
    assert_int_equal(tag_alloc_owner(hdd_rotordyn_job_model(job)->z), 1);
    long a_created = live(&al.A);

    int rc = hdd_rotordyn_job_run(job, NULL, &al.eb);
    if (rc) fprintf(stderr, "%s\n", al.eb.msg);
    assert_int_equal(rc, HDD_OK);
    assert_int_equal(live(&al.B), 0);
    assert_true(made(&al.B) > 0); /* the run's temporaries came from B ... */
    long a_run = live(&al.A);
    assert_true(a_run > a_created); /* ... and its results from A */
    const hdd_rd_campbell *camp = hdd_rotordyn_job_campbell(job);
    assert_int_equal(tag_alloc_owner(camp), 1);
    assert_int_equal(tag_alloc_owner(camp->at[0].wd), 1);
    assert_int_equal(tag_alloc_owner(camp->branch), 1);
    size_t ncrit = 0;
    const hdd_rd_critical *crit = hdd_rotordyn_job_criticals(job, &ncrit);
    assert_true(ncrit > 0);
    assert_int_equal(tag_alloc_owner(crit), 1);
    hdd_rd_results res;
    assert_int_equal(hdd_rotordyn_job_results(job, &res), HDD_OK);
    if (res.nresp) assert_int_equal(tag_alloc_owner(res.resp_re), 1);
    if (res.torsion) assert_int_equal(tag_alloc_owner(res.chain_hz[HDD_RD_TORSION]), 1);
    double w0 = camp->at[1].wd[0], c0 = crit[0].omega;

    /* a second run drops the first's results (through A) and makes the same again */
    assert_int_equal(hdd_rotordyn_job_run(job, NULL, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.A), a_run);
    camp = hdd_rotordyn_job_campbell(job);
    crit = hdd_rotordyn_job_criticals(job, &ncrit);
    assert_true(camp->at[1].wd[0] == w0 && crit[0].omega == c0);

    /* writing: every temporary from C (the outset is io.h's, made with the default allocator) */
    char dir[4200];
    temp_dir(dir, sizeof dir);
    hdd_error d;
    hdd_error_init(&d, NULL);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &d), HDD_OK);
    long a_before = made(&al.A), b_before = made(&al.B);
    rc = hdd_rotordyn_job_write(job, os, &al.ec);
    if (rc) fprintf(stderr, "%s\n", al.ec.msg);
    assert_int_equal(rc, HDD_OK);
    assert_int_equal(hdd_outset_commit(os, &d), HDD_OK);
    hdd_outset_free(os);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(made(&al.A), a_before); /* a const job: nothing added to it */
    assert_int_equal(made(&al.B), b_before);
    FILE *f = fopen("/dev/null", "w");
    assert_non_null(f);
    hdd_rotordyn_job_print(job, f);
    fclose(f);
    remove_tree(dir);
    hdd_rotordyn_job_free(job);
    tag_three_assert_empty(&al);
}

static void test_rotor_job_dense(void **state)
{
    (void)state;
    const char *sets[] = {thesis_small[0], thesis_small[1], "analysis.solver=dense"};
    rotor_job_cycle("thesis_spindle.ini", sets, 3);
}

static void test_rotor_job_arpack(void **state)
{
    (void)state;
    const char *sets[] = {thesis_small[0], thesis_small[1], "analysis.solver=arpack", "rotor.torsion=true"};
    rotor_job_cycle("thesis_spindle.ini", sets, 4);
}

/* fluid-film (short journal) bearings, Friswell's example 5.9.6 */
static void test_rotor_job_fluid_film(void **state)
{
    (void)state;
    rotor_job_cycle("friswell_5_9_6.ini", NULL, 0);
}

/* ---- the rotordyn objects one by one ---- */

/* A uniform 1 m shaft of ne elements with a disk in the middle on two bearings (tables over
 * speed, from the model's allocator), made with context e. */
static hdd_rotordyn_model *shaft_on_bearings(size_t ne, hdd_error *e, hdd_error *later)
{
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(ne + 1, 1, 2, &m, e), HDD_OK);
    for (size_t i = 0; i <= ne; i++)
        m->z[i] = (double)i / (double)ne;
    for (size_t k = 0; k < ne; k++) {
        m->od[k] = 0.04;
        m->id[k] = 0;
    }
    m->E = 211e9;
    m->G = 81.2e9;
    m->rho = 7810;
    hdd_rotordyn_disk_annulus(0.05, 0.3, 0.04, 7810, &m->disks[0]);
    m->disks[0].node = ne / 2;
    for (size_t b = 0; b < 2; b++) {
        /* the tables come from the model's allocator whichever context the call has */
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 2, later), HDD_OK);
        hdd_rd_bearing *br = &m->bearings[b];
        br->node = b ? ne : 0;
        br->speeds[0] = 0;
        br->speeds[1] = 3000;
        for (int p = 0; p < 2; p++) {
            br->k[HDD_RD_XX][p] = 2e7 * (1 + 0.2 * p);
            br->k[HDD_RD_YY][p] = 3e7 * (1 + 0.2 * p);
            br->k[HDD_RD_XY][p] = 1e6 * p;
            br->c[HDD_RD_XX][p] = br->c[HDD_RD_YY][p] = 200;
        }
    }
    assert_int_equal(tag_alloc_owner(m->bearings[1].k[HDD_RD_YY]), tag_alloc_owner(m));
    return m;
}

static void rotordyn_objects(int solver)
{
    tag_three al;
    tag_three_init(&al);
    hdd_rotordyn_model *m = shaft_on_bearings(20, &al.ea, &al.eb);
    assert_int_equal(live(&al.B), 0);
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = 4;
    o.solver = solver;
    hdd_rotordyn_plan *p = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, &al.ea), HDD_OK);
    assert_string_equal(hdd_rotordyn_plan_solver(p), solver == HDD_RD_SOLVER_ARPACK ? "arpack" : "dgeev");
    assert_int_equal(tag_alloc_owner(p), 1);
    size_t nf = hdd_rotordyn_plan_ndof(p);

    /* a modes object of C; solving (B) allocates nothing anywhere */
    hdd_rd_modes *md = NULL;
    assert_int_equal(hdd_rd_modes_create(4, nf, &md, &al.ec), HDD_OK);
    assert_int_equal(tag_alloc_owner(md), 3);
    assert_int_equal(tag_alloc_owner(md->shape_re), 3);
    long na = made(&al.A), nb = made(&al.B), nc = made(&al.C);
    assert_int_equal(hdd_rotordyn_solve(p, 500, md, &al.eb), HDD_OK);
    assert_int_equal(md->nmodes, 4);
    assert_true(md->residual < 1e-10);
    /* the unbalance and static responses: no allocation either */
    double *X = calloc(4 * nf, sizeof *X), *F = calloc(2 * nf, sizeof *F);
    assert_non_null(X);
    assert_non_null(F);
    hdd_rd_unbalance u = {10, 1e-4, 0};
    assert_int_equal(hdd_rotordyn_unbalance(p, 300, 1, &u, X, X + nf, &al.eb), HDD_OK);
    F[4 * 10 + 1] = -1000;
    assert_int_equal(hdd_rotordyn_static(p, 0, F, F + nf, X + 2 * nf, X + 3 * nf, &al.eb), HDD_OK);
    assert_true(X[2 * nf + 4 * 10 + 1] < 0); /* the shaft sags under a downward load */
    assert_int_equal(made(&al.A), na);
    assert_int_equal(made(&al.B), nb);
    assert_int_equal(made(&al.C), nc);

    /* orbits of C, filled with B's context (no allocation), freed through C */
    hdd_rd_orbits *ob = NULL;
    assert_int_equal(hdd_rd_orbits_create(21, 16, &ob, &al.ec), HDD_OK);
    assert_int_equal(tag_alloc_owner(ob->x), 3);
    nc = made(&al.C);
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 0, 1.0, ob, &al.eb), HDD_OK);
    assert_int_equal(made(&al.B), nb);
    assert_int_equal(made(&al.C), nc);
    hdd_rd_orbits_free(ob);
    hdd_rd_modes_free(md);
    assert_int_equal(live(&al.C), 0);

    /* the Campbell diagram: a new object from the call's allocator (B); the plan allocates nothing */
    double w[11];
    for (int k = 0; k < 11; k++)
        w[k] = 300.0 * k;
    hdd_rd_campbell *camp = NULL;
    na = made(&al.A);
    assert_int_equal(hdd_rotordyn_campbell(p, w, 11, NULL, &camp, &al.eb), HDD_OK);
    assert_int_equal(made(&al.A), na);
    assert_int_equal(tag_alloc_owner(camp), 2);
    assert_int_equal(tag_alloc_owner(camp->at[5].shape_im), 2);
    long b_camp = live(&al.B);
    assert_true(b_camp > 0);
    /* critical speeds: a raw array of C's, freed through it */
    double h[2] = {1, 2};
    hdd_rd_critical *cr = NULL;
    size_t ncr = 0;
    assert_int_equal(hdd_rotordyn_criticals(camp, h, 2, &cr, &ncr, &al.ec), HDD_OK);
    assert_true(ncr > 0);
    assert_int_equal(tag_alloc_owner(cr), 3);
    assert_int_equal(live(&al.C), 1);
    for (size_t i = 1; i < ncr; i++)
        assert_true(cr[i].omega >= cr[i - 1].omega);
    hdd_mem_free(hdd_error_allocator(&al.ec), cr);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.B), b_camp);

    /* the mode pictures drawn with C's context from B's diagram */
    char dir[4200], png[4300];
    temp_dir(dir, sizeof dir);
    snprintf(png, sizeof png, "%s/orbits.png", dir);
    int rc = hdd_rotordyn_plot_orbits(png, NULL, m, &camp->at[3], 4, &al.ec);
    if (rc) fprintf(stderr, "%s\n", al.ec.msg);
    assert_int_equal(rc, HDD_OK);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(access(png, F_OK), 0);
    remove_tree(dir);
    hdd_rd_campbell_free(camp);
    assert_int_equal(live(&al.B), 0);

    /* the torsional and axial chains: temporaries of the call's context only */
    double fz[4];
    size_t nfound = 0;
    m->clamp_ta[0] = 1;
    assert_int_equal(hdd_rotordyn_chain_modes(m, HDD_RD_TORSION, 4, fz, &nfound, &al.eb), HDD_OK);
    assert_int_equal(nfound, 4);
    assert_int_equal(hdd_rotordyn_chain_modes(m, HDD_RD_AXIAL, 4, fz, &nfound, &al.ec), HDD_OK);
    tag_three_assert_bc_empty(&al);

    hdd_rotordyn_plan_free(p);
    /* a bearing's tables replaced: the old ones go back to the model's allocator */
    long a_model = live(&al.A);
    assert_int_equal(hdd_rotordyn_bearing_alloc(m, 0, 5, &al.eb), HDD_OK);
    assert_int_equal(live(&al.A), a_model);
    hdd_rotordyn_model_free(m);
    assert_int_equal(live(&al.A), 0);
    assert_int_equal(live(&al.B), 0);
    free(X);
    free(F);
}

static void test_rotordyn_objects_dense(void **state)
{
    (void)state;
    rotordyn_objects(HDD_RD_SOLVER_DENSE);
}

static void test_rotordyn_objects_arpack(void **state)
{
    (void)state;
    rotordyn_objects(HDD_RD_SOLVER_ARPACK);
}

/* ---- no leak on any failed allocation ---- */

/* the small rotor job of ini under allocator t (create with ctx, run with run_ctx) */
static int small_rotor_job(hdd_scenario *sc, hdd_error *ctx, hdd_error *run_ctx, hdd_rotordyn_job **job)
{
    int rc = hdd_rotordyn_job_create(sc, job, ctx);
    if (!rc) rc = hdd_rotordyn_job_run(*job, NULL, run_ctx);
    return rc;
}

/* the small rotor job's creation (context ea, or the attempt's) and run (context eb, or the
 * attempt's) */
typedef struct rotor_arg {
    hdd_scenario *sc;
    hdd_error *ea, *eb; /* NULL: the attempt's context */
    hdd_rotordyn_job *job;
} rotor_arg;

static int rotor_call(void *ud, hdd_error *e)
{
    rotor_arg *a = ud;
    int rc = small_rotor_job(a->sc, a->ea ? a->ea : e, a->eb ? a->eb : e, &a->job);
    if (rc != HDD_OK && rc != HDD_ENOMEM) fprintf(stderr, "%s\n", e->msg);
    return rc;
}

static void rotor_free(void *ud)
{
    rotor_arg *a = ud;
    hdd_rotordyn_job_free(a->job);
    a->job = NULL;
}

static void rotor_job_failures(const char *file, const char *const *sets, size_t nsets)
{
    hdd_scenario *sc = rotor_scenario(file, sets, nsets);
    tag_alloc A, B;
    tag_alloc_init(&A, 1);
    tag_alloc_init(&B, 2);
    hdd_error ea;
    tag_alloc_context(&A, &ea);
    /* A fails: the job's own blocks, at creation and in the run */
    rotor_arg ra = {sc, NULL, NULL, NULL};
    assert_true(tag_alloc_fail_each(&A, rotor_call, rotor_free, &ra) > 9);
    /* B fails: the run's temporaries (the job's own blocks come from A, which gets them back) */
    rotor_arg rb = {sc, &ea, NULL, NULL};
    tag_fail f = {.call = rotor_call, .undo = rotor_free, .ud = &rb, .watch = {&A}};
    assert_true(tag_alloc_fail_each_with(&B, &f) > 0);
    hdd_scenario_free(sc);
}

static void test_rotor_job_out_of_memory(void **state)
{
    (void)state;
    /* a small thesis spindle (one element per segment), both solver paths, torsion too */
    const char *dense[] = {"rotor.refine=1", "analysis.speed_range_rpm=0,60000,4", "response.speed_range_rpm=300,60000,3",
                           "analysis.solver=dense", "rotor.torsion=true"};
    rotor_job_failures("thesis_spindle.ini", dense, 5);
    const char *arpack[] = {"rotor.refine=1", "analysis.speed_range_rpm=0,60000,4", "analysis.solver=arpack"};
    rotor_job_failures("thesis_spindle.ini", arpack, 3);
    rotor_job_failures("friswell_5_9_6.ini", (const char *[]){"analysis.speed_range_rpm=100,4000,4"}, 1);
}

/* plan, Campbell diagram and criticals on a failing allocator (a: its table, for the criticals'
 * array) */
typedef struct campbell_arg {
    const hdd_rotordyn_model *m;
    const hdd_rotordyn_opts *o;
    const double *w, *h;
    const hdd_allocator *a;
    hdd_rotordyn_plan *p;
    hdd_rd_campbell *camp;
    hdd_rd_critical *cr;
    size_t ncr;
} campbell_arg;

static int campbell_call(void *ud, hdd_error *e)
{
    campbell_arg *c = ud;
    /* a call that fails returns no object */
    int rc = hdd_rotordyn_plan_create(c->m, c->o, &c->p, e);
    assert_true(rc == HDD_OK ? c->p != NULL : c->p == NULL);
    if (!rc) {
        rc = hdd_rotordyn_campbell(c->p, c->w, 6, NULL, &c->camp, e);
        assert_true(rc == HDD_OK ? c->camp != NULL : c->camp == NULL);
    }
    if (!rc) {
        rc = hdd_rotordyn_criticals(c->camp, c->h, 1, &c->cr, &c->ncr, e);
        assert_true(rc == HDD_OK ? c->cr != NULL : c->cr == NULL && c->ncr == 0);
    }
    return rc;
}

static void campbell_free(void *ud)
{
    campbell_arg *c = ud;
    hdd_mem_free(c->a, c->cr);
    hdd_rd_campbell_free(c->camp);
    hdd_rotordyn_plan_free(c->p);
    c->cr = NULL;
    c->camp = NULL;
    c->p = NULL;
    c->ncr = 0;
}
static void test_rotordyn_objects_out_of_memory(void **state)
{
    (void)state;
    tag_alloc M;
    tag_alloc_init(&M, 4);
    hdd_error em;
    tag_alloc_context(&M, &em);
    hdd_rotordyn_model *m = shaft_on_bearings(12, &em, &em);
    long m_live = live(&M);
    double w[6] = {0, 600, 1200, 1800, 2400, 3000}, h = 1;
    for (int solver = HDD_RD_SOLVER_DENSE; solver <= HDD_RD_SOLVER_ARPACK; solver++) {
        hdd_rotordyn_opts o;
        hdd_rotordyn_opts_default(&o);
        o.nmodes = 4;
        o.solver = solver;
        tag_alloc A;
        tag_alloc_init(&A, 1);
        campbell_arg ca = {m, &o, w, &h, &A.a, NULL, NULL, NULL, 0};
        assert_true(tag_alloc_fail_each(&A, campbell_call, campbell_free, &ca) >= 19);
    }
    assert_int_equal(live(&M), m_live);
    hdd_rotordyn_model_free(m);
    assert_int_equal(live(&M), 0);
}

/* ---- two threads, one job each, two allocators ---- */

typedef struct job_thread {
    hdd_scenario *sc;
    tag_alloc t;
    int rc;
    double wd, crit;
} job_thread;

static void *run_job_thread(void *arg)
{
    job_thread *j = arg;
    hdd_error e;
    tag_alloc_context(&j->t, &e);
    hdd_rotordyn_job *job = NULL;
    j->rc = small_rotor_job(j->sc, &e, &e, &job);
    if (j->rc) fprintf(stderr, "thread: %s\n", e.msg);
    if (j->rc == HDD_OK) {
        size_t nc = 0;
        j->wd = hdd_rotordyn_job_campbell(job)->at[2].wd[1];
        j->crit = hdd_rotordyn_job_criticals(job, &nc)[0].omega;
    }
    hdd_rotordyn_job_free(job);
    return NULL;
}

static void test_rotor_jobs_in_two_threads(void **state)
{
    (void)state;
    if (!hdd_blas_thread_safe()) skip(); /* LAPACK may not be called from two threads at once here */
    /* both paths: the ARPACK runs take turns on the library's ARPACK lock (ARPACK keeps its
     * state in static variables: without the lock two such jobs failed to converge or failed
     * the residual check in every try), the dense ones run at once; each thread's numbers
     * equal a run alone, bit for bit */
    for (int arp = 0; arp < 2; arp++) {
        const char *sets[] = {thesis_small[0], thesis_small[1], arp ? "analysis.solver=arpack" : "analysis.solver=dense"};
        hdd_scenario *sc = rotor_scenario("thesis_spindle.ini", sets, 3);
        job_thread alone = {.sc = sc};
        tag_alloc_init(&alone.t, 4);
        run_job_thread(&alone);
        assert_int_equal(alone.rc, HDD_OK);
        for (int rep = 0; rep < 3; rep++) {
            job_thread j[2] = {{.sc = sc}, {.sc = sc}};
            tag_alloc_init(&j[0].t, 5);
            tag_alloc_init(&j[1].t, 6);
            test_threads_run(2, run_job_thread, j, sizeof j[0]);
            for (int k = 0; k < 2; k++) {
                assert_int_equal(j[k].rc, HDD_OK);
                assert_true(made(&j[k].t) > 0);
                assert_int_equal(live(&j[k].t), 0);
                assert_true(j[k].wd == alone.wd && j[k].crit == alone.crit);
            }
        }
        hdd_scenario_free(sc);
    }
}

/* ---- rotor.h: the lumped spindle ---- */

static hdd_scenario *spindle_scenario(const char *const *sets, size_t nsets)
{
    hdd_error d;
    hdd_error_init(&d, NULL);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, &d), HDD_OK);
    assert_int_equal(hdd_scenario_load_file(sc, HDD_SOURCE_DIR "/examples/spindle/thesis.ini", &d), HDD_OK);
    for (size_t i = 0; i < nsets; i++)
        assert_int_equal(hdd_scenario_set(sc, sets[i], &d), HDD_OK);
    return sc;
}

static void test_spindle_job(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);
    /* an operating speed beyond real drives' gives a plausibility warning: the job keeps a copy */
    const char *sets[] = {"response.points=40", "spindle.rpm=40000"};
    hdd_scenario *sc = spindle_scenario(sets, 2);
    hdd_spindle_job *job = NULL;
    assert_int_equal(hdd_spindle_job_create(sc, &job, &al.ea), HDD_OK);
    hdd_scenario_free(sc);
    assert_int_equal(tag_alloc_owner(job), 1);
    assert_int_equal(tag_alloc_owner(hdd_spindle_job_model(job)->mass), 1);
    long a_created = live(&al.A);
    assert_int_equal(hdd_spindle_job_run(job, NULL, &al.eb), HDD_OK);
    assert_int_equal(live(&al.B), 0);
    assert_true(made(&al.B) > 0);
    long a_run = live(&al.A);
    assert_true(a_run > a_created);
    const hdd_rotor_modes *mw = hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL);
    assert_int_equal(tag_alloc_owner(mw), 1);
    assert_true(fabs(mw->freq_hz[0] / 19310 - 1) < 1e-3); /* thesis Table 4.2 */
    assert_true(hdd_spindle_job_modal_direct_diff(job) < 1e-8);
    assert_int_equal(hdd_spindle_job_run(job, NULL, &al.ec), HDD_OK);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.A), a_run);

    char dir[4200];
    temp_dir(dir, sizeof dir);
    hdd_error d;
    hdd_error_init(&d, NULL);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &d), HDD_OK);
    long na = made(&al.A);
    assert_int_equal(hdd_spindle_job_write(job, os, &al.ec), HDD_OK);
    assert_int_equal(hdd_outset_commit(os, &d), HDD_OK);
    hdd_outset_free(os);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(made(&al.A), na);
    remove_tree(dir);
    FILE *f = fopen("/dev/null", "w");
    assert_non_null(f);
    hdd_spindle_job_print(job, f);
    fclose(f);
    hdd_spindle_job_free(job);
    assert_int_equal(live(&al.A), 0);
}

/* the spindle job's creation under a context of allocator A and its run under one of B; the one
 * that is not the attempt's (NULL) is made here, and its error comes back in the attempt's */
typedef struct spindle_arg {
    const hdd_scenario *sc;
    tag_alloc *A, *B;
    hdd_spindle_job *job;
} spindle_arg;

static int spindle_call(void *ud, hdd_error *e)
{
    spindle_arg *a = ud;
    hdd_error other;
    tag_alloc_context(a->A ? a->A : a->B, &other);
    int rc = hdd_spindle_job_create(a->sc, &a->job, a->A ? &other : e);
    if (!rc) rc = hdd_spindle_job_run(a->job, NULL, a->B ? &other : e);
    if (rc && a->job) assert_null(hdd_spindle_job_modes(a->job, HDD_ROTOR_WHIRL)); /* a failed run: no result */
    if (other.code) hdd_error_set(e, other.code, other.file, other.line, "%s", other.msg);
    return rc;
}

static void spindle_free(void *ud)
{
    spindle_arg *a = ud;
    hdd_spindle_job_free(a->job);
    a->job = NULL;
}

static void test_spindle_job_out_of_memory(void **state)
{
    (void)state;
    const char *sets[] = {"response.points=5"};
    hdd_scenario *sc = spindle_scenario(sets, 1);
    tag_alloc A, B;
    tag_alloc_init(&A, 1);
    tag_alloc_init(&B, 2);
    for (int which = 0; which < 2; which++) {
        /* which 0: the creation's and the job's blocks (A) fail; 1: the run's (B) */
        spindle_arg sa = {sc, which ? &A : NULL, which ? NULL : &B, NULL};
        tag_fail f = {.call = spindle_call, .undo = spindle_free, .ud = &sa, .watch = {which ? &A : &B}};
        assert_true(tag_alloc_fail_each_with(which ? &B : &A, &f) > 1);
    }
    hdd_scenario_free(sc);
}

/* model, modes, plan under A; workspaces of B and C in two threads; responses allocate nothing */
typedef struct work_thread {
    const hdd_rotor_plan *p;
    tag_alloc t;
    int rc;
    long made_in_loop;
    double x[4][8];
} work_thread;

static void *respond_thread(void *arg)
{
    work_thread *j = arg;
    hdd_error e;
    tag_alloc_context(&j->t, &e);
    hdd_rotor_work *w = NULL;
    j->rc = hdd_rotor_work_create(j->p, &w, &e);
    if (j->rc) return NULL;
    long before = atomic_load(&j->t.nalloc);
    for (int k = 0; k < 200 && !j->rc; k++)
        j->rc = hdd_rotor_response_modal(j->p, w, 1000 + 100 * k, j->x[0], j->x[1], j->x[2], j->x[3]);
    if (!j->rc) j->rc = hdd_rotor_response_direct(j->p, w, 3000, j->x[0], j->x[1], j->x[2], j->x[3]);
    j->made_in_loop = atomic_load(&j->t.nalloc) - before;
    hdd_rotor_work_free(w);
    return NULL;
}

static void test_spindle_plan_threads(void **state)
{
    (void)state;
    tag_alloc A;
    tag_alloc_init(&A, 1);
    hdd_error ea;
    tag_alloc_context(&A, &ea);
    hdd_rotor_geometry g = {8, 0.0635, 68.6e9, 26.5e9, 0.032, 0.028, 0.105, 0.00066, 2710};
    hdd_rotor_model *m = NULL;
    assert_int_equal(hdd_rotor_model_from_geometry(&g, &m, &ea), HDD_OK);
    assert_int_equal(tag_alloc_owner(m->k_whirl), 1);
    double me[8] = {1e-6, 0, 0, 0, 0, 0, 0, 1e-6}, ph[8] = {0}, z[8];
    for (int i = 0; i < 8; i++)
        z[i] = 0.02;
    hdd_rotor_excitation ex = {me, ph, z, z, 0.01, 1, 0};
    /* modes alone: a new result of the call's allocator */
    tag_alloc B;
    tag_alloc_init(&B, 2);
    hdd_error eb;
    tag_alloc_context(&B, &eb);
    hdd_rotor_modes *md = NULL;
    assert_int_equal(hdd_rotor_modes_solve(m, HDD_ROTOR_TORSION, &md, &eb), HDD_OK);
    assert_int_equal(tag_alloc_owner(md->shapes), 2);
    assert_int_equal(live(&B), 3 + 1); /* the result and its three arrays */
    hdd_rotor_modes_free(md);
    assert_int_equal(live(&B), 0);
    hdd_rotor_plan *p = NULL;
    assert_int_equal(hdd_rotor_plan_create(m, &ex, &p, &ea), HDD_OK);
    assert_int_equal(tag_alloc_owner(hdd_rotor_plan_modes(p, HDD_ROTOR_WHIRL)), 1);
    long na = made(&A);
    work_thread j[2] = {{.p = p}, {.p = p}};
    tag_alloc_init(&j[0].t, 2);
    tag_alloc_init(&j[1].t, 3);
    test_threads_run(2, respond_thread, j, sizeof j[0]);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(j[k].rc, HDD_OK);
        assert_true(made(&j[k].t) > 0);
        assert_int_equal(j[k].made_in_loop, 0);
        assert_int_equal(live(&j[k].t), 0);
    }
    assert_memory_equal(j[0].x, j[1].x, sizeof j[0].x);
    assert_int_equal(made(&A), na); /* a const plan */
    hdd_rotor_plan_free(p);
    hdd_rotor_model_free(m);
    assert_int_equal(live(&A), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotor_job_dense),
        cmocka_unit_test(test_rotor_job_arpack),
        cmocka_unit_test(test_rotor_job_fluid_film),
        cmocka_unit_test(test_rotordyn_objects_dense),
        cmocka_unit_test(test_rotordyn_objects_arpack),
        cmocka_unit_test(test_rotor_job_out_of_memory),
        cmocka_unit_test(test_rotordyn_objects_out_of_memory),
        cmocka_unit_test(test_rotor_jobs_in_two_threads),
        cmocka_unit_test(test_spindle_job),
        cmocka_unit_test(test_spindle_job_out_of_memory),
        cmocka_unit_test(test_spindle_plan_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
