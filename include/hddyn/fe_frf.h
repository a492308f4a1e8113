/* fe_frf.h: frequency response functions synthesised from the modes of a finite-element model
 * (fe.h), at chosen input (force) and output (response) DOFs with modal damping: the receptance
 *     H_oj(w) = sum_k phi_ok phi_jk / (w_k^2 - w^2 + 2 i zeta_k w_k w)
 * over the computed modes, phi mass-normalised (docs/theory.md 9.8). The result is an FRF set of
 * frf.h, written as frf.csv and frf.uff like a measured one, so that a test can be planned on the
 * model and hddyn identify / correlate / update can be checked on data whose answer is known
 * (`hddyn modal --frf`, docs/ema.md).
 */
#ifndef HDDYN_FE_FRF_H
#define HDDYN_FE_FRF_H

#include <stddef.h>

#include "hddyn/core.h"
#include "hddyn/fe.h"
#include "hddyn/frf.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_fe_frf_options {
    const hdd_dof *in; /* reference (force) DOFs, nin >= 1 */
    size_t nin;
    const hdd_dof *out; /* response DOFs, nout >= 1 */
    size_t nout;
    const double *zeta; /* modal damping ratio of each mode (elastic and rigid alike), 0 <= zeta < 1;
                           nzeta >= 1 values: mode k takes zeta[min(k, nzeta - 1)] */
    size_t nzeta;
    double fmin_hz, fmax_hz; /* band: lines f = fmax k / nlines, k = 1 .. nlines, those >= fmin kept;
                                fmax <= 0 (default): 1.25 x the highest mode computed */
    size_t nlines;           /* default 2000 */
} hdd_fe_frf_options;

/* Defaults: no DOFs, zeta NULL (0.01 is used), fmin 0, fmax 0 (automatic), nlines 2000. */
void hdd_fe_frf_options_default(hdd_fe_frf_options *o);

/* Parses a comma-separated list of DOF labels ("11y,9y,18-y") into *dofs (from err's allocator:
 * the caller frees it with hdd_mem_free(hdd_error_allocator(err), *dofs)). HDD_EUSAGE naming the label that is not one, or an empty list. */
int hdd_fe_frf_dofs_parse(const char *list, hdd_dof **dofs, size_t *n, hdd_error *err);

/* The FRF set (nout responses x nin references, DOF labels as names, coherence 1) of the modes r
 * of model m, a new set from err's allocator (as the call's temporaries). Errors: HDD_EPARSE when a DOF names a node the model lacks, or one that moves in no
 * computed mode (constrained, or removed by the DOF mask); HDD_EINVAL for options out of range
 * (no DOFs, zeta outside [0, 1), nlines 0 or over 10^7, an empty band); HDD_ENOMEM. */
int hdd_fe_frf_synthesise(const hdd_fe_model *m, const hdd_fe_modes *r, const hdd_fe_frf_options *o, hdd_frf_set **out,
                          hdd_error *err);

/* frf.csv and frf.uff (dataset 58, ASCII, double precision) of a synthesised set into os. */
int hdd_fe_frf_write(hdd_outset *os, const hdd_frf_set *s, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
