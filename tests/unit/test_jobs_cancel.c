/* test_jobs_cancel.c: the cancel flag of the spindle, servo, update, frf, identify and correlate
 * jobs (docs/api.md rule 5: every hdd_*_job_run takes `const volatile hdd_cancel_flag *`).
 * For each job: a flag already set gives HDD_EINTR, no result, and a write that refuses
 * (HDD_EINVAL) and leaves the output directory empty; the same job then runs to the end with
 * no flag, and a cancelled run after that drops the result again (a caller can never write half
 * a run, nor the previous run's result as this one's). Mid-run: the frf and identify runs stop
 * on a flag set by the first allocation the run makes (through the allocator hook, a callback
 * inside the run: past the job's own check, so the analysis's loop must poll it), at the first
 * record / the first model order; and identify stops on a flag set by another thread while it
 * fits FRFs to model order 400 (an uncancelled fit takes seconds). */
#include "hddyn/update.h" /* fe.h (a field named I) before <complex.h> */

#include <complex.h>
#include <dirent.h>
#include <math.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "hddyn/ema.h"
#include "hddyn/frf.h"
#include "hddyn/rotor.h"
#include "hddyn/servo.h"

/* ---- helpers ---- */

static const char *tmpbase(void)
{
    const char *b = getenv("TMPDIR");
    return b ? b : "/tmp";
}

/* A fresh scratch directory name (removed if it exists); not created. */
static const char *scratch(const char *name)
{
    static char dir[4][512];
    static int n;
    char *d = dir[n++ % 4];
    snprintf(d, sizeof dir[0], "%s/hddyn_test_cancel_%s_%ld", tmpbase(), name, (long)getpid());
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", d);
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

/* Entries of dir other than . and .. (0 when it does not exist). */
static int entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

typedef int (*write_fn)(const void *job, hdd_outset *os, hdd_error *err);

/* The job has no result: its write refuses with HDD_EINVAL, and the output set, freed without a
 * commit, leaves the directory empty. */
static void expect_nothing_written(const void *job, write_fn write, const char *name)
{
    const char *dir = scratch(name);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_outset *os = NULL;
    assert_int_equal(hdd_outset_create(dir, &os, &err), 0);
    assert_int_equal(write(job, os, &err), HDD_EINVAL);
    hdd_outset_free(os);
    assert_int_equal(entries(dir), 0);
}

/* A run with the flag set: HDD_EINTR, the message says so. */
static void expect_eintr(int rc, const hdd_error *err)
{
    assert_int_equal(rc, HDD_EINTR);
    assert_int_equal(err->code, HDD_EINTR);
    assert_non_null(strstr(err->msg, "interrupted"));
}

static hdd_scenario *scenario(const hdd_key_spec *keys, size_t nkeys, const char *file, const char *const *sets,
                              size_t nsets)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(keys, nkeys, &sc, &err), 0);
    if (file) assert_int_equal(hdd_scenario_load_file(sc, file, &err), 0);
    for (size_t i = 0; i < nsets; i++) {
        int rc = hdd_scenario_set(sc, sets[i], &err);
        if (rc) print_error("%s: %s\n", sets[i], err.msg);
        assert_int_equal(rc, 0);
    }
    return sc;
}

/* The allocator hook as a callback inside a run: the first allocation after arming sets the flag. */
static volatile hdd_cancel_flag g_flag;
static int g_armed;
static void *arm_malloc(size_t s, void *ud)
{
    (void)ud;
    if (g_armed) g_flag = 1;
    return malloc(s);
}
static void *arm_realloc(void *p, size_t s, void *ud)
{
    (void)ud;
    if (g_armed) g_flag = 1;
    return realloc(p, s);
}
static void arm_free(void *p, void *ud)
{
    (void)ud;
    free(p);
}
static const hdd_allocator arm_alloc = {arm_malloc, arm_realloc, arm_free, NULL};

/* ---- spindle ---- */

static int spindle_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_spindle_job_write(job, os, err);
}

static void test_spindle(void **state)
{
    (void)state;
    const char *sets[] = {"output.plots=none"};
    hdd_scenario *sc = scenario(hdd_spindle_keys, hdd_spindle_nkeys, NULL, sets, 1);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_spindle_job *job = NULL;
    assert_int_equal(hdd_spindle_job_create(sc, &job, &err), 0);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_spindle_job_run(job, &flag, &err), &err);
    assert_null(hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL));
    expect_nothing_written(job, spindle_write, "spindle");
    /* the job is whole after a cancel: it runs, then a cancelled run drops that result */
    hdd_error_clear(&err);
    assert_int_equal(hdd_spindle_job_run(job, NULL, &err), 0);
    const hdd_rotor_modes *mw = hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL);
    assert_non_null(mw);
    assert_true(mw->n == 8 && fabs(mw->freq_hz[0] / 19310 - 1) < 0.05); /* Table 4.2 */
    hdd_error_clear(&err);
    expect_eintr(hdd_spindle_job_run(job, &flag, &err), &err);
    assert_null(hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL));
    expect_nothing_written(job, spindle_write, "spindle2");
    hdd_spindle_job_free(job);
    hdd_scenario_free(sc);
}

/* ---- servo ---- */

static int servo_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_servo_job_write(job, os, err);
}

static void test_servo(void **state)
{
    (void)state;
    const char *src = getenv("HDD_SOURCE_DIR");
    if (!src) src = HDD_SOURCE_DIR;
    char path[1024];
    snprintf(path, sizeof path, "%s/examples/servo/ieej_v1.ini", src);
    const char *sets[] = {"servo.revolutions=12", "servo.nrpe_spectral_points=0", "output.plots=none"};
    hdd_scenario *sc = scenario(hdd_servo_keys, hdd_servo_nkeys, path, sets, 3);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_servo_job *job = NULL;
    assert_int_equal(hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, &err), 0);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_servo_job_run(job, &flag, 1, &err), &err);
    assert_int_equal(hdd_servo_job_budget(job, 0, NULL, NULL), HDD_EINVAL);
    expect_nothing_written(job, servo_write, "servo");
    hdd_error_clear(&err);
    assert_int_equal(hdd_servo_job_run(job, NULL, 1, &err), 0);
    hdd_servo_budget b;
    assert_int_equal(hdd_servo_job_budget(job, 0, NULL, &b), 0);
    hdd_error_clear(&err);
    expect_eintr(hdd_servo_job_run(job, &flag, 1, &err), &err);
    assert_int_equal(hdd_servo_job_ncases(job), 0);
    assert_int_equal(hdd_servo_job_budget(job, 0, NULL, NULL), HDD_EINVAL);
    expect_nothing_written(job, servo_write, "servo2");
    hdd_servo_job_free(job);
    hdd_scenario_free(sc);
}

/* ---- update ---- */

static int update_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_update_job_write(job, os, err);
}

static void test_update(void **state)
{
    (void)state;
    /* two masses on a line (ux only): ground -k1- m1 -k2- m2, k1 20% high against the target,
     * whose frequencies are those of k1 = 1e4, k2 = 5e3, m1 = m2 = 1 */
    const char *dir = scratch("update_in");
    char cmd[700];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    assert_int_equal(system(cmd), 0);
    char deck[600], target[600];
    snprintf(deck, sizeof deck, "%s/chain.inp", dir);
    snprintf(target, sizeof target, "%s/target.csv", dir);
    write_text(deck, "*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n"
                     "*ELEMENT, TYPE=SPRING1, ELSET=K1\n1, 1\n*ELEMENT, TYPE=SPRING2, ELSET=K2\n2, 1, 2\n"
                     "*ELEMENT, TYPE=MASS, ELSET=M1\n3, 1\n*ELEMENT, TYPE=MASS, ELSET=M2\n4, 2\n"
                     "*SPRING, ELSET=K1\n1\n12000\n*SPRING, ELSET=K2\n1, 1\n5000\n"
                     "*MASS, ELSET=M1\n1\n*MASS, ELSET=M2\n1\n"
                     "*BOUNDARY\n1, 2, 6\n2, 2, 6\n");
    /* eigenvalues of [[k1 + k2, -k2], [-k2, k2]] with unit masses */
    const double k1 = 1e4, k2 = 5e3, tr = k1 + 2 * k2, det = k1 * k2;
    const double w1 = sqrt((tr - sqrt(tr * tr - 4 * det)) / 2), w2 = sqrt((tr + sqrt(tr * tr - 4 * det)) / 2);
    char text[200];
    snprintf(text, sizeof text, "mode,freq_hz\n1,%.17g\n2,%.17g\n", w1 / (2 * M_PI), w2 / (2 * M_PI));
    write_text(target, text);
    const char *sets[] = {"output.plots=none", "update.fe_modes=2"};
    hdd_scenario *sc = scenario(hdd_update_keys, hdd_update_nkeys, NULL, sets, 2);
    const char *specs[] = {"spring.K1.k=5000:20000"};
    hdd_error err;
    hdd_error_clear(&err);
    hdd_update_job *job = NULL;
    int rc = hdd_update_job_create(sc, deck, target, specs, 1, &job, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_update_job_run(job, &flag, &err), &err);
    assert_null(hdd_update_job_result(job));
    expect_nothing_written(job, update_write, "update");
    hdd_error_clear(&err);
    rc = hdd_update_job_run(job, NULL, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    const hdd_update_result *r = hdd_update_job_result(job);
    assert_non_null(r);
    assert_true(fabs(r->final.p[0] / k1 - 1) < 1e-6);
    const double first = r->final.p[0];
    size_t evals = r->evaluations;
    hdd_error_clear(&err);
    expect_eintr(hdd_update_job_run(job, &flag, &err), &err);
    assert_null(hdd_update_job_result(job));
    expect_nothing_written(job, update_write, "update2");
    /* a run after these starts again from the deck's values: the same iterations, the same bits */
    hdd_error_clear(&err);
    assert_int_equal(hdd_update_job_run(job, NULL, &err), 0);
    r = hdd_update_job_result(job);
    assert_true(r->final.p[0] == first && r->start.p[0] == 12000 && r->evaluations == evals);
    hdd_update_job_free(job);
    hdd_scenario_free(sc);
}

/* ---- frf, identify, correlate: a simulated random test of two modes ---- */

#define FS 512.0
#define NS 32768

/* time_s, F, 1z, 2z: white force at DOF 1 of two modes (20 Hz, 55 Hz; zeta 0.02, 0.03), each an
 * impulse-invariant second-order section (exact for a force held constant... close enough for
 * a test of cancellation: the FRF is that of the discrete system) */
static void write_random_test(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "time_s,F,1z,2z\n");
    const double fn[2] = {20, 55}, zeta[2] = {0.02, 0.03}, phi[2][2] = {{0.6, 0.9}, {0.8, -0.5}};
    double a1[2], a2[2], q[2][2] = {{0, 0}, {0, 0}};
    const double dt = 1 / FS;
    for (int r = 0; r < 2; r++) {
        double wn = 2 * M_PI * fn[r], wd = wn * sqrt(1 - zeta[r] * zeta[r]);
        a1[r] = 2 * exp(-zeta[r] * wn * dt) * cos(wd * dt);
        a2[r] = -exp(-2 * zeta[r] * wn * dt);
    }
    unsigned long long st = 88172645463325252ULL;
    double u_prev = 0;
    for (size_t i = 0; i < NS; i++) {
        st ^= st << 13;
        st ^= st >> 7;
        st ^= st << 17;
        double u = (double)(st >> 11) / 9007199254740992.0 - 0.5;
        double y[2] = {0, 0};
        for (int r = 0; r < 2; r++) {
            double qn = a1[r] * q[r][0] + a2[r] * q[r][1] + dt * dt * phi[r][0] * u_prev;
            q[r][1] = q[r][0];
            q[r][0] = qn;
            for (int d = 0; d < 2; d++) y[d] += phi[r][d] * qn;
        }
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", (double)i * dt, u, y[0], y[1]);
        u_prev = u;
    }
    fclose(f);
}

static int frf_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_frf_job_write(job, os, err);
}

static hdd_frf_job *frf_job(const char *dir, hdd_scenario **sc)
{
    char cmd[700], data[600];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    assert_int_equal(system(cmd), 0);
    snprintf(data, sizeof data, "%s/random.csv", dir);
    write_random_test(data);
    const char *sets[] = {"spectra.nfft=1024", "output.plots=none", "output.uff=none"};
    *sc = scenario(hdd_frf_keys, hdd_frf_nkeys, NULL, sets, 3);
    const char *refs[] = {"F@1z"};
    hdd_error err;
    hdd_error_init(&err, &arm_alloc); /* the job's memory from arm_alloc (unarmed: malloc's) */
    hdd_frf_job *job = NULL;
    int rc = hdd_frf_job_create(*sc, data, refs, 1, &job, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    return job;
}

static void test_frf(void **state)
{
    (void)state;
    hdd_scenario *sc;
    hdd_frf_job *job = frf_job(scratch("frf_in"), &sc);
    hdd_error err;
    hdd_error_init(&err, &arm_alloc);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_frf_job_run(job, &flag, &err), &err);
    assert_null(hdd_frf_job_result(job));
    expect_nothing_written(job, frf_write, "frf");
    hdd_error_dismiss(&err);
    assert_int_equal(hdd_frf_job_run(job, NULL, &err), 0);
    const hdd_frf_set *s = hdd_frf_job_result(job);
    assert_non_null(s);
    assert_true(s->nresp == 2 && s->nref == 1 && s->navg > 10);
    hdd_error_dismiss(&err);
    expect_eintr(hdd_frf_job_run(job, &flag, &err), &err);
    assert_null(hdd_frf_job_result(job));
    expect_nothing_written(job, frf_write, "frf2");
    /* mid-run: the flag set by the estimate's first allocation (from the job's or the run
     * context's allocator, arm_alloc both); the record loop stops at once */
    hdd_error_dismiss(&err);
    g_flag = 0;
    g_armed = 1;
    int rc = hdd_frf_job_run(job, &g_flag, &err);
    g_armed = 0;
    expect_eintr(rc, &err);
    assert_non_null(strstr(err.msg, "interrupted at record 1 of"));
    assert_null(hdd_frf_job_result(job));
    expect_nothing_written(job, frf_write, "frf3");
    hdd_frf_job_free(job);
    hdd_scenario_free(sc);
}

static int identify_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_identify_job_write(job, os, err);
}

static void test_identify(void **state)
{
    (void)state;
    hdd_scenario *fsc;
    hdd_frf_job *fj = frf_job(scratch("id_in"), &fsc);
    hdd_error err;
    hdd_error_init(&err, &arm_alloc); /* the identify job's memory too: the run's first block arms the flag */
    assert_int_equal(hdd_frf_job_run(fj, NULL, &err), 0);
    const char *sets[] = {"identify.fmin_hz=5", "identify.fmax_hz=100", "identify.order_max=20", "output.plots=none"};
    hdd_scenario *sc = scenario(hdd_identify_keys, hdd_identify_nkeys, NULL, sets, 4);
    hdd_identify_job *job = NULL;
    assert_int_equal(hdd_identify_job_create_set(sc, hdd_frf_job_result(fj), "<random test>", &job, &err), 0);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_identify_job_run(job, &flag, &err), &err);
    assert_null(hdd_identify_job_result(job));
    expect_nothing_written(job, identify_write, "identify");
    hdd_error_dismiss(&err);
    int rc = hdd_identify_job_run(job, NULL, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    const hdd_ema_result *r = hdd_identify_job_result(job);
    assert_non_null(r);
    assert_true(r->norders == 17); /* orders 4..20 */
    hdd_error_dismiss(&err);
    expect_eintr(hdd_identify_job_run(job, &flag, &err), &err);
    assert_null(hdd_identify_job_result(job));
    expect_nothing_written(job, identify_write, "identify2");
    /* mid-run: the flag set by the fit's first allocation (arm_alloc, as above); the order loop
     * stops at its first order */
    hdd_error_dismiss(&err);
    g_flag = 0;
    g_armed = 1;
    rc = hdd_identify_job_run(job, &g_flag, &err);
    g_armed = 0;
    expect_eintr(rc, &err);
    assert_non_null(strstr(err.msg, "interrupted at model order 4 of 20"));
    assert_null(hdd_identify_job_result(job));
    expect_nothing_written(job, identify_write, "identify3");
    hdd_identify_job_free(job);
    hdd_scenario_free(sc);
    hdd_frf_job_free(fj);
    hdd_scenario_free(fsc);
}

/* identify on another thread; this one sets the flag 20 ms after the start */
typedef struct id_run {
    hdd_identify_job *job;
    volatile hdd_cancel_flag flag;
    int rc;
    hdd_error err;
} id_run;

static void *identify_thread(void *arg)
{
    id_run *a = arg;
    a->rc = hdd_identify_job_run(a->job, &a->flag, &a->err);
    return NULL;
}

static void test_identify_thread(void **state)
{
    (void)state;
    /* 8 responses on 1000 lines, orders 1..400: the companion eigenproblems of an uncancelled
     * fit take seconds (about 10 (400)^4 / 4 flops), its set-up milliseconds */
    const size_t nf = 1000, nresp = 8;
    hdd_frf_set *f = NULL;
    assert_int_equal(hdd_frf_set_create(nf, nresp, 1, 0, &f, NULL), 0);
    for (size_t k = 0; k < nf; k++)
        f->freq_hz[k] = 0.4 * (double)(k + 1);
    for (size_t o = 0; o < nresp; o++) {
        char b[32];
        snprintf(b, sizeof b, "%zuz", o + 1);
        f->resp_name[o] = hdd_mem_strdup(&f->alloc, b);
        f->resp_has_dof[o] = 1;
        f->resp_dof[o] = (hdd_dof){(long)o + 1, 3};
        for (size_t k = 0; k < nf; k++) {
            double complex s = 0;
            for (int r = 0; r < 12; r++) {
                double w = 2 * M_PI * f->freq_hz[k], wr = 2 * M_PI * (20 + 30 * r), z = 0.01;
                double complex lam = -z * wr + I * wr * sqrt(1 - z * z);
                double complex R = sin((double)(r + 1) * (double)(o + 1) * 0.1) / (2 * I * cimag(lam));
                s += R / (I * w - lam) + conj(R) / (I * w - conj(lam));
            }
            f->H[k + nf * o] = s;
        }
    }
    f->ref_name[0] = hdd_mem_strdup(&f->alloc, "1z");
    f->ref_has_dof[0] = 1;
    f->ref_dof[0] = (hdd_dof){1, 3};
    hdd_mem_free(&f->alloc, f->coh);
    f->coh = NULL;
    const char *sets[] = {"identify.order_min=1", "identify.order_max=400", "output.plots=none"};
    hdd_scenario *sc = scenario(hdd_identify_keys, hdd_identify_nkeys, NULL, sets, 3);
    id_run a;
    memset(&a, 0, sizeof a);
    hdd_error_clear(&a.err);
    assert_int_equal(hdd_identify_job_create_set(sc, f, "<large set>", &a.job, &a.err), 0);
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, identify_thread, &a), 0);
    struct timespec ts = {0, 20 * 1000 * 1000};
    nanosleep(&ts, NULL);
    a.flag = 1;
    assert_int_equal(pthread_join(t, NULL), 0);
    expect_eintr(a.rc, &a.err);
    print_message("identify on a thread: %s\n", a.err.msg);
    assert_null(hdd_identify_job_result(a.job));
    expect_nothing_written(a.job, identify_write, "identify_thread");
    hdd_identify_job_free(a.job);
    hdd_scenario_free(sc);
    hdd_frf_set_free(f);
}

/* ---- correlate ---- */

static int correlate_write(const void *job, hdd_outset *os, hdd_error *err)
{
    return hdd_correlate_job_write(job, os, err);
}

static void test_correlate(void **state)
{
    (void)state;
    const char *dir = scratch("correlate_in");
    char cmd[700], a[600], b[600];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
    assert_int_equal(system(cmd), 0);
    snprintf(a, sizeof a, "%s/a.csv", dir);
    snprintf(b, sizeof b, "%s/b.csv", dir);
    /* a string's first three modes at 5 DOFs; B: the same shapes, B's order 2, 1, 3 */
    FILE *fa = fopen(a, "w"), *fb = fopen(b, "w");
    assert_true(fa && fb);
    fprintf(fa, "mode,freq_hz,1z,2z,3z,4z,5z\n");
    fprintf(fb, "mode,freq_hz,1z,2z,3z,4z,5z\n");
    const int perm[3] = {1, 0, 2};
    for (int r = 0; r < 3; r++) {
        fprintf(fa, "%d,%g", r + 1, 10.0 * (r + 1) * (r + 1));
        fprintf(fb, "%d,%g", r + 1, 10.2 * (perm[r] + 1) * (perm[r] + 1));
        for (int d = 0; d < 5; d++) {
            fprintf(fa, ",%.17g", sin((r + 1) * M_PI * (d + 1) / 6));
            fprintf(fb, ",%.17g", sin((perm[r] + 1) * M_PI * (d + 1) / 6));
        }
        fprintf(fa, "\n");
        fprintf(fb, "\n");
    }
    fclose(fa);
    fclose(fb);
    const char *sets[] = {"output.plots=none"};
    hdd_scenario *sc = scenario(hdd_correlate_keys, hdd_correlate_nkeys, NULL, sets, 1);
    hdd_error err;
    hdd_error_clear(&err);
    hdd_correlate_job *job = NULL;
    int rc = hdd_correlate_job_create(sc, a, b, &job, &err);
    if (rc) print_error("%s\n", err.msg);
    assert_int_equal(rc, 0);
    volatile hdd_cancel_flag flag = 1;
    expect_eintr(hdd_correlate_job_run(job, &flag, &err), &err);
    assert_null(hdd_correlate_job_result(job));
    expect_nothing_written(job, correlate_write, "correlate");
    hdd_error_clear(&err);
    assert_int_equal(hdd_correlate_job_run(job, NULL, &err), 0);
    const hdd_correlation *c = hdd_correlate_job_result(job);
    assert_non_null(c);
    assert_int_equal(c->npairs, 3);
    for (size_t p = 0; p < 3; p++) { /* A's mode p pairs with B's perm[p], MAC 1 */
        assert_int_equal(c->pb[p], (size_t)perm[c->pa[p]]);
        assert_true(fabs(c->pair_mac[p] - 1) < 1e-12);
    }
    hdd_error_clear(&err);
    expect_eintr(hdd_correlate_job_run(job, &flag, &err), &err);
    assert_null(hdd_correlate_job_result(job));
    expect_nothing_written(job, correlate_write, "correlate2");
    hdd_correlate_job_free(job);
    hdd_scenario_free(sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spindle),  cmocka_unit_test(test_servo),    cmocka_unit_test(test_update),
        cmocka_unit_test(test_frf),      cmocka_unit_test(test_identify), cmocka_unit_test(test_identify_thread),
        cmocka_unit_test(test_correlate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
