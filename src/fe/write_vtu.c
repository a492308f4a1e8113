/* write_vtu.c: mode shapes as a VTK XML UnstructuredGrid (.vtu, ASCII), the format of
 * "VTK File Formats" (VTK User's Guide, XML formats): Points, Cells (connectivity, offsets,
 * types), PointData (node_id and one displacement vector per mode), CellData (element_id,
 * element_type) and FieldData (freq_hz). ParaView's "Warp By Vector" animates a mode. */
#include <stdio.h>
#include <string.h>

#include "fe/write_internal.h"
#include "hddyn/io.h"

/* VTK cell type codes (vtkCellType.h) */
enum { VTK_VERTEX = 1, VTK_LINE = 3, VTK_TRIANGLE = 5, VTK_QUAD = 9 };

static int vtk_type(hdd_fe_elem_type t)
{
    switch (t) {
    case HDD_FE_B31:
    case HDD_FE_SPRING2: return VTK_LINE;
    case HDD_FE_S3: return VTK_TRIANGLE;
    case HDD_FE_S4:
    case HDD_FE_S4R: return VTK_QUAD;
    default: return VTK_VERTEX;
    }
}

static void num(FILE *f, double v)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    fputs(b, f);
}

int hdd_fe_write_vtu(FILE *f, const hdd_fe_model *m, const hdd_fe_modes *r, hdd_error *err)
{
    int rc = hdd_fe_modes_check_finite(r, err);
    if (rc) return rc;
    if (r->nnodes != m->nnodes)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "mode shapes have %zu nodes, the model %zu", r->nnodes,
                             m->nnodes);
    hdd_fe_idmap map;
    rc = hdd_fe_idmap_build(m, &map, err);
    if (rc) return rc;
    /* connectivity first, so that a missing node fails before anything is written */
    size_t nconn = 0;
    for (size_t e = 0; e < m->nelems; e++) nconn += (size_t)m->elems[e].nnode;
    long *conn = hdd_mem_malloc(hdd_error_allocator(err), (nconn ? nconn : 1) * sizeof *conn);
    if (!conn) {
        hdd_fe_idmap_free(&map);
        return hdd_error_nomem(err);
    }
    size_t c = 0;
    for (size_t e = 0; e < m->nelems; e++)
        for (int j = 0; j < m->elems[e].nnode; j++) {
            long idx = hdd_fe_idmap_find(&map, m->elems[e].node[j]);
            if (idx < 0) {
                hdd_mem_free(hdd_error_allocator(err), conn);
                hdd_fe_idmap_free(&map);
                return hdd_error_set(err, HDD_EINVAL, NULL, 0, "element %ld names node %ld, which is not defined",
                                     m->elems[e].id, m->elems[e].node[j]);
            }
            conn[c++] = idx;
        }
    hdd_fe_idmap_free(&map);

    fprintf(f, "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
               "header_type=\"UInt64\">\n  <UnstructuredGrid>\n");
    fprintf(f, "    <FieldData>\n      <DataArray type=\"Float64\" Name=\"freq_hz\" NumberOfTuples=\"%zu\" "
               "format=\"ascii\">\n       ",
            r->nmodes);
    for (size_t k = 0; k < r->nmodes; k++) {
        fputc(' ', f);
        num(f, r->freq_hz[k]);
    }
    fprintf(f, "\n      </DataArray>\n    </FieldData>\n");
    fprintf(f, "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", m->nnodes, m->nelems);
    fprintf(f, "      <PointData%s>\n", r->nmodes ? " Vectors=\"mode_1\"" : "");
    fprintf(f, "        <DataArray type=\"Int64\" Name=\"node_id\" format=\"ascii\">\n");
    for (size_t i = 0; i < m->nnodes; i++) {
        fprintf(f, "%s%ld", i % 10 ? " " : "          ", m->nodes[i].id);
        if (i % 10 == 9 || i + 1 == m->nnodes) fputc('\n', f);
    }
    fprintf(f, "        </DataArray>\n");
    size_t ld = 6 * r->nnodes;
    for (size_t k = 0; k < r->nmodes; k++) {
        fprintf(f, "        <DataArray type=\"Float64\" Name=\"mode_%zu\" NumberOfComponents=\"3\" format=\"ascii\">\n",
                k + 1);
        for (size_t i = 0; i < m->nnodes; i++) {
            const double *u = r->shape + ld * k + 6 * i;
            char b[3 * 34 + 16], *p = b;
            memcpy(p, "         ", 9);
            p += 9;
            for (int d = 0; d < 3; d++) {
                *p++ = ' ';
                p += hdd_fmt_real_digits(p, 32, u[d], HDD_FE_SHAPE_DIGITS); /* 12 digits: the bulk of the file (see write_internal.h) */
            }
            *p++ = '\n';
            fwrite(b, 1, (size_t)(p - b), f);
        }
        fprintf(f, "        </DataArray>\n");
    }
    fprintf(f, "      </PointData>\n      <CellData>\n");
    fprintf(f, "        <DataArray type=\"Int64\" Name=\"element_id\" format=\"ascii\">\n");
    for (size_t e = 0; e < m->nelems; e++) fprintf(f, "          %ld\n", m->elems[e].id);
    fprintf(f, "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"element_type\" format=\"ascii\">\n");
    for (size_t e = 0; e < m->nelems; e++) fprintf(f, "          %d\n", (int)m->elems[e].type);
    fprintf(f, "        </DataArray>\n      </CellData>\n");
    fprintf(f, "      <Points>\n        <DataArray type=\"Float64\" Name=\"coordinates\" NumberOfComponents=\"3\" "
               "format=\"ascii\">\n");
    for (size_t i = 0; i < m->nnodes; i++) {
        fputs("          ", f);
        num(f, m->nodes[i].x[0]);
        fputc(' ', f);
        num(f, m->nodes[i].x[1]);
        fputc(' ', f);
        num(f, m->nodes[i].x[2]);
        fputc('\n', f);
    }
    fprintf(f, "        </DataArray>\n      </Points>\n      <Cells>\n");
    fprintf(f, "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    c = 0;
    for (size_t e = 0; e < m->nelems; e++) {
        fputs("         ", f);
        for (int j = 0; j < m->elems[e].nnode; j++) fprintf(f, " %ld", conn[c++]);
        fputc('\n', f);
    }
    fprintf(f, "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    size_t off = 0;
    for (size_t e = 0; e < m->nelems; e++) {
        off += (size_t)m->elems[e].nnode;
        fprintf(f, "          %zu\n", off);
    }
    fprintf(f, "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (size_t e = 0; e < m->nelems; e++) fprintf(f, "          %d\n", vtk_type(m->elems[e].type));
    fprintf(f, "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    hdd_mem_free(hdd_error_allocator(err), conn);
    if (ferror(f)) return hdd_error_set(err, HDD_EIO, "modes.vtu", 0, "write error");
    return 0;
}
