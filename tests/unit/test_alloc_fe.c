/* test_alloc_fe.c: the FE, eigensolver and UFF modules take their memory from the caller's
 * context (docs/api.md "Memory"), held to it by the checking allocator (support/tag_alloc.h):
 * - an FE model read from a small deck (with an *INCLUDE, GENERATE, ELSET= node sets and an
 *   output request the reader notes) is allocator A's, notes included; adds that grow it in
 *   calls under another context B still grow it from A, and B holds nothing afterwards;
 *   validation and assembly under B and C leave nothing / make a system of C's;
 * - hdd_fe_modal, dense and sparse, under B: the result is B's (its arrays too), the
 *   frequencies equal bit for bit those computed with the default allocator and the
 *   Euler-Bernoulli closed form to 0.5 %; the writers and the plot under C hold nothing after,
 *   also when one of their requests fails;
 * - every one of the requests of the deck reader and of both modal paths failing in turn
 *   (support/tag_alloc.h tag_alloc_fail_each): HDD_ENOMEM, nothing kept, or the run succeeds
 *   when the request was one it may go without (the sparse path's block ordering in
 *   eig/sparse.c, a note of the deck reader, which it then counts as dropped); the writers
 *   may go without none;
 * - the modal job: created under A, run under B, written under C, run again under C, freed:
 *   the results are A's (the job's), B and C hold nothing after their calls, A nothing after
 *   the free; failing requests of create (A) and of a run's temporaries (B) and results (A;
 *   the run replacing a run's results, and the run after a failed run);
 *   two threads running jobs at once (dense and sparse in turn) with their own allocators;
 * - FRF synthesis (the set equal to the modal sum computed here) and the DOF list parser;
 * - UFF 58: a record made under A, written under B, read back under C (to the 13 digits of
 *   E20.12 in ASCII, bit-identical in 58b),
 *   reading with every request failing in turn.
 * CHOLMOD's memory (the sparse factor) comes from the default allocator (eig.h); the FRF set's
 * own arrays come from the frf module (its allocator rules are that module's). */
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

#include "hddyn/fe.h" /* before fe_frf.h's <complex.h> */
#include "hddyn/fe_frf.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_job.h"
#include "hddyn/fe_write.h"
#include "hddyn/io.h"
#include "hddyn/uff.h"
#include "support/tag_alloc.h"
#include "support/threads.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define LIVE(t) atomic_load(&(t).live)

static char g_dir[512], g_deck[600];

/* A steel cantilever, 1 m, RECT 20 x 10 mm, 20 B31 elements, clamped at node 1, its nodes in an
 * included file; the weak-axis first bending frequency (Euler-Bernoulli) is
 * 1.8751^2 / (2 pi) sqrt(E I / (rho A)) with I = 0.02 * 0.01^3 / 12. */
static void write_deck(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(g_dir, sizeof g_dir, "%s/hddyn_test_alloc_fe_%ld", base ? base : "/tmp", (long)getpid());
    mkdir(g_dir, 0755);
    char path[700];
    snprintf(path, sizeof path, "%s/nodes.inp", g_dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "*NODE, NSET=ALL\n");
    for (int i = 0; i <= 20; i++) fprintf(f, "%d, %.17g, 0, 0\n", i + 1, 0.05 * i);
    assert_int_equal(fclose(f), 0);
    snprintf(g_deck, sizeof g_deck, "%s/beam.inp", g_dir);
    f = fopen(g_deck, "w");
    assert_non_null(f);
    fprintf(f, "*HEADING\nsteel cantilever\nfor the allocator test\n*INCLUDE, INPUT=nodes.inp\n"
               "*ELEMENT, TYPE=B31, ELSET=BEAM\n");
    for (int e = 1; e <= 20; e++) fprintf(f, "%d, %d, %d\n", e, e, e + 1);
    fprintf(f, "*ELSET, ELSET=EVERY, GENERATE\n1, 20, 1\n*NSET, NSET=BEAMNODES, ELSET=EVERY\n"
               "*NSET, NSET=ROOT\n1\n*NSET, NSET=TIP\nBEAMNODES\n"
               "*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1E11, 0.3\n*DENSITY\n7850.\n"
               "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT\n0.02, 0.01\n0., 1., 0.\n"
               "*BOUNDARY\nROOT, 1, 6\n*STEP\n*FREQUENCY\n6\n*NODE FILE\nU\n*END STEP\n");
    assert_int_equal(fclose(f), 0);
}

static void remove_dir(void)
{
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    assert_int_equal(system(cmd), 0);
}

static double beam_f1(void)
{
    double E = 2.1e11, rho = 7850, A = 0.02 * 0.01, Iw = 0.02 * 0.01 * 0.01 * 0.01 / 12;
    return 1.8751 * 1.8751 / (2 * M_PI) * sqrt(E * Iw / (rho * A));
}

/* The model of the deck under context e (fails the test on an error). */
static hdd_fe_model *read_model(hdd_error *e, hdd_fe_inp_notes *notes)
{
    hdd_fe_model *m = NULL;
    int rc = hdd_fe_inp_read(g_deck, &m, notes, e);
    if (rc) fprintf(stderr, "%s\n", e->msg);
    assert_int_equal(rc, 0);
    return m;
}

static void test_model(void **state)
{
    (void)state;
    write_deck();
    tag_three al;
    tag_three_init(&al);
    hdd_fe_inp_notes notes;
    hdd_fe_model *m = read_model(&al.ea, &notes);
    assert_true(atomic_load(&al.A.nalloc) > 0);
    assert_int_equal(tag_alloc_owner(m), 1);
    assert_int_equal(tag_alloc_owner(m->nodes), 1);
    assert_int_equal(tag_alloc_owner(m->heading), 1);
    assert_int_equal(m->nnodes, 21);
    assert_int_equal(hdd_fe_model_find_set(m, HDD_FE_NSET, "TIP")->n, 21);
    assert_int_equal(notes.n, 1); /* the *NODE FILE request */
    assert_int_equal(tag_alloc_owner(notes.text[0]), 1);
    long base = LIVE(al.A);
    /* validation and assembly under other contexts */
    assert_int_equal(hdd_fe_model_validate(m, &al.eb), 0);
    assert_true(atomic_load(&al.B.nalloc) > 0);
    assert_int_equal(LIVE(al.B), 0);
    hdd_fe_system *s = NULL;
    assert_int_equal(hdd_fe_assemble(m, 0, &s, &al.ec), 0);
    assert_int_equal(tag_alloc_owner(s), 3);
    assert_int_equal(tag_alloc_owner(s->K.val), 3);
    assert_int_equal(s->ndof, 120);
    hdd_fe_system_free(s);
    assert_int_equal(LIVE(al.C), 0);
    assert_int_equal(LIVE(al.A), base);
    /* a model grown under B: its arrays and index maps stay A's */
    hdd_fe_model *g = NULL;
    assert_int_equal(hdd_fe_model_create(&g, &al.ea), 0);
    long before = atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc);
    int src;
    assert_int_equal(hdd_fe_model_add_source(g, "grown.inp", &src, &al.eb), 0);
    assert_int_equal(hdd_fe_model_set_heading(g, "grown", &al.eb), 0);
    for (long id = 1; id <= 300; id++) {
        hdd_fe_loc at = {src, id};
        assert_int_equal(hdd_fe_model_add_node(g, id, (double[3]){(double)id, 0, 0}, at, &al.eb), 0);
        assert_int_equal(hdd_fe_model_set_add(g, HDD_FE_NSET, "ALL", id, at, &al.eb), 0);
        if (id > 1) assert_int_equal(hdd_fe_model_add_element(g, id, HDD_FE_B31, (long[2]){id - 1, id}, at, &al.eb), 0);
    }
    size_t mi;
    hdd_fe_loc at = {src, 400};
    assert_int_equal(hdd_fe_model_add_material(g, "AL", at, &mi, &al.eb), 0);
    assert_int_equal(hdd_fe_model_add_boundary(g, "ALL", 0, 1, 3, at, &al.eb), 0);
    assert_int_equal(hdd_fe_model_node_index(g, 250), 249);
    assert_int_equal(LIVE(al.B), 0);
    assert_true(atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc) > before + 20);
    assert_int_equal(tag_alloc_owner(g->nodes), 1);
    assert_int_equal(tag_alloc_owner(g->sets[0].ids), 1);
    hdd_fe_model_free(g);
    assert_int_equal(LIVE(al.A), base);
    hdd_fe_model_free(m);
    hdd_fe_inp_notes_free(&notes);
    assert_int_equal(LIVE(al.A), 0);
    assert_int_equal(LIVE(al.B), 0);
    remove_dir();
}

static int try_read(void *arg, hdd_error *e)
{
    (void)arg;
    hdd_fe_model *m = NULL;
    hdd_fe_inp_notes notes;
    int rc = hdd_fe_inp_read(g_deck, &m, &notes, e);
    if (rc) assert_null(m);
    hdd_fe_model_free(m);
    hdd_fe_inp_notes_free(&notes);
    return rc;
}

typedef struct modal_arg {
    const hdd_fe_model *m;
    hdd_fe_options opt;
} modal_arg;

static int try_modal(void *arg, hdd_error *e)
{
    modal_arg *a = arg;
    hdd_fe_modes *r = NULL;
    int rc = hdd_fe_modal(a->m, &a->opt, &r, e);
    if (rc) assert_null(r);
    if (!rc) assert_true(fabs(r->freq_hz[0] / beam_f1() - 1) < 5e-3);
    hdd_fe_modes_free(r);
    return rc;
}

/* The writers of fe_write.h under context e, into scratch files; returns the first failure. */
static int write_all(const hdd_fe_model *m, const hdd_fe_modes *r, hdd_error *e)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    int rc = hdd_fe_write_frequencies_csv(f, r, e);
    if (!rc) rc = hdd_fe_write_shapes_csv(f, m, r, e);
    if (!rc) rc = hdd_fe_write_nodes_csv(f, m, e);
    if (!rc) rc = hdd_fe_write_vtu(f, m, r, e);
    hdd_fe_write_opts o;
    hdd_fe_write_opts_default(&o);
    if (!rc) rc = hdd_fe_write_summary_json(f, m, r, &o, e);
    fclose(f);
    char png[700];
    snprintf(png, sizeof png, "%s/mode1.png", g_dir);
    o.plot_width = 300;
    o.plot_height = 150;
    if (!rc) rc = hdd_fe_plot_mode(png, png, m, r, 0, &o, e);
    return rc;
}

typedef struct write_arg {
    const hdd_fe_model *m;
    const hdd_fe_modes *r;
} write_arg;

static int try_write(void *arg, hdd_error *e)
{
    write_arg *a = arg;
    return write_all(a->m, a->r, e);
}

static void test_modal(void **state)
{
    (void)state;
    write_deck();
    tag_three al;
    tag_three_init(&al);
    tag_alloc F;
    tag_alloc_init(&F, 4);
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    hdd_fe_model *m = read_model(&al.ea, NULL);
    long base = LIVE(al.A);
    for (int sparse = 0; sparse < 2; sparse++) {
        hdd_fe_options opt;
        hdd_fe_options_default(&opt);
        opt.nmodes = 6;
        opt.solver = sparse ? HDD_FE_SOLVER_SPARSE : HDD_FE_SOLVER_DENSE;
        hdd_fe_modes *r0 = NULL, *r = NULL;
        assert_int_equal(hdd_fe_modal(m, &opt, &r0, &e0), 0); /* the default allocator */
        assert_int_equal(hdd_fe_modal(m, &opt, &r, &al.eb), 0);
        assert_non_null(strstr(r->solver, sparse ? "sparse" : "dense"));
        assert_int_equal(tag_alloc_owner(r), 2);
        assert_int_equal(tag_alloc_owner(r->shape), 2);
        assert_int_equal(tag_alloc_owner(r->eff_mass), 2);
        assert_ptr_equal(r->alloc.ud, &al.B);
        assert_true(LIVE(al.B) > 0);
        assert_int_equal(r->nmodes, 6);
        /* the allocator changes no number */
        assert_memory_equal(r->freq_hz, r0->freq_hz, 6 * sizeof *r->freq_hz);
        assert_memory_equal(r->shape, r0->shape, 6 * 6 * r->nnodes * sizeof *r->shape);
        assert_true(fabs(r->freq_hz[0] / beam_f1() - 1) < 5e-3);
        assert_true(fabs(r->freq_hz[1] / (2 * beam_f1()) - 1) < 5e-3); /* strong axis: twice as stiff */
        assert_int_equal(write_all(m, r, &al.ec), 0);
        assert_true(atomic_load(&al.C.nalloc) > 0);
        assert_int_equal(LIVE(al.C), 0);
        if (!sparse) {
            write_arg wa = {m, r};
            tag_fail f = {.call = try_write, .ud = &wa, .what = "writers"};
            assert_true(tag_alloc_fail_each_with(&F, &f) > 5);
        }
        hdd_fe_modes_free(r);
        hdd_fe_modes_free(r0);
        assert_int_equal(LIVE(al.B), 0);
        /* out of memory at each request in turn */
        modal_arg arg = {m, opt};
        tag_fail f = {.call = try_modal, .ud = &arg, .may_survive = 1};
        f.what = sparse ? "hdd_fe_modal, sparse" : "hdd_fe_modal, dense";
        long n = tag_alloc_fail_each_with(&F, &f);
        assert_true(n > 20);
    }
    assert_int_equal(LIVE(al.A), base);
    hdd_fe_model_free(m);
    assert_int_equal(LIVE(al.A), 0);
    tag_fail f = {.call = try_read, .may_survive = 1, .what = "deck reader"};
    long n = tag_alloc_fail_each_with(&F, &f);
    assert_true(n > 20);
    remove_dir();
}

/* ---- the modal job ---- */

static hdd_modal_job_opts job_opts(void)
{
    hdd_modal_job_opts o;
    hdd_modal_job_opts_default(&o);
    o.modes = "4";
    o.plots = "1";
    o.frf = "21z,11z";
    o.frf_lines = "50";
    return o;
}

static int try_job_create(void *arg, hdd_error *e)
{
    (void)arg;
    hdd_modal_job_opts o = job_opts();
    hdd_modal_job *job = NULL;
    int rc = hdd_modal_job_create(g_deck, &o, &job, e);
    if (rc) assert_null(job);
    hdd_modal_job_free(job);
    return rc;
}

static int try_job_run(void *arg, hdd_error *e)
{
    hdd_modal_job *job = arg;
    int rc = hdd_modal_job_run(job, NULL, e);
    assert_true(rc ? hdd_modal_job_modes(job) == NULL : hdd_modal_job_modes(job) != NULL);
    return rc;
}

/* a run whose results' requests (the job's allocator A) fail: a failed run leaves the job
 * without results, A holding what the creation made */
typedef struct results_arg {
    hdd_modal_job *job;
    tag_alloc *A;
    long created;
} results_arg;

static int try_job_run_results(void *arg, hdd_error *e)
{
    results_arg *a = arg;
    int rc = hdd_modal_job_run(a->job, NULL, e);
    if (rc) {
        assert_null(hdd_modal_job_modes(a->job));
        assert_int_equal(LIVE(*a->A), a->created);
    }
    return rc;
}

/* a run without failures gives the job its results back */
static void restore_results(void *arg)
{
    results_arg *a = arg;
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    if (!hdd_modal_job_modes(a->job)) assert_int_equal(hdd_modal_job_run(a->job, NULL, &e0), 0);
}

/* a run whose first request of A fails: the job as created (the run has no context: a NULL
 * context is allowed, the error then goes unrecorded) */
static void drop_results(void *arg)
{
    results_arg *a = arg;
    atomic_store(&a->A->fail_after, 1);
    assert_int_equal(hdd_modal_job_run(a->job, NULL, NULL), HDD_ENOMEM);
    assert_int_equal(atomic_load(&a->A->fail_after), 0);
    assert_null(hdd_modal_job_modes(a->job));
    assert_int_equal(LIVE(*a->A), a->created);
}

static void test_job(void **state)
{
    (void)state;
    write_deck();
    tag_three al;
    tag_three_init(&al);
    hdd_error e0;
    hdd_error_init(&e0, NULL);
    hdd_modal_job_opts o = job_opts();
    hdd_modal_job *job = NULL;
    assert_int_equal(hdd_modal_job_create(g_deck, &o, &job, &al.ea), 0);
    assert_int_equal(tag_alloc_owner(job), 1);
    assert_int_equal(tag_alloc_owner(hdd_modal_job_model(job)), 1);
    long created = LIVE(al.A);
    assert_int_equal(hdd_modal_job_run(job, NULL, &al.eb), 0);
    assert_true(atomic_load(&al.B.nalloc) > 0);
    assert_int_equal(LIVE(al.B), 0);
    const hdd_fe_modes *r = hdd_modal_job_modes(job);
    assert_int_equal(tag_alloc_owner(r), 1); /* the job's results are the job's */
    assert_int_equal(tag_alloc_owner(r->shape), 1);
    assert_true(LIVE(al.A) > created);
    assert_true(fabs(r->freq_hz[0] / beam_f1() - 1) < 5e-3);
    assert_non_null(hdd_modal_job_frf(job));
    /* write under C into an output set of the default allocator's */
    char out[700];
    snprintf(out, sizeof out, "%s/out", g_dir);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(out, &os, &e0), 0);
    assert_int_equal(hdd_modal_job_write(job, os, &al.ec), 0);
    assert_true(atomic_load(&al.C.nalloc) > 0);
    assert_int_equal(LIVE(al.C), 0);
    assert_int_equal(hdd_outset_commit(os, &e0), 0);
    hdd_outset_free(os);
    FILE *devnull = fopen("/dev/null", "w");
    hdd_modal_job_print(job, devnull);
    fclose(devnull);
    /* a second run under C replaces the results: the old ones go back to A, the new come from A */
    double f0 = r->freq_hz[0];
    long after_run = LIVE(al.A);
    assert_int_equal(hdd_modal_job_run(job, NULL, &al.ec), 0);
    assert_int_equal(LIVE(al.C), 0);
    assert_int_equal(LIVE(al.A), after_run);
    assert_true(hdd_modal_job_modes(job)->freq_hz[0] == f0);
    /* a run's requests failing in turn, those of its temporaries (B) ... */
    tag_fail f = {.call = try_job_run, .ud = job, .what = "modal job run, temporaries"};
    long n = tag_alloc_fail_each_with(&al.B, &f);
    assert_true(n > 20);
    assert_int_equal(LIVE(al.A), after_run);
    /* ... and of its results (the job's A): every failed run leaves the job as created; once
     * replacing the results of a run, once after a failed run */
    results_arg ra = {job, &al.A, created};
    tag_fail fr = {.call = try_job_run_results, .undo = restore_results, .ud = &ra, .ctx = &al.B};
    assert_true(tag_alloc_fail_each_with(&al.A, &fr) > 5);
    fr.setup = drop_results;
    assert_true(tag_alloc_fail_each_with(&al.A, &fr) > 5);
    assert_int_equal(LIVE(al.A), after_run);
    hdd_modal_job_free(job);
    assert_int_equal(LIVE(al.A), 0);
    /* create's requests failing in turn */
    tag_alloc F;
    tag_alloc_init(&F, 4);
    tag_fail fc = {.call = try_job_create, .may_survive = 1, .what = "modal job create"};
    n = tag_alloc_fail_each_with(&F, &fc);
    assert_true(n > 20);
    remove_dir();
}

/* Two threads run jobs at once, each with its own allocator: dense and sparse in turn (the
 * sparse solves' ARPACK runs take turns under the library's lock, their factorisations not). */
typedef struct job_thread {
    tag_alloc t;
    double f[2][4];
    long nalloc;
    int rc;
} job_thread;

static void *run_job_thread(void *p)
{
    job_thread *jt = p;
    hdd_error e;
    tag_alloc_context(&jt->t, &e);
    hdd_modal_job *job = NULL;
    for (int rep = 0; rep < 8; rep++) {
        hdd_modal_job_opts o;
        hdd_modal_job_opts_default(&o);
        o.modes = "4";
        o.solver = rep % 2 ? "sparse" : "dense";
        jt->rc = hdd_modal_job_create(g_deck, &o, &job, &e);
        if (!jt->rc) jt->rc = hdd_modal_job_run(job, NULL, &e);
        if (!jt->rc && rep < 2) memcpy(jt->f[rep], hdd_modal_job_modes(job)->freq_hz, sizeof jt->f[rep]);
        if (!jt->rc && rep >= 2 && memcmp(jt->f[rep % 2], hdd_modal_job_modes(job)->freq_hz, sizeof jt->f[0]))
            jt->rc = -100; /* the same job gave other numbers */
        hdd_modal_job_free(job);
        job = NULL;
        if (jt->rc) break;
    }
    jt->nalloc = atomic_load(&jt->t.nalloc);
    return NULL;
}

static void test_job_threads(void **state)
{
    (void)state;
    write_deck();
    job_thread jt[2];
    memset(jt, 0, sizeof jt);
    tag_alloc_init(&jt[0].t, 5);
    tag_alloc_init(&jt[1].t, 6);
    if (hdd_blas_thread_safe())
        test_threads_run(2, run_job_thread, jt, sizeof jt[0]);
    else /* one after the other */
        for (int i = 0; i < 2; i++) run_job_thread(&jt[i]);
    for (int i = 0; i < 2; i++) {
        assert_int_equal(jt[i].rc, 0);
        assert_true(jt[i].nalloc > 0);
        assert_int_equal(LIVE(jt[i].t), 0);
    }
    assert_memory_equal(jt[0].f, jt[1].f, sizeof jt[0].f);
    for (int k = 0; k < 4; k++) /* dense and sparse agree */
        assert_true(fabs(jt[0].f[1][k] - jt[0].f[0][k]) <= 1e-8 * jt[0].f[0][k]);
    assert_true(fabs(jt[0].f[0][0] / beam_f1() - 1) < 5e-3);
    remove_dir();
}

/* ---- FRF synthesis ---- */

static void test_frf(void **state)
{
    (void)state;
    write_deck();
    tag_three al;
    tag_three_init(&al);
    hdd_fe_model *m = read_model(&al.ea, NULL);
    hdd_fe_options opt;
    hdd_fe_options_default(&opt);
    opt.nmodes = 4;
    hdd_fe_modes *r = NULL;
    assert_int_equal(hdd_fe_modal(m, &opt, &r, &al.ea), 0);
    long base = LIVE(al.A);
    hdd_dof *in = NULL;
    size_t nin = 0;
    assert_int_equal(hdd_fe_frf_dofs_parse("21z, 11-z", &in, &nin, &al.eb), 0);
    assert_int_equal(nin, 2);
    assert_int_equal(tag_alloc_owner(in), 2);
    hdd_fe_frf_options o;
    hdd_fe_frf_options_default(&o);
    o.in = in;
    o.nin = nin;
    o.out = in;
    o.nout = 1;
    o.nlines = 100;
    double z = 0.02;
    o.zeta = &z;
    o.nzeta = 1;
    hdd_frf_set *s = NULL;
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &al.eb), 0);
    /* H(tip z / node 11 -z) at line 10 by the modal sum, written out here */
    size_t i = 9, tip = 6 * 20 + 2, mid = 6 * 10 + 2, nd = 6 * r->nnodes;
    double w = 2 * M_PI * s->freq_hz[i];
    double complex h = 0;
    for (size_t k = 0; k < r->nmodes; k++) {
        double wk = 2 * M_PI * r->freq_hz[k];
        h += r->shape[tip + nd * k] * -r->shape[mid + nd * k] / r->gen_mass[k] /
             (wk * wk - w * w + I * 2 * z * wk * w);
    }
    double complex got = s->H[s->nf * (0 + s->nresp * 1) + i];
    assert_true(cabs(got - h) <= 1e-12 * cabs(h));
    hdd_frf_set_free(s);
    /* a DOF that no mode moves: an error, nothing kept */
    hdd_dof root = {1, 3};
    o.in = &root;
    o.nin = 1;
    s = NULL;
    assert_int_equal(hdd_fe_frf_synthesise(m, r, &o, &s, &al.eb), HDD_EPARSE);
    assert_null(s);
    hdd_mem_free(hdd_error_allocator(&al.eb), in);
    assert_int_equal(LIVE(al.B), 0);
    assert_int_equal(LIVE(al.A), base);
    hdd_fe_modes_free(r);
    hdd_fe_model_free(m);
    assert_int_equal(LIVE(al.A), 0);
    remove_dir();
}

/* ---- UFF 58 ---- */

static char *g_uff;
static size_t g_uff_len;

static int try_uff_read(void *arg, hdd_error *e)
{
    (void)arg;
    hdd_uff_file *u = NULL;
    int rc = hdd_uff_read_buffer("mem.uff", g_uff, g_uff_len, &u, e);
    if (rc) assert_null(u);
    hdd_uff_file_free(u);
    return rc;
}

static void test_uff(void **state)
{
    (void)state;
    tag_three al;
    tag_three_init(&al);
    hdd_uff58 *r = NULL;
    assert_int_equal(hdd_uff58_create(40, HDD_UFF_COMPLEX_DOUBLE, &r, &al.ea), 0);
    assert_int_equal(tag_alloc_owner(r), 1);
    assert_int_equal(tag_alloc_owner(r->x), 1);
    assert_int_equal(tag_alloc_owner(r->im), 1);
    r->func_type = HDD_UFF_FRF;
    r->xmin = 0;
    r->dx = 2.5;
    r->rsp_node = 21;
    r->rsp_dir = 3;
    r->ref_node = 11;
    r->ref_dir = -3;
    for (size_t k = 0; k < r->n; k++) {
        r->x[k] = 2.5 * (double)k;
        r->re[k] = 1.0 / (1.0 + (double)k) - 0.3;
        r->im[k] = -sqrt((double)k) / 7.0;
    }
    FILE *f = open_memstream(&g_uff, &g_uff_len);
    assert_non_null(f);
    for (int q = 0; q < 3; q++) assert_int_equal(hdd_uff58_write(f, r, &al.eb), 0);
    r->binary = 1;
    assert_int_equal(hdd_uff58_write(f, r, &al.eb), 0);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(LIVE(al.B), 0);
    hdd_uff_file *u = NULL;
    assert_int_equal(hdd_uff_read_buffer("mem.uff", g_uff, g_uff_len, &u, &al.ec), 0);
    assert_int_equal(u->n, 4);
    assert_int_equal(tag_alloc_owner(u), 3);
    assert_int_equal(tag_alloc_owner(u->rec), 3);
    assert_int_equal(tag_alloc_owner(u->rec[3].re), 3);
    for (size_t q = 0; q < u->n; q++) { /* ASCII: E20.12, 13 digits; 58b: the bits */
        assert_int_equal(u->rec[q].n, 40);
        for (size_t k = 0; k < 40; k++) {
            assert_true(fabs(u->rec[q].re[k] - r->re[k]) <= 1e-12 * fabs(r->re[k]));
            assert_true(fabs(u->rec[q].im[k] - r->im[k]) <= 1e-12 * fabs(r->im[k]));
        }
    }
    assert_memory_equal(u->rec[3].re, r->re, 40 * sizeof(double));
    assert_memory_equal(u->rec[3].im, r->im, 40 * sizeof(double));
    assert_int_equal(u->rec[3].binary, 1);
    hdd_uff_file_free(u);
    assert_int_equal(LIVE(al.C), 0);
    /* a file read whole */
    char path[600];
    const char *base = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/hddyn_test_alloc_fe_%ld.uff", base ? base : "/tmp", (long)getpid());
    f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(g_uff, 1, g_uff_len, f), g_uff_len);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(hdd_uff_read(path, &u, &al.ec), 0);
    assert_int_equal(u->n, 4);
    hdd_uff_file_free(u);
    assert_int_equal(LIVE(al.C), 0);
    remove(path);
    hdd_uff58_free(r);
    assert_int_equal(LIVE(al.A), 0);
    tag_fail fu = {.call = try_uff_read, .what = "UFF reader"};
    long n = tag_alloc_fail_each_with(&al.C, &fu);
    assert_true(n >= 4 * 4 + 4);
    free(g_uff);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model), cmocka_unit_test(test_modal), cmocka_unit_test(test_job),
        cmocka_unit_test(test_job_threads), cmocka_unit_test(test_frf), cmocka_unit_test(test_uff),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
