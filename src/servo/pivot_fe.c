/* pivot_fe.c: the pivot plant from a finite-element modal solution of the arm clamped at the
 * pivot (docs/theory.md 7.2): the rigid body from the rigid-body mass matrix about the pivot,
 * R^T M R (rows uy, rz), the voice-coil and head positions from their nodes, and per elastic
 * mode, mass-normalised (phi_n = phi / sqrt(gen_mass)): the shapes at the input and output
 * DOFs and the couplings L_d = phi_n^T M r_d = Gamma_d sqrt(gen_mass) (Gamma_d the
 * participation factor). From the model and modes in memory, or from the files `hddyn modal`
 * writes (frequencies.csv, mode_shapes.csv, nodes.csv, summary.json). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/io.h"
#include "pivot_internal.h"

/* What the import needs, however it was read. */
typedef struct fe_data {
    size_t nmodes;
    const double *freq, *gen_mass, *partic_uy, *partic_rz, *phi_in, *phi_out; /* per mode, raw scaling */
    const int *rigid;
    double x_in, x_out;   /* node x relative to the pivot, m */
    double M, Mxg, Jp;    /* rigid-body mass matrix entries (uy,uy), (uy,rz), (rz,rz) */
    const char *src;      /* for messages */
} fe_data;

static int check_spec(const hdd_servo_pivot_fe_spec *s, hdd_error *err)
{
    if (s->in_dof != 2 || s->out_dof != 2)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "pivot plant: the input and output DOFs must be uy (2), the track-following direction "
                             "of the arm along x (got %d and %d)",
                             s->in_dof, s->out_dof);
    if (!(s->zeta >= 0) || !isfinite(s->zeta))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: modal damping %g must not be negative", s->zeta);
    if (!(s->decoupled_tol >= 0 && s->decoupled_tol < 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: decoupled_tol %g must be in [0, 1)",
                             s->decoupled_tol);
    return HDD_OK;
}

static int from_data(const fe_data *f, const hdd_servo_pivot_fe_spec *spec, hdd_servo_pivot_params *p, hdd_error *err)
{
    for (size_t j = 0; j < f->nmodes; j++)
        if (f->rigid[j])
            return hdd_error_set(err, HDD_EINVAL, f->src, 0,
                                 "mode %zu is a rigid-body mode: the pivot model needs the arm clamped at the pivot "
                                 "(*BOUNDARY on the pivot node, all six DOFs)",
                                 j + 1);
    if (!(f->M > 0) || !(f->Jp > 0))
        return hdd_error_set(err, HDD_EINVAL, f->src, 0, "rigid-body mass %g kg, inertia %g kg m^2 about the pivot",
                             f->M, f->Jp);
    hdd_servo_pivot_mode md[256];
    size_t nm = 0;
    double mx[4] = {0, 0, 0, 0};
    for (size_t j = 0; j < f->nmodes; j++) {
        if (spec->max_freq_hz > 0 && f->freq[j] > spec->max_freq_hz) continue;
        if (!(f->gen_mass[j] > 0))
            return hdd_error_set(err, HDD_EINVAL, f->src, 0, "mode %zu: generalised mass %g", j + 1, f->gen_mass[j]);
        const double s = 1.0 / sqrt(f->gen_mass[j]), sg = sqrt(f->gen_mass[j]);
        if (nm == sizeof md / sizeof md[0]) break;
        hdd_servo_pivot_mode *m = &md[nm++];
        m->freq_hz = f->freq[j];
        m->zeta = spec->zeta;
        m->phi_in = f->phi_in[j] * s;
        m->phi_out = f->phi_out[j] * s;
        m->L_y = f->partic_uy[j] * sg;
        m->L_rz = f->partic_rz[j] * sg;
        const double v[4] = {m->phi_in, m->phi_out, m->L_y, m->L_rz};
        for (int i = 0; i < 4; i++) mx[i] = fmax(mx[i], fabs(v[i]));
    }
    p->nmodes = 0;
    for (size_t j = 0; j < nm; j++) {
        const hdd_servo_pivot_mode *m = &md[j];
        const double v[4] = {m->phi_in, m->phi_out, m->L_y, m->L_rz};
        int coupled = 0;
        for (int i = 0; i < 4; i++) coupled |= fabs(v[i]) > spec->decoupled_tol * mx[i];
        if (!coupled) continue;
        if (p->nmodes == HDD_SERVO_PIVOT_MAX_MODES)
            return hdd_error_set(err, HDD_EINVAL, f->src, 0,
                                 "more than %d in-plane modes: lower the frequency limit (max_freq_hz)",
                                 HDD_SERVO_PIVOT_MAX_MODES);
        p->modes[p->nmodes++] = *m;
    }
    /* rigid body in the thesis's terms: l2 = x_g, J about the centre of mass, l1 = x_h - l2,
     * l3 = l2 - x_c */
    p->M = f->M;
    p->l2 = f->Mxg / f->M;
    p->J = f->Jp - f->M * p->l2 * p->l2;
    p->l1 = f->x_out - p->l2;
    p->l3 = p->l2 - f->x_in;
    return hdd_servo_pivot_params_check(p, err);
}

int hdd_servo_pivot_from_fe(const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_servo_pivot_fe_spec *spec,
                            hdd_servo_pivot_params *p, hdd_error *err)
{
    int rc = check_spec(spec, err);
    if (rc) return rc;
    const long ii = hdd_fe_model_node_index(m, spec->in_node), io = hdd_fe_model_node_index(m, spec->out_node);
    if (ii < 0 || io < 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: node %ld is not in the FE model",
                             ii < 0 ? spec->in_node : spec->out_node);
    const size_t nm = r->nmodes, ld = 6 * r->nnodes;
    const hdd_allocator *a = hdd_error_allocator(err);
    double *buf = hdd_mem_calloc(a, 5 * (nm + 1), sizeof *buf);
    if (!buf) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    double *pin = buf, *pout = buf + nm + 1, *puy = pout + nm + 1, *prz = puy + nm + 1;
    for (size_t j = 0; j < nm; j++) {
        pin[j] = r->shape[ld * j + 6 * (size_t)ii + (size_t)(spec->in_dof - 1)];
        pout[j] = r->shape[ld * j + 6 * (size_t)io + (size_t)(spec->out_dof - 1)];
        puy[j] = r->partic[6 * j + 1];
        prz[j] = r->partic[6 * j + 5];
    }
    int *zeros = hdd_mem_calloc(a, nm + 1, sizeof *zeros);
    if (!zeros) {
        hdd_mem_free(a, buf);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    }
    fe_data f = {.nmodes = nm,
                 .freq = r->freq_hz,
                 .gen_mass = r->gen_mass,
                 .partic_uy = puy,
                 .partic_rz = prz,
                 .phi_in = pin,
                 .phi_out = pout,
                 .rigid = r->rigid ? r->rigid : zeros,
                 .x_in = m->nodes[ii].x[0] - r->ref[0],
                 .x_out = m->nodes[io].x[0] - r->ref[0],
                 .M = r->rigid_mass[1 + 6 * 1],
                 .Mxg = r->rigid_mass[1 + 6 * 5],
                 .Jp = r->rigid_mass[5 + 6 * 5],
                 .src = NULL};
    rc = from_data(&f, spec, p, err);
    hdd_mem_free(a, zeros);
    hdd_mem_free(a, buf);
    return rc;
}

/* ---- reading the files of `hddyn modal` ------------------------------------------------------ */

typedef struct csv {
    FILE *f;
    char path[1024];
    long line;
    char buf[8192];
    char *fld[64];
    int nf;
} csv;

static int csv_open(csv *c, const char *dir, const char *name, hdd_error *err)
{
    snprintf(c->path, sizeof c->path, "%s/%s", dir, name);
    c->line = 0;
    c->f = fopen(c->path, "r");
    if (!c->f)
        return hdd_error_set(err, HDD_EPARSE, c->path, 0,
                             "cannot open (%s): the pivot plant needs the output directory of `hddyn modal`",
                             strerror(errno));
    return HDD_OK;
}

/* Next line split at commas; 0 at the end of the file, 1 with a line. */
static int csv_next(csv *c)
{
    if (!fgets(c->buf, sizeof c->buf, c->f)) return 0;
    c->line++;
    size_t len = strlen(c->buf);
    while (len && (c->buf[len - 1] == '\n' || c->buf[len - 1] == '\r')) c->buf[--len] = '\0';
    c->nf = 0;
    char *s = c->buf;
    for (;;) {
        if (c->nf < 64) c->fld[c->nf++] = s;
        char *comma = strchr(s, ',');
        if (!comma) break;
        *comma = '\0';
        s = comma + 1;
    }
    return 1;
}

static int csv_col(csv *c, const char *name, hdd_error *err)
{
    for (int i = 0; i < c->nf; i++)
        if (strcmp(c->fld[i], name) == 0) return i;
    hdd_error_set(err, HDD_EPARSE, c->path, c->line, "no column %s (the pivot plant needs it)", name);
    return -1;
}

static int csv_real(csv *c, int col, double *v, hdd_error *err)
{
    if (col >= c->nf || hdd_parse_real(c->fld[col], v) != 0)
        return hdd_error_set(err, HDD_EPARSE, c->path, c->line, "column %d: not a number", col + 1);
    return HDD_OK;
}

typedef struct fe_files {
    double *freq, *gm, *puy, *prz, *pin, *pout;
    int *rigid;
    size_t nmodes, cap;
} fe_files;

static int grow(fe_files *F, hdd_error *err)
{
    if (F->nmodes < F->cap) return HDD_OK;
    size_t cap = F->cap ? 2 * F->cap : 32;
    double **arr[6] = {&F->freq, &F->gm, &F->puy, &F->prz, &F->pin, &F->pout};
    const hdd_allocator *a = hdd_error_allocator(err); /* the temporaries of hdd_servo_pivot_read_fe */
    for (int i = 0; i < 6; i++) {
        double *q = hdd_mem_realloc(a, *arr[i], cap * sizeof **arr[i]);
        if (!q) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
        *arr[i] = q;
    }
    int *q = hdd_mem_realloc(a, F->rigid, cap * sizeof *F->rigid);
    if (!q) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "pivot plant: out of memory");
    F->rigid = q;
    F->cap = cap;
    return HDD_OK;
}

static int read_frequencies(const char *dir, fe_files *F, hdd_error *err)
{
    csv c;
    int rc = csv_open(&c, dir, "frequencies.csv", err);
    if (rc) return rc;
    int cm = -1, cf = -1, cr = -1, cg = -1, cy = -1, cz = -1;
    if (!csv_next(&c)) {
        rc = hdd_error_set(err, HDD_EPARSE, c.path, 1, "empty file");
        goto done;
    }
    if ((cm = csv_col(&c, "mode", err)) < 0 || (cf = csv_col(&c, "freq_hz", err)) < 0 ||
        (cr = csv_col(&c, "rigid", err)) < 0 || (cg = csv_col(&c, "gen_mass", err)) < 0 ||
        (cy = csv_col(&c, "partic_uy", err)) < 0 || (cz = csv_col(&c, "partic_rz", err)) < 0) {
        rc = HDD_EPARSE;
        goto done;
    }
    while (csv_next(&c)) {
        if ((rc = grow(F, err))) goto done;
        const size_t j = F->nmodes;
        double mode, rig;
        if ((rc = csv_real(&c, cm, &mode, err)) || (rc = csv_real(&c, cf, &F->freq[j], err)) ||
            (rc = csv_real(&c, cr, &rig, err)) || (rc = csv_real(&c, cg, &F->gm[j], err)) ||
            (rc = csv_real(&c, cy, &F->puy[j], err)) || (rc = csv_real(&c, cz, &F->prz[j], err)))
            goto done;
        if (mode != (double)(j + 1)) {
            rc = hdd_error_set(err, HDD_EPARSE, c.path, c.line, "mode %g where mode %zu was expected", mode, j + 1);
            goto done;
        }
        F->rigid[j] = rig != 0;
        F->pin[j] = F->pout[j] = NAN;
        F->nmodes++;
    }
    if (F->nmodes == 0) rc = hdd_error_set(err, HDD_EPARSE, c.path, c.line, "no modes");
done:
    fclose(c.f);
    return rc;
}

static int read_shapes(const char *dir, const hdd_servo_pivot_fe_spec *spec, fe_files *F, hdd_error *err)
{
    csv c;
    int rc = csv_open(&c, dir, "mode_shapes.csv", err);
    if (rc) return rc;
    static const char *const dn[6] = {"ux", "uy", "uz", "rx", "ry", "rz"};
    int cm, cn, ci, co;
    if (!csv_next(&c)) {
        rc = hdd_error_set(err, HDD_EPARSE, c.path, 1, "empty file");
        goto done;
    }
    if ((cm = csv_col(&c, "mode", err)) < 0 || (cn = csv_col(&c, "node", err)) < 0 ||
        (ci = csv_col(&c, dn[spec->in_dof - 1], err)) < 0 || (co = csv_col(&c, dn[spec->out_dof - 1], err)) < 0) {
        rc = HDD_EPARSE;
        goto done;
    }
    while (csv_next(&c)) {
        double mode, node;
        if ((rc = csv_real(&c, cm, &mode, err)) || (rc = csv_real(&c, cn, &node, err))) goto done;
        if (!(mode >= 1 && mode <= (double)F->nmodes)) {
            rc = hdd_error_set(err, HDD_EPARSE, c.path, c.line, "mode %g is not in frequencies.csv", mode);
            goto done;
        }
        const size_t j = (size_t)mode - 1;
        if (node == (double)spec->in_node && (rc = csv_real(&c, ci, &F->pin[j], err))) goto done;
        if (node == (double)spec->out_node && (rc = csv_real(&c, co, &F->pout[j], err))) goto done;
    }
    for (size_t j = 0; j < F->nmodes; j++)
        if (isnan(F->pin[j]) || isnan(F->pout[j])) {
            rc = hdd_error_set(err, HDD_EPARSE, c.path, 0, "no shape of mode %zu at node %ld", j + 1,
                               isnan(F->pin[j]) ? spec->in_node : spec->out_node);
            goto done;
        }
done:
    fclose(c.f);
    return rc;
}

static int read_nodes(const char *dir, const hdd_servo_pivot_fe_spec *spec, double *x_in, double *x_out,
                      hdd_error *err)
{
    csv c;
    int rc = csv_open(&c, dir, "nodes.csv", err);
    if (rc) return rc;
    int cn, cx;
    *x_in = *x_out = NAN;
    if (!csv_next(&c)) {
        rc = hdd_error_set(err, HDD_EPARSE, c.path, 1, "empty file");
        goto done;
    }
    if ((cn = csv_col(&c, "node", err)) < 0 || (cx = csv_col(&c, "x_m", err)) < 0) {
        rc = HDD_EPARSE;
        goto done;
    }
    while (csv_next(&c)) {
        double node, x;
        if ((rc = csv_real(&c, cn, &node, err)) || (rc = csv_real(&c, cx, &x, err))) goto done;
        if (node == (double)spec->in_node) *x_in = x;
        if (node == (double)spec->out_node) *x_out = x;
    }
    if (isnan(*x_in) || isnan(*x_out))
        rc = hdd_error_set(err, HDD_EPARSE, c.path, 0, "node %ld is not in the FE model",
                           isnan(*x_in) ? spec->in_node : spec->out_node);
done:
    fclose(c.f);
    return rc;
}

static int read_summary(const char *dir, double *M, double *Mxg, double *Jp, double *ref_x, hdd_error *err)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return hdd_error_set(err, HDD_EPARSE, path, je.line > 0 ? je.line : 0, "%s", je.text);
    int rc = HDD_OK;
    const json_t *rbm = json_object_get(root, "rigid_body_mass_matrix");
    const json_t *ref = json_object_get(root, "reference_point_m");
    if (!json_is_array(rbm) || json_array_size(rbm) != 6 || !json_is_array(ref) || json_array_size(ref) != 3) {
        rc = hdd_error_set(err, HDD_EPARSE, path, 0, "no rigid_body_mass_matrix (6x6) or reference_point_m");
        goto done;
    }
    const json_t *r1 = json_array_get(rbm, 1), *r5 = json_array_get(rbm, 5);
    if (!json_is_array(r1) || !json_is_array(r5) || json_array_size(r1) != 6 || json_array_size(r5) != 6) {
        rc = hdd_error_set(err, HDD_EPARSE, path, 0, "rigid_body_mass_matrix is not 6x6");
        goto done;
    }
    *M = json_number_value(json_array_get(r1, 1));
    *Mxg = json_number_value(json_array_get(r1, 5));
    *Jp = json_number_value(json_array_get(r5, 5));
    *ref_x = json_number_value(json_array_get(ref, 0));
done:
    json_decref(root);
    return rc;
}

int hdd_servo_pivot_read_fe(const char *dir, const hdd_servo_pivot_fe_spec *spec, hdd_servo_pivot_params *p,
                            hdd_error *err)
{
    int rc = check_spec(spec, err);
    if (rc) return rc;
    fe_files F = {0}; /* grown by grow() through the allocator of err */
    const hdd_allocator *a = hdd_error_allocator(err);
    double x_in = NAN, x_out = NAN, M = NAN, Mxg = NAN, Jp = NAN, ref_x = NAN;
    char src[1024];
    snprintf(src, sizeof src, "%s/frequencies.csv", dir);
    if ((rc = read_frequencies(dir, &F, err)) || (rc = read_nodes(dir, spec, &x_in, &x_out, err)) ||
        (rc = read_shapes(dir, spec, &F, err)) || (rc = read_summary(dir, &M, &Mxg, &Jp, &ref_x, err)))
        goto done;
    fe_data f = {.nmodes = F.nmodes,
                 .freq = F.freq,
                 .gen_mass = F.gm,
                 .partic_uy = F.puy,
                 .partic_rz = F.prz,
                 .phi_in = F.pin,
                 .phi_out = F.pout,
                 .rigid = F.rigid,
                 .x_in = x_in - ref_x,
                 .x_out = x_out - ref_x,
                 .M = M,
                 .Mxg = Mxg,
                 .Jp = Jp,
                 .src = src};
    rc = from_data(&f, spec, p, err);
done:
    hdd_mem_free(a, F.freq), hdd_mem_free(a, F.gm), hdd_mem_free(a, F.puy), hdd_mem_free(a, F.prz);
    hdd_mem_free(a, F.pin), hdd_mem_free(a, F.pout), hdd_mem_free(a, F.rigid);
    return rc;
}
