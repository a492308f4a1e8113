/* actuator_model.c: `hddyn actuator` as a sweep model. Each worker owns a scenario over the
 * actuator's key table with the base file and --set overrides loaded once; a point applies
 * its own keys as further --set assignments (a later --set of a key, or of another form of
 * the same parameter, replaces the earlier one, so the scenario after a point's sets equals
 * a fresh one with the base sets followed by the point's), then builds parameters and
 * options exactly as the actuator command does and runs plan / work / execute. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/actuator.h"
#include "hddyn/sweep.h"

/* The vibration types' names come from the actuator module (hdd_actuator_vibration_name for
 * each value below HDD_ACTUATOR_NVIBRATION), so a new type needs no edit here. */

enum {
    M_MAX_YP,
    M_MAX_EH,
    M_IMPACTS,
    M_CONTACT,
    M_REF_EH,
    M_AMP,
    M_TYPE,
    M_SETTLING,
    M_EVENTS,
    M_ONSETS,
    M_SEPARATIONS,
    M_GRAZINGS,
    M_MAXSTEP,
    M_COUNT
};

static const hdd_sweep_metric actuator_metrics[M_COUNT] = {
    [M_MAX_YP] = {"max_abs_Yp", HDD_METRIC_REAL, NULL, 0},
    [M_MAX_EH] = {"max_abs_Eh", HDD_METRIC_REAL, NULL, 0},
    [M_IMPACTS] = {"impacts_per_rev", HDD_METRIC_REAL, NULL, 0},
    [M_CONTACT] = {"contact_fraction", HDD_METRIC_REAL, NULL, 0},
    [M_REF_EH] = {"ref_max_abs_Eh", HDD_METRIC_REAL, NULL, 0},
    [M_AMP] = {"eh_amplification", HDD_METRIC_REAL, NULL, 0},
    [M_TYPE] = {"vibration_type", HDD_METRIC_CATEGORY, NULL, 0}, /* names: see the model's copy */
    [M_SETTLING] = {"settling_rev", HDD_METRIC_REAL, NULL, 0},
    [M_EVENTS] = {"events", HDD_METRIC_INT, NULL, 0},
    [M_ONSETS] = {"onsets", HDD_METRIC_INT, NULL, 0},
    [M_SEPARATIONS] = {"separations_steady", HDD_METRIC_INT, NULL, 0},
    [M_GRAZINGS] = {"grazings", HDD_METRIC_INT, NULL, 0},
    [M_MAXSTEP] = {"max_events_in_step", HDD_METRIC_INT, NULL, 0},
};

struct hdd_sweep_actuator {
    char *file; /* path, for error messages, or NULL */
    char *text; /* the file's contents, read once */
    char **sets;
    size_t nsets;
    char *base; /* canonical text */
    char **warnings; /* the base scenario's plausibility warnings (hdd_scenario_warnings) */
    size_t nwarnings;
    hdd_sweep_model model;
    hdd_sweep_metric metrics[M_COUNT]; /* actuator_metrics with the vibration types' names */
    const char *vib_names[HDD_ACTUATOR_NVIBRATION];
    hdd_allocator alloc; /* the creating context's: every string and array above, and a itself */
};

/* The R = 0 reference of eh_amplification depends on every parameter but the clearance, so
 * a sweep over R (or any other parameters that leave the rest alone) needs it once, not at
 * every point: each worker keeps the last few references. Key: every parameter and option
 * the reference run reads, as doubles. */
#define REF_KEY_N 40
#define REF_CACHE 16
typedef struct ref_entry {
    double key[REF_KEY_N];
    double max_abs_Eh;
    int used;
} ref_entry;

typedef struct actuator_worker {
    const hdd_sweep_actuator *a;
    hdd_scenario *sc;
    ref_entry cache[REF_CACHE];
    size_t next; /* round-robin replacement */
    hdd_actuator_plan *last; /* the last point's plan: what the next one may copy */
    hdd_allocator alloc;     /* the creating context's (hdd_sweep_run: the sweep plan's) */
} actuator_worker;

/* A scenario with the base loaded: the file (from memory) and the --set overrides. */
static int base_scenario(const hdd_sweep_actuator *a, hdd_scenario **out, hdd_error *err)
{
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    hdd_scenario *sc = NULL;
    int rc = hdd_scenario_create(keys, nk, &sc, err);
    if (!rc && a->text) rc = hdd_scenario_load_string(sc, a->file, a->text, err);
    for (size_t i = 0; !rc && i < a->nsets; i++)
        rc = hdd_scenario_set(sc, a->sets[i], err);
    if (rc) {
        hdd_scenario_free(sc);
        return rc;
    }
    *out = sc;
    return HDD_OK;
}

static int worker_create(void *ctx, void **w, hdd_error *err)
{
    *w = NULL;
    actuator_worker *k = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *k);
    if (!k) return hdd_error_nomem(err);
    k->alloc = *hdd_error_allocator(err);
    k->a = ctx;
    int rc = base_scenario(k->a, &k->sc, err);
    if (rc) {
        hdd_mem_free(&k->alloc, k);
        return rc;
    }
    *w = k;
    return HDD_OK;
}

static void worker_free(void *w)
{
    actuator_worker *k = w;
    if (!k) return;
    hdd_scenario_free(k->sc);
    hdd_actuator_plan_free(k->last);
    hdd_allocator al = k->alloc;
    hdd_mem_free(&al, k);
}

/* Applies a point's assignments and builds the run's parameters and options. */
static int point_setup(hdd_scenario *sc, const char *const *assign, size_t n, hdd_actuator_params *p,
                       hdd_actuator_options *o, hdd_error *err)
{
    for (size_t i = 0; i < n; i++) {
        int rc = hdd_scenario_set(sc, assign[i], err);
        if (rc) return rc;
    }
    int rc = hdd_actuator_params_from_scenario(sc, p, o, NULL, err);
    if (rc) return rc;
    o->keep_history = 0; /* a sweep needs the summary only */
    return HDD_OK;
}

static void ref_key(const hdd_actuator_params *p, const hdd_actuator_options *o, double *k)
{
    const hdd_actuator_dim *d = &p->dim;
    const hdd_actuator_nondim *n = &p->nd;
    double v[] = {d->M,
                  d->J,
                  d->l1,
                  d->l2,
                  d->l3,
                  d->l,
                  d->k,
                  d->kh,
                  d->c,
                  d->K1,
                  d->K2,
                  d->rpm,
                  d->a,
                  n->Omega1,
                  n->Omegah,
                  n->eta1,
                  n->zeta,
                  n->Omega2,
                  n->eta2,
                  n->alpha,
                  n->L1,
                  n->L2,
                  n->L3,
                  (double)p->contact,
                  p->step,
                  p->seek_interval,
                  p->runout_phase_deg,
                  (double)o->method,
                  o->dt,
                  o->revolutions,
                  o->rtol,
                  o->atol,
                  o->steady_revs,
                  o->settle_tol,
                  (double)o->max_events_per_step};
    memset(k, 0, REF_KEY_N * sizeof *k);
    memcpy(k, v, sizeof v);
}

static int cache_find(const actuator_worker *k, const double *key, double *out)
{
    for (size_t i = 0; i < REF_CACHE; i++)
        if (k->cache[i].used && memcmp(k->cache[i].key, key, REF_KEY_N * sizeof *key) == 0) {
            *out = k->cache[i].max_abs_Eh;
            return 1;
        }
    return 0;
}

static void cache_put(actuator_worker *k, const double *key, double v)
{
    ref_entry *e = &k->cache[k->next];
    k->next = (k->next + 1) % REF_CACHE;
    memcpy(e->key, key, REF_KEY_N * sizeof *key);
    e->max_abs_Eh = v;
    e->used = 1;
}

static int eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    actuator_worker *k = w;
    hdd_actuator_params p;
    hdd_actuator_options o;
    int rc = point_setup(k->sc, assign, n, &p, &o, err);
    if (rc) return rc;
    o.max_events = 0; /* the metrics count events whether they are stored or not */
    /* The R = 0 reference: a cached one is handed to the run, which classifies with it exactly
     * as with its own reference run; otherwise the plan runs its own (the routine of `hddyn
     * actuator`, plan.c and reference.c) and the value is cached. Key: the reference run's
     * parameters and options, from the rule the plan uses (hdd_actuator_reference_settings). */
    double key[REF_KEY_N], ref = NAN;
    hdd_actuator_params pr;
    hdd_actuator_options orf;
    int want = hdd_actuator_reference_settings(&p, &o, &pr, &orf), hit = 0;
    if (want) {
        ref_key(&pr, &orf, key);
        hit = cache_find(k, key, &ref);
        if (hit && ref > 0) o.reference_max_abs_Eh = ref;
    }
    /* tables and propagators that the point's keys leave unchanged come from the last plan */
    hdd_actuator_plan *plan = NULL;
    hdd_actuator_work *work = NULL;
    rc = hdd_actuator_plan_create_like(&p, &o, k->last, &plan, err);
    if (!rc) rc = hdd_actuator_work_create(plan, &work, err);
    if (!rc) rc = hdd_actuator_execute(plan, work, NULL, NULL, err);
    if (!rc) {
        const hdd_actuator_result *res = hdd_actuator_work_result(work);
        const hdd_actuator_summary *s = &res->summary;
        if (want && !hit) cache_put(k, key, s->ref_max_abs_Eh);
        m[M_MAX_YP] = s->max_abs_Yp;
        m[M_MAX_EH] = s->max_abs_Eh;
        m[M_IMPACTS] = s->impacts_per_rev;
        m[M_CONTACT] = s->contact_fraction;
        m[M_REF_EH] = s->ref_max_abs_Eh;
        m[M_AMP] = s->eh_amplification;
        m[M_TYPE] = (double)s->vibration_type;
        m[M_SETTLING] = res->nseeks > 0 ? res->settling_rev[0] : NAN;
        m[M_EVENTS] = (double)s->events;
        m[M_ONSETS] = (double)s->onsets;
        m[M_SEPARATIONS] = (double)s->separations_steady;
        m[M_GRAZINGS] = (double)s->grazings;
        m[M_MAXSTEP] = (double)s->max_events_in_step;
    }
    hdd_actuator_work_free(work);
    if (rc) {
        hdd_actuator_plan_free(plan);
        return rc;
    }
    hdd_actuator_plan_free(k->last);
    k->last = plan;
    return HDD_OK;
}

static int build_base_text(hdd_sweep_actuator *a, hdd_error *err)
{
    hdd_scenario *sc;
    int rc = base_scenario(a, &sc, err);
    if (rc) return rc;
    /* the base must itself be a valid actuator run */
    hdd_actuator_params p;
    hdd_actuator_options o;
    rc = hdd_actuator_params_from_scenario(sc, &p, &o, NULL, err);
    size_t nk, cap = 1, len = 0;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    for (size_t i = 0; i < nk; i++) {
        const char *t = hdd_scenario_text(sc, keys[i].section, keys[i].key);
        cap += strlen(keys[i].section) + strlen(keys[i].key) + (t ? strlen(t) : 8) + 4;
    }
    const hdd_allocator *al = &a->alloc;
    if (!rc && !(a->base = hdd_mem_malloc(al, cap))) rc = hdd_error_nomem(err);
    for (size_t i = 0; !rc && i < nk; i++) {
        const char *t = hdd_scenario_text(sc, keys[i].section, keys[i].key);
        len +=
            (size_t)snprintf(a->base + len, cap - len, "%s.%s=%s\n", keys[i].section, keys[i].key, t ? t : "(unset)");
    }
    if (!rc && nk == 0) a->base[0] = '\0';
    if (!rc) rc = hdd_scenario_warnings_copy(sc, al, &a->warnings, &a->nwarnings, err);
    hdd_scenario_free(sc);
    return rc;
}

int hdd_sweep_actuator_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                                   hdd_sweep_actuator **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_sweep_actuator *a = hdd_mem_calloc(al, 1, sizeof *a);
    if (!a) return hdd_error_nomem(err);
    a->alloc = *al;
    int rc = HDD_OK;
    if (text && (!(a->file = hdd_mem_strdup(al, name ? name : "<text>")) || !(a->text = hdd_mem_strdup(al, text))))
        rc = hdd_error_nomem(err);
    if (!rc && nsets && !(a->sets = hdd_mem_calloc(al, nsets, sizeof *a->sets)))
        rc = hdd_error_nomem(err);
    for (size_t i = 0; !rc && i < nsets; i++) {
        if (!(a->sets[i] = hdd_mem_strdup(al, sets[i])))
            rc = hdd_error_nomem(err);
        else
            a->nsets++;
    }
    if (!rc) rc = build_base_text(a, err);
    if (rc) {
        hdd_sweep_actuator_free(a);
        return rc;
    }
    a->model.name = "actuator";
    memcpy(a->metrics, actuator_metrics, sizeof a->metrics);
    for (size_t v = 0; v < HDD_ACTUATOR_NVIBRATION; v++)
        a->vib_names[v] = hdd_actuator_vibration_name((hdd_actuator_vibration)v);
    a->metrics[M_TYPE].categories = a->vib_names;
    a->metrics[M_TYPE].ncategories = HDD_ACTUATOR_NVIBRATION;
    a->model.metrics = a->metrics;
    a->model.nmetrics = M_COUNT;
    a->model.ctx = a;
    a->model.worker_create = worker_create;
    a->model.worker_free = worker_free;
    a->model.eval = eval;
    *out = a;
    return HDD_OK;
}

int hdd_sweep_actuator_create(const char *file, const char *const *sets, size_t nsets, hdd_sweep_actuator **out,
                              hdd_error *err)
{
    *out = NULL;
    char *text = NULL;
    int rc = file ? hdd_io_read_text(file, HDD_IO_SCENARIO_MAX, &text, err) : HDD_OK;
    if (!rc) rc = hdd_sweep_actuator_create_text(file, text, sets, nsets, out, err);
    hdd_mem_free(hdd_error_allocator(err), text); /* a file read whole: the context's (io.h) */
    return rc;
}

void hdd_sweep_actuator_free(hdd_sweep_actuator *a)
{
    if (!a) return;
    hdd_allocator al = a->alloc;
    hdd_mem_free_strings(&al, a->sets, a->nsets);
    hdd_mem_free_strings(&al, a->warnings, a->nwarnings);
    HDD_MEM_FREE_ALL(&al, a->file, a->text, a->base, a);
}

const hdd_sweep_model *hdd_sweep_actuator_model(const hdd_sweep_actuator *a)
{
    return &a->model;
}
const char *hdd_sweep_actuator_base(const hdd_sweep_actuator *a)
{
    return a->base;
}

size_t hdd_sweep_actuator_warnings(const hdd_sweep_actuator *a, const char *const **w)
{
    *w = (const char *const *)a->warnings;
    return a->nwarnings;
}

int hdd_sweep_actuator_check(const hdd_sweep_actuator *a, const hdd_sweep_plan *p, hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p), n = hdd_sweep_plan_npoints(p);
    hdd_scenario *sc;
    int rc = base_scenario(a, &sc, err);
    if (rc) return rc;
    char buf[HDD_SWEEP_KEY_MAX + 64];
    for (size_t i = 0; !rc && i < n; i++) {
        hdd_error e;
        hdd_error_init(&e, hdd_error_allocator(err));
        int prc = HDD_OK;
        for (size_t j = 0; !prc && j < np; j++) {
            const char *key = hdd_sweep_plan_key(p, j);
            size_t lk = strlen(key);
            memcpy(buf, key, lk);
            buf[lk] = '=';
            hdd_sweep_plan_text(p, i, j, buf + lk + 1, sizeof buf - lk - 1);
            prc = hdd_scenario_set(sc, buf, &e);
        }
        hdd_actuator_params ap;
        hdd_actuator_options ao;
        if (!prc) prc = hdd_actuator_params_from_scenario(sc, &ap, &ao, NULL, &e);
        if (prc) {
            char settings[512];
            size_t at = 0;
            settings[0] = '\0';
            for (size_t j = 0; j < np && at < sizeof settings - 1; j++) {
                hdd_sweep_plan_text(p, i, j, buf, sizeof buf);
                at += (size_t)snprintf(settings + at, sizeof settings - at, "%s%s=%s", j ? ", " : "",
                                       hdd_sweep_plan_key(p, j), buf);
            }
            char detail[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
            hdd_error_format(&e, detail, sizeof detail);
            if (prc == HDD_ENOMEM) /* not the point's fault */
                rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "checking point %zu (%s): %s", i, settings, detail);
            else
                rc = hdd_error_set(err, HDD_EPARSE, "--param", 0, "point %zu (%s) is not a valid actuator run: %s", i,
                                   settings, detail);
        }
    }
    hdd_scenario_free(sc);
    return rc;
}

int hdd_sweep_actuator_params(const hdd_sweep_actuator *a, const char *const *assign, size_t n, hdd_actuator_params *p,
                              hdd_actuator_options *o, hdd_error *err)
{
    hdd_scenario *sc;
    int rc = base_scenario(a, &sc, err);
    if (rc) return rc;
    rc = point_setup(sc, assign, n, p, o, err);
    hdd_scenario_free(sc);
    return rc;
}

static int target_check(const void *ctx, const hdd_sweep_plan *p, hdd_error *err)
{
    return hdd_sweep_actuator_check(ctx, p, err);
}

void hdd_sweep_actuator_target(const hdd_sweep_actuator *a, hdd_sweep_target *t)
{
    size_t nk;
    memset(t, 0, sizeof *t);
    t->model = &a->model;
    t->keys = hdd_actuator_keys(&nk);
    t->nkeys = nk;
    t->base = a->base;
    t->default_plots = "max_abs_Eh,max_abs_Yp";
    t->check = target_check;
    t->check_ctx = a;
    t->warnings = (const char *const *)a->warnings;
    t->nwarnings = a->nwarnings;
}
