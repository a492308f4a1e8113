/* plan.c: plan (validate, per-regime propagators by the block matrix exponential, trig
 * table), workspace, and execute, which dispatches to one method file and the recorder.
 * The plan is read-only after creation, so threads may share it. */
#include <math.h>
#include <string.h>

#include "hddyn/expm.h"
#include "internal.h"

/* memory a run may hold for its history or samples */
#define ACT_MAX_WORK_BYTES (1024.0 * 1024.0 * 1024.0)

static int whole(double x, double dt, size_t *n)
{
    double q = x / dt;
    if (!(fabs(q - nearbyint(q)) <= 1e-9 * fmax(1.0, fabs(q)))) return 0;
    *n = (size_t)llround(q);
    return 1;
}

static int check_options(const hdd_actuator_params *p, const hdd_actuator_options *o, hdd_error *err)
{
    if (!(o->dt > 0 && o->dt <= 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: dt = %g rev must be in (0, 1]", o->dt);
    size_t n;
    if (!whole(1.0, o->dt, &n))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: 1/dt = %.10g is not a whole number", 1.0 / o->dt);
    if (!(o->revolutions > 0) || !whole(o->revolutions, o->dt, &n) || o->revolutions / o->dt > 1e9)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "actuator: revolutions = %g must be positive and a whole number (<= 1e9) of steps",
                             o->revolutions);
    if (p->seek_interval > 0 && !whole(p->seek_interval, o->dt, &n))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "actuator: seek_interval = %g rev is not a whole number of output steps", p->seek_interval);
    if (!(o->steady_revs > 0) || !(o->fundamental_max_amp > 0) || !(o->settle_tol > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "actuator: steady_revs, fundamental_max_amp and settle_tol must be positive");
    if (!(o->max_growth > 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: max_growth = %g must be > 1", o->max_growth);
    if (o->steady_revs > o->revolutions * (1 + 1e-12))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "actuator: the steady window (steady_revs = %g) is longer than the run (revolutions = %g)",
                             o->steady_revs, o->revolutions);
    if (o->max_events_per_step < 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: max_events_per_step must be at least 1");
    if (o->method == HDD_ACTUATOR_CVODE && !(o->rtol > 0 && o->atol > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: cvode needs rtol > 0 and atol > 0");
    if (o->method < HDD_ACTUATOR_EXACT || o->method > HDD_ACTUATOR_CVODE)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: unknown method %d", (int)o->method);
    if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ && o->method != HDD_ACTUATOR_CVODE)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: hertz contact needs the cvode method");
    /* hdd_actuator_work_create allocates the history (and samples) of the whole run at once:
     * refuse absurd sizes here, before any allocation (found by fuzz_scenario: dt = 2e-7 asked
     * for 3.2 GB; revolutions = 1e6 at the default dt for 64 GB) */
    const double rows = o->revolutions / o->dt + 1, limit = ACT_MAX_WORK_BYTES;
    if (o->keep_history && rows * HDD_ACTUATOR_HIST_COLS * (double)sizeof(double) > limit)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0,
                             "actuator: the history of %.4g steps needs %.3g GiB of memory, more than the limit of "
                             "%.3g GiB: use fewer revolutions, a larger dt, or output.history = false and "
                             "output.plots = false",
                             rows, rows * HDD_ACTUATOR_HIST_COLS * (double)sizeof(double) / 1073741824.0,
                             limit / 1073741824.0);
    if (o->sample_every > 0 &&
        (rows / (double)o->sample_every + 2) * HDD_ACTUATOR_SAMPLE_COLS * (double)sizeof(double) > limit)
        return hdd_error_set(err, HDD_ELIMIT, NULL, 0,
                             "actuator: %.4g samples need more than %.3g GiB of memory: sample less often",
                             rows / (double)o->sample_every, limit / 1073741824.0);
    return HDD_OK;
}

/* Phi, Gsc, Gam of one regime over step h. They depend on A, fsin, fcos and h only, so a
 * propagator of `cands` (ncands, each planned over cand_h[i]) with the same regime matrices
 * bit for bit and the same step is copied instead of recomputed: the result is the same bits
 * (the exponential is deterministic), at the cost of a memcmp. */
static int same_regime(const hdd_actuator_regime *a, const hdd_actuator_regime *b)
{
    return memcmp(a->A, b->A, sizeof a->A) == 0 && memcmp(a->fsin, b->fsin, sizeof a->fsin) == 0 &&
           memcmp(a->fcos, b->fcos, sizeof a->fcos) == 0;
}

static int regime_prop(hdd_expm_work *ew, const hdd_actuator_params *p, int side, double h,
                       const act_regime_prop *const *cands, const double *cand_h, int ncands, act_regime_prop *rp,
                       hdd_error *err)
{
    int rc = hdd_actuator_regime_get(p, side, &rp->reg, err);
    if (rc) return rc;
    for (int i = 0; i < ncands; i++)
        if (cands[i] && cand_h[i] == h && same_regime(&cands[i]->reg, &rp->reg)) {
            memcpy(rp->Phi, cands[i]->Phi, sizeof rp->Phi);
            memcpy(rp->Gsc, cands[i]->Gsc, sizeof rp->Gsc);
            memcpy(rp->Gam, cands[i]->Gam, sizeof rp->Gam);
            return HDD_OK;
        }
    double B[8];
    memcpy(B, rp->reg.fsin, sizeof rp->reg.fsin);
    memcpy(B + 4, rp->reg.fcos, sizeof rp->reg.fcos);
    if ((rc = hdd_expm_harmonic(ew, 4, rp->reg.A, 4, B, 4, HDD_TWO_PI, h, rp->Phi, 4, rp->Gsc, 4, err))) return rc;
    double Phi2[16];
    if ((rc = hdd_expm_const(ew, 4, rp->reg.A, 4, h, Phi2, 4, rp->Gam, 4, err))) return rc;
    return HDD_OK;
}

/* The propagators a plan needs, reusing those of the plans in `likes` (may be NULL) and of
 * the sides already done: the sub-step ones (exact, cvode), the output-step ones (thesis only)
 * and, for an R = 0 reference plan, the one over the transient before the steady window
 * (docs/theory.md 3.7). */
static int plan_props(hdd_expm_work *ew, hdd_actuator_plan *pl, const hdd_actuator_plan *const likes[2],
                      int is_ref, hdd_error *err)
{
    const act_regime_prop *c[10];
    double ch[10];
    int rc;
    for (int s = -1; s <= 1; s++) {
        int n = 0;
        for (int q = 0; q < s + 1; q++) c[n] = &pl->prop[q], ch[n++] = pl->h;
        for (int l = 0; l < 2; l++)
            if (likes[l]) c[n] = &likes[l]->prop[s + 1], ch[n++] = likes[l]->h;
        if ((rc = regime_prop(ew, &pl->p, s, pl->h, c, ch, n, &pl->prop[s + 1], err))) return rc;
    }
    if (pl->o.method == HDD_ACTUATOR_THESIS)
        for (int s = -1; s <= 1; s++) {
            int n = 0;
            for (int q = 0; q < 3; q++) c[n] = &pl->prop[q], ch[n++] = pl->h;
            for (int q = 0; q < s + 1; q++) c[n] = &pl->prop_dt[q], ch[n++] = pl->o.dt;
            if ((rc = regime_prop(ew, &pl->p, s, pl->o.dt, c, ch, n, &pl->prop_dt[s + 1], err))) return rc;
        }
    /* reference: one jump over the rows before the steady window (or before the first seek
     * after tau 0, whichever comes first), exact for the linear system of R = 0 */
    const size_t nsteady = (size_t)llround(pl->o.steady_revs / pl->o.dt);
    size_t L = nsteady < pl->nsteps ? pl->nsteps - nsteady : 0;
    if (pl->seek_steps && pl->seek_steps < L) L = pl->seek_steps;
    pl->reference_run = is_ref && pl->o.method == HDD_ACTUATOR_EXACT && pl->p.nd.R <= 0;
    if (pl->reference_run && L > 0) {
        pl->jump_steps = L;
        pl->jump_T = (double)L * pl->o.dt;
        int n = 0;
        for (int l = 0; l < 2; l++)
            if (likes[l] && likes[l]->jump_steps) c[n] = &likes[l]->jump, ch[n++] = likes[l]->jump_T;
        if ((rc = regime_prop(ew, &pl->p, 1, pl->jump_T, c, ch, n, &pl->jump, err))) return rc;
    }
    return HDD_OK;
}

/* Eigen-analysis of regime s (eig.c) into pl->eig[s + 1], reusing an equal matrix's. */
static int regime_eig(const hdd_actuator_params *p, int s, hdd_actuator_plan *pl,
                      const hdd_actuator_plan *const likes[2], hdd_error *err)
{
    hdd_actuator_regime rg, o;
    int rc = hdd_actuator_regime_get(p, s, &rg, err);
    if (rc) return rc;
    act_regime_eig *out = &pl->eig[s + 1];
    pl->have_eig[s + 1] = 1;
    for (int q = -1; q < s; q++) {
        if (!pl->have_eig[q + 1] || hdd_actuator_regime_get(p, q, &o, NULL)) continue;
        if (memcmp(o.A, rg.A, sizeof o.A) == 0) {
            *out = pl->eig[q + 1];
            return HDD_OK;
        }
    }
    for (int l = 0; l < 2; l++)
        if (likes[l] && likes[l]->p.contact == HDD_ACTUATOR_CONTACT_LINEAR && likes[l]->have_eig[s + 1] &&
            likes[l]->p.dim.rpm == p->dim.rpm && memcmp(likes[l]->prop[s + 1].reg.A, rg.A, sizeof rg.A) == 0) {
            *out = likes[l]->eig[s + 1];
            return HDD_OK;
        }
    return act_regime_eig_A(rg.A, p->dim.rpm, out, err);
}

static int plan_build(const hdd_actuator_params *p, const hdd_actuator_options *o,
                      const hdd_actuator_plan *const likes[2], int is_ref, hdd_actuator_plan **out, hdd_error *err)
{
    *out = NULL;
    hdd_actuator_params pc = *p;
    int rc = hdd_actuator_params_derive(&pc, HDD_ACTUATOR_FROM_DIM, err);
    if (rc) return rc;
    if ((rc = check_options(&pc, o, err))) return rc;
    hdd_expm_work *ew = NULL;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_actuator_plan *pl = hdd_mem_calloc(al, 1, sizeof *pl);
    if (!pl) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "actuator: out of memory");
    pl->alloc = *al;
    pl->p = pc;
    pl->o = *o;
    pl->nsteps = (size_t)llround(o->revolutions / o->dt);
    pl->steps_per_rev = (size_t)llround(1.0 / o->dt);
    pl->seek_steps = pc.seek_interval > 0 ? (size_t)llround(pc.seek_interval / o->dt) : 0;
    pl->nseeks = pl->seek_steps ? (pl->nsteps + pl->seek_steps - 1) / pl->seek_steps : 1;
    pl->msub = 1;
    pl->h = o->dt;
    if (pc.contact == HDD_ACTUATOR_CONTACT_LINEAR) {
        if ((rc = hdd_expm_work_create(8, &ew, err))) goto fail;
        double rho = 0;
        for (int s = -1; s <= 1; s++) {
            if ((rc = regime_eig(&pc, s, pl, likes, err))) goto fail;
            pl->rho_s[s + 1] = pl->eig[s + 1].rho;
            rho = fmax(rho, pl->rho_s[s + 1]);
        }
        pl->rho = rho;
        /* forcing frequency 2 pi per revolution bounds the sub-step too */
        double rate = fmax(rho, HDD_TWO_PI);
        double m = ceil(rate * o->dt / HDD_ACT_RHO_H);
        if (m > 1e6) {
            rc = hdd_error_set(err, HDD_EINVAL, NULL, 0,
                               "actuator: dt = %g rev is %g times the fastest time scale 1/%g rev: refine dt", o->dt,
                               rate * o->dt, rate);
            goto fail;
        }
        pl->msub = m < 1 ? 1 : (size_t)m;
        pl->h = o->dt / (double)pl->msub;
        pl->taylor_terms = act_taylor_terms(rate * pl->h, HDD_ACT_TAYLOR);
        if ((rc = plan_props(ew, pl, likes, is_ref, err))) goto fail;
        if (pl->o.method == HDD_ACTUATOR_EXACT && pc.nd.R > 0) act_exact_prepare(pl);
    } else if ((rc = regime_eig(&pc, 0, pl, likes, err))) { /* hertz: free flight is the one linear regime */
        goto fail;
    }
    /* the sine/cosine table holds every sub-step of one revolution: with very stiff or very
     * damped parameters that is billions of entries whatever dt is (found by fuzz_scenario:
     * bearing.zeta = 9030 asked for 1.2 GB, fuzz/regress/scenario/actuator-stiff-trig-table.ini) */
    if ((double)pl->steps_per_rev * (double)pl->msub * 2.0 * (double)sizeof(double) > ACT_MAX_WORK_BYTES / 4) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0,
                           "actuator: the model's fastest time scale needs %g sub-steps per revolution (more than "
                           "%g): the parameters are too stiff or too damped for an explicit time grid (check the "
                           "damping and stiffness keys)",
                           (double)pl->steps_per_rev * (double)pl->msub,
                           ACT_MAX_WORK_BYTES / 4 / (2.0 * (double)sizeof(double)));
        goto fail;
    }
    pl->ntrig = pl->steps_per_rev * pl->msub;
    pl->trig = hdd_mem_malloc(al, 2 * pl->ntrig * sizeof(double));
    if (!pl->trig) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "actuator: out of memory");
        goto fail;
    }
    /* the table depends on its length and the phase only: copied from a plan that has it */
    const hdd_actuator_plan *tl = NULL;
    for (int l = 0; l < 2; l++)
        if (likes[l] && likes[l]->ntrig == pl->ntrig && likes[l]->p.runout_phase_deg == pc.runout_phase_deg)
            tl = likes[l];
    const double phi = pc.runout_phase_deg * (HDD_TWO_PI / 360.0);
    if (tl) memcpy(pl->trig, tl->trig, 2 * pl->ntrig * sizeof(double));
    for (size_t j = 0; !tl && j < pl->ntrig; j++) {
        double th = HDD_TWO_PI * (double)j / (double)pl->ntrig + phi;
        pl->trig[2 * j] = sin(th);
        pl->trig[2 * j + 1] = cos(th);
    }
    if (o->reference_max_abs_Eh < 0 || !isfinite(o->reference_max_abs_Eh)) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: reference_max_abs_Eh must be finite and >= 0");
        goto fail;
    }
    hdd_actuator_params pr;
    hdd_actuator_options orf;
    if (hdd_actuator_reference_settings(&pc, o, &pr, &orf)) {
        const hdd_actuator_plan *rl[2] = {pl, likes[0] ? likes[0]->ref : NULL};
        if ((rc = plan_build(&pr, &orf, rl, 1, &pl->ref, err))) goto fail;
        /* the R = 0 reference never leaves contact: an unstable contact regime makes it grow
         * without bound, and then there is nothing to compare with (it is not run) */
        pl->ref_unbounded = pl->ref->have_eig[2] && pl->ref->eig[2].least_damping < -HDD_ACTUATOR_NEUTRAL_DAMPING;
    }
    hdd_expm_work_free(ew);
    *out = pl;
    return HDD_OK;
fail:
    hdd_expm_work_free(ew);
    hdd_actuator_plan_free(pl);
    return rc;
}

int hdd_actuator_plan_create_like(const hdd_actuator_params *p, const hdd_actuator_options *o,
                                  const hdd_actuator_plan *like, hdd_actuator_plan **out, hdd_error *err)
{
    const hdd_actuator_plan *likes[2] = {like, NULL};
    return plan_build(p, o, likes, 0, out, err);
}

int hdd_actuator_plan_create(const hdd_actuator_params *p, const hdd_actuator_options *o, hdd_actuator_plan **out,
                             hdd_error *err)
{
    return hdd_actuator_plan_create_like(p, o, NULL, out, err);
}

void hdd_actuator_plan_free(hdd_actuator_plan *pl)
{
    if (!pl) return;
    hdd_actuator_plan_free(pl->ref);
    hdd_allocator al = pl->alloc;
    hdd_mem_free(&al, pl->trig);
    hdd_mem_free(&al, pl);
}

const hdd_actuator_params *hdd_actuator_plan_params(const hdd_actuator_plan *pl) { return &pl->p; }
const hdd_actuator_options *hdd_actuator_plan_options(const hdd_actuator_plan *pl) { return &pl->o; }
size_t hdd_actuator_plan_steps(const hdd_actuator_plan *pl) { return pl->nsteps; }
size_t hdd_actuator_plan_steps_per_rev(const hdd_actuator_plan *pl) { return pl->steps_per_rev; }

int hdd_actuator_work_create(const hdd_actuator_plan *pl, hdd_actuator_work **out, hdd_error *err)
{
    *out = NULL;
    int rc = HDD_ENOMEM;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_actuator_work *w = hdd_mem_calloc(al, 1, sizeof *w);
    if (!w) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "actuator: out of memory");
    w->alloc = *al;
    w->plan = pl;
    act_recorder *r = &w->rec;
    r->plan = pl;
    if (pl->o.keep_history) {
        r->cap_history = pl->nsteps + 1;
        if (!(r->history = hdd_mem_malloc(al, r->cap_history * HDD_ACTUATOR_HIST_COLS * sizeof(double)))) goto nomem;
    }
    if (pl->o.max_events > 0 && !(r->events = hdd_mem_malloc(al, pl->o.max_events * sizeof(hdd_actuator_event))))
        goto nomem;
    if (pl->o.sample_every > 0) {
        r->cap_samples = pl->nsteps / pl->o.sample_every + 2;
        if (!(r->samples = hdd_mem_malloc(al, r->cap_samples * HDD_ACTUATOR_SAMPLE_COLS * sizeof(double)))) goto nomem;
    }
    r->cap_seeks = pl->nseeks + 2;
    r->settling = hdd_mem_calloc(al, r->cap_seeks, sizeof(double));
    r->last_exceed = hdd_mem_calloc(al, r->cap_seeks, sizeof(double));
    r->nring = pl->steps_per_rev;
    r->ring = hdd_mem_calloc(al, r->nring, sizeof(double));
    if (!r->settling || !r->last_exceed || !r->ring) goto nomem;
    r->res.history = r->history;
    r->res.events = r->events;
    r->res.samples = r->samples;
    r->res.settling_rev = r->settling;
    if (pl->o.method == HDD_ACTUATOR_CVODE && (rc = act_cvode_create(pl, &w->cvode, err))) goto fail;
    if (pl->ref && (rc = hdd_actuator_work_create(pl->ref, &w->ref, err))) goto fail;
    *out = w;
    return HDD_OK;
nomem:
    rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "actuator: out of memory for the workspace");
fail:
    hdd_actuator_work_free(w);
    return rc;
}

void hdd_actuator_work_free(hdd_actuator_work *w)
{
    if (!w) return;
    act_recorder *r = &w->rec;
    hdd_allocator al = w->alloc;
    HDD_MEM_FREE_ALL(&al, r->history, r->events, r->samples, r->settling, r->last_exceed, r->ring);
    act_cvode_free(w->cvode);
    hdd_actuator_work_free(w->ref);
    hdd_mem_free(&al, w);
}

static int run_method(const hdd_actuator_plan *pl, hdd_actuator_work *w, size_t i0, double tau0, const double z0[4],
                      const volatile hdd_cancel_flag *cancel, double zf[4], hdd_error *err)
{
    switch (pl->o.method) {
    case HDD_ACTUATOR_EXACT: return act_run_exact(pl, &w->rec, i0, tau0, z0, pl->nsteps, cancel, zf, err);
    case HDD_ACTUATOR_THESIS:
    case HDD_ACTUATOR_RKGILL: return act_run_fixed(pl, &w->rec, i0, tau0, z0, pl->nsteps, cancel, zf, err);
    case HDD_ACTUATOR_CVODE: return act_run_cvode(pl, w->cvode, &w->rec, i0, tau0, z0, pl->nsteps, cancel, zf, err);
    }
    return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: unknown method");
}

int hdd_actuator_execute(const hdd_actuator_plan *pl, hdd_actuator_work *w, const hdd_actuator_start *start,
                         const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    if (!pl || !w || w->plan != pl)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: workspace was not created for this plan");
    double tau0 = 0, z0[4] = {0, 0, 0, 0};
    size_t i0 = 0;
    if (start) {
        if (!(start->tau0 >= 0) || !whole(start->tau0, pl->o.dt, &i0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                 "actuator: start tau0 = %g is not a non-negative whole number of steps", start->tau0);
        if (!hdd_all_finite(start->z, 4))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: start state is not finite");
        tau0 = (double)i0 * pl->o.dt;
        memcpy(z0, start->z, sizeof z0);
    }
    double ref_max = NAN;
    int ref_unbounded = pl->ref_unbounded;
    if (pl->ref && !ref_unbounded) {
        hdd_error re;
        hdd_error_init(&re, hdd_error_allocator(err));
        int rc = pl->ref->reference_run ? act_run_reference(pl->ref, &w->ref->rec, i0, tau0, z0, cancel, &re)
                                     : hdd_actuator_execute(pl->ref, w->ref, start, cancel, &re);
        if (rc == HDD_EUNSTABLE) { /* a Hertz reference that grows without bound: no comparison */
            ref_unbounded = 1;
        } else if (rc) {
            return hdd_error_set(err, rc, re.file[0] ? re.file : NULL, re.line, "%s", re.msg);
        } else {
            ref_max = w->ref->rec.res.summary.max_abs_Eh;
        }
    }
    act_recorder *r = &w->rec;
    act_rec_begin(r, i0, tau0, pl->nsteps);
    double zf[4];
    int rc = run_method(pl, w, i0, tau0, z0, cancel, zf, err);
    if (rc) return rc;
    if (!pl->ref && pl->p.nd.R <= 0) ref_max = r->res.summary.max_abs_Eh; /* the run is its own R = 0 reference */
    if (!pl->o.reference && !pl->ref) ref_max = pl->p.nd.R <= 0 ? r->res.summary.max_abs_Eh : NAN;
    if (pl->o.reference_max_abs_Eh > 0 && pl->p.nd.R > 0) ref_max = pl->o.reference_max_abs_Eh;
    act_rec_finish(r, ref_max);
    r->res.summary.reference_unbounded = ref_unbounded;
    /* an unbounded response is a numerical failure, not a result (docs/theory.md 3.5) */
    if ((rc = act_check_bounded(pl, r, err))) return rc;
    memcpy(r->res.z_final, zf, sizeof zf);
    r->res.tau_final = tau0 + (double)pl->nsteps * pl->o.dt;
    return HDD_OK;
}

const hdd_actuator_result *hdd_actuator_work_result(const hdd_actuator_work *w)
{
    return &w->rec.res;
}
