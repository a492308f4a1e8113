/* sweep_model.c: `hddyn servo` as a sweep model (sweep.h's hdd_sweep_model): a point is the
 * nominal case of the servo job built from the base scenario (a servo INI file and --set
 * overrides) plus the point's "section.key=value" assignments, run exactly as `hddyn servo FILE
 * --set <base sets> --set <point's keys>` runs it (the same scenario binding, job and budget),
 * without writing files. Any servo scenario key can be swept: a notch frequency, a gain, the
 * pivot clearance, the sector count. Each worker owns a scenario with the base loaded once; a
 * point's assignments are further --set's (a later --set of a key replaces the earlier one, so
 * the scenario after a point's sets equals a fresh one with the base sets followed by the
 * point's). A closed loop that is unstable (for the pivot plant: in contact) is a failed point
 * (HDD_EUNSTABLE), never a row of numbers. */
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

struct hdd_servo_sweep {
    char *file; /* path (relative paths in the scenario resolve against it), or NULL */
    char **sets;
    size_t nsets;
    char *base; /* canonical text: one section.key=value line per key */
    hdd_sweep_model model;
};

typedef struct servo_worker {
    const hdd_servo_sweep *s;
    hdd_scenario *sc;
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
    servo_worker *k = hdd_calloc(1, sizeof *k);
    if (!k) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    k->s = ctx;
    int rc = base_scenario(k->s, &k->sc, err);
    if (rc) {
        hdd_free(k);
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
    hdd_free(k);
}

static void fill_metrics(const hdd_servo_job *job, double *m)
{
    const servo_case_result *r = &job->res[0];
    const double nm = 1e9 * job->unit_m, pct = 100.0 * job->unit_m / job->pitch;
    m[M_RPE_NM] = nm * r->total.rpe_pp;
    m[M_NRPE_NM] = nm * r->total.nrpe_3sigma;
    m[M_TOTAL_NM] = nm * r->total.pes_3sigma;
    m[M_RPE_PCT] = pct * r->total.rpe_pp;
    m[M_NRPE_PCT] = pct * r->total.nrpe_3sigma;
    m[M_TOTAL_PCT] = pct * r->total.pes_3sigma;
    m[M_NRPE_PRED_NM] = m[M_GM] = m[M_PM] = m[M_XOVER] = m[M_PEAK_S] = NAN;
    const hdd_servo_loop *l = r->loop;
    if (l) {
        m[M_NRPE_PRED_NM] = nm * l->nrpe3_lyap_total;
        m[M_GM] = l->margins->gm_db;
        m[M_PM] = l->margins->pm_deg;
        m[M_XOVER] = l->margins->ngain ? l->margins->gain[0].w / (2 * M_PI) : NAN;
        m[M_PEAK_S] = l->margins->peak_s_db;
    }
    m[M_STABLE] = r->stable > 0 ? 1.0 : NAN; /* a nonlinear kind without a linear regime: unknown */
}

static int eval(void *w, const char *const *assign, size_t n, double *m, hdd_error *err)
{
    servo_worker *k = w;
    for (size_t i = 0; i < n; i++) {
        int rc = hdd_scenario_set(k->sc, assign[i], err);
        if (rc) return rc;
    }
    hdd_servo_job *job = NULL;
    int rc = hdd_servo_job_create(k->sc, HDD_SERVO_MODELS_NOMINAL, &job, err);
    if (!rc) rc = hdd_servo_job_run(job, 1, err); /* the sweep runs points in parallel, a point on one thread */
    if (!rc) fill_metrics(job, m);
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
    if (!rc && !(s->base = hdd_malloc(cap))) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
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
    hdd_servo_sweep *s = hdd_calloc(1, sizeof *s);
    if (!s) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    int rc = HDD_OK;
    if (file && !(s->file = hdd_strdup(file))) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    if (!rc && nsets && !(s->sets = hdd_calloc(nsets, sizeof *s->sets)))
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    for (size_t i = 0; !rc && i < nsets; i++) {
        if (!(s->sets[i] = hdd_strdup(sets[i]))) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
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
    for (size_t i = 0; i < s->nsets; i++) hdd_free(s->sets[i]);
    hdd_free(s->sets);
    hdd_free(s->file);
    hdd_free(s->base);
    hdd_free(s);
}

const struct hdd_sweep_model *hdd_servo_sweep_model(const hdd_servo_sweep *s) { return &s->model; }
const char *hdd_servo_sweep_base(const hdd_servo_sweep *s) { return s->base; }

int hdd_servo_sweep_check(const hdd_servo_sweep *s, const struct hdd_sweep_plan *p, hdd_error *err)
{
    size_t np = hdd_sweep_plan_nparams(p), n = hdd_sweep_plan_npoints(p);
    hdd_scenario *sc;
    int rc = base_scenario(s, &sc, err);
    if (rc) return rc;
    char *buf = hdd_malloc((np ? np : 1) * HDD_SWEEP_ASSIGN_MAX);
    const char **asg = hdd_calloc(np ? np : 1, sizeof *asg);
    if (!buf || !asg) rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory");
    for (size_t i = 0; !rc && i < n; i++) {
        hdd_error e;
        hdd_error_clear(&e);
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
    hdd_free(buf);
    hdd_free(asg);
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
    t->default_plots = "nrpe_3sigma_nm,rpe_pp_nm";
    t->check = target_check;
    t->check_ctx = s;
}
