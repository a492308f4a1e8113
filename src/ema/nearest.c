/* nearest.c: DOF matching by nearest coordinates for `hddyn correlate`: node tables
 * (node,x_m,y_m,z_m, the nodes.csv of hddyn modal or a test's geometry) and, for every node of
 * A's DOFs, the nearest node among those of B's DOFs (Euclidean distance in the tables' common
 * axes and unit); the DOF's direction is kept, so both sets must be in the same global axes. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/ema.h"

void hdd_node_table_free(hdd_node_table *t)
{
    if (!t) return;
    const hdd_allocator a = t->alloc;
    hdd_mem_free(&a, t->id);
    hdd_mem_free(&a, t->x);
    hdd_mem_free(&a, t);
}

int hdd_node_table_read(const char *path, hdd_node_table **out, hdd_error *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "r");
    if (!fp) return hdd_error_set(err, HDD_EPARSE, path, 0, "cannot open: %s", strerror(errno));
    hdd_node_table *t = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *t);
    char *line = NULL;
    size_t cap = 0, tcap = 0;
    long ln = 0;
    int rc = 0, header = 0;
    if (!t) rc = hdd_error_nomem(err);
    else
        t->alloc = *hdd_error_allocator(err);
    while (!rc && getline(&line, &cap, fp) >= 0) {
        ln++;
        char *p = line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p || *p == '#') continue;
        char *f[5];
        size_t n = 0;
        for (char *q = p; n < 5;) {
            f[n++] = q;
            char *c = strchr(q, ',');
            if (!c) break;
            *c = '\0';
            q = c + 1;
        }
        for (size_t k = 0; k < n; k++) {
            while (isspace((unsigned char)*f[k]))
                f[k]++;
            char *e = f[k] + strlen(f[k]);
            while (e > f[k] && isspace((unsigned char)e[-1]))
                *--e = '\0';
        }
        if (!header) {
            if (n != 4 || strcmp(f[0], "node") != 0) {
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "expected a header node,x_m,y_m,z_m");
                break;
            }
            header = 1;
            continue;
        }
        if (n != 4) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "%zu fields; node,x_m,y_m,z_m has 4", n);
            break;
        }
        if (t->n == tcap) {
            size_t nc = tcap ? 2 * tcap : 64;
            long *ni = hdd_mem_realloc(&t->alloc, t->id, nc * sizeof(long));
            if (ni) t->id = ni;
            double *nx = hdd_mem_realloc(&t->alloc, t->x, 3 * nc * sizeof(double));
            if (nx) t->x = nx;
            if (!ni || !nx) {
                rc = hdd_error_nomem(err);
                break;
            }
            tcap = nc;
        }
        char *end;
        errno = 0;
        long id = strtol(f[0], &end, 10);
        if (errno || end == f[0] || *end || id < 1) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "'%s' is not a node number", f[0]);
            break;
        }
        for (size_t k = 0; k < 3 && !rc; k++)
            if (hdd_parse_real(f[k + 1], &t->x[3 * t->n + k]))
                rc = hdd_error_set(err, HDD_EPARSE, path, ln, "column %zu: '%s' is not a finite number", k + 2,
                                   f[k + 1]);
        if (rc) break;
        for (size_t q = 0; q < t->n && !rc; q++)
            if (t->id[q] == id) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "node %ld is listed twice", id);
        if (rc) break;
        t->id[t->n++] = id;
    }
    if (!rc && ferror(fp)) rc = hdd_error_set(err, HDD_EIO, path, ln, "read error");
    if (!rc && !t->n) rc = hdd_error_set(err, HDD_EPARSE, path, ln, "no nodes");
    free(line);
    fclose(fp);
    if (rc) {
        hdd_node_table_free(t);
        return rc;
    }
    *out = t;
    return 0;
}

static long find(const hdd_node_table *t, long id)
{
    for (size_t q = 0; q < t->n; q++)
        if (t->id[q] == id) return (long)q;
    return -1;
}

int hdd_correlate_nearest(const hdd_mode_set *a, const hdd_node_table *ta, const char *ta_name, const hdd_mode_set *b,
                          const hdd_node_table *tb, const char *tb_name, double max_dist, long *b_node, double *dist,
                          hdd_error *err)
{
    /* the candidates: B's DOF nodes that have coordinates */
    size_t nc = 0;
    long *cand = hdd_mem_malloc(hdd_error_allocator(err), (b->ndof + 1) * sizeof(long));
    if (!cand) return hdd_error_nomem(err);
    for (size_t j = 0; j < b->ndof; j++) {
        long q = find(tb, b->dof[j].node);
        if (q < 0) {
            hdd_mem_free(hdd_error_allocator(err), cand);
            return hdd_error_set(err, HDD_EPARSE, tb_name, 0, "node %ld of B's DOFs has no coordinates here",
                                 b->dof[j].node);
        }
        size_t k = 0;
        while (k < nc && cand[k] != q)
            k++;
        if (k == nc) cand[nc++] = q;
    }
    int rc = 0;
    for (size_t i = 0; i < a->ndof && !rc; i++) {
        long p = find(ta, a->dof[i].node);
        if (p < 0) {
            rc = hdd_error_set(err, HDD_EPARSE, ta_name, 0, "node %ld of A's DOFs has no coordinates here",
                               a->dof[i].node);
            break;
        }
        double best = HUGE_VAL;
        long bq = -1;
        for (size_t k = 0; k < nc; k++) {
            const double *x = ta->x + 3 * p, *y = tb->x + 3 * cand[k];
            double d =
                sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) + (x[2] - y[2]) * (x[2] - y[2]));
            if (d < best) {
                best = d;
                bq = cand[k];
            }
        }
        if (bq < 0) {
            rc = hdd_error_set(err, HDD_EPARSE, tb_name, 0, "B has no DOF to match");
            break;
        }
        if (max_dist >= 0 && best > max_dist) {
            rc = hdd_error_set(err, HDD_EPARSE, ta_name, 0,
                               "node %ld of A lies %g from the nearest node of B (%ld), over correlate.max_distance = "
                               "%g",
                               a->dof[i].node, best, tb->id[bq], max_dist);
            break;
        }
        b_node[i] = tb->id[bq];
        dist[i] = best;
    }
    hdd_mem_free(hdd_error_allocator(err), cand);
    return rc;
}
