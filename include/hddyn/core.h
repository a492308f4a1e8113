/* core.h: status codes, error context and small shared helpers of libhddyn.
 *
 * Every function that can fail returns an int status: 0 (HDD_OK) on success, a negative
 * HDD_E* code on failure. Detail goes into an hdd_error the caller owns (never a global):
 * the file and line the fault was found at, and a message. The library never prints and
 * never exits; the CLI maps codes to exit status with hdd_status_exit_code().
 */
#ifndef HDDYN_CORE_H
#define HDDYN_CORE_H

#include <signal.h>
#include <stdarg.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The cancel flag every long analysis polls (docs/api.md): a caller-owned
 * `volatile hdd_cancel_flag`, passed as `const volatile hdd_cancel_flag *` (NULL: never
 * cancelled); nonzero stops the analysis with HDD_EINTR, writing nothing. sig_atomic_t, so
 * that a signal handler may set it. */
typedef sig_atomic_t hdd_cancel_flag;

#define HDD_VERSION_STRING "0.1.0"

/* X-macro list: name, value, description, exit code class (2 bad input, 1 analysis). */
#define HDD_STATUS_LIST(X)                                                          \
    X(HDD_OK, 0, "success", 0)                                                      \
    X(HDD_EINVAL, -1, "invalid argument", 2)                                        \
    X(HDD_ENOMEM, -2, "out of memory", 1)                                           \
    X(HDD_EIO, -3, "input/output error", 1)                                         \
    X(HDD_EPARSE, -4, "bad input", 2)                                               \
    X(HDD_ESINGULAR, -5, "singular matrix", 1)                                      \
    X(HDD_ENOCONV, -6, "no convergence", 1)                                         \
    X(HDD_ENUMERIC, -7, "numerical fault (NaN or Inf)", 1)                          \
    X(HDD_ELAPACK, -8, "LAPACK failure", 1)                                         \
    X(HDD_EINTR, -9, "interrupted", 1)                                              \
    X(HDD_ELIMIT, -10, "size limit exceeded", 2)                                    \
    X(HDD_EUSAGE, -11, "bad usage", 2)                                              \
    X(HDD_ESOLVER, -12, "solver failure", 1)                                        \
    X(HDD_EUNSTABLE, -13, "unstable", 1)

#define HDD_STATUS_ENUM_(name, value, text, exitc) name = value,
typedef enum hdd_status { HDD_STATUS_LIST(HDD_STATUS_ENUM_) } hdd_status;
#undef HDD_STATUS_ENUM_

/* Name of a status code ("bad input"); never NULL. */
const char *hdd_strerror(int code);

/* Process exit code for a status: 0 ok, 2 bad usage or input, 1 analysis failure. */
int hdd_status_exit_code(int code);

#define HDD_ERROR_FILE_MAX 4096 /* PATH_MAX: a path is kept whole */
#define HDD_ERROR_MSG_MAX 1024

/* A table of memory functions with a user pointer, as Lua's lua_Alloc: the caller's arena,
 * a counting or checking allocator. All three functions are set, or none: an all-zero table
 * (hdd_allocator a = {0}) is the library's default, the C library's malloc/realloc/free with
 * transparent-huge-page advice for blocks of 4 MiB or more. realloc_fn(NULL, n) must act as
 * malloc_fn(n); sizes are never 0. The functions may be called from several threads at once
 * when an analysis runs in parallel (a sweep or stability map with threads > 1). */
typedef struct hdd_allocator {
    void *(*malloc_fn)(size_t size, void *ud);
    void *(*realloc_fn)(void *ptr, size_t size, void *ud);
    void (*free_fn)(void *ptr, void *ud);
    void *ud;
} hdd_allocator;

/* The call context the caller creates and passes to every function that can fail (as Lua's
 * lua_State and SUNDIALS's SUNContext): the library records the first error in it (code;
 * file[0] == '\0' when the fault has no file; line 0 when it has no line; message) and takes
 * the memory of the call from its allocator. An object remembers the allocator of the
 * context it was created with, allocates its members from it and is freed through it, so
 * that its _free needs no context (docs/api.md, "Memory"). */
typedef struct hdd_error {
    int code;
    char file[HDD_ERROR_FILE_MAX];
    long line;
    char msg[HDD_ERROR_MSG_MAX];
    hdd_allocator alloc; /* set by hdd_error_init; all zero: the default allocator */
} hdd_error;

/* Makes err (not NULL) a new context without an error, with allocator a (copied; NULL: the
 * default). HDD_EINVAL, recorded in err (which then has the default allocator), when a sets
 * some of its three functions but not all. */
int hdd_error_init(hdd_error *err, const hdd_allocator *a);

/* Resets err (may be NULL) to a new context with the default allocator, as
 * hdd_error_init(err, NULL). */
void hdd_error_clear(hdd_error *err);

/* Forgets the error err holds (may be NULL), keeping its allocator: for a caller that
 * handled the error and goes on with the same context. */
void hdd_error_dismiss(hdd_error *err);

/* The allocator of err; the default's (an all-zero table) for err == NULL. Never NULL. */
const hdd_allocator *hdd_error_allocator(const hdd_error *err);

/* Records code, file (may be NULL), line and a printf-style message in err (may be NULL).
 * Returns code, so that `return hdd_error_set(...)` reads naturally. The first error
 * recorded wins: a set on an err that already holds an error is ignored. */
int hdd_error_set(hdd_error *err, int code, const char *file, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory"): the library's one message for a
 * failed allocation. Returns HDD_ENOMEM. */
int hdd_error_nomem(hdd_error *err);

/* Formats err as "file:line: message" (or "file: message", or "message") into buf. A message
 * that already starts with its source (source "--set", message "--set bearing.k: ...") is
 * written alone, so the source never appears twice. */
void hdd_error_format(const hdd_error *err, char *buf, size_t len);

/* Memory through allocator a (NULL or an all-zero table: the default). A block is freed,
 * and grown, through the allocator that made it. hdd_mem_malloc and hdd_mem_calloc of 0
 * bytes return a unique block; hdd_mem_calloc checks n * size for overflow (NULL). */
void *hdd_mem_malloc(const hdd_allocator *a, size_t size);
void *hdd_mem_calloc(const hdd_allocator *a, size_t n, size_t size);
void *hdd_mem_realloc(const hdd_allocator *a, void *ptr, size_t size);
void hdd_mem_free(const hdd_allocator *a, void *ptr);
/* Frees the n blocks (NULL entries allowed) through a: a function's temporaries in one call.
 * HDD_MEM_FREE_ALL(a, p, q, ...) lists them in place (C only: a compound literal). */
void hdd_mem_free_each(const hdd_allocator *a, void *const *blocks, size_t n);
#define HDD_MEM_FREE_ALL(a, ...)                                                                   \
    hdd_mem_free_each((a), (void *const[]){__VA_ARGS__}, sizeof((void *const[]){__VA_ARGS__}) / sizeof(void *))
/* Frees the n strings of the array s (NULL entries allowed) and the array itself, through a: an
 * object's list of names, notes or warnings. */
void hdd_mem_free_strings(const hdd_allocator *a, char **s, size_t n);
/* The counterpart of hdd_mem_free_each for the members of an object that have one length:
 * makes each of the count arrays *arrays[i] of n zeroed doubles through a, all or none.
 * Returns HDD_OK, or HDD_ENOMEM when one of them cannot be made: then the ones made are freed
 * again and every *arrays[i] is NULL (the caller sets its message, e.g. hdd_error_nomem).
 * HDD_MEM_CALLOC_DOUBLES(a, n, &p->x, &p->y, ...) lists them in place (C only). */
int hdd_mem_calloc_doubles(const hdd_allocator *a, size_t n, double **const *arrays, size_t count);
#define HDD_MEM_CALLOC_DOUBLES(a, n, ...)                                                                              \
    hdd_mem_calloc_doubles((a), (n), (double **const[]){__VA_ARGS__},                                                  \
                           sizeof((double **const[]){__VA_ARGS__}) / sizeof(double **))
char *hdd_mem_strdup(const hdd_allocator *a, const char *s);
/* A formatted string of any length from a (free it through a), or NULL when out of memory:
 * for text that no fixed buffer may cut. */
char *hdd_mem_strdupf(const hdd_allocator *a, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* hdd_mem_strdupf with a va_list (ap is consumed) */
char *hdd_mem_vstrdupf(const hdd_allocator *a, const char *fmt, va_list ap);

/* Writes into buf (at most len bytes, always terminated) which BLAS implementation this
 * process runs with: the file that provides cblas_dgemm (symlinks resolved, e.g. Debian's
 * alternatives) and, for OpenBLAS, its build configuration and the kernel chosen for this CPU. */
void hdd_blas_describe(char *buf, size_t len);

/* Asks OpenBLAS's pthread build to use n threads in every later call; 1 if it did, 0 for any
 * other BLAS (reference, sequential: nothing to do; OpenBLAS's OpenMP build follows OpenMP's
 * thread count and is left alone, see hdd_blas_openmp). It
 * changes the whole process's BLAS, so only an application calls it, once at start-up: the
 * CLI asks for 1 thread (hddyn parallelises sweeps itself, and the FE solves are faster on
 * one BLAS thread; docs/modal.md) unless OPENBLAS_NUM_THREADS says otherwise. */
int hdd_blas_set_threads(int n);

/* 1 if several threads may call the BLAS/LAPACK at once; 0 for OpenBLAS's sequential build
 * (openblas_get_parallel() == 0), which has no locks. Sweeps and stability maps run on one
 * thread when it returns 0 (hdd_sweep_run, hdd_stability_bifurcation). */
int hdd_blas_thread_safe(void);

/* 1 if the BLAS runs its threads through OpenMP (OpenBLAS's OpenMP build). Its threaded
 * kernels wait for every member of the team they ask for, so they must not run where OpenMP
 * may give fewer (dynamic adjustment): the sparse eigensolver then leaves it off. */
int hdd_blas_openmp(void);

/* 1 if every one of the n values is finite. */
int hdd_all_finite(const double *v, size_t n);

#ifdef __cplusplus
}
#endif
#endif
