/* loop_write.c: the frequency responses of the servo loop on a log grid and their writers
 * (freqresp.csv, crossovers.csv, the margin fields of margins.csv). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "hddyn/servo_loop.h"

void hdd_servo_loop_fr_free(hdd_servo_loop_fr *fr)
{
    if (!fr) return;
    const hdd_allocator a = fr->alloc;
    HDD_MEM_FREE_ALL(&a, fr->freq_hz, fr->plant, fr->controller, fr->open_loop, fr->sens, fr->comp, fr);
}

int hdd_servo_loop_freqresp(const hdd_servo_loop *l, const hdd_servo_loop_opts *opts, hdd_servo_loop_fr **out,
                            hdd_error *err)
{
    *out = NULL;
    double fmin = opts && opts->fmin_hz > 0 ? opts->fmin_hz : 10.0;
    size_t n = opts && opts->nfreq ? opts->nfreq : 1000;
    double fny = 0.5 / l->ts;
    if (n < 2 || n > 10000000 || !(fmin < fny))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "servo loop: response grid of %zu points from %g Hz to the Nyquist frequency %g Hz", n,
                             fmin, fny);
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_loop_fr *fr = hdd_mem_calloc(a, 1, sizeof *fr);
    if (fr) fr->alloc = *a;
    double *w = hdd_mem_calloc(a, n, sizeof(double));
    double complex *cf = hdd_mem_calloc(a, n, sizeof(double complex));
    int rc = HDD_OK;
    if (!fr || !w || !cf) goto nomem;
    fr->n = n;
    fr->freq_hz = hdd_mem_calloc(a, n, sizeof(double));
    fr->plant = hdd_mem_calloc(a, n, sizeof(double complex));
    fr->controller = hdd_mem_calloc(a, n, sizeof(double complex));
    fr->open_loop = hdd_mem_calloc(a, n, sizeof(double complex));
    fr->sens = hdd_mem_calloc(a, n, sizeof(double complex));
    fr->comp = hdd_mem_calloc(a, n, sizeof(double complex));
    if (!fr->freq_hz || !fr->plant || !fr->controller || !fr->open_loop || !fr->sens || !fr->comp) goto nomem;
    for (size_t k = 0; k < n; k++) {
        fr->freq_hz[k] = fmin * pow(fny / fmin, (double)k / (double)(n - 1));
        if (k == n - 1) fr->freq_hz[k] = fny;
        w[k] = 2 * M_PI * fr->freq_hz[k];
    }
    if ((rc = hdd_dlti_freqresp(l->plant, w, n, fr->plant, err))) goto done;
    if ((rc = hdd_dlti_freqresp(l->open_loop, w, n, fr->open_loop, err))) goto done;
    if ((rc = hdd_dlti_freqresp(l->slow, w, n, fr->controller, err))) goto done;
    if ((rc = hdd_dlti_freqresp(l->fast, w, n, cf, err))) goto done;
    for (size_t k = 0; k < n; k++) {
        fr->controller[k] *= cf[k];
        double complex L = fr->open_loop[k];
        fr->sens[k] = 1.0 / (1.0 + L);
        fr->comp[k] = L / (1.0 + L);
    }
    *out = fr;
    fr = NULL; /* the caller's */
    goto done;
nomem:
    rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
done:
    hdd_mem_free(a, w);
    hdd_mem_free(a, cf);
    hdd_servo_loop_fr_free(fr);
    return rc;
}

/* phase in degrees, unwrapped along the grid (continuity from the previous point) */
static double unwrap(double prev, double ph)
{
    if (isnan(prev)) return ph;
    while (ph - prev > 180.0)
        ph -= 360.0;
    while (ph - prev < -180.0)
        ph += 360.0;
    return ph;
}

int hdd_servo_loop_write_freqresp(FILE *f, const hdd_servo_loop_fr *fr, hdd_error *err)
{
    fprintf(f, "freq_hz,plant_mag_db,plant_phase_deg,controller_mag_db,controller_phase_deg,open_loop_mag_db,"
               "open_loop_phase_deg,sensitivity_mag_db\n");
    double pp = NAN, pc = NAN, pl = NAN;
    for (size_t k = 0; k < fr->n; k++) {
        pp = unwrap(pp, carg(fr->plant[k]) * 180 / M_PI);
        pc = unwrap(pc, carg(fr->controller[k]) * 180 / M_PI);
        pl = unwrap(pl, carg(fr->open_loop[k]) * 180 / M_PI);
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", fr->freq_hz[k], 20 * log10(cabs(fr->plant[k])),
                pp, 20 * log10(cabs(fr->controller[k])), pc, 20 * log10(cabs(fr->open_loop[k])), pl,
                20 * log10(cabs(fr->sens[k])));
    }
    if (ferror(f)) return hdd_error_set(err, HDD_EIO, NULL, 0, "freqresp.csv: write error");
    return HDD_OK;
}

int hdd_servo_loop_write_crossovers(FILE *f, int header, size_t model, const hdd_servo_loop *l, hdd_error *err)
{
    if (header) fprintf(f, "model,loopgain,kind,freq_hz,mag_db,phase_deg,margin,direction\n");
    const hdd_margins *mg = l->margins;
    for (int kind = 0; kind < 2; kind++) {
        size_t n = kind ? mg->nphase : mg->ngain;
        const hdd_crossover *x = kind ? mg->phase : mg->gain;
        for (size_t i = 0; i < n; i++)
            fprintf(f, "%zu,%.6g,%s,%.10g,%.10g,%.10g,%.10g,%s\n", model, l->loopgain, kind ? "phase" : "gain",
                    x[i].w / (2 * M_PI), x[i].mag_db, x[i].phase_deg, x[i].margin, x[i].rising ? "rising" : "falling");
    }
    if (ferror(f)) return hdd_error_set(err, HDD_EIO, NULL, 0, "crossovers.csv: write error");
    return HDD_OK;
}

static void num(char *b, size_t len, double v)
{
    if (isfinite(v))
        snprintf(b, len, "%.6g", v);
    else
        snprintf(b, len, "nan");
}

void hdd_servo_loop_margin_fields(const hdd_servo_loop *l, char *buf, size_t len)
{
    char gm[32], pm[32], fc[32], ps[32];
    const hdd_margins *mg = l->margins;
    num(gm, sizeof gm, mg->gm_db);
    num(pm, sizeof pm, mg->pm_deg);
    num(fc, sizeof fc, mg->ngain ? mg->gain[0].w / (2 * M_PI) : NAN);
    num(ps, sizeof ps, mg->peak_s_db);
    snprintf(buf, len, "%s,%s,%s,%s", gm, pm, fc, ps);
}
