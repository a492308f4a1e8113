/* journal.c: the append-only, checksummed journal of finished sweep points (see sweep.h).
 *
 * Layout (native byte order; a journal is a local file of one machine):
 *   header  magic "HDDSWJ01" | fingerprint u64 | nmetrics u64 | FNV-1a of the 24 bytes before
 *   record  index u64 | status i64 | metrics f64[nmetrics] | FNV-1a of the bytes before
 * Records have a fixed size, so a torn tail is recognised by its length or its checksum. A
 * record goes out in one write(2) under a mutex; fdatasync batches records (sync_interval). */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hddyn/sweep.h"

#define JMAGIC "HDDSWJ01"
#define JHEADER 32u
#define JPREFIX "journal."

uint64_t hdd_sweep_hash(const void *data, size_t n, uint64_t h)
{
    const unsigned char *b = data;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

struct hdd_sweep_journal {
    int fd;
    char *path;
    size_t nmetrics, recsize;
    unsigned char *buf;
    pthread_mutex_t mu;
    int mu_ok;
    double sync_interval, last_sync;
    int dirty;
    int failed; /* first error code */
    char failmsg[256];
    hdd_allocator alloc; /* the opening context's: path, buf and the journal itself */
};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static size_t record_size(size_t nmetrics)
{
    return 24 + 8 * nmetrics;
}

static void make_header(unsigned char h[JHEADER], uint64_t fp, size_t nmetrics)
{
    uint64_t nm = (uint64_t)nmetrics;
    memcpy(h, JMAGIC, 8);
    memcpy(h + 8, &fp, 8);
    memcpy(h + 16, &nm, 8);
    uint64_t c = hdd_sweep_hash(h, 24, HDD_SWEEP_HASH_INIT);
    memcpy(h + 24, &c, 8);
}

static int write_all(int fd, const void *buf, size_t n)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *buf, size_t n)
{
    char *p = buf;
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, p + got, n - got);
        if (r < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (r == 0) break;
        got += (size_t)r;
    }
    return (int)(got == n);
}

/* A record is valid when its checksum matches. */
static int record_ok(const unsigned char *rec, size_t recsize)
{
    uint64_t c;
    memcpy(&c, rec + recsize - 8, 8);
    return c == hdd_sweep_hash(rec, recsize - 8, HDD_SWEEP_HASH_INIT);
}

/* Reads the header of an open journal. 1 ok, 0 empty file, HDD_EPARSE for another sweep. */
static int check_header(int fd, const char *path, uint64_t fp, size_t nmetrics, hdd_error *err)
{
    unsigned char h[JHEADER], want[JHEADER];
    int r = read_all(fd, h, JHEADER);
    if (r < 0) return hdd_error_set(err, HDD_EIO, path, 0, "cannot read: %s", strerror(errno));
    if (r == 0) return 0; /* empty, or a header cut short by a kill during the first write */
    make_header(want, fp, nmetrics);
    uint64_t c;
    memcpy(&c, h + 24, 8);
    if (memcmp(h, JMAGIC, 8) != 0 || c != hdd_sweep_hash(h, 24, HDD_SWEEP_HASH_INIT))
        return hdd_error_set(err, HDD_EPARSE, path, 0, "not a sweep journal (bad header)");
    if (memcmp(h, want, JHEADER) != 0)
        return hdd_error_set(err, HDD_EPARSE, path, 0, "this journal belongs to a different sweep");
    return 1;
}

/* Scans records from the current position; calls fn for each valid one; returns the number
 * of valid records before the first invalid or short one. */
static long scan_records(int fd, size_t recsize, unsigned char *buf, void (*fn)(const unsigned char *rec, void *ud),
                         void *ud, int *io_error)
{
    long n = 0;
    *io_error = 0;
    for (;;) {
        int r = read_all(fd, buf, recsize);
        if (r < 0) {
            *io_error = errno ? errno : EIO;
            return n;
        }
        if (r == 0 || !record_ok(buf, recsize)) return n;
        if (fn) fn(buf, ud);
        n++;
    }
}

int hdd_sweep_journal_open(const char *dir, const char *tag, uint64_t fingerprint, size_t nmetrics, int fresh,
                           double sync_interval, hdd_sweep_journal **out, hdd_error *err)
{
    *out = NULL;
    hdd_sweep_journal *j = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *j);
    if (!j) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "journal: out of memory");
    j->alloc = *hdd_error_allocator(err);
    j->fd = -1;
    j->nmetrics = nmetrics;
    j->recsize = record_size(nmetrics);
    j->sync_interval = sync_interval;
    size_t lp = strlen(dir) + strlen(JPREFIX) + strlen(tag) + 2;
    j->path = hdd_mem_malloc(&j->alloc, lp);
    j->buf = hdd_mem_malloc(&j->alloc, j->recsize);
    int rc = HDD_OK;
    if (!j->path || !j->buf) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "journal: out of memory");
        goto fail;
    }
    snprintf(j->path, lp, "%s/%s%s", dir, JPREFIX, tag);
    if (pthread_mutex_init(&j->mu, NULL) != 0) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "journal: cannot create a mutex");
        goto fail;
    }
    j->mu_ok = 1;
    j->fd = open(j->path, O_RDWR | O_CREAT | (fresh ? O_TRUNC : 0), 0644);
    if (j->fd < 0) {
        rc = hdd_error_set(err, HDD_EIO, j->path, 0, "cannot open the journal: %s", strerror(errno));
        goto fail;
    }
    int have = fresh ? 0 : check_header(j->fd, j->path, fingerprint, nmetrics, err);
    if (have < 0) {
        rc = have;
        goto fail;
    }
    off_t keep;
    if (have) {
        int ioe;
        long n = scan_records(j->fd, j->recsize, j->buf, NULL, NULL, &ioe);
        if (ioe) {
            rc = hdd_error_set(err, HDD_EIO, j->path, 0, "cannot read the journal: %s", strerror(ioe));
            goto fail;
        }
        keep = (off_t)JHEADER + (off_t)n * (off_t)j->recsize;
    } else {
        unsigned char h[JHEADER];
        make_header(h, fingerprint, nmetrics);
        if (ftruncate(j->fd, 0) != 0 || lseek(j->fd, 0, SEEK_SET) != 0 || write_all(j->fd, h, JHEADER) != 0) {
            rc = hdd_error_set(err, HDD_EIO, j->path, 0, "cannot write the journal header: %s", strerror(errno));
            goto fail;
        }
        keep = JHEADER;
    }
    /* cut a torn tail off, then append from there */
    if (ftruncate(j->fd, keep) != 0 || lseek(j->fd, keep, SEEK_SET) != keep || fdatasync(j->fd) != 0) {
        rc = hdd_error_set(err, HDD_EIO, j->path, 0, "cannot prepare the journal: %s", strerror(errno));
        goto fail;
    }
    j->last_sync = now_s();
    *out = j;
    return HDD_OK;
fail:
    if (j->fd >= 0) close(j->fd);
    j->fd = -1;
    hdd_sweep_journal_close(j, NULL);
    return rc;
}

static int do_sync(hdd_sweep_journal *j)
{
    if (!j->dirty) return 0;
    if (fdatasync(j->fd) != 0) return -1;
    j->dirty = 0;
    j->last_sync = now_s();
    return 0;
}

int hdd_sweep_journal_append(hdd_sweep_journal *j, size_t index, int status, const double *metrics, hdd_error *err)
{
    pthread_mutex_lock(&j->mu);
    int rc = j->failed;
    if (!rc) {
        uint64_t ix = (uint64_t)index;
        int64_t st = status;
        memcpy(j->buf, &ix, 8);
        memcpy(j->buf + 8, &st, 8);
        memcpy(j->buf + 16, metrics, 8 * j->nmetrics);
        uint64_t c = hdd_sweep_hash(j->buf, j->recsize - 8, HDD_SWEEP_HASH_INIT);
        memcpy(j->buf + j->recsize - 8, &c, 8);
        if (write_all(j->fd, j->buf, j->recsize) != 0) {
            rc = j->failed = HDD_EIO;
            snprintf(j->failmsg, sizeof j->failmsg, "cannot append to the journal: %s", strerror(errno));
        } else {
            j->dirty = 1;
            if ((j->sync_interval <= 0 || now_s() - j->last_sync >= j->sync_interval) && do_sync(j) != 0) {
                rc = j->failed = HDD_EIO;
                snprintf(j->failmsg, sizeof j->failmsg, "cannot sync the journal: %s", strerror(errno));
            }
        }
    }
    pthread_mutex_unlock(&j->mu);
    if (rc) return hdd_error_set(err, rc, j->path, 0, "%s", j->failmsg);
    return HDD_OK;
}

int hdd_sweep_journal_sync(hdd_sweep_journal *j, hdd_error *err)
{
    pthread_mutex_lock(&j->mu);
    int rc = j->failed;
    if (!rc && do_sync(j) != 0) {
        rc = j->failed = HDD_EIO;
        snprintf(j->failmsg, sizeof j->failmsg, "cannot sync the journal: %s", strerror(errno));
    }
    pthread_mutex_unlock(&j->mu);
    if (rc) return hdd_error_set(err, rc, j->path, 0, "%s", j->failmsg);
    return HDD_OK;
}

int hdd_sweep_journal_close(hdd_sweep_journal *j, hdd_error *err)
{
    if (!j) return HDD_OK;
    int rc = HDD_OK;
    if (j->fd >= 0) {
        rc = hdd_sweep_journal_sync(j, err);
        if (close(j->fd) != 0 && !rc) rc = hdd_error_set(err, HDD_EIO, j->path, 0, "cannot close the journal");
    }
    if (j->mu_ok) pthread_mutex_destroy(&j->mu);
    hdd_allocator al = j->alloc;
    hdd_mem_free(&al, j->buf);
    hdd_mem_free(&al, j->path);
    hdd_mem_free(&al, j);
    return rc;
}

typedef struct load_ctx {
    hdd_sweep_results *r;
    size_t loaded, bad_index;
    int out_of_range;
} load_ctx;

static void load_one(const unsigned char *rec, void *ud)
{
    load_ctx *c = ud;
    uint64_t ix;
    int64_t st;
    memcpy(&ix, rec, 8);
    memcpy(&st, rec + 8, 8);
    if (ix >= c->r->npoints) {
        c->out_of_range = 1;
        c->bad_index = (size_t)ix;
        return;
    }
    size_t i = (size_t)ix;
    if (c->r->done[i]) return; /* the first record of a point wins */
    memcpy(c->r->metrics + i * c->r->nmetrics, rec + 16, 8 * c->r->nmetrics);
    c->r->status[i] = (int)st;
    c->r->done[i] = 1;
    c->loaded++;
}

static int is_journal_name(const char *name)
{
    return strncmp(name, JPREFIX, strlen(JPREFIX)) == 0 && name[strlen(JPREFIX)];
}

int hdd_sweep_journal_load_dir(const char *dir, uint64_t fingerprint, hdd_sweep_results *r, size_t *loaded,
                               hdd_error *err)
{
    if (loaded) *loaded = 0;
    DIR *d = opendir(dir);
    if (!d) {
        if (errno == ENOENT) return HDD_OK;
        return hdd_error_set(err, HDD_EIO, dir, 0, "cannot list the directory: %s", strerror(errno));
    }
    size_t recsize = record_size(r->nmetrics);
    const hdd_allocator *al = hdd_error_allocator(err);
    unsigned char *buf = hdd_mem_malloc(al, recsize);
    if (!buf) {
        closedir(d);
        return hdd_error_nomem(err);
    }
    int rc = HDD_OK;
    load_ctx c = {r, 0, 0, 0};
    struct dirent *e;
    while (!rc && (e = readdir(d)) != NULL) {
        if (!is_journal_name(e->d_name)) continue;
        size_t lp = strlen(dir) + strlen(e->d_name) + 2;
        char *path = hdd_mem_malloc(al, lp);
        if (!path) {
            rc = hdd_error_nomem(err);
            break;
        }
        snprintf(path, lp, "%s/%s", dir, e->d_name);
        int fd = open(path, O_RDONLY);
        if (fd < 0) {
            rc = hdd_error_set(err, HDD_EIO, path, 0, "cannot open: %s", strerror(errno));
        } else {
            int h = check_header(fd, path, fingerprint, r->nmetrics, err);
            if (h < 0)
                rc = h;
            else if (h > 0) {
                int ioe;
                scan_records(fd, recsize, buf, load_one, &c, &ioe);
                if (ioe)
                    rc = hdd_error_set(err, HDD_EIO, path, 0, "cannot read: %s", strerror(ioe));
                else if (c.out_of_range)
                    rc = hdd_error_set(err, HDD_EPARSE, path, 0, "record for point %zu, beyond the sweep's %zu points",
                                       c.bad_index, r->npoints);
            }
            close(fd);
        }
        hdd_mem_free(al, path);
    }
    closedir(d);
    hdd_mem_free(al, buf);
    if (loaded) *loaded = c.loaded;
    return rc;
}

int hdd_sweep_journal_remove_all(const char *dir, hdd_error *err)
{
    DIR *d = opendir(dir);
    if (!d) {
        if (errno == ENOENT) return HDD_OK;
        return hdd_error_set(err, HDD_EIO, dir, 0, "cannot list the directory: %s", strerror(errno));
    }
    int rc = HDD_OK;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!is_journal_name(e->d_name)) continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (unlink(path) != 0 && errno != ENOENT && !rc)
            rc = hdd_error_set(err, HDD_EIO, path, 0, "cannot remove: %s", strerror(errno));
    }
    closedir(d);
    return rc;
}
