/* assemble.c: sparse symmetric assembly of K and M (theory.md 5.4).
 *
 * The pattern is built once from the node graph (which nodes share an element), as 6x6
 * node blocks of the upper triangle in compressed sparse column form, so memory is the
 * final non-zero count (no triplet list). Element matrices are added in place. Constraints
 * (*BOUNDARY), the DOF restriction (--dofs) and DOFs that no element touches (zero stiffness
 * and zero mass, e.g. rotations of a node that carries only a point mass) are eliminated
 * by renumbering: the free equations keep their order, so the upper triangle stays upper. */
#include "fe/fe_internal.h"
#include "hddyn/eig.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void hdd_fe_csc_symv(const hdd_fe_csc *A, const double *x, double *y)
{
    hdd_eig_symv(A->n, A->colptr, A->rowind, A->val, x, y);
}

static void csc_free(const hdd_allocator *a, hdd_fe_csc *A)
{
    hdd_mem_free(a, A->colptr);
    hdd_mem_free(a, A->rowind);
    hdd_mem_free(a, A->val);
    memset(A, 0, sizeof *A);
}

void hdd_fe_system_free(hdd_fe_system *s)
{
    if (!s) return;
    hdd_allocator a = s->alloc; /* s itself is freed through it last */
    hdd_mem_free(&a, s->eq);
    csc_free(&a, &s->K);
    csc_free(&a, &s->M);
    csc_free(&a, &s->K_all);
    csc_free(&a, &s->M_all);
    hdd_mem_free(&a, s);
}

static int cmp_size(const void *a, const void *b)
{
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return (x > y) - (x < y);
}

/* Node graph: for each node c, the sorted distinct nodes r <= c sharing an element with it
 * (always including c). nbr_ptr has nnodes + 1 entries. */
static int node_graph(const hdd_allocator *al, const hdd_fe_model *m, const hdd_fe_resolved *r, size_t **nbr_ptr,
                      size_t **nbr)
{
    size_t nn = m->nnodes;
    size_t *cnt = hdd_mem_calloc(al, nn + 1, sizeof *cnt);
    if (!cnt) return HDD_ENOMEM;
    for (size_t c = 0; c < nn; c++)
        cnt[c + 1] = 1; /* diagonal */
    for (size_t e = 0; e < m->nelems; e++) {
        int k = m->elems[e].nnode;
        const size_t *en = &r->enode[4 * e];
        for (int a = 0; a < k; a++)
            for (int b = 0; b < k; b++)
                if (en[b] < en[a]) cnt[en[a] + 1]++;
    }
    for (size_t c = 0; c < nn; c++)
        cnt[c + 1] += cnt[c];
    size_t *list = hdd_mem_malloc(al, (cnt[nn] + 1) * sizeof *list);
    size_t *fill = hdd_mem_malloc(al, (nn + 1) * sizeof *fill);
    if (!list || !fill) {
        hdd_mem_free(al, cnt);
        hdd_mem_free(al, list);
        hdd_mem_free(al, fill);
        return HDD_ENOMEM;
    }
    memcpy(fill, cnt, nn * sizeof *fill);
    for (size_t c = 0; c < nn; c++)
        list[fill[c]++] = c;
    for (size_t e = 0; e < m->nelems; e++) {
        int k = m->elems[e].nnode;
        const size_t *en = &r->enode[4 * e];
        for (int a = 0; a < k; a++)
            for (int b = 0; b < k; b++)
                if (en[b] < en[a]) list[fill[en[a]]++] = en[b];
    }
    /* sort and deduplicate each column in place, compacting */
    size_t out = 0;
    size_t start = 0;
    for (size_t c = 0; c < nn; c++) {
        size_t end = cnt[c + 1];
        qsort(list + start, end - start, sizeof *list, cmp_size);
        cnt[c] = out;
        for (size_t p = start; p < end; p++)
            if (p == start || list[p] != list[p - 1]) list[out++] = list[p];
        start = end;
    }
    cnt[nn] = out;
    hdd_mem_free(al, fill);
    *nbr_ptr = cnt;
    *nbr = list;
    return HDD_OK;
}

typedef struct pattern {
    size_t nn;
    const size_t *nbr_ptr, *nbr;
    hdd_fe_csc *K, *M;
} pattern;

/* Position of (row dof gi, col dof gj), gi <= gj, in the CSC arrays. */
static size_t locate(const pattern *p, size_t gi, size_t gj)
{
    size_t rn = gi / 6, cn = gj / 6;
    const size_t *lo = p->nbr + p->nbr_ptr[cn], *hi = p->nbr + p->nbr_ptr[cn + 1];
    size_t k = 0;
    while (lo < hi) { /* binary search for rn */
        const size_t *mid = lo + (hi - lo) / 2;
        if (*mid < rn)
            lo = mid + 1;
        else
            hi = mid;
    }
    k = (size_t)(lo - (p->nbr + p->nbr_ptr[cn]));
    return p->K->colptr[gj] + 6 * k + gi % 6;
}

static void scatter(const pattern *p, int nn, const size_t *en, const double *Ke, const double *Me)
{
    int n = 6 * nn;
    for (int j = 0; j < n; j++) {
        size_t gj = 6 * en[j / 6] + (size_t)(j % 6);
        for (int i = 0; i < n; i++) {
            size_t gi = 6 * en[i / 6] + (size_t)(i % 6);
            if (gi > gj) continue;
            double kv = Ke ? Ke[j * n + i] : 0, mv = Me ? Me[j * n + i] : 0;
            if (kv == 0 && mv == 0) continue;
            size_t q = locate(p, gi, gj);
            p->K->val[q] += kv;
            p->M->val[q] += mv;
        }
    }
}

static int alloc_csc(const hdd_allocator *a, hdd_fe_csc *A, size_t n, size_t nnz)
{
    A->n = n;
    A->colptr = hdd_mem_calloc(a, n + 1, sizeof *A->colptr);
    A->rowind = hdd_mem_malloc(a, (nnz + 1) * sizeof *A->rowind);
    A->val = hdd_mem_calloc(a, nnz + 1, sizeof *A->val);
    return (A->colptr && A->rowind && A->val) ? HDD_OK : HDD_ENOMEM;
}

static int element_matrices(const hdd_fe_model *m, const hdd_fe_resolved *r, size_t e, double *Ke, double *Me)
{
    const hdd_fe_element *el = &m->elems[e];
    const size_t *en = &r->enode[4 * e];
    int n = 6 * el->nnode;
    memset(Ke, 0, (size_t)(n * n) * sizeof *Ke);
    memset(Me, 0, (size_t)(n * n) * sizeof *Me);
    switch (el->type) {
    case HDD_FE_B31: {
        const hdd_fe_beam_section *s = &m->beams[r->prop[e]];
        const hdd_fe_material *mat = &m->materials[r->mat[e]];
        hdd_fe_beam_props bp;
        const char *why;
        if (hdd_fe_beam_section_props(s, mat->nu, &bp, &why) != HDD_OK) return HDD_EPARSE;
        return hdd_fe_beam_matrices(m->nodes[en[0]].x, m->nodes[en[1]].x, s->n1, &bp, mat->E,
                                    mat->E / (2 * (1 + mat->nu)), mat->rho, Ke, Me);
    }
    case HDD_FE_S3:
    case HDD_FE_S4:
    case HDD_FE_S4R: {
        const hdd_fe_shell_section *s = &m->shells[r->prop[e]];
        const hdd_fe_material *mat = &m->materials[r->mat[e]];
        double x[4][3];
        for (int k = 0; k < el->nnode; k++)
            memcpy(x[k], m->nodes[en[k]].x, sizeof x[k]);
        return hdd_fe_shell_matrices(el->nnode, (const double(*)[3])x, s->thickness, mat->E, mat->nu, mat->rho, Ke, Me);
    }
    case HDD_FE_MASS: {
        double ms = m->masses[r->prop[e]].mass;
        for (int d = 0; d < 3; d++)
            Me[d * 6 + d] = ms;
        return HDD_OK;
    }
    case HDD_FE_ROTARYI: {
        const double *I = m->rotary[r->prop[e]].I;
        const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
        for (int k = 0; k < 6; k++) {
            int a = 3 + ij[k][0], b = 3 + ij[k][1];
            Me[b * 6 + a] = Me[a * 6 + b] = I[k];
        }
        return HDD_OK;
    }
    case HDD_FE_SPRING1: {
        const hdd_fe_spring_prop *p = &m->springs[r->prop[e]];
        int d = p->dof1 - 1;
        Ke[d * 6 + d] = p->k;
        return HDD_OK;
    }
    case HDD_FE_SPRING2: {
        const hdd_fe_spring_prop *p = &m->springs[r->prop[e]];
        int a = p->dof1 - 1, b = 6 + p->dof2 - 1;
        Ke[a * 12 + a] += p->k;
        Ke[b * 12 + b] += p->k;
        Ke[b * 12 + a] -= p->k;
        Ke[a * 12 + b] -= p->k;
        return HDD_OK;
    }
    default:
        return HDD_EINVAL;
    }
}

/* Marks constrained DOFs in eq (-1) from the boundary conditions. */
static void apply_bcs(const hdd_fe_model *m, long *eq)
{
    hdd_fe_bc_iter it = {0};
    const hdd_fe_boundary *b;
    long ni;
    while (hdd_fe_bc_next(m, &it, &b, &ni))
        for (int d = b->first; d <= b->last; d++)
            eq[6 * (size_t)ni + (size_t)(d - 1)] = -1;
}

/* Extracts the free-equation submatrix of A (upper CSC) into B. */
static int extract(const hdd_allocator *a, const hdd_fe_csc *A, const long *eq, size_t nfree, hdd_fe_csc *B)
{
    size_t nnz = 0;
    for (size_t j = 0; j < A->n; j++) {
        if (eq[j] < 0) continue;
        for (size_t p = A->colptr[j]; p < A->colptr[j + 1]; p++)
            if (eq[A->rowind[p]] >= 0) nnz++;
    }
    if (alloc_csc(a, B, nfree, nnz) != HDD_OK) return HDD_ENOMEM;
    size_t q = 0, c = 0;
    for (size_t j = 0; j < A->n; j++) {
        if (eq[j] < 0) continue;
        B->colptr[c] = q;
        for (size_t p = A->colptr[j]; p < A->colptr[j + 1]; p++)
            if (eq[A->rowind[p]] >= 0) {
                B->rowind[q] = (size_t)eq[A->rowind[p]];
                B->val[q++] = A->val[p];
            }
        c++;
    }
    B->colptr[nfree] = q;
    return HDD_OK;
}

int hdd_fe_assemble(const hdd_fe_model *m, unsigned dof_mask, hdd_fe_system **out, hdd_error *err)
{
    *out = NULL;
    if (dof_mask == 0) dof_mask = HDD_FE_DOF_ALL;
    if (dof_mask & ~HDD_FE_DOF_ALL) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "invalid DOF mask 0x%x", dof_mask);
    hdd_fe_resolved r;
    int rc = hdd_fe_resolve(m, &r, err);
    if (rc != HDD_OK) return rc;
    size_t *nbr_ptr = NULL, *nbr = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_fe_system *s = hdd_mem_calloc(a, 1, sizeof *s);
    if (s) s->alloc = *a;
    if (!s || node_graph(a, m, &r, &nbr_ptr, &nbr) != HDD_OK) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory assembling the model");
        goto fail;
    }
    size_t nn = m->nnodes, nd = 6 * nn;
    s->nnodes = nn;
    s->ndof_all = nd;
    s->dof_mask = dof_mask;
    /* pattern sizes: column (c, d) holds 6 rows per neighbour r < c and d + 1 of node c */
    size_t nnz = 0;
    for (size_t c = 0; c < nn; c++) {
        size_t nb = nbr_ptr[c + 1] - nbr_ptr[c];
        nnz += 36 * (nb - 1) + 21;
    }
    if (alloc_csc(a, &s->K_all, nd, nnz) != HDD_OK || alloc_csc(a, &s->M_all, nd, nnz) != HDD_OK) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory: %zu matrix entries", nnz);
        goto fail;
    }
    size_t q = 0;
    for (size_t c = 0; c < nn; c++)
        for (size_t d = 0; d < 6; d++) {
            s->K_all.colptr[6 * c + d] = q;
            for (size_t p = nbr_ptr[c]; p < nbr_ptr[c + 1]; p++) {
                size_t rn = nbr[p], top = (rn == c) ? d + 1 : 6;
                for (size_t dr = 0; dr < top; dr++)
                    s->K_all.rowind[q++] = 6 * rn + dr;
            }
        }
    s->K_all.colptr[nd] = q;
    memcpy(s->M_all.colptr, s->K_all.colptr, (nd + 1) * sizeof *s->M_all.colptr);
    memcpy(s->M_all.rowind, s->K_all.rowind, q * sizeof *s->M_all.rowind);
    pattern pat = {nn, nbr_ptr, nbr, &s->K_all, &s->M_all};
    double Ke[24 * 24], Me[24 * 24];
    for (size_t e = 0; e < m->nelems; e++) {
        const hdd_fe_element *el = &m->elems[e];
        if ((rc = element_matrices(m, &r, e, Ke, Me)) != HDD_OK) {
            rc = hdd_error_set(err, HDD_EPARSE, HDD_FE_SRC(m, el->loc), "element %ld (%s) is degenerate", el->id,
                               hdd_fe_elem_name(el->type));
            goto fail;
        }
        if (!hdd_all_finite(Ke, (size_t)(36 * el->nnode * el->nnode)) ||
            !hdd_all_finite(Me, (size_t)(36 * el->nnode * el->nnode))) {
            rc = hdd_error_set(err, HDD_ENUMERIC, HDD_FE_SRC(m, el->loc), "element %ld gives non-finite matrices",
                               el->id);
            goto fail;
        }
        scatter(&pat, el->nnode, &r.enode[4 * e], Ke, Me);
    }
    /* equation numbers */
    s->eq = hdd_mem_malloc(a, (nd + 1) * sizeof *s->eq);
    if (!s->eq) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    for (size_t i = 0; i < nd; i++)
        s->eq[i] = (dof_mask >> (i % 6)) & 1u ? 0 : -1;
    apply_bcs(m, s->eq);
    for (size_t j = 0; j < nd; j++) {
        size_t dp = s->K_all.colptr[j + 1] - 1; /* diagonal is last in its column */
        if (s->K_all.val[dp] == 0 && s->M_all.val[dp] == 0) s->eq[j] = -1;
    }
    size_t nfree = 0;
    for (size_t i = 0; i < nd; i++)
        if (s->eq[i] >= 0) s->eq[i] = (long)nfree++;
    s->ndof = nfree;
    if (nfree == 0) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "no free degree of freedom is left after constraints");
        goto fail;
    }
    if (extract(a, &s->K_all, s->eq, nfree, &s->K) != HDD_OK || extract(a, &s->M_all, s->eq, nfree, &s->M) != HDD_OK) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    hdd_mem_free(a, nbr_ptr);
    hdd_mem_free(a, nbr);
    hdd_fe_resolved_free(&r);
    *out = s;
    return HDD_OK;
fail:
    hdd_mem_free(a, nbr_ptr);
    hdd_mem_free(a, nbr);
    hdd_fe_resolved_free(&r);
    hdd_fe_system_free(s);
    return rc;
}
