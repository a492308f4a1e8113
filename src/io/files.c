/* files.c: the two file-system helpers every module shares (io.h): reading a whole text
 * file with its guards (a size limit, no NUL byte, a directory is not a file) and making a
 * directory with its parents (mkdir -p). One copy each, so that every input file gets the
 * same checks and every message names the same things. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "hddyn/io.h"

int hdd_io_read_text(const char *path, size_t max_size, char **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    FILE *f = fopen(path, "rb");
    if (!f) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = hdd_mem_malloc(a, cap);
    if (!buf) {
        fclose(f);
        return hdd_error_set(err, HDD_ENOMEM, path, 0, "out of memory");
    }
    for (;;) {
        if (len > max_size) {
            hdd_mem_free(a, buf);
            fclose(f);
            if (max_size >= ((size_t)1 << 20))
                return hdd_error_set(err, HDD_ELIMIT, path, 0, "file is larger than %zu MiB", max_size >> 20);
            return hdd_error_set(err, HDD_ELIMIT, path, 0, "file is larger than %zu bytes", max_size);
        }
        if (len + 1 >= cap) {
            char *nb = hdd_mem_realloc(a, buf, cap * 2);
            if (!nb) {
                hdd_mem_free(a, buf);
                fclose(f);
                return hdd_error_set(err, HDD_ENOMEM, path, 0, "out of memory");
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0) break;
    }
    int rerr = ferror(f);
    fclose(f);
    if (rerr) {
        hdd_mem_free(a, buf);
        return hdd_error_set(err, HDD_EPARSE, path, 0, "read error (is it a directory?)");
    }
    buf[len] = '\0';
    if (strlen(buf) != len) {
        long line = 1;
        for (size_t i = 0; i < len && buf[i]; i++)
            if (buf[i] == '\n') line++;
        hdd_mem_free(a, buf);
        return hdd_error_set(err, HDD_EPARSE, path, line, "file contains a NUL byte (not a text file?)");
    }
    *out = buf;
    return HDD_OK;
}

int hdd_io_mkdir_p(const char *dir, int *created, hdd_error *err)
{
    if (created) *created = 0;
    if (!dir || !dir[0]) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "empty directory name");
    const hdd_allocator *a = hdd_error_allocator(err);
    char *p = hdd_mem_strdup(a, dir);
    if (!p) return hdd_error_nomem(err);
    const size_t len = strlen(p);
    for (size_t i = 1; i <= len; i++) {
        if (p[i] != '/' && p[i] != '\0') continue;
        const char c = p[i];
        p[i] = '\0';
        if (mkdir(p, 0777) == 0) {
            if (i == len && created) *created = 1;
        } else if (errno != EEXIST) {
            const int e = errno;
            hdd_error_set(err, HDD_EIO, p, 0, "cannot create directory: %s", strerror(e));
            hdd_mem_free(a, p);
            return HDD_EIO;
        }
        p[i] = c;
    }
    hdd_mem_free(a, p);
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return hdd_error_set(err, HDD_EIO, dir, 0, "exists and is not a directory");
    return HDD_OK;
}
