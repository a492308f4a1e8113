/* frfio.c: FRF sets on file: frf.csv (freq_hz, H_<resp>_<ref>_re/_im, coh_<resp>_<ref>),
 * spectra.csv, and Universal File Format dataset 58 FRF records (function type 4) written
 * and read. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frf_internal.h"
#include "hddyn/uff.h"

static void put(FILE *f, double v)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    fprintf(f, ",%s", b);
}

int hdd_frf_write_csv(FILE *f, const hdd_frf_set *set)
{
    char a[128], b[128];
    if (set->exp_tau_s > 0) { /* a comment line that hdd_frf_set_read reads back (as frf.uff's ID line 4) */
        hdd_fmt_real(a, sizeof a, set->exp_tau_s);
        fprintf(f, "# exp_window_tau_s=%s\n", a);
    }
    fprintf(f, "freq_hz");
    for (size_t i = 0; i < set->nref; i++)
        for (size_t o = 0; o < set->nresp; o++) {
            hdd_frf_set_label(set, 0, o, a, sizeof a);
            hdd_frf_set_label(set, 1, i, b, sizeof b);
            fprintf(f, ",H_%s_%s_re,H_%s_%s_im", a, b, a, b);
            if (set->coh) fprintf(f, ",coh_%s_%s", a, b);
        }
    fprintf(f, "\n");
    for (size_t k = 0; k < set->nf; k++) {
        char t[40];
        hdd_fmt_real(t, sizeof t, set->freq_hz[k]);
        fputs(t, f);
        for (size_t i = 0; i < set->nref; i++)
            for (size_t o = 0; o < set->nresp; o++) {
                size_t q = k + set->nf * (o + set->nresp * i);
                put(f, creal(set->H[q]));
                put(f, cimag(set->H[q]));
                if (set->coh) put(f, set->coh[q]);
            }
        fprintf(f, "\n");
    }
    return ferror(f) ? HDD_EIO : 0;
}

int hdd_frf_write_spectra_csv(FILE *f, const hdd_frf_set *set)
{
    if (!set->Gxx) return HDD_EINVAL;
    char a[128], b[128];
    fprintf(f, "freq_hz");
    for (size_t j = 0; j < set->nref; j++)
        for (size_t i = 0; i <= j; i++) {
            hdd_frf_set_label(set, 1, i, a, sizeof a);
            hdd_frf_set_label(set, 1, j, b, sizeof b);
            fprintf(f, ",G_%s_%s_re,G_%s_%s_im", a, b, a, b);
        }
    for (size_t o = 0; o < set->nresp; o++)
        for (size_t i = 0; i < set->nref; i++) {
            hdd_frf_set_label(set, 1, i, a, sizeof a);
            hdd_frf_set_label(set, 0, o, b, sizeof b);
            fprintf(f, ",G_%s_%s_re,G_%s_%s_im", a, b, a, b);
        }
    for (size_t o = 0; o < set->nresp; o++) {
        hdd_frf_set_label(set, 0, o, a, sizeof a);
        fprintf(f, ",G_%s_%s", a, a);
    }
    fprintf(f, "\n");
    const size_t nf = set->nf, nr = set->nref;
    for (size_t k = 0; k < nf; k++) {
        char t[40];
        hdd_fmt_real(t, sizeof t, set->freq_hz[k]);
        fputs(t, f);
        for (size_t j = 0; j < nr; j++)
            for (size_t i = 0; i <= j; i++) {
                double complex g = set->Gxx[k + nf * (i + nr * j)];
                put(f, creal(g));
                put(f, cimag(g));
            }
        for (size_t o = 0; o < set->nresp; o++)
            for (size_t i = 0; i < nr; i++) {
                double complex g = set->Gxy[k + nf * (i + nr * o)];
                put(f, creal(g));
                put(f, cimag(g));
            }
        for (size_t o = 0; o < set->nresp; o++)
            put(f, set->Gyy[k + nf * o]);
        fprintf(f, "\n");
    }
    return ferror(f) ? HDD_EIO : 0;
}

/* abscissa even when every interval equals the first to 1e-9 relative */
static int even_lines(const hdd_frf_set *set, double *dx)
{
    if (set->nf < 2) {
        *dx = set->freq_hz[0] > 0 ? set->freq_hz[0] : 1;
        return 1;
    }
    *dx = (set->freq_hz[set->nf - 1] - set->freq_hz[0]) / (double)(set->nf - 1);
    for (size_t k = 1; k < set->nf; k++)
        if (fabs(set->freq_hz[k] - set->freq_hz[k - 1] - *dx) > 1e-9 * *dx) return 0;
    return 1;
}

int hdd_frf_write_uff(FILE *f, const hdd_frf_set *set, int binary, int single, int big_endian, hdd_error *err)
{
    hdd_uff58 *r = NULL;
    int rc = hdd_uff58_create(set->nf, single ? HDD_UFF_COMPLEX_SINGLE : HDD_UFF_COMPLEX_DOUBLE, &r, err);
    if (rc) return rc;
    /* what every record shares: the frequency axis, the function type, the form on file */
    double dx;
    r->even = even_lines(set, &dx);
    r->xmin = set->freq_hz[0];
    r->dx = dx;
    memcpy(r->x, set->freq_hz, set->nf * sizeof *r->x);
    r->func_type = HDD_UFF_FRF;
    if (set->exp_tau_s > 0) snprintf(r->id[3], sizeof r->id[3], "exp_window_tau_s=%.17g", set->exp_tau_s);
    r->axis[0].spec_type = 18;
    strcpy(r->axis[0].label, "Frequency");
    strcpy(r->axis[0].units, "Hz");
    r->axis[2].spec_type = 13;
    r->binary = binary;
    r->big_endian = big_endian;
    for (size_t i = 0; i < set->nref && !rc; i++)
        for (size_t o = 0; o < set->nresp && !rc; o++) {
            char a[36], b[36];
            hdd_frf_set_label(set, 0, o, a, sizeof a);
            hdd_frf_set_label(set, 1, i, b, sizeof b);
            snprintf(r->id[0], sizeof r->id[0], "H_%s_%s", a, b);
            snprintf(r->id[1], sizeof r->id[1], "hddyn frf: response %.24s, reference %.24s", set->resp_name[o],
                     set->ref_name[i]);
            r->func_id = (long)(1 + o + set->nresp * i);
            r->rsp_node = set->resp_has_dof[o] ? set->resp_dof[o].node : 0;
            r->rsp_dir = set->resp_has_dof[o] ? set->resp_dof[o].dir : 0;
            r->ref_node = set->ref_has_dof[i] ? set->ref_dof[i].node : 0;
            r->ref_dir = set->ref_has_dof[i] ? set->ref_dof[i].dir : 0;
            for (size_t k = 0; k < set->nf; k++) {
                size_t q = k + set->nf * (o + set->nresp * i);
                r->re[k] = creal(set->H[q]);
                r->im[k] = cimag(set->H[q]);
            }
            rc = hdd_uff58_write(f, r, err);
        }
    hdd_uff58_free(r);
    return rc;
}

/* ---- reading ---- */

static int find_label(char **v, size_t n, const char *s)
{
    for (size_t k = 0; k < n; k++)
        if (strcmp(v[k], s) == 0) return (int)k;
    return -1;
}

/* The index of label s in *v (n of them, the array and the strings from a), added if new; -1 when
 * out of memory. */
static int add_label(const hdd_allocator *a, char ***v, size_t *n, const char *s)
{
    int k = find_label(*v, *n, s);
    if (k >= 0) return k;
    char **nv = hdd_mem_realloc(a, *v, (*n + 1) * sizeof(char *));
    if (!nv) return -1;
    *v = nv;
    if (!(nv[*n] = hdd_mem_strdup(a, s))) return -1;
    return (int)(*n)++;
}

static void set_labels(hdd_frf_set *f, char **resp, char **ref)
{
    for (size_t o = 0; o < f->nresp; o++) {
        f->resp_name[o] = resp[o];
        f->resp_has_dof[o] = hdd_dof_parse(resp[o], &f->resp_dof[o]) == 0;
    }
    for (size_t i = 0; i < f->nref; i++) {
        f->ref_name[i] = ref[i];
        f->ref_has_dof[i] = hdd_dof_parse(ref[i], &f->ref_dof[i]) == 0;
    }
}

typedef struct col {
    int kind; /* 0 re, 1 im, 2 coh */
    int o, i;
} col;

/* frf.csv as it is read: the header's columns, the rows so far, the labels met. */
typedef struct csv_reader {
    const char *path;
    hdd_error *err;
    const hdd_allocator *a; /* err's: the temporaries, the labels and the set they move into */
    char **resp, **ref; /* labels (owned), NULL until the header is read */
    size_t nresp, nref, ncol, nrow, rcap;
    col *cols;    /* per column (from 1) */
    char **fld;   /* the fields of the current line (into it) */
    double *rows; /* nrow x ncol, row-major */
    int have_coh;
    double tau;
} csv_reader;

static int csv_nomem(csv_reader *r)
{
    return hdd_error_nomem(r->err);
}

/* The line without its leading and trailing white space (in place). */
static char *trim_line(char *line)
{
    char *p = line;
    while (isspace((unsigned char)*p))
        p++;
    size_t L = strlen(p);
    while (L && isspace((unsigned char)p[L - 1]))
        p[--L] = '\0';
    return p;
}

/* A comment; "# exp_window_tau_s=V" before the header records the exponential window. */
static int csv_comment(csv_reader *r, const char *p, long ln)
{
    const char *q = p + 1;
    while (*q == ' ')
        q++;
    if (!r->ncol && strncmp(q, "exp_window_tau_s=", 17) == 0 && (hdd_parse_real(q + 17, &r->tau) || !(r->tau > 0)))
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "exp_window_tau_s= wants a time constant > 0, got '%s'",
                             q + 17);
    return HDD_OK;
}

/* Splits line p at its commas into r->fld (trimmed); the first line fixes the column count. */
static int csv_split(csv_reader *r, char *p, long ln)
{
    size_t n = 1;
    for (char *q = p; *q; q++)
        n += *q == ',';
    if (!r->ncol) {
        r->ncol = n;
        r->cols = hdd_mem_calloc(r->a, n, sizeof *r->cols);
        r->fld = hdd_mem_calloc(r->a, n, sizeof *r->fld);
        if (!r->cols || !r->fld) return csv_nomem(r);
    } else if (n != r->ncol) {
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "%zu fields; the header has %zu", n, r->ncol);
    }
    size_t k = 0;
    for (char *q = p;; k++) {
        char *c = strchr(q, ',');
        if (c) *c = '\0';
        while (isspace((unsigned char)*q))
            q++;
        char *e = q + strlen(q);
        while (e > q && isspace((unsigned char)e[-1]))
            *--e = '\0';
        r->fld[k] = q;
        if (!c) break;
        q = c + 1;
    }
    return HDD_OK;
}

/* Header column c: H_<resp>_<ref>_re, H_<resp>_<ref>_im or coh_<resp>_<ref>. */
static int csv_header_column(csv_reader *r, size_t c, long ln)
{
    const char *h = r->fld[c];
    int kind;
    size_t hl = strlen(h);
    char body[256];
    if (strncmp(h, "H_", 2) == 0 && hl > 5 && strcmp(h + hl - 3, "_re") == 0)
        kind = 0;
    else if (strncmp(h, "H_", 2) == 0 && hl > 5 && strcmp(h + hl - 3, "_im") == 0)
        kind = 1;
    else if (strncmp(h, "coh_", 4) == 0)
        kind = 2;
    else
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln,
                             "column %zu '%s': expected H_<resp>_<ref>_re, H_<resp>_<ref>_im or coh_<resp>_<ref>",
                             c + 1, h);
    const char *b0 = kind == 2 ? h + 4 : h + 2;
    size_t bl = kind == 2 ? hl - 4 : hl - 5;
    if (bl >= sizeof body) bl = sizeof body - 1;
    memcpy(body, b0, bl);
    body[bl] = '\0';
    char *us = strchr(body, '_');
    if (!us || us == body || !us[1])
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "column %zu '%s': no <resp>_<ref> in the name", c + 1, h);
    *us = '\0';
    hdd_dof d;
    if (hdd_dof_parse(body, &d))
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln,
                             "column %zu '%s': the response '%s' is not a DOF label (node and direction, e.g. 3z)",
                             c + 1, h, body);
    int o = add_label(r->a, &r->resp, &r->nresp, body), i = add_label(r->a, &r->ref, &r->nref, us + 1);
    if (o < 0 || i < 0) return csv_nomem(r);
    r->cols[c].kind = kind;
    r->cols[c].o = o;
    r->cols[c].i = i;
    r->have_coh |= kind == 2;
    return HDD_OK;
}

static int csv_header(csv_reader *r, long ln)
{
    for (size_t c = 1; c < r->ncol; c++) {
        int rc = csv_header_column(r, c, ln);
        if (rc) return rc;
    }
    if (!r->nresp) return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "no FRF columns");
    return HDD_OK;
}

/* A data row: every field a finite number, freq_hz increasing. */
static int csv_row(csv_reader *r, long ln)
{
    const size_t ncol = r->ncol;
    if (r->nrow == r->rcap) {
        size_t nc = r->rcap ? 2 * r->rcap : 1024;
        double *nr = hdd_mem_realloc(r->a, r->rows, nc * ncol * sizeof(double));
        if (!nr) return csv_nomem(r);
        r->rows = nr;
        r->rcap = nc;
    }
    double *row = r->rows + r->nrow * ncol;
    for (size_t c = 0; c < ncol; c++)
        if (hdd_parse_real(r->fld[c], &row[c]))
            return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "column %zu: '%s' is not a finite number", c + 1,
                                 r->fld[c]);
    if (r->nrow && !(row[0] > r->rows[(r->nrow - 1) * ncol]))
        return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "freq_hz %.17g does not increase", row[0]);
    r->nrow++;
    return HDD_OK;
}

/* Every FRF of the matrix has its re and im column once (and its coh column when any is given). */
static int csv_check_matrix(csv_reader *r)
{
    const size_t nresp = r->nresp, nref = r->nref;
    unsigned char *seen = hdd_mem_calloc(r->a, nresp * nref * 3, 1);
    if (!seen) return csv_nomem(r);
    for (size_t c = 1; c < r->ncol; c++)
        seen[3 * ((size_t)r->cols[c].o + nresp * (size_t)r->cols[c].i) + (size_t)r->cols[c].kind]++;
    int rc = HDD_OK;
    for (size_t q = 0; q < nresp * nref && !rc; q++)
        for (int kd = 0; kd < 3; kd++) {
            if ((kd < 2 && seen[3 * q + (size_t)kd] != 1) || (kd == 2 && r->have_coh && seen[3 * q + 2] != 1)) {
                static const char *const suf[] = {"_re", "_im", ""};
                rc = hdd_error_set(r->err, HDD_EPARSE, r->path, 1, "%s%s_%s%s is %s (the FRF matrix is %zu x %zu)",
                                   kd == 2 ? "coh_" : "H_", r->resp[q % nresp], r->ref[q / nresp], suf[kd],
                                   seen[3 * q + (size_t)kd] ? "given twice" : "missing", nresp, nref);
                break;
            }
        }
    hdd_mem_free(r->a, seen);
    return rc;
}

/* The set from the rows; the labels move into it. */
static int csv_build(csv_reader *r, hdd_frf_set **out)
{
    const size_t nrow = r->nrow, ncol = r->ncol, nresp = r->nresp;
    hdd_frf_set *f = NULL;
    int rc = hdd_frf_set_create(nrow, nresp, r->nref, 0, &f, r->err);
    if (rc) return rc;
    if (!r->have_coh) {
        hdd_mem_free(&f->alloc, f->coh);
        f->coh = NULL;
    }
    for (size_t k = 0; k < nrow; k++) {
        f->freq_hz[k] = r->rows[k * ncol];
        for (size_t c = 1; c < ncol; c++) {
            size_t q = k + nrow * ((size_t)r->cols[c].o + nresp * (size_t)r->cols[c].i);
            double v = r->rows[k * ncol + c];
            if (r->cols[c].kind == 0)
                f->H[q] += v;
            else if (r->cols[c].kind == 1)
                f->H[q] += I * v;
            else
                f->coh[q] = v;
        }
    }
    f->exp_tau_s = r->tau;
    set_labels(f, r->resp, r->ref); /* the strings (r->a's, the set's allocator) move */
    hdd_mem_free(r->a, r->resp);
    hdd_mem_free(r->a, r->ref);
    r->resp = r->ref = NULL;
    r->nresp = r->nref = 0;
    *out = f;
    return HDD_OK;
}

/* One line of the file: a comment, blank, the header or a row. */
static int csv_line(csv_reader *r, char *line, long ln)
{
    char *p = trim_line(line);
    if (*p == '#') return csv_comment(r, p, ln);
    if (!*p) return HDD_OK;
    int rc = csv_split(r, p, ln);
    if (rc) return rc;
    if (!r->resp && r->nrow == 0 && strcmp(r->fld[0], "freq_hz") == 0) return csv_header(r, ln);
    if (!r->resp) return hdd_error_set(r->err, HDD_EPARSE, r->path, ln, "the first column must be freq_hz");
    return csv_row(r, ln);
}

static int read_csv(const char *path, FILE *fp, hdd_frf_set **out, hdd_error *err)
{
    csv_reader r = {0};
    r.path = path;
    r.err = err;
    r.a = hdd_error_allocator(err);
    char *line = NULL;
    size_t cap = 0;
    long ln = 0;
    int rc = HDD_OK;
    while (!rc && getline(&line, &cap, fp) >= 0)
        rc = csv_line(&r, line, ++ln);
    if (!rc && !r.resp) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no header freq_hz,H_<resp>_<ref>_re,...");
    if (!rc && !r.nrow) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no spectral lines");
    if (!rc) rc = csv_check_matrix(&r);
    if (!rc) rc = csv_build(&r, out);
    free(line); /* getline's, from the C library */
    frf_free_names(r.a, r.resp, r.nresp);
    frf_free_names(r.a, r.ref, r.nref);
    hdd_mem_free(r.a, r.cols);
    hdd_mem_free(r.a, r.fld);
    hdd_mem_free(r.a, r.rows);
    return rc;
}

/* The response label (its DOF) and reference label (its DOF, or "ref<node>") of a record. */
static void uff_labels(const hdd_uff58 *r, char a[64], char b[96])
{
    hdd_dof d = {r->rsp_node, r->rsp_dir};
    hdd_dof_format(&d, a, 64);
    if (r->ref_node >= 1 && r->ref_dir != 0) {
        hdd_dof e = {r->ref_node, r->ref_dir};
        hdd_dof_format(&e, b, 96);
    } else
        snprintf(b, 96, "ref%ld", r->ref_node);
}

static int from_uff(const char *path, const hdd_uff_file *u, hdd_frf_set **out, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err); /* the labels, the temporaries and the set */
    char **resp = NULL, **ref = NULL;
    size_t nresp = 0, nref = 0, first = (size_t)-1;
    int rc = 0;
    hdd_frf_set *f = NULL;
    double tau = 0;
    for (size_t k = 0; k < u->n; k++) {
        const hdd_uff58 *r = &u->rec[k];
        if (r->func_type != HDD_UFF_FRF) continue;
        if (!r->im) {
            rc = hdd_error_set(err, HDD_EPARSE, path, u->line[k], "UFF record %zu: an FRF with real values",
                               u->record[k]);
            goto done;
        }
        if (first == (size_t)-1) first = k;
        const hdd_uff58 *r0 = &u->rec[first];
        if (r->n != r0->n || memcmp(r->x, r0->x, r->n * sizeof(double)) != 0) {
            rc = hdd_error_set(err, HDD_EPARSE, path, u->line[k],
                               "UFF record %zu: its frequency lines differ from record %zu's", u->record[k],
                               u->record[first]);
            goto done;
        }
        if (r->rsp_node < 1 || r->rsp_dir == 0) {
            rc = hdd_error_set(err, HDD_EPARSE, path, u->line[k],
                               "UFF record %zu: response node %ld direction %d is no DOF", u->record[k], r->rsp_node,
                               r->rsp_dir);
            goto done;
        }
        char a[64], b[96];
        uff_labels(r, a, b);
        if (add_label(al, &resp, &nresp, a) < 0 || add_label(al, &ref, &nref, b) < 0) {
            rc = hdd_error_nomem(err);
            goto done;
        }
        const char *t = strstr(r->id[3], "exp_window_tau_s=");
        if (t) tau = strtod(t + 17, NULL);
    }
    if (first == (size_t)-1) {
        rc = hdd_error_set(err, HDD_EPARSE, path, 0, "no dataset 58 FRF record (function type 4) in the file");
        goto done;
    }
    const hdd_uff58 *r0 = &u->rec[first];
    if ((rc = hdd_frf_set_create(r0->n, nresp, nref, 0, &f, err))) goto done;
    unsigned char *seen = hdd_mem_calloc(al, nresp * nref, 1);
    if (!seen) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    size_t ncoh = 0;
    for (size_t k = 0; k < u->n; k++) {
        const hdd_uff58 *r = &u->rec[k];
        if (r->func_type != HDD_UFF_FRF && r->func_type != HDD_UFF_COHERENCE) continue;
        char a[64], b[96];
        uff_labels(r, a, b);
        int o = find_label(resp, nresp, a), i = find_label(ref, nref, b);
        if (o < 0 || i < 0 || r->n != r0->n) continue; /* coherence of an FRF not given */
        size_t q = (size_t)o + nresp * (size_t)i;
        if (r->func_type == HDD_UFF_FRF) {
            if (seen[q]++) {
                hdd_mem_free(al, seen);
                rc = hdd_error_set(err, HDD_EPARSE, path, u->line[k], "UFF record %zu: FRF %s/%s given twice",
                                   u->record[k], a, b);
                goto done;
            }
            for (size_t j = 0; j < r->n; j++)
                f->H[j + r->n * q] = r->re[j] + I * r->im[j];
        } else {
            for (size_t j = 0; j < r->n; j++)
                f->coh[j + r->n * q] = r->re[j];
            ncoh++;
        }
    }
    for (size_t q = 0; q < nresp * nref; q++)
        if (!seen[q]) {
            rc = hdd_error_set(err, HDD_EPARSE, path, 0,
                               "the FRF of response %s on reference %s is missing (the FRF "
                               "matrix is %zu x %zu)",
                               resp[q % nresp], ref[q / nresp], nresp, nref);
            break;
        }
    hdd_mem_free(al, seen);
    if (rc) goto done;
    if (ncoh < nresp * nref) {
        hdd_mem_free(&f->alloc, f->coh);
        f->coh = NULL;
    }
    memcpy(f->freq_hz, r0->x, r0->n * sizeof(double));
    for (size_t k = 1; k < r0->n; k++)
        if (!(f->freq_hz[k] > f->freq_hz[k - 1])) {
            rc = hdd_error_set(err, HDD_EPARSE, path, u->line[first], "UFF record %zu: the frequency does not increase",
                               u->record[first]);
            goto done;
        }
    f->exp_tau_s = tau;
    set_labels(f, resp, ref); /* the strings (al's, the set's allocator) move */
    hdd_mem_free(al, resp);
    hdd_mem_free(al, ref);
    resp = ref = NULL;
    nresp = nref = 0;
    *out = f;
    f = NULL;
done:
    frf_free_names(al, resp, nresp);
    frf_free_names(al, ref, nref);
    hdd_frf_set_free(f);
    return rc;
}

int frf_input_open(const char *path, FILE **csv, hdd_uff_file **uff, hdd_error *err)
{
    *csv = NULL;
    *uff = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    char head[4096];
    size_t nh = fread(head, 1, sizeof head, fp);
    if (hdd_uff_sniff(head, nh)) {
        fclose(fp);
        return hdd_uff_read(path, uff, err);
    }
    rewind(fp);
    *csv = fp;
    return HDD_OK;
}

int hdd_frf_set_read(const char *path, hdd_frf_set **out, hdd_error *err)
{
    *out = NULL;
    FILE *fp;
    hdd_uff_file *u;
    int rc = frf_input_open(path, &fp, &u, err);
    if (rc) return rc;
    if (u) {
        rc = from_uff(path, u, out, err);
        hdd_uff_file_free(u);
        return rc;
    }
    rc = read_csv(path, fp, out, err);
    if (!rc && ferror(fp)) {
        rc = hdd_error_set(err, HDD_EIO, path, 0, "read error");
        hdd_frf_set_free(*out);
        *out = NULL;
    }
    fclose(fp);
    return rc;
}
