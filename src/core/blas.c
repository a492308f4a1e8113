/* blas.c: which BLAS the process runs with (see core.h, hdd_blas_describe).
 *
 * hddyn links the reference names (libblas.so.3, liblapack.so.3); on Debian these resolve
 * through update-alternatives to whichever implementation is installed and selected
 * (reference BLAS, OpenBLAS serial/pthread, BLIS, ...). The FE solver's speed depends on it
 * by a factor of two or more, so results that carry timings say which one was used. The
 * library that provides the BLAS (cblas_dgemm) is found with dladdr; OpenBLAS also describes
 * its build and the kernel it chose for this CPU. */
#define _GNU_SOURCE
#include "hddyn/core.h"

#include <cblas.h>
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef char *(*openblas_str_fn)(void);

void hdd_blas_describe(char *buf, size_t len)
{
    if (!buf || len == 0) return;
    Dl_info info;
    memset(&info, 0, sizeof info);
    /* cblas_dgemm: every libblas.so.3 of Debian's alternatives provides the CBLAS names beside
     * the Fortran ones. The function pointer is converted through a union: ISO C has no object
     * <-> function pointer conversion, POSIX dladdr takes the address as void * */
    union {
        void (*fn)(void);
        void *obj;
    } addr;
    addr.fn = (void (*)(void))cblas_dgemm;
    const char *path = dladdr(addr.obj, &info) && info.dli_fname ? info.dli_fname : "unknown library";
    /* the loader names the library by the path it opened (libblas.so.3, an alternatives
     * symlink); its target names the implementation */
    char real[PATH_MAX];
    if (path[0] == '/' && realpath(path, real)) path = real;
    union {
        void *obj;
        openblas_str_fn fn;
    } cfg, core;
    cfg.obj = dlsym(RTLD_DEFAULT, "openblas_get_config");
    core.obj = dlsym(RTLD_DEFAULT, "openblas_get_corename");
    if (cfg.obj) {
        const char *c = cfg.fn();
        const char *k = core.obj ? core.fn() : NULL;
        snprintf(buf, len, "%s%s%s (%s)", c ? c : "OpenBLAS", k ? ", kernel " : "", k ? k : "", path);
    } else {
        snprintf(buf, len, "%s", path);
    }
}

/* openblas_get_parallel(): 0 sequential build, 1 pthreads, 2 OpenMP; -1 not OpenBLAS */
static int openblas_parallel(void)
{
    union {
        void *obj;
        int (*fn)(void);
    } par;
    par.obj = dlsym(RTLD_DEFAULT, "openblas_get_parallel");
    return par.obj ? par.fn() : -1;
}

int hdd_blas_set_threads(int n)
{
    if (n < 1) n = 1;
    /* only the pthread build: in the OpenMP build openblas_set_num_threads is
     * omp_set_num_threads, which would also shrink hddyn's own OpenMP default */
    if (openblas_parallel() != 1) return 0;
    union {
        void *obj;
        void (*fn)(int);
    } set;
    set.obj = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (!set.obj) return 0;
    set.fn(n);
    return 1;
}

int hdd_blas_openmp(void)
{
    return openblas_parallel() == 2;
}

int hdd_blas_thread_safe(void)
{
    /* openblas_get_parallel: 0 sequential build, 1 pthreads, 2 OpenMP. Debian's sequential
     * build (libopenblas0-serial) has no locks: concurrent calls share its buffers, and a
     * 2-thread sweep on it returned NaN (docs/modal.md). The threaded builds lock. Reference
     * BLAS/LAPACK keep no state between calls. */
    return openblas_parallel() != 0;
}
