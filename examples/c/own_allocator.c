/* own_allocator.c: libhddyn's memory from the caller's own allocator. The call context
 * (hdd_error) carries the allocator; every object made with that context (the scenario, the
 * spindle job and its results) takes its memory from it and gives it back through it when
 * freed, so a host program can count, cap or place the library's memory (docs/api.md,
 * "Memory"). Here a counting allocator over malloc reports the blocks and the peak the
 * eight-disk spindle's analysis used, and that every block came back. Build as actuator_run.c. */
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

#include <hddyn/core.h>
#include <hddyn/io.h>
#include <hddyn/rotor.h>

/* Each block carries its size in front (16 bytes keep malloc's alignment). Atomic counters:
 * a parallel analysis (a sweep with threads) calls the allocator from several threads. */
typedef struct counter {
    atomic_long blocks, live, bytes, peak;
} counter;

static void grow(counter *c, long size)
{
    long now = atomic_fetch_add(&c->bytes, size) + size, p = atomic_load(&c->peak);
    while (now > p && !atomic_compare_exchange_weak(&c->peak, &p, now)) {
    }
}

static void *count_malloc(size_t size, void *ud)
{
    counter *c = ud;
    size_t *h = malloc(16 + size);
    if (!h) return NULL;
    h[0] = size;
    atomic_fetch_add(&c->blocks, 1);
    atomic_fetch_add(&c->live, 1);
    grow(c, (long)size);
    return (char *)h + 16;
}

static void *count_realloc(void *p, size_t size, void *ud)
{
    counter *c = ud;
    if (!p) return count_malloc(size, ud);
    size_t *h = (size_t *)((char *)p - 16), old = h[0];
    h = realloc(h, 16 + size);
    if (!h) return NULL;
    h[0] = size;
    grow(c, (long)size - (long)old);
    return (char *)h + 16;
}

static void count_free(void *p, void *ud)
{
    counter *c = ud;
    size_t *h = (size_t *)((char *)p - 16);
    atomic_fetch_sub(&c->live, 1);
    atomic_fetch_sub(&c->bytes, (long)h[0]);
    free(h);
}

int main(int argc, char **argv)
{
    counter c = {0};
    const hdd_allocator mine = {count_malloc, count_realloc, count_free, &c};
    hdd_error err;
    hdd_error_init(&err, &mine); /* the context: errors land here, memory comes from `mine` */
    hdd_scenario *sc = NULL;
    hdd_spindle_job *job = NULL;
    int rc = hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &sc, &err);
    if (rc == 0 && argc > 1) rc = hdd_scenario_load_file(sc, argv[1], &err);
    if (rc == 0) rc = hdd_spindle_job_create(sc, &job, &err);
    if (rc == 0) rc = hdd_spindle_job_run(job, NULL, &err);
    if (rc == 0) {
        const hdd_rotor_modes *w = hdd_spindle_job_modes(job, HDD_ROTOR_WHIRL);
        printf("first whirl mode: %.6g Hz\n", w->freq_hz[0]);
        printf("library memory: %ld blocks, peak %ld bytes, %ld blocks live before the frees\n",
               atomic_load(&c.blocks), atomic_load(&c.peak), atomic_load(&c.live));
    } else {
        char msg[1024];
        hdd_error_format(&err, msg, sizeof msg);
        fprintf(stderr, "own_allocator: %s\n", msg);
    }
    hdd_spindle_job_free(job); /* freed through `mine`, recorded by the job: no context needed */
    hdd_scenario_free(sc);
    printf("after the frees: %ld blocks, %ld bytes live\n", atomic_load(&c.live), atomic_load(&c.bytes));
    return rc == 0 && atomic_load(&c.live) == 0 ? 0 : hdd_status_exit_code(rc ? rc : HDD_ENOMEM);
}
