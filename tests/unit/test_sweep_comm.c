/* test_sweep_comm.c: the sweep job over two ranks without MPI: a communicator (sweep.h,
 * hdd_sweep_comm) whose ranks are two threads of this process, joined by a barrier. Each rank
 * runs its own job on the same directory, as mpirun's processes do; checked: every point is
 * evaluated exactly once over both ranks, each rank journals its own (journal.0, journal.1),
 * rank 0's table equals a one-process run, every rank knows the failed count, and a resume
 * of a one-process journal under two ranks runs only the rest. */
#include <math.h>
#include <pthread.h>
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

static const hdd_key_spec keys[] = {
    {"p", "a", HDD_KEY_REAL, "1", "1", -HUGE_VAL, HUGE_VAL, 0, NULL, NULL, "a", 0, 0},
    {"p", "b", HDD_KEY_REAL, "1", "0", -HUGE_VAL, HUGE_VAL, 0, NULL, NULL, "b", 0, 0},
};

/* f = a^2 + b (fails above 1e3); counts each point's evaluations */
typedef struct toy_ctx {
    int evals[64];
} toy_ctx;
static const hdd_sweep_metric toy_metrics[] = {{"f", HDD_METRIC_REAL, NULL, 0}};
static int toy_create(void *ctx, void **w, hdd_error *err)
{
    (void)err;
    *w = ctx;
    return 0;
}
static void toy_free(void *w)
{
    (void)w;
}
static int toy_eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    toy_ctx *c = w;
    double a = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
        if (strncmp(assign[i], "p.a=", 4) == 0) a = strtod(assign[i] + 4, NULL);
        if (strncmp(assign[i], "p.b=", 4) == 0) b = strtod(assign[i] + 4, NULL);
    }
    int point = (int)a * 3 + (b == 0 ? 0 : b == 1 ? 1 : 2); /* the plan's index (a slowest) */
    __atomic_add_fetch(&c->evals[point], 1, __ATOMIC_SEQ_CST);
    if (a * a + b > 1e3) return hdd_error_set(err, HDD_ENOCONV, NULL, 0, "toy: too large");
    m[0] = a * a + b;
    return 0;
}

/* ---- two ranks as two threads ---- */
typedef struct shared {
    pthread_barrier_t bar;
    int *v[2];
    hdd_sweep_results *res[2];
} shared;
typedef struct rank_ctx {
    shared *s;
    int rank;
} rank_ctx;

static int t_min_int(void *ctx, int *v, size_t n)
{
    rank_ctx *c = ctx;
    c->s->v[c->rank] = v;
    pthread_barrier_wait(&c->s->bar);
    int *other = c->s->v[1 - c->rank], *tmp = malloc((n ? n : 1) * sizeof *tmp);
    for (size_t i = 0; i < n; i++)
        tmp[i] = v[i] < other[i] ? v[i] : other[i];
    pthread_barrier_wait(&c->s->bar); /* both have read before either writes */
    memcpy(v, tmp, n * sizeof *v);
    free(tmp);
    pthread_barrier_wait(&c->s->bar);
    return HDD_OK;
}
static int t_bcast_int(void *ctx, int *v, size_t n)
{
    rank_ctx *c = ctx;
    c->s->v[c->rank] = v;
    pthread_barrier_wait(&c->s->bar);
    if (c->rank) memcpy(v, c->s->v[0], n * sizeof *v);
    pthread_barrier_wait(&c->s->bar);
    return HDD_OK;
}
static void t_barrier(void *ctx)
{
    pthread_barrier_wait(&((rank_ctx *)ctx)->s->bar);
}
static int t_gather(void *ctx, const int *owner, hdd_sweep_results *r, hdd_error *err)
{
    (void)err;
    rank_ctx *c = ctx;
    c->s->res[c->rank] = r;
    pthread_barrier_wait(&c->s->bar);
    if (c->rank == 0) {
        const hdd_sweep_results *o = c->s->res[1];
        for (size_t i = 0; i < r->npoints; i++) {
            if (owner[i] != 1) continue;
            r->status[i] = o->status[i];
            memcpy(r->metrics + i * r->nmetrics, o->metrics + i * r->nmetrics, r->nmetrics * sizeof *r->metrics);
            r->done[i] = 1;
        }
    }
    pthread_barrier_wait(&c->s->bar);
    return HDD_OK;
}

typedef struct rank_run {
    rank_ctx rc;
    const hdd_sweep_target *t;
    const char *dir;
    int resume;
    int status;
    size_t nfailed, resumed;
    char *csv; /* rank 0: the table as results.csv */
} rank_run;

static const char *params[] = {"p.a=lin:0:9:10", "p.b=0,1,2000"};

static hdd_sweep_job *make_job(const hdd_sweep_target *t, const char *dir, int resume, const hdd_sweep_comm *comm)
{
    hdd_sweep_job_opts o;
    hdd_sweep_job_opts_default(&o);
    o.params = params;
    o.nparams = 2;
    o.threads = 1;
    o.dir = dir;
    o.resume = resume;
    o.sync_interval = 0;
    o.comm = comm;
    hdd_error err;
    hdd_error_clear(&err);
    hdd_sweep_job *job = NULL;
    if (hdd_sweep_job_create_target(t, &o, &job, &err)) fprintf(stderr, "%s\n", err.msg);
    return job;
}

static char *csv_of(const hdd_sweep_job *job)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    hdd_error err;
    hdd_error_clear(&err);
    int rc =
        hdd_sweep_write_csv(f, hdd_sweep_job_plan(job), hdd_sweep_job_model(job), hdd_sweep_job_results(job), &err);
    fclose(f);
    if (rc) {
        free(buf);
        return NULL;
    }
    return buf;
}

static void *rank_main(void *arg)
{
    rank_run *r = arg;
    hdd_sweep_comm comm = {r->rc.rank, 2, &r->rc, t_min_int, t_bcast_int, t_barrier, t_gather};
    hdd_sweep_job *job = make_job(r->t, r->dir, r->resume, &comm);
    hdd_error err;
    hdd_error_clear(&err);
    r->status = job ? hdd_sweep_job_run(job, NULL, NULL, NULL, &err) : HDD_EINVAL;
    if (job) {
        r->nfailed = hdd_sweep_job_nfailed(job);
        r->resumed = hdd_sweep_job_resumed(job);
        if (r->rc.rank == 0 && r->status == 0) r->csv = csv_of(job);
    }
    hdd_sweep_job_free(job);
    return NULL;
}

static void run_two(const hdd_sweep_target *t, const char *dir, int resume, rank_run out[2])
{
    static shared s;
    memset(&s, 0, sizeof s);
    assert_int_equal(pthread_barrier_init(&s.bar, NULL, 2), 0);
    pthread_t th[2];
    for (int k = 0; k < 2; k++) {
        memset(&out[k], 0, sizeof out[k]);
        out[k].rc.s = &s;
        out[k].rc.rank = k;
        out[k].t = t;
        out[k].dir = dir;
        out[k].resume = resume;
        assert_int_equal(pthread_create(&th[k], NULL, rank_main, &out[k]), 0);
    }
    for (int k = 0; k < 2; k++)
        pthread_join(th[k], NULL);
    pthread_barrier_destroy(&s.bar);
}

static int file_size(const char *dir, const char *name, long *size)
{
    char path[700];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    if (stat(path, &st) != 0) return -1;
    *size = (long)st.st_size;
    return 0;
}

static void test_two_ranks(void **state)
{
    (void)state;
    toy_ctx c;
    memset(&c, 0, sizeof c);
    hdd_sweep_model m = {"toy", toy_metrics, 1, &c, toy_create, toy_free, toy_eval};
    hdd_sweep_target t;
    memset(&t, 0, sizeof t);
    t.model = &m;
    t.keys = keys;
    t.nkeys = 2;
    t.base = "p.a=1\np.b=0\n";
    char dir[512];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/hddyn_test_sweep_comm_%ld", base ? base : "/tmp", (long)getpid());
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);

    /* the one-process table */
    hdd_sweep_job *solo = make_job(&t, NULL, 0, NULL);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_sweep_job_run(solo, NULL, NULL, NULL, &err), 0);
    char *want = csv_of(solo);
    hdd_sweep_job_free(solo);
    memset(&c, 0, sizeof c);

    rank_run r[2];
    run_two(&t, dir, 0, r);
    assert_int_equal(r[0].status, 0);
    assert_int_equal(r[1].status, 0);
    for (int i = 0; i < 30; i++)
        assert_int_equal(c.evals[i], 1); /* every point once, over both ranks */
    assert_non_null(r[0].csv);
    assert_string_equal(r[0].csv, want);
    assert_int_equal(r[0].nfailed, 10); /* b = 2000 at every a */
    assert_int_equal(r[1].nfailed, 10); /* known on rank 1 too */
    long s0 = 0, s1 = 0;
    assert_int_equal(file_size(dir, "journal.0", &s0), 0);
    assert_int_equal(file_size(dir, "journal.1", &s1), 0);
    const long rec = 24 + 8 * 1;
    assert_int_equal((s0 - 32) / rec + (s1 - 32) / rec, 30); /* round-robin: 15 each */
    assert_int_equal((s0 - 32) / rec, 15);
    free(r[0].csv);

    /* a one-process journal cut to 7 points, resumed under two ranks: the other 23 run once */
    snprintf(cmd, sizeof cmd, "rm -f '%s/journal.1' && truncate -s %ld '%s/journal.0'", dir, 32 + 7 * rec, dir);
    assert_int_equal(system(cmd), 0);
    memset(&c, 0, sizeof c);
    run_two(&t, dir, 1, r);
    assert_int_equal(r[0].status, 0);
    assert_int_equal(r[1].status, 0);
    assert_int_equal(r[0].resumed, 7);
    assert_int_equal(r[1].resumed, 7);
    int total = 0;
    for (int i = 0; i < 30; i++) {
        assert_true(c.evals[i] <= 1);
        total += c.evals[i];
    }
    assert_int_equal(total, 23);
    assert_string_equal(r[0].csv, want);
    free(r[0].csv);
    free(want);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_two_ranks)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
