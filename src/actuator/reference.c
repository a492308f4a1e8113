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
 * the rest is stepped, by the R = 0 path of act_run_exact without its bookkeeping. The jump
 * covers rows up to the first seek after the start (S is constant over it); a start off a
 * seek boundary steps everything. The reference's parameters and options come from
 * hdd_actuator_reference_settings (the one statement of that rule: plan.c plans the companion
 * from it, the sweep keys its cache on it). */
#include <math.h>
#include <string.h>

#include "internal.h"

int hdd_actuator_reference_settings(const hdd_actuator_params *p, const hdd_actuator_options *o,
                                    hdd_actuator_params *pr, hdd_actuator_options *orf)
{
    *pr = *p;
    pr->dim.r = 0;
    pr->nd.R = 0;
    *orf = *o;
    if (p->contact == HDD_ACTUATOR_CONTACT_LINEAR) orf->method = HDD_ACTUATOR_EXACT;
    orf->reference = 0;
    orf->keep_history = 0;
    orf->sample_every = 0;
    orf->max_events = 0;
    return o->reference && p->nd.R > 0 && !(o->reference_max_abs_Eh > 0);
}

/* max |E_h| over rows from..n of a run from global row ia with state z: the R = 0 path of
 * act_run_exact (the same operations in the same order, so the same bits) without what the
 * reference does not need (contact sides, events, history, settling). */
static int window_max_eh(const hdd_actuator_plan *pl, size_t ia, size_t n, size_t from, const double z0[4],
                         const volatile hdd_cancel_flag *cancel, double *out, hdd_error *err)
{
    const size_t spr = pl->steps_per_rev, msub = pl->msub;
    const double *trig = pl->trig, L1 = pl->p.nd.L1;
    const act_regime_prop *rp = &pl->prop[2];
    const double *P = rp->Phi, *G = rp->Gsc;
    double z[4] = {z0[0], z0[1], z0[2], z0[3]}, gb[4];
    double S = act_seek_level(pl, ia);
    act_gamma_b(rp, S, gb);
    size_t jstep = ia % spr;
    size_t to_seek = pl->seek_steps ? pl->seek_steps - ia % pl->seek_steps : (size_t)-1;
    double m = 0.0, e = S + trig[2 * (jstep * msub)] - (L1 * z[2] - z[0]);
    if (from == 0 && fabs(e) > m) m = fabs(e);
    for (size_t i = 1; i <= n; i++) {
        if (to_seek == 0) {
            S = act_seek_level(pl, ia + i - 1);
            act_gamma_b(rp, S, gb);
            to_seek = pl->seek_steps;
        }
        const size_t jrow = jstep * msub;
        for (size_t sub = 0; sub < msub; sub++) {
            const double sn = trig[2 * (jrow + sub)], cs = trig[2 * (jrow + sub) + 1];
            double zn[4];
            for (int k = 0; k < 4; k++) /* exact.c's association (it runs on pairs) */
                zn[k] = ((P[k] * z[0] + P[k + 4] * z[1]) + (P[k + 8] * z[2] + P[k + 12] * z[3])) +
                        ((G[k] * sn + G[k + 4] * cs) + gb[k]);
            memcpy(z, zn, sizeof z);
        }
        jstep = jstep + 1 == spr ? 0 : jstep + 1;
        to_seek--;
        const double Sn = to_seek == 0 ? act_seek_level(pl, ia + i) : S;
        e = Sn + trig[2 * (jstep * msub)] - (L1 * z[2] - z[0]);
        if (i >= from && fabs(e) > m) m = fabs(e);
        if ((i & 4095u) == 0) {
            if (!hdd_all_finite(z, 4))
                return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: reference state not finite at tau = %g",
                                     (double)(ia + i) * pl->o.dt);
            if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "actuator: interrupted");
        }
    }
    if (!hdd_all_finite(z, 4))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: reference state not finite at the end");
    *out = m;
    return HDD_OK;
}

int act_run_reference(const hdd_actuator_plan *pl, act_recorder *r, size_t i0, double tau0, const double z0[4],
                      const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    size_t L = pl->jump_steps;
    if (pl->seek_steps && i0 % pl->seek_steps != 0) L = 0;
    double z[4];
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
    /* the steady window: rows i_steady..nsteps of the run (all of it when it is shorter) */
    const size_t nsteady = (size_t)llround(pl->o.steady_revs / pl->o.dt);
    const size_t i_steady = nsteady >= pl->nsteps ? 0 : pl->nsteps - nsteady;
    memset(&r->res.summary, 0, sizeof r->res.summary);
    return window_max_eh(pl, i0 + L, pl->nsteps - L, i_steady - L, z, cancel, &r->res.summary.max_abs_Eh, err);
}
