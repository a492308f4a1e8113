/* validate.c: whole-model checks and reference resolution (hdd_fe_model_validate). Every
 * error names the deck line of the item at fault: the element for a missing node, the
 * section for a missing material or set, the set for a member that does not exist. */
#include "fe/fe_internal.h"

#include <math.h>
#include <string.h>
#include <strings.h>

#define SRC(at) HDD_FE_SRC(m, at)

void hdd_fe_resolved_free(hdd_fe_resolved *r)
{
    if (!r) return;
    hdd_allocator a = r->alloc;
    hdd_mem_free(&a, r->enode);
    hdd_mem_free(&a, r->prop);
    hdd_mem_free(&a, r->mat);
    memset(r, 0, sizeof *r);
    r->alloc = a;
}

static long find_material(const hdd_fe_model *m, const char *name)
{
    for (size_t i = 0; i < m->nmaterials; i++)
        if (strcasecmp(m->materials[i].name, name) == 0) return (long)i;
    return -1;
}

/* Which property kind applies to an element type: 0 beam, 1 shell, 2 mass, 3 rotary, 4 spring. */
static int prop_kind(hdd_fe_elem_type t)
{
    switch (t) {
    case HDD_FE_B31:
        return 0;
    case HDD_FE_S3:
    case HDD_FE_S4:
    case HDD_FE_S4R:
        return 1;
    case HDD_FE_MASS:
        return 2;
    case HDD_FE_ROTARYI:
        return 3;
    default:
        return 4;
    }
}

static const char *const kind_name[5] = {"*BEAM SECTION", "*SHELL SECTION", "*MASS", "*ROTARY INERTIA", "*SPRING"};

/* Assigns property `idx` of kind `kind` to every element of elset. */
static int assign(const hdd_fe_model *m, hdd_fe_resolved *r, int kind, size_t idx, const char *elset, hdd_fe_loc at,
                  hdd_error *err)
{
    const hdd_fe_set *s = hdd_fe_model_find_set(m, HDD_FE_ELSET, elset);
    if (!s)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "%s names element set '%s', which is not defined",
                             kind_name[kind], elset);
    for (size_t k = 0; k < s->n; k++) {
        long e = hdd_fe_model_elem_index(m, s->ids[k]);
        if (e < 0)
            return hdd_error_set(err, HDD_EPARSE, SRC(s->locs[k]),
                                 "element set '%s' names element %ld, which is not defined", s->name, s->ids[k]);
        const hdd_fe_element *el = &m->elems[e];
        if (prop_kind(el->type) != kind)
            return hdd_error_set(err, HDD_EPARSE, SRC(at),
                                 "%s on element set '%s' cannot apply to element %ld of type %s", kind_name[kind],
                                 elset, el->id, hdd_fe_elem_name(el->type));
        if (r->prop[e] >= 0 && r->prop[e] != (long)idx)
            return hdd_error_set(err, HDD_EPARSE, SRC(at), "element %ld already has a %s (element set '%s')", el->id,
                                 kind_name[kind], elset);
        r->prop[e] = (long)idx;
    }
    return HDD_OK;
}

static int check_material(const hdd_fe_model *m, const char *name, hdd_fe_loc at, long *out, hdd_error *err)
{
    long i = find_material(m, name);
    if (i < 0) return hdd_error_set(err, HDD_EPARSE, SRC(at), "material '%s' is not defined", name);
    const hdd_fe_material *mat = &m->materials[i];
    if (!mat->has_elastic)
        return hdd_error_set(err, HDD_EPARSE, SRC(mat->loc), "material '%s' has no *ELASTIC", mat->name);
    if (!(mat->E > 0))
        return hdd_error_set(err, HDD_EPARSE, SRC(mat->loc_elastic),
                             "Young's modulus of '%s' must be positive (got %g)", mat->name, mat->E);
    if (!(mat->nu > -1.0 && mat->nu < 0.5))
        return hdd_error_set(err, HDD_EPARSE, SRC(mat->loc_elastic),
                             "Poisson ratio of '%s' must be in (-1, 0.5) (got %g)", mat->name, mat->nu);
    if (!mat->has_density)
        return hdd_error_set(err, HDD_EPARSE, SRC(mat->loc),
                             "material '%s' has no *DENSITY (a modal analysis needs it)", mat->name);
    if (!(mat->rho >= 0)) /* zero: massless members (lumped masses carry the inertia) */
        return hdd_error_set(err, HDD_EPARSE, SRC(mat->loc_density), "density of '%s' must not be negative (got %g)",
                             mat->name, mat->rho);
    *out = i;
    return HDD_OK;
}

static int check_node_set(const hdd_fe_model *m, const hdd_fe_set *s, hdd_error *err)
{
    for (size_t k = 0; k < s->n; k++)
        if (hdd_fe_model_node_index(m, s->ids[k]) < 0)
            return hdd_error_set(err, HDD_EPARSE, SRC(s->locs[k]), "node set '%s' names node %ld, which is not defined",
                                 s->name, s->ids[k]);
    return HDD_OK;
}

/* Step 1: every element's nodes exist and are distinct; their indices into r->enode. */
static int resolve_element_nodes(const hdd_fe_model *m, hdd_fe_resolved *r, hdd_error *err)
{
    for (size_t e = 0; e < m->nelems; e++) {
        const hdd_fe_element *el = &m->elems[e];
        r->prop[e] = -1;
        r->mat[e] = -1;
        for (int k = 0; k < el->nnode; k++) {
            long ni = hdd_fe_model_node_index(m, el->node[k]);
            if (ni < 0)
                return hdd_error_set(err, HDD_EPARSE, SRC(el->loc),
                                     "element %ld refers to node %ld, which is not defined", el->id, el->node[k]);
            for (int j = 0; j < k; j++)
                if (el->node[j] == el->node[k])
                    return hdd_error_set(err, HDD_EPARSE, SRC(el->loc), "element %ld names node %ld twice", el->id,
                                         el->node[k]);
            r->enode[4 * e + (size_t)k] = (size_t)ni;
        }
    }
    return HDD_OK;
}

/* A rotary inertia tensor is positive semi-definite with a positive trace (Sylvester on
 * its minors). */
static int rotary_ok(const double *I)
{
    double d2 = I[0] * I[1] - I[3] * I[3];
    double d3 = I[0] * (I[1] * I[2] - I[5] * I[5]) - I[3] * (I[3] * I[2] - I[5] * I[4]) +
                I[4] * (I[3] * I[5] - I[1] * I[4]);
    double tr = I[0] + I[1] + I[2];
    return !(!(tr > 0) || I[0] < 0 || I[1] < 0 || I[2] < 0 || d2 < -1e-12 * tr * tr || d3 < -1e-12 * tr * tr * tr);
}

/* Step 2: each property card (sections, masses, rotary inertias, springs) is valid and is
 * assigned to the elements of its set. */
static int resolve_properties(const hdd_fe_model *m, hdd_fe_resolved *r, hdd_error *err)
{
    int rc;
    for (size_t i = 0; i < m->nbeams; i++) {
        const hdd_fe_beam_section *s = &m->beams[i];
        long mi;
        if ((rc = check_material(m, s->material, s->loc, &mi, err)) != HDD_OK) return rc;
        hdd_fe_beam_props bp;
        const char *why = "";
        if (hdd_fe_beam_section_props(s, m->materials[mi].nu, &bp, &why) != HDD_OK)
            return hdd_error_set(err, HDD_EPARSE, SRC(s->loc), "beam section on '%s': %s", s->elset, why);
        if ((rc = assign(m, r, 0, i, s->elset, s->loc, err)) != HDD_OK) return rc;
    }
    for (size_t i = 0; i < m->nshells; i++) {
        const hdd_fe_shell_section *s = &m->shells[i];
        long mi;
        if ((rc = check_material(m, s->material, s->loc, &mi, err)) != HDD_OK) return rc;
        if (!(s->thickness > 0))
            return hdd_error_set(err, HDD_EPARSE, SRC(s->loc), "shell thickness on '%s' must be positive (got %g)",
                                 s->elset, s->thickness);
        if ((rc = assign(m, r, 1, i, s->elset, s->loc, err)) != HDD_OK) return rc;
    }
    for (size_t i = 0; i < m->nmasses; i++) {
        const hdd_fe_mass_prop *p = &m->masses[i];
        if (!(p->mass > 0))
            return hdd_error_set(err, HDD_EPARSE, SRC(p->loc), "mass on '%s' must be positive (got %g)", p->elset,
                                 p->mass);
        if ((rc = assign(m, r, 2, i, p->elset, p->loc, err)) != HDD_OK) return rc;
    }
    for (size_t i = 0; i < m->nrotary; i++) {
        const hdd_fe_rotary_prop *p = &m->rotary[i];
        if (!rotary_ok(p->I))
            return hdd_error_set(err, HDD_EPARSE, SRC(p->loc), "rotary inertia on '%s' is not positive semi-definite",
                                 p->elset);
        if ((rc = assign(m, r, 3, i, p->elset, p->loc, err)) != HDD_OK) return rc;
    }
    for (size_t i = 0; i < m->nsprings; i++) {
        const hdd_fe_spring_prop *p = &m->springs[i];
        if (!(p->k > 0))
            return hdd_error_set(err, HDD_EPARSE, SRC(p->loc), "spring stiffness on '%s' must be positive (got %g)",
                                 p->elset, p->k);
        if ((rc = assign(m, r, 4, i, p->elset, p->loc, err)) != HDD_OK) return rc;
    }
    return HDD_OK;
}

/* Step 3, one element: it has a property, and its geometry suits it (a beam has length
 * and an orientation off its axis, a shell has area, a SPRING2 has two DOFs). */
static int check_element(const hdd_fe_model *m, hdd_fe_resolved *r, size_t e, hdd_error *err)
{
    const hdd_fe_element *el = &m->elems[e];
    int kind = prop_kind(el->type);
    if (r->prop[e] < 0)
        return hdd_error_set(err, HDD_EPARSE, SRC(el->loc), "element %ld (%s) has no %s", el->id,
                             hdd_fe_elem_name(el->type), kind_name[kind]);
    const size_t *en = &r->enode[4 * e];
    if (kind == 0) {
        const hdd_fe_beam_section *s = &m->beams[r->prop[e]];
        r->mat[e] = find_material(m, s->material);
        double lam[9], L;
        if (hdd_fe_beam_frame(m->nodes[en[0]].x, m->nodes[en[1]].x, s->n1, lam, &L) != HDD_OK)
            return hdd_error_set(err, HDD_EPARSE, SRC(el->loc),
                                 L > 0 ? "beam element %ld: orientation n1 is parallel to its axis"
                                       : "beam element %ld has zero length",
                                 el->id);
    } else if (kind == 1) {
        const hdd_fe_shell_section *s = &m->shells[r->prop[e]];
        r->mat[e] = find_material(m, s->material);
        double x[4][3];
        for (int k = 0; k < el->nnode; k++)
            memcpy(x[k], m->nodes[en[k]].x, sizeof x[k]);
        double area = hdd_fe_shell_area(el->nnode, (const double(*)[3])x);
        double scale = 0;
        for (int k = 1; k < el->nnode; k++)
            for (int d = 0; d < 3; d++)
                scale = fmax(scale, fabs(x[k][d] - x[0][d]));
        if (!(area > 1e-12 * scale * scale))
            return hdd_error_set(err, HDD_EPARSE, SRC(el->loc), "shell element %ld has zero area", el->id);
    } else if (kind == 4) {
        const hdd_fe_spring_prop *p = &m->springs[r->prop[e]];
        if (el->type == HDD_FE_SPRING2 && p->dof2 == 0)
            return hdd_error_set(err, HDD_EPARSE, SRC(p->loc), "*SPRING on '%s' needs two DOFs for SPRING2 element %ld",
                                 p->elset, el->id);
    }
    return HDD_OK;
}

/* Step 4: every *BOUNDARY names a node or node set that exists. */
static int check_boundaries(const hdd_fe_model *m, hdd_error *err)
{
    for (size_t i = 0; i < m->nbcs; i++) {
        const hdd_fe_boundary *b = &m->bcs[i];
        if (b->nset[0]) {
            if (!hdd_fe_model_find_set(m, HDD_FE_NSET, b->nset))
                return hdd_error_set(err, HDD_EPARSE, SRC(b->loc),
                                     "*BOUNDARY names node set '%s', which is not defined", b->nset);
        } else if (hdd_fe_model_node_index(m, b->node) < 0) {
            return hdd_error_set(err, HDD_EPARSE, SRC(b->loc), "*BOUNDARY names node %ld, which is not defined",
                                 b->node);
        }
    }
    return HDD_OK;
}

int hdd_fe_resolve(const hdd_fe_model *m, hdd_fe_resolved *r, hdd_error *err)
{
    int rc = HDD_OK;
    memset(r, 0, sizeof *r);
    r->alloc = *hdd_error_allocator(err);
    const hdd_allocator *a = &r->alloc;
    size_t ne = m->nelems;
    r->nelems = ne;
    r->enode = hdd_mem_calloc(a, 4 * ne + 1, sizeof *r->enode);
    r->prop = hdd_mem_malloc(a, (ne + 1) * sizeof *r->prop);
    r->mat = hdd_mem_malloc(a, (ne + 1) * sizeof *r->mat);
    if (!r->enode || !r->prop || !r->mat) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory validating the model");
        goto fail;
    }
    if (m->nnodes == 0) {
        rc = hdd_error_set(err, HDD_EPARSE, hdd_fe_model_source(m, (hdd_fe_loc){0, 0}), 0, "the model has no nodes");
        goto fail;
    }
    if (ne == 0) {
        rc = hdd_error_set(err, HDD_EPARSE, hdd_fe_model_source(m, (hdd_fe_loc){0, 0}), 0, "the model has no elements");
        goto fail;
    }
    if ((rc = resolve_element_nodes(m, r, err)) != HDD_OK) goto fail;
    for (size_t i = 0; i < m->nsets; i++)
        if (m->sets[i].kind == HDD_FE_NSET && (rc = check_node_set(m, &m->sets[i], err)) != HDD_OK) goto fail;
    if ((rc = resolve_properties(m, r, err)) != HDD_OK) goto fail;
    for (size_t e = 0; e < ne; e++)
        if ((rc = check_element(m, r, e, err)) != HDD_OK) goto fail;
    if ((rc = check_boundaries(m, err)) != HDD_OK) goto fail;
    return HDD_OK;
fail:
    hdd_fe_resolved_free(r);
    return rc;
}

int hdd_fe_model_validate(const hdd_fe_model *m, hdd_error *err)
{
    hdd_fe_resolved r;
    int rc = hdd_fe_resolve(m, &r, err);
    if (rc == HDD_OK) hdd_fe_resolved_free(&r);
    return rc;
}
