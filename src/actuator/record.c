/* record.c: what every method writes through: the event list, the steady-window metrics,
 * per-seek settling times and the classification of docs/theory.md section 3.5. The
 * per-output-step part is inline in internal.h. */
#include <math.h>
#include <string.h>

#include "internal.h"

void act_rec_begin(act_recorder *r, size_t i0, double tau0, size_t nsteps)
{
    const hdd_actuator_plan *pl = r->plan;
    memset(&r->res.summary, 0, sizeof r->res.summary);
    r->res.summary.ref_max_abs_Eh = NAN;
    r->res.summary.eh_amplification = NAN;
    r->res.nhistory = 0;
    r->res.nevents = 0;
    r->res.nsamples = 0;
    r->i0 = i0;
    r->steps_total = nsteps;
    size_t nsteady = (size_t)llround(pl->o.steady_revs / pl->o.dt);
    r->i_steady = nsteady >= nsteps ? 0 : nsteps - nsteady; /* (the plan keeps nsteady <= nsteps) */
    /* growth test over the whole revolutions of the window, at least the last three of the run */
    const size_t spr = pl->steps_per_rev;
    size_t nb = nsteady / spr;
    if (nb < 3) nb = 3;
    if (nb * spr > nsteps) nb = nsteps / spr;
    r->g_first = nb >= 3 ? nsteps - nb * spr : (size_t)-1;
    r->g_left = spr;
    r->g_cur = r->g_prev = r->g_start = 0;
    r->g_rises = r->g_nrev = 0;
    r->tau_steady = tau0 + (double)r->i_steady * pl->o.dt;
    r->steady_steps = r->steady_contact = r->onsets_steady = 0;
    r->events_this_step = 0;
    for (size_t k = 0; k < r->cap_seeks; k++) r->last_exceed[k] = NAN;
    /* the first output step whose row belongs to the next seek: global index multiple of seek_steps */
    r->k_seek = 0;
    r->slot = 0;
    if (pl->seek_steps) {
        size_t g_next = (i0 / pl->seek_steps + 1) * pl->seek_steps;
        r->next_seek_i = g_next - i0;
    } else {
        r->next_seek_i = (size_t)-1;
    }
}

int act_rec_event(act_recorder *r, double tau, hdd_actuator_event_kind kind, int side, double v, const double z[4],
                  hdd_error *err)
{
    const hdd_actuator_plan *pl = r->plan;
    if (r->res.nevents < pl->o.max_events) {
        hdd_actuator_event *e = &r->events[r->res.nevents++];
        e->tau = tau;
        e->kind = kind;
        e->side = side;
        e->impact_velocity = v;
        memcpy(e->z, z, sizeof e->z);
    }
    r->res.summary.events++;
    if (kind == HDD_ACTUATOR_ONSET) r->res.summary.onsets++;
    if (tau >= r->tau_steady) {
        if (kind == HDD_ACTUATOR_ONSET) r->onsets_steady++;
        else
            r->res.summary.separations_steady++;
    }
    if (++r->events_this_step > pl->o.max_events_per_step)
        return hdd_error_set(err, HDD_ENOCONV, NULL, 0,
                             "actuator: chattering: more than %zu contact transitions within the output step "
                             "ending after tau = %.9g rev (raise solver.max_events_per_step or refine dt)",
                             pl->o.max_events_per_step, tau);
    return HDD_OK;
}

void act_rec_rev_end(act_recorder *r)
{
    const double P = r->g_cur;
    if (r->g_nrev == 0 || !(P > r->g_prev)) {
        r->g_start = P; /* a new run of rising peaks starts here */
        r->g_rises = 0;
    } else {
        r->g_rises++;
    }
    r->g_prev = P;
    r->g_nrev++;
    r->g_cur = 0;
    r->g_left = r->plan->steps_per_rev;
}

/* The thesis's vibration types (section 2.4.1) with the no-contact case added:
 * no contact at all; never separating; separating and re-impacting with the head positioning
 * error of no clearance, or at the runout's own rhythm (at most one impact on each side per
 * runout cycle: 2 onsets per revolution); else repeated impacts in quick succession with a
 * larger error. docs/theory.md section 3.5. */
void hdd_actuator_classify(const hdd_actuator_options *o, double ref_max_eh, hdd_actuator_summary *s)
{
    if (!(isfinite(ref_max_eh) && ref_max_eh > 0)) ref_max_eh = NAN;
    s->ref_max_abs_Eh = ref_max_eh;
    s->eh_amplification = isfinite(ref_max_eh) ? s->max_abs_Eh / ref_max_eh : NAN;
    /* no contact: no output step in contact and no onset (a contact within a step) in the window */
    const int touched = s->contact_fraction > 0 || s->impacts_per_rev > 0;
    /* separated: a separation in the steady window, or an output step out of contact there */
    const int separated = s->separations_steady > 0 || s->contact_fraction < 1.0;
    if (!touched) s->vibration_type = HDD_ACTUATOR_NO_CONTACT;
    else if (!separated) s->vibration_type = HDD_ACTUATOR_SINUSOIDAL;
    else if (isfinite(s->eh_amplification) && s->eh_amplification <= o->fundamental_max_amp)
        s->vibration_type = HDD_ACTUATOR_FUNDAMENTAL_IMPACT;
    else if (s->impacts_per_rev <= 2.0)
        s->vibration_type = HDD_ACTUATOR_FUNDAMENTAL_IMPACT; /* not in quick succession */
    else s->vibration_type = HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT;
}

/* Names a regime's least damped mode: "contact regime (least damping ratio -0.0174, mode at
 * 1200.6 Hz, growing x13.8 per revolution on its own)". */
static void regime_text(char *buf, size_t len, const char *name, const act_regime_eig *e)
{
    snprintf(buf, len, "the %s regime is unstable (least damping ratio %.4g, mode at %.1f Hz, growing by a factor %.3g "
             "per revolution on its own)",
             name, e->least_damping, e->least_freq_hz, exp(e->least_re));
}

int act_check_bounded(const hdd_actuator_plan *pl, const act_recorder *r, hdd_error *err)
{
    const hdd_actuator_summary *s = &r->res.summary;
    /* the regimes the steady window visits: with R = 0 the bearing never leaves contact */
    const int in_contact = r->steady_contact > 0 || r->onsets_steady > 0;
    const int in_free = pl->p.nd.R > 0 && (r->steady_contact < r->steady_steps || s->separations_steady > 0);
    const int switching = r->onsets_steady > 0 || s->separations_steady > 0;
    const act_regime_eig *ec = pl->have_eig[2] ? &pl->eig[2] : NULL, *ef = pl->have_eig[1] ? &pl->eig[1] : NULL;
    const double tol = HDD_ACTUATOR_NEUTRAL_DAMPING; /* an undamped regime is neutral */
    const int c_unst = in_contact && ec && ec->least_damping < -tol;
    const int f_unst = in_free && ef && ef->least_damping < -tol;
    char a[256] = "", b[256] = "";
    if (c_unst) regime_text(a, sizeof a, "contact", ec);
    if (f_unst) regime_text(b, sizeof b, "free-flight", ef);
    /* (a) the window lies in one linear regime: its eigenvalues decide exactly */
    if (!switching && in_contact != in_free && (c_unst || f_unst))
        return hdd_error_set(err, HDD_EUNSTABLE, NULL, 0,
                             "actuator: the motion is unstable: the steady window stays in the %s regime (%s), and %s: "
                             "the response grows without bound; nothing is reported as a result",
                             in_contact ? "contact" : "free-flight",
                             in_contact ? (pl->p.nd.R > 0 ? "the bearing never leaves contact" : "R = 0")
                                        : "the bearing never touches",
                             c_unst ? a : b);
    /* (b) the peaks rise in each of the last revolutions by more than max_growth in all */
    if (r->g_rises >= 2 && r->g_prev > pl->o.max_growth * r->g_start) {
        const double rate = r->g_start > 0 ? pow(r->g_prev / r->g_start, 1.0 / (double)r->g_rises) : HUGE_VAL;
        char why[640];
        if (c_unst || f_unst)
            snprintf(why, sizeof why, "%s%s%s", a, c_unst && f_unst ? "; " : "", b);
        else {
            char zc[48] = "not visited", zf[48] = "not visited";
            if (in_contact) {
                if (ec) snprintf(zc, sizeof zc, "%.4g", ec->least_damping);
                else snprintf(zc, sizeof zc, "nonlinear (Hertz)");
            }
            if (in_free && ef) snprintf(zf, sizeof zf, "%.4g", ef->least_damping);
            /* damped regimes: the growth comes from the integrator (a fixed step too long for
             * the fastest mode) or, with impacts, from the switching between the regimes */
            const int fixed = pl->o.method == HDD_ACTUATOR_THESIS || pl->o.method == HDD_ACTUATOR_RKGILL;
            char m[200];
            if (fixed)
                snprintf(m, sizeof m, "the %s method is unstable at dt = %g rev (try a smaller solver.dt or the exact "
                         "method)%s", hdd_actuator_method_name(pl->o.method), pl->o.dt,
                         switching ? ", or the impacting motion itself is" : "");
            else
                snprintf(m, sizeof m, "%s", switching ? "the impacting motion itself is unstable (the switching "
                                                        "between the regimes)" : "a numerical fault");
            snprintf(why, sizeof why, "the regimes it visits are damped (least damping ratio: contact %s, free flight "
                     "%s), so %s", zc, zf, m);
        }
        return hdd_error_set(err, HDD_EUNSTABLE, NULL, 0,
                             "actuator: the motion is unstable: the peak of max(|Y_p|, |E_h|) rose in each of the "
                             "last %zu revolutions, by a factor %.3g per revolution (from %.3g to %.3g); %s; nothing "
                             "is reported as a result",
                             r->g_rises, rate, r->g_start, r->g_prev, why);
    }
    return HDD_OK;
}

void act_rec_finish(act_recorder *r, double ref_max_eh)
{
    const hdd_actuator_plan *pl = r->plan;
    hdd_actuator_summary *s = &r->res.summary;
    const double dt = pl->o.dt;
    const double window = (double)(r->steps_total - r->i_steady) * dt;
    s->impacts_per_rev = window > 0 ? (double)r->onsets_steady / window : 0.0;
    s->contact_fraction = r->steady_steps ? (double)r->steady_contact / (double)r->steady_steps : 0.0;
    hdd_actuator_classify(&pl->o, ref_max_eh, s);
    /* settling per seek: settled from last_exceed + dt - 1 on, provided that at least one
     * whole revolution without exceedance follows before the next seek or the run's end */
    const double tau0 = pl->o.dt * (double)r->i0;
    const double tau_end = tau0 + (double)r->steps_total * dt;
    r->res.nseeks = 0;
    for (size_t k = 0; k < r->cap_seeks; k++) {
        double t_k, t_next;
        if (pl->seek_steps == 0) {
            t_k = 0.0;
            t_next = tau_end;
        } else {
            size_t g = (r->i0 / pl->seek_steps + k) * pl->seek_steps;
            t_k = (double)g * dt;
            t_next = fmin(tau_end, (double)(g + pl->seek_steps) * dt);
        }
        if (k > 0 && (pl->seek_steps == 0 || t_k >= tau_end - 0.5 * dt)) break;
        double e = r->last_exceed[k];
        double settle = NAN;
        if (isfinite(e) && t_next - e >= 1.0 - 0.5 * dt) {
            /* e + dt - 1 - t_k counted in output steps (one revolution is the ring's
             * steps_per_rev), so the result is a whole number of steps times dt: 1453 * 0.001
             * is the double nearest 1.453, while 2.453 - 1.0 is not */
            const double n = (double)llround(e / dt) + 1.0 - (double)pl->steps_per_rev - (double)llround(t_k / dt);
            settle = fmax(0.0, n) * dt;
        }
        r->settling[k] = settle;
        r->res.nseeks = k + 1;
    }
}
