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

#endif
