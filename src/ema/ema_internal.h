/* ema_internal.h: the steps of hdd_ema_identify, shared by the files of the ema module. */
#ifndef HDDYN_EMA_INTERNAL_H
#define HDDYN_EMA_INTERNAL_H

#include "hddyn/ema.h"

/* Relative rank tolerance of the minimum-norm fallback for rank-deficient reduced normal
 * equations (orders above what noise-free data hold). */
#define HDD_EMA_RCOND 1e-13

/* The hdd_ema_options members that keys of hdd_identify_keys set (identify_keys.c): their
 * defaults are the table's (hdd_ema_options_default) and the job reads them in one call. */
extern const hdd_key_bind ema_option_binds[];
extern const size_t ema_noption_binds;

/* hdd_ema_identify with the result (and every array it owns) from ra, the temporaries from
 * err's allocator: for the job, whose result belongs to the job's allocator (identify.c). In the
 * steps below, the result's arrays come from r->alloc and the temporaries from err's. */
int ema_identify(const hdd_frf_set *f, const hdd_ema_options *o, const hdd_allocator *ra, hdd_ema_result **out,
                 hdd_error *err);
/* hdd_correlate_map with the correlation from ra (correlate.c). */
int ema_correlate_map(const hdd_mode_set *a, const long *a_node, const hdd_mode_set *b, double min_mac,
                      const volatile hdd_cancel_flag *cancel, const hdd_allocator *ra, hdd_correlation **out,
                      hdd_error *err);
/* pLSCF poles of every order on the lines k0..k0+nf-1 (plscf.c): appends to r->poles and
 * r->participation, labels each order against the previous one. */
int hdd_ema_poles(const hdd_frf_set *f, size_t k0, size_t nf, const hdd_ema_options *o, hdd_ema_result *r,
                  hdd_error *err);
/* Frequency, damping (corrected for the exponential window) and the physical flag of p. */
void hdd_ema_pole_finish(hdd_ema_pole *p, const hdd_ema_options *o);
/* Labels poles [first, end) against the previous order's poles [pfirst, pend) (stabilise.c). */
void hdd_ema_label(hdd_ema_result *r, size_t first, size_t end, size_t pfirst, size_t pend, size_t m,
                   const hdd_ema_options *o);
/* Chooses the modes (automatic clustering or the manual bands/frequencies): sets r->nmodes,
 * the fitted lambda of each (*lam_fit, nmodes) and participation (*part, m x nmodes), both from
 * err's allocator,
 * r->cluster_size and the poles' cluster index (stabilise.c). */
int hdd_ema_select(hdd_ema_result *r, const hdd_ema_options *o, double complex **lam_fit, double complex **part,
                   hdd_error *err);
/* LSFD: residues, residuals, shapes and the synthesis on the fitted lines (lsfd.c). */
int hdd_ema_lsfd(const hdd_frf_set *f, size_t k0, size_t nf, const hdd_ema_options *o, const double complex *lam_fit,
                 const double complex *part, hdd_ema_result *r, hdd_error *err);

#endif
