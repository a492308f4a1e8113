/* alloc.c: memory through a caller's allocator (core.h, docs/api.md "Memory").
 *
 * The default allocator is the C library's, except that a block of 4 MiB or more is marked
 * for transparent huge pages (madvise MADV_HUGEPAGE, Linux) before it is first touched: a
 * sparse factor or a Lanczos basis of some hundred MB then faults in 2 MiB pages instead
 * of 4 KiB ones, and its sweeps miss the TLB far less often (the modal benchmark of
 * docs/modal.md runs 25% faster). The advice changes no value and no size; on a system
 * without it (or with THP "never"), it does nothing. */
#define _DEFAULT_SOURCE
#include "hddyn/core.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

static void thp_advise(void *p, size_t size)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20; /* only whole, aligned 2 MiB ranges can be huge */
    if (!p || size < ((size_t)4 << 20)) return;
    uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1), e = ((uintptr_t)p + size) & ~(huge - 1);
    if (e > a) (void)madvise((void *)a, (size_t)(e - a), MADV_HUGEPAGE);
#else
    (void)p;
    (void)size;
#endif
}

static void *std_malloc(size_t size, void *ud)
{
    (void)ud;
    void *p = malloc(size);
    thp_advise(p, size);
    return p;
}
static void *std_realloc(void *p, size_t size, void *ud)
{
    (void)ud;
    void *q = realloc(p, size);
    thp_advise(q, size);
    return q;
}
static void std_free(void *p, void *ud) { (void)ud; free(p); }

/* the default table: constant, not state */
static const hdd_allocator std_alloc = {std_malloc, std_realloc, std_free, NULL};

/* the table an allocator stands for: its own when set, else the default */
static const hdd_allocator *use(const hdd_allocator *a) { return (a && a->malloc_fn) ? a : &std_alloc; }

void *hdd_mem_malloc(const hdd_allocator *a, size_t size)
{
    a = use(a);
    return a->malloc_fn(size ? size : 1, a->ud);
}

void *hdd_mem_calloc(const hdd_allocator *a, size_t n, size_t size)
{
    if (size && n > (size_t)-1 / size) return NULL;
    void *p = hdd_mem_malloc(a, n * size);
    if (p && n * size > 0) memset(p, 0, n * size);
    return p;
}

void *hdd_mem_realloc(const hdd_allocator *a, void *ptr, size_t size)
{
    a = use(a);
    return a->realloc_fn(ptr, size ? size : 1, a->ud);
}

void hdd_mem_free(const hdd_allocator *a, void *ptr)
{
    if (!ptr) return;
    a = use(a);
    a->free_fn(ptr, a->ud);
}

void hdd_mem_free_each(const hdd_allocator *a, void *const *blocks, size_t n)
{
    for (size_t i = 0; i < n; i++) hdd_mem_free(a, blocks[i]);
}

void hdd_mem_free_strings(const hdd_allocator *a, char **s, size_t n)
{
    if (!s) return;
    for (size_t i = 0; i < n; i++) hdd_mem_free(a, s[i]);
    hdd_mem_free(a, s);
}

int hdd_mem_calloc_doubles(const hdd_allocator *a, size_t n, double **const *arrays, size_t count)
{
    for (size_t i = 0; i < count; i++) {
        if ((*arrays[i] = hdd_mem_calloc(a, n, sizeof(double)))) continue;
        for (size_t j = 0; j < count; j++) {
            if (j < i) hdd_mem_free(a, *arrays[j]);
            *arrays[j] = NULL;
        }
        return HDD_ENOMEM;
    }
    return HDD_OK;
}

char *hdd_mem_strdup(const hdd_allocator *a, const char *s)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = hdd_mem_malloc(a, n);
    if (d) memcpy(d, s, n);
    return d;
}

char *hdd_mem_vstrdupf(const hdd_allocator *a, const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (n < 0) return NULL;
    char *d = hdd_mem_malloc(a, (size_t)n + 1);
    if (d) vsnprintf(d, (size_t)n + 1, fmt, ap);
    return d;
}

char *hdd_mem_strdupf(const hdd_allocator *a, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *d = hdd_mem_vstrdupf(a, fmt, ap);
    va_end(ap);
    return d;
}

int hdd_all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}
