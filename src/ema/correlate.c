/* correlate.c: correlation of two mode sets: the modal assurance criterion
 *     MAC(a, b) = |a^H b|^2 / ((a^H a)(b^H b))
 * on the DOFs the sets share (Allemang, Sound and Vibration 2003), pairs by decreasing MAC,
 * frequency differences and the coordinate MAC per DOF over the pairs,
 *     COMAC(d) = (sum_p |a_pd| |b_pd|)^2 / (sum_p |a_pd|^2 sum_p |b_pd|^2)
 * (Lieven & Ewins, IMAC 1988), and the `hddyn correlate` job. */
#include <jansson.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "core/swap.h"
#include "frf/frf_internal.h"
#include "ema_internal.h"

void hdd_correlation_free(hdd_correlation *c)
{
    if (!c) return;
    const hdd_allocator a = c->alloc;
    HDD_MEM_FREE_ALL(&a, c->dof, c->mac, c->pa, c->pb, c->pair_mac, c->freq_diff_pct, c->comac, c);
}

int hdd_correlate(const hdd_mode_set *a, const hdd_mode_set *b, double min_mac, hdd_correlation **out, hdd_error *err)
{
    return hdd_correlate_map(a, NULL, b, min_mac, NULL, out, err);
}

int hdd_correlate_map(const hdd_mode_set *a, const long *a_node, const hdd_mode_set *b, double min_mac,
                      const volatile hdd_cancel_flag *cancel, hdd_correlation **out, hdd_error *err)
{
    return ema_correlate_map(a, a_node, b, min_mac, cancel, hdd_error_allocator(err), out, err);
}

int ema_correlate_map(const hdd_mode_set *a, const long *a_node, const hdd_mode_set *b, double min_mac,
                      const volatile hdd_cancel_flag *cancel, const hdd_allocator *ra, hdd_correlation **out,
                      hdd_error *err)
{
    *out = NULL;
    const hdd_mode_set *B = b ? b : a;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the temporaries; the correlation is ra's */
    hdd_correlation *c = hdd_mem_calloc(ra, 1, sizeof *c);
    if (c) c->alloc = *ra;
    size_t *ia = hdd_mem_malloc(ta, (a->ndof + 1) * sizeof(size_t)),
           *ib = hdd_mem_malloc(ta, (a->ndof + 1) * sizeof(size_t));
    int *sg = hdd_mem_malloc(ta, (a->ndof + 1) * sizeof(int));
    int rc = 0;
    if (!c || !ia || !ib || !sg) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    size_t nd = 0;
    for (size_t i = 0; i < a->ndof; i++)
        for (size_t j = 0; j < B->ndof; j++) {
            int s;
            hdd_dof da = a->dof[i];
            if (a_node) da.node = a_node[i]; /* matched by coordinates: A's DOF at B's nearest node */
            if (hdd_dof_same_axis(&da, &B->dof[j], &s)) {
                ia[nd] = i;
                ib[nd] = j;
                sg[nd] = s;
                nd++;
                break;
            }
        }
    if (nd < 2) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0,
                           "the mode sets share %zu DOFs (node and direction); at least 2 are needed", nd);
        goto done;
    }
    c->na = a->nmodes;
    c->nb = B->nmodes;
    c->ndof = nd;
    c->dof = hdd_mem_malloc(&c->alloc, nd * sizeof(hdd_dof));
    c->mac = hdd_mem_malloc(&c->alloc, c->na * c->nb * sizeof(double));
    size_t np = c->na < c->nb ? c->na : c->nb;
    c->pa = hdd_mem_malloc(&c->alloc, (np + 1) * sizeof(size_t));
    c->pb = hdd_mem_malloc(&c->alloc, (np + 1) * sizeof(size_t));
    c->pair_mac = hdd_mem_malloc(&c->alloc, (np + 1) * sizeof(double));
    c->freq_diff_pct = hdd_mem_malloc(&c->alloc, (np + 1) * sizeof(double));
    c->comac = hdd_mem_calloc(&c->alloc, nd, sizeof(double));
    unsigned char *used_a = hdd_mem_calloc(ta, c->na + 1, 1), *used_b = hdd_mem_calloc(ta, c->nb + 1, 1);
    if (!c->dof || !c->mac || !c->pa || !c->pb || !c->pair_mac || !c->freq_diff_pct || !c->comac || !used_a ||
        !used_b) {
        hdd_mem_free(ta, used_a);
        hdd_mem_free(ta, used_b);
        rc = hdd_error_nomem(err);
        goto done;
    }
    for (size_t d = 0; d < nd; d++)
        c->dof[d] = a->dof[ia[d]];
    int stop = 0;
    for (size_t j = 0; j < c->nb; j++) {
        if (cancel && *cancel) { /* per mode of B */
            stop = 1;
            break;
        }
        for (size_t i = 0; i < c->na; i++) {
            double complex s = 0;
            double na = 0, nb = 0;
            for (size_t d = 0; d < nd; d++) {
                double complex x = a->shape[ia[d] + a->ndof * i], y = sg[d] * B->shape[ib[d] + B->ndof * j];
                s += conj(x) * y;
                na += creal(x * conj(x));
                nb += creal(y * conj(y));
            }
            c->mac[i + c->na * j] = na > 0 && nb > 0 ? creal(s * conj(s)) / (na * nb) : 0;
        }
    }
    /* pairs: largest remaining MAC first */
    for (;;) {
        if (stop || (cancel && *cancel)) { /* per pair */
            hdd_mem_free(ta, used_a);
            hdd_mem_free(ta, used_b);
            rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted");
            goto done;
        }
        double best = -1;
        size_t bi = 0, bj = 0;
        for (size_t j = 0; j < c->nb; j++)
            for (size_t i = 0; i < c->na; i++)
                if (!used_a[i] && !used_b[j] && c->mac[i + c->na * j] > best) {
                    best = c->mac[i + c->na * j];
                    bi = i;
                    bj = j;
                }
        if (best < min_mac || best < 0) break;
        used_a[bi] = used_b[bj] = 1;
        c->pa[c->npairs] = bi;
        c->pb[c->npairs] = bj;
        c->pair_mac[c->npairs] = best;
        c->freq_diff_pct[c->npairs] = 100 * (B->freq_hz[bj] - a->freq_hz[bi]) / a->freq_hz[bi];
        c->npairs++;
    }
    hdd_mem_free(ta, used_a);
    hdd_mem_free(ta, used_b);
    /* pairs in A's order */
    for (size_t p = 1; p < c->npairs; p++)
        for (size_t q = p; q > 0 && c->pa[q - 1] > c->pa[q]; q--) {
            hdd_swap_size(c->pa, q, q - 1);
            hdd_swap_size(c->pb, q, q - 1);
            hdd_swap_double(c->pair_mac, q, q - 1);
            hdd_swap_double(c->freq_diff_pct, q, q - 1);
        }
    /* COMAC, each pair's shapes first scaled to unit norm (so that one mode does not dominate) */
    for (size_t d = 0; d < nd; d++) {
        double s = 0, sa = 0, sb = 0;
        for (size_t p = 0; p < c->npairs; p++) {
            double na = 0, nb = 0;
            for (size_t q = 0; q < nd; q++) {
                double complex x = a->shape[ia[q] + a->ndof * c->pa[p]], y = B->shape[ib[q] + B->ndof * c->pb[p]];
                na += creal(x * conj(x));
                nb += creal(y * conj(y));
            }
            double x = cabs(a->shape[ia[d] + a->ndof * c->pa[p]]) / sqrt(na),
                   y = cabs(B->shape[ib[d] + B->ndof * c->pb[p]]) / sqrt(nb);
            s += x * y;
            sa += x * x;
            sb += y * y;
        }
        c->comac[d] = sa > 0 && sb > 0 ? s * s / (sa * sb) : 0;
    }
done:
    hdd_mem_free(ta, ia);
    hdd_mem_free(ta, ib);
    hdd_mem_free(ta, sg);
    if (rc) {
        hdd_correlation_free(c);
        return rc;
    }
    *out = c;
    return 0;
}

/* ---- the job ---- */

const hdd_key_spec hdd_correlate_keys[] = {
    {"correlate", "min_mac", HDD_KEY_REAL, "1", "0.5", 0, 1, 0, NULL, NULL,
     "modes pair (largest MAC first) only when their MAC is at least this", 0, 0},
    {"correlate", "match", HDD_KEY_ENUM, "", "node", 0, 0, 0, "node|coordinates", NULL,
     "DOFs matched by node number and direction, or each of A's nodes to B's nearest node (by coordinates)", 0, 0},
    {"correlate", "a_nodes", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, NULL,
     "match = coordinates: CSV node,x_m,y_m,z_m of A's nodes (default: nodes.csv when A is a hddyn modal directory)", 0,
     0},
    {"correlate", "b_nodes", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, NULL,
     "match = coordinates: the same for B (default: B's nodes.csv when B is a hddyn modal directory)", 0, 0},
    {"correlate", "max_distance", HDD_KEY_REAL, "m", NULL, 0, HUGE_VAL, 0, NULL, NULL,
     "match = coordinates: a node of A farther than this from every node of B is an error (default: no limit)", 0, 0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
};
const size_t hdd_correlate_nkeys = sizeof hdd_correlate_keys / sizeof hdd_correlate_keys[0];

struct hdd_correlate_job {
    hdd_allocator alloc; /* the creating context's: the job, its members and its result */
    char *pa, *pb;
    double min_mac;
    int plot_png, plot_svg;
    hdd_mode_set *a, *b;
    hdd_correlation *c;
    /* match = coordinates */
    int coords;
    double max_dist;
    char *na, *nb; /* the node tables' paths */
    hdd_node_table *ta, *tb;
    long *a_node; /* per A DOF: the B node it is compared with */
    double *dist;
};

void hdd_correlate_job_free(hdd_correlate_job *job)
{
    if (!job) return;
    const hdd_allocator a = job->alloc;
    hdd_mode_set_free(job->a);
    hdd_mode_set_free(job->b);
    hdd_correlation_free(job->c);
    hdd_node_table_free(job->ta);
    hdd_node_table_free(job->tb);
    HDD_MEM_FREE_ALL(&a, job->pa, job->pb, job->na, job->nb, job->a_node, job->dist, job);
}

int hdd_correlate_job_create(const hdd_scenario *sc, const char *path_a, const char *path_b, hdd_correlate_job **out,
                             hdd_error *err)
{
    *out = NULL;
    hdd_correlate_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    const hdd_allocator *al = &job->alloc;
    job->min_mac = hdd_scenario_real(sc, "correlate", "min_mac");
    const char *pl = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(pl, "png") == 0 || strcmp(pl, "both") == 0;
    job->plot_svg = strcmp(pl, "svg") == 0 || strcmp(pl, "both") == 0;
    int rc = 0;
    if (!(job->pa = hdd_mem_strdup(al, path_a)) || (path_b && !(job->pb = hdd_mem_strdup(al, path_b))))
        rc = hdd_error_nomem(err);
    if (!rc) rc = hdd_mode_set_read(path_a, &job->a, err);
    if (!rc && path_b) rc = hdd_mode_set_read(path_b, &job->b, err);
    job->coords = strcmp(hdd_scenario_text(sc, "correlate", "match"), "coordinates") == 0;
    job->max_dist = hdd_scenario_source(sc, "correlate", "max_distance") != HDD_SRC_NONE
                        ? hdd_scenario_real(sc, "correlate", "max_distance")
                        : -1;
    if (!rc && job->coords) {
        if (!path_b) rc = hdd_scenario_fail(sc, "correlate", "match", err, "coordinates need two mode sets, A and B");
        const char *key[2] = {"a_nodes", "b_nodes"}, *set[2] = {path_a, path_b};
        char **name[2] = {&job->na, &job->nb};
        hdd_node_table **tab[2] = {&job->ta, &job->tb};
        for (int k = 0; k < 2 && !rc; k++) {
            char buf[4096];
            struct stat st;
            if (hdd_scenario_source(sc, "correlate", key[k]) != HDD_SRC_NONE)
                rc = hdd_scenario_path(sc, "correlate", key[k], buf, sizeof buf);
            else if (stat(set[k], &st) == 0 && S_ISDIR(st.st_mode))
                snprintf(buf, sizeof buf, "%s/nodes.csv", set[k]);
            else
                rc = hdd_scenario_fail(sc, "correlate", key[k], err,
                                       "match = coordinates: give the coordinates of %s's nodes (node,x_m,y_m,z_m)",
                                       k ? "B" : "A");
            if (rc == HDD_ELIMIT) rc = hdd_scenario_fail(sc, "correlate", key[k], err, "path too long");
            if (!rc && !(*name[k] = hdd_mem_strdup(al, buf)))
                rc = hdd_error_nomem(err);
            if (!rc) rc = hdd_node_table_read(buf, tab[k], err);
        }
        if (!rc) {
            job->a_node = hdd_mem_malloc(al, (job->a->ndof + 1) * sizeof(long));
            job->dist = hdd_mem_malloc(al, (job->a->ndof + 1) * sizeof(double));
            if (!job->a_node || !job->dist) rc = hdd_error_nomem(err);
        }
        if (!rc)
            rc = hdd_correlate_nearest(job->a, job->ta, job->na, job->b, job->tb, job->nb, job->max_dist, job->a_node,
                                       job->dist, err);
    }
    if (rc) {
        hdd_correlate_job_free(job);
        return rc;
    }
    *out = job;
    return 0;
}

int hdd_correlate_job_run(hdd_correlate_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    hdd_correlation *c = NULL;
    /* the correlation is the job's (its allocator), the run's temporaries err's */
    int rc = ema_correlate_map(job->a, job->a_node, job->b, job->min_mac, cancel, &job->alloc, &c, err);
    hdd_correlation_free(job->c);
    job->c = c; /* NULL after a failed or cancelled run: nothing to write */
    if (rc == HDD_EINVAL && err) err->code = HDD_EPARSE; /* the inputs do not fit together: bad input */
    return rc == HDD_EINVAL ? HDD_EPARSE : rc;
}

const hdd_correlation *hdd_correlate_job_result(const hdd_correlate_job *job)
{
    return job->c;
}

const hdd_mode_set *hdd_correlate_job_modes(const hdd_correlate_job *job, int b)
{
    return b ? job->b : job->a;
}

void hdd_correlate_job_print(const hdd_correlate_job *job, FILE *f)
{
    const hdd_correlation *c = job->c;
    const hdd_mode_set *B = job->b ? job->b : job->a;
    fprintf(f, "hddyn correlate: %s (%zu modes) %s %s (%zu modes) on %zu common DOFs\n", job->pa, c->na,
            job->b ? "vs" : "auto-MAC of", job->b ? job->pb : job->pa, c->nb, c->ndof);
    if (job->coords) {
        double dm = 0;
        for (size_t i = 0; i < job->a->ndof; i++)
            dm = fmax(dm, job->dist[i]);
        fprintf(f, "  DOFs matched by nearest coordinates (%s to %s): largest distance %.6g\n", job->na, job->nb, dm);
    }
    fprintf(f, "  %6s %12s %6s %12s %9s %8s\n", "a_mode", "a_freq_hz", "b_mode", "b_freq_hz", "diff_%", "MAC");
    for (size_t p = 0; p < c->npairs; p++)
        fprintf(f, "  %6zu %12.6g %6zu %12.6g %9.3f %8.5f\n", c->pa[p] + 1, job->a->freq_hz[c->pa[p]], c->pb[p] + 1,
                B->freq_hz[c->pb[p]], c->freq_diff_pct[p], c->pair_mac[p]);
    if (!job->b) {
        double off = 0;
        for (size_t j = 0; j < c->nb; j++)
            for (size_t i = 0; i < c->na; i++)
                if (i != j && c->mac[i + c->na * j] > off) off = c->mac[i + c->na * j];
        fprintf(f, "  largest off-diagonal auto-MAC %.4f (sensor placement: small is good)\n", off);
    }
}

int hdd_correlate_job_write(const hdd_correlate_job *job, hdd_outset *os, hdd_error *err)
{
    const hdd_correlation *c = job->c;
    const hdd_mode_set *B = job->b ? job->b : job->a;
    if (!c) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "internal: job was not run");
    FILE *f;
    char x[40], y[40], z[40];
    int rc = hdd_outset_fopen(os, "mac.csv", &f, err);
    if (rc) return rc;
    fprintf(f, "a_mode,b_mode,mac\n");
    for (size_t i = 0; i < c->na; i++)
        for (size_t j = 0; j < c->nb; j++) {
            hdd_fmt_real(x, sizeof x, c->mac[i + c->na * j]);
            fprintf(f, "%zu,%zu,%s\n", i + 1, j + 1, x);
        }
    if ((rc = hdd_outset_fopen(os, "pairs.csv", &f, err))) return rc;
    fprintf(f, "a_mode,b_mode,a_freq_hz,b_freq_hz,freq_diff_pct,mac\n");
    for (size_t p = 0; p < c->npairs; p++) {
        hdd_fmt_real(x, sizeof x, job->a->freq_hz[c->pa[p]]);
        hdd_fmt_real(y, sizeof y, B->freq_hz[c->pb[p]]);
        hdd_fmt_real(z, sizeof z, c->freq_diff_pct[p]);
        char m[40];
        hdd_fmt_real(m, sizeof m, c->pair_mac[p]);
        fprintf(f, "%zu,%zu,%s,%s,%s,%s\n", c->pa[p] + 1, c->pb[p] + 1, x, y, z, m);
    }
    if ((rc = hdd_outset_fopen(os, "comac.csv", &f, err))) return rc;
    fprintf(f, "dof,comac\n");
    for (size_t d = 0; d < c->ndof; d++) {
        char lab[64];
        hdd_dof_format(&c->dof[d], lab, sizeof lab);
        hdd_fmt_real(x, sizeof x, c->comac[d]);
        fprintf(f, "%s,%s\n", lab, x);
    }
    if (job->coords) {
        if ((rc = hdd_outset_fopen(os, "matched.csv", &f, err))) return rc;
        fprintf(f, "a_dof,b_node,distance\n");
        for (size_t i = 0; i < job->a->ndof; i++) {
            char lab[64];
            hdd_dof_format(&job->a->dof[i], lab, sizeof lab);
            hdd_fmt_real(x, sizeof x, job->dist[i]);
            fprintf(f, "%s,%ld,%s\n", lab, job->a_node[i], x);
        }
    }
    json_t *root = json_object();
    json_object_set_new(root, "a", json_string(job->pa));
    json_object_set_new(root, "match", json_string(job->coords ? "coordinates" : "node"));
    if (job->coords) {
        double dm = 0;
        for (size_t i = 0; i < job->a->ndof; i++)
            dm = fmax(dm, job->dist[i]);
        json_object_set_new(root, "a_nodes", json_string(job->na));
        json_object_set_new(root, "b_nodes", json_string(job->nb));
        json_object_set_new(root, "largest_distance", json_real(dm));
    }
    json_object_set_new(root, "b", job->pb ? json_string(job->pb) : json_null());
    json_object_set_new(root, "common_dofs", json_integer((json_int_t)c->ndof));
    json_object_set_new(root, "min_mac", json_real(job->min_mac));
    json_t *pr = json_array();
    for (size_t p = 0; p < c->npairs; p++)
        json_array_append_new(pr, json_pack("{s:I,s:I,s:f,s:f,s:f,s:f}", "a_mode", (json_int_t)(c->pa[p] + 1), "b_mode",
                                            (json_int_t)(c->pb[p] + 1), "a_freq_hz", job->a->freq_hz[c->pa[p]],
                                            "b_freq_hz", B->freq_hz[c->pb[p]], "freq_diff_pct", c->freq_diff_pct[p],
                                            "mac", c->pair_mac[p]));
    json_object_set_new(root, "pairs", pr);
    rc = hdd_outset_write_json(os, "summary.json", root, err);
    json_decref(root);
    if (rc || (!job->plot_png && !job->plot_svg)) return rc;
    double *xa = hdd_mem_malloc(hdd_error_allocator(err), (c->na + c->nb) * sizeof(double));
    if (!xa) return hdd_error_nomem(err);
    for (size_t i = 0; i < c->na; i++)
        xa[i] = (double)(i + 1);
    for (size_t j = 0; j < c->nb; j++)
        xa[c->na + j] = (double)(j + 1);
    const char *ext[2] = {".png", ".svg"};
    int want[2] = {job->plot_png, job->plot_svg};
    for (int k = 0; k < 2 && !rc; k++) {
        if (!want[k]) continue;
        char name[32];
        snprintf(name, sizeof name, "mac%s", ext[k]);
        const char *tmp;
        rc = hdd_outset_path(os, name, &tmp, err);
        hdd_plot_spec spec = {
            job->b ? "MAC matrix" : "auto-MAC matrix", "mode of A", job->b ? "mode of B" : "mode of A", 0, 0, 700, 600};
        if (!rc) rc = hdd_plot_map(tmp, &spec, xa, c->na, xa + c->na, c->nb, c->mac, "MAC", 0, 0, err);
    }
    hdd_mem_free(hdd_error_allocator(err), xa);
    return rc;
}
