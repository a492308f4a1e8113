/* test_sweep_comm.c: the sweep job over two ranks without MPI: a communicator (sweep.h,
 * hdd_sweep_comm) whose ranks are two threads of this process, joined by a barrier. Each rank
 * runs its own job on the same directory, as mpirun's processes do; checked: every point is
 * evaluated exactly once over both ranks, each rank journals its own (journal.0, journal.1),
 * rank 0's table equals a one-process run, every rank knows the failed count, and a resume
 * of a one-process journal under two ranks runs only the rest. */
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
#include "support/fake_comm.h"
#include "support/toy_sweep.h"

/* the model: support/toy_sweep.h (f = a^2 + b, fails above 1e3; each point's evaluations
 * counted); the ranks: support/fake_comm.h */

typedef struct rank_run {
    fake_world *w;
    int rank;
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
    fake_rank fr;
    hdd_sweep_comm comm;
    fake_comm(r->w, r->rank, &fr, &comm);
    hdd_sweep_job *job = make_job(r->t, r->dir, r->resume, &comm);
    hdd_error err;
    hdd_error_clear(&err);
    r->status = job ? hdd_sweep_job_run(job, NULL, NULL, NULL, &err) : HDD_EINVAL;
    if (job) {
        r->nfailed = hdd_sweep_job_nfailed(job);
        r->resumed = hdd_sweep_job_resumed(job);
        if (r->rank == 0 && r->status == 0) r->csv = csv_of(job);
    }
    hdd_sweep_job_free(job);
    return NULL;
}

static void run_two(const hdd_sweep_target *t, const char *dir, int resume, rank_run out[2])
{
    fake_world w;
    fake_world_init(&w, 2);
    void *args[2];
    for (int k = 0; k < 2; k++) {
        memset(&out[k], 0, sizeof out[k]);
        out[k].w = &w;
        out[k].rank = k;
        out[k].t = t;
        out[k].dir = dir;
        out[k].resume = resume;
        args[k] = &out[k];
    }
    fake_world_run(&w, rank_main, args);
    fake_world_destroy(&w);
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
    hdd_sweep_model m = toy_model(&c);
    hdd_sweep_target t = toy_target(&m);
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
        assert_int_equal(c.point_evals[i], 1); /* every point once, over both ranks */
    assert_int_equal(c.evals, 30);
    assert_non_null(r[0].csv);
    assert_string_equal(r[0].csv, want);
    assert_int_equal(r[0].nfailed, 10); /* b = 2000 at every a */
    assert_int_equal(r[1].nfailed, 10); /* known on rank 1 too */
    long s0 = 0, s1 = 0;
    assert_int_equal(file_size(dir, "journal.0", &s0), 0);
    assert_int_equal(file_size(dir, "journal.1", &s1), 0);
    const long rec = 24 + 8 * TOY_NMETRICS; /* a journal record */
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
        assert_true(c.point_evals[i] <= 1);
        total += c.point_evals[i];
    }
    assert_int_equal(total, 23);
    assert_int_equal(c.evals, 23);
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
