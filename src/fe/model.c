/* model.c: the finite-element model container (see fe.h): creation, the add functions the
 * .inp reader calls, id -> index hash maps (open addressing, linear probing, so ids cost
 * no memory beyond the items themselves) and lookups. */
#include "fe/fe_internal.h"

#include <math.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

enum { CAP_NODES, CAP_ELEMS, CAP_MATS, CAP_BEAMS, CAP_SHELLS, CAP_MASSES, CAP_ROT, CAP_SPRINGS, CAP_SETS, CAP_BCS, CAP_COUNT };

typedef struct idmap {
    size_t cap; /* power of two, 0 when empty */
    long *key;  /* 0 = empty slot (ids are >= 1) */
    size_t *val;
    size_t n;
} idmap;

/* what the public struct does not show: each array's capacity and the id -> index maps */
struct hdd_fe_model_store {
    idmap nodes, elems;
    size_t cap[CAP_COUNT];
};

static const char *const elem_names[HDD_FE_NTYPES] = {"B31",  "S3",      "S4",      "S4R",
                                                      "MASS", "ROTARYI", "SPRING1", "SPRING2"};
static const int elem_nn[HDD_FE_NTYPES] = {2, 3, 4, 4, 1, 1, 1, 2};
static const char *const shape_names[HDD_FE_NSHAPES] = {"RECT", "CIRC", "PIPE", "BOX"};
static const int shape_nd[HDD_FE_NSHAPES] = {2, 1, 2, 6};

int hdd_fe_elem_nnodes(hdd_fe_elem_type t)
{
    return (t >= 0 && t < HDD_FE_NTYPES) ? elem_nn[t] : 0;
}
const char *hdd_fe_elem_name(hdd_fe_elem_type t)
{
    return (t >= 0 && t < HDD_FE_NTYPES) ? elem_names[t] : "?";
}

int hdd_fe_elem_type_parse(const char *name, hdd_fe_elem_type *t)
{
    for (int i = 0; name && i < HDD_FE_NTYPES; i++)
        if (strcasecmp(name, elem_names[i]) == 0) {
            *t = (hdd_fe_elem_type)i;
            return HDD_OK;
        }
    return HDD_EINVAL;
}

int hdd_fe_beam_shape_ndim(hdd_fe_beam_shape s)
{
    return (s >= 0 && s < HDD_FE_NSHAPES) ? shape_nd[s] : 0;
}

int hdd_fe_beam_shape_parse(const char *name, hdd_fe_beam_shape *s)
{
    for (int i = 0; name && i < HDD_FE_NSHAPES; i++)
        if (strcasecmp(name, shape_names[i]) == 0) {
            *s = (hdd_fe_beam_shape)i;
            return HDD_OK;
        }
    return HDD_EINVAL;
}

/* ---- id maps ----------------------------------------------------------------------- */

static size_t hash_id(long id, size_t cap)
{
    uint64_t h = (uint64_t)id * 0x9E3779B97F4A7C15ull;
    return (size_t)(h >> 17) & (cap - 1);
}

static long idmap_get(const idmap *m, long id)
{
    if (m->cap == 0) return -1;
    for (size_t i = hash_id(id, m->cap);; i = (i + 1) & (m->cap - 1)) {
        if (m->key[i] == 0) return -1;
        if (m->key[i] == id) return (long)m->val[i];
    }
}

static int idmap_grow(const hdd_allocator *a, idmap *m)
{
    size_t ncap = m->cap ? 2 * m->cap : 64;
    long *nk = hdd_mem_calloc(a, ncap, sizeof *nk);
    size_t *nv = hdd_mem_malloc(a, ncap * sizeof *nv);
    if (!nk || !nv) {
        hdd_mem_free(a, nk);
        hdd_mem_free(a, nv);
        return HDD_ENOMEM;
    }
    for (size_t i = 0; i < m->cap; i++) {
        if (m->key[i] == 0) continue;
        size_t j = hash_id(m->key[i], ncap);
        while (nk[j] != 0)
            j = (j + 1) & (ncap - 1);
        nk[j] = m->key[i];
        nv[j] = m->val[i];
    }
    hdd_mem_free(a, m->key);
    hdd_mem_free(a, m->val);
    m->key = nk;
    m->val = nv;
    m->cap = ncap;
    return HDD_OK;
}

/* Inserts id -> v; the caller has checked that id is absent. */
static int idmap_put(const hdd_allocator *a, idmap *m, long id, size_t v)
{
    if (2 * (m->n + 1) > m->cap && idmap_grow(a, m) != HDD_OK) return HDD_ENOMEM;
    size_t i = hash_id(id, m->cap);
    while (m->key[i] != 0)
        i = (i + 1) & (m->cap - 1);
    m->key[i] = id;
    m->val[i] = v;
    m->n++;
    return HDD_OK;
}

static void idmap_free(const hdd_allocator *a, idmap *m)
{
    hdd_mem_free(a, m->key);
    hdd_mem_free(a, m->val);
}

/* ---- creation ---------------------------------------------------------------------- */

int hdd_fe_model_create(hdd_fe_model **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_fe_model *m = hdd_mem_calloc(a, 1, sizeof *m);
    if (!m) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory creating the FE model");
    m->alloc = *a;
    m->store = hdd_mem_calloc(&m->alloc, 1, sizeof *m->store);
    if (!m->store) {
        hdd_mem_free(&m->alloc, m);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory creating the FE model");
    }
    *out = m;
    return HDD_OK;
}

void hdd_fe_model_free(hdd_fe_model *m)
{
    if (!m) return;
    hdd_allocator a = m->alloc; /* m itself is freed through it last */
    hdd_mem_free(&a, m->heading);
    for (int i = 0; i < m->nsources; i++)
        hdd_mem_free(&a, m->sources[i]);
    HDD_MEM_FREE_ALL(&a, m->sources, m->nodes, m->elems, m->materials, m->beams, m->shells, m->masses, m->rotary,
                     m->springs);
    for (size_t i = 0; i < m->nsets; i++) {
        hdd_mem_free(&a, m->sets[i].ids);
        hdd_mem_free(&a, m->sets[i].locs);
    }
    hdd_mem_free(&a, m->sets);
    hdd_mem_free(&a, m->bcs);
    if (m->store) {
        idmap_free(&a, &m->store->nodes);
        idmap_free(&a, &m->store->elems);
        hdd_mem_free(&a, m->store);
    }
    hdd_mem_free(&a, m);
}

const char *hdd_fe_model_source(const hdd_fe_model *m, hdd_fe_loc at)
{
    if (!m || at.file < 0 || at.file >= m->nsources) return NULL;
    return m->sources[at.file];
}

int hdd_fe_model_add_source(hdd_fe_model *m, const char *name, int *file, hdd_error *err)
{
    if (!name) name = "";
    for (int i = 0; i < m->nsources; i++)
        if (strcmp(m->sources[i], name) == 0) {
            *file = i;
            return HDD_OK;
        }
    char **ns = hdd_mem_realloc(&m->alloc, m->sources, (size_t)(m->nsources + 1) * sizeof *ns);
    if (!ns) return hdd_error_nomem(err);
    m->sources = ns;
    ns[m->nsources] = hdd_mem_strdup(&m->alloc, name);
    if (!ns[m->nsources]) return hdd_error_nomem(err);
    *file = m->nsources++;
    return HDD_OK;
}

int hdd_fe_model_set_heading(hdd_fe_model *m, const char *text, hdd_error *err)
{
    char *h = hdd_mem_strdup(&m->alloc, text ? text : "");
    if (!h) return hdd_error_nomem(err);
    hdd_mem_free(&m->alloc, m->heading);
    m->heading = h;
    return HDD_OK;
}

/* Grows array *p of *cap items of size sz so that it holds n + 1. */
static int grow(const hdd_fe_model *m, void **p, size_t *cap, size_t n, size_t sz, hdd_fe_loc at, hdd_error *err)
{
    if (n >= HDD_FE_ITEMS_MAX)
        return hdd_error_set(err, HDD_ELIMIT, hdd_fe_model_source(m, at), at.line,
                             "more than %lu items of one kind in the model", (unsigned long)HDD_FE_ITEMS_MAX);
    if (n < *cap) return HDD_OK;
    size_t nc = *cap ? *cap * 2 : 16;
    void *q = hdd_mem_realloc(&m->alloc, *p, nc * sz);
    if (!q) return hdd_error_set(err, HDD_ENOMEM, hdd_fe_model_source(m, at), at.line, "out of memory");
    *p = q;
    *cap = nc;
    return HDD_OK;
}

#define SRC(at) hdd_fe_model_source(m, (at)), (at).line

static int check_id(const hdd_fe_model *m, long id, const char *what, hdd_fe_loc at, hdd_error *err)
{
    if (id < 1 || id > HDD_FE_ID_MAX)
        return hdd_error_set(err, HDD_ELIMIT, SRC(at), "%s id %ld is outside 1..%ld", what, id, HDD_FE_ID_MAX);
    return HDD_OK;
}

static int check_name(const hdd_fe_model *m, const char *name, const char *what, hdd_fe_loc at, hdd_error *err)
{
    if (!name || !name[0]) return hdd_error_set(err, HDD_EPARSE, SRC(at), "%s name is empty", what);
    if (strlen(name) > HDD_FE_NAME_MAX)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "%s name '%.40s...' is longer than %d characters", what, name,
                             HDD_FE_NAME_MAX);
    return HDD_OK;
}

static int check_finite(const hdd_fe_model *m, const double *v, size_t n, const char *what, hdd_fe_loc at,
                        hdd_error *err)
{
    if (!hdd_all_finite(v, n)) return hdd_error_set(err, HDD_EPARSE, SRC(at), "%s is not a finite number", what);
    return HDD_OK;
}

int hdd_fe_model_add_node(hdd_fe_model *m, long id, const double x[3], hdd_fe_loc at, hdd_error *err)
{
    int rc;
    if ((rc = check_id(m, id, "node", at, err)) != HDD_OK) return rc;
    if ((rc = check_finite(m, x, 3, "node coordinate", at, err)) != HDD_OK) return rc;
    long prev = idmap_get(&m->store->nodes, id);
    if (prev >= 0)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "node %ld is defined twice (first at line %ld)", id,
                             m->nodes[prev].loc.line);
    if ((rc = grow(m, (void **)&m->nodes, &m->store->cap[CAP_NODES], m->nnodes, sizeof *m->nodes, at, err)) != HDD_OK)
        return rc;
    if (idmap_put(&m->alloc, &m->store->nodes, id, m->nnodes) != HDD_OK)
        return hdd_error_set(err, HDD_ENOMEM, SRC(at), "out of memory");
    hdd_fe_node *n = &m->nodes[m->nnodes++];
    n->id = id;
    memcpy(n->x, x, sizeof n->x);
    n->loc = at;
    return HDD_OK;
}

int hdd_fe_model_add_element(hdd_fe_model *m, long id, hdd_fe_elem_type type, const long *node, hdd_fe_loc at,
                             hdd_error *err)
{
    int rc;
    if ((rc = check_id(m, id, "element", at, err)) != HDD_OK) return rc;
    int nn = hdd_fe_elem_nnodes(type);
    if (nn == 0) return hdd_error_set(err, HDD_EPARSE, SRC(at), "element %ld has an unknown type", id);
    for (int i = 0; i < nn; i++)
        if ((rc = check_id(m, node[i], "node", at, err)) != HDD_OK) return rc;
    long prev = idmap_get(&m->store->elems, id);
    if (prev >= 0)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "element %ld is defined twice (first at line %ld)", id,
                             m->elems[prev].loc.line);
    if ((rc = grow(m, (void **)&m->elems, &m->store->cap[CAP_ELEMS], m->nelems, sizeof *m->elems, at, err)) != HDD_OK)
        return rc;
    if (idmap_put(&m->alloc, &m->store->elems, id, m->nelems) != HDD_OK)
        return hdd_error_set(err, HDD_ENOMEM, SRC(at), "out of memory");
    hdd_fe_element *e = &m->elems[m->nelems++];
    memset(e, 0, sizeof *e);
    e->id = id;
    e->type = type;
    e->nnode = nn;
    for (int i = 0; i < nn; i++)
        e->node[i] = node[i];
    e->loc = at;
    return HDD_OK;
}

long hdd_fe_model_node_index(const hdd_fe_model *m, long id)
{
    return idmap_get(&m->store->nodes, id);
}
long hdd_fe_model_elem_index(const hdd_fe_model *m, long id)
{
    return idmap_get(&m->store->elems, id);
}

/* ---- materials and properties ------------------------------------------------------ */

int hdd_fe_model_add_material(hdd_fe_model *m, const char *name, hdd_fe_loc at, size_t *idx, hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, name, "material", at, err)) != HDD_OK) return rc;
    for (size_t i = 0; i < m->nmaterials; i++)
        if (strcasecmp(m->materials[i].name, name) == 0)
            return hdd_error_set(err, HDD_EPARSE, SRC(at), "material '%s' is defined twice (first at line %ld)", name,
                                 m->materials[i].loc.line);
    if ((rc = grow(m, (void **)&m->materials, &m->store->cap[CAP_MATS], m->nmaterials, sizeof *m->materials, at, err)) !=
        HDD_OK)
        return rc;
    hdd_fe_material *mat = &m->materials[m->nmaterials];
    memset(mat, 0, sizeof *mat);
    snprintf(mat->name, sizeof mat->name, "%s", name);
    mat->loc = at;
    *idx = m->nmaterials++;
    return HDD_OK;
}

int hdd_fe_material_set_elastic(hdd_fe_model *m, size_t idx, double E, double nu, hdd_fe_loc at, hdd_error *err)
{
    if (idx >= m->nmaterials) return hdd_error_set(err, HDD_EINVAL, SRC(at), "no material %zu", idx);
    hdd_fe_material *mat = &m->materials[idx];
    if (mat->has_elastic) return hdd_error_set(err, HDD_EPARSE, SRC(at), "material '%s' has *ELASTIC twice", mat->name);
    double v[2] = {E, nu};
    int rc = check_finite(m, v, 2, "elastic constant", at, err);
    if (rc != HDD_OK) return rc;
    mat->E = E;
    mat->nu = nu;
    mat->has_elastic = 1;
    mat->loc_elastic = at;
    return HDD_OK;
}

int hdd_fe_material_set_density(hdd_fe_model *m, size_t idx, double rho, hdd_fe_loc at, hdd_error *err)
{
    if (idx >= m->nmaterials) return hdd_error_set(err, HDD_EINVAL, SRC(at), "no material %zu", idx);
    hdd_fe_material *mat = &m->materials[idx];
    if (mat->has_density) return hdd_error_set(err, HDD_EPARSE, SRC(at), "material '%s' has *DENSITY twice", mat->name);
    int rc = check_finite(m, &rho, 1, "density", at, err);
    if (rc != HDD_OK) return rc;
    mat->rho = rho;
    mat->has_density = 1;
    mat->loc_density = at;
    return HDD_OK;
}

int hdd_fe_model_add_beam_section(hdd_fe_model *m, const char *elset, const char *material, hdd_fe_beam_shape shape,
                                  const double *dim, const double *n1, hdd_fe_loc at, hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, elset, "element set", at, err)) != HDD_OK) return rc;
    if ((rc = check_name(m, material, "material", at, err)) != HDD_OK) return rc;
    int nd = hdd_fe_beam_shape_ndim(shape);
    if (nd == 0) return hdd_error_set(err, HDD_EPARSE, SRC(at), "unknown beam section shape");
    if ((rc = check_finite(m, dim, (size_t)nd, "section dimension", at, err)) != HDD_OK) return rc;
    if (n1 && (rc = check_finite(m, n1, 3, "orientation n1", at, err)) != HDD_OK) return rc;
    if ((rc = grow(m, (void **)&m->beams, &m->store->cap[CAP_BEAMS], m->nbeams, sizeof *m->beams, at, err)) != HDD_OK)
        return rc;
    hdd_fe_beam_section *s = &m->beams[m->nbeams++];
    memset(s, 0, sizeof *s);
    snprintf(s->elset, sizeof s->elset, "%s", elset);
    snprintf(s->material, sizeof s->material, "%s", material);
    s->shape = shape;
    for (int i = 0; i < nd; i++)
        s->dim[i] = dim[i];
    if (n1) {
        s->has_n1 = 1;
        memcpy(s->n1, n1, sizeof s->n1);
    } else {
        s->n1[2] = -1.0;
    }
    s->loc = at;
    return HDD_OK;
}

int hdd_fe_model_add_shell_section(hdd_fe_model *m, const char *elset, const char *material, double thickness,
                                   hdd_fe_loc at, hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, elset, "element set", at, err)) != HDD_OK) return rc;
    if ((rc = check_name(m, material, "material", at, err)) != HDD_OK) return rc;
    if ((rc = check_finite(m, &thickness, 1, "shell thickness", at, err)) != HDD_OK) return rc;
    if ((rc = grow(m, (void **)&m->shells, &m->store->cap[CAP_SHELLS], m->nshells, sizeof *m->shells, at, err)) != HDD_OK)
        return rc;
    hdd_fe_shell_section *s = &m->shells[m->nshells++];
    memset(s, 0, sizeof *s);
    snprintf(s->elset, sizeof s->elset, "%s", elset);
    snprintf(s->material, sizeof s->material, "%s", material);
    s->thickness = thickness;
    s->loc = at;
    return HDD_OK;
}

int hdd_fe_model_add_mass(hdd_fe_model *m, const char *elset, double mass, hdd_fe_loc at, hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, elset, "element set", at, err)) != HDD_OK) return rc;
    if ((rc = check_finite(m, &mass, 1, "mass", at, err)) != HDD_OK) return rc;
    if ((rc = grow(m, (void **)&m->masses, &m->store->cap[CAP_MASSES], m->nmasses, sizeof *m->masses, at, err)) != HDD_OK)
        return rc;
    hdd_fe_mass_prop *p = &m->masses[m->nmasses++];
    memset(p, 0, sizeof *p);
    snprintf(p->elset, sizeof p->elset, "%s", elset);
    p->mass = mass;
    p->loc = at;
    return HDD_OK;
}

int hdd_fe_model_add_rotary_inertia(hdd_fe_model *m, const char *elset, const double I[6], hdd_fe_loc at,
                                    hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, elset, "element set", at, err)) != HDD_OK) return rc;
    if ((rc = check_finite(m, I, 6, "rotary inertia", at, err)) != HDD_OK) return rc;
    if ((rc = grow(m, (void **)&m->rotary, &m->store->cap[CAP_ROT], m->nrotary, sizeof *m->rotary, at, err)) != HDD_OK)
        return rc;
    hdd_fe_rotary_prop *p = &m->rotary[m->nrotary++];
    memset(p, 0, sizeof *p);
    snprintf(p->elset, sizeof p->elset, "%s", elset);
    memcpy(p->I, I, sizeof p->I);
    p->loc = at;
    return HDD_OK;
}

int hdd_fe_model_add_spring(hdd_fe_model *m, const char *elset, int dof1, int dof2, double k, hdd_fe_loc at,
                            hdd_error *err)
{
    int rc;
    if ((rc = check_name(m, elset, "element set", at, err)) != HDD_OK) return rc;
    if ((rc = check_finite(m, &k, 1, "spring stiffness", at, err)) != HDD_OK) return rc;
    if (dof1 < 1 || dof1 > 6 || dof2 < 0 || dof2 > 6)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "spring degree of freedom must be 1..6");
    if ((rc = grow(m, (void **)&m->springs, &m->store->cap[CAP_SPRINGS], m->nsprings, sizeof *m->springs, at, err)) != HDD_OK)
        return rc;
    hdd_fe_spring_prop *p = &m->springs[m->nsprings++];
    memset(p, 0, sizeof *p);
    snprintf(p->elset, sizeof p->elset, "%s", elset);
    p->dof1 = dof1;
    p->dof2 = dof2;
    p->k = k;
    p->loc = at;
    return HDD_OK;
}

/* ---- sets -------------------------------------------------------------------------- */

static hdd_fe_set *find_set(const hdd_fe_model *m, hdd_fe_set_kind kind, const char *name)
{
    for (size_t i = 0; i < m->nsets; i++)
        if (m->sets[i].kind == kind && strcasecmp(m->sets[i].name, name) == 0) return &m->sets[i];
    return NULL;
}

const hdd_fe_set *hdd_fe_model_find_set(const hdd_fe_model *m, hdd_fe_set_kind kind, const char *name)
{
    return name ? find_set(m, kind, name) : NULL;
}

/* Finds or creates the set; *out is the set on success and NULL on every failure. */
static int declare(hdd_fe_model *m, hdd_fe_set_kind kind, const char *name, hdd_fe_loc at, hdd_fe_set **out,
                   hdd_error *err)
{
    int rc;
    *out = NULL;
    if (kind != HDD_FE_NSET && kind != HDD_FE_ELSET) return hdd_error_set(err, HDD_EINVAL, SRC(at), "invalid set kind");
    if ((rc = check_name(m, name, kind == HDD_FE_NSET ? "node set" : "element set", at, err)) != HDD_OK) return rc;
    hdd_fe_set *s = find_set(m, kind, name);
    if (!s) {
        if ((rc = grow(m, (void **)&m->sets, &m->store->cap[CAP_SETS], m->nsets, sizeof *m->sets, at, err)) != HDD_OK)
            return rc;
        s = &m->sets[m->nsets++];
        memset(s, 0, sizeof *s);
        snprintf(s->name, sizeof s->name, "%s", name);
        s->kind = kind;
        s->loc = at;
    }
    *out = s;
    return HDD_OK;
}

int hdd_fe_model_set_declare(hdd_fe_model *m, hdd_fe_set_kind kind, const char *name, hdd_fe_loc at, hdd_error *err)
{
    hdd_fe_set *s;
    return declare(m, kind, name, at, &s, err);
}

int hdd_fe_model_set_add(hdd_fe_model *m, hdd_fe_set_kind kind, const char *name, long id, hdd_fe_loc at,
                         hdd_error *err)
{
    int rc;
    if ((rc = check_id(m, id, kind == HDD_FE_NSET ? "node" : "element", at, err)) != HDD_OK) return rc;
    hdd_fe_set *s;
    if ((rc = declare(m, kind, name, at, &s, err)) != HDD_OK) return rc;
    if (s->n >= s->cap) {
        size_t cap = s->cap, cap2 = s->cap;
        if ((rc = grow(m, (void **)&s->ids, &cap, s->n, sizeof *s->ids, at, err)) != HDD_OK) return rc;
        if ((rc = grow(m, (void **)&s->locs, &cap2, s->n, sizeof *s->locs, at, err)) != HDD_OK) return rc;
        s->cap = cap;
    }
    s->locs[s->n] = at;
    s->ids[s->n++] = id;
    return HDD_OK;
}

int hdd_fe_model_add_boundary(hdd_fe_model *m, const char *nset, long node, int first, int last, hdd_fe_loc at,
                              hdd_error *err)
{
    int rc;
    int byset = nset && nset[0];
    if (byset && (rc = check_name(m, nset, "node set", at, err)) != HDD_OK) return rc;
    if (!byset && (rc = check_id(m, node, "node", at, err)) != HDD_OK) return rc;
    if (first < 1 || last > 6 || first > last)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "boundary DOF range %d..%d is not within 1..6", first, last);
    if ((rc = grow(m, (void **)&m->bcs, &m->store->cap[CAP_BCS], m->nbcs, sizeof *m->bcs, at, err)) != HDD_OK) return rc;
    hdd_fe_boundary *b = &m->bcs[m->nbcs++];
    memset(b, 0, sizeof *b);
    if (byset) snprintf(b->nset, sizeof b->nset, "%s", nset);
    b->node = byset ? 0 : node;
    b->first = first;
    b->last = last;
    b->loc = at;
    return HDD_OK;
}

int hdd_fe_model_set_frequency(hdd_fe_model *m, int nmodes, const double *fmin_hz, const double *fmax_hz, hdd_fe_loc at,
                               hdd_error *err)
{
    if (nmodes < 1) return hdd_error_set(err, HDD_EPARSE, SRC(at), "*FREQUENCY needs at least 1 mode");
    if ((fmin_hz && !isfinite(*fmin_hz)) || (fmax_hz && !isfinite(*fmax_hz)))
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "frequency bound is not a finite number");
    if (fmin_hz && fmax_hz && *fmax_hz <= *fmin_hz)
        return hdd_error_set(err, HDD_EPARSE, SRC(at), "upper frequency %g Hz is not above the lower %g Hz", *fmax_hz,
                             *fmin_hz);
    hdd_fe_frequency *f = &m->frequency;
    memset(f, 0, sizeof *f);
    f->present = 1;
    f->nmodes = nmodes;
    if (fmin_hz) {
        f->has_fmin = 1;
        f->fmin_hz = *fmin_hz;
    }
    if (fmax_hz) {
        f->has_fmax = 1;
        f->fmax_hz = *fmax_hz;
    }
    f->loc = at;
    return HDD_OK;
}
