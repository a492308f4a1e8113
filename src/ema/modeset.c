/* modeset.c: mode sets for correlation, read from modes.csv (hddyn identify) or from the
 * mode_shapes.csv of a `hddyn modal` output directory. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "hddyn/ema.h"

void hdd_mode_set_free(hdd_mode_set *s)
{
    if (!s) return;
    const hdd_allocator a = s->alloc;
    hdd_mem_free(&a, s->freq_hz);
    hdd_mem_free(&a, s->dof);
    hdd_mem_free(&a, s->shape);
    hdd_mem_free(&a, s);
}

static size_t split(char *line, char **f, size_t max)
{
    size_t n = 0;
    for (char *p = line;;) {
        char *c = strchr(p, ',');
        if (c) *c = '\0';
        while (isspace((unsigned char)*p))
            p++;
        char *e = p + strlen(p);
        while (e > p && isspace((unsigned char)e[-1]))
            *--e = '\0';
        if (n < max) f[n] = p;
        n++;
        if (!c) break;
        p = c + 1;
    }
    return n;
}

#define MAXCOL 65536

/* Reads the next record of fp: the next line that is not blank and not a # comment, split at
 * commas into f (at most max fields kept; their count, which may exceed max, in *n). *ln counts
 * every line read (for file:line messages). Returns 0 at the end of the file. */
static int next_record(FILE *fp, char **line, size_t *cap, long *ln, char **f, size_t max, size_t *n)
{
    while (getline(line, cap, fp) >= 0) {
        ++*ln;
        char *p = *line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p || *p == '#') continue;
        *n = split(p, f, max);
        return 1;
    }
    return 0;
}

/* modes.csv: mode,freq_hz[,damping_ratio], then <dof>_re,<dof>_im (or a real <dof> column); no shape
 * columns at all is a set of frequencies (a target for hddyn update; correlate needs 2 common DOFs). */
static int read_modes_csv(const char *path, hdd_mode_set *s, hdd_error *err)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    const hdd_allocator *ta = hdd_error_allocator(err), *a = &s->alloc; /* temporaries; the set's */
    char *line = NULL, **f = hdd_mem_malloc(ta, MAXCOL * sizeof(char *));
    size_t cap = 0, ncol = 0, cap_m = 0;
    long ln = 0;
    int rc = 0, *kind = NULL, *col_dof = NULL;
    if (!f) {
        fclose(fp);
        return hdd_error_nomem(err);
    }
    size_t n;
    while (next_record(fp, &line, &cap, &ln, f, MAXCOL, &n)) {
        if (n > MAXCOL) {
            rc = hdd_error_set(err, HDD_ELIMIT, path, ln, "over %d columns", MAXCOL);
            break;
        }
        if (!ncol) {
            if (n < 2 || strcmp(f[0], "mode") != 0 || strcmp(f[1], "freq_hz") != 0) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "expected a header mode,freq_hz,...");
                break;
            }
            ncol = n;
            kind = hdd_mem_calloc(ta, n, sizeof(int));
            col_dof = hdd_mem_calloc(ta, n, sizeof(int));
            s->dof = hdd_mem_calloc(a, n, sizeof(hdd_dof));
            if (!kind || !col_dof || !s->dof) {
                rc = hdd_error_nomem(err);
                break;
            }
            for (size_t c = 2; c < n && !rc; c++) {
                if (strcmp(f[c], "damping_ratio") == 0) {
                    kind[c] = -1;
                    continue;
                }
                char name[128];
                snprintf(name, sizeof name, "%s", f[c]);
                size_t l = strlen(name);
                int k = 0; /* 0 real, 1 re, 2 im */
                if (l > 3 && strcmp(name + l - 3, "_re") == 0) {
                    k = 1;
                    name[l - 3] = '\0';
                } else if (l > 3 && strcmp(name + l - 3, "_im") == 0) {
                    k = 2;
                    name[l - 3] = '\0';
                }
                hdd_dof d;
                if (hdd_dof_parse(name, &d)) {
                    rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu '%s' is not <dof>, <dof>_re or <dof>_im",
                                       c + 1, f[c]);
                    break;
                }
                size_t q = 0;
                while (q < s->ndof && !(s->dof[q].node == d.node && s->dof[q].dir == d.dir))
                    q++;
                if (q == s->ndof) s->dof[s->ndof++] = d;
                kind[c] = k + 1;
                col_dof[c] = (int)q;
            }
            if (rc) break;
            continue;
        }
        if (n != ncol) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "%zu fields; the header has %zu", n, ncol);
            break;
        }
        if (s->nmodes == cap_m) {
            size_t nc = cap_m ? 2 * cap_m : 16;
            double *nf = hdd_mem_realloc(a, s->freq_hz, nc * sizeof(double));
            if (nf) s->freq_hz = nf;
            double complex *ns = hdd_mem_realloc(a, s->shape, (nc * s->ndof + 1) * sizeof(double complex));
            if (ns) s->shape = ns;
            if (!nf || !ns) {
                rc = hdd_error_nomem(err);
                break;
            }
            cap_m = nc;
        }
        double complex *sh = s->shape + s->ndof * s->nmodes;
        for (size_t q = 0; q < s->ndof; q++)
            sh[q] = 0;
        double v;
        for (size_t c = 1; c < n && !rc; c++) {
            if (hdd_parse_real(f[c], &v)) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu: '%s' is not a finite number", c + 1, f[c]);
                break;
            }
            if (c == 1)
                s->freq_hz[s->nmodes] = v;
            else if (kind[c] == 1 || kind[c] == 2)
                sh[col_dof[c]] += v;
            else if (kind[c] == 3)
                sh[col_dof[c]] += I * v;
        }
        if (rc) break;
        s->nmodes++;
    }
    if (!rc && ferror(fp)) rc = hdd_error_set(err, HDD_EIO, path, 0, "read error");
    if (!rc && !s->nmodes) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no modes");
    free(line); /* getline's, from the C library */
    hdd_mem_free(ta, f);
    hdd_mem_free(ta, kind);
    hdd_mem_free(ta, col_dof);
    fclose(fp);
    return rc;
}

/* mode_shapes.csv of hddyn modal: mode,freq_hz,node,ux,uy,uz,rx,ry,rz, one row per mode and node. */
static int read_modal_dir(const char *dir, hdd_mode_set *s, hdd_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/mode_shapes.csv", dir);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open (not a hddyn modal output directory?): %s",
                             strerror(errno));
    char *line = NULL, *f[16];
    size_t cap = 0, rows = 0, rcap = 0;
    long ln = 0;
    int rc = 0;
    const hdd_allocator *ta = hdd_error_allocator(err), *a = &s->alloc; /* temporaries; the set's */
    double *v = NULL; /* rows x 9 */
    size_t n;
    while (next_record(fp, &line, &cap, &ln, f, 16, &n)) {
        if (ln == 1) {
            if (n != 9 || strcmp(f[0], "mode") != 0 || strcmp(f[2], "node") != 0) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "expected mode,freq_hz,node,ux,uy,uz,rx,ry,rz");
                break;
            }
            continue;
        }
        if (n != 9) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "%zu fields; the header has 9", n);
            break;
        }
        if (rows == rcap) {
            size_t nc = rcap ? 2 * rcap : 1024;
            double *nv = hdd_mem_realloc(ta, v, nc * 9 * sizeof(double));
            if (!nv) {
                rc = hdd_error_nomem(err);
                break;
            }
            v = nv;
            rcap = nc;
        }
        for (size_t c = 0; c < 9 && !rc; c++)
            if (hdd_parse_real(f[c], &v[9 * rows + c]))
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu: '%s' is not a finite number", c + 1, f[c]);
        if (rc) break;
        rows++;
    }
    free(line); /* getline's */
    fclose(fp);
    if (!rc && !rows) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no mode shapes");
    if (rc) {
        hdd_mem_free(ta, v);
        return rc;
    }
    /* nodes of mode 1, in order; every mode lists the same nodes */
    size_t nn = 0;
    while (nn < rows && v[9 * nn] == v[0])
        nn++;
    size_t nm = rows / nn;
    if (nm * nn != rows) {
        hdd_mem_free(ta, v);
        return hdd_error_set(err, HDD_EPARSE, path, 0, "%zu rows are not %zu nodes per mode", rows, nn);
    }
    s->nmodes = nm;
    s->ndof = 6 * nn;
    s->freq_hz = hdd_mem_malloc(a, nm * sizeof(double));
    s->dof = hdd_mem_malloc(a, s->ndof * sizeof(hdd_dof));
    s->shape = hdd_mem_malloc(a, s->ndof * nm * sizeof(double complex));
    if (!s->freq_hz || !s->dof || !s->shape) {
        hdd_mem_free(ta, v);
        return hdd_error_nomem(err);
    }
    for (size_t i = 0; i < nn; i++)
        for (int d = 0; d < 6; d++) {
            s->dof[6 * i + (size_t)d].node = (long)v[9 * i + 2];
            s->dof[6 * i + (size_t)d].dir = d + 1;
        }
    for (size_t k = 0; k < nm; k++) {
        s->freq_hz[k] = v[9 * k * nn + 1];
        for (size_t i = 0; i < nn; i++) {
            if ((long)v[9 * (k * nn + i) + 2] != s->dof[6 * i].node) {
                int e = hdd_error_set(err, HDD_EPARSE, path, (long)(k * nn + i + 2),
                                      "mode %zu lists node %ld where mode 1 lists %ld", k + 1,
                                      (long)v[9 * (k * nn + i) + 2], s->dof[6 * i].node);
                hdd_mem_free(ta, v); /* after the message, which quotes it */
                return e;
            }
            for (int d = 0; d < 6; d++)
                s->shape[6 * i + (size_t)d + s->ndof * k] = v[9 * (k * nn + i) + 3 + (size_t)d];
        }
    }
    hdd_mem_free(ta, v);
    return 0;
}

int hdd_mode_set_read(const char *path, hdd_mode_set **out, hdd_error *err)
{
    *out = NULL;
    hdd_mode_set *s = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *s);
    if (!s) return hdd_error_nomem(err);
    s->alloc = *hdd_error_allocator(err);
    struct stat st;
    int rc = stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? read_modal_dir(path, s, err) : read_modes_csv(path, s, err);
    if (rc) {
        hdd_mode_set_free(s);
        return rc;
    }
    *out = s;
    return 0;
}
