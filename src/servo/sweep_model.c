/* sweep_model.c: `hddyn servo` as a sweep model (sweep.h's hdd_sweep_model): a point is the
 * nominal case of the servo job built from the base scenario (a servo INI file and --set
 * overrides) plus the point's "section.key=value" assignments, run exactly as `hddyn servo FILE
 * --set <base sets> --set <point's keys>` runs it (the same scenario binding, job and budget),
 * without writing files. Any servo scenario key can be swept: a notch frequency, a gain, the
 * pivot clearance, the sector count. Each worker owns a scenario with the base loaded once; a
 * point's assignments are further --set's (a later --set of a key replaces the earlier one, so
 * the scenario after a point's sets equals a fresh one with the base sets followed by the
 * point's). A closed loop that is unstable (for the pivot plant: in contact) is a failed point
 * (HDD_EUNSTABLE), never a row of numbers. With hdd_servo_sweep_set_models(HDD_SERVO_MODELS_ALL)
 * a point is `hddyn servo FILE --models all --set ...`: every case of the family, the metrics their
 * mean and worst (any unstable case fails the point, as the single run exits 1). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/servo_loop.h"
#include "hddyn/sweep.h"
#include "servo_internal.h"

enum {
    M_RPE_NM,
    M_NRPE_NM,
    M_TOTAL_NM,
    M_RPE_PCT,
    M_NRPE_PCT,
    M_TOTAL_PCT,
    M_NRPE_PRED_NM,
    M_GM,
    M_PM,
    M_XOVER,
    M_PEAK_S,
    M_STABLE,
    M_COUNT
};

static const hdd_sweep_metric servo_metrics[M_COUNT] = {
    [M_RPE_NM] = {"rpe_pp_nm", HDD_METRIC_REAL, NULL, 0},
    [M_NRPE_NM] = {"nrpe_3sigma_nm", HDD_METRIC_REAL, NULL, 0},
    [M_TOTAL_NM] = {"total_3sigma_nm", HDD_METRIC_REAL, NULL, 0},
    [M_RPE_PCT] = {"rpe_pp_pct", HDD_METRIC_REAL, NULL, 0},
    [M_NRPE_PCT] = {"nrpe_3sigma_pct", HDD_METRIC_REAL, NULL, 0},
    [M_TOTAL_PCT] = {"total_3sigma_pct", HDD_METRIC_REAL, NULL, 0},
    [M_NRPE_PRED_NM] = {"nrpe_3sigma_pred_nm", HDD_METRIC_REAL, NULL, 0},
    [M_GM] = {"gain_margin_db", HDD_METRIC_REAL, NULL, 0},
    [M_PM] = {"phase_margin_deg", HDD_METRIC_REAL, NULL, 0},
    [M_XOVER] = {"crossover_hz", HDD_METRIC_REAL, NULL, 0},
    [M_PEAK_S] = {"peak_sensitivity_db", HDD_METRIC_REAL, NULL, 0},
    [M_STABLE] = {"stable", HDD_METRIC_INT, NULL, 0},
};

/* With the family (hdd_servo_sweep_set_models HDD_SERVO_MODELS_ALL): every case of the point's job,
 * their mean and worst as `hddyn servo --models all` gives them in summary.json (worst: the largest
 * error; the smallest margins, the largest |S| peak). */
enum {
    A_RPE_NM_MEAN,
    A_RPE_NM_WORST,
    A_NRPE_NM_MEAN,
    A_NRPE_NM_WORST,
    A_TOTAL_NM_MEAN,
    A_TOTAL_NM_WORST,
    A_RPE_PCT_MEAN,
    A_RPE_PCT_WORST,
    A_NRPE_PCT_MEAN,
    A_NRPE_PCT_WORST,
    A_TOTAL_PCT_MEAN,
    A_TOTAL_PCT_WORST,
    A_PRED_NM_MEAN,
    A_PRED_NM_WORST,
    A_GM_WORST,
    A_PM_WORST,
    A_PEAK_S_WORST,
    A_STABLE,
    A_NRPE_WORST_CASE,
    A_CASES,
    A_COUNT
};

static const hdd_sweep_metric servo_metrics_all[A_COUNT] = {
    [A_RPE_NM_MEAN] = {"rpe_pp_nm_mean", HDD_METRIC_REAL, NULL, 0},
    [A_RPE_NM_WORST] = {"rpe_pp_nm_worst", HDD_METRIC_REAL, NULL, 0},
    [A_NRPE_NM_MEAN] = {"nrpe_3sigma_nm_mean", HDD_METRIC_REAL, NULL, 0},
    [A_NRPE_NM_WORST] = {"nrpe_3sigma_nm_worst", HDD_METRIC_REAL, NULL, 0},
    [A_TOTAL_NM_MEAN] = {"total_3sigma_nm_mean", HDD_METRIC_REAL, NULL, 0},
    [A_TOTAL_NM_WORST] = {"total_3sigma_nm_worst", HDD_METRIC_REAL, NULL, 0},
    [A_RPE_PCT_MEAN] = {"rpe_pp_pct_mean", HDD_METRIC_REAL, NULL, 0},
    [A_RPE_PCT_WORST] = {"rpe_pp_pct_worst", HDD_METRIC_REAL, NULL, 0},
    [A_NRPE_PCT_MEAN] = {"nrpe_3sigma_pct_mean", HDD_METRIC_REAL, NULL, 0},
    [A_NRPE_PCT_WORST] = {"nrpe_3sigma_pct_worst", HDD_METRIC_REAL, NULL, 0},
    [A_TOTAL_PCT_MEAN] = {"total_3sigma_pct_mean", HDD_METRIC_REAL, NULL, 0},
    [A_TOTAL_PCT_WORST] = {"total_3sigma_pct_worst", HDD_METRIC_REAL, NULL, 0},
    [A_PRED_NM_MEAN] = {"nrpe_3sigma_pred_nm_mean", HDD_METRIC_REAL, NULL, 0},
    [A_PRED_NM_WORST] = {"nrpe_3sigma_pred_nm_worst", HDD_METRIC_REAL, NULL, 0},
    [A_GM_WORST] = {"gain_margin_db_worst", HDD_METRIC_REAL, NULL, 0},
    [A_PM_WORST] = {"phase_margin_deg_worst", HDD_METRIC_REAL, NULL, 0},
    [A_PEAK_S_WORST] = {"peak_sensitivity_db_worst", HDD_METRIC_REAL, NULL, 0},
    [A_STABLE] = {"stable", HDD_METRIC_INT, NULL, 0},
    [A_NRPE_WORST_CASE] = {"nrpe_worst_case", HDD_METRIC_INT, NULL, 0},
    [A_CASES] = {"cases", HDD_METRIC_INT, NULL, 0},
};

struct hdd_servo_sweep {
    hdd_servo_models models;
    char *file; /* path (relative paths in the scenario resolve against it), or NULL */
    char **sets;
    size_t nsets;
    char *base; /* canonical text: one section.key=value line per key */
    hdd_sweep_model model;
    hdd_allocator alloc; /* of the context that created it: file, sets and base come from it */
};

typedef struct servo_worker {
    const hdd_servo_sweep *s;
    hdd_scenario *sc;
    hdd_allocator alloc; /* of the context that created the worker (its scenario records its own) */
} servo_worker;

/* A scenario with the base loaded: the file (the built-in thesis scenario when there is none) and
 * the --set overrides. Each worker reads the file when it is created, at the start of the run. */
static int base_scenario(const hdd_servo_sweep *s, hdd_scenario **out, hdd_error *err)
{
    hdd_scenario *sc = NULL;
    int rc = hdd_scenario_create(hdd_servo_keys, hdd_servo_nkeys, &sc, err);
    if (!rc)
        rc = s->file ? hdd_scenario_load_file(sc, s->file, err)
                     : hdd_scenario_load_string(sc, "built-in thesis scenario", hdd_servo_pivot_default_scenario(), err);
    for (size_t i = 0; !rc && i < s->nsets; i++) rc = hdd_scenario_set(sc, s->sets[i], err);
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
    const hdd_allocator *a = hdd_error_allocator(err);
    servo_worker *k = hdd_mem_calloc(a, 1, sizeof *k);
    if (!k) return hdd_error_nomem(err);
    k->alloc = *a;
    k->s = ctx;
    int rc = base_scenario(k->s, &k->sc, err);
    if (rc) {
        hdd_mem_free(a, k);
        return rc;
    }
    *w = k;
    return HDD_OK;
}

static void worker_free(void *w)
{
    servo_worker *k = w;
    if (!k) return;
    hdd_scenario_free(k->sc);
    const hdd_allocator a = k->alloc;
    hdd_mem_free(&a, k);
}

static void fill_metrics(const hdd_servo_job *job, double *m)
{
    const servo_case_result *r = &job->res[0];
    const double nm = 1e9 * job->unit_m, pct = 100.0 * job->unit_m / job->pitch;
    m[M_RPE_NM] = nm * r->v.total.rpe_pp;
    m[M_NRPE_NM] = nm * r->v.total.nrpe_3sigma;
    m[M_TOTAL_NM] = nm * r->v.total.pes_3sigma;
    m[M_RPE_PCT] = pct * r->v.total.rpe_pp;
    m[M_NRPE_PCT] = pct * r->v.total.nrpe_3sigma;
    m[M_TOTAL_PCT] = pct * r->v.total.pes_3sigma;
    m[M_NRPE_PRED_NM] = m[M_GM] = m[M_PM] = m[M_XOVER] = m[M_PEAK_S] = NAN;
    const hdd_servo_loop *l = r->loop;
    if (l) {
        m[M_NRPE_PRED_NM] = nm * l->nrpe3_lyap_total;
        m[M_GM] = l->margins->gm_db;
        m[M_PM] = l->margins->pm_deg;
        m[M_XOVER] = l->margins->ngain ? l->margins->gain[0].w / (2 * M_PI) : NAN;
        m[M_PEAK_S] = l->margins->peak_s_db;
    }
    m[M_STABLE] = r->v.stable > 0 ? 1.0 : NAN; /* a nonlinear kind without a linear regime: unknown */
}

/* the mean and worst over the point's cases (sum in case order, as write.c's summary does) */
static void fill_metrics_all(const hdd_servo_job *job, double *m)
{
    const double nm = 1e9 * job->unit_m, pct = 100.0 * job->unit_m / job->pitch;
    const size_t nc = job->ncases;
    double sum[4] = {0}, worst[4] = {-1, -1, -1, -1}, pred_sum = 0, pred_worst = -1;
    double gm = INFINITY, pm = INFINITY, peak = -INFINITY;
    size_t iw = 0;
    int stable = 1, have_loop = 1;
    for (size_t i = 0; i < nc; i++) {
        const servo_case_result *r = &job->res[i];
        const double v[4] = {pct * r->v.total.rpe_pp, pct * r->v.total.nrpe_3sigma, pct * r->v.total.pes_3sigma, 0};
        for (int k = 0; k < 3; k++) {
            sum[k] += v[k];
            if (v[k] > worst[k]) {
                worst[k] = v[k];
                if (k == 1) iw = i;
            }
        }
        if (r->v.stable <= 0) stable = 0;
        const hdd_servo_loop *l = r->loop;
        if (!l) {
            have_loop = 0;
            continue;
        }
        pred_sum += nm * l->nrpe3_lyap_total;
        pred_worst = fmax(pred_worst, nm * l->nrpe3_lyap_total);
        if (!isnan(l->margins->gm_db)) gm = fmin(gm, l->margins->gm_db);
        if (!isnan(l->margins->pm_deg)) pm = fmin(pm, l->margins->pm_deg);
        peak = fmax(peak, l->margins->peak_s_db);
    }
    const double to_nm = nm / pct; /* %TP -> nm */
    m[A_RPE_PCT_MEAN] = sum[0] / (double)nc;
    m[A_RPE_PCT_WORST] = worst[0];
    m[A_NRPE_PCT_MEAN] = sum[1] / (double)nc;
    m[A_NRPE_PCT_WORST] = worst[1];
    m[A_TOTAL_PCT_MEAN] = sum[2] / (double)nc;
    m[A_TOTAL_PCT_WORST] = worst[2];
    m[A_RPE_NM_MEAN] = to_nm * m[A_RPE_PCT_MEAN];
    m[A_RPE_NM_WORST] = to_nm * worst[0];
    m[A_NRPE_NM_MEAN] = to_nm * m[A_NRPE_PCT_MEAN];
    m[A_NRPE_NM_WORST] = to_nm * worst[1];
    m[A_TOTAL_NM_MEAN] = to_nm * m[A_TOTAL_PCT_MEAN];
    m[A_TOTAL_NM_WORST] = to_nm * worst[2];
    m[A_PRED_NM_MEAN] = have_loop ? pred_sum / (double)nc : NAN;
    m[A_PRED_NM_WORST] = have_loop ? pred_worst : NAN;
    m[A_GM_WORST] = have_loop && isfinite(gm) ? gm : NAN;
    m[A_PM_WORST] = have_loop && isfinite(pm) ? pm : NAN;
    m[A_PEAK_S_WORST] = have_loop ? peak : NAN;
    m[A_STABLE] = stable ? 1.0 : NAN;
    m[A_NRPE_WORST_CASE] = (double)(job->res[iw].v.cs.index + 1);
    m[A_CASES] = (double)nc;
}

static int eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    servo_worker *k = w;
    for (size_t i = 0; i < n; i++) {
        int rc = hdd_scenario_set(k->sc, assign[i], err);
        if (rc) return rc;
    }
    hdd_servo_job *job = NULL;
    int rc = hdd_servo_job_create(k->sc, k->s->models, &job, err);
    if (!rc) rc = hdd_servo_job_run(job, NULL, 1, err); /* the sweep runs points in parallel, a point on one thread */
    if (!rc) {
        if (k->s->models == HDD_SERVO_MODELS_ALL) fill_metrics_all(job, m);
        else fill_metrics(job, m);
    }
    hdd_servo_job_free(job);
    return rc;
}

static int build_base_text(hdd_servo_sweep *s, hdd_error *err)
{
    hdd_scenario *sc;
    int rc = base_scenario(s, &sc, err);
    if (rc) return rc;
    /* the base must itself be a valid servo job (its file:line errors now, not at every point) */
    hdd_servo_job *job = NULL;
    rc = hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, err);
    hdd_servo_job_free(job);
    size_t cap = 1, len = 0;
    for (size_t i = 0; i < hdd_servo_nkeys; i++) {
        const char *t = hdd_scenario_text(sc, hdd_servo_keys[i].section, hdd_servo_keys[i].key);
        cap += strlen(hdd_servo_keys[i].section) + strlen(hdd_servo_keys[i].key) + (t ? strlen(t) : 8) + 4;
    }
    if (!rc && !(s->base = hdd_mem_malloc(&s->alloc, cap))) rc = hdd_error_nomem(err);
    if (!rc) s->base[0] = '\0';
    for (size_t i = 0; !rc && i < hdd_servo_nkeys; i++) {
        const char *t = hdd_scenario_text(sc, hdd_servo_keys[i].section, hdd_servo_keys[i].key);
        len += (size_t)snprintf(s->base + len, cap - len, "%s.%s=%s\n", hdd_servo_keys[i].section,
                                hdd_servo_keys[i].key, t ? t : "(unset)");
    }
    hdd_scenario_free(sc);
    return rc;
}

int hdd_servo_sweep_create(const char *file, const char *const *sets, size_t nsets, hdd_servo_sweep **out,
                           hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_sweep *s = hdd_mem_calloc(a, 1, sizeof *s);
    if (!s) return hdd_error_nomem(err);
    s->alloc = *a;
    int rc = HDD_OK;
    if (file && !(s->file = hdd_mem_strdup(a, file))) rc = hdd_error_nomem(err);
    if (!rc && nsets && !(s->sets = hdd_mem_calloc(a, nsets, sizeof *s->sets))) rc = hdd_error_nomem(err);
    for (size_t i = 0; !rc && i < nsets; i++) {
        if (!(s->sets[i] = hdd_mem_strdup(a, sets[i])))
            rc = hdd_error_nomem(err);
        else s->nsets++;
    }
    if (!rc) rc = build_base_text(s, err);
    if (rc) {
        hdd_servo_sweep_free(s);
        return rc;
    }
    s->model.name = "servo";
    s->model.metrics = servo_metrics;
    s->model.nmetrics = M_COUNT;
    s->model.ctx = s;
    s->model.worker_create = worker_create;
    s->model.worker_free = worker_free;
    s->model.eval = eval;
    *out = s;
    return HDD_OK;
}

void hdd_servo_sweep_free(hdd_servo_sweep *s)
{
    if (!s) return;
    const hdd_allocator a = s->alloc;
    for (size_t i = 0; i < s->nsets; i++) hdd_mem_free(&a, s->sets[i]);
    HDD_MEM_FREE_ALL(&a, s->sets, s->file, s->base, s);
}

int hdd_servo_sweep_set_models(hdd_servo_sweep *s, hdd_servo_models models, hdd_error *err)
{
    if (models != HDD_SERVO_MODELS_NOMINAL && models != HDD_SERVO_MODELS_ALL)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo sweep: models must be nominal or all");
    if (models == s->models) return HDD_OK;
    static const char tag[] = "models=all\n"; /* in the base text: a sweep's identity for --resume */
    size_t len = strlen(s->base);
    if (models == HDD_SERVO_MODELS_ALL) {
        char *b = hdd_mem_malloc(&s->alloc, len + sizeof tag);
        if (!b) return hdd_error_nomem(err);
        memcpy(b, s->base, len);
        memcpy(b + len, tag, sizeof tag);
        hdd_mem_free(&s->alloc, s->base);
        s->base = b;
        s->model.metrics = servo_metrics_all;
        s->model.nmetrics = A_COUNT;
    } else {
        s->base[len - (sizeof tag - 1)] = '\0';
        s->model.metrics = servo_metrics;
        s->model.nmetrics = M_COUNT;
    }
    s->models = models;
    return HDD_OK;
}

const struct hdd_sweep_model *hdd_servo_sweep_model(const hdd_servo_sweep *s) { return &s->model; }
const char *hdd_servo_sweep_base(const hdd_servo_sweep *s) { return s->base; }

int hdd_servo_sweep_check(const hdd_servo_sweep *s, const struct hdd_sweep_plan *p, hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p), n = hdd_sweep_plan_npoints(p);
    hdd_scenario *sc;
    int rc = base_scenario(s, &sc, err);
    if (rc) return rc;
    const hdd_allocator *a = hdd_error_allocator(err);
    char *buf = hdd_mem_malloc(a, (np ? np : 1) * HDD_SWEEP_ASSIGN_MAX);
    const char **asg = hdd_mem_calloc(a, np ? np : 1, sizeof *asg);
    if (!buf || !asg) rc = hdd_error_nomem(err);
    for (size_t i = 0; !rc && i < n; i++) {
        hdd_error e;
        hdd_error_init(&e, a);
        hdd_sweep_plan_assign(p, i, buf, asg);
        int prc = HDD_OK;
        for (size_t j = 0; !prc && j < np; j++) prc = hdd_scenario_set(sc, asg[j], &e);
        hdd_servo_job *job = NULL;
        if (!prc) prc = hdd_servo_job_create(sc, HDD_SERVO_MODELS_NOMINAL, &job, &e);
        hdd_servo_job_free(job);
        if (prc == HDD_ENOMEM) {
            rc = hdd_error_set(err, prc, NULL, 0, "out of memory");
        } else if (prc) {
            char settings[512] = "", detail[HDD_ERROR_FILE_MAX + HDD_ERROR_MSG_MAX + 8];
            for (size_t j = 0, at = 0; j < np && at < sizeof settings - 1; j++)
                at += (size_t)snprintf(settings + at, sizeof settings - at, "%s%s", j ? ", " : "", asg[j]);
            hdd_error_format(&e, detail, sizeof detail);
            rc = hdd_error_set(err, HDD_EPARSE, "--param", 0, "point %zu (%s) is not a valid servo run: %s", i,
                               settings, detail);
        }
    }
    hdd_mem_free(a, buf);
    hdd_mem_free(a, asg);
    hdd_scenario_free(sc);
    return rc;
}

int hdd_servo_sweep_is_servo_file(const char *path)
{
    FILE *f = path ? fopen(path, "r") : NULL;
    if (!f) return 0;
    char line[1024];
    int found = 0;
    while (!found && fgets(line, sizeof line, f)) {
        const char *c = line;
        while (*c == ' ' || *c == '\t') c++;
        if (strncmp(c, "[plant]", 7) == 0) found = 1;
    }
    fclose(f);
    return found;
}

/* the sweep job's point check (hdd_sweep_target.check) */
static int target_check(const void *ctx, const hdd_sweep_plan *p, hdd_error *err)
{
    return hdd_servo_sweep_check(ctx, p, err);
}

void hdd_servo_sweep_target(const hdd_servo_sweep *s, struct hdd_sweep_target *t)
{
    memset(t, 0, sizeof *t);
    t->model = &s->model;
    t->keys = hdd_servo_keys;
    t->nkeys = hdd_servo_nkeys;
    t->base = s->base;
    t->default_plots = s->models == HDD_SERVO_MODELS_ALL ? "nrpe_3sigma_nm_worst,rpe_pp_nm_worst" : "nrpe_3sigma_nm,rpe_pp_nm";
    t->check = target_check;
    t->check_ctx = s;
}
