/* test_alloc_ema.c: the allocator rules (docs/api.md "Memory") in the frf, ema and update
 * modules, held to with the checking allocator (support/tag_alloc.h). For each job (frf,
 * identify, correlate, update) on a small real input: created under allocator A, run and
 * written with contexts of other allocators B and C, then freed. After every later call, B and
 * C hold nothing (their temporaries came back, the result the job keeps is A's); after the
 * _free, A holds nothing. The objects the modules hand out (signals, FRF sets, results, mode
 * sets, node tables, correlations) carry the allocator of the call that made them and are freed
 * through it. A failing allocator (the n-th request fails, n = 1, 2, ... until the job runs
 * through) gives HDD_ENOMEM and leaks nothing on any path, for the frf, identify, correlate and
 * update jobs. Two threads run identify jobs at once, each with its own allocator. A wrong
 * pairing of block and allocator aborts inside tag_alloc (a failure). */
#include "hddyn/update.h" /* fe.h (a field named I) before <complex.h> */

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

#include "hddyn/ema.h"
#include "hddyn/fe_inp.h"
#include "hddyn/frf.h"
#include "support/tag_alloc.h"
#include "support/threads.h"

/* ---- helpers ---- */

/* A fresh, existing scratch directory TMPDIR/hddyn_test_alloc_ema_<name>_<pid> (into d). */
static const char *scratch(char *d, size_t len, const char *name)
{
    const char *b = getenv("TMPDIR");
    snprintf(d, len, "%s/hddyn_test_alloc_ema_%s_%ld", b ? b : "/tmp", name, (long)getpid());
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", d, d);
    assert_int_equal(system(cmd), 0);
    return d;
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int exists(const char *dir, const char *name)
{
    char p[2400];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    struct stat st;
    return stat(p, &st) == 0 && st.st_size > 0;
}

static long live(tag_alloc *t)
{
    return atomic_load(&t->live);
}

/* A scenario of keys with the assignments (the io module's own memory: the default allocator). */
static hdd_scenario *scenario(const hdd_key_spec *keys, size_t nkeys, const char *const *sets, size_t nsets)
{
    hdd_error err;
    hdd_error_init(&err, NULL);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(keys, nkeys, &sc, &err), 0);
    for (size_t i = 0; i < nsets; i++) {
        int rc = hdd_scenario_set(sc, sets[i], &err);
        if (rc) print_error("%s: %s\n", sets[i], err.msg);
        assert_int_equal(rc, 0);
    }
    return sc;
}

typedef int (*write_fn)(const void *job, hdd_outset *os, hdd_error *err);

/* Writes the job into dir with context err; the output set (default allocator) is committed when
 * the write succeeds. Returns the write's status. */
static int write_into(const char *dir, write_fn write, const void *job, hdd_error *err)
{
    hdd_error d;
    hdd_error_init(&d, NULL);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &d), 0);
    int rc = write(job, os, err);
    if (!rc) assert_int_equal(hdd_outset_commit(os, &d), 0);
    hdd_outset_free(os);
    return rc;
}

/* The sweep: run(ud, err) with a context of a fresh allocator whose n-th request fails, for
 * n = 1, 2, ... until a run succeeds (tag_alloc_fail_each): every failing run must say
 * HDD_ENOMEM (in its status and in err) and leave the allocator holding nothing; the
 * successful one too (run frees what it made). Returns the number of allocation points met. */
static long sweep(const char *what, int (*run)(void *ud, hdd_error *err), void *ud)
{
    tag_alloc t;
    tag_alloc_init(&t, 9);
    tag_fail f = {.call = run, .ud = ud, .what = what};
    return tag_alloc_fail_each_with(&t, &f);
}

/* ---- inputs ---- */

static uint64_t rnd(uint64_t *st)
{
    *st ^= *st << 13;
    *st ^= *st >> 7;
    *st ^= *st << 17;
    return *st;
}

static double uni(uint64_t *st)
{
    return (double)(rnd(st) >> 11) / 9007199254740992.0 - 0.5;
}

#define SIG_N 4096

/* time_s, F1, F2, 3z, 4y: two independent random forces at 256 Hz, two responses that mix them
 * through short filters, with a little noise (the references' spectral matrix is regular, and
 * so is Hv's at every line). */
static void write_signals(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "time_s,F1,F2,3z,4y\n");
    uint64_t st = 0x9e3779b97f4a7c15ULL;
    double u1p = 0, u2p = 0;
    for (size_t i = 0; i < SIG_N; i++) {
        double u1 = uni(&st), u2 = uni(&st);
        double y1 = 0.5 * u1 + 0.3 * u1p - 0.2 * u2 + 0.01 * uni(&st);
        double y2 = -0.4 * u2 + 0.25 * u2p + 0.1 * u1 + 0.01 * uni(&st);
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g\n", (double)i / 256.0, u1, u2, y1, y2);
        u1p = u1;
        u2p = u2;
    }
    fclose(f);
}

/* frf.csv of two modes (20 Hz, zeta 0.02; 55 Hz, zeta 0.03) at responses 1z, 2z on a force at 1z,
 * lines 0.5..100 Hz: receptances of mass-normalised shapes (0.6, 0.9) and (0.8, -0.5). */
static void write_frf_csv(const char *path)
{
    const double fn[2] = {20, 55}, zeta[2] = {0.02, 0.03}, phi[2][2] = {{0.6, 0.9}, {0.8, -0.5}};
    const size_t nf = 200;
    hdd_error err;
    hdd_error_init(&err, NULL);
    hdd_frf_set *f = NULL;
    assert_int_equal(hdd_frf_set_create(nf, 2, 1, 0, &f, &err), 0);
    for (size_t k = 0; k < nf; k++)
        f->freq_hz[k] = 0.5 * (double)(k + 1);
    for (size_t o = 0; o < 2; o++) {
        char b[16];
        snprintf(b, sizeof b, "%zuz", o + 1);
        f->resp_name[o] = hdd_mem_strdup(&f->alloc, b);
        f->resp_has_dof[o] = 1;
        f->resp_dof[o] = (hdd_dof){(long)o + 1, 3};
        for (size_t k = 0; k < nf; k++) {
            double w = 2 * M_PI * f->freq_hz[k];
            double complex h = 0;
            for (int r = 0; r < 2; r++) {
                double wr = 2 * M_PI * fn[r];
                h += phi[r][o] * phi[r][0] / (wr * wr - w * w + 2 * I * zeta[r] * wr * w);
            }
            f->H[k + nf * o] = h;
            f->coh[k + nf * o] = 1;
        }
    }
    f->ref_name[0] = hdd_mem_strdup(&f->alloc, "1z");
    f->ref_has_dof[0] = 1;
    f->ref_dof[0] = (hdd_dof){1, 3};
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    assert_int_equal(hdd_frf_write_csv(fp, f), 0);
    fclose(fp);
    hdd_frf_set_free(f);
}

/* Two mode sets of a string's first three modes at nodes 1..5 (z), B in the order 2, 1, 3 with
 * 2% higher frequencies, and node tables that put B's nodes 0.1 mm beside A's (numbered 11..15). */
static void write_mode_sets(const char *dir, char *a, char *b, char *ta, char *tb, size_t len)
{
    snprintf(a, len, "%s/a.csv", dir);
    snprintf(b, len, "%s/b.csv", dir);
    snprintf(ta, len, "%s/a_nodes.csv", dir);
    snprintf(tb, len, "%s/b_nodes.csv", dir);
    FILE *fa = fopen(a, "w"), *fb = fopen(b, "w"), *na = fopen(ta, "w"), *nb = fopen(tb, "w");
    assert_true(fa && fb && na && nb);
    fprintf(fa, "mode,freq_hz,damping_ratio,1z_re,1z_im,2z_re,2z_im,3z_re,3z_im,4z_re,4z_im,5z_re,5z_im\n");
    fprintf(fb, "mode,freq_hz,11z,12z,13z,14z,15z\n");
    const int perm[3] = {1, 0, 2};
    for (int r = 0; r < 3; r++) {
        fprintf(fa, "%d,%g,0.01", r + 1, 10.0 * (r + 1) * (r + 1));
        fprintf(fb, "%d,%g", r + 1, 10.2 * (perm[r] + 1) * (perm[r] + 1));
        for (int d = 0; d < 5; d++) {
            fprintf(fa, ",%.17g,0", sin((r + 1) * M_PI * (d + 1) / 6));
            fprintf(fb, ",%.17g", sin((perm[r] + 1) * M_PI * (d + 1) / 6));
        }
        fprintf(fa, "\n");
        fprintf(fb, "\n");
    }
    fprintf(na, "node,x_m,y_m,z_m\n");
    fprintf(nb, "node,x_m,y_m,z_m\n");
    for (int d = 0; d < 5; d++) {
        fprintf(na, "%d,%g,0,0\n", d + 1, 0.1 * (d + 1));
        fprintf(nb, "%d,%g,1e-4,0\n", d + 11, 0.1 * (d + 1));
    }
    fclose(fa);
    fclose(fb);
    fclose(na);
    fclose(nb);
}

/* Two unit masses on a line (ux only): ground -k1- m1 -k2- m2, k1 20% high (12000) against the
 * target: the modes (frequencies and shapes at 1x, 2x) of k1 = 1e4, k2 = 5e3. */
static void write_update_inputs(const char *dir, char *deck, char *target, size_t len)
{
    snprintf(deck, len, "%s/chain.inp", dir);
    snprintf(target, len, "%s/target.csv", dir);
    write_text(deck, "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n"
                     "*ELEMENT, TYPE=SPRING1, ELSET=K1\n1, 1\n*ELEMENT, TYPE=SPRING2, ELSET=K2\n2, 1, 2\n"
                     "*ELEMENT, TYPE=MASS, ELSET=M1\n3, 1\n*ELEMENT, TYPE=MASS, ELSET=M2\n4, 2\n"
                     "*SPRING, ELSET=K1\n1\n12000\n*SPRING, ELSET=K2\n1, 1\n5000\n"
                     "*MASS, ELSET=M1\n1\n*MASS, ELSET=M2\n1\n"
                     "*BOUNDARY\n1, 2, 6\n2, 2, 6\n");
    const double k1 = 1e4, k2 = 5e3, tr = k1 + 2 * k2, det = k1 * k2;
    char text[400];
    size_t n = (size_t)snprintf(text, sizeof text, "mode,freq_hz,1x,2x\n");
    for (int r = 0; r < 2; r++) {
        double lam = (tr + (r ? 1 : -1) * sqrt(tr * tr - 4 * det)) / 2; /* eigenvalue of K (unit masses) */
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%.17g,1,%.17g\n", r + 1, sqrt(lam) / (2 * M_PI),
                              (k1 + k2 - lam) / k2);
    }
    write_text(target, text);
}

/* ---- frf ---- */

static int frf_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_frf_job_write(job, os, err);
}

static const char *const frf_sets[] = {"spectra.nfft=256", "spectra.estimator=hv", "output.spectra=true",
                                       "output.uff=binary", "output.plots=png"};

static void test_frf_job(void **state)
{
    (void)state;
    char dir[600], data[700], out[700];
    scratch(dir, sizeof dir, "frf");
    snprintf(data, sizeof data, "%s/signals.csv", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    write_signals(data);
    hdd_scenario *sc = scenario(hdd_frf_keys, hdd_frf_nkeys, frf_sets, 5);
    tag_three al;
    tag_three_init(&al);
    const char *refs[] = {"F1@1z", "F2@2z"};
    hdd_frf_job *job = NULL;
    int rc = hdd_frf_job_create(sc, data, refs, 2, &job, &al.ea);
    if (rc) print_error("%s\n", al.ea.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.A.nalloc) > 0);
    assert_int_equal(tag_alloc_owner(job), 1);
    const long a_created = live(&al.A);
    /* the run's temporaries are B's, the result the job keeps is A's */
    rc = hdd_frf_job_run(job, NULL, &al.eb);
    if (rc) print_error("%s\n", al.eb.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.B.nalloc) > 0);
    assert_int_equal(live(&al.B), 0);
    const hdd_frf_set *s = hdd_frf_job_result(job);
    assert_true(s->nref == 2 && s->nresp == 2 && s->navg > 10 && s->Gxx);
    assert_ptr_equal(s->alloc.ud, &al.A);
    assert_int_equal(tag_alloc_owner(s), 1);
    assert_int_equal(tag_alloc_owner(s->H), 1);
    assert_int_equal(tag_alloc_owner(s->ref_name[1]), 1);
    const long a_run = live(&al.A);
    assert_true(a_run > a_created);
    /* a second run (C) replaces the result: A holds as much as before */
    assert_int_equal(hdd_frf_job_run(job, NULL, &al.ec), 0);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.A), a_run);
    /* the write's temporaries (the plot buffers) are C's */
    const long c_before = atomic_load(&al.C.nalloc);
    rc = write_into(out, frf_write, job, &al.ec);
    if (rc) print_error("%s\n", al.ec.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.C.nalloc) > c_before);
    assert_int_equal(live(&al.C), 0);
    assert_true(exists(out, "frf.csv") && exists(out, "frf.uff") && exists(out, "spectra.csv") &&
                exists(out, "frf_mag.png"));
    assert_int_equal(live(&al.A), a_run);
    hdd_frf_job_free(job);
    assert_int_equal(live(&al.A), 0);

    /* the objects the module hands out: each from the allocator of the call that made it */
    hdd_frf_signals *sig = NULL;
    assert_int_equal(hdd_frf_signals_read(data, &sig, &al.eb), 0);
    assert_int_equal(tag_alloc_owner(sig), 2);
    assert_int_equal(tag_alloc_owner(sig->x), 2);
    const long b_sig = live(&al.B);
    hdd_frf_options o;
    hdd_frf_options_default(&o);
    o.nfft = 512;
    const size_t ref[1] = {0}, resp[2] = {2, 3};
    hdd_frf_set *set = NULL;
    assert_int_equal(hdd_frf_estimate(sig, ref, NULL, NULL, 1, resp, 2, &o, &set, &al.ec), 0);
    assert_int_equal(tag_alloc_owner(set), 3);
    assert_int_equal(tag_alloc_owner(set->resp_name[0]), 3);
    assert_int_equal(live(&al.B), b_sig); /* the signals' allocator is not the call's */
    hdd_frf_set_free(set);
    assert_int_equal(live(&al.C), 0);
    hdd_frf_signals_free(sig);
    assert_int_equal(live(&al.B), 0);
    /* the set read back from frf.csv and frf.uff, and one made by a program */
    const char *files[2] = {"frf.csv", "frf.uff"};
    for (int k = 0; k < 2; k++) {
        char p[800];
        snprintf(p, sizeof p, "%s/%s", out, files[k]);
        assert_int_equal(hdd_frf_set_read(p, &set, &al.eb), 0);
        assert_true(set->nresp == 2 && set->nref == 2);
        assert_int_equal(tag_alloc_owner(set->ref_name[0]), 2);
        hdd_frf_set_free(set);
        assert_int_equal(live(&al.B), 0);
    }
    assert_int_equal(hdd_frf_set_create(10, 3, 2, 1, &set, &al.ec), 0);
    assert_int_equal(tag_alloc_owner(set->Gxy), 3);
    set->ref_name[0] = hdd_mem_strdup(&set->alloc, "F");
    hdd_frf_set_free(set);
    assert_int_equal(live(&al.C), 0);
    /* a bad input's error path returns every block */
    char bad[700];
    snprintf(bad, sizeof bad, "%s/bad.csv", dir);
    write_text(bad, "time_s,F,1z\n0,1,2\n0.1,1,2\n0.2,1\n");
    assert_int_equal(hdd_frf_signals_read(bad, &sig, &al.eb), HDD_EPARSE);
    assert_null(sig);
    assert_int_equal(live(&al.B), 0);
    write_text(bad, "freq_hz,H_1z_F_re,H_1z_F_im\n1,2,3\n2,x,1\n");
    assert_int_equal(hdd_frf_set_read(bad, &set, &al.eb), HDD_EPARSE);
    assert_int_equal(live(&al.B), 0);
    hdd_scenario_free(sc);
}

typedef struct frf_in {
    const char *data;
    hdd_scenario *sc;
} frf_in;

static int frf_sweep_run(void *ud, hdd_error *err)
{
    const frf_in *in = ud;
    const char *refs[] = {"F1@1z", "F2@2z"};
    hdd_frf_job *job = NULL;
    int rc = hdd_frf_job_create(in->sc, in->data, refs, 2, &job, err);
    if (!rc) rc = hdd_frf_job_run(job, NULL, err);
    hdd_frf_job_free(job);
    return rc;
}

static void test_frf_enomem(void **state)
{
    (void)state;
    char dir[600], data[700];
    scratch(dir, sizeof dir, "frf_nomem");
    snprintf(data, sizeof data, "%s/signals.csv", dir);
    write_signals(data);
    frf_in in = {data, scenario(hdd_frf_keys, hdd_frf_nkeys, frf_sets, 5)};
    assert_true(sweep("frf job (create, run)", frf_sweep_run, &in) > 20);
    hdd_scenario_free(in.sc);
}

/* ---- identify ---- */

static int identify_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_identify_job_write(job, os, err);
}

static const char *const id_sets[] = {"identify.order_max=12", "identify.fmin_hz=5", "output.plots=none"};

static void test_identify_job(void **state)
{
    (void)state;
    char dir[600], frf[700], out[700];
    scratch(dir, sizeof dir, "identify");
    snprintf(frf, sizeof frf, "%s/frf.csv", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    write_frf_csv(frf);
    const char *sets[] = {"identify.order_max=12", "identify.fmin_hz=5", "output.plots=png"};
    hdd_scenario *sc = scenario(hdd_identify_keys, hdd_identify_nkeys, sets, 3);
    tag_three al;
    tag_three_init(&al);
    hdd_identify_job *job = NULL;
    int rc = hdd_identify_job_create(sc, frf, &job, &al.ea);
    if (rc) print_error("%s\n", al.ea.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.A.nalloc) > 0);
    assert_int_equal(tag_alloc_owner(hdd_identify_job_frf(job)->H), 1);
    const long a_created = live(&al.A);
    rc = hdd_identify_job_run(job, NULL, &al.eb);
    if (rc) print_error("%s\n", al.eb.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.B.nalloc) > 0);
    assert_int_equal(live(&al.B), 0);
    const hdd_ema_result *r = hdd_identify_job_result(job);
    assert_int_equal(r->nmodes, 2);
    assert_true(fabs(r->freq_hz[0] / 20 - 1) < 1e-3 && fabs(r->freq_hz[1] / 55 - 1) < 1e-3);
    assert_ptr_equal(r->alloc.ud, &al.A);
    assert_int_equal(tag_alloc_owner(r), 1);
    assert_int_equal(tag_alloc_owner(r->poles), 1);
    assert_int_equal(tag_alloc_owner(r->shape), 1);
    assert_int_equal(tag_alloc_owner(r->cluster_size), 1);
    const long a_run = live(&al.A);
    assert_true(a_run > a_created);
    assert_int_equal(hdd_identify_job_run(job, NULL, &al.ec), 0);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.A), a_run);
    const long c_before = atomic_load(&al.C.nalloc);
    rc = write_into(out, identify_write, job, &al.ec);
    if (rc) print_error("%s\n", al.ec.msg);
    assert_int_equal(rc, 0);
    assert_true(atomic_load(&al.C.nalloc) > c_before); /* the plots' buffers */
    assert_int_equal(live(&al.C), 0);
    assert_true(exists(out, "modes.csv") && exists(out, "stabilisation.png") && exists(out, "synthesis.png"));
    /* a write whose first allocation fails: HDD_ENOMEM, nothing kept, nothing committed */
    char out2[800];
    snprintf(out2, sizeof out2, "%s/out_nomem", dir);
    atomic_store(&al.C.fail_after, 1);
    assert_int_equal(write_into(out2, identify_write, job, &al.ec), HDD_ENOMEM);
    assert_int_equal(live(&al.C), 0);
    assert_false(exists(out2, "modes.csv"));
    hdd_error_dismiss(&al.ec);
    assert_int_equal(live(&al.A), a_run);
    hdd_identify_job_free(job);
    assert_int_equal(live(&al.A), 0);

    /* hdd_ema_identify itself: the result is the call's (C's), whoever made the FRFs (B) */
    hdd_frf_set *f = NULL;
    assert_int_equal(hdd_frf_set_read(frf, &f, &al.eb), 0);
    const long b_set = live(&al.B);
    hdd_ema_options o;
    hdd_ema_options_default(&o);
    o.order_max = 12;
    o.fmin_hz = 5;
    hdd_ema_result *res = NULL;
    assert_int_equal(hdd_ema_identify(f, &o, &res, &al.ec), 0);
    assert_int_equal(tag_alloc_owner(res->residue), 3);
    assert_int_equal(live(&al.B), b_set);
    hdd_ema_result_free(res);
    assert_int_equal(live(&al.C), 0);
    /* a job on FRFs held in memory (create_set): the FRFs stay the caller's */
    hdd_scenario *sc2 = scenario(hdd_identify_keys, hdd_identify_nkeys, id_sets, 3);
    assert_int_equal(hdd_identify_job_create_set(sc2, f, "<in memory>", &job, &al.ea), 0);
    assert_int_equal(hdd_identify_job_run(job, NULL, &al.ec), 0);
    assert_int_equal(live(&al.C), 0);
    hdd_identify_job_free(job);
    assert_int_equal(live(&al.A), 0);
    assert_int_equal(live(&al.B), b_set);
    /* an option that fails after the poles (a band without a stable pole): every block back */
    o.bands_hz = (const double[2]){70, 90};
    o.nbands = 1;
    assert_int_equal(hdd_ema_identify(f, &o, &res, &al.ec), HDD_ENOCONV);
    assert_null(res);
    assert_int_equal(live(&al.C), 0);
    hdd_frf_set_free(f);
    assert_int_equal(live(&al.B), 0);
    hdd_scenario_free(sc2);
    hdd_scenario_free(sc);
}

typedef struct id_in {
    const char *frf;
    hdd_scenario *sc;
} id_in;

static int identify_sweep_run(void *ud, hdd_error *err)
{
    const id_in *in = ud;
    hdd_identify_job *job = NULL;
    int rc = hdd_identify_job_create(in->sc, in->frf, &job, err);
    if (!rc) rc = hdd_identify_job_run(job, NULL, err);
    if (!rc && hdd_identify_job_result(job)->nmodes != 2) rc = HDD_ENOCONV;
    hdd_identify_job_free(job);
    return rc;
}

static void test_identify_enomem(void **state)
{
    (void)state;
    char dir[600], frf[700];
    scratch(dir, sizeof dir, "identify_nomem");
    snprintf(frf, sizeof frf, "%s/frf.csv", dir);
    write_frf_csv(frf);
    id_in in = {frf, scenario(hdd_identify_keys, hdd_identify_nkeys, id_sets, 3)};
    assert_true(sweep("identify job (create, run)", identify_sweep_run, &in) > 30);
    hdd_scenario_free(in.sc);
}

/* two threads, each an identify job with its own allocator at the same time */
typedef struct id_thread {
    const char *frf, *out;
    tag_alloc t;
    int rc;
    unsigned owner;
    size_t nmodes;
} id_thread;

static void *identify_thread(void *arg)
{
    id_thread *a = arg;
    hdd_error err;
    tag_alloc_context(&a->t, &err);
    hdd_scenario *sc = NULL;
    hdd_error d;
    hdd_error_init(&d, NULL);
    a->rc = hdd_scenario_create(hdd_identify_keys, hdd_identify_nkeys, &sc, &d);
    for (size_t i = 0; i < 3 && !a->rc; i++)
        a->rc = hdd_scenario_set(sc, id_sets[i], &d);
    hdd_identify_job *job = NULL;
    for (int rep = 0; rep < 3 && !a->rc; rep++) {
        a->rc = hdd_identify_job_create(sc, a->frf, &job, &err);
        if (!a->rc) a->rc = hdd_identify_job_run(job, NULL, &err);
        if (!a->rc) {
            a->owner = tag_alloc_owner(hdd_identify_job_result(job)->lambda);
            a->nmodes = hdd_identify_job_result(job)->nmodes;
            a->rc = write_into(a->out, identify_write, job, &err);
        }
        hdd_identify_job_free(job);
        job = NULL;
    }
    hdd_scenario_free(sc);
    return NULL;
}

static void test_identify_threads(void **state)
{
    (void)state;
    char dir[600], frf[700], out[2][800];
    scratch(dir, sizeof dir, "identify_threads");
    snprintf(frf, sizeof frf, "%s/frf.csv", dir);
    write_frf_csv(frf);
    id_thread a[2];
    for (int k = 0; k < 2; k++) {
        memset(&a[k], 0, sizeof a[k]);
        snprintf(out[k], sizeof out[k], "%s/out%d", dir, k);
        a[k].frf = frf;
        a[k].out = out[k];
        tag_alloc_init(&a[k].t, 5 + (unsigned)k);
    }
    test_threads_run(2, identify_thread, a, sizeof a[0]);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(a[k].rc, 0);
        assert_int_equal(a[k].owner, 5 + (unsigned)k);
        assert_int_equal(a[k].nmodes, 2);
        assert_true(atomic_load(&a[k].t.nalloc) > 0);
        assert_int_equal(live(&a[k].t), 0);
        assert_true(exists(out[k], "modes.csv"));
    }
}

/* ---- correlate ---- */

static int correlate_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_correlate_job_write(job, os, err);
}

static void test_correlate_job(void **state)
{
    (void)state;
    char dir[600], a[700], b[700], ta[700], tb[700];
    scratch(dir, sizeof dir, "correlate");
    write_mode_sets(dir, a, b, ta, tb, sizeof a);
    char sa[800], sb[800];
    snprintf(sa, sizeof sa, "correlate.a_nodes=%s", ta);
    snprintf(sb, sizeof sb, "correlate.b_nodes=%s", tb);
    const char *sets[] = {"correlate.match=coordinates", sa, sb, "output.plots=png"};
    tag_three al;
    tag_three_init(&al);
    for (int coords = 0; coords < 2; coords++) {
        /* by coordinates (B's own node numbers differ), then A's auto-MAC */
        hdd_scenario *sc = scenario(hdd_correlate_keys, hdd_correlate_nkeys, coords ? sets : sets + 3, coords ? 4 : 1);
        hdd_correlate_job *job = NULL;
        int rc = hdd_correlate_job_create(sc, a, coords ? b : NULL, &job, &al.ea);
        if (rc) print_error("%s\n", al.ea.msg);
        assert_int_equal(rc, 0);
        assert_true(atomic_load(&al.A.nalloc) > 0);
        assert_int_equal(tag_alloc_owner(hdd_correlate_job_modes(job, 0)->shape), 1);
        const long a_created = live(&al.A);
        assert_int_equal(hdd_correlate_job_run(job, NULL, &al.eb), 0);
        assert_int_equal(live(&al.B), 0);
        const hdd_correlation *c = hdd_correlate_job_result(job);
        assert_int_equal(c->npairs, 3);
        for (size_t p = 0; p < 3; p++)
            assert_true(fabs(c->pair_mac[p] - 1) < 1e-12);
        assert_int_equal(tag_alloc_owner(c), 1);
        assert_int_equal(tag_alloc_owner(c->comac), 1);
        const long a_run = live(&al.A);
        assert_true(a_run > a_created);
        assert_int_equal(hdd_correlate_job_run(job, NULL, &al.ec), 0);
        assert_int_equal(live(&al.C), 0);
        assert_int_equal(live(&al.A), a_run);
        char out[800];
        snprintf(out, sizeof out, "%s/out%d", dir, coords);
        rc = write_into(out, correlate_write, job, &al.ec);
        if (rc) print_error("%s\n", al.ec.msg);
        assert_int_equal(rc, 0);
        assert_int_equal(live(&al.C), 0);
        assert_true(exists(out, "mac.csv") && exists(out, "mac.png"));
        assert_true(!coords || exists(out, "matched.csv"));
        hdd_correlate_job_free(job);
        assert_int_equal(live(&al.A), 0);
        hdd_scenario_free(sc);
    }
    /* the module's objects: mode sets (modes.csv and a hddyn modal directory), node tables,
     * the nearest-node matching and the correlation */
    hdd_mode_set *ma = NULL, *mb = NULL;
    hdd_node_table *na = NULL, *nb = NULL;
    assert_int_equal(hdd_mode_set_read(a, &ma, &al.eb), 0);
    assert_int_equal(hdd_mode_set_read(b, &mb, &al.eb), 0);
    assert_int_equal(hdd_node_table_read(ta, &na, &al.eb), 0);
    assert_int_equal(hdd_node_table_read(tb, &nb, &al.eb), 0);
    assert_int_equal(tag_alloc_owner(ma->dof), 2);
    assert_int_equal(tag_alloc_owner(nb->x), 2);
    const long b_objects = live(&al.B);
    long bnode[5];
    double dist[5];
    assert_int_equal(hdd_correlate_nearest(ma, na, ta, mb, nb, tb, -1, bnode, dist, &al.ec), 0);
    assert_true(bnode[0] == 11 && bnode[4] == 15 && fabs(dist[2] - 1e-4) < 1e-12);
    assert_true(atomic_load(&al.C.nalloc) > 0);
    assert_int_equal(live(&al.C), 0);
    hdd_correlation *cor = NULL;
    assert_int_equal(hdd_correlate_map(ma, bnode, mb, 0.5, NULL, &cor, &al.ec), 0);
    assert_int_equal(cor->npairs, 3);
    assert_int_equal(tag_alloc_owner(cor->mac), 3);
    hdd_correlation_free(cor);
    assert_int_equal(live(&al.C), 0);
    /* no common DOF (B's own node numbers): HDD_EINVAL, every block back */
    assert_int_equal(hdd_correlate(ma, mb, 0.5, &cor, &al.ec), HDD_EINVAL);
    assert_null(cor);
    assert_int_equal(live(&al.C), 0);
    assert_int_equal(live(&al.B), b_objects);
    hdd_mode_set_free(ma);
    hdd_mode_set_free(mb);
    hdd_node_table_free(na);
    hdd_node_table_free(nb);
    assert_int_equal(live(&al.B), 0);
    char modal[700], shapes[800];
    snprintf(modal, sizeof modal, "%s/modal", dir);
    snprintf(shapes, sizeof shapes, "%s/mode_shapes.csv", modal);
    assert_int_equal(mkdir(modal, 0755), 0);
    write_text(shapes, "mode,freq_hz,node,ux,uy,uz,rx,ry,rz\n1,10,1,0,0,0.5,0,0,0\n1,10,2,0,0,0.9,0,0,0\n"
                       "2,40,1,0,0,0.9,0,0,0\n2,40,2,0,0,-0.5,0,0,0\n");
    assert_int_equal(hdd_mode_set_read(modal, &ma, &al.eb), 0);
    assert_true(ma->nmodes == 2 && ma->ndof == 12);
    assert_int_equal(tag_alloc_owner(ma->shape), 2);
    hdd_mode_set_free(ma);
    assert_int_equal(live(&al.B), 0);
    write_text(shapes, "mode,freq_hz,node,ux,uy,uz,rx,ry,rz\n1,10,1,0,0,0.5,0,0,0\n1,10,2,0,0,0.9,0,0,0\n"
                       "2,40,1,0,0,0.9,0,0,0\n2,40,3,0,0,-0.5,0,0,0\n");
    assert_int_equal(hdd_mode_set_read(modal, &ma, &al.eb), HDD_EPARSE); /* mode 2 lists node 3 */
    assert_int_equal(live(&al.B), 0);
}

typedef struct cor_in {
    const char *a, *b;
    hdd_scenario *sc;
} cor_in;

static int correlate_sweep_run(void *ud, hdd_error *err)
{
    const cor_in *in = ud;
    hdd_correlate_job *job = NULL;
    int rc = hdd_correlate_job_create(in->sc, in->a, in->b, &job, err);
    if (!rc) rc = hdd_correlate_job_run(job, NULL, err);
    hdd_correlate_job_free(job);
    return rc;
}

static void test_correlate_enomem(void **state)
{
    (void)state;
    char dir[600], a[700], b[700], ta[700], tb[700];
    scratch(dir, sizeof dir, "correlate_nomem");
    write_mode_sets(dir, a, b, ta, tb, sizeof a);
    char sa[800], sb[800];
    snprintf(sa, sizeof sa, "correlate.a_nodes=%s", ta);
    snprintf(sb, sizeof sb, "correlate.b_nodes=%s", tb);
    const char *sets[] = {"correlate.match=coordinates", sa, sb, "output.plots=none"};
    cor_in in = {a, b, scenario(hdd_correlate_keys, hdd_correlate_nkeys, sets, 4)};
    assert_true(sweep("correlate job by coordinates (create, run)", correlate_sweep_run, &in) > 15);
    hdd_scenario_free(in.sc);
}

/* ---- update ---- */

static int update_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_update_job_write(job, os, err);
}

static const char *const up_specs[] = {"spring.K1.k=5000:20000", "spring.K2.k=2000:9000"};

static void test_update_job(void **state)
{
    (void)state;
    char dir[600], deck[700], target[700], out[700];
    scratch(dir, sizeof dir, "update");
    write_update_inputs(dir, deck, target, sizeof deck);
    snprintf(out, sizeof out, "%s/out", dir);
    const char *sets[] = {"update.fe_modes=2", "output.plots=png", "update.method=bobyqa"};
    tag_three al;
    tag_three_init(&al);
    for (int method = 0; method < 2; method++) { /* Levenberg-Marquardt, BOBYQA */
        hdd_scenario *scm = scenario(hdd_update_keys, hdd_update_nkeys, sets, method ? 3 : 2);
        hdd_update_job *job = NULL;
        int rc = hdd_update_job_create(scm, deck, target, up_specs, 2, &job, &al.ea);
        hdd_scenario_free(scm); /* the job keeps nothing of it */
        if (rc) print_error("%s\n", al.ea.msg);
        assert_int_equal(rc, 0);
        assert_true(atomic_load(&al.A.nalloc) > 0);
        const long a_created = live(&al.A);
        rc = hdd_update_job_run(job, NULL, &al.eb);
        if (rc) print_error("%s\n", al.eb.msg);
        assert_int_equal(rc, 0);
        assert_true(atomic_load(&al.B.nalloc) > 0);
        assert_int_equal(live(&al.B), 0);
        const hdd_update_result *r = hdd_update_job_result(job);
        assert_true(r->shapes && r->npairs == 2);
        assert_true(fabs(r->final.p[0] / 1e4 - 1) < 1e-5 && fabs(r->final.p[1] / 5e3 - 1) < 1e-5);
        assert_ptr_equal(r->alloc.ud, &al.A);
        assert_int_equal(tag_alloc_owner(r), 1);
        assert_int_equal(tag_alloc_owner(r->history), 1);
        assert_int_equal(tag_alloc_owner(r->final.sens), 1);
        assert_int_equal(tag_alloc_owner(r->target_mode), 1);
        const long a_run = live(&al.A);
        assert_true(a_run > a_created);
        assert_int_equal(hdd_update_job_run(job, NULL, &al.ec), 0);
        assert_int_equal(live(&al.C), 0);
        assert_int_equal(live(&al.A), a_run);
        rc = write_into(out, update_write, job, &al.ec);
        if (rc) print_error("%s\n", al.ec.msg);
        assert_int_equal(rc, 0);
        assert_int_equal(live(&al.C), 0);
        assert_true(exists(out, "updated.inp") && exists(out, "frequencies.png"));
        hdd_update_job_free(job);
        assert_int_equal(live(&al.A), 0);
    }
    /* hdd_update_run itself: the result is the call's (C's); the target mode set B's */
    hdd_mode_set *t = NULL;
    assert_int_equal(hdd_mode_set_read(target, &t, &al.eb), 0);
    const long b_t = live(&al.B);
    hdd_scenario *sc = scenario(hdd_update_keys, hdd_update_nkeys, sets, 2);
    hdd_update_job *job = NULL;
    assert_int_equal(hdd_update_job_create(sc, deck, target, up_specs, 2, &job, &al.ea), 0);
    size_t np = 0;
    const hdd_update_param *p = hdd_update_job_params(job, &np);
    hdd_fe_model *m = NULL;
    hdd_fe_inp_notes notes;
    memset(&notes, 0, sizeof notes);
    assert_int_equal(hdd_fe_inp_read(deck, &m, &notes, &al.ea), 0);
    hdd_update_options o;
    hdd_update_options_default(&o);
    o.fe_modes = 2;
    hdd_update_result *res = NULL;
    int rc = hdd_update_run(m, t, target, p, np, &o, &res, &al.ec);
    if (rc) print_error("%s\n", al.ec.msg);
    assert_int_equal(rc, 0);
    assert_int_equal(tag_alloc_owner(res->start.p), 3);
    assert_int_equal(live(&al.B), b_t);
    hdd_update_result_free(res);
    assert_int_equal(live(&al.C), 0);
    /* a failure after the first eigensolution (too few iterations): every block back */
    o.max_iter = 1;
    o.xtol = o.ftol = 1e-300;
    assert_int_equal(hdd_update_run(m, t, target, p, np, &o, &res, &al.ec), HDD_ENOCONV);
    assert_null(res);
    assert_int_equal(live(&al.C), 0);
    hdd_fe_model_free(m);
    hdd_fe_inp_notes_free(&notes);
    hdd_update_job_free(job);
    hdd_mode_set_free(t);
    assert_int_equal(live(&al.B), 0);
    assert_int_equal(live(&al.A), 0);
    hdd_scenario_free(sc);
}

typedef struct up_in {
    const char *deck, *target;
    hdd_scenario *sc;
} up_in;

static int update_sweep_run(void *ud, hdd_error *err)
{
    const up_in *in = ud;
    hdd_update_job *job = NULL;
    int rc = hdd_update_job_create(in->sc, in->deck, in->target, up_specs, 2, &job, err);
    if (!rc) rc = hdd_update_job_run(job, NULL, err);
    hdd_update_job_free(job);
    return rc;
}

static void test_update_enomem(void **state)
{
    (void)state;
    char dir[600], deck[700], target[700];
    scratch(dir, sizeof dir, "update_nomem");
    write_update_inputs(dir, deck, target, sizeof deck);
    const char *sets[] = {"update.fe_modes=2", "output.plots=none"};
    up_in in = {deck, target, scenario(hdd_update_keys, hdd_update_nkeys, sets, 2)};
    assert_true(sweep("update job (create, run)", update_sweep_run, &in) > 30);
    hdd_scenario_free(in.sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frf_job),          cmocka_unit_test(test_frf_enomem),
        cmocka_unit_test(test_identify_job),     cmocka_unit_test(test_identify_enomem),
        cmocka_unit_test(test_identify_threads), cmocka_unit_test(test_correlate_job),
        cmocka_unit_test(test_correlate_enomem), cmocka_unit_test(test_update_job),
        cmocka_unit_test(test_update_enomem),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
