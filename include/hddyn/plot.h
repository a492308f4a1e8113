/* plot.h: a thin layer over PLplot (cairo driver) for the figures hddyn makes.
 * Every function writes one PNG or SVG file (chosen by the path's extension) and returns
 * 0 or a negative status. PLplot keeps process-wide state of its own (stream tables, the
 * current stream), so the library serialises its own plotting calls with a private lock;
 * a host program that calls PLplot itself must not draw while a hddyn call plots. */
#ifndef HDDYN_PLOT_H
#define HDDYN_PLOT_H

#include <stddef.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_series {
    const double *x, *y;
    size_t n;
    const char *label;  /* legend text, NULL for none */
    int style;          /* 0 line, 1 points (dots), 2 line with points, 3 large circles */
} hdd_series;

/* The labelled ticks of one axis. Every axis the layer draws gets them from
 * hdd_plot_axis_ticks, never from PLplot's own labelling (which labels only whole decades
 * on a log axis, so a range inside one decade had no numbers at all). */
#define HDD_PLOT_TICKS_MAX 40
typedef struct hdd_plot_ticks {
    size_t n;
    double value[HDD_PLOT_TICKS_MAX]; /* data values, ascending, inside the range */
    double pos[HDD_PLOT_TICKS_MAX];   /* their axis coordinates: log10(value) on a log axis */
    const char *label[HDD_PLOT_TICKS_MAX]; /* their labels (into text, or category names) */
    char text[HDD_PLOT_TICKS_MAX][32];     /* numeric labels: %.*g with the fewest digits
                                              that tell the ticks apart and read back */
} hdd_plot_ticks;

/* Ticks for an axis over the data values [lo, hi] (lo < hi, finite; on a log axis both
 * > 0): at least two inside the range, at most 12 (decades; else 1-2-5 or 1..9 times a
 * power of ten; else evenly spaced 1-2-2.5-5 steps, also on a log axis inside one decade).
 * A range narrower than 1e-10 of its magnitude is widened to that. HDD_EINVAL on a bad range. */
int hdd_plot_axis_ticks(double lo, double hi, int logv, hdd_plot_ticks *t);

/* Ticks at 0 .. n-1 labelled by the n category names (a categorical axis). n <= HDD_PLOT_TICKS_MAX. */
int hdd_plot_category_ticks(const char *const *names, size_t n, hdd_plot_ticks *t);

/* Draws the frame of the current PLplot viewport and window (world coordinates x0..x1,
 * y0..y1; log10 of the values on a log axis) with the ticks and labels of both axes, and
 * grid lines when grid != 0. yt, when not NULL, replaces the computed y ticks (a categorical
 * axis). xt_out, yt_out (may be NULL) receive the ticks drawn. Returns the displacement (in
 * character heights, for plmtex "l") at which a y-axis title clears the tick labels. For
 * code that draws into its own PLplot stream (the FE mode plots). */
double hdd_plot_frame(double x0, double x1, int logx, double y0, double y1, int logy, int grid,
                    const hdd_plot_ticks *yt, hdd_plot_ticks *xt_out, hdd_plot_ticks *yt_out);

typedef struct hdd_plot_axes {
    hdd_plot_ticks x, y, z; /* z: the colour bar of a map (or its categories) */
} hdd_plot_axes;

typedef struct hdd_plot_spec {
    const char *title;   /* top caption (may hold the parameters) */
    const char *xlabel;
    const char *ylabel;
    int logx, logy;      /* logarithmic axes (data must be > 0) */
    int width, height;   /* pixels; 0 = 800 x 500 */
} hdd_plot_spec;

/* What hdd_plot_lines_ex / hdd_plot_map_ex take beyond the spec (zero-initialise it). */
typedef struct hdd_plot_extra {
    /* A categorical quantity (e.g. the vibration type, values 0 .. ncategories-1): the y axis
     * of a line plot, or the colours of a map, show these names (a legend for a map) instead
     * of a continuous scale. NULL: continuous. */
    const char *const *categories;
    size_t ncategories;
    hdd_plot_axes *axes_out; /* if not NULL: receives the ticks drawn (tests) */
} hdd_plot_extra;
/* The legend goes in the corner of the plot that covers the fewest data points. */

/* Line/point plot of ns series. */
int hdd_plot_lines(const char *path, const hdd_plot_spec *spec, const hdd_series *s, size_t ns, hdd_error *err);
/* The same with extras (ex may be NULL). */
int hdd_plot_lines_ex(const char *path, const hdd_plot_spec *spec, const hdd_plot_extra *ex, const hdd_series *s,
                      size_t ns, hdd_error *err);

/* The same plot into an output set (include/hddyn/io.h) as STEM.png and/or STEM.svg (png, svg:
 * 1 = write that format), each under the set's temporary name until the set is committed.
 * Codes as hdd_plot_lines, HDD_ELIMIT for a stem too long for a file name. */
typedef struct hdd_outset hdd_outset;
int hdd_plot_lines_formats(hdd_outset *os, const char *stem, int png, int svg, const hdd_plot_spec *spec,
                           const hdd_series *s, size_t ns, hdd_error *err);

/* Colour map of z (nx x ny, column-major: z[i + nx*j] at x[i], y[j]) with a colour bar;
 * optional contour level `contour` drawn as a line when draw_contour != 0. */
int hdd_plot_map(const char *path, const hdd_plot_spec *spec, const double *x, size_t nx, const double *y,
                 size_t ny, const double *z, const char *zlabel, int draw_contour, double contour, hdd_error *err);
/* The same with extras (ex may be NULL). */
int hdd_plot_map_ex(const char *path, const hdd_plot_spec *spec, const hdd_plot_extra *ex, const double *x, size_t nx,
                    const double *y, size_t ny, const double *z, const char *zlabel, int draw_contour, double contour,
                    hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
