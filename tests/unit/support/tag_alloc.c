/* tag_alloc.c: the tests' checking allocator (tag_alloc.h). */
#include "tag_alloc.h"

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
