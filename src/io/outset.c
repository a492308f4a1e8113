/* outset.c: atomic output files (see io.h). Each file is created as DIR/.NAME.tmp.PID.N with
 * O_EXCL, and hdd_outset_commit() fsyncs and renames all of them into place, then fsyncs the
 * directory. Until then, earlier results in DIR stay as they were; if the run fails,
 * hdd_outset_free() removes the temporaries (and DIR itself if this outset created it and it
 * is empty). */
#include "hddyn/io.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

typedef struct ofile {
    char *name;     /* final path */
    char *tmp;      /* temporary path */
    FILE *f;        /* NULL for files written by others (hdd_outset_path) */
} ofile;

struct hdd_outset {
    hdd_allocator alloc; /* the creating context's: the struct and every block it holds */
    char *dir;
    int created;    /* 1 if this outset made DIR */
    int dir_ready;
    ofile *files;
    size_t n, cap;
    unsigned counter;
    int committed;
    char prefix[256];   /* prepended to every name: "ch4/" */
    char **made;        /* subdirectories created here, in creation order */
    size_t nmade;
};

void hdd_outset_set_prefix(hdd_outset *os, const char *prefix)
{
    snprintf(os->prefix, sizeof os->prefix, "%s", prefix ? prefix : "");
}

/* Creates the subdirectories of relative path `rel` (up to its last '/') under DIR. */
static int ensure_subdirs(hdd_outset *os, const char *rel, hdd_error *err)
{
    const char *last = strrchr(rel, '/');
    if (!last) return HDD_OK;
    size_t dl = strlen(os->dir);
    for (const char *p = strchr(rel, '/'); p && p <= last; p = strchr(p + 1, '/')) {
        size_t n = dl + 1 + (size_t)(p - rel);
        char *path = hdd_mem_malloc(&os->alloc, n + 1);
        if (!path) return hdd_error_nomem(err);
        snprintf(path, n + 1, "%s/%.*s", os->dir, (int)(p - rel), rel);
        if (mkdir(path, 0777) == 0) {
            char **nm = hdd_mem_realloc(&os->alloc, os->made, (os->nmade + 1) * sizeof(char *));
            if (!nm) {
                rmdir(path);
                hdd_mem_free(&os->alloc, path);
                return hdd_error_nomem(err);
            }
            os->made = nm;
            os->made[os->nmade++] = path;
        } else if (errno != EEXIST) {
            int e = errno;
            hdd_error_set(err, HDD_EIO, path, 0, "cannot create directory: %s", strerror(e));
            hdd_mem_free(&os->alloc, path);
            return HDD_EIO;
        } else {
            hdd_mem_free(&os->alloc, path);
        }
    }
    return HDD_OK;
}

/* Bad usage, found before any analysis runs: DIR exists but files cannot be made in it, or
 * DIR does not exist and its first missing component cannot be made (no such parent, a
 * read-only file system, no permission, /proc). The missing component is made and removed
 * again at once, which is the only test that holds for every file system and for root. */
static int probe_creatable(char *dir, hdd_error *err)
{
    struct stat st;
    if (stat(dir, &st) == 0) {
        if (access(dir, W_OK | X_OK) == 0) return HDD_OK;
        int e = errno;
        /* ENOENT: the directory went away between the two calls, which is what another
         * process's probe of the same new directory does (every MPI rank of a sweep probes
         * --out): it is probed as a missing one below */
        if (e != ENOENT)
            return hdd_error_set(err, HDD_EUSAGE, dir, 0, "the output directory is not writable: %s", strerror(e));
    }
    /* the deepest existing ancestor ends at `cut`; the component after it is missing */
    size_t len = strlen(dir), cut = 0;
    for (size_t i = 1; i < len; i++) {
        if (dir[i] != '/') continue;
        dir[i] = '\0';
        int there = stat(dir, &st) == 0;
        dir[i] = '/';
        if (!there) break;
        cut = i;
    }
    size_t end = cut + 1;
    while (end < len && dir[end] != '/') end++;
    char c = dir[end];
    dir[end] = '\0';
    int rc = HDD_OK;
    if (mkdir(dir, 0777) == 0) {
        rmdir(dir);
    } else if (errno != EEXIST) {
        int e = errno;
        char where[HDD_ERROR_FILE_MAX];
        snprintf(where, sizeof where, "%s", dir);
        dir[end] = c;
        return hdd_error_set(err, HDD_EUSAGE, dir, 0, "cannot create the output directory: %s: %s", where,
                             strerror(e));
    }
    dir[end] = c;
    return rc;
}

int hdd_outset_create(const char *dir, hdd_outset **out, hdd_error *err)
{
    *out = NULL;
    if (!dir || !dir[0]) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "empty output directory name");
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_outset *os = hdd_mem_calloc(a, 1, sizeof *os);
    if (!os) return hdd_error_nomem(err);
    os->alloc = *a;
    os->dir = hdd_mem_strdup(a, dir);
    if (!os->dir) {
        hdd_mem_free(a, os);
        return hdd_error_nomem(err);
    }
    struct stat st;
    if (stat(dir, &st) == 0 && !S_ISDIR(st.st_mode)) {
        hdd_outset_free(os);
        return hdd_error_set(err, HDD_EUSAGE, dir, 0, "output path exists and is not a directory");
    }
    /* a parent that is a file: bad usage, found now rather than after the analysis */
    for (char *p = os->dir + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        int notdir = stat(os->dir, &st) == 0 && !S_ISDIR(st.st_mode);
        *p = '/';
        if (notdir) {
            char parent[HDD_ERROR_FILE_MAX];
            snprintf(parent, sizeof parent, "%.*s", (int)(p - os->dir), os->dir);
            hdd_outset_free(os);
            return hdd_error_set(err, HDD_EUSAGE, dir, 0, "cannot create the output directory: %s is not a directory",
                                 parent);
        }
    }
    int rc = probe_creatable(os->dir, err);
    if (rc != HDD_OK) {
        hdd_outset_free(os);
        return rc;
    }
    *out = os;
    return HDD_OK;
}

const char *hdd_outset_dir(const hdd_outset *os) { return os->dir; }

/* mkdir -p, remembering whether the leaf was created here */
static int ensure_dir(hdd_outset *os, hdd_error *err)
{
    if (os->dir_ready) return HDD_OK;
    int created = 0, rc = hdd_io_mkdir_p(os->dir, &created, err);
    if (rc) return rc;
    if (created) os->created = 1;
    os->dir_ready = 1;
    return HDD_OK;
}

static int add_file(hdd_outset *os, const char *leaf, int open_stream, hdd_error *err)
{
    char name[512];
    snprintf(name, sizeof name, "%s%s", os->prefix, leaf);
    if (!leaf[0] || strstr(name, "..") || name[0] == '/' || name[strlen(name) - 1] == '/')
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: bad output file name '%s'", name);
    size_t dlen = strlen(os->dir);
    for (size_t i = 0; i < os->n; i++)
        if (strcmp(os->files[i].name + dlen + 1, name) == 0)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: output file '%s' opened twice", name);
    int rc = ensure_dir(os, err);
    if (rc) return rc;
    rc = ensure_subdirs(os, name, err);
    if (rc) return rc;
    if (os->n == os->cap) {
        size_t nc = os->cap ? 2 * os->cap : 8;
        ofile *nf = hdd_mem_realloc(&os->alloc, os->files, nc * sizeof *nf);
        if (!nf) return hdd_error_nomem(err);
        os->files = nf;
        os->cap = nc;
    }
    size_t dl = strlen(os->dir), nl = strlen(name);
    ofile of = {0};
    of.name = hdd_mem_malloc(&os->alloc, dl + nl + 2);
    of.tmp = hdd_mem_malloc(&os->alloc, dl + nl + 64);
    if (!of.name || !of.tmp) {
        hdd_mem_free(&os->alloc, of.name);
        hdd_mem_free(&os->alloc, of.tmp);
        return hdd_error_nomem(err);
    }
    snprintf(of.name, dl + nl + 2, "%s/%s", os->dir, name);
    {
        const char *slash = strrchr(name, '/');
        int sub = slash ? (int)(slash - name + 1) : 0;
        snprintf(of.tmp, dl + nl + 64, "%s/%.*s.%s.tmp.%ld.%u", os->dir, sub, name, name + sub, (long)getpid(),
                 os->counter++);
    }
    int fd = open(of.tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        hdd_mem_free(&os->alloc, of.name);
        hdd_mem_free(&os->alloc, of.tmp);
        return hdd_error_set(err, HDD_EIO, os->dir, 0, "cannot create a file for %s: %s", name, strerror(e));
    }
    if (open_stream) {
        of.f = fdopen(fd, "w");
        if (!of.f) {
            close(fd);
            unlink(of.tmp);
            hdd_mem_free(&os->alloc, of.name);
            hdd_mem_free(&os->alloc, of.tmp);
            return hdd_error_set(err, HDD_EIO, os->dir, 0, "cannot open a stream for %s", name);
        }
    } else {
        close(fd);
    }
    os->files[os->n++] = of;
    return HDD_OK;
}

int hdd_outset_fopen(hdd_outset *os, const char *name, FILE **f, hdd_error *err)
{
    *f = NULL;
    int rc = add_file(os, name, 1, err);
    if (rc) return rc;
    *f = os->files[os->n - 1].f;
    return HDD_OK;
}

int hdd_outset_path(hdd_outset *os, const char *name, const char **tmp_path, hdd_error *err)
{
    *tmp_path = NULL;
    int rc = add_file(os, name, 0, err);
    if (rc) return rc;
    *tmp_path = os->files[os->n - 1].tmp;
    return HDD_OK;
}

static int sync_path(const char *path)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

/* Removes temporaries ".NAME.tmp.PID.N" that a killed run (SIGKILL, power loss) left in DIR:
 * those of processes that no longer exist. They are hidden and never read as results; this
 * only keeps them from piling up. */
static void remove_stale(const hdd_allocator *a, const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *de;
    size_t dl = strlen(dir);
    while ((de = readdir(d)) != NULL) {
        const char *n = de->d_name;
        if (n[0] != '.') continue;
        const char *t = strstr(n, ".tmp.");
        if (!t) continue;
        const char *p = t + 5;
        char *end;
        errno = 0;
        long pid = strtol(p, &end, 10);
        if (errno || end == p || *end != '.' || pid <= 0) continue;
        p = end + 1;
        if (*p < '0' || *p > '9') continue;
        strtoul(p, &end, 10);
        if (*end != '\0') continue;
        if (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
        size_t len = dl + strlen(n) + 2;
        char *path = hdd_mem_malloc(a, len);
        if (!path) break;
        snprintf(path, len, "%s/%s", dir, n);
        unlink(path);
        hdd_mem_free(a, path);
    }
    closedir(d);
}

int hdd_outset_commit(hdd_outset *os, hdd_error *err)
{
    /* First make every file durable and check it; rename only if all are good. */
    for (size_t i = 0; i < os->n; i++) {
        ofile *of = &os->files[i];
        if (of->f) {
            int bad = fflush(of->f) != 0 || ferror(of->f);
            if (!bad) bad = fsync(fileno(of->f)) != 0;
            int cl = fclose(of->f);
            of->f = NULL;
            if (bad || cl != 0) return hdd_error_set(err, HDD_EIO, of->name, 0, "write failed (disk full?)");
        } else {
            struct stat st;
            if (stat(of->tmp, &st) != 0) return hdd_error_set(err, HDD_EIO, of->name, 0, "was not written");
            if (sync_path(of->tmp) != 0) return hdd_error_set(err, HDD_EIO, of->name, 0, "cannot sync");
        }
    }
    for (size_t i = 0; i < os->n; i++) {
        ofile *of = &os->files[i];
        if (rename(of->tmp, of->name) != 0) {
            int e = errno;
            return hdd_error_set(err, HDD_EIO, of->name, 0, "cannot rename into place: %s", strerror(e));
        }
        hdd_mem_free(&os->alloc, of->tmp);
        of->tmp = NULL;
    }
    if (os->dir_ready) sync_path(os->dir);
    os->committed = 1;
    if (os->dir_ready) remove_stale(&os->alloc, os->dir);
    return HDD_OK;
}

void hdd_outset_free(hdd_outset *os)
{
    if (!os) return;
    for (size_t i = 0; i < os->n; i++) {
        ofile *of = &os->files[i];
        if (of->f) fclose(of->f);
        if (of->tmp) {
            unlink(of->tmp);
            hdd_mem_free(&os->alloc, of->tmp);
        }
        hdd_mem_free(&os->alloc, of->name);
    }
    if (!os->committed)
        for (size_t i = os->nmade; i-- > 0;) rmdir(os->made[i]); /* only succeeds if empty */
    hdd_mem_free_strings(&os->alloc, os->made, os->nmade);
    if (!os->committed && os->created) rmdir(os->dir); /* only succeeds if empty */
    hdd_mem_free(&os->alloc, os->files);
    hdd_mem_free(&os->alloc, os->dir);
    const hdd_allocator a = os->alloc;
    hdd_mem_free(&a, os);
}

int hdd_write_atomic(const char *path, int (*write_fn)(FILE *f, void *ud), void *ud, hdd_error *err)
{
    const hdd_allocator *a = hdd_error_allocator(err);
    size_t len = strlen(path);
    char *tmp = hdd_mem_malloc(a, len + 64);
    if (!tmp) return hdd_error_nomem(err);
    snprintf(tmp, len + 64, "%s.tmp.%ld", path, (long)getpid());
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        hdd_mem_free(a, tmp);
        return hdd_error_set(err, HDD_EIO, path, 0, "cannot create: %s", strerror(e));
    }
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        unlink(tmp);
        hdd_mem_free(a, tmp);
        return hdd_error_set(err, HDD_EIO, path, 0, "cannot open stream");
    }
    int rc = write_fn(f, ud);
    int bad = rc != 0 || fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0;
    if (fclose(f) != 0) bad = 1;
    if (bad || rename(tmp, path) != 0) {
        unlink(tmp);
        hdd_mem_free(a, tmp);
        if (rc < 0) return rc;
        return hdd_error_set(err, HDD_EIO, path, 0, "write failed");
    }
    hdd_mem_free(a, tmp);
    return HDD_OK;
}
