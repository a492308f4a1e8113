/* tag_alloc.h: a checking allocator for the tests (docs/api.md, "Memory").
 *
 * Every block it makes carries a header with a magic number and the allocator's id; a free or
 * realloc of a block that another allocator made (or that was freed already) prints what it
 * found and aborts, so that a wrong pairing of allocator and block fails the test instead of
 * passing silently under the default allocator. It counts calls and live blocks (atomically:
 * the library may call it from several threads), so a test can show that an allocator was
 * used and that every block it made came back. */
#ifndef HDD_TEST_TAG_ALLOC_H
#define HDD_TEST_TAG_ALLOC_H

#include <stdatomic.h>
#include <stddef.h>

#include "hddyn/core.h"

typedef struct tag_alloc {
    hdd_allocator a; /* give &t.a to hdd_error_init */
    unsigned id;
    atomic_long nalloc;    /* blocks made (malloc, and realloc of NULL) */
    atomic_long nrealloc;  /* reallocs of a live block */
    atomic_long nfree;     /* blocks freed */
    atomic_long live;      /* blocks made and not freed */
    atomic_long live_bytes;
    atomic_long fail_after; /* > 0: the n-th next block request fails (NULL); 0: never */
} tag_alloc;

/* Sets t up as allocator number id (nonzero; each allocator of a test its own). */
void tag_alloc_init(tag_alloc *t, unsigned id);

/* A context (hdd_error) whose memory comes from t. */
void tag_alloc_context(tag_alloc *t, hdd_error *err);

/* The id of the tag_alloc that made the live block p, 0 if p carries no live tag (made by the
 * C library, or freed). Reads the header before p: only for blocks of some tag_alloc. */
unsigned tag_alloc_owner(const void *p);

/* ---- three allocators and their contexts: the fixture of the test_alloc_* tests ----
 * An object is created under A, used by calls whose contexts carry B and C, and freed: after
 * each later call B and C hold nothing (their temporaries came back), after the free A holds
 * nothing. */
typedef struct tag_three {
    tag_alloc A, B, C;    /* ids 1, 2, 3 */
    hdd_error ea, eb, ec; /* a context of each */
} tag_three;

void tag_three_init(tag_three *t);

/* The checks, as cmocka assertions reported at the caller's line: n live blocks in an
 * allocator; B and C hold nothing; none of A, B and C holds anything. */
#define tag_assert_live(t, n) tag_assert_live_at((t), (n), __FILE__, __LINE__)
#define tag_three_assert_bc_empty(t) tag_three_assert_at((t), 0, __FILE__, __LINE__)
#define tag_three_assert_empty(t) tag_three_assert_at((t), 1, __FILE__, __LINE__)
void tag_assert_live_at(tag_alloc *t, long n, const char *file, int line);
void tag_three_assert_at(tag_three *t, int with_a, const char *file, int line);

/* ---- failure injection: every block request of a call failing in turn ----
 * For k = 1, 2, ...: setup(ud) (no failure armed), then the k-th next request of allocator t is
 * made to fail and call(ud, err) runs with a fresh context err of allocator ctx, then undo(ud)
 * (disarmed). After each attempt t, ctx and the watched allocators must hold exactly what they
 * held before the first; a status other than 0 must be HDD_ENOMEM, in the status and in
 * err->code; a call that met its failing request must fail (unless may_survive). It ends at the
 * first k whose request the call never made: that run must succeed, and k - 1, the number of
 * requests (malloc and realloc) of the complete call, is returned. Every check is a cmocka
 * assertion reported at the caller's line, with a message naming `what` and k. */
typedef struct tag_fail {
    int (*call)(void *ud, hdd_error *err); /* the call under test; its status */
    void (*undo)(void *ud);                /* frees what call made, after every attempt; NULL: none */
    void (*setup)(void *ud);               /* before every attempt; NULL: none */
    void *ud;
    tag_alloc *ctx;      /* the allocator of call's context; NULL: t */
    tag_alloc *watch[3]; /* more allocators that must be back where they were (NULL: unused) */
    int may_survive;     /* 1: a failing request may be one the call does without (status 0) */
    const char *what;    /* names the call in messages; NULL: quiet */
    long max;            /* more requests than this fail the test; 0: 100000 */
    long failed;         /* out: how many attempts failed (HDD_ENOMEM) */
} tag_fail;

long tag_alloc_fail_at(tag_alloc *t, tag_fail *f, const char *file, int line);

/* the common case: call fails at each request of t (its context's allocator), undo frees */
#define tag_alloc_fail_each(t, call_fn, undo_fn, arg) \
    tag_alloc_fail_at((t), &(tag_fail){.call = (call_fn), .undo = (undo_fn), .ud = (arg)}, __FILE__, __LINE__)
/* the general case: spec a tag_fail * (its `failed` is filled in) */
#define tag_alloc_fail_each_with(t, spec) tag_alloc_fail_at((t), (spec), __FILE__, __LINE__)

#endif
