/* inp_read.c: interprets the cards of an .inp deck (inp_deck.c) into an hdd_fe_model.
 *
 * One handler per keyword. Each handler reads the parameters it knows through
 * hdd_inp_card_value(), which marks them used; a parameter left unused afterwards is
 * unknown, and an error, because a parameter we do not understand may change what the deck
 * means. The data-line layouts follow the Abaqus Keywords Reference and the CalculiX User's
 * Manual (ccx 2.20, section 6 "Input deck format"); docs/modal.md lists them. */
#include "hddyn/fe_inp.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe/inp_deck.h"

typedef struct ctx {
    hdd_fe_model *m;
    hdd_fe_inp_notes *notes;
    hdd_error *err;
    const char *last_file; /* cache for file -> source index */
    int last_index;
    long material; /* index of the material that *ELASTIC / *DENSITY apply to, or -1 */
    int in_step;
    hdd_inp_card *step; /* the open *STEP */
    int nfrequency;     /* *FREQUENCY cards seen */
    long *skipped;      /* ids of elements skipped (Gmsh's T3D2 edges), sorted on use */
    size_t nskipped, capskipped;
    int skipped_sorted;
} ctx;

static void note(ctx *c, const char *file, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static void note(ctx *c, const char *file, long line, const char *fmt, ...)
{
    if (!c->notes) return;
    if (c->notes->n >= HDD_FE_INP_NOTES_MAX) {
        c->notes->dropped++;
        return;
    }
    char buf[600];
    int k = snprintf(buf, sizeof buf, "%s:%ld: ", file, line);
    if (k < 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + k, sizeof buf - (size_t)k, fmt, ap);
    va_end(ap);
    char *t = hdd_mem_strdup(&c->notes->alloc, buf);
    if (t) c->notes->text[c->notes->n++] = t; /* a note lost to memory shortage is only a note */
}

void hdd_fe_inp_notes_free(hdd_fe_inp_notes *notes)
{
    if (!notes) return;
    for (size_t i = 0; i < notes->n; i++)
        hdd_mem_free(&notes->alloc, notes->text[i]);
    notes->n = 0;
    notes->dropped = 0;
}

static int loc_of(ctx *c, const char *file, long line, hdd_fe_loc *at)
{
    if (file != c->last_file) {
        int idx;
        int rc = hdd_fe_model_add_source(c->m, file, &idx, c->err);
        if (rc) return rc;
        c->last_file = file;
        c->last_index = idx;
    }
    at->file = c->last_index;
    at->line = line;
    return 0;
}

#define LOC(c, obj, at)                                                                                                \
    do {                                                                                                               \
        int rc_ = loc_of((c), (obj)->file, (obj)->line, &(at));                                                        \
        if (rc_) return rc_;                                                                                           \
    } while (0)

/* Records where a property's value sits (its data line), so that a program that changes the value
 * (hddyn update) can write it back into the deck. */
static int set_data_loc(ctx *c, const hdd_inp_dline *l, hdd_fe_loc *at)
{
    return loc_of(c, l->file, l->line, at);
}

static int fail(ctx *c, const char *file, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int fail(ctx *c, const char *file, long line, const char *fmt, ...)
{
    char buf[HDD_ERROR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return hdd_error_set(c->err, HDD_EPARSE, file, line, "%s", buf);
}

/* A parameter that must be present and have a value. */
static int need_value(ctx *c, hdd_inp_card *k, const char *name, const char **v)
{
    *v = hdd_inp_card_value(k, name);
    if (!*v || !(*v)[0]) return fail(c, k->file, k->line, "*%s needs %s=", k->keyword, name);
    return 0;
}

static int no_data(ctx *c, hdd_inp_card *k)
{
    if (k->ndata) return fail(c, k->data[0].file, k->data[0].line, "*%s takes no data lines", k->keyword);
    return 0;
}

static int need_lines(ctx *c, hdd_inp_card *k, size_t lo, size_t hi)
{
    if (k->ndata < lo)
        return fail(c, k->file, k->line, "*%s needs %s%zu data line%s", k->keyword, lo == hi ? "" : "at least ", lo,
                    lo == 1 ? "" : "s");
    if (k->ndata > hi)
        return fail(c, k->data[hi].file, k->data[hi].line, "*%s takes at most %zu data line%s", k->keyword, hi,
                    hi == 1 ? "" : "s");
    return 0;
}

static int max_fields(ctx *c, hdd_inp_card *k, const hdd_inp_dline *l, size_t n)
{
    size_t nf = l->nfield;
    while (nf > n && l->field[nf - 1][0] == '\0')
        nf--; /* trailing empty fields say nothing */
    if (nf > n)
        return fail(c, l->file, l->line, "*%s: %zu fields on this line, at most %zu expected", k->keyword, l->nfield,
                    n);
    return 0;
}

static int positive(ctx *c, const hdd_inp_dline *l, const char *what, double v)
{
    if (!(v > 0)) return fail(c, l->file, l->line, "%s must be positive, got %g", what, v);
    return 0;
}

/* ---------------------------------------------------------------- model definition -- */

static int kw_heading(ctx *c, hdd_inp_card *k)
{
    size_t len = 1;
    for (size_t i = 0; i < k->ndata; i++)
        len += strlen(k->data[i].field[0]) + 1;
    const hdd_allocator *a = hdd_error_allocator(c->err);
    char *t = hdd_mem_malloc(a, len);
    if (!t) return hdd_error_set(c->err, HDD_ENOMEM, k->file, k->line, "out of memory");
    t[0] = '\0';
    for (size_t i = 0; i < k->ndata; i++) {
        if (i) strcat(t, "\n");
        strcat(t, k->data[i].field[0]);
    }
    int rc = hdd_fe_model_set_heading(c->m, t, c->err);
    hdd_mem_free(a, t);
    return rc;
}

static int kw_node(ctx *c, hdd_inp_card *k)
{
    const char *nset = hdd_inp_card_value(k, "NSET");
    const char *system = hdd_inp_card_value(k, "SYSTEM");
    if (system && strcmp(system, "R") != 0)
        return fail(c, k->file, k->line, "*NODE: SYSTEM=%s is not supported (only R, rectangular)", system);
    hdd_fe_loc at;
    if (nset) {
        LOC(c, k, at);
        int rc = hdd_fe_model_set_declare(c->m, HDD_FE_NSET, nset, at, c->err);
        if (rc) return rc;
    }
    for (size_t i = 0; i < k->ndata; i++) {
        const hdd_inp_dline *l = &k->data[i];
        long id;
        double x[3];
        int rc = max_fields(c, k, l, 4);
        if (!rc) rc = hdd_inp_field_long(l, 0, 1, HDD_FE_ID_MAX, "node id", &id, c->err);
        if (!rc) rc = hdd_inp_field_real(l, 1, 1, 0.0, "x coordinate", &x[0], c->err);
        if (!rc) rc = hdd_inp_field_real(l, 2, 1, 0.0, "y coordinate", &x[1], c->err);
        if (!rc) rc = hdd_inp_field_real(l, 3, 1, 0.0, "z coordinate", &x[2], c->err);
        if (rc) return rc;
        LOC(c, l, at);
        rc = hdd_fe_model_add_node(c->m, id, x, at, c->err);
        if (!rc && nset) rc = hdd_fe_model_set_add(c->m, HDD_FE_NSET, nset, id, at, c->err);
        if (rc) return rc;
    }
    return 0;
}

static int cmp_long(const void *a, const void *b)
{
    long x = *(const long *)a, y = *(const long *)b;
    return (x > y) - (x < y);
}

static int is_skipped(ctx *c, long id)
{
    if (c->nskipped == 0) return 0;
    if (!c->skipped_sorted) {
        qsort(c->skipped, c->nskipped, sizeof *c->skipped, cmp_long);
        c->skipped_sorted = 1;
    }
    return bsearch(&id, c->skipped, c->nskipped, sizeof id, cmp_long) != NULL;
}

static int skip_element(ctx *c, long id, const hdd_inp_dline *l)
{
    if (c->nskipped == c->capskipped) {
        size_t cap = c->capskipped ? 2 * c->capskipped : 64;
        long *s = hdd_mem_realloc(hdd_error_allocator(c->err), c->skipped, cap * sizeof *s);
        if (!s) return hdd_error_set(c->err, HDD_ENOMEM, l->file, l->line, "out of memory");
        c->skipped = s;
        c->capskipped = cap;
    }
    c->skipped[c->nskipped++] = id;
    c->skipped_sorted = 0;
    return 0;
}

static int kw_element(ctx *c, hdd_inp_card *k)
{
    const char *type, *elset = hdd_inp_card_value(k, "ELSET");
    int rc = need_value(c, k, "TYPE", &type);
    if (rc) return rc;
    hdd_fe_elem_type t = HDD_FE_B31;
    int mesh_only = 0; /* Gmsh writes its physical curves as T3D2 truss elements */
    if (strcmp(type, "CPS3") == 0)
        t = HDD_FE_S3;
    else if (strcmp(type, "CPS4") == 0)
        t = HDD_FE_S4;
    else if (strcmp(type, "T3D2") == 0)
        mesh_only = 1;
    else if (hdd_fe_elem_type_parse(type, &t))
        return fail(c, k->file, k->line,
                    "*ELEMENT: unknown element type '%s' (hddyn reads B31, S3, S4, S4R, MASS, ROTARYI, SPRING1, "
                    "SPRING2, and Gmsh's CPS3, CPS4, T3D2)",
                    type);
    int nn = mesh_only ? 2 : hdd_fe_elem_nnodes(t);
    if (mesh_only)
        note(c, k->file, k->line,
             "*ELEMENT, TYPE=T3D2: %zu truss elements skipped (hddyn has no truss element; "
             "Gmsh writes its physical curves this way)",
             k->ndata);
    else if (strcmp(type, "CPS3") == 0 || strcmp(type, "CPS4") == 0)
        note(c, k->file, k->line,
             "*ELEMENT, TYPE=%s read as %s (Gmsh's name for a linear surface element; it needs "
             "a *SHELL SECTION)",
             type, hdd_fe_elem_name(t));
    hdd_fe_loc at;
    if (elset && !mesh_only) {
        LOC(c, k, at);
        rc = hdd_fe_model_set_declare(c->m, HDD_FE_ELSET, elset, at, c->err);
        if (rc) return rc;
    }
    for (size_t i = 0; i < k->ndata; i++) {
        const hdd_inp_dline *l = &k->data[i];
        long id, node[4] = {0, 0, 0, 0};
        size_t nf = l->nfield;
        while (nf > 1 && l->field[nf - 1][0] == '\0')
            nf--;
        if (nf != (size_t)nn + 1)
            return fail(c, l->file, l->line, "*ELEMENT, TYPE=%s: %zu node%s given, %d expected", type, nf - 1,
                        nf == 2 ? "" : "s", nn);
        rc = hdd_inp_field_long(l, 0, 1, HDD_FE_ID_MAX, "element id", &id, c->err);
        for (int j = 0; !rc && j < nn; j++)
            rc = hdd_inp_field_long(l, (size_t)j + 1, 1, HDD_FE_ID_MAX, "node id", &node[j], c->err);
        if (rc) return rc;
        if (mesh_only) {
            rc = skip_element(c, id, l);
            if (rc) return rc;
            continue;
        }
        LOC(c, l, at);
        rc = hdd_fe_model_add_element(c->m, id, t, node, at, c->err);
        if (!rc && elset) rc = hdd_fe_model_set_add(c->m, HDD_FE_ELSET, elset, id, at, c->err);
        if (rc) return rc;
    }
    return 0;
}

/* *NSET / *ELSET: ids, names of sets of the same kind defined above, or GENERATE ranges. */
static int kw_set(ctx *c, hdd_inp_card *k, hdd_fe_set_kind kind)
{
    const char *pname = kind == HDD_FE_NSET ? "NSET" : "ELSET";
    const char *name;
    int rc = need_value(c, k, pname, &name);
    if (rc) return rc;
    int generate = hdd_inp_card_param(k, "GENERATE") != NULL;
    hdd_inp_card_param(k, "UNSORTED"); /* order is kept anyway */
    hdd_inp_card_param(k, "INTERNAL"); /* only hides the set from Abaqus/CAE */
    const char *of_elset = kind == HDD_FE_NSET ? hdd_inp_card_value(k, "ELSET") : NULL;
    hdd_fe_loc at;
    LOC(c, k, at);
    rc = hdd_fe_model_set_declare(c->m, kind, name, at, c->err);
    if (rc) return rc;
    if (of_elset) { /* *NSET, NSET=n, ELSET=e: the nodes of the elements of e, defined above */
        if (k->ndata) return fail(c, k->data[0].file, k->data[0].line, "*NSET with ELSET= takes no data lines");
        const hdd_fe_set *es = hdd_fe_model_find_set(c->m, HDD_FE_ELSET, of_elset);
        if (!es) return fail(c, k->file, k->line, "*NSET: element set %s is not defined above", of_elset);
        const size_t maxnode = sizeof c->m->elems[0].node / sizeof c->m->elems[0].node[0];
        long *ids = hdd_mem_malloc(hdd_error_allocator(c->err), (maxnode * es->n + 1) * sizeof *ids);
        if (!ids) return hdd_error_set(c->err, HDD_ENOMEM, k->file, k->line, "out of memory");
        size_t n = 0;
        for (size_t q = 0; q < es->n; q++) {
            long ei = hdd_fe_model_elem_index(c->m, es->ids[q]);
            if (ei < 0) {
                hdd_mem_free(hdd_error_allocator(c->err), ids);
                return fail(c, k->file, k->line, "*NSET: element %ld of set %s is not defined above", es->ids[q],
                            of_elset);
            }
            for (int j = 0; j < c->m->elems[ei].nnode; j++) ids[n++] = c->m->elems[ei].node[j];
        }
        qsort(ids, n, sizeof *ids, cmp_long); /* each node once, in id order */
        for (size_t q = 0; !rc && q < n; q++)
            if (q == 0 || ids[q] != ids[q - 1]) rc = hdd_fe_model_set_add(c->m, HDD_FE_NSET, name, ids[q], at, c->err);
        hdd_mem_free(hdd_error_allocator(c->err), ids);
        return rc;
    }
    for (size_t i = 0; i < k->ndata; i++) {
        const hdd_inp_dline *l = &k->data[i];
        LOC(c, l, at);
        if (generate) {
            long *ids;
            size_t n;
            rc = hdd_inp_generate(l, HDD_FE_ID_MAX, HDD_FE_ITEMS_MAX, &ids, &n, c->err);
            for (size_t j = 0; !rc && j < n; j++)
                if (kind == HDD_FE_NSET || !is_skipped(c, ids[j]))
                    rc = hdd_fe_model_set_add(c->m, kind, name, ids[j], at, c->err);
            hdd_mem_free(hdd_error_allocator(c->err), ids);
            if (rc) return rc;
            continue;
        }
        for (size_t j = 0; j < l->nfield; j++) {
            const char *f = l->field[j];
            if (f[0] == '\0') continue;
            if (hdd_inp_field_is_int(f)) {
                long id;
                rc = hdd_inp_field_long(l, j, 1, HDD_FE_ID_MAX, kind == HDD_FE_NSET ? "node id" : "element id", &id,
                                        c->err);
                if (!rc && (kind == HDD_FE_NSET || !is_skipped(c, id)))
                    rc = hdd_fe_model_set_add(c->m, kind, name, id, at, c->err);
                if (rc) return rc;
                continue;
            }
            const hdd_fe_set *src = hdd_fe_model_find_set(c->m, kind, f);
            if (!src)
                return fail(c, l->file, l->line, "*%s: '%s' is neither an id nor a %s defined above", k->keyword, f,
                            kind == HDD_FE_NSET ? "node set" : "element set");
            size_t n = src->n;
            long *copy = hdd_mem_malloc(hdd_error_allocator(c->err), (n ? n : 1) * sizeof *copy);
            if (!copy) return hdd_error_set(c->err, HDD_ENOMEM, l->file, l->line, "out of memory");
            if (n) memcpy(copy, src->ids, n * sizeof *copy); /* adding may move src->ids when src is the target */
            for (size_t q = 0; !rc && q < n; q++)
                rc = hdd_fe_model_set_add(c->m, kind, name, copy[q], at, c->err);
            hdd_mem_free(hdd_error_allocator(c->err), copy);
            if (rc) return rc;
        }
    }
    return 0;
}

static int kw_material(ctx *c, hdd_inp_card *k)
{
    const char *name;
    int rc = need_value(c, k, "NAME", &name);
    if (!rc) rc = no_data(c, k);
    if (rc) return rc;
    hdd_fe_loc at;
    LOC(c, k, at);
    size_t idx;
    rc = hdd_fe_model_add_material(c->m, name, at, &idx, c->err);
    if (rc) return rc;
    c->material = (long)idx;
    return 0;
}

static int in_material(ctx *c, hdd_inp_card *k)
{
    if (c->material < 0) return fail(c, k->file, k->line, "*%s outside a *MATERIAL definition", k->keyword);
    return 0;
}

static int kw_elastic(ctx *c, hdd_inp_card *k)
{
    const char *type = hdd_inp_card_value(k, "TYPE");
    if (type && strcmp(type, "ISO") != 0 && strcmp(type, "ISOTROPIC") != 0)
        return fail(c, k->file, k->line, "*ELASTIC: TYPE=%s is not supported (only ISOTROPIC)", type);
    int rc = in_material(c, k);
    if (!rc) rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    double E, nu;
    rc = max_fields(c, k, l, 3);
    if (!rc) rc = hdd_inp_field_real(l, 0, 0, 0, "Young's modulus", &E, c->err);
    if (!rc) rc = hdd_inp_field_real(l, 1, 0, 0, "Poisson's ratio", &nu, c->err);
    if (!rc) rc = positive(c, l, "Young's modulus", E);
    if (rc) return rc;
    if (!(nu > -1.0 && nu < 0.5)) return fail(c, l->file, l->line, "Poisson's ratio %g is outside (-1, 0.5)", nu);
    if (l->nfield >= 3 && l->field[2][0])
        note(c, l->file, l->line, "*ELASTIC: the temperature field is ignored (one temperature only)");
    hdd_fe_loc at;
    LOC(c, l, at);
    return hdd_fe_material_set_elastic(c->m, (size_t)c->material, E, nu, at, c->err);
}

static int kw_density(ctx *c, hdd_inp_card *k)
{
    int rc = in_material(c, k);
    if (!rc) rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    double rho;
    rc = max_fields(c, k, l, 2);
    if (!rc) rc = hdd_inp_field_real(l, 0, 0, 0, "density", &rho, c->err);
    /* zero is a model (massless members carrying lumped masses, e.g. NAFEMS FV4); only
     * free DOFs with neither mass nor stiffness are singular, which the solve names */
    if (!rc && !(rho >= 0)) rc = fail(c, l->file, l->line, "density must not be negative, got %g", rho);
    if (rc) return rc;
    hdd_fe_loc at;
    LOC(c, l, at);
    return hdd_fe_material_set_density(c->m, (size_t)c->material, rho, at, c->err);
}

static int kw_beam_section(ctx *c, hdd_inp_card *k)
{
    const char *elset, *mat, *sec;
    int rc = need_value(c, k, "ELSET", &elset);
    if (!rc) rc = need_value(c, k, "MATERIAL", &mat);
    if (!rc) rc = need_value(c, k, "SECTION", &sec);
    if (rc) return rc;
    hdd_fe_beam_shape shape;
    if (hdd_fe_beam_shape_parse(sec, &shape))
        return fail(c, k->file, k->line, "*BEAM SECTION: SECTION=%s is not supported (RECT, CIRC, PIPE, BOX)", sec);
    rc = need_lines(c, k, 1, 2);
    if (rc) return rc;
    size_t nd = (size_t)hdd_fe_beam_shape_ndim(shape);
    const hdd_inp_dline *l = &k->data[0];
    /* CalculiX gives CIRC two radii (an ellipse); hddyn takes them only when equal */
    size_t allowed = shape == HDD_FE_CIRC ? 2 : nd;
    double dim[6] = {0};
    rc = max_fields(c, k, l, allowed);
    for (size_t j = 0; !rc && j < nd; j++)
        rc = hdd_inp_field_real(l, j, 0, 0, "section dimension", &dim[j], c->err);
    for (size_t j = 0; !rc && j < nd; j++)
        rc = positive(c, l, "a section dimension", dim[j]);
    if (rc) return rc;
    if (shape == HDD_FE_CIRC && l->nfield >= 2 && l->field[1][0]) {
        double r2;
        rc = hdd_inp_field_real(l, 1, 0, 0, "second radius", &r2, c->err);
        if (rc) return rc;
        if (fabs(r2 - dim[0]) > 1e-12 * dim[0])
            return fail(c, l->file, l->line,
                        "*BEAM SECTION, SECTION=CIRC: radii %g and %g differ (elliptical "
                        "sections are not supported)",
                        dim[0], r2);
    }
    if (shape == HDD_FE_PIPE && !(dim[1] <= dim[0]))
        return fail(c, l->file, l->line, "*BEAM SECTION, SECTION=PIPE: wall %g thicker than the radius %g", dim[1],
                    dim[0]);
    if (shape == HDD_FE_BOX && !(dim[3] + dim[5] < dim[1] && dim[2] + dim[4] < dim[0]))
        return fail(c, l->file, l->line, "*BEAM SECTION, SECTION=BOX: walls fill the section (a %g, b %g)", dim[0],
                    dim[1]);
    double n1[3];
    const double *pn1 = NULL;
    if (k->ndata == 2) {
        const hdd_inp_dline *o = &k->data[1];
        rc = max_fields(c, k, o, 3);
        for (size_t j = 0; !rc && j < 3; j++)
            rc = hdd_inp_field_real(o, j, 1, 0.0, "orientation (n1) component", &n1[j], c->err);
        if (rc) return rc;
        if (n1[0] == 0 && n1[1] == 0 && n1[2] == 0)
            return fail(c, o->file, o->line, "*BEAM SECTION: the orientation vector n1 is zero");
        pn1 = n1;
    }
    hdd_fe_loc at;
    LOC(c, k, at);
    if ((rc = hdd_fe_model_add_beam_section(c->m, elset, mat, shape, dim, pn1, at, c->err))) return rc;
    return set_data_loc(c, l, &c->m->beams[c->m->nbeams - 1].loc_data);
}

static int kw_shell_section(ctx *c, hdd_inp_card *k)
{
    const char *elset, *mat;
    int rc = need_value(c, k, "ELSET", &elset);
    if (!rc) rc = need_value(c, k, "MATERIAL", &mat);
    if (!rc) rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    double t;
    rc = max_fields(c, k, l, 2); /* Abaqus: thickness, number of integration points (elastic: irrelevant) */
    if (!rc) rc = hdd_inp_field_real(l, 0, 0, 0, "shell thickness", &t, c->err);
    if (!rc) rc = positive(c, l, "shell thickness", t);
    if (rc) return rc;
    hdd_fe_loc at;
    LOC(c, k, at);
    if ((rc = hdd_fe_model_add_shell_section(c->m, elset, mat, t, at, c->err))) return rc;
    return set_data_loc(c, l, &c->m->shells[c->m->nshells - 1].loc_data);
}

static int kw_mass(ctx *c, hdd_inp_card *k)
{
    const char *elset;
    int rc = need_value(c, k, "ELSET", &elset);
    if (!rc) rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    double mass;
    rc = max_fields(c, k, l, 1);
    if (!rc) rc = hdd_inp_field_real(l, 0, 0, 0, "mass", &mass, c->err);
    if (!rc) rc = positive(c, l, "mass", mass);
    if (rc) return rc;
    hdd_fe_loc at;
    LOC(c, k, at);
    if ((rc = hdd_fe_model_add_mass(c->m, elset, mass, at, c->err))) return rc;
    return set_data_loc(c, l, &c->m->masses[c->m->nmasses - 1].loc_data);
}

static int kw_rotary_inertia(ctx *c, hdd_inp_card *k)
{
    const char *elset;
    int rc = need_value(c, k, "ELSET", &elset);
    if (!rc) rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    static const char *const what[6] = {"I11", "I22", "I33", "I12", "I13", "I23"};
    double I[6];
    rc = max_fields(c, k, l, 6);
    for (size_t j = 0; !rc && j < 6; j++)
        rc = hdd_inp_field_real(l, j, j >= 3, 0.0, what[j], &I[j], c->err);
    if (rc) return rc;
    for (size_t j = 0; j < 3; j++)
        if (I[j] < 0) return fail(c, l->file, l->line, "%s must not be negative, got %g", what[j], I[j]);
    if (!(I[0] + I[1] + I[2] > 0)) return fail(c, l->file, l->line, "*ROTARY INERTIA: all moments are zero");
    hdd_fe_loc at;
    LOC(c, k, at);
    if ((rc = hdd_fe_model_add_rotary_inertia(c->m, elset, I, at, c->err))) return rc;
    return set_data_loc(c, l, &c->m->rotary[c->m->nrotary - 1].loc_data);
}

static int kw_spring(ctx *c, hdd_inp_card *k)
{
    const char *elset;
    int rc = need_value(c, k, "ELSET", &elset);
    if (!rc) rc = need_lines(c, k, 2, 2);
    if (rc) return rc;
    const hdd_inp_dline *d = &k->data[0], *s = &k->data[1];
    long dof1, dof2 = 0;
    rc = max_fields(c, k, d, 2);
    if (!rc) rc = hdd_inp_field_long(d, 0, 1, 6, "spring DOF", &dof1, c->err);
    if (!rc && d->nfield >= 2 && d->field[1][0])
        rc = hdd_inp_field_long(d, 1, 1, 6, "second spring DOF", &dof2, c->err);
    double kk;
    if (!rc) rc = max_fields(c, k, s, 1);
    if (!rc) rc = hdd_inp_field_real(s, 0, 0, 0, "spring stiffness", &kk, c->err);
    if (!rc) rc = positive(c, s, "spring stiffness", kk);
    if (rc) return rc;
    hdd_fe_loc at;
    LOC(c, k, at);
    if ((rc = hdd_fe_model_add_spring(c->m, elset, (int)dof1, (int)dof2, kk, at, c->err))) return rc;
    return set_data_loc(c, s, &c->m->springs[c->m->nsprings - 1].loc_data);
}

/* *BOUNDARY data: node or node set, then a DOF range (first[, last[, 0]]) or a type. */
static int kw_boundary(ctx *c, hdd_inp_card *k)
{
    const char *op = hdd_inp_card_value(k, "OP");
    if (op && strcmp(op, "MOD") != 0)
        return fail(c, k->file, k->line, "*BOUNDARY: OP=%s is not supported (conditions only accumulate)", op);
    if (k->ndata == 0) return fail(c, k->file, k->line, "*BOUNDARY needs data lines");
    static const struct {
        const char *name;
        const char *dofs; /* DOFs fixed, as digits */
    } types[] = {{"ENCASTRE", "123456"}, {"PINNED", "123"}, {"XSYMM", "156"},  {"YSYMM", "246"},
                 {"ZSYMM", "345"},       {"XASYMM", "234"}, {"YASYMM", "135"}, {"ZASYMM", "126"}};
    for (size_t i = 0; i < k->ndata; i++) {
        const hdd_inp_dline *l = &k->data[i];
        int rc = max_fields(c, k, l, 4);
        if (rc) return rc;
        if (l->nfield < 2 || !l->field[0][0] || !l->field[1][0])
            return fail(c, l->file, l->line,
                        "*BOUNDARY: need 'node or set, first DOF[, last DOF]' or 'node or set, "
                        "ENCASTRE|PINNED|XSYMM|...'");
        const char *who = l->field[0];
        long node = 0;
        const char *nset = NULL;
        if (hdd_inp_field_is_int(who)) {
            rc = hdd_inp_field_long(l, 0, 1, HDD_FE_ID_MAX, "node id", &node, c->err);
            if (rc) return rc;
        } else {
            nset = who;
        }
        hdd_fe_loc at;
        LOC(c, l, at);
        const char *f1 = l->field[1];
        if (!hdd_inp_field_is_int(f1)) {
            size_t t = 0;
            while (t < sizeof types / sizeof types[0] && strcmp(types[t].name, f1) != 0)
                t++;
            if (t == sizeof types / sizeof types[0])
                return fail(c, l->file, l->line,
                            "*BOUNDARY: unknown type '%s' (ENCASTRE, PINNED, XSYMM, YSYMM, "
                            "ZSYMM, XASYMM, YASYMM, ZASYMM)",
                            f1);
            rc = max_fields(c, k, l, 2);
            for (const char *p = types[t].dofs; !rc && *p; p++)
                rc = hdd_fe_model_add_boundary(c->m, nset, node, *p - '0', *p - '0', at, c->err);
            if (rc) return rc;
            continue;
        }
        long first, last;
        rc = hdd_inp_field_long(l, 1, 1, 6, "first DOF", &first, c->err);
        if (!rc) {
            if (l->nfield >= 3 && l->field[2][0])
                rc = hdd_inp_field_long(l, 2, 1, 6, "last DOF", &last, c->err);
            else
                last = first;
        }
        if (rc) return rc;
        if (last < first) return fail(c, l->file, l->line, "*BOUNDARY: last DOF %ld < first DOF %ld", last, first);
        if (l->nfield >= 4 && l->field[3][0]) {
            double v;
            rc = hdd_inp_field_real(l, 3, 0, 0, "prescribed value", &v, c->err);
            if (rc) return rc;
            if (v != 0)
                return fail(c, l->file, l->line,
                            "*BOUNDARY: prescribed value %g; a modal analysis takes only zero "
                            "(fixed) conditions",
                            v);
        }
        rc = hdd_fe_model_add_boundary(c->m, nset, node, (int)first, (int)last, at, c->err);
        if (rc) return rc;
    }
    return 0;
}

/* ------------------------------------------------------------------------ history -- */

static int kw_step(ctx *c, hdd_inp_card *k)
{
    if (c->in_step)
        return fail(c, k->file, k->line, "*STEP inside the step opened at %s:%ld (missing *END STEP)", c->step->file,
                    c->step->line);
    /* parameters that do not change a linear frequency step */
    static const char *const harmless[] = {"NAME", "NLGEOM", "INC", "PERTURBATION", "AMPLITUDE"};
    for (size_t i = 0; i < sizeof harmless / sizeof harmless[0]; i++) {
        const char *v = hdd_inp_card_value(k, harmless[i]);
        if (strcmp(harmless[i], "NLGEOM") == 0 && v && strcmp(v, "NO") != 0)
            return fail(c, k->file, k->line, "*STEP, NLGEOM=%s: hddyn solves linear frequency steps only", v);
    }
    c->in_step = 1;
    c->step = k;
    /* Abaqus allows one line of step title (ignored) */
    if (k->ndata > 1) return fail(c, k->data[1].file, k->data[1].line, "*STEP takes at most one (title) line");
    return 0;
}

static int kw_frequency(ctx *c, hdd_inp_card *k)
{
    if (!c->in_step) return fail(c, k->file, k->line, "*FREQUENCY outside a *STEP");
    if (c->nfrequency++)
        return fail(c, k->file, k->line, "a second *FREQUENCY step: hddyn solves one frequency step per deck");
    static const char *const ignored[] = {"SOLVER",        "STORAGE", "EIGENSOLVER", "NORMALIZATION",
                                          "MATRIXSTORAGE", "GLOBAL",  "CYCMPC"};
    for (size_t i = 0; i < sizeof ignored / sizeof ignored[0]; i++)
        if (hdd_inp_card_param(k, ignored[i]))
            note(c, k->file, k->line,
                 "*FREQUENCY, %s ignored (hddyn picks its own eigensolver; modes are written "
                 "scaled to unit largest translation)",
                 ignored[i]);
    int rc = need_lines(c, k, 1, 1);
    if (rc) return rc;
    const hdd_inp_dline *l = &k->data[0];
    long n;
    double fmin, fmax;
    rc = max_fields(c, k, l, 3);
    if (!rc) rc = hdd_inp_field_long(l, 0, 1, 100000, "number of modes", &n, c->err);
    int has_min = l->nfield >= 2 && l->field[1][0], has_max = l->nfield >= 3 && l->field[2][0];
    if (!rc && has_min) rc = hdd_inp_field_real(l, 1, 0, 0, "lower frequency", &fmin, c->err);
    if (!rc && has_max) rc = hdd_inp_field_real(l, 2, 0, 0, "upper frequency", &fmax, c->err);
    if (rc) return rc;
    if (has_min && fmin < 0) return fail(c, l->file, l->line, "*FREQUENCY: negative lower frequency %g", fmin);
    if (has_min && has_max && !(fmax > fmin))
        return fail(c, l->file, l->line, "*FREQUENCY: upper frequency %g is not above the lower %g", fmax, fmin);
    hdd_fe_loc at;
    LOC(c, l, at);
    return hdd_fe_model_set_frequency(c->m, (int)n, has_min ? &fmin : NULL, has_max ? &fmax : NULL, at, c->err);
}

static int kw_end_step(ctx *c, hdd_inp_card *k)
{
    if (!c->in_step) return fail(c, k->file, k->line, "*END STEP without *STEP");
    c->in_step = 0;
    return no_data(c, k);
}

static int kw_output(ctx *c, hdd_inp_card *k)
{
    for (size_t i = 0; i < k->nparam; i++)
        k->param[i].used = 1;
    note(c, k->file, k->line, "*%s (an output request) ignored: hddyn writes its own outputs", k->keyword);
    return 0;
}

/* ---------------------------------------------------------------------- dispatch -- */

typedef struct kw_entry {
    const char *name;
    int (*fn)(ctx *, hdd_inp_card *);
    int where; /* 0 model definition only, 1 either, 2 step only */
    int material_option;
} kw_entry;

static int kw_nset(ctx *c, hdd_inp_card *k)
{
    return kw_set(c, k, HDD_FE_NSET);
}
static int kw_elset(ctx *c, hdd_inp_card *k)
{
    return kw_set(c, k, HDD_FE_ELSET);
}

static const kw_entry keywords[] = {
    {"HEADING", kw_heading, 0, 0},
    {"NODE", kw_node, 0, 0},
    {"ELEMENT", kw_element, 0, 0},
    {"NSET", kw_nset, 0, 0},
    {"ELSET", kw_elset, 0, 0},
    {"MATERIAL", kw_material, 0, 0},
    {"ELASTIC", kw_elastic, 0, 1},
    {"DENSITY", kw_density, 0, 1},
    {"BEAM SECTION", kw_beam_section, 0, 0},
    {"SHELL SECTION", kw_shell_section, 0, 0},
    {"MASS", kw_mass, 0, 0},
    {"ROTARY INERTIA", kw_rotary_inertia, 0, 0},
    {"SPRING", kw_spring, 0, 0},
    {"BOUNDARY", kw_boundary, 1, 0},
    {"STEP", kw_step, 0, 0},
    {"FREQUENCY", kw_frequency, 2, 0},
    {"END STEP", kw_end_step, 2, 0},
    {"NODE FILE", kw_output, 1, 0},
    {"EL FILE", kw_output, 1, 0},
    {"NODE PRINT", kw_output, 1, 0},
    {"EL PRINT", kw_output, 1, 0},
    {"NODE OUTPUT", kw_output, 1, 0},
    {"ELEMENT OUTPUT", kw_output, 1, 0},
    {"OUTPUT", kw_output, 1, 0},
    {"CONTACT FILE", kw_output, 1, 0},
    {"CONTACT PRINT", kw_output, 1, 0},
    {"SECTION PRINT", kw_output, 1, 0},
};

static int interpret(ctx *c, hdd_inp_deck *d)
{
    size_t nk = sizeof keywords / sizeof keywords[0];
    for (size_t i = 0; i < hdd_inp_deck_ncards(d); i++) {
        hdd_inp_card *k = hdd_inp_deck_card(d, i);
        const kw_entry *e = NULL;
        for (size_t j = 0; j < nk && !e; j++)
            if (strcmp(keywords[j].name, k->keyword) == 0) e = &keywords[j];
        if (!e)
            return fail(c, k->file, k->line, "unknown keyword *%s (see docs/modal.md for the subset read)", k->keyword);
        if (!e->material_option) c->material = -1;
        if (e->where == 0 && c->in_step)
            return fail(c, k->file, k->line, "*%s inside a step (model data go before *STEP)", k->keyword);
        if (e->where == 2 && !c->in_step && e->fn != kw_end_step && e->fn != kw_frequency)
            return fail(c, k->file, k->line, "*%s outside a *STEP", k->keyword);
        int rc = e->fn(c, k);
        if (rc) return rc;
        for (size_t p = 0; p < k->nparam; p++)
            if (!k->param[p].used)
                return fail(c, k->file, k->line, "*%s: unknown parameter %s", k->keyword, k->param[p].name);
    }
    if (c->in_step) return fail(c, c->step->file, c->step->line, "*STEP without *END STEP");
    return 0;
}

static int read_deck(hdd_inp_deck *d, hdd_fe_model **out, hdd_fe_inp_notes *notes, hdd_error *err)
{
    hdd_fe_model *m = NULL;
    int rc = hdd_fe_model_create(&m, err);
    if (rc) return rc;
    ctx c = {0};
    c.m = m;
    c.notes = notes;
    c.err = err;
    c.material = -1;
    rc = interpret(&c, d);
    if (!rc) rc = hdd_fe_model_validate(m, err);
    hdd_mem_free(hdd_error_allocator(err), c.skipped);
    if (rc) {
        hdd_fe_model_free(m);
        if (notes) hdd_fe_inp_notes_free(notes);
        return rc;
    }
    *out = m;
    return 0;
}

int hdd_fe_inp_read(const char *path, hdd_fe_model **out, hdd_fe_inp_notes *notes, hdd_error *err)
{
    *out = NULL;
    if (notes) {
        memset(notes, 0, sizeof *notes);
        notes->alloc = *hdd_error_allocator(err);
    }
    hdd_inp_deck *d = NULL;
    int rc = hdd_inp_deck_read(path, &d, err);
    if (!rc) rc = read_deck(d, out, notes, err);
    hdd_inp_deck_free(d);
    return rc;
}

int hdd_fe_inp_read_string(const char *name, const char *text, hdd_fe_model **out, hdd_fe_inp_notes *notes,
                           hdd_error *err)
{
    *out = NULL;
    if (notes) {
        memset(notes, 0, sizeof *notes);
        notes->alloc = *hdd_error_allocator(err);
    }
    hdd_inp_deck *d = NULL;
    int rc = hdd_inp_deck_read_string(name, text, &d, err);
    if (!rc) rc = read_deck(d, out, notes, err);
    hdd_inp_deck_free(d);
    return rc;
}
