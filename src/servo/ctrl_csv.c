/* ctrl_csv.c: a user's discrete controller block from a CSV file (keys tfN.csv and ssN.csv,
 * docs/servo.md): the same coefficients the INI lists take, one table per file.
 *   transfer function: a header line, then rows "num_k,den_k" (k = 0, 1, ...: the coefficients of
 *     z^-k), a cell left empty where one list is shorter than the other (at its end only);
 *   state space: a header line, then n + 1 rows of n + 1 numbers: the first n rows are [A_i, B_i],
 *     the last is [C, D] (the system matrix [[A, B], [C, D]] row by row).
 * Blank lines are skipped. Errors (HDD_EPARSE) name the file and line. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "servo_internal.h"

#define LINE_MAX_CSV 8192

/* Splits line (modified) at commas into at most max cells; returns the number of cells. */
static size_t split(char *line, char **cell, size_t max)
{
    line[strcspn(line, "\r\n")] = '\0';
    size_t n = 0;
    char *p = line;
    for (;;) {
        if (n < max) cell[n] = p;
        n++;
        char *c = strchr(p, ',');
        if (!c) break;
        *c = '\0';
        p = c + 1;
    }
    for (size_t i = 0; i < n && i < max; i++) { /* trim */
        char *s = cell[i];
        while (*s == ' ' || *s == '\t') s++;
        char *e = s + strlen(s);
        while (e > s && (e[-1] == ' ' || e[-1] == '\t')) *--e = '\0';
        cell[i] = s;
    }
    return n;
}

static int blank(const char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    return *s == '\0' || *s == '\n' || *s == '\r';
}

/* A table file read row by row: its first non-blank line (the header) is skipped. */
typedef struct {
    FILE *f;
    long ln; /* lines read, for file:line messages */
    int header;
    char line[LINE_MAX_CSV];
} table_file;

static int table_open(table_file *t, const char *path, hdd_error *err)
{
    t->ln = 0;
    t->header = 1;
    t->f = fopen(path, "r");
    if (!t->f) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    return HDD_OK;
}

/* The next row after the header, split into cells (*nc of them, at most max kept in cell; the
 * cells point into t). Returns 0 at the end of the file. */
static int table_row(table_file *t, char **cell, size_t max, size_t *nc)
{
    while (fgets(t->line, sizeof t->line, t->f)) {
        t->ln++;
        if (blank(t->line)) continue;
        if (t->header) {
            t->header = 0;
            continue;
        }
        *nc = split(t->line, cell, max);
        return 1;
    }
    return 0;
}

int hdd_servo_read_tf_csv(const char *path, double **num, size_t *nb, double **den, size_t *na, hdd_error *err)
{
    *num = *den = NULL;
    *nb = *na = 0;
    table_file t;
    int rc = table_open(&t, path, err), ended[2] = {0, 0};
    if (rc) return rc;
    size_t cap = 0, nc;
    char *cell[3];
    const hdd_allocator *al = hdd_error_allocator(err); /* the arrays handed to the caller */
    while (table_row(&t, cell, 3, &nc)) {
        if (nc != 2) {
            rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "expected 'num,den' (two cells, one may be empty), got %zu",
                               nc);
            break;
        }
        if (*nb + 1 > cap) {
            size_t nc2 = cap ? 2 * cap : 16;
            double *a = hdd_mem_realloc(al, *num, nc2 * sizeof **num),
                   *b = a ? hdd_mem_realloc(al, *den, nc2 * sizeof **den) : NULL;
            if (a) *num = a;
            if (b) *den = b;
            if (!a || !b) {
                rc = hdd_error_nomem(err);
                break;
            }
            cap = nc2;
        }
        for (int k = 0; k < 2 && !rc; k++) {
            double *dst = k ? *den : *num;
            size_t *len = k ? na : nb;
            if (cell[k][0] == '\0') {
                ended[k] = 1;
                continue;
            }
            if (ended[k])
                rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "%s coefficient after an empty cell (only a list's end "
                                   "may be left empty)", k ? "den" : "num");
            else if (hdd_parse_real(cell[k], &dst[*len]))
                rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "'%s' is not a finite number", cell[k]);
            else
                (*len)++;
        }
        if (rc) break;
    }
    fclose(t.f);
    if (!rc && (*nb == 0 || *na == 0))
        rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "no %s coefficients (a header line, then rows 'num,den')",
                           *nb == 0 ? "num" : "den");
    if (rc) {
        hdd_mem_free(al, *num);
        hdd_mem_free(al, *den);
        *num = *den = NULL;
        *nb = *na = 0;
    }
    return rc;
}

int hdd_servo_read_ss_csv(const char *path, size_t nmax, size_t *n, double *A, double *B, double *C, double *D,
                          hdd_error *err)
{
    *n = 0;
    table_file t;
    int rc = table_open(&t, path, err);
    if (rc) return rc;
    size_t row = 0, w = 0, nc;
    char *cell[HDD_SERVO_MAX_ORDER + 2];
    while (table_row(&t, cell, HDD_SERVO_MAX_ORDER + 2, &nc)) {
        if (row == 0) {
            if (nc < 2 || nc - 1 > nmax) {
                rc = hdd_error_set(err, HDD_EPARSE, path, t.ln,
                                   "%zu columns: the rows [A_i, B_i] of an order-n block have n + 1 (n = 1..%zu)", nc,
                                   nmax);
                break;
            }
            w = nc;
        } else if (row > w - 1) {
            rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "more than %zu rows: [A, B] has %zu and [C, D] one", w, w - 1);
            break;
        }
        if (nc != w) {
            rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "%zu columns; the first row has %zu", nc, w);
            break;
        }
        const size_t ord = w - 1;
        for (size_t j = 0; j < w && !rc; j++) {
            double v;
            if (hdd_parse_real(cell[j], &v)) {
                rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "'%s' is not a finite number", cell[j]);
                break;
            }
            if (row < ord) {
                if (j < ord) A[row + j * ord] = v; /* column-major */
                else B[row] = v;
            } else {
                if (j < ord) C[j] = v;
                else *D = v;
            }
        }
        if (rc) break;
        row++;
    }
    fclose(t.f);
    if (!rc && w == 0) rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "no rows after the header line");
    if (!rc && row != w)
        rc = hdd_error_set(err, HDD_EPARSE, path, t.ln, "%zu rows after the header; an order-%zu block needs %zu ([A, B] "
                           "rows, then [C, D])", row, w - 1, w);
    if (!rc) *n = w - 1;
    return rc;
}
