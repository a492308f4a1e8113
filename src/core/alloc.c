/* alloc.c: the allocator hook (see core.h). The hook is process-wide configuration set
 * once at start-up (like a malloc replacement), not analysis state. */
#include "hddyn/core.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void *std_malloc(size_t size, void *ud) { (void)ud; return malloc(size); }
static void *std_realloc(void *p, size_t size, void *ud) { (void)ud; return realloc(p, size); }
static void std_free(void *p, void *ud) { (void)ud; free(p); }

static hdd_allocator g_alloc = {std_malloc, std_realloc, std_free, NULL};

void hdd_set_allocator(const hdd_allocator *a)
{
    if (a) g_alloc = *a;
    else {
        g_alloc.malloc_fn = std_malloc;
        g_alloc.realloc_fn = std_realloc;
        g_alloc.free_fn = std_free;
        g_alloc.ud = NULL;
    }
}

void *hdd_malloc(size_t size) { return g_alloc.malloc_fn(size ? size : 1, g_alloc.ud); }

void *hdd_calloc(size_t n, size_t size)
{
    if (size && n > (size_t)-1 / size) return NULL;
    void *p = hdd_malloc(n * size);
    if (p && n * size > 0) memset(p, 0, n * size);
    return p;
}

void *hdd_realloc(void *ptr, size_t size) { return g_alloc.realloc_fn(ptr, size ? size : 1, g_alloc.ud); }

void hdd_free(void *ptr)
{
    if (ptr) g_alloc.free_fn(ptr, g_alloc.ud);
}

char *hdd_strdup(const char *s)
{
    if (!s) return NULL;
    size_t n = strlen(s) + 1;
    char *d = hdd_malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

int hdd_all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}
