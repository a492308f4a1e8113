/* write_vtu.c: the whirl modes of the `hddyn rotor` job at one speed as a VTK XML
 * UnstructuredGrid (modes.vtu, ASCII; "VTK File Formats", VTK User's Guide, XML formats) for
 * ParaView: the shaft as a polyline of its nodes on the z axis, with the complex mode shapes
 * as point data (mode_K_re, mode_K_im: the translations (u, v, 0) of x = Re + i Im; the
 * motion is Re cos(wd t) - Im sin(wd t)), and for every mode the whirl orbit of each node as
 * a closed polyline of ORBIT_POINTS points at (u(t), v(t), z), scaled so that the largest
 * orbit of the mode has a radius of a tenth of the rotor's length (cell data `mode`, so that
 * ParaView's Threshold shows one mode). Field data: speed_rpm, and per mode wd_hz,
 * damping_ratio and whirl (0 forward, 1 backward, 2 mixed). */
#include <math.h>
#include <stdio.h>

#include "job_internal.h"

#define ORBIT_POINTS 36

enum { VTK_POLY_LINE = 4 };

static void num(FILE *f, double v)
{
    char b[40];
    hdd_fmt_real(b, sizeof b, v);
    fputs(b, f);
}

static void field(FILE *f, const char *name, size_t n, const double *v, int integer)
{
    fprintf(f, "      <DataArray type=\"%s\" Name=\"%s\" NumberOfTuples=\"%zu\" format=\"ascii\">\n       ",
            integer ? "Int32" : "Float64", name, n);
    for (size_t k = 0; k < n; k++) {
        fputc(' ', f);
        if (integer)
            fprintf(f, "%d", (int)v[k]);
        else
            num(f, v[k]);
    }
    fprintf(f, "\n      </DataArray>\n");
}

size_t rd_vtu_speed(const hdd_rotordyn_job *job)
{
    const hdd_rd_campbell *c = job->camp;
    size_t best = c->nspeeds - 1;
    if (job->mode_speed >= 0)
        for (size_t k = 0; k < c->nspeeds; k++)
            if (fabs(c->at[k].omega - job->mode_speed) < fabs(c->at[best].omega - job->mode_speed)) best = k;
    return best;
}

int rd_write_vtu(const hdd_rotordyn_job *job, FILE *f, hdd_error *err)
{
    const hdd_rotordyn_model *m = job->model;
    const hdd_rd_modes *md = &job->camp->at[rd_vtu_speed(job)];
    size_t nn = m->nnodes, nm = md->nmodes, nf = 4 * nn;
    double len = m->z[nn - 1] - m->z[0];
    for (size_t i = 0; i < nf * nm; i++)
        if (!isfinite(md->shape_re[i]) || !isfinite(md->shape_im[i]))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "modes.vtu: a non-finite mode shape");
    size_t npts = nn + nm * nn * ORBIT_POINTS, ncell = 1 + nm * nn;
    fprintf(f, "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
               "header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <FieldData>\n");
    double sp = md->omega / (M_PI / 30); /* as campbell.csv writes it */
    field(f, "speed_rpm", 1, &sp, 0);
    double buf[3][64];
    size_t nq = nm < 64 ? nm : 64;
    for (size_t k = 0; k < nq; k++) {
        buf[0][k] = md->wd[k] / (2 * M_PI);
        buf[1][k] = md->zeta[k];
        buf[2][k] = md->whirl[k];
    }
    field(f, "wd_hz", nq, buf[0], 0);
    field(f, "damping_ratio", nq, buf[1], 0);
    field(f, "whirl", nq, buf[2], 1);
    fprintf(f, "    </FieldData>\n    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n", npts, ncell);
    /* points: the shaft, then the orbits mode by mode, node by node */
    fprintf(f, "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (size_t i = 0; i < nn; i++) {
        fprintf(f, "          0 0 ");
        num(f, m->z[i]);
        fputc('\n', f);
    }
    hdd_rd_orbits *ob = NULL;
    int rc = hdd_rd_orbits_create(nn, ORBIT_POINTS, &ob, err);
    for (size_t k = 0; k < nm && !rc; k++) {
        rc = hdd_rotordyn_mode_orbits(md, k, 0.1 * len, ob, err);
        for (size_t q = 0; q < nn * ORBIT_POINTS && !rc; q++) {
            fprintf(f, "          ");
            num(f, ob->x[q]);
            fputc(' ', f);
            num(f, ob->y[q]);
            fputc(' ', f);
            num(f, m->z[q / ORBIT_POINTS]);
            fputc('\n', f);
        }
    }
    hdd_rd_orbits_free(ob);
    if (rc) return rc;
    fprintf(f, "        </DataArray>\n      </Points>\n      <Cells>\n");
    fprintf(f, "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n          ");
    for (size_t i = 0; i < nn; i++)
        fprintf(f, "%zu ", i);
    fputc('\n', f);
    for (size_t c = 0; c < nm * nn; c++) {
        size_t o = nn + c * ORBIT_POINTS;
        fprintf(f, "          ");
        for (int q = 0; q <= ORBIT_POINTS; q++)
            fprintf(f, "%zu ", o + (size_t)(q % ORBIT_POINTS)); /* closed: back to the first point */
        fputc('\n', f);
    }
    fprintf(f,
            "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n          ");
    for (size_t c = 0; c < ncell; c++)
        fprintf(f, "%zu ", nn + c * (ORBIT_POINTS + 1));
    fprintf(f,
            "\n        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n          ");
    for (size_t c = 0; c < ncell; c++)
        fprintf(f, "%d ", VTK_POLY_LINE);
    fprintf(f, "\n        </DataArray>\n      </Cells>\n");
    fprintf(f, "      <CellData Scalars=\"mode\">\n        <DataArray type=\"Int32\" Name=\"mode\" format=\"ascii\">\n"
               "          0");
    for (size_t c = 0; c < nm * nn; c++)
        fprintf(f, " %zu", c / nn + 1);
    fprintf(f, "\n        </DataArray>\n      </CellData>\n");
    /* point data: the shapes on the shaft's points (zero on the orbit points) */
    fprintf(f, "      <PointData%s>\n", nm ? " Vectors=\"mode_1_re\"" : "");
    for (size_t k = 0; k < nm; k++)
        for (int part = 0; part < 2; part++) {
            const double *x = (part ? md->shape_im : md->shape_re) + k * nf;
            fprintf(f,
                    "        <DataArray type=\"Float64\" Name=\"mode_%zu_%s\" NumberOfComponents=\"3\" "
                    "format=\"ascii\">\n",
                    k + 1, part ? "im" : "re");
            for (size_t i = 0; i < nn; i++) {
                fprintf(f, "          ");
                num(f, x[4 * i]);
                fputc(' ', f);
                num(f, x[4 * i + 1]);
                fprintf(f, " 0\n");
            }
            for (size_t i = nn; i < npts; i++)
                fputs((i - nn) % 12 == 0                       ? "          0 0 0"
                      : ((i - nn) % 12 == 11 || i + 1 == npts) ? " 0 0 0\n"
                                                               : " 0 0 0",
                      f);
            if ((npts - nn) % 12 == 1) fputc('\n', f);
            fprintf(f, "        </DataArray>\n");
        }
    fprintf(f, "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    return HDD_OK;
}
