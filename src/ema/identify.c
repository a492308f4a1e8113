/* identify.c: hdd_ema_identify, the pipeline band -> pLSCF poles over the orders ->
 * stabilisation and selection -> LSFD (see include/hddyn/ema.h). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "ema_internal.h"

void hdd_ema_options_default(hdd_ema_options *o)
{
    memset(o, 0, sizeof *o);
    o->fmax_hz = HUGE_VAL; /* identify.fmax_hz has no default: the FRFs' last line */
    hdd_key_defaults(hdd_identify_keys, hdd_identify_nkeys, ema_option_binds, ema_noption_binds, o);
}

void hdd_ema_result_free(hdd_ema_result *r)
{
    if (!r) return;
    const hdd_allocator a = r->alloc;
    HDD_MEM_FREE_ALL(&a, r->poles, r->participation, r->freq_hz, r->damping, r->lambda, r->shape, r->cluster_size,
                     r->residue, r->lower, r->upper, r->freq_fit_hz, r->H_synth, r->frac, r->rel_error, r);
}

int hdd_ema_identify(const hdd_frf_set *f, const hdd_ema_options *o, hdd_ema_result **out, hdd_error *err)
{
    return ema_identify(f, o, hdd_error_allocator(err), out, err);
}

int ema_identify(const hdd_frf_set *f, const hdd_ema_options *o, const hdd_allocator *ra, hdd_ema_result **out,
                 hdd_error *err)
{
    *out = NULL;
    if (o->order_min < 1 || o->order_step < 1 || o->order_max < o->order_min || o->order_max > HDD_EMA_MAX_ORDER)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "model orders %zu..%zu step %zu (1 <= min <= max <= %d)",
                             o->order_min, o->order_max, o->order_step, HDD_EMA_MAX_ORDER);
    if (!(o->tol_freq > 0 && o->tol_damp > 0 && o->tol_vec > 0 && o->cluster_tol > 0 && o->min_fraction > 0 &&
          o->min_fraction <= 1 && o->max_damping > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stabilisation tolerances must be positive");
    for (size_t b = 0; b < o->nbands; b++)
        if (!(o->bands_hz[2 * b] < o->bands_hz[2 * b + 1]))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "band %zu: %g-%g Hz is not increasing", b + 1,
                                 o->bands_hz[2 * b], o->bands_hz[2 * b + 1]);
    size_t k0 = 0, k1 = f->nf;
    while (k0 < f->nf && f->freq_hz[k0] < o->fmin_hz)
        k0++;
    while (k1 > k0 && f->freq_hz[k1 - 1] > o->fmax_hz)
        k1--;
    const size_t nf = k1 - k0;
    if (nf < 2 || f->freq_hz[k0] <= 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the band %g-%g Hz holds %zu lines above 0 Hz", o->fmin_hz,
                             o->fmax_hz, nf);
    /* the basis of order n has n + 1 real coefficients per polynomial and needs as many
     * independent equations: 2 nf real ones per FRF; the denominator (n + 1) m^2 more */
    if (o->order_max + 1 > nf)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0,
                             "model order %zu exceeds the data: the band holds %zu spectral lines, at least %zu are "
                             "needed (lower identify.order_max or widen the band)",
                             o->order_max, nf, o->order_max + 1);
    hdd_ema_result *r = hdd_mem_calloc(ra, 1, sizeof *r);
    if (!r) return hdd_error_nomem(err);
    r->alloc = *ra;
    double complex *lam = NULL, *part = NULL;
    int rc = hdd_ema_poles(f, k0, nf, o, r, err);
    if (!rc) rc = hdd_ema_select(r, o, &lam, &part, err);
    if (!rc && o->cancel && *o->cancel) rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted before LSFD");
    if (!rc) rc = hdd_ema_lsfd(f, k0, nf, o, lam, part, r, err);
    hdd_mem_free(hdd_error_allocator(err), lam);
    hdd_mem_free(hdd_error_allocator(err), part);
    if (rc) {
        hdd_ema_result_free(r);
        return rc;
    }
    *out = r;
    return 0;
}
