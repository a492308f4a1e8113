/* signals.c: time histories for FRF estimation, read from a CSV file (time_s, then one column
 * per channel; the time column must be uniform) or from a Universal File Format file of
 * dataset 58 time records (function type 1). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frf_internal.h"

/* Relative tolerance on each sampling interval against the median interval: times printed
 * with 6 decimals at 1 kHz (jitter 1e-6 s on 1e-3 s) pass, a dropped or repeated sample fails. */
#define HDD_FRF_TIME_RTOL 1e-3

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void hdd_frf_signals_free(hdd_frf_signals *s)
{
    if (!s) return;
    const hdd_allocator a = s->alloc;
    if (s->name)
        for (size_t c = 0; c < s->nch; c++)
            hdd_mem_free(&a, s->name[c]);
    HDD_MEM_FREE_ALL(&a, s->name, s->has_dof, s->dof, s->x, s);
}

long hdd_frf_signals_find(const hdd_frf_signals *s, const char *name)
{
    for (size_t c = 0; c < s->nch; c++)
        if (strcmp(s->name[c], name) == 0) return (long)c;
    return -1;
}

static int alloc_channels(hdd_frf_signals *s, size_t nch, hdd_error *err)
{
    s->nch = nch;
    s->name = hdd_mem_calloc(&s->alloc, nch, sizeof *s->name);
    s->has_dof = hdd_mem_calloc(&s->alloc, nch, sizeof *s->has_dof);
    s->dof = hdd_mem_calloc(&s->alloc, nch, sizeof *s->dof);
    if (!s->name || !s->has_dof || !s->dof) return hdd_error_nomem(err);
    return 0;
}

static char *trim(char *p)
{
    while (isspace((unsigned char)*p))
        p++;
    char *e = p + strlen(p);
    while (e > p && isspace((unsigned char)e[-1]))
        *--e = '\0';
    if (e - p >= 2 && p[0] == '"' && e[-1] == '"') {
        e[-1] = '\0';
        p++;
    }
    return p;
}

/* Splits line (modified in place) at commas into at most max fields; returns the count. */
static size_t split(char *line, char **f, size_t max)
{
    size_t n = 0;
    char *p = line;
    for (;;) {
        char *c = strchr(p, ',');
        if (c) *c = '\0';
        if (n < max) f[n] = trim(p);
        n++;
        if (!c) break;
        p = c + 1;
    }
    return n;
}

static int read_csv(const char *path, FILE *fp, hdd_frf_signals *s, hdd_error *err)
{
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    char *line = NULL;
    size_t cap = 0;
    ssize_t got;
    long ln = 0;
    char **f = NULL;
    double *rows = NULL;
    long *lines = NULL; /* file line of each sample */
    size_t ncol = 0, nrow = 0, rcap = 0;
    int rc = 0;
    while ((got = getline(&line, &cap, fp)) >= 0) {
        ln++;
        char *p = trim(line);
        if (!*p || *p == '#') continue;
        if (!ncol) { /* header */
            size_t n = 1;
            for (char *q = p; *q; q++)
                n += *q == ',';
            if (n < 2) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln,
                                   "a header time_s,<channel>,... needs at least one channel");
                goto done;
            }
            if (n - 1 > HDD_FRF_MAX_CHANNELS) {
                rc = hdd_error_set(err, HDD_ELIMIT, path, ln, "%zu channels: over the limit of %d", n - 1,
                                   HDD_FRF_MAX_CHANNELS);
                goto done;
            }
            f = hdd_mem_malloc(ta, n * sizeof *f);
            if (!f || (rc = alloc_channels(s, n - 1, err))) {
                if (!rc) rc = hdd_error_nomem(err);
                goto done;
            }
            split(p, f, n);
            if (strcmp(f[0], "time_s") != 0) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "the first column must be time_s, not '%s'", f[0]);
                goto done;
            }
            for (size_t c = 0; c + 1 < n; c++) {
                if (!f[c + 1][0]) {
                    rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu has no name", c + 2);
                    goto done;
                }
                for (size_t k = 0; k < c; k++)
                    if (strcmp(s->name[k], f[c + 1]) == 0) {
                        rc = hdd_error_set(err, HDD_EPARSE, path, ln, "channel '%s' appears twice", f[c + 1]);
                        goto done;
                    }
                if (!(s->name[c] = hdd_mem_strdup(&s->alloc, f[c + 1]))) {
                    rc = hdd_error_nomem(err);
                    goto done;
                }
                s->has_dof[c] = hdd_dof_parse(s->name[c], &s->dof[c]) == 0;
            }
            ncol = n;
            continue;
        }
        if (nrow == rcap) {
            size_t nc = rcap ? 2 * rcap : 1024;
            if (nc > HDD_FRF_MAX_SAMPLES) nc = HDD_FRF_MAX_SAMPLES;
            if (nrow == nc) {
                rc = hdd_error_set(err, HDD_ELIMIT, path, ln, "over %zu samples", (size_t)HDD_FRF_MAX_SAMPLES);
                goto done;
            }
            double *nr = hdd_mem_realloc(ta, rows, nc * ncol * sizeof(double));
            if (nr) rows = nr;
            long *nl = hdd_mem_realloc(ta, lines, nc * sizeof(long));
            if (nl) lines = nl;
            if (!nr || !nl) {
                rc = hdd_error_nomem(err);
                goto done;
            }
            rcap = nc;
        }
        size_t n = split(p, f, ncol);
        if (n != ncol) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "%zu fields; the header has %zu", n, ncol);
            goto done;
        }
        for (size_t c = 0; c < ncol; c++)
            if (hdd_parse_real(f[c], &rows[nrow * ncol + c])) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu ('%s'): '%s' is not a finite number", c + 1,
                                   c ? s->name[c - 1] : "time_s", f[c]);
                goto done;
            }
        /* time: increasing, and uniform against the first interval (checked in full below) */
        if (nrow >= 1 && !(rows[nrow * ncol] > rows[(nrow - 1) * ncol])) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "time_s %.17g does not increase (previous %.17g)",
                               rows[nrow * ncol], rows[(nrow - 1) * ncol]);
            goto done;
        }
        lines[nrow] = ln;
        nrow++;
    }
    if (ferror(fp)) {
        rc = hdd_error_set(err, HDD_EIO, path, 0, "read error");
        goto done;
    }
    if (!ncol) {
        rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no header line (time_s,<channel>,...)");
        goto done;
    }
    if (nrow < 2) {
        rc = hdd_error_set(err, HDD_EPARSE, path, ln, "%zu samples: at least 2 are needed", nrow);
        goto done;
    }
    /* uniformity: every interval against the median interval, naming the first line that breaks it */
    {
        double *d = hdd_mem_malloc(ta, (nrow - 1) * sizeof(double));
        if (!d) {
            rc = hdd_error_nomem(err);
            goto done;
        }
        for (size_t i = 1; i < nrow; i++)
            d[i - 1] = rows[i * ncol] - rows[(i - 1) * ncol];
        qsort(d, nrow - 1, sizeof(double), cmp_double);
        double med = d[(nrow - 1) / 2];
        hdd_mem_free(ta, d);
        for (size_t i = 1; i < nrow; i++) {
            double di = rows[i * ncol] - rows[(i - 1) * ncol];
            if (fabs(di - med) > HDD_FRF_TIME_RTOL * med) {
                rc = hdd_error_set(err, HDD_EPARSE, path, lines[i],
                                   "the time column is not uniform: time_s %.17g is %.9g s after the previous sample, "
                                   "the sampling interval is %.9g s",
                                   rows[i * ncol], di, med);
                goto done;
            }
        }
        s->ns = nrow;
        s->dt = (rows[(nrow - 1) * ncol] - rows[0]) / (double)(nrow - 1);
        s->t0 = rows[0];
    }
    s->x = hdd_mem_malloc(&s->alloc, nrow * (ncol - 1) * sizeof(double));
    if (!s->x) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (size_t i = 0; i < nrow; i++)
        for (size_t c = 0; c + 1 < ncol; c++)
            s->x[i + nrow * c] = rows[i * ncol + c + 1];
done:
    free(line); /* getline's, from the C library */
    hdd_mem_free(ta, f);
    hdd_mem_free(ta, rows);
    hdd_mem_free(ta, lines);
    return rc;
}

static int from_uff(const char *path, const hdd_uff_file *u, hdd_frf_signals *s, hdd_error *err)
{
    size_t nt = 0;
    for (size_t k = 0; k < u->n; k++)
        nt += u->rec[k].func_type == HDD_UFF_TIME;
    if (!nt) return hdd_error_set(err, HDD_EPARSE, path, 0, "no dataset 58 time record (function type 1) in the file");
    int rc = alloc_channels(s, nt, err);
    if (rc) return rc;
    size_t c = 0;
    for (size_t k = 0; k < u->n; k++) {
        const hdd_uff58 *r = &u->rec[k];
        if (r->func_type != HDD_UFF_TIME) continue;
        if (r->im)
            return hdd_error_set(err, HDD_EPARSE, path, u->line[k], "UFF record %zu: a time record with complex values",
                                 u->record[k]);
        if (!r->even)
            return hdd_error_set(err, HDD_EPARSE, path, u->line[k],
                                 "UFF record %zu: uneven abscissa; time records must be uniformly sampled",
                                 u->record[k]);
        if (c == 0) {
            s->ns = r->n;
            s->dt = r->dx;
            s->t0 = r->xmin;
            if (r->n < 2)
                return hdd_error_set(err, HDD_EPARSE, path, u->line[k], "UFF record %zu: %zu samples", u->record[k],
                                     r->n);
            if (!(s->x = hdd_mem_malloc(&s->alloc, s->ns * nt * sizeof(double))))
                return hdd_error_nomem(err);
        } else if (r->n != s->ns || r->dx != s->dt) {
            return hdd_error_set(err, HDD_EPARSE, path, u->line[k],
                                 "UFF record %zu: %zu samples at %.6g s; the first time record has %zu at %.6g s",
                                 u->record[k], r->n, r->dx, s->ns, s->dt);
        }
        s->dof[c].node = r->rsp_node;
        s->dof[c].dir = r->rsp_dir;
        char label[96];
        if (r->rsp_node >= 1 && r->rsp_dir != 0) {
            hdd_dof_format(&s->dof[c], label, sizeof label);
            s->has_dof[c] = 1;
        } else
            snprintf(label, sizeof label, "%s", r->id[0]);
        for (size_t q = 0; q < c; q++)
            if (strcmp(s->name[q], label) == 0)
                return hdd_error_set(err, HDD_EPARSE, path, u->line[k], "UFF record %zu: channel '%s' appears twice",
                                     u->record[k], label);
        if (!(s->name[c] = hdd_mem_strdup(&s->alloc, label)))
            return hdd_error_nomem(err);
        memcpy(s->x + s->ns * c, r->re, s->ns * sizeof(double));
        c++;
    }
    return 0;
}

int hdd_frf_signals_read(const char *path, hdd_frf_signals **out, hdd_error *err)
{
    *out = NULL;
    hdd_frf_signals *s = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *s);
    if (!s) return hdd_error_nomem(err);
    s->alloc = *hdd_error_allocator(err);
    FILE *fp;
    hdd_uff_file *u;
    int rc = frf_input_open(path, &fp, &u, err);
    if (!rc && u) rc = from_uff(path, u, s, err);
    if (!rc && fp) rc = read_csv(path, fp, s, err);
    hdd_uff_file_free(u);
    if (fp) fclose(fp);
    if (rc) {
        hdd_frf_signals_free(s);
        return rc;
    }
    *out = s;
    return 0;
}
