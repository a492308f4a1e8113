/* plot_orbits.c: the whirl modes of a rotor in 3D (whirl_modes_3d.png/.svg): for each mode, in
 * its own panel, an oblique (cabinet) view of the shaft with every node's whirl orbit drawn
 * where the node is, blue where the node whirls forward (with the spin), red where it whirls
 * backward, grey where the orbit is a straight line; the deflected shaft line at t = 0 (dots
 * on the orbits) and a quarter period later (crosses), so that the sense of travel reads off the
 * picture. The orbits are those of hdd_rotordyn_mode_orbits, scaled so that the mode's largest
 * orbit has a radius of 0.12 of the rotor's length (the shape's scale is arbitrary).
 * The view: the shaft axis z runs to the right, y up, x into the page at 30 degrees, shortened
 * by half (a cabinet projection): X = z + x cos(30) / 2, Y = y + x sin(30) / 2. PLplot keeps
 * process-global stream tables: the drawing runs under the library's PLplot lock (plot/plot_internal.h). */
#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "hddyn/rotordyn.h"
#include "plot/plot_internal.h"

#define NPTS 72
#define MAX_PANELS 6

enum { C_BG = 0, C_INK = 1, C_AXIS = 2, C_FWD = 3, C_BWD = 4, C_LINE = 5, NCOL = 6 };
static const PLINT cr[NCOL] = {255, 0, 150, 0, 213, 120};
static const PLINT cg[NCOL] = {255, 0, 150, 90, 40, 120};
static const PLINT cb[NCOL] = {255, 0, 150, 200, 30, 120};

static const double DEPTH = 0.5, ANGLE = 30 * M_PI / 180;

static void project(double z, double x, double y, PLFLT *X, PLFLT *Y)
{
    *X = z + DEPTH * cos(ANGLE) * x;
    *Y = y + DEPTH * sin(ANGLE) * x;
}

static void panel(const hdd_rotordyn_model *m, const hdd_rd_modes *md, size_t k, const hdd_rd_orbits *o,
                  double radius)
{
    size_t nn = m->nnodes;
    double len = m->z[nn - 1] - m->z[0];
    /* window: the shaft and the largest orbit in any direction */
    double pad = radius * (1 + DEPTH) + 0.04 * len;
    plvpor(0.04, 0.96, 0.06, 0.86);
    plwind(m->z[0] - pad, m->z[nn - 1] + pad, -pad, pad);
    PLFLT X[NPTS + 1], Y[NPTS + 1];
    /* the undeformed axis and the axis triad at its start */
    plcol0(C_AXIS);
    plwidth(1.0);
    project(m->z[0], 0, 0, &X[0], &Y[0]);
    project(m->z[nn - 1], 0, 0, &X[1], &Y[1]);
    plline(2, X, Y);
    static const char *const lab[3] = {"z", "x", "y"};
    double tri = 0.6 * radius;
    for (int d = 0; d < 3; d++) {
        double p[3] = {0, 0, 0};
        p[d] = tri;
        project(m->z[0] - pad * 0.7, 0, -0.8 * pad, &X[0], &Y[0]);
        project(m->z[0] - pad * 0.7 + p[0], p[1], -0.8 * pad + p[2], &X[1], &Y[1]);
        plline(2, X, Y);
        plptex(X[1] + 0.15 * (X[1] - X[0]), Y[1] + 0.15 * (Y[1] - Y[0]), 1, 0, 0.5, lab[d]); /* upright */
    }
    /* the orbits */
    for (size_t i = 0; i < nn; i++) {
        plcol0(o->dir[i] > 0 ? C_FWD : o->dir[i] < 0 ? C_BWD : C_LINE);
        plwidth(1.5);
        for (size_t j = 0; j <= NPTS; j++) {
            size_t q = i * NPTS + j % NPTS;
            project(m->z[i], o->x[q], o->y[q], &X[j], &Y[j]);
        }
        plline(NPTS + 1, X, Y);
    }
    /* the deflected line at t = 0 and a quarter period later */
    PLFLT *LX = X, *LY = Y; /* nn <= NPTS + 1 is not assumed: drawn node pair by node pair */
    plcol0(C_INK);
    for (int phase = 0; phase < 2; phase++) {
        size_t j = phase ? NPTS / 4 : 0;
        plwidth(phase ? 0.8 : 1.6);
        for (size_t i = 0; i + 1 < nn; i++) {
            project(m->z[i], o->x[i * NPTS + j], o->y[i * NPTS + j], &LX[0], &LY[0]);
            project(m->z[i + 1], o->x[(i + 1) * NPTS + j], o->y[(i + 1) * NPTS + j], &LX[1], &LY[1]);
            plline(2, LX, LY);
        }
        for (size_t i = 0; i < nn; i++) {
            project(m->z[i], o->x[i * NPTS + j], o->y[i * NPTS + j], &LX[0], &LY[0]);
            plpoin(1, LX, LY, phase ? 5 : 17);
        }
    }
    /* disks: a short vertical bar through the axis at their nodes */
    plcol0(C_AXIS);
    plwidth(3.0);
    for (size_t d = 0; d < m->ndisks; d++) {
        double z = m->z[m->disks[d].node];
        project(z, 0, -0.25 * radius, &X[0], &Y[0]);
        project(z, 0, 0.25 * radius, &X[1], &Y[1]);
        plline(2, X, Y);
    }
    plwidth(1.0);
    plcol0(C_INK);
    char title[200], f[48], sp[48];
    hdd_fmt_real_plain(f, sizeof f, md->wd[k] / (2 * M_PI), 5);
    hdd_fmt_real_plain(sp, sizeof sp, md->omega * 30 / M_PI, 6);
    double zeta = fabs(md->zeta[k]) < 5e-5 ? 0 : md->zeta[k]; /* round-off of an undamped rotor shows as 0 */
    snprintf(title, sizeof title, "mode %zu at %s rpm: %s Hz, %s whirl, damping ratio %.4f", k + 1, sp, f,
             hdd_rotordyn_whirl_name((hdd_rd_whirl)md->whirl[k]), zeta);
    plmtex("t", 1.2, 0.5, 0.5, title);
    plmtex("b", 1.5, 0.5, 0.5, "orbits: blue forward, red backward; shaft at t = 0 (dots), a quarter period later (crosses)");
}

int hdd_rotordyn_plot_orbits(const char *path, const char *format_hint, const hdd_rotordyn_model *m,
                             const hdd_rd_modes *md, size_t nplot, hdd_error *err)
{
    if (!m || !md || m->nnodes < 2 || md->ndof != 4 * m->nnodes)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "whirl plot: modes of %zu DOFs for a rotor of %zu nodes",
                             md ? md->ndof : 0, m ? m->nnodes : 0);
    if (nplot > md->nmodes) nplot = md->nmodes;
    if (nplot > MAX_PANELS) nplot = MAX_PANELS;
    if (nplot == 0) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "whirl plot: no mode to draw");
    double len = m->z[m->nnodes - 1] - m->z[0], radius = 0.12 * len;
    hdd_rd_orbits *o[MAX_PANELS] = {NULL};
    int rc = HDD_OK;
    for (size_t k = 0; k < nplot && !rc; k++) {
        rc = hdd_rd_orbits_create(m->nnodes, NPTS, &o[k], err);
        if (!rc) rc = hdd_rotordyn_mode_orbits(md, k, radius, o[k], err);
    }
    if (rc) goto done;
    const char *hint = format_hint ? format_hint : path;
    const char *dev = strstr(hint, ".svg") ? "svgcairo" : "pngcairo";
    size_t cols = nplot > 1 ? 2 : 1, rows = (nplot + cols - 1) / cols;
    plot_lock_take();
    PLINT strm;
    plmkstrm(&strm);
    if (strm < 0) {
        plot_lock_release();
        rc = hdd_error_set(err, HDD_EIO, path, 0, "PLplot: no free stream");
        goto done;
    }
    plsdev(dev);
    plsfnam(path);
    plspage(0, 0, (PLINT)(cols * 700), (PLINT)(rows * 380 + 40), 0, 0);
    plscmap0(cr, cg, cb, NCOL);
    plssub((PLINT)cols, (PLINT)rows);
    plinit();
    plfontld(1);
    plschr(0, 0.75);
    plssym(0, 0.7);
    for (size_t k = 0; k < nplot; k++) {
        pladv(0);
        panel(m, md, k, o[k], radius);
    }
    plend1();
    plot_lock_release();
    FILE *chk = fopen(path, "rb");
    if (!chk) rc = hdd_error_set(err, HDD_EIO, path, 0, "PLplot wrote no file");
    else fclose(chk);
done:
    for (size_t k = 0; k < MAX_PANELS; k++)
        hdd_rd_orbits_free(o[k]);
    return rc;
}
