/* write_plot.c: picture of one mode shape with PLplot (pngcairo / svgcairo): the deformed
 * mesh (colour) over the undeformed one (grey), left in an oblique 3D view (plw3d, plline3),
 * right projected at true aspect on the model's main plane (the two axes of largest extent),
 * or side-on when the mode moves mostly across that plane.
 * The drawn displacement is the shape (largest translation 1) times plot_scale times the
 * model's size. PLplot keeps process-global stream tables: calls are serialised here. */
#include <math.h>
#include <plplot/plplot.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/io.h"
#include "hddyn/plot.h"

#include "fe/write_internal.h"
#include "plot/plot_internal.h"


/* cmap0 entries used */
enum { C_BG = 0, C_AXES = 1, C_UNDEF = 2, C_DEF = 3, C_MASS = 4, NCOL = 5 };
static const PLINT cr[NCOL] = {255, 0, 175, 0, 213};
static const PLINT cg[NCOL] = {255, 0, 175, 114, 94};
static const PLINT cb[NCOL] = {255, 0, 175, 178, 0};

/* The drawing of a mesh: its distinct edges (an edge shared by two shells is drawn once)
 * chained into trails, so that a plot costs one PLplot call per trail rather than one per
 * element side: a 120 x 120 quad mesh is 28,800 edges in a few hundred trails. */
typedef struct geom {
    hdd_allocator alloc; /* of the geom_build call: the arrays below */
    size_t ntrail, npt, maxlen;
    size_t *trail_start; /* ntrail + 1 offsets into trail_node */
    size_t *trail_node;  /* node indices along each trail */
    size_t *pt;          /* node indices of point elements */
    PLFLT *bx, *by;      /* maxlen coordinates: the one buffer of every trail drawn */
} geom;

static void geom_free(geom *g)
{
    const hdd_allocator *a = &g->alloc;
    HDD_MEM_FREE_ALL(a, g->trail_start, g->trail_node, g->pt, g->bx, g->by);
}

static int cmp_edge(const void *pa, const void *pb)
{
    const size_t *a = pa, *b = pb;
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return (a[1] > b[1]) - (a[1] < b[1]);
}

/* Meshes with more distinct edges than this draw their undeformed reference as its outline
 * (shell sides that belong to one element, and every line element): the deformed mesh is
 * drawn whole over it, and the grey interior of a large mesh only doubled the cost. */
#define OUTLINE_ABOVE 2000

/* The distinct edges (node pairs, smaller index first, sorted) of the mesh's lines and
 * element sides, and its point elements. outline != 0 keeps only the outline edges (above).
 * *ntotal is the number of distinct edges of the whole mesh. */
static int collect_edges(const hdd_fe_model *m, int outline, size_t **edge, size_t *nedge, size_t *ntotal, geom *g,
                         hdd_error *err)
{
    hdd_fe_idmap map;
    int rc = hdd_fe_idmap_build(m, &map, err);
    if (rc) return rc;
    size_t ns = 0, np = 0;
    for (size_t e = 0; e < m->nelems; e++) {
        int n = m->elems[e].nnode;
        if (n == 1) np++;
        else ns += n == 2 ? 1 : (size_t)n;
    }
    const hdd_allocator *al = &g->alloc;
    size_t *ed = hdd_mem_malloc(al, (3 * ns + 3) * sizeof *ed); /* (a, b, line element?) */
    g->pt = hdd_mem_malloc(al, (np + 1) * sizeof *g->pt);
    if (!ed || !g->pt) {
        hdd_mem_free(al, ed);
        hdd_fe_idmap_free(&map);
        return hdd_error_nomem(err);
    }
    size_t k = 0;
    for (size_t e = 0; e < m->nelems; e++) {
        const hdd_fe_element *el = &m->elems[e];
        long idx[4];
        for (int j = 0; j < el->nnode; j++) {
            idx[j] = hdd_fe_idmap_find(&map, el->node[j]);
            if (idx[j] < 0) {
                hdd_mem_free(al, ed);
                hdd_fe_idmap_free(&map);
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "element %ld names node %ld, which is not defined",
                                     el->id, el->node[j]);
            }
        }
        if (el->nnode == 1) {
            g->pt[g->npt++] = (size_t)idx[0];
            continue;
        }
        int sides = el->nnode == 2 ? 1 : el->nnode;
        for (int j = 0; j < sides; j++) {
            size_t a = (size_t)idx[j], b = (size_t)idx[(j + 1) % el->nnode];
            if (a == b) continue;
            ed[3 * k] = a < b ? a : b;
            ed[3 * k + 1] = a < b ? b : a;
            ed[3 * k + 2] = el->nnode == 2;
            k++;
        }
    }
    hdd_fe_idmap_free(&map);
    qsort(ed, k, 3 * sizeof *ed, cmp_edge);
    /* distinct edges, pairs (a, b); with outline, only those seen once or from a line element */
    size_t u = 0, total = 0;
    for (size_t i = 0; i < k;) {
        size_t j = i + 1;
        int line = ed[3 * i + 2] != 0;
        while (j < k && ed[3 * j] == ed[3 * i] && ed[3 * j + 1] == ed[3 * i + 1]) line |= ed[3 * j++ + 2] != 0;
        total++;
        if (!outline || line || j - i == 1) {
            ed[2 * u] = ed[3 * i];
            ed[2 * u + 1] = ed[3 * i + 1];
            u++;
        }
        i = j;
    }
    *edge = ed;
    *nedge = u;
    if (ntotal) *ntotal = total;
    return HDD_OK;
}

/* Chains the edges into trails: from a node of odd remaining degree first (where a trail
 * must end), else any node with an unused edge, walk unused edges until none is left at the
 * current node. Every edge is drawn exactly once. */
static int geom_build(const hdd_fe_model *m, int outline, geom *g, size_t *ntotal, hdd_error *err)
{
    memset(g, 0, sizeof *g);
    g->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &g->alloc;
    size_t *ed = NULL, ne = 0, nn = m->nnodes;
    int rc = collect_edges(m, outline, &ed, &ne, ntotal, g, err);
    if (rc) {
        geom_free(g); /* g->pt */
        return rc;
    }
    size_t *deg = hdd_mem_calloc(a, nn + 1, sizeof *deg), *adj = hdd_mem_malloc(a, (2 * ne + 1) * sizeof *adj);
    size_t *fill = hdd_mem_calloc(a, nn + 1, sizeof *fill), *cur = hdd_mem_malloc(a, (nn + 1) * sizeof *cur);
    unsigned char *used = hdd_mem_calloc(a, ne + 1, 1);
    g->trail_start = hdd_mem_malloc(a, (ne + 2) * sizeof *g->trail_start);
    g->trail_node = hdd_mem_malloc(a, (2 * ne + 1) * sizeof *g->trail_node);
    if (!deg || !adj || !fill || !cur || !used || !g->trail_start || !g->trail_node) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    /* adjacency in CSR form: deg[v] .. deg[v+1] index adj, which holds edge numbers */
    for (size_t i = 0; i < ne; i++) {
        deg[ed[2 * i] + 1]++;
        deg[ed[2 * i + 1] + 1]++;
    }
    for (size_t v = 0; v < nn; v++) deg[v + 1] += deg[v];
    for (size_t i = 0; i < ne; i++)
        for (int t = 0; t < 2; t++) {
            size_t v = ed[2 * i + (size_t)t];
            adj[deg[v] + fill[v]++] = i;
        }
    /* fill[v] now counts the unused edges at v; cur[v] is where the scan of v's edges resumes
     * (the edges before it are used), so the walk is linear in the edges */
    for (size_t v = 0; v < nn; v++) cur[v] = deg[v];
    size_t nt = 0, w = 0;
    for (int pass = 0; pass < 2; pass++)
        for (size_t v0 = 0; v0 < nn; v0++) {
            while (fill[v0] > 0 && (pass == 1 || fill[v0] % 2 == 1)) {
                g->trail_start[nt++] = w;
                size_t v = v0, len = 1;
                g->trail_node[w++] = v;
                for (;;) {
                    size_t e = SIZE_MAX;
                    while (cur[v] < deg[v + 1] && used[adj[cur[v]]]) cur[v]++;
                    if (cur[v] < deg[v + 1]) e = adj[cur[v]];
                    if (e == SIZE_MAX) break;
                    used[e] = 1;
                    size_t x = ed[2 * e] == v ? ed[2 * e + 1] : ed[2 * e];
                    fill[v]--;
                    fill[x]--;
                    g->trail_node[w++] = x;
                    len++;
                    v = x;
                }
                if (len > g->maxlen) g->maxlen = len;
            }
        }
    g->trail_start[nt] = w;
    g->ntrail = nt;
    size_t nb = g->maxlen > g->npt ? g->maxlen : g->npt;
    g->bx = hdd_mem_malloc(a, (nb + 1) * sizeof *g->bx);
    g->by = hdd_mem_malloc(a, (nb + 1) * sizeof *g->by);
    if (!g->bx || !g->by) rc = hdd_error_nomem(err);
done:
    HDD_MEM_FREE_ALL(a, ed, deg, adj, fill, cur, used);
    if (rc) geom_free(g);
    return rc;
}

/* coordinates of node i, displaced by s * shape */
static void pos(const hdd_fe_model *m, const double *u, double s, size_t i, double p[3])
{
    for (int d = 0; d < 3; d++) p[d] = m->nodes[i].x[d] + (u ? s * u[6 * i + (size_t)d] : 0.0);
}

/* The oblique 3D view as a plain 2D projection (the transformation of PLplot's plw3d:
 * the world box scaled to base lengths bx, by and height bz, turned by the azimuth az about
 * z and tilted by the altitude alt), so that a trail is one plline call; plline3 would
 * clip and draw it segment by segment. */
typedef struct view3 {
    double cx, cy, zmin;          /* box centre in x, y; bottom in z */
    double cxx, cxy, cyx, cyy, cyz; /* world -> view coefficients */
} view3;

static view3 view3_make(double bx, double by, double bz, const double lo[3], const double hi[3], double alt_deg,
                        double az_deg)
{
    /* a direction without extent (a flat mesh moving in its plane) contributes nothing */
    const double dtr = M_PI / 180, sx = hi[0] > lo[0] ? bx / (hi[0] - lo[0]) : 0,
                 sy = hi[1] > lo[1] ? by / (hi[1] - lo[1]) : 0, sz = hi[2] > lo[2] ? bz / (hi[2] - lo[2]) : 0;
    const double saz = sin(az_deg * dtr), caz = cos(az_deg * dtr), salt = sin(alt_deg * dtr), calt = cos(alt_deg * dtr);
    view3 v = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2], sx * caz, -sy * saz, sx * saz * salt, sy * caz * salt,
               sz * calt};
    return v;
}

static void view3_project(const view3 *v, const double p[3], PLFLT *X, PLFLT *Y)
{
    const double x = p[0] - v->cx, y = p[1] - v->cy;
    *X = x * v->cxx + y * v->cxy;
    *Y = x * v->cyx + y * v->cyy + (p[2] - v->zmin) * v->cyz;
}

/* Draws every trail (v != NULL: in the oblique view, else projected on axes ax, ay) and the
 * point elements. */
static void draw(const hdd_fe_model *m, const geom *g, const double *u, double s, const view3 *v, int ax, int ay)
{
    for (size_t t = 0; t < g->ntrail; t++) {
        size_t n = 0;
        for (size_t q = g->trail_start[t]; q < g->trail_start[t + 1]; q++, n++) {
            double a[3];
            pos(m, u, s, g->trail_node[q], a);
            if (v) view3_project(v, a, &g->bx[n], &g->by[n]);
            else {
                g->bx[n] = a[ax];
                g->by[n] = a[ay];
            }
        }
        plline((PLINT)n, g->bx, g->by);
    }
    for (size_t q = 0; q < g->npt; q++) {
        double a[3];
        pos(m, u, s, g->pt[q], a);
        if (v) view3_project(v, a, &g->bx[q], &g->by[q]);
        else {
            g->bx[q] = a[ax];
            g->by[q] = a[ay];
        }
    }
    if (g->npt) plpoin((PLINT)g->npt, g->bx, g->by, 4);
}

/* The drawing's frame: the undeformed model's extents lo..hi, widened by the largest
 * displacement s = plot_scale x size and a margin into dlo..dhi. */
typedef struct mode_frame {
    double lo[3], hi[3], dlo[3], dhi[3];
    double size, s;
    int ax, ay; /* the axes of the right panel's projection */
} mode_frame;

/* The main plane holds the two axes of largest extent, in axis order; a mode that moves mostly
 * across it is seen side-on instead: the longest axis against the direction of motion. */
static void frame_choose_plane(mode_frame *fr, const double *u, size_t nnodes)
{
    const double *lo = fr->lo, *hi = fr->hi;
    int thin = 2;
    for (int d = 0; d < 3; d++)
        if (hi[d] - lo[d] < hi[thin] - lo[thin]) thin = d;
    int ax = thin == 0 ? 1 : 0, ay = thin == 2 ? 1 : 2;
    double mot[3] = {0, 0, 0};
    for (size_t i = 0; i < nnodes; i++)
        for (int d = 0; d < 3; d++) mot[d] += fabs(u[6 * i + (size_t)d]);
    if (mot[thin] > mot[ax] && mot[thin] > mot[ay]) {
        int longest = hi[ax] - lo[ax] >= hi[ay] - lo[ay] ? ax : ay;
        ax = longest < thin ? longest : thin;
        ay = longest < thin ? thin : longest;
    }
    fr->ax = ax;
    fr->ay = ay;
}

static void frame_make(mode_frame *fr, const hdd_fe_model *m, const double *u, double plot_scale)
{
    for (int d = 0; d < 3; d++) fr->lo[d] = fr->hi[d] = m->nodes[0].x[d];
    for (size_t i = 0; i < m->nnodes; i++)
        for (int d = 0; d < 3; d++) {
            if (m->nodes[i].x[d] < fr->lo[d]) fr->lo[d] = m->nodes[i].x[d];
            if (m->nodes[i].x[d] > fr->hi[d]) fr->hi[d] = m->nodes[i].x[d];
        }
    double size = 0;
    for (int d = 0; d < 3; d++) size = fmax(size, fr->hi[d] - fr->lo[d]);
    if (!(size > 0)) size = 1.0;
    fr->size = size;
    fr->s = plot_scale * size;
    for (int d = 0; d < 3; d++) {
        fr->dlo[d] = fr->lo[d] - fr->s - 0.02 * size;
        fr->dhi[d] = fr->hi[d] + fr->s + 0.02 * size;
    }
    frame_choose_plane(fr, u, m->nnodes);
}

/* Left panel: the oblique 3D view in a box proportional to the drawing's extents, an axis triad
 * at the lower corner instead of a tick box (which crowds a small panel), the title. */
static void panel_oblique(const hdd_fe_model *m, const geom *g, const geom *gref, const double *u,
                          const mode_frame *fr, int dense, const char *title)
{
    pladv(1);
    plvpor(0.0, 1.0, 0.0, 0.9);
    double ext[3], emax = 0;
    for (int d = 0; d < 3; d++) {
        ext[d] = fr->dhi[d] - fr->dlo[d];
        emax = fmax(emax, ext[d]);
    }
    double bx = fmax(ext[0] / emax, 0.05), by = fmax(ext[1] / emax, 0.05), bz = fmax(ext[2] / emax, 0.05);
    double R = 0.5 * sqrt(bx * bx + by * by + bz * bz);
    plwind(-R, R, -0.75 * R, 1.25 * R);
    const view3 v3 = view3_make(bx, by, bz, fr->dlo, fr->dhi, 30.0, -55.0);
    plcol0(C_AXES);
    plwidth(1.0);
    double tri = 0.15 * emax;
    static const char *const lab[3] = {"x", "y", "z"};
    for (int d = 0; d < 3; d++) {
        double a[3] = {fr->dlo[0], fr->dlo[1], fr->dlo[2]}, b[3] = {fr->dlo[0], fr->dlo[1], fr->dlo[2]};
        b[d] += tri;
        PLFLT x[2], y[2];
        view3_project(&v3, a, &x[0], &y[0]);
        view3_project(&v3, b, &x[1], &y[1]);
        plline(2, x, y);
        plptex(x[1], y[1], x[1] - x[0], y[1] - y[0], -0.3, lab[d]);
    }
    plcol0(C_UNDEF);
    plwidth(1.0);
    draw(m, gref, NULL, 0, &v3, 0, 0);
    plcol0(C_DEF);
    plwidth(dense ? 0.5 : 2.0); /* a dense mesh in thin lines */
    draw(m, g, u, fr->s, &v3, 0, 0);
    plcol0(C_AXES);
    plmtex("t", 1.0, 0.5, 0.5, title);
}

/* Right panel: the projection on the main plane at true aspect, with axes in the model's units. */
static void panel_projection(const hdd_fe_model *m, const geom *g, const geom *gref, const double *u,
                             const mode_frame *fr, int dense, hdd_fe_units units)
{
    static const char *const axname[3] = {"x", "y", "z"};
    const int ax = fr->ax, ay = fr->ay;
    pladv(2);
    double w = fr->dhi[ax] - fr->dlo[ax], h = fr->dhi[ay] - fr->dlo[ay];
    plvpor(0.12, 0.95, 0.12, 0.88);
    plvasp(h / w);
    plwind(fr->dlo[ax], fr->dhi[ax], fr->dlo[ay], fr->dhi[ay]);
    plcol0(C_AXES);
    plwidth(1.0);
    double yd = hdd_plot_frame(fr->dlo[ax], fr->dhi[ax], 0, fr->dlo[ay], fr->dhi[ay], 0, 0, NULL, NULL, NULL);
    char xl[64], yl[64], tl[96];
    const hdd_fe_unit_labels *ul = hdd_fe_units_labels(units);
    if (ul->length[0]) {
        snprintf(xl, sizeof xl, "%s (%s)", axname[ax], ul->length);
        snprintf(yl, sizeof yl, "%s (%s)", axname[ay], ul->length);
    } else { /* a deck has no unit system of its own */
        snprintf(xl, sizeof xl, "%s (consistent units)", axname[ax]);
        snprintf(yl, sizeof yl, "%s (consistent units)", axname[ay]);
    }
    snprintf(tl, sizeof tl, "projection on %s-%s (grey: undeformed)", axname[ax], axname[ay]);
    pllab(xl, "", tl);
    plmtex("l", yd, 0.5, 0.5, yl);
    plcol0(C_UNDEF);
    draw(m, gref, NULL, 0, NULL, ax, ay);
    plcol0(C_DEF);
    plwidth(dense ? 0.5 : 2.0); /* a dense mesh in thin lines */
    draw(m, g, u, fr->s, NULL, ax, ay);
}

int hdd_fe_plot_mode(const char *path, const char *format_hint, const hdd_fe_model *m, const hdd_fe_modes *r,
                     size_t k, const hdd_fe_write_opts *o, hdd_error *err)
{
    if (k >= r->nmodes) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "mode %zu of %zu", k + 1, r->nmodes);
    if (r->nnodes != m->nnodes || m->nnodes == 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "mode shapes have %zu nodes, the model %zu", r->nnodes,
                             m->nnodes);
    const double *u = r->shape + 6 * r->nnodes * k;
    if (!hdd_all_finite(u, 6 * r->nnodes) || !isfinite(r->freq_hz[k]))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "mode %zu holds NaN or Inf", k + 1);
    hdd_fe_write_opts def;
    if (!o) {
        hdd_fe_write_opts_default(&def);
        o = &def;
    }
    const char *hint = format_hint ? format_hint : "x.png";
    const char *dev = strstr(hint, ".svg") ? "svgcairo" : "pngcairo";
    geom g, gout, *gref = &g; /* gref: the undeformed reference, the outline of a large mesh */
    size_t nedges = 0;
    int rc = geom_build(m, 0, &g, &nedges, err);
    if (rc) return rc;
    memset(&gout, 0, sizeof gout);
    if (nedges > OUTLINE_ABOVE) {
        if ((rc = geom_build(m, 1, &gout, NULL, err))) {
            geom_free(&g);
            return rc;
        }
        gref = &gout;
    }
    mode_frame fr;
    frame_make(&fr, m, u, o->plot_scale);

    plot_lock_take();
    PLINT strm;
    plmkstrm(&strm);
    if (strm < 0) {
        plot_lock_release();
        geom_free(&g);
        geom_free(&gout);
        return hdd_error_set(err, HDD_EIO, path, 0, "PLplot: no free stream");
    }
    plsdev(dev);
    plsfnam(path);
    plspage(0, 0, o->plot_width > 0 ? o->plot_width : 1200, o->plot_height > 0 ? o->plot_height : 600, 0, 0);
    plscmap0(cr, cg, cb, NCOL);
    plssub(2, 1);
    plinit();
    plfontld(1);
    plschr(0, 0.8);
    plssym(0, 0.6); /* point masses as small circles */

    char title[160], f[48];
    hdd_fmt_real_plain(f, sizeof f, r->freq_hz[k], 6);
    snprintf(title, sizeof title, "mode %zu: %s Hz%s", k + 1, f, r->rigid && r->rigid[k] ? " (rigid-body)" : "");
    const int dense = nedges > OUTLINE_ABOVE;
    panel_oblique(m, &g, gref, u, &fr, dense, title);
    panel_projection(m, &g, gref, u, &fr, dense, o->units);
    plend1();
    plot_lock_release();
    geom_free(&g);
    geom_free(&gout);
    FILE *chk = fopen(path, "rb");
    if (!chk) return hdd_error_set(err, HDD_EIO, path, 0, "PLplot wrote no file");
    fclose(chk);
    return 0;
}
