/* frf_internal.h: helpers shared by the files of the frf module. */
#ifndef HDDYN_FRF_INTERNAL_H
#define HDDYN_FRF_INTERNAL_H

#include <stdio.h>

#include "hddyn/frf.h"
#include "hddyn/plot.h"
#include "hddyn/uff.h"

/* Opens an input file of the frf module (frfio.c): a UFF file (sniffed from its first 4 KiB)
 * is read whole into *uff (hdd_uff_file_free), anything else is left open as *csv at its start
 * (the caller closes it). Exactly one of them is set on 0; errors: HDD_EPARSE (cannot open,
 * a bad UFF file), HDD_EIO, HDD_ENOMEM, HDD_ELIMIT (hdd_uff_read). */
int frf_input_open(const char *path, FILE **csv, hdd_uff_file **uff, hdd_error *err);
/* What the job's summaries (hdd_frf_job_print, summary.json) state of FRF (response o,
 * reference i): its labels (hdd_frf_set_label) and the mean and the least coherence over the
 * lines; s->coh must be set (estimate.c). */
typedef struct frf_summary {
    char resp[128], ref[128];
    double coh_mean, coh_min;
} frf_summary;
void frf_summarise(const hdd_frf_set *s, size_t o, size_t i, frf_summary *out);
/* Frees n strings and their array, all from a (estimate.c); v may be NULL. */
void frf_free_names(const hdd_allocator *a, char **v, size_t n);
/* hdd_frf_set_create and hdd_frf_estimate with the set (and every array it owns) from ra, the
 * temporaries from err's allocator: for a job, whose result belongs to the job's allocator
 * whichever context runs it (estimate.c). */
int frf_set_create(size_t nf, size_t nresp, size_t nref, int with_spectra, const hdd_allocator *ra, hdd_frf_set **out,
                   hdd_error *err);
int frf_estimate(const hdd_frf_signals *s, const size_t *ref, const hdd_dof *ref_dof, const int *ref_has_dof,
                 size_t nref, const size_t *resp, size_t nresp, const hdd_frf_options *o, const hdd_allocator *ra,
                 hdd_frf_set **out, hdd_error *err);

#endif
