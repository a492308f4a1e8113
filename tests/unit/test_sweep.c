/* test_sweep.c: sweep plans, the counter-based generator, the journal and parallel execution,
 * with a toy model so that the machinery is tested independently of the actuator. */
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

#include "hddyn/sweep.h"

/* A small key table standing in for a scenario's. */
static const hdd_key_spec keys[] = {
    {"bearing", "R", HDD_KEY_REAL, "1", "1e-2", 0.0, HUGE_VAL, 0, NULL, "clearance", "R", 0, 0},
    {"bearing", "r", HDD_KEY_REAL, "m", NULL, 0.0, HUGE_VAL, 0, NULL, "clearance", "r", 0, 0},
    {"bearing", "zeta", HDD_KEY_REAL, "1", "0.05", 0.0, HUGE_VAL, 0, NULL, NULL, "zeta", 0, 0},
    {"servo", "Omega2", HDD_KEY_REAL, "1", "11.9", 0.0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, NULL, "Omega2", 0, 0},
    {"solver", "method", HDD_KEY_ENUM, "", "exact", 0, 0, 0, "exact|thesis|rkgill|cvode", NULL, "method", 0, 0},
    {"solver", "steps", HDD_KEY_INT, "", "10", 1, 1e9, 0, NULL, NULL, "steps", 0, 0},
    {"track", "list", HDD_KEY_REAL_LIST, "", "1,2", -HUGE_VAL, HUGE_VAL, 0, NULL, NULL, "a list", 0, 0},
};
static const size_t nkeys = sizeof keys / sizeof keys[0];

static hdd_sweep_plan *plan_of(const char *const *args, size_t n, size_t samples, uint64_t seed)
{
    hdd_sweep_plan *p;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_create(keys, nkeys, &p, &err), 0);
    for (size_t i = 0; i < n; i++) {
        int rc = hdd_sweep_plan_add(p, args[i], &err);
        if (rc) fprintf(stderr, "%s\n", err.msg);
        assert_int_equal(rc, 0);
    }
    hdd_sweep_plan_set_samples(p, samples, seed);
    int rc = hdd_sweep_plan_finish(p, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    return p;
}

/* Random123's published known-answer vectors for Philox4x32-10 (kat_vectors). */
static void test_philox_kat(void **state)
{
    (void)state;
    static const uint32_t kat[3][10] = {
        {0, 0, 0, 0, 0, 0, 0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8},
        {0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff, 0x408f276d, 0x41c83b0e, 0xa20bc7c6,
         0x6d5451fd},
        {0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344, 0xa4093822, 0x299f31d0, 0xd16cfe09, 0x94fdcceb, 0x5001e420,
         0x24126ea1},
    };
    for (int t = 0; t < 3; t++) {
        uint32_t out[4];
        hdd_philox4x32_10(kat[t], kat[t] + 4, out);
        for (int k = 0; k < 4; k++)
            assert_int_equal(out[k], kat[t][6 + k]);
    }
}

/* Moments of the draws. With n = 200000 samples the standard error of the mean of U(0,1) is
 * sqrt(1/12/n) = 6.5e-4 and of N(0,1) is 2.2e-3; 5 standard errors bound a false failure at
 * about 6e-7. The variance of N(0,1) has standard error sqrt(2/n) = 3.2e-3. */
static void test_rng_moments(void **state)
{
    (void)state;
    const size_t n = 200000;
    double su = 0, su2 = 0, sn = 0, sn2 = 0, umin = 1, umax = 0, corr = 0;
    for (size_t i = 0; i < n; i++) {
        double u[2];
        hdd_sweep_uniform2(42, i, 3, u);
        assert_true(u[0] > 0 && u[0] < 1 && u[1] > 0 && u[1] < 1);
        su += u[0];
        su2 += u[0] * u[0];
        corr += (u[0] - 0.5) * (u[1] - 0.5);
        if (u[0] < umin) umin = u[0];
        if (u[0] > umax) umax = u[0];
        double z = hdd_sweep_normal(42, i, 7);
        sn += z;
        sn2 += z * z;
    }
    double mu = su / (double)n, vu = su2 / (double)n - mu * mu;
    assert_true(fabs(mu - 0.5) < 5 * 6.5e-4);
    assert_true(fabs(vu - 1.0 / 12.0) < 5 * sqrt(1.0 / 180.0 / (double)n)); /* var of U^2 term: 1/180 */
    assert_true(fabs(corr / (double)n) < 5 * (1.0 / 12.0) / sqrt((double)n));
    double mn = sn / (double)n, vn = sn2 / (double)n - mn * mn;
    assert_true(fabs(mn) < 5 * 2.2e-3);
    assert_true(fabs(vn - 1.0) < 5 * 3.2e-3);
    /* a pure function of (seed, counter): the same call gives the same number, another seed
     * another one */
    assert_true(hdd_sweep_normal(42, 5, 7) == hdd_sweep_normal(42, 5, 7));
    assert_true(hdd_sweep_normal(42, 5, 7) != hdd_sweep_normal(43, 5, 7));
}

static void test_grid_product(void **state)
{
    (void)state;
    const char *args[] = {"bearing.R=log:1e-5:1e-1:5", "servo.Omega2=lin:8:16:3", "solver.method=exact,rkgill"};
    hdd_sweep_plan *p = plan_of(args, 3, 0, 0);
    assert_int_equal(hdd_sweep_plan_npoints(p), 30);
    /* log spacing: constant ratio 10, exact endpoints */
    assert_true(hdd_sweep_plan_grid_value(p, 0, 0) == 1e-5);
    assert_true(hdd_sweep_plan_grid_value(p, 0, 4) == 1e-1);
    for (size_t i = 1; i < 5; i++) {
        double ratio = hdd_sweep_plan_grid_value(p, 0, i) / hdd_sweep_plan_grid_value(p, 0, i - 1);
        assert_true(fabs(ratio - 10.0) < 1e-12);
    }
    assert_true(hdd_sweep_plan_grid_value(p, 1, 1) == 12.0);
    /* the first parameter varies slowest, the last fastest; every combination occurs once */
    int seen[5][3][2];
    memset(seen, 0, sizeof seen);
    for (size_t i = 0; i < 30; i++) {
        size_t a = hdd_sweep_plan_grid_index(p, i, 0), b = hdd_sweep_plan_grid_index(p, i, 1),
               c = hdd_sweep_plan_grid_index(p, i, 2);
        assert_int_equal(i, (a * 3 + b) * 2 + c);
        seen[a][b][c]++;
    }
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 2; c++)
                assert_int_equal(seen[a][b][c], 1);
    char buf[64];
    hdd_sweep_plan_text(p, 1, 2, buf, sizeof buf);
    assert_string_equal(buf, "rkgill");
    hdd_sweep_plan_text(p, 29, 0, buf, sizeof buf);
    assert_string_equal(buf, "0.1");
    /* the text reads back as exactly the planned double */
    for (size_t i = 0; i < 30; i++) {
        hdd_sweep_plan_text(p, i, 0, buf, sizeof buf);
        assert_true(strtod(buf, NULL) == hdd_sweep_plan_value(p, i, 0));
    }
    hdd_sweep_plan_free(p);
}

static void test_monte_carlo(void **state)
{
    (void)state;
    const char *args[] = {"servo.Omega2=lin:10:12:2", "bearing.zeta=normal:0.05:0.005", "bearing.R=uniform:1e-3:1e-2"};
    hdd_sweep_plan *p = plan_of(args, 3, 1000, 7);
    assert_int_equal(hdd_sweep_plan_npoints(p), 2000);
    double s = 0, s2 = 0;
    for (size_t i = 0; i < 1000; i++) {
        /* common random numbers: the same draws at both grid points */
        assert_true(hdd_sweep_plan_value(p, i, 1) == hdd_sweep_plan_value(p, 1000 + i, 1));
        assert_true(hdd_sweep_plan_value(p, i, 2) == hdd_sweep_plan_value(p, 1000 + i, 2));
        double R = hdd_sweep_plan_value(p, i, 2);
        assert_true(R >= 1e-3 && R < 1e-2);
        double z = hdd_sweep_plan_value(p, i, 1);
        s += z;
        s2 += z * z;
    }
    /* sample mean within 5 standard errors (0.005 / sqrt(1000)) */
    double m = s / 1000;
    assert_true(fabs(m - 0.05) < 5 * 0.005 / sqrt(1000.0));
    assert_true(fabs(sqrt(s2 / 1000 - m * m) - 0.005) < 0.2 * 0.005);
    /* depends on the seed only: another plan with the same seed draws the same numbers */
    hdd_sweep_plan *q = plan_of(args, 3, 10, 7);
    for (size_t i = 0; i < 10; i++)
        assert_true(hdd_sweep_plan_value(p, i, 1) == hdd_sweep_plan_value(q, i, 1));
    hdd_sweep_plan_free(q);
    hdd_sweep_plan_free(p);
}

static void expect_bad(const char *arg, int code, const char *needle)
{
    hdd_sweep_plan *p;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_create(keys, nkeys, &p, &err), 0);
    int rc = hdd_sweep_plan_add(p, arg, &err);
    if (rc != code || !strstr(err.msg, needle)) fprintf(stderr, "%s -> %d %s\n", arg, rc, err.msg);
    assert_int_equal(rc, code);
    assert_non_null(strstr(err.msg, needle));
    assert_string_equal(err.file, "--param");
    hdd_sweep_plan_free(p);
}

static void test_bad_specs(void **state)
{
    (void)state;
    expect_bad("bearing.R", HDD_EPARSE, "expected KEY=SPEC");
    expect_bad("bearing.R=", HDD_EPARSE, "empty");
    expect_bad("bearing.X=1,2", HDD_EPARSE, "unknown scenario key");
    expect_bad("nosection=1", HDD_EPARSE, "unknown scenario key");
    expect_bad("bearing.R=lin:0:1:0", HDD_EPARSE, "at least 1");
    expect_bad("bearing.R=lin:0:1:-3", HDD_EPARSE, "at least 1");
    expect_bad("bearing.R=lin:0:1:2.5", HDD_EPARSE, "not an integer");
    expect_bad("bearing.R=lin:0:1", HDD_EPARSE, "expected lin:a:b:n");
    expect_bad("bearing.R=log:0:1e-1:5", HDD_EPARSE, "log range");
    expect_bad("servo.Omega2=log:-1:1:5", HDD_EPARSE, "log range");
    expect_bad("bearing.R=lin:x:1:5", HDD_EPARSE, "not a finite number");
    expect_bad("bearing.R=1,,2", HDD_EPARSE, "empty");
    expect_bad("bearing.R=1,abc", HDD_EPARSE, "not a finite number");
    expect_bad("bearing.R=-1,2", HDD_EPARSE, "outside the range");
    expect_bad("servo.Omega2=lin:0:10:3", HDD_EPARSE, "outside the range"); /* open minimum */
    expect_bad("bearing.R=normal:1:-1", HDD_EPARSE, "standard deviation");
    expect_bad("bearing.R=uniform:2:1", HDD_EPARSE, "a < b");
    expect_bad("bearing.R=gauss:1:2", HDD_EPARSE, "unknown spec kind");
    expect_bad("solver.method=exact,euler", HDD_EPARSE, "not one of");
    expect_bad("solver.method=lin:1:2:3", HDD_EPARSE, "takes words");
    expect_bad("solver.steps=lin:1:2:3", HDD_EPARSE, "not an integer");
    expect_bad("track.list=1,x", HDD_EPARSE, "not a finite number"); /* a list key takes one number per point */

    /* plan-level errors */
    hdd_sweep_plan *p;
    hdd_error err;
    hdd_error_clear(&err);
    /* a list-valued key: one number per point, its assignment sets the one-value list */
    {
        const char *la[] = {"track.list=3,4.5"};
        hdd_sweep_plan *pl = plan_of(la, 1, 0, 0);
        assert_int_equal(hdd_sweep_plan_npoints(pl), 2);
        char abuf[HDD_SWEEP_ASSIGN_MAX];
        const char *ap[1];
        hdd_sweep_plan_assign(pl, 1, abuf, ap);
        assert_string_equal(ap[0], "track.list=4.5");
        hdd_sweep_plan_free(pl);
    }
    assert_int_equal(hdd_sweep_plan_create(keys, nkeys, &p, &err), 0);
    assert_int_equal(hdd_sweep_plan_finish(p, &err), HDD_EUSAGE); /* no parameter */
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.R=1,2", &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.R=3", &err), HDD_EPARSE); /* twice */
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.r=1e-6", &err), HDD_EPARSE); /* two forms */
    assert_non_null(strstr(err.msg, "two forms"));
    hdd_error_clear(&err);
    hdd_sweep_plan_set_samples(p, 10, 1); /* --samples without a random parameter */
    assert_int_equal(hdd_sweep_plan_finish(p, &err), HDD_EUSAGE);
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.zeta=normal:0.05:0.01", &err), 0);
    hdd_sweep_plan_set_samples(p, 0, 1); /* a random parameter without --samples */
    assert_int_equal(hdd_sweep_plan_finish(p, &err), HDD_EUSAGE);
    hdd_error_clear(&err);
    hdd_sweep_plan_set_samples(p, 5000, 1); /* draws of a normal with mean 0.05, sd 0.01 reach < 0 */
    hdd_sweep_plan_free(p);
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_create(keys, nkeys, &p, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.zeta=normal:0.05:0.05", &err), 0);
    hdd_sweep_plan_set_samples(p, 1000, 1);
    assert_int_equal(hdd_sweep_plan_finish(p, &err), HDD_EPARSE);
    assert_non_null(strstr(err.msg, "outside the range"));
    hdd_sweep_plan_free(p);
    /* too many points */
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_plan_create(keys, nkeys, &p, &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.R=lin:0:1:100000", &err), 0);
    assert_int_equal(hdd_sweep_plan_add(p, "bearing.zeta=lin:0:1:100000", &err), 0);
    assert_int_equal(hdd_sweep_plan_finish(p, &err), HDD_ELIMIT);
    hdd_sweep_plan_free(p);
}

/* ---- A toy model: metrics are closed-form functions of the point's values ---- */
static const char *const toy_cats[] = {"low", "high"};
static const hdd_sweep_metric toy_metrics[] = {
    {"sum", HDD_METRIC_REAL, NULL, 0},
    {"count", HDD_METRIC_INT, NULL, 0},
    {"level", HDD_METRIC_CATEGORY, toy_cats, 2},
};
typedef struct toy_worker {
    int evals;
} toy_worker;
static int toy_create(void *ctx, void **w, hdd_error *err)
{
    (void)ctx;
    (void)err;
    *w = calloc(1, sizeof(toy_worker));
    return *w ? 0 : HDD_ENOMEM;
}
static void toy_free(void *w)
{
    free(w);
}
static int toy_eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    ((toy_worker *)w)->evals++;
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        const char *eq = strchr(assign[i], '=');
        s += strtod(eq + 1, NULL);
    }
    if (s > 1e3) return hdd_error_set(err, HDD_ENOCONV, NULL, 0, "toy: sum %g too large", s);
    m[0] = s;
    m[1] = (double)n;
    m[2] = s > 10 ? 1 : 0;
    return 0;
}
static const hdd_sweep_model toy = {"toy", toy_metrics, 3, NULL, toy_create, toy_free, toy_eval};

static char *csv_of(const hdd_sweep_plan *p, const hdd_sweep_results *r)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_write_csv(f, p, &toy, r, &err), 0);
    fclose(f);
    return buf;
}

static void test_run_threads_deterministic(void **state)
{
    (void)state;
    const char *args[] = {"bearing.R=lin:0:20:41", "servo.Omega2=1,2,2000"};
    hdd_sweep_plan *p = plan_of(args, 2, 0, 0);
    char *csv[3];
    for (int t = 1; t <= 3; t++) {
        hdd_sweep_results *r = NULL;
        hdd_error err, perr;
        hdd_error_clear(&err);
        hdd_error_clear(&perr);
        assert_int_equal(hdd_sweep_results_create(hdd_sweep_plan_npoints(p), 3, &r, &err), 0);
        hdd_sweep_run_opts o;
        memset(&o, 0, sizeof o);
        o.threads = t;
        o.point_error = &perr;
        assert_int_equal(hdd_sweep_run(p, &toy, &o, r, &err), 0);
        assert_int_equal(hdd_sweep_results_count_done(r), 123);
        /* points with Omega2 = 2000 fail and are recorded as failed, not as numbers */
        for (size_t i = 0; i < 123; i++) {
            double s = hdd_sweep_plan_value(p, i, 0) + hdd_sweep_plan_value(p, i, 1);
            if (hdd_sweep_plan_grid_index(p, i, 1) == 2)
                assert_int_equal(r->status[i], HDD_ENOCONV);
            else
                assert_true(r->metrics[i * 3] == s);
        }
        assert_int_equal(perr.code, HDD_ENOCONV);
        csv[t - 1] = csv_of(p, r);
        hdd_sweep_results_free(r);
    }
    assert_string_equal(csv[0], csv[1]);
    assert_string_equal(csv[0], csv[2]);
    assert_non_null(strstr(csv[0], "point,bearing.R,servo.Omega2,sum,count,level,status\n0,0,1,1,2,low,ok\n"));
    assert_non_null(strstr(csv[0], "\n2,0,2000,,,,no convergence\n"));
    for (int t = 0; t < 3; t++)
        free(csv[t]);
    hdd_sweep_plan_free(p);
}

static char *scratch_dir(const char *name)
{
    const char *base = getenv("TMPDIR");
    static char dir[512];
    snprintf(dir, sizeof dir, "%s/hddyn_test_sweep_%s_%ld", base ? base : "/tmp", name, (long)getpid());
    mkdir(dir, 0755);
    hdd_error err;
    hdd_sweep_journal_remove_all(dir, &err);
    return dir;
}

static void test_journal_resume(void **state)
{
    (void)state;
    const char *args[] = {"bearing.R=lin:0:9:10"};
    hdd_sweep_plan *p = plan_of(args, 1, 0, 0);
    const char *dir = scratch_dir("journal");
    hdd_error err;
    hdd_error_clear(&err);
    uint64_t fp = 0x1234;
    /* run points 0..5 into the journal, then tear the last record */
    hdd_sweep_journal *j;
    assert_int_equal(hdd_sweep_journal_open(dir, "0", fp, 3, 1, 0.0, &j, &err), 0);
    hdd_sweep_results *r = NULL;
    assert_int_equal(hdd_sweep_results_create(10, 3, &r, &err), 0);
    size_t first[] = {0, 1, 2, 3, 4, 5};
    hdd_sweep_run_opts o;
    memset(&o, 0, sizeof o);
    o.threads = 2;
    o.points = first;
    o.npoints = 6;
    o.journal = j;
    assert_int_equal(hdd_sweep_run(p, &toy, &o, r, &err), 0);
    assert_int_equal(hdd_sweep_journal_close(j, &err), 0);
    hdd_sweep_results_free(r);
    char path[600];
    snprintf(path, sizeof path, "%s/journal.0", dir);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    size_t rec = 24 + 8 * 3;
    assert_int_equal((size_t)st.st_size, 32 + 6 * rec);
    assert_int_equal(truncate(path, (off_t)(32 + 5 * rec + 7)), 0); /* killed mid-write */

    /* reload: five points survive, the torn one is dropped */
    assert_int_equal(hdd_sweep_results_create(10, 3, &r, &err), 0);
    size_t loaded;
    assert_int_equal(hdd_sweep_journal_load_dir(dir, fp, r, &loaded, &err), 0);
    assert_int_equal(loaded, 5);
    assert_int_equal(hdd_sweep_results_count_done(r), 5); /* the torn record's point is not done */
    /* another sweep's fingerprint is refused */
    hdd_sweep_results *r2 = NULL;
    assert_int_equal(hdd_sweep_results_create(10, 3, &r2, &err), 0);
    assert_int_equal(hdd_sweep_journal_load_dir(dir, fp + 1, r2, NULL, &err), HDD_EPARSE);
    hdd_sweep_results_free(r2);
    hdd_error_clear(&err);
    /* resume: reopen (cuts the torn tail), run the rest, compare with an uninterrupted run */
    assert_int_equal(hdd_sweep_journal_open(dir, "0", fp, 3, 0, 0.0, &j, &err), 0);
    memset(&o, 0, sizeof o);
    o.threads = 2;
    o.journal = j;
    assert_int_equal(hdd_sweep_run(p, &toy, &o, r, &err), 0);
    assert_int_equal(hdd_sweep_journal_close(j, &err), 0);
    assert_int_equal(stat(path, &st), 0);
    assert_int_equal((size_t)st.st_size, 32 + 10 * rec); /* no point repeated */
    char *resumed = csv_of(p, r);
    hdd_sweep_results_free(r);

    assert_int_equal(hdd_sweep_results_create(10, 3, &r, &err), 0);
    memset(&o, 0, sizeof o);
    assert_int_equal(hdd_sweep_run(p, &toy, &o, r, &err), 0);
    char *whole = csv_of(p, r);
    assert_string_equal(resumed, whole);
    free(resumed);
    free(whole);
    hdd_sweep_results_free(r);

    /* a journal of another sweep is not appended to */
    assert_int_equal(hdd_sweep_journal_open(dir, "0", fp + 1, 3, 0, 0.0, &j, &err), HDD_EPARSE);
    hdd_sweep_journal_remove_all(dir, &err);
    rmdir(dir);
    hdd_sweep_plan_free(p);
}

static void test_manifest(void **state)
{
    (void)state;
    const char *args[] = {"bearing.R=lin:0:9:10"};
    hdd_sweep_plan *p = plan_of(args, 1, 0, 0);
    const char *dir = scratch_dir("manifest");
    hdd_error err;
    hdd_error_clear(&err);
    char *id, *id2;
    assert_int_equal(hdd_sweep_identity(p, &toy, "bearing.zeta=0.05\n", &id, &err), 0);
    assert_int_equal(hdd_sweep_identity(p, &toy, "bearing.zeta=0.1\n", &id2, &err), 0);
    assert_non_null(strstr(id, "param bearing.R=lin:0:9:10\n"));
    int present;
    assert_int_equal(hdd_sweep_manifest_check(dir, id, &present, &err), 0);
    assert_int_equal(present, 0);
    assert_int_equal(hdd_sweep_manifest_write(dir, id, 10, &err), 0);
    assert_int_equal(hdd_sweep_manifest_check(dir, id, &present, &err), 0);
    assert_int_equal(present, 1);
    assert_int_equal(hdd_sweep_manifest_check(dir, id2, &present, &err), HDD_EPARSE);
    assert_non_null(strstr(err.msg, "different sweep"));
    assert_non_null(strstr(err.msg, "bearing.zeta=0.05"));
    hdd_mem_free(hdd_error_allocator(&err), id);
    hdd_mem_free(hdd_error_allocator(&err), id2);
    char path[600];
    snprintf(path, sizeof path, "%s/sweep.json", dir);
    unlink(path);
    rmdir(dir);
    hdd_sweep_plan_free(p);
}

static void test_cancel(void **state)
{
    (void)state;
    const char *args[] = {"bearing.R=lin:0:9:10"};
    hdd_sweep_plan *p = plan_of(args, 1, 0, 0);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_results *r = NULL;
    assert_int_equal(hdd_sweep_results_create(10, 3, &r, &err), 0);
    volatile sig_atomic_t cancel = 1;
    hdd_sweep_run_opts o;
    memset(&o, 0, sizeof o);
    o.cancel = &cancel;
    assert_int_equal(hdd_sweep_run(p, &toy, &o, r, &err), HDD_EINTR);
    assert_int_equal(hdd_sweep_results_count_done(r), 0);
    /* an incomplete table is not written */
    FILE *f = fopen("/dev/null", "w");
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_write_csv(f, p, &toy, r, &err), HDD_EINVAL);
    fclose(f);
    hdd_sweep_results_free(r);
    hdd_sweep_plan_free(p);
}

/* The actuator model computes the R = 0 reference once per distinct reference and classifies
 * itself (act_rec_finish's rule); every metric must equal a direct run of the actuator with
 * its own reference, bit for bit, including R = 0, reference = false and a cache hit. */
static void test_actuator_model_matches_actuator(void **state)
{
    (void)state;
    hdd_error err;
    hdd_error_clear(&err);
    const char *sets[] = {"solver.revolutions=6", "metrics.steady_revs=2"};
    hdd_sweep_actuator *a;
    assert_int_equal(hdd_sweep_actuator_create(NULL, sets, 2, &a, &err), 0);
    const hdd_sweep_model *m = hdd_sweep_actuator_model(a);
    void *w = NULL;
    /* a worker is reused along a sweep, whose points all set the same keys: two sweeps here */
    const char *cases[][2] = {{"bearing.R=0", "servo.Omega2=11.9"},      {"bearing.R=1e-4", "servo.Omega2=11.9"},
                              {"bearing.R=1e-3", "servo.Omega2=11.9"},   {"bearing.R=1e-2", "servo.Omega2=11.9"},
                              {"bearing.R=1e-1", "servo.Omega2=11.9"},   {"bearing.R=1e-2", "servo.Omega2=15.47"},
                              {"bearing.R=1e-3", "servo.Omega2=11.9"},   {"bearing.R=1e-2", "solver.method=rkgill"},
                              {"bearing.R=1e-3", "solver.method=exact"}, {"bearing.R=1e-2", "solver.method=exact"}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        if (c == 0 || c == 7) {
            if (w) m->worker_free(w);
            assert_int_equal(m->worker_create(m->ctx, &w, &err), 0);
        }
        double got[32];
        assert_true(m->nmetrics <= 32);
        assert_int_equal(m->eval(w, cases[c], 2, got, &err), 0);
        hdd_actuator_params p;
        hdd_actuator_options o;
        assert_int_equal(hdd_sweep_actuator_params(a, cases[c], 2, &p, &o, &err), 0);
        o.reference = 1;
        hdd_actuator_plan *pl;
        hdd_actuator_work *wk;
        assert_int_equal(hdd_actuator_plan_create(&p, &o, &pl, &err), 0);
        assert_int_equal(hdd_actuator_work_create(pl, &wk, &err), 0);
        assert_int_equal(hdd_actuator_execute(pl, wk, NULL, NULL, &err), 0);
        const hdd_actuator_summary *s = &hdd_actuator_work_result(wk)->summary;
        const double want[] = {s->max_abs_Yp,     s->max_abs_Eh,       s->impacts_per_rev,       s->contact_fraction,
                               s->ref_max_abs_Eh, s->eh_amplification, (double)s->vibration_type};
        for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
            if (!(got[k] == want[k]))
                fprintf(stderr, "%s %s: %s = %.17g, actuator %.17g\n", cases[c][0], cases[c][1], m->metrics[k].name,
                        got[k], want[k]);
            assert_true(got[k] == want[k]);
        }
        hdd_actuator_work_free(wk);
        hdd_actuator_plan_free(pl);
    }
    m->worker_free(w);
    hdd_sweep_actuator_free(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_philox_kat),     cmocka_unit_test(test_rng_moments),
        cmocka_unit_test(test_grid_product),   cmocka_unit_test(test_monte_carlo),
        cmocka_unit_test(test_bad_specs),      cmocka_unit_test(test_run_threads_deterministic),
        cmocka_unit_test(test_journal_resume), cmocka_unit_test(test_manifest),
        cmocka_unit_test(test_cancel),         cmocka_unit_test(test_actuator_model_matches_actuator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
