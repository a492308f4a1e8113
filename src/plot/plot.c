/* plot.c: line plots and colour maps through PLplot's cairo drivers (pngcairo, svgcairo).
 * Each call opens its own PLplot stream (plmkstrm), draws, and closes it (plend1). PLplot
 * keeps process-global stream tables, so calls are serialised by the library's private lock
 * (plot_internal.h). */
#include "hddyn/plot.h"
#include "plot/plot_internal.h"

#include <math.h>
#include <plplot/plplot.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;

void plot_lock_take(void) { pthread_mutex_lock(&plot_lock); }
void plot_lock_release(void) { pthread_mutex_unlock(&plot_lock); }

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

/* ---- axis ticks ------------------------------------------------------------------- */

/* 1, 2, 2.5, 5 or 10 times a power of ten, the smallest not below raw (> 0) */
static double nice_step(double raw)
{
    double e = floor(log10(raw)), p = pow(10.0, e), f = raw / p;
    double n = f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 2.5 ? 2.5 : f <= 5.0 ? 5.0 : 10.0;
    return n * p;
}

static void linear_ticks(double lo, double hi, hdd_plot_ticks *t)
{
    double step = nice_step((hi - lo) / 5.0); /* (hi - lo) / step >= 2.5: at least two ticks */
    double k0 = ceil(lo / step - 1e-9), k1 = floor(hi / step + 1e-9);
    t->n = 0;
    for (double k = k0; k <= k1 && t->n < HDD_PLOT_TICKS_MAX; k++) {
        double v = k * step;
        if (fabs(v) < 1e-9 * step) v = 0.0; /* no -0 or 1e-17 */
        t->value[t->n++] = v;
    }
}

/* Multiples m * 10^k (m in mult) inside [lo, hi]; returns their number (all kept if <= cap). */
static size_t log_ticks(double lo, double hi, const double *mult, size_t nm, size_t cap, hdd_plot_ticks *t)
{
    size_t n = 0;
    for (double e = floor(log10(lo)) - 1; e <= ceil(log10(hi)) + 1; e++)
        for (size_t i = 0; i < nm; i++) {
            double v = mult[i] * pow(10.0, e);
            if (v < lo * (1 - 1e-12) || v > hi * (1 + 1e-12)) continue;
            if (n < cap && n < HDD_PLOT_TICKS_MAX) t->value[n] = v;
            n++;
        }
    if (n <= cap) t->n = n;
    return n;
}

/* Formats every tick with format fmt ("%.*f" or "%.*g") at precision p; 1 when the labels
 * tell neighbours apart and read back to within 1e-6 of the spacing gap. */
static int try_labels(hdd_plot_ticks *t, const char *fmt, int p, double gap)
{
    for (size_t i = 0; i < t->n; i++) {
        int len = snprintf(t->text[i], sizeof t->text[i], fmt, p, t->value[i]);
        if (len < 0 || (size_t)len >= sizeof t->text[i]) return 0; /* never a cut label */
        if (fabs(strtod(t->text[i], NULL) - t->value[i]) > 1e-6 * gap) return 0;
        if (i > 0 && strcmp(t->text[i], t->text[i - 1]) == 0) return 0;
    }
    return 1;
}

/* Labels: plain decimals (10000, 0.25) when the values lie within 1e-4 .. 1e6, else the
 * fewest significant digits (2.5e-09); %.17g of a double always fits text[]. On a log axis
 * each label takes its own number of decimals (0.001, 0.01, 0.1, 1). */
static void label_ticks(hdd_plot_ticks *t, int logv)
{
    double gap = HUGE_VAL, big = 0, small = HUGE_VAL;
    for (size_t i = 1; i < t->n; i++) gap = fmin(gap, t->value[i] - t->value[i - 1]);
    for (size_t i = 0; i < t->n; i++) {
        big = fmax(big, fabs(t->value[i]));
        small = fmin(small, fabs(t->value[i]));
    }
    int done = 0;
    if (logv && small >= 1e-4 && big < 1e6) {
        done = 1;
        for (size_t i = 0; i < t->n && done; i++) {
            int d = 0;
            for (; d <= 10; d++) {
                snprintf(t->text[i], sizeof t->text[i], "%.*f", d, t->value[i]);
                if (fabs(strtod(t->text[i], NULL) - t->value[i]) <= 1e-9 * t->value[i]) break;
            }
            if (d > 10 || (i > 0 && strcmp(t->text[i], t->text[i - 1]) == 0)) done = 0;
        }
    }
    if (!done && big >= 1e-4 && big < 1e6)
        for (int d = 0; d <= 10 && !done; d++) done = try_labels(t, "%.*f", d, gap);
    for (int p = 1; p <= 17 && !done; p++) done = try_labels(t, "%.*g", p, gap);
    for (size_t i = 0; i < t->n; i++) t->label[i] = t->text[i];
}

int hdd_plot_axis_ticks(double lo, double hi, int logv, hdd_plot_ticks *t)
{
    memset(t, 0, sizeof *t);
    if (!isfinite(lo) || !isfinite(hi) || !(lo < hi) || (logv && !(lo > 0))) return HDD_EINVAL;
    double mag = fmax(fabs(lo), fabs(hi)), minw = 1e-10 * mag;
    if (hi - lo < minw) { /* beyond what a label can resolve: widen about the middle */
        double c = 0.5 * (lo + hi);
        lo = c - 0.5 * minw;
        hi = c + 0.5 * minw;
    }
    int done = 0;
    if (logv) {
        static const double one[] = {1}, l125[] = {1, 2, 5}, l19[] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
        double decades = log10(hi) - log10(lo);
        if (decades > 11) { /* every k-th decade */
            double k = ceil(decades / 10.0);
            t->n = 0;
            for (double e = ceil(log10(lo) / k) * k; e <= log10(hi) + 1e-9 && t->n < HDD_PLOT_TICKS_MAX; e += k)
                t->value[t->n++] = pow(10.0, e);
            done = t->n >= 2;
        }
        if (!done && log_ticks(lo, hi, one, 1, 12, t) >= 2 && t->n >= 2) done = 1;
        if (!done && log_ticks(lo, hi, l125, 3, 12, t) >= 2 && t->n >= 2) done = 1;
        if (!done && log_ticks(lo, hi, l19, 9, 12, t) >= 2 && t->n >= 2) done = 1;
    }
    if (!done) linear_ticks(lo, hi, t);
    for (size_t i = 0; i < t->n; i++) t->pos[i] = logv ? log10(t->value[i]) : t->value[i];
    label_ticks(t, logv);
    return HDD_OK;
}

int hdd_plot_category_ticks(const char *const *names, size_t n, hdd_plot_ticks *t)
{
    memset(t, 0, sizeof *t);
    if (!names || n == 0 || n > HDD_PLOT_TICKS_MAX) return HDD_EINVAL;
    for (size_t i = 0; i < n; i++) {
        t->value[i] = t->pos[i] = (double)i;
        t->label[i] = names[i] ? names[i] : "";
    }
    t->n = n;
    return HDD_OK;
}

/* ticks of one axis drawn on both sides, labels on the bottom (x) or left (y) */
static void draw_ticks(const hdd_plot_ticks *t, int xaxis, double a0, double a1, double b0, double b1, int grid)
{
    double len = 0.015 * (b1 - b0);
    for (size_t i = 0; i < t->n; i++) {
        double c = t->pos[i];
        if (c < fmin(a0, a1) - 1e-9 * fabs(a1 - a0) || c > fmax(a0, a1) + 1e-9 * fabs(a1 - a0)) continue;
        PLFLT p[2] = {c, c}, q0[2] = {b0, b0 + len}, q1[2] = {b1 - len, b1}, g[2] = {b0, b1};
        if (grid) {
            plcol0(9);
            plwidth(0.5);
            if (xaxis) plline(2, p, g);
            else plline(2, g, p);
            plcol0(1);
            plwidth(1.0);
        }
        if (xaxis) {
            plline(2, p, q0);
            plline(2, p, q1);
        } else {
            plline(2, q0, p);
            plline(2, q1, p);
        }
        double frac = (c - a0) / (a1 - a0);
        if (xaxis) plmtex("b", 1.5, frac, 0.5, t->label[i]);
        else plmtex("lv", 0.7, frac, 1.0, t->label[i]);
    }
}

double hdd_plot_frame(double x0, double x1, int logx, double y0, double y1, int logy, int grid,
                    const hdd_plot_ticks *yt, hdd_plot_ticks *xt_out, hdd_plot_ticks *yt_out)
{
    hdd_plot_ticks xt, ytc;
    double lx = logx ? pow(10.0, x0) : x0, hx = logx ? pow(10.0, x1) : x1;
    double ly = logy ? pow(10.0, y0) : y0, hy = logy ? pow(10.0, y1) : y1;
    if (hdd_plot_axis_ticks(fmin(lx, hx), fmax(lx, hx), logx, &xt) != HDD_OK) memset(&xt, 0, sizeof xt);
    if (yt) ytc = *yt;
    else if (hdd_plot_axis_ticks(fmin(ly, hy), fmax(ly, hy), logy, &ytc) != HDD_OK) memset(&ytc, 0, sizeof ytc);
    for (size_t i = 0; i < ytc.n; i++) /* the copy's labels point into its own text */
        if (!yt || yt->label[i] == yt->text[i]) ytc.label[i] = ytc.text[i];
    for (size_t i = 0; i < xt.n; i++) xt.label[i] = xt.text[i];
    plcol0(1);
    plwidth(1.0);
    draw_ticks(&xt, 1, x0, x1, y0, y1, grid);
    draw_ticks(&ytc, 0, y0, y1, x0, x1, grid);
    plbox("bc", 0, 0, "bc", 0, 0);
    if (xt_out) {
        *xt_out = xt;
        for (size_t i = 0; i < xt.n; i++) xt_out->label[i] = xt_out->text[i];
    }
    if (yt_out) {
        *yt_out = ytc;
        for (size_t i = 0; i < ytc.n; i++)
            if (ytc.label[i] == ytc.text[i]) yt_out->label[i] = yt_out->text[i];
    }
    size_t longest = 0;
    for (size_t i = 0; i < ytc.n; i++) longest = strlen(ytc.label[i]) > longest ? strlen(ytc.label[i]) : longest;
    return 1.8 + 0.9 * (double)longest; /* a digit is about 0.8 character heights wide */
}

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
    return hdd_plot_lines_ex(path, spec, NULL, s, ns, err);
}

int hdd_plot_lines_ex(const char *path, const hdd_plot_spec *spec, const hdd_plot_extra *ex, const hdd_series *s,
                      size_t ns, hdd_error *err)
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
    hdd_plot_ticks cat;
    int categorical = ex && ex->categories && ex->ncategories > 0 &&
                      hdd_plot_category_ticks(ex->categories, ex->ncategories, &cat) == HDD_OK;
    if (categorical) { /* every category on the axis, whatever the data hold */
        logy = 0;
        y0 = -0.5;
        y1 = (double)ex->ncategories - 0.5;
    }
    plcol0(1);
    plschr(0, 0.9);
    pladv(0);
    plvsta();
    if (categorical) { /* room for the names on the left */
        PLFLT vx0, vx1, vy0, vy1;
        plgvpd(&vx0, &vx1, &vy0, &vy1);
        plvpor(vx0 + 0.12, vx1, vy0, vy1);
    }
    plwind(x0, x1, y0, y1);
    double yd = hdd_plot_frame(x0, x1, logx, y0, y1, logy, !(logx || logy), categorical ? &cat : NULL,
                               ex && ex->axes_out ? &ex->axes_out->x : NULL,
                               ex && ex->axes_out ? &ex->axes_out->y : NULL);
    pllab(spec && spec->xlabel ? spec->xlabel : "", "", spec && spec->title ? spec->title : "");
    if (spec && spec->ylabel) plmtex("l", yd, 0.5, 0.5, spec->ylabel);
    size_t maxn = 0;
    for (size_t k = 0; k < ns; k++)
        if (s[k].n > maxn) maxn = s[k].n;
    const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
    PLFLT *xb = hdd_mem_malloc(ta, maxn ? maxn * sizeof(PLFLT) : 1),
          *yb = hdd_mem_malloc(ta, maxn ? maxn * sizeof(PLFLT) : 1);
    if (!xb || !yb) {
        HDD_MEM_FREE_ALL(ta, xb, yb);
        end();
        pthread_mutex_unlock(&plot_lock);
        return hdd_error_nomem(err);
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
    HDD_MEM_FREE_ALL(ta, xb, yb);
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
    return hdd_plot_map_ex(path, spec, NULL, x, nx, y, ny, z, zlabel, draw_contour, contour, err);
}

int hdd_plot_map_ex(const char *path, const hdd_plot_spec *spec, const hdd_plot_extra *ex, const double *x, size_t nx,
                    const double *y, size_t ny, const double *z, const char *zlabel, int draw_contour, double contour,
                    hdd_error *err)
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
    if (zmax - zmin <= 1e-12 * fmax(fabs(zmin), fabs(zmax))) { /* constant: a bar around the value */
        double d = zmin != 0 ? 0.05 * fabs(zmin) : 1.0;
        zmin -= d;
        zmax += d;
    }
    int logx = spec && spec->logx, logy = spec && spec->logy;
    /* a categorical quantity: one colour per category and a legend of the names */
    size_t ncat = ex && ex->categories && ex->ncategories <= HDD_PLOT_TICKS_MAX ? ex->ncategories : 0;
    int missing = 0;
    for (size_t i = 0; i < nx * ny; i++)
        if (!isfinite(z[i]) || (ncat && (z[i] < 0 || z[i] >= (double)ncat || z[i] != floor(z[i])))) missing = 1;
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
    plvpor(0.10, ncat ? 0.66 : 0.80, 0.12, 0.90); /* a legend of names needs more room than a bar */
    plwind(x0, x1, y0, y1);
    for (size_t j = 0; j < ny; j++)
        for (size_t i = 0; i < nx; i++) {
            double v = z[i + nx * j];
            PLFLT px[4], py[4];
            px[0] = px[3] = edge(x, nx, i, logx);
            px[1] = px[2] = edge(x, nx, i + 1, logx);
            py[0] = py[1] = edge(y, ny, j, logy);
            py[2] = py[3] = edge(y, ny, j + 1, logy);
            if (ncat) {
                if (isfinite(v) && v >= 0 && v < (double)ncat && v == floor(v))
                    plcol0((PLINT)(2 + (size_t)v % (size_t)(NCOL0 - 3)));
                else plcol0(9);
            } else if (isfinite(v)) plcol1((v - zmin) / (zmax - zmin));
            else plcol0(9);
            plfill(4, px, py);
        }
    if (draw_contour && nx > 1 && ny > 1 && contour > zmin && contour < zmax) {
        PLFLT **f;
        plAlloc2dGrid(&f, (PLINT)nx, (PLINT)ny);
        const hdd_allocator *ta = hdd_error_allocator(err); /* the call's temporaries */
        PLFLT *cx = hdd_mem_malloc(ta, nx * sizeof(PLFLT)), *cy = hdd_mem_malloc(ta, ny * sizeof(PLFLT));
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
        HDD_MEM_FREE_ALL(ta, cx, cy);
        if (f) plFree2dGrid(f, (PLINT)nx, (PLINT)ny);
    }
    plcol0(1);
    double yd = hdd_plot_frame(x0, x1, logx, y0, y1, logy, 0, NULL, ex && ex->axes_out ? &ex->axes_out->x : NULL,
                               ex && ex->axes_out ? &ex->axes_out->y : NULL);
    pllab(spec && spec->xlabel ? spec->xlabel : "", "", spec && spec->title ? spec->title : "");
    if (spec && spec->ylabel) plmtex("l", yd, 0.5, 0.5, spec->ylabel);
    if (ncat) {
        /* legend of the categories right of the map, in the order of their values */
        PLINT nl = (PLINT)ncat + (missing ? 1 : 0);
        PLINT opt[HDD_PLOT_TICKS_MAX + 1], tcol[HDD_PLOT_TICKS_MAX + 1], bcol[HDD_PLOT_TICKS_MAX + 1],
            bpat[HDD_PLOT_TICKS_MAX + 1];
        PLFLT bscale[HDD_PLOT_TICKS_MAX + 1], bwidth[HDD_PLOT_TICKS_MAX + 1];
        const char *texts[HDD_PLOT_TICKS_MAX + 1];
        for (PLINT i = 0; i < nl; i++) {
            size_t c = (size_t)i;
            opt[i] = PL_LEGEND_COLOR_BOX;
            tcol[i] = 1;
            bcol[i] = c < ncat ? (PLINT)(2 + c % (size_t)(NCOL0 - 3)) : 9;
            bpat[i] = 0;
            bscale[i] = 0.8;
            bwidth[i] = 1.0;
            texts[i] = c < ncat ? (ex->categories[c] ? ex->categories[c] : "") : "no result";
        }
        PLFLT lw, lh;
        pllegend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE,
                 0.01, 0.0, 0.05, 0, 1, 1, 0, 0, nl, opt, 1.0, 0.8, 1.5, 0.0, tcol, texts, bcol,
                 bpat, bscale, bwidth, NULL, NULL, NULL, NULL, NULL, NULL, NULL);
        if (ex->axes_out) hdd_plot_category_ticks(ex->categories, ncat, &ex->axes_out->z);
        end();
        pthread_mutex_unlock(&plot_lock);
        return HDD_OK;
    }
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
    plbox("bc", 0, 0, "bc", 0, 0);
    hdd_plot_ticks zt;
    if (hdd_plot_axis_ticks(zmin, zmax, 0, &zt) == HDD_OK) {
        for (size_t i = 0; i < zt.n; i++) {
            PLFLT px[2] = {0.0, 0.25}, py[2] = {zt.pos[i], zt.pos[i]};
            plline(2, px, py);
            plmtex("rv", 0.7, (zt.pos[i] - zmin) / (zmax - zmin), 0.0, zt.label[i]);
        }
        if (ex && ex->axes_out) {
            ex->axes_out->z = zt;
            for (size_t i = 0; i < zt.n; i++) ex->axes_out->z.label[i] = ex->axes_out->z.text[i];
        }
    }
    if (zlabel) plmtex("r", 6.0, 0.5, 0.5, zlabel);
    end();
    pthread_mutex_unlock(&plot_lock);
    return HDD_OK;
}
