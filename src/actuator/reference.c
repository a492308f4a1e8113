/* reference.c: the R = 0 reference run behind eh_amplification (docs/theory.md 3.7). With
 * R = 0 the bearing never leaves contact, so the system is linear with constant and
 * harmonic forcing over the whole run, and the state at the start of the steady window
 * follows from the start state in one step of the exact propagator over the transient
 *
 *     z(tau0 + T) = Phi_T z(tau0) + Gsc_T (sin th0, cos th0) + Gam_T (f0 + S fs),
 *     th0 = 2 pi tau0 + phi,  T = jump_steps dt,
 *
 * (the sub-step formula of exact.c with h = T: the plan computes Phi_T, Gsc_T, Gam_T by the
 * same block matrix exponential). Only max |E_h| over the steady window is wanted, so only
 * the window is stepped, by act_run_exact itself. The jump covers rows up to the first seek
 * after the start (S is constant over it); a start off a seek boundary steps everything. */
#include <string.h>

#include "internal.h"

int act_run_reference(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                      const volatile int *cancel, hdd_error *err)
{
    size_t L = pl->jump_steps;
    if (pl->seek_steps && i0 % pl->seek_steps != 0) L = 0;
    double z[4], zf[4];
    memcpy(z, z0, sizeof z);
    if (L > 0) {
        const act_regime_prop *jp = &pl->jump;
        const double S = act_seek_level(pl, i0);
        const size_t j = (i0 % pl->steps_per_rev) * pl->msub;
        const double sn = pl->trig[2 * j], cs = pl->trig[2 * j + 1];
        double b[4], zn[4];
        for (int k = 0; k < 4; k++) b[k] = jp->reg.f0[k] + S * jp->reg.fs[k];
        for (int k = 0; k < 4; k++) {
            double v = jp->Gsc[k] * sn + jp->Gsc[k + 4] * cs;
            for (int m = 0; m < 4; m++) v += jp->Phi[k + 4 * m] * z[m] + jp->Gam[k + 4 * m] * b[m];
            zn[k] = v;
        }
        memcpy(z, zn, sizeof z);
        if (!hdd_all_finite(z, 4))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: reference state not finite at tau = %g",
                                 tau0 + (double)L * pl->o.dt);
    }
    /* the recorder sees the window only: its steady window is the same rows as the full run's */
    act_rec_begin(r, i0 + L, tau0 + (double)L * pl->o.dt, pl->nsteps - L);
    return act_run_exact(pl, r, i0 + L, tau0 + (double)L * pl->o.dt, z, pl->nsteps - L, cancel, zf, err);
}
