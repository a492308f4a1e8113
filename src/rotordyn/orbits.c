/* orbits.c: the whirl orbits of one mode, the geometry that every picture of a rotor's mode
 * shape is drawn from (whirl_modes_3d.png, modes.vtu). A node's complex translations U, V
 * move it along u(t) = Re(U e^{i wd t}), v(t) = Re(V e^{i wd t}): an ellipse, the image of the
 * unit circle under A = [Re U, -Im U; Re V, -Im V], whose semi-axes are A's singular values
 * (the forward and backward circle radii af, ab of hdd_rotordyn_orbit: af + ab, |af - ab|)
 * and which is run through counter-clockwise about +z (forward whirl, with the spin) when
 * det A > 0 (Friswell, Penny, Garvey and Lees, Dynamics of Rotating Machines, 2010, sec. 3.5;
 * docs/theory.md 11.4). */
#include <math.h>
#include <string.h>

#include "hddyn/rotordyn.h"

void hdd_rd_orbits_free(hdd_rd_orbits *o)
{
    if (!o) return;
    const hdd_allocator a = o->alloc;
    HDD_MEM_FREE_ALL(&a, o->x, o->y, o->major, o->minor, o->dir, o);
}

int hdd_rd_orbits_create(size_t nnodes, size_t npts, hdd_rd_orbits **out, hdd_error *err)
{
    *out = NULL;
    if (nnodes == 0 || npts < 3)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "orbits of %zu nodes with %zu points (>= 1, >= 3 needed)",
                             nnodes, npts);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_rd_orbits *o = hdd_mem_calloc(a, 1, sizeof *o);
    if (!o) return hdd_error_nomem(err);
    o->alloc = *a;
    a = &o->alloc;
    o->nnodes = nnodes;
    o->npts = npts;
    o->x = hdd_mem_malloc(a, nnodes * npts * sizeof(double));
    o->y = hdd_mem_malloc(a, nnodes * npts * sizeof(double));
    o->major = hdd_mem_malloc(a, nnodes * sizeof(double));
    o->minor = hdd_mem_malloc(a, nnodes * sizeof(double));
    o->dir = hdd_mem_malloc(a, nnodes * sizeof(int));
    if (!o->x || !o->y || !o->major || !o->minor || !o->dir) {
        hdd_rd_orbits_free(o);
        return hdd_error_nomem(err);
    }
    *out = o;
    return HDD_OK;
}

int hdd_rotordyn_mode_orbits(const hdd_rd_modes *md, size_t k, double radius, hdd_rd_orbits *o, hdd_error *err)
{
    if (k >= md->nmodes) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "mode %zu of %zu", k + 1, md->nmodes);
    if (md->ndof != 4 * o->nnodes)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "orbits of %zu nodes for shapes of %zu DOFs", o->nnodes,
                             md->ndof);
    if (!(radius >= 0) || !isfinite(radius))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "orbit radius %g (finite, >= 0 needed)", radius);
    const double *re = md->shape_re + k * md->ndof, *im = md->shape_im + k * md->ndof;
    double amax = 0;
    for (size_t i = 0; i < o->nnodes; i++) {
        double a;
        o->dir[i] = hdd_rotordyn_orbit(re[4 * i], im[4 * i], re[4 * i + 1], im[4 * i + 1], &a, &o->minor[i]);
        o->major[i] = a;
        if (!isfinite(a)) return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "mode %zu: a non-finite shape", k + 1);
        amax = fmax(amax, a);
    }
    o->scale = amax > 0 ? radius / amax : 0;
    for (size_t i = 0; i < o->nnodes; i++) {
        o->major[i] *= o->scale;
        o->minor[i] *= o->scale;
        double ur = o->scale * re[4 * i], ui = o->scale * im[4 * i], vr = o->scale * re[4 * i + 1],
               vi = o->scale * im[4 * i + 1];
        for (size_t j = 0; j < o->npts; j++) {
            double t = 2 * M_PI * (double)j / (double)o->npts, c = cos(t), s = sin(t);
            o->x[i * o->npts + j] = ur * c - ui * s;
            o->y[i * o->npts + j] = vr * c - vi * s;
        }
    }
    return HDD_OK;
}
