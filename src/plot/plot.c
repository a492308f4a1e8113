/* plot.c: line plots and colour maps through PLplot's cairo drivers (pngcairo, svgcairo).
 * Each call opens its own PLplot stream (plmkstrm), draws, and closes it (plend1). PLplot
 * keeps process-global stream tables, so calls are serialised by a mutex. */
#include "hddyn/plot.h"

#include <math.h>
#include <plplot/plplot.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;

void hdd_plot_lock(void) { pthread_mutex_lock(&plot_lock); }
void hdd_plot_unlock(void) { pthread_mutex_unlock(&plot_lock); }

/* cmap0: 0 background white, 1 axes black, then series colours (colour-blind safe set). */
static const PLINT c0r[] = {255, 0, 0, 213, 0, 230, 86, 204, 240, 120};
static const PLINT c0g[] = {255, 0, 114, 94, 158, 159, 180, 121, 228, 120};
static const PLINT c0b[] = {255, 0, 178, 0, 115, 0, 233, 167, 66, 120};
#define NCOL0 ((PLINT)(sizeof c0r / sizeof c0r[0]))

static int device_for(const char *path, const char **dev)
{
    const char *dot = strrchr(path, '.');
    /* temporary names from hdd_outset_path end in .tmp.PID.N: look for the extension before */
    if (strstr(path, ".png")) *dev = "pngcairo";
    else if (strstr(path, ".svg")) *dev = "svgcairo";
    else return -1;
    (void)dot;
    return 0;
}

static int begin(const char *path, const hdd_plot_spec *spec, hdd_error *err)
{
    const char *dev;
    if (device_for(path, &dev) != 0)
        return hdd_error_set(err, HDD_EINVAL, path, 0, "plot file name must end in .png or .svg");
    PLINT strm;
    plmkstrm(&strm);
    if (strm < 0) return hdd_error_set(err, HDD_EIO, path, 0, "PLplot: no free stream");
    plsdev(dev);
    plsfnam(path);
    int w = spec && spec->width > 0 ? spec->width : 800;
    int h = spec && spec->height > 0 ? spec->height : 500;
    plspage(0, 0, w, h, 0, 0);
    plscmap0(c0r, c0g, c0b, NCOL0);
    plinit();
    plfontld(1);
    return HDD_OK;
}

static void end(void) { plend1(); }

static void data_range(const hdd_series *s, size_t ns, int useY, int logv, double *lo, double *hi)
{
    *lo = HUGE_VAL;
    *hi = -HUGE_VAL;
    for (size_t k = 0; k < ns; k++)
        for (size_t i = 0; i < s[k].n; i++) {
            double v = useY ? s[k].y[i] : s[k].x[i];
            if (!isfinite(v) || (logv && v <= 0)) continue;
            if (logv) v = log10(v);
            if (v < *lo) *lo = v;
            if (v > *hi) *hi = v;
        }
    if (!(*lo <= *hi)) {
        *lo = 0;
        *hi = 1;
    }
    if (*hi - *lo < 1e-300 + 1e-12 * fabs(*hi)) {
        double d = fabs(*hi) > 0 ? 0.05 * fabs(*hi) : 1.0;
        *lo -= d;
        *hi += d;
    } else {
        double pad = (useY ? 0.05 : 0.04) * (*hi - *lo);
        *lo -= pad;
        *hi += pad;
    }
}

int hdd_plot_lines(const char *path, const hdd_plot_spec *spec, const hdd_series *s, size_t ns, hdd_error *err)
{
    pthread_mutex_lock(&plot_lock);
    int rc = begin(path, spec, err);
    if (rc) {
        pthread_mutex_unlock(&plot_lock);
        return rc;
    }
    int logx = spec && spec->logx, logy = spec && spec->logy;
    double x0, x1, y0, y1;
    data_range(s, ns, 0, logx, &x0, &x1);
    data_range(s, ns, 1, logy, &y0, &y1);
    plcol0(1);
    plschr(0, 0.9);
    plenv(x0, x1, y0, y1, 0, (logx ? 10 : 0) + (logy ? 20 : 0) + (logx || logy ? 0 : 2));
    pllab(spec && spec->xlabel ? spec->xlabel : "", spec && spec->ylabel ? spec->ylabel : "",
          spec && spec->title ? spec->title : "");
    size_t maxn = 0;
    for (size_t k = 0; k < ns; k++)
        if (s[k].n > maxn) maxn = s[k].n;
    PLFLT *xb = malloc(maxn ? maxn * sizeof(PLFLT) : 1), *yb = malloc(maxn ? maxn * sizeof(PLFLT) : 1);
    if (!xb || !yb) {
        free(xb);
        free(yb);
        end();
        pthread_mutex_unlock(&plot_lock);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    }
    PLINT nleg = 0;
    PLINT opt_array[16], line_colors[16], line_styles[16], sym_colors[16], sym_numbers[16];
    PLFLT line_widths[16], sym_scales[16];
    const char *texts[16], *symbols[16];
    PLINT text_colors[16];
    for (size_t k = 0; k < ns; k++) {
        PLINT col = (PLINT)(2 + k % (size_t)(NCOL0 - 2));
        plcol0(col);
        plwidth(1.5);
        /* draw finite runs only: NaN breaks the line */
        size_t i = 0;
        while (i < s[k].n) {
            PLINT m = 0;
            while (i < s[k].n) {
                double xv = s[k].x[i], yv = s[k].y[i];
                int ok = isfinite(xv) && isfinite(yv) && (!logx || xv > 0) && (!logy || yv > 0);
                if (!ok) {
                    i++;
                    break;
                }
                xb[m] = logx ? log10(xv) : xv;
                yb[m] = logy ? log10(yv) : yv;
                m++;
                i++;
            }
            if (m > 0) {
                if (s[k].style == 0 || s[k].style == 2) plline(m, xb, yb);
                if (s[k].style == 1 || s[k].style == 2) plpoin(m, xb, yb, s[k].style == 1 ? 1 : 17);
                if (s[k].style == 3) {
                    plschr(0, 1.6);
                    plpoin(m, xb, yb, 4);
                    plschr(0, 0.9);
                }
            }
        }
        if (s[k].label && nleg < 16) {
            opt_array[nleg] = (s[k].style == 1 || s[k].style == 3 ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE) |
                              (s[k].style == 2 ? PL_LEGEND_SYMBOL : 0);
            line_colors[nleg] = col;
            line_styles[nleg] = 1;
            line_widths[nleg] = 1.5;
            sym_colors[nleg] = col;
            sym_scales[nleg] = 1.0;
            sym_numbers[nleg] = 3;
            symbols[nleg] = "#(728)";
            texts[nleg] = s[k].label;
            text_colors[nleg] = 1;
            nleg++;
        }
    }
    plwidth(1.0);
    if (nleg > 0) {
        PLFLT lw, lh;
        plcol0(1);
        static const PLINT corner[4] = {PL_POSITION_RIGHT | PL_POSITION_TOP, PL_POSITION_LEFT | PL_POSITION_TOP,
                                        PL_POSITION_LEFT | PL_POSITION_BOTTOM, PL_POSITION_RIGHT | PL_POSITION_BOTTOM};
        /* the corner box (40% wide, 35% high) holding the fewest points */
        size_t cnt[4] = {0, 0, 0, 0};
        for (size_t k = 0; k < ns; k++)
            for (size_t i = 0; i < s[k].n; i++) {
                double xv = s[k].x[i], yv = s[k].y[i];
                if (!isfinite(xv) || !isfinite(yv) || (logx && xv <= 0) || (logy && yv <= 0)) continue;
                double u = ((logx ? log10(xv) : xv) - x0) / (x1 - x0), v = ((logy ? log10(yv) : yv) - y0) / (y1 - y0);
                int right = u > 0.6, left = u < 0.4, top = v > 0.65, bottom = v < 0.35;
                if (right && top) cnt[0]++;
                if (left && top) cnt[1]++;
                if (left && bottom) cnt[2]++;
                if (right && bottom) cnt[3]++;
            }
        int lp = 0;
        for (int c = 1; c < 4; c++)
            if (cnt[c] < cnt[lp]) lp = c;
        pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, corner[lp], 0.01,
                 0.01, 0.06, 0, 1, 1, 0, 0, nleg, opt_array, 1.0, 0.8, 2.0, 0.0, text_colors, texts, NULL, NULL, NULL,
                 NULL, line_colors, line_styles, line_widths, sym_colors, sym_scales, sym_numbers, symbols);
    }
    free(xb);
    free(yb);
    end();
    pthread_mutex_unlock(&plot_lock);
    return HDD_OK;
}

static double edge(const double *c, size_t n, size_t i, int logv)
{
    /* cell edge i (0..n) between centres c[i-1] and c[i] */
    double a, b;
    if (n == 1) {
        double v = logv ? log10(c[0]) : c[0];
        double d = fabs(v) > 0 ? 0.5 * fabs(v) : 0.5;
        return i == 0 ? v - d : v + d;
    }
    if (i == 0) {
        a = logv ? log10(c[0]) : c[0];
        b = logv ? log10(c[1]) : c[1];
        return a - 0.5 * (b - a);
    }
    if (i == n) {
        a = logv ? log10(c[n - 2]) : c[n - 2];
        b = logv ? log10(c[n - 1]) : c[n - 1];
        return b + 0.5 * (b - a);
    }
    a = logv ? log10(c[i - 1]) : c[i - 1];
    b = logv ? log10(c[i]) : c[i];
    return 0.5 * (a + b);
}

int hdd_plot_map(const char *path, const hdd_plot_spec *spec, const double *x, size_t nx, const double *y, size_t ny,
                 const double *z, const char *zlabel, int draw_contour, double contour, hdd_error *err)
{
    if (nx < 1 || ny < 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "colour map needs at least one cell");
    double zmin = HUGE_VAL, zmax = -HUGE_VAL;
    for (size_t i = 0; i < nx * ny; i++)
        if (isfinite(z[i])) {
            if (z[i] < zmin) zmin = z[i];
            if (z[i] > zmax) zmax = z[i];
        }
    if (!(zmin <= zmax)) {
        zmin = 0;
        zmax = 1;
    }
    if (zmax - zmin < 1e-300) zmax = zmin + 1;
    int logx = spec && spec->logx, logy = spec && spec->logy;
    pthread_mutex_lock(&plot_lock);
    int rc = begin(path, spec, err);
    if (rc) {
        pthread_mutex_unlock(&plot_lock);
        return rc;
    }
    /* blue - white - red diverging-ish map (viridis-like would need more points) */
    PLFLT pos[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    PLFLT r[] = {0.27, 0.23, 0.13, 0.37, 0.99};
    PLFLT g[] = {0.00, 0.32, 0.57, 0.79, 0.91};
    PLFLT b[] = {0.33, 0.55, 0.55, 0.38, 0.14};
    plscmap1l(1, 5, pos, r, g, b, NULL);
    pladv(0); /* plvpor needs a subpage (plenv does this in hdd_plot_lines) */
    double x0 = edge(x, nx, 0, logx), x1 = edge(x, nx, nx, logx);
    double y0 = edge(y, ny, 0, logy), y1 = edge(y, ny, ny, logy);
    plcol0(1);
    plschr(0, 0.9);
    plvpor(0.10, 0.80, 0.12, 0.90);
    plwind(x0, x1, y0, y1);
    for (size_t j = 0; j < ny; j++)
        for (size_t i = 0; i < nx; i++) {
            double v = z[i + nx * j];
            PLFLT px[4], py[4];
            px[0] = px[3] = edge(x, nx, i, logx);
            px[1] = px[2] = edge(x, nx, i + 1, logx);
            py[0] = py[1] = edge(y, ny, j, logy);
            py[2] = py[3] = edge(y, ny, j + 1, logy);
            if (isfinite(v)) plcol1((v - zmin) / (zmax - zmin));
            else plcol0(9);
            plfill(4, px, py);
        }
    if (draw_contour && nx > 1 && ny > 1 && contour > zmin && contour < zmax) {
        PLFLT **f;
        plAlloc2dGrid(&f, (PLINT)nx, (PLINT)ny);
        PLFLT *cx = malloc(nx * sizeof(PLFLT)), *cy = malloc(ny * sizeof(PLFLT));
        if (f && cx && cy) {
            for (size_t i = 0; i < nx; i++) cx[i] = logx ? log10(x[i]) : x[i];
            for (size_t j = 0; j < ny; j++) cy[j] = logy ? log10(y[j]) : y[j];
            for (size_t i = 0; i < nx; i++)
                for (size_t j = 0; j < ny; j++) f[i][j] = isfinite(z[i + nx * j]) ? z[i + nx * j] : zmin;
            PLcGrid cg;
            cg.xg = cx;
            cg.yg = cy;
            cg.zg = NULL;
            cg.nx = (PLINT)nx;
            cg.ny = (PLINT)ny;
            PLFLT lev = contour;
            plcol0(1);
            plwidth(3.0);
            plcont((PLFLT_MATRIX)f, (PLINT)nx, (PLINT)ny, 1, (PLINT)nx, 1, (PLINT)ny, &lev, 1, pltr1, &cg);
            plwidth(1.0);
        }
        free(cx);
        free(cy);
        if (f) plFree2dGrid(f, (PLINT)nx, (PLINT)ny);
    }
    plcol0(1);
    plbox(logx ? "bcnstl" : "bcnst", 0, 0, logy ? "bcnstvl" : "bcnstv", 0, 0);
    pllab(spec && spec->xlabel ? spec->xlabel : "", spec && spec->ylabel ? spec->ylabel : "",
          spec && spec->title ? spec->title : "");
    /* colour bar */
    plvpor(0.85, 0.88, 0.12, 0.90);
    plwind(0, 1, zmin, zmax);
    for (int k = 0; k < 64; k++) {
        PLFLT px[4] = {0, 1, 1, 0};
        double za = zmin + (zmax - zmin) * k / 64.0, zb = zmin + (zmax - zmin) * (k + 1) / 64.0;
        PLFLT py[4] = {za, za, zb, zb};
        plcol1((k + 0.5) / 64.0);
        plfill(4, px, py);
    }
    plcol0(1);
    plbox("bc", 0, 0, "bcmstv", 0, 0);
    if (zlabel) plmtex("r", 5.0, 0.5, 0.5, zlabel);
    end();
    pthread_mutex_unlock(&plot_lock);
    return HDD_OK;
}
