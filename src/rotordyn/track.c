/* track.c: the Campbell diagram: modes over a speed range with branches tracked by the modal
 * assurance criterion between neighbouring speeds (Allemang and Brown 1982; the usual
 * practice in rotordynamics codes), so that crossing forward and backward branches are not
 * swapped the way a sort by frequency swaps them, and veering branches (an avoided crossing of
 * coupled modes, whose shapes exchange character) are not joined by character across the gap.
 * A step between two speeds that the MAC cannot decide (two coupled modes swap their order or
 * share their shapes while a match is below opts.track_resolved) is bisected, solving at the
 * midpoint, up to opts.track_refine times; a step still unresolved then is flagged
 * (hdd_rd_campbell.undecided), never silently guessed. (rotordyn.h, docs/theory.md 11.6) */
#include <math.h>
#include <string.h>

#include "internal.h"

/* two modes of one solution closer in wd than this (relative) are a degenerate pair: which of them
 * continues which branch is then immaterial */
#define TRACK_DEGENERATE 1e-6

double hdd_rotordyn_mac(size_t n, const double *are, const double *aim, const double *bre, const double *bim)
{
    double cr = 0, ci = 0, na = 0, nb = 0;
    for (size_t i = 0; i < n; i++) {
        /* conj(a) b */
        cr += are[i] * bre[i] + aim[i] * bim[i];
        ci += are[i] * bim[i] - aim[i] * bre[i];
        na += are[i] * are[i] + aim[i] * aim[i];
        nb += bre[i] * bre[i] + bim[i] * bim[i];
    }
    return na > 0 && nb > 0 ? (cr * cr + ci * ci) / (na * nb) : 0;
}

void hdd_rd_campbell_free(hdd_rd_campbell *c)
{
    if (!c) return;
    const hdd_allocator a = c->alloc;
    if (c->at)
        for (size_t k = 0; k < c->nspeeds; k++)
            rd_modes_clear(&c->at[k]);
    HDD_MEM_FREE_ALL(&a, c->at, c->branch, c->undecided, c);
}

/* the tracker's workspace, made once per Campbell diagram */
typedef struct track_ws {
    hdd_rotordyn_plan *p;
    size_t nm, ndof, depth_max;
    double *mac;                    /* nm x nm */
    unsigned char *used_a, *used_b; /* nm */
    unsigned char *deg_a, *deg_b;   /* nm: the mode has a degenerate partner */
    hdd_rd_modes *mid;              /* depth_max solutions at the bisection midpoints */
    long *maps;                     /* depth_max levels x 2 maps of nm */
    double mac_min;                 /* the least MAC of the matches kept */
    double step_min;                /* the least MAC of match()'s last matching */
    size_t nsolves;
} track_ws;

/* flags[i] = 1 for each mode of m that has a degenerate partner */
static void mark_degenerate(const hdd_rd_modes *m, unsigned char *flags)
{
    memset(flags, 0, m->nmodes ? m->nmodes : 1);
    for (size_t i = 0; i + 1 < m->nmodes; i++) /* ascending wd: partners are neighbours */
        if (fabs(m->wd[i + 1] - m->wd[i]) <= TRACK_DEGENERATE * m->wd[i + 1]) flags[i] = flags[i + 1] = 1;
}

/* Greedy MAC matching of the modes of a (the lower speed) to those of b: map[j] = the mode of a
 * that mode j of b continues, or -1. Returns 1 when the step is resolved: no two matched pairs of
 * non-degenerate modes, the weaker of the two matches m < track_resolved, either swap their order
 * in wd or exchange their shapes (a cross MAC of at least half the correlation lost, (1 - m) / 2,
 * as the modes of a veering do: there the cross MAC is 1 - m). A mode with a degenerate partner
 * is left out: its shape is any combination of the pair's, and its MAC says nothing. */
static int match(track_ws *w, const hdd_rd_modes *a, const hdd_rd_modes *b, long *map)
{
    const size_t nm = w->nm, ndof = w->ndof;
    const double track_mac = w->p->o.track_mac, ratio = w->p->o.track_ratio, res = w->p->o.track_resolved;
    double *mac = w->mac;
    for (size_t i = 0; i < a->nmodes; i++)
        for (size_t j = 0; j < b->nmodes; j++)
            mac[i + nm * j] = fmax(a->wd[i], b->wd[j]) > ratio * fmin(a->wd[i], b->wd[j])
                                  ? 0 /* not the same mode */
                                  : hdd_rotordyn_mac(ndof, a->shape_re + i * ndof, a->shape_im + i * ndof,
                                                     b->shape_re + j * ndof, b->shape_im + j * ndof);
    w->step_min = 1;
    memset(w->used_a, 0, nm);
    memset(w->used_b, 0, nm);
    mark_degenerate(a, w->deg_a);
    mark_degenerate(b, w->deg_b);
    for (size_t j = 0; j < b->nmodes; j++)
        map[j] = -1;
    size_t npairs = a->nmodes < b->nmodes ? a->nmodes : b->nmodes;
    for (size_t t = 0; t < npairs; t++) {
        double best = -1;
        size_t bi = 0, bj = 0;
        for (size_t i = 0; i < a->nmodes; i++) {
            if (w->used_a[i]) continue;
            for (size_t j = 0; j < b->nmodes; j++)
                if (!w->used_b[j] && mac[i + nm * j] > best) {
                    best = mac[i + nm * j];
                    bi = i;
                    bj = j;
                }
        }
        if (best < track_mac || best <= 0) break; /* the rest are different modes */
        w->used_a[bi] = w->used_b[bj] = 1;
        map[bj] = (long)bi;
        if (best < w->step_min) w->step_min = best;
    }
    for (size_t j1 = 0; j1 < b->nmodes; j1++) {
        if (map[j1] < 0 || w->deg_b[j1]) continue;
        size_t i1 = (size_t)map[j1];
        if (w->deg_a[i1]) continue;
        for (size_t j2 = j1 + 1; j2 < b->nmodes; j2++) {
            if (map[j2] < 0 || w->deg_b[j2]) continue;
            size_t i2 = (size_t)map[j2];
            if (w->deg_a[i2]) continue;
            double straight = fmin(mac[i1 + nm * j1], mac[i2 + nm * j2]);
            if (straight >= res) continue;
            int swap = (a->wd[i1] < a->wd[i2]) != (b->wd[j1] < b->wd[j2]);
            if (swap || fmax(mac[i1 + nm * j2], mac[i2 + nm * j1]) >= 0.5 * (1 - straight)) return 0;
        }
    }
    return 1;
}

/* map (for the modes of b) from a to b through bisection while unresolved; *undecided = 1 when
 * depth_max bisections did not resolve it (map is then the matching of the last sub-step) */
static int connect(track_ws *w, const hdd_rd_modes *a, const hdd_rd_modes *b, size_t depth, long *map, int *undecided,
                   hdd_error *err)
{
    int resolved = match(w, a, b, map);
    if (resolved || depth >= w->depth_max) { /* this matching is kept */
        w->mac_min = fmin(w->mac_min, w->step_min);
        if (!resolved) *undecided = 1;
        return HDD_OK;
    }
    hdd_rd_modes *mid = &w->mid[depth];
    int rc = hdd_rotordyn_solve(w->p, 0.5 * (a->omega + b->omega), mid, err);
    if (rc) return rc;
    w->nsolves++;
    long *left = w->maps + 2 * depth * w->nm, *right = left + w->nm;
    if ((rc = connect(w, a, mid, depth + 1, left, undecided, err))) return rc;
    if ((rc = connect(w, mid, b, depth + 1, right, undecided, err))) return rc;
    for (size_t j = 0; j < b->nmodes; j++)
        map[j] = right[j] >= 0 ? left[right[j]] : -1;
    return HDD_OK;
}

int hdd_rotordyn_campbell(hdd_rotordyn_plan *p, const double *omega, size_t nspeeds,
                          const volatile hdd_cancel_flag *cancel, hdd_rd_campbell **outp, hdd_error *err)
{
    *outp = NULL;
    const hdd_allocator *a = hdd_error_allocator(err); /* the diagram and the tracker's workspace */
    hdd_rd_campbell *out = hdd_mem_calloc(a, 1, sizeof *out);
    if (!out) return hdd_error_nomem(err);
    out->alloc = *a;
    size_t nm = hdd_rotordyn_plan_nmodes(p), ndof = hdd_rotordyn_plan_ndof(p), nmx = nm ? nm : 1;
    track_ws w = {.p = p, .nm = nm, .ndof = ndof, .depth_max = p->o.track_refine, .mac_min = 1};
    out->nspeeds = nspeeds;
    out->nmodes = nm;
    out->at = hdd_mem_calloc(a, nspeeds ? nspeeds : 1, sizeof(hdd_rd_modes));
    out->branch = hdd_mem_calloc(a, (nspeeds ? nspeeds : 1) * nmx, sizeof(size_t));
    out->undecided = hdd_mem_calloc(a, nspeeds ? nspeeds : 1, 1);
    w.mac = hdd_mem_malloc(a, nmx * nmx * sizeof(double));
    w.used_a = hdd_mem_malloc(a, nmx);
    w.used_b = hdd_mem_malloc(a, nmx);
    w.deg_a = hdd_mem_malloc(a, nmx);
    w.deg_b = hdd_mem_malloc(a, nmx);
    w.mid = hdd_mem_calloc(a, w.depth_max ? w.depth_max : 1, sizeof(hdd_rd_modes));
    w.maps = hdd_mem_malloc(a, (w.depth_max ? 2 * w.depth_max : 1) * nmx * sizeof(long));
    long *map = hdd_mem_malloc(a, nmx * sizeof(long));
    int rc = HDD_OK;
    if (!out->at || !out->branch || !out->undecided || !w.mac || !w.used_a || !w.used_b || !w.deg_a || !w.deg_b ||
        !w.mid || !w.maps || !map) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for %zu speeds", nspeeds);
        goto done;
    }
    for (size_t d = 0; d < w.depth_max; d++)
        if ((rc = rd_modes_init(a, nm, ndof, &w.mid[d], err))) goto done;
    for (size_t k = 0; k < nspeeds; k++)
        if ((rc = rd_modes_init(&out->alloc, nm, ndof, &out->at[k], err))) goto done;
    for (size_t k = 0; k < nspeeds; k++) {
        if (cancel && *cancel) {
            rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted");
            goto done;
        }
        hdd_rd_modes *cur = &out->at[k];
        if ((rc = hdd_rotordyn_solve(p, omega[k], cur, err))) goto done;
        size_t *bc = out->branch + k * nm;
        if (k == 0) {
            for (size_t j = 0; j < cur->nmodes; j++)
                bc[j] = j;
            out->nbranches = cur->nmodes;
            continue;
        }
        const size_t *bp = out->branch + (k - 1) * nm;
        int und = 0;
        if ((rc = connect(&w, &out->at[k - 1], cur, 0, map, &und, err))) goto done;
        if (und) {
            out->undecided[k] = 1;
            out->nundecided++;
        }
        for (size_t j = 0; j < cur->nmodes; j++)
            bc[j] = map[j] >= 0 ? bp[map[j]] : out->nbranches++;
    }
    out->mac_min = w.mac_min;
    out->nrefine = w.nsolves;
done:
    if (w.mid)
        for (size_t d = 0; d < w.depth_max; d++)
            rd_modes_clear(&w.mid[d]);
    HDD_MEM_FREE_ALL(a, w.mid, w.maps, w.mac, w.used_a, w.used_b, w.deg_a, w.deg_b, map);
    if (rc)
        hdd_rd_campbell_free(out);
    else
        *outp = out;
    return rc;
}
