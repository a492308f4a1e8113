/* tag_alloc.c: the tests' checking allocator (tag_alloc.h). */
#include "tag_alloc.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stdint.h>
#include <cmocka.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TAG_MAGIC UINT64_C(0x6864647461673031) /* "hddtag01" */
#define TAG_DEAD UINT64_C(0x6464656164626c6b)

/* 32 bytes: keeps the 16-byte alignment malloc gives */
typedef struct tag_head {
    uint64_t magic;
    uint64_t id;
    uint64_t size;
    uint64_t pad;
} tag_head;

static tag_head *head_of(void *p) { return (tag_head *)((char *)p - sizeof(tag_head)); }

static void check(const tag_alloc *t, void *p, const char *what)
{
    const tag_head *h = head_of(p);
    if (h->magic == TAG_MAGIC && h->id == t->id) return;
    if (h->magic == TAG_MAGIC)
        fprintf(stderr, "tag_alloc: %s of block %p through allocator %u, but allocator %u made it\n", what, p, t->id,
                (unsigned)h->id);
    else if (h->magic == TAG_DEAD)
        fprintf(stderr, "tag_alloc: %s of block %p through allocator %u: the block was freed already\n", what, p,
                t->id);
    else
        fprintf(stderr, "tag_alloc: %s of block %p through allocator %u: no tag allocator made it\n", what, p, t->id);
    abort();
}

static int should_fail(tag_alloc *t)
{
    long n = atomic_load(&t->fail_after);
    if (n <= 0) return 0;
    return atomic_fetch_sub(&t->fail_after, 1) == 1;
}

static void *tag_malloc(size_t size, void *ud)
{
    tag_alloc *t = ud;
    if (should_fail(t) || size > SIZE_MAX - sizeof(tag_head)) return NULL;
    tag_head *h = malloc(sizeof *h + size);
    if (!h) return NULL;
    h->magic = TAG_MAGIC;
    h->id = t->id;
    h->size = size;
    h->pad = 0;
    atomic_fetch_add(&t->nalloc, 1);
    atomic_fetch_add(&t->live, 1);
    atomic_fetch_add(&t->live_bytes, (long)size);
    return h + 1;
}

static void *tag_realloc(void *p, size_t size, void *ud)
{
    tag_alloc *t = ud;
    if (!p) return tag_malloc(size, ud);
    check(t, p, "realloc");
    if (should_fail(t) || size > SIZE_MAX - sizeof(tag_head)) return NULL;
    tag_head *h = head_of(p);
    long old = (long)h->size;
    tag_head *q = realloc(h, sizeof *q + size);
    if (!q) return NULL;
    q->size = size;
    atomic_fetch_add(&t->nrealloc, 1);
    atomic_fetch_add(&t->live_bytes, (long)size - old);
    return q + 1;
}

static void tag_free(void *p, void *ud)
{
    tag_alloc *t = ud;
    if (!p) return;
    check(t, p, "free");
    tag_head *h = head_of(p);
    atomic_fetch_add(&t->nfree, 1);
    atomic_fetch_sub(&t->live, 1);
    atomic_fetch_sub(&t->live_bytes, (long)h->size);
    h->magic = TAG_DEAD;
    free(h);
}

void tag_alloc_init(tag_alloc *t, unsigned id)
{
    t->a.malloc_fn = tag_malloc;
    t->a.realloc_fn = tag_realloc;
    t->a.free_fn = tag_free;
    t->a.ud = t;
    t->id = id;
    atomic_init(&t->nalloc, 0);
    atomic_init(&t->nrealloc, 0);
    atomic_init(&t->nfree, 0);
    atomic_init(&t->live, 0);
    atomic_init(&t->live_bytes, 0);
    atomic_init(&t->fail_after, 0);
}

void tag_alloc_context(tag_alloc *t, hdd_error *err)
{
    if (hdd_error_init(err, &t->a) != HDD_OK) abort(); /* a full table: cannot fail */
}

unsigned tag_alloc_owner(const void *p)
{
    const tag_head *h = (const tag_head *)((const char *)p - sizeof(tag_head));
    return h->magic == TAG_MAGIC ? (unsigned)h->id : 0;
}

void tag_three_init(tag_three *t)
{
    tag_alloc_init(&t->A, 1);
    tag_alloc_init(&t->B, 2);
    tag_alloc_init(&t->C, 3);
    tag_alloc_context(&t->A, &t->ea);
    tag_alloc_context(&t->B, &t->eb);
    tag_alloc_context(&t->C, &t->ec);
}

void tag_assert_live_at(tag_alloc *t, long n, const char *file, int line)
{
    long live = atomic_load(&t->live);
    if (live != n) print_error("allocator %u holds %ld blocks, expected %ld\n", t->id, live, n);
    _assert_int_equal((LargestIntegralType)live, (LargestIntegralType)n, file, line);
}

void tag_three_assert_at(tag_three *t, int with_a, const char *file, int line)
{
    if (with_a) tag_assert_live_at(&t->A, 0, file, line);
    tag_assert_live_at(&t->B, 0, file, line);
    tag_assert_live_at(&t->C, 0, file, line);
    if (with_a) _assert_int_equal((LargestIntegralType)atomic_load(&t->A.live_bytes), 0, file, line);
}

/* the allocators an attempt must leave as it found them: t, ctx and the watched, each once */
#define TAG_NWATCH 5
static int watched(tag_alloc *t, const tag_fail *f, tag_alloc **w)
{
    int n = 0;
    tag_alloc *cand[TAG_NWATCH] = {t, f->ctx, f->watch[0], f->watch[1], f->watch[2]};
    for (int i = 0; i < TAG_NWATCH; i++) {
        int dup = !cand[i];
        for (int j = 0; j < n && !dup; j++) dup = w[j] == cand[i];
        if (!dup) w[n++] = cand[i];
    }
    return n;
}

long tag_alloc_fail_at(tag_alloc *t, tag_fail *f, const char *file, int line)
{
    const char *what = f->what ? f->what : "call";
    tag_alloc *ctx = f->ctx ? f->ctx : t;
    tag_alloc *w[TAG_NWATCH];
    long base[TAG_NWATCH];
    int nw = watched(t, f, w);
    for (int i = 0; i < nw; i++) base[i] = atomic_load(&w[i]->live);
    long max = f->max > 0 ? f->max : 100000;
    f->failed = 0;
    for (long k = 1; k <= max + 1; k++) {
        if (f->setup) f->setup(f->ud);
        hdd_error e;
        tag_alloc_context(ctx, &e);
        atomic_store(&t->fail_after, k);
        int rc = f->call(f->ud, &e);
        const int met = atomic_load(&t->fail_after) == 0; /* the k-th request was made, and failed */
        atomic_store(&t->fail_after, 0);
        if (f->undo) f->undo(f->ud);
        for (int i = 0; i < nw; i++) {
            long live = atomic_load(&w[i]->live);
            if (live != base[i]) {
                print_error("%s, request %ld of allocator %u failing (status %d: %s): allocator %u holds %ld blocks, "
                            "%ld before\n",
                            what, k, t->id, rc, e.msg, w[i]->id, live, base[i]);
                _fail(file, line);
            }
        }
        if (!met) { /* the call made fewer than k requests: the complete run */
            if (rc != 0) {
                print_error("%s, with no request failing: status %d (%s)\n", what, rc, e.msg);
                _fail(file, line);
            }
            if (f->what)
                print_message("%s: %ld requests, %ld of them failing with HDD_ENOMEM, none leaving a block\n", what,
                              k - 1, f->failed);
            return k - 1;
        }
        if (rc == HDD_ENOMEM && e.code == HDD_ENOMEM) {
            f->failed++;
            continue;
        }
        if (rc == 0 && f->may_survive) {
            if (f->what) print_message("%s: went without its request %ld\n", what, k);
            continue;
        }
        print_error("%s, request %ld of allocator %u failing: status %d, context code %d (%s); expected HDD_ENOMEM\n",
                    what, k, t->id, rc, e.code, e.msg);
        _fail(file, line);
    }
    print_error("%s: more than %ld requests\n", what, max);
    _fail(file, line);
    return -1;
}
