/* loop_plot.c: the servo loop's figures through the plot layer (src/plot): Bode of plant,
 * controller and open loop; Nyquist of L with the unit circle and the critical point; |S| and
 * |T|; the margins of every model of the family. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/plot.h"
#include "hddyn/servo_loop.h"

static int db_series(const hdd_servo_loop_fr *fr, const double complex *h, double *out)
{
    for (size_t k = 0; k < fr->n; k++)
        out[k] = 20 * log10(cabs(h[k]));
    return 0;
}

int hdd_servo_loop_plot_bode(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = fr->n;
    double *y = hdd_mem_calloc(al, 3 * n, sizeof(double));
    if (!y) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo plot: out of memory");
    db_series(fr, fr->plant, y);
    db_series(fr, fr->controller, y + n);
    db_series(fr, fr->open_loop, y + 2 * n);
    hdd_series s[3] = {{fr->freq_hz, y, n, "plant (lifted)", 0},
                       {fr->freq_hz, y + n, n, "controller", 0},
                       {fr->freq_hz, y + 2 * n, n, "open loop L", 0}};
    hdd_plot_spec sp = {title ? title : "Bode magnitude", "frequency [Hz]", "magnitude [dB]", 1, 0, 900, 550};
    int rc = hdd_plot_lines(path, &sp, s, 3, err);
    hdd_mem_free(al, y);
    return rc;
}

int hdd_servo_loop_plot_nyquist(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = fr->n, nc = 361;
    double *x = hdd_mem_calloc(al, 2 * n + 2 * nc + 2, sizeof(double));
    if (!x) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo plot: out of memory");
    double *y = x + n, *cx = x + 2 * n, *cy = cx + nc, *px = cy + nc, *py = px + 1;
    /* L clipped to |L| <= 4 so that the neighbourhood of -1 stays readable */
    for (size_t k = 0; k < n; k++) {
        double complex L = fr->open_loop[k];
        double a = cabs(L);
        if (a > 4) L *= 4 / a;
        x[k] = creal(L);
        y[k] = cimag(L);
    }
    for (size_t k = 0; k < nc; k++) {
        cx[k] = cos(2 * M_PI * (double)k / (double)(nc - 1));
        cy[k] = sin(2 * M_PI * (double)k / (double)(nc - 1));
    }
    *px = -1;
    *py = 0;
    hdd_series s[3] = {{x, y, n, "L (|L| clipped at 4)", 0}, {cx, cy, nc, "unit circle", 0}, {px, py, 1, "-1", 3}};
    hdd_plot_spec sp = {title ? title : "Nyquist", "Re L", "Im L", 0, 0, 700, 700};
    int rc = hdd_plot_lines(path, &sp, s, 3, err);
    hdd_mem_free(al, x);
    return rc;
}

int hdd_servo_loop_plot_sensitivity(const char *path, const hdd_servo_loop_fr *fr, const char *title, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    size_t n = fr->n;
    double *y = hdd_mem_calloc(al, 2 * n, sizeof(double));
    if (!y) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo plot: out of memory");
    db_series(fr, fr->sens, y);
    db_series(fr, fr->comp, y + n);
    hdd_series s[2] = {{fr->freq_hz, y, n, "|S| = |1/(1+L)|", 0}, {fr->freq_hz, y + n, n, "|T| = |L/(1+L)|", 0}};
    hdd_plot_spec sp = {title ? title : "Sensitivity", "frequency [Hz]", "magnitude [dB]", 1, 0, 900, 550};
    int rc = hdd_plot_lines(path, &sp, s, 2, err);
    hdd_mem_free(al, y);
    return rc;
}

int hdd_servo_loop_plot_margins(const char *path, const hdd_servo_loop *const *loops, size_t nloops, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    double *x = hdd_mem_calloc(al, 3 * nloops + 1, sizeof(double));
    if (!x) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo plot: out of memory");
    double *pm = x + nloops, *gm = pm + nloops;
    for (size_t i = 0; i < nloops; i++) {
        const hdd_margins *mg = loops[i]->margins;
        x[i] = (double)(i + 1);
        pm[i] = mg->ngain ? mg->gain[0].margin : NAN;
        gm[i] = mg->gm_db;
    }
    hdd_series s[2] = {{x, pm, nloops, "phase margin at the first crossover [deg]", 2},
                       {x, gm, nloops, "smallest gain margin [dB]", 2}};
    char title[128];
    snprintf(title, sizeof title, "Margins of %zu models", nloops);
    hdd_plot_spec sp = {title, "model", "margin [deg] / [dB]", 0, 0, 900, 550};
    int rc = hdd_plot_lines(path, &sp, s, 2, err);
    hdd_mem_free(al, x);
    return rc;
}
