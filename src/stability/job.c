/* job.c: the stability job (`hddyn stability`, stability.h): its options, its lifecycle, the
 * order of the parts and the human summary. The parts are computed by run in a fixed order
 * (modes, map, orbit, bifurcation, vibration map), each adding its entry to summary.json in
 * that order, and written by write; the part's own steps are in job_modes.c, job_grid.c and
 * job_bif.c (docs/theory.md section 4). */
#include <math.h>
#include <stdarg.h>
#include <string.h>
#include <time.h>

#include "job_internal.h"

void hdd_stability_job_opts_default(hdd_stability_job_opts *o)
{
    memset(o, 0, sizeof *o);
    o->parts = HDD_STABILITY_ALL;
    o->bif_transient_revs = 60;
    o->bif_samples = 16;
    o->orbit_transient_revs = 60;
    o->orbit_max_period = 16;
}

int hdd_stability_parts_parse(const char *s, unsigned *parts, hdd_error *err)
{
    static const char *const names[] = {"modes", "map", "orbit", "bifurcation", "vtype"};
    *parts = 0;
    const char *c = s;
    while (*c) {
        const char *e = strchr(c, ',');
        size_t l = e ? (size_t)(e - c) : strlen(c);
        size_t k = 0;
        while (k < 5 && !(strlen(names[k]) == l && !strncmp(c, names[k], l)))
            k++;
        if (k == 5)
            return hdd_error_set(err, HDD_EUSAGE, "--parts", 0,
                                 "unknown part '%.*s' (modes,map,orbit,bifurcation,vtype)", (int)l, c);
        *parts |= 1u << k;
        c = e ? e + 1 : c + l;
    }
    return HDD_OK;
}

int stj_note(hdd_stability_job *job, hdd_error *err, const char *fmt, ...)
{
    char **n = hdd_mem_realloc(&job->alloc, job->notes, (job->nnotes + 1) * sizeof *n);
    if (!n) return hdd_error_nomem(err);
    job->notes = n;
    va_list ap;
    va_start(ap, fmt);
    n[job->nnotes] = hdd_mem_vstrdupf(&job->alloc, fmt, ap);
    va_end(ap);
    if (!n[job->nnotes]) return hdd_error_nomem(err);
    job->nnotes++;
    return HDD_OK;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void stj_progress(hdd_stability_job *job, size_t part_done, int force)
{
    if (!job->progress) return;
    double t = now_s();
    if (!force && t - job->plast < 0.2) return;
    job->plast = t;
    size_t d = job->pdone + part_done;
    job->progress(job->progress_ud, d < job->ptotal ? d : job->ptotal, job->ptotal);
}

void stj_progress_fn(void *ud, size_t done, size_t total)
{
    (void)total;
    stj_progress(ud, done, 0);
}

void stj_csv_real(FILE *f, double v, const char *sep)
{
    char b[40];
    if (isfinite(v))
        hdd_fmt_real(b, sizeof b, v);
    else
        b[0] = '\0';
    fprintf(f, "%s%s", b, sep);
}

int stj_pass_error(const hdd_error *sub, int rc, hdd_error *err)
{
    if (rc) hdd_error_set(err, sub->code ? sub->code : rc, sub->file[0] ? sub->file : NULL, sub->line, "%s", sub->msg);
    return rc;
}

int stj_make_plan(const hdd_allocator *a, const char *const *specs, size_t n, hdd_sweep_plan **out, hdd_error *err)
{
    hdd_error sub; /* the plan is the job's: made with its allocator */
    hdd_error_init(&sub, a);
    size_t nk;
    const hdd_key_spec *keys = hdd_actuator_keys(&nk);
    int rc = hdd_sweep_plan_create(keys, nk, out, &sub);
    for (size_t i = 0; !rc && i < n; i++)
        rc = hdd_sweep_plan_add(*out, specs[i], &sub);
    if (!rc) rc = hdd_sweep_plan_finish(*out, &sub);
    for (size_t j = 0; !rc && j < hdd_sweep_plan_nparams(*out); j++)
        if (hdd_sweep_plan_grid_n(*out, j) == 0 || isnan(hdd_sweep_plan_grid_value(*out, j, 0)))
            rc = hdd_error_set(&sub, HDD_EUSAGE, "--param", 0,
                               "%s: maps need a numeric grid (lin:, log: or a list of numbers)",
                               hdd_sweep_plan_key(*out, j));
    return stj_pass_error(&sub, rc, err);
}

/* the parts' results of a previous run */
static void clear_results(hdd_stability_job *job)
{
    json_decref(job->sum);
    job->sum = NULL;
    hdd_sweep_plan_free(job->map_plan);
    hdd_sweep_plan_free(job->bif_plan);
    hdd_sweep_plan_free(job->vt_plan);
    job->map_plan = job->bif_plan = job->vt_plan = NULL;
    const hdd_allocator *al = &job->alloc;
    HDD_MEM_FREE_ALL(al, job->least, job->Yp, job->Eh, job->bif_status, job->vt_type);
    job->least = job->Yp = job->Eh = job->vt_type = NULL;
    job->bif_status = NULL;
    hdd_sweep_results_free(job->vt_res);
    job->vt_res = NULL;
    for (size_t i = 0; i < job->nnotes; i++)
        hdd_mem_free(al, job->notes[i]);
    hdd_mem_free(al, job->notes);
    job->notes = NULL;
    job->nnotes = 0;
    job->orbit = -1;
    job->complete = 0;
}

void hdd_stability_job_free(hdd_stability_job *job)
{
    if (!job) return;
    clear_results(job);
    hdd_allocator al = job->alloc;
    for (int i = 0; i < STJ_NSPECS; i++)
        hdd_mem_free(&al, job->spec[i]);
    hdd_sweep_actuator_free(job->act);
    hdd_mem_free(&al, job);
}

/* the options' ranges (the program's messages name its options; these name the fields) */
static int check_opts(const hdd_stability_job_opts *o, hdd_error *err)
{
    if (o->parts & ~HDD_STABILITY_ALL) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stability: unknown parts");
    if (!(o->bif_transient_revs >= 0 && o->bif_transient_revs <= 1e6) ||
        o->bif_transient_revs != floor(o->bif_transient_revs))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "stability: bif_transient_revs must be a whole number in [0, 1e6]");
    if (o->bif_samples < 1 || o->bif_samples > 100000)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stability: bif_samples must be in [1, 1e5]");
    if (!(o->orbit_transient_revs >= 1 && o->orbit_transient_revs <= 1e6) ||
        o->orbit_transient_revs != floor(o->orbit_transient_revs))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "stability: orbit_transient_revs must be a whole number in [1, 1e6]");
    if (o->orbit_max_period < 1 || o->orbit_max_period > 256)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stability: orbit_max_period must be in [1, 256]");
    return HDD_OK;
}

/* the job over a file (text NULL) or over INI text named `file` */
static int job_create(const char *file, const char *text, const char *const *sets, size_t nsets,
                      const hdd_stability_job_opts *o, hdd_stability_job **out, hdd_error *err)
{
    *out = NULL;
    int rc = check_opts(o, err);
    if (rc) return rc;
    hdd_stability_job *job = hdd_mem_calloc(hdd_error_allocator(err), 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    job->alloc = *hdd_error_allocator(err);
    job->opt = *o;
    job->orbit = -1;
    const char *given[STJ_NSPECS] = {o->map_x, o->map_y, o->bif, o->vmap_x, o->vmap_y};
    const char *def[STJ_NSPECS] = {HDD_STABILITY_DEF_MAP_X, HDD_STABILITY_DEF_MAP_Y, HDD_STABILITY_DEF_BIF,
                                   HDD_STABILITY_DEF_VMAP_X, HDD_STABILITY_DEF_VMAP_Y};
    for (int i = 0; !rc && i < STJ_NSPECS; i++)
        if (!(job->spec[i] = hdd_mem_strdup(&job->alloc, given[i] ? given[i] : def[i])))
            rc = hdd_error_nomem(err);
    job->opt.map_x = job->opt.map_y = job->opt.bif = job->opt.vmap_x = job->opt.vmap_y = NULL;
    if (!rc)
        rc = text ? hdd_sweep_actuator_create_text(file, text, sets, nsets, &job->act, err)
                  : hdd_sweep_actuator_create(file, sets, nsets, &job->act, err);
    if (!rc) rc = hdd_sweep_actuator_params(job->act, NULL, 0, &job->p, &job->o, err);
    /* every grid is checked before anything runs, whether its part is asked for or not */
    for (int i = 0; !rc && i < STJ_NSPECS; i++) {
        hdd_sweep_plan *pl = NULL;
        rc = stj_make_plan(hdd_error_allocator(err), (const char *const *)&job->spec[i], 1, &pl, err);
        if (!rc) job->npts[i] = hdd_sweep_plan_npoints(pl);
        hdd_sweep_plan_free(pl);
    }
    if (rc) {
        hdd_stability_job_free(job);
        return rc;
    }
    *out = job;
    return HDD_OK;
}

int hdd_stability_job_create(const char *file, const char *const *sets, size_t nsets, const hdd_stability_job_opts *o,
                             hdd_stability_job **out, hdd_error *err)
{
    return job_create(file, NULL, sets, nsets, o, out, err);
}

int hdd_stability_job_create_text(const char *name, const char *text, const char *const *sets, size_t nsets,
                                  const hdd_stability_job_opts *o, hdd_stability_job **out, hdd_error *err)
{
    return job_create(text ? (name ? name : "<text>") : NULL, text, sets, nsets, o, out, err);
}

/* the scenario's nondimensional parameters, last in summary.json */
static void params_json(const hdd_stability_job *job)
{
    json_object_set_new(job->sum, "R", json_real(job->p.nd.R));
    json_object_set_new(job->sum, "Omega1", json_real(job->p.nd.Omega1));
    json_object_set_new(job->sum, "zeta", json_real(job->p.nd.zeta));
    json_object_set_new(job->sum, "Omega2", json_real(job->p.nd.Omega2));
    json_object_set_new(job->sum, "eta2", json_real(job->p.nd.eta2));
    json_object_set_new(job->sum, "rpm", json_real(job->p.dim.rpm));
}

/* the points of the parts asked for (the orbit as one) */
static size_t run_points(const hdd_stability_job *job)
{
    unsigned parts = job->opt.parts;
    const size_t *n = job->npts;
    return (parts & HDD_STABILITY_MAP ? n[STJ_MAP_X] * n[STJ_MAP_Y] : 0) + (parts & HDD_STABILITY_ORBIT ? 1 : 0) +
           (parts & HDD_STABILITY_BIFURCATION ? n[STJ_BIF] : 0) +
           (parts & HDD_STABILITY_VTYPE ? n[STJ_VMAP_X] * n[STJ_VMAP_Y] : 0);
}

/* a part finished: its points join the finished ones, and the callback hears of it (throttled) */
static int part_done(hdd_stability_job *job, size_t points, hdd_error *err)
{
    job->pdone += points;
    stj_progress(job, 0, 0);
    return job->cancel && *job->cancel ? hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted; nothing written")
                                       : HDD_OK;
}

int hdd_stability_job_run(hdd_stability_job *job, const volatile hdd_cancel_flag *cancel, hdd_sweep_progress_fn progress,
                          void *progress_ud, hdd_error *err)
{
    clear_results(job);
    if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted; nothing written");
    if (!(job->sum = json_object())) return hdd_error_nomem(err);
    job->cancel = cancel;
    job->progress = progress;
    job->progress_ud = progress_ud;
    job->pdone = 0;
    job->ptotal = run_points(job);
    stj_progress(job, 0, 1);
    unsigned parts = job->opt.parts;
    const size_t *n = job->npts;
    /* modes of both regimes, always: they are cheap and every other part refers to them */
    int rc = stj_modes_run(job, err);
    if (!rc && (parts & HDD_STABILITY_MAP)) rc = stj_map_run(job, err);
    if (!rc && (parts & HDD_STABILITY_MAP)) rc = part_done(job, n[STJ_MAP_X] * n[STJ_MAP_Y], err);
    if (!rc && (parts & HDD_STABILITY_ORBIT)) rc = stj_orbit_run(job, err);
    if (!rc && (parts & HDD_STABILITY_ORBIT)) rc = part_done(job, 1, err);
    if (!rc && (parts & HDD_STABILITY_BIFURCATION)) rc = stj_bif_run(job, err);
    if (!rc && (parts & HDD_STABILITY_BIFURCATION)) rc = part_done(job, n[STJ_BIF], err);
    if (!rc && (parts & HDD_STABILITY_VTYPE)) rc = stj_vtype_run(job, err);
    if (!rc && (parts & HDD_STABILITY_VTYPE)) rc = part_done(job, n[STJ_VMAP_X] * n[STJ_VMAP_Y], err);
    if (!rc) params_json(job);
    if (!rc) stj_progress(job, 0, 1);
    job->cancel = NULL;
    job->progress = NULL;
    job->complete = rc == HDD_OK;
    return rc;
}

static int write_json(FILE *f, json_t *o, hdd_error *err)
{
    if (hdd_json_dumpf(o, f) != 0) return hdd_error_set(err, HDD_EIO, NULL, 0, "summary.json: write error");
    fputc('\n', f);
    return HDD_OK;
}

int hdd_stability_job_write(const hdd_stability_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->complete) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "stability: write needs a finished run");
    unsigned parts = job->opt.parts;
    int rc = stj_modes_write(job, os, err);
    if (!rc && (parts & HDD_STABILITY_MAP)) rc = stj_map_write(job, os, err);
    if (!rc && (parts & HDD_STABILITY_BIFURCATION)) rc = stj_bif_write(job, os, err);
    if (!rc && (parts & HDD_STABILITY_VTYPE)) rc = stj_vtype_write(job, os, err);
    FILE *f;
    if (!rc) rc = hdd_outset_fopen(os, "summary.json", &f, err);
    if (!rc) rc = write_json(f, job->sum, err);
    return rc;
}

void hdd_stability_job_print(const hdd_stability_job *job, FILE *f)
{
    const hdd_stability_mode *mc = job->mc, *mf = job->mf;
    const double lz = hdd_stability_least_damping(mc), lf = hdd_stability_least_damping(mf);
    const double tol = HDD_ACTUATOR_NEUTRAL_DAMPING; /* within it: undamped, neutral */
    fprintf(f, "contact regime: %.1f Hz (damping ratio %.4f), %.1f Hz (%.4f); least damping ratio %.4f%s\n",
            mc[0].freq_hz, mc[0].damping_ratio, mc[2].freq_hz, mc[2].damping_ratio, lz,
            lz < -tol         ? " UNSTABLE"
            : fabs(lz) <= tol ? " (undamped: neutral)"
                              : "");
    fprintf(f,
            "free flight:    %.1f Hz (damping ratio %.4f) and a neutral rigid drift mode; least damping ratio "
            "%.4f%s\n",
            mf[0].freq_hz, mf[0].damping_ratio, lf,
            lf < -tol         ? " UNSTABLE"
            : fabs(lf) <= tol ? " (undamped: neutral)"
                              : "");
    if (job->orbit == 1)
        fprintf(f, "periodic orbit: %zu revolution(s), max |Floquet multiplier| %.6f: %s\n", job->fr.period_rev,
                hypot(job->fr.mult_re[0], job->fr.mult_im[0]), job->fr.stable ? "stable" : "unstable");
    else if (job->orbit == 0)
        fprintf(f, "periodic orbit: none found: %s (orbit_error in summary.json)\n",
                json_is_false(json_object_get(job->sum, "stable")) ? "the motion grows without bound, unstable"
                                                                   : "stability unknown");
}

const hdd_stability_mode *hdd_stability_job_modes(const hdd_stability_job *job, int side)
{
    return side ? job->mc : job->mf;
}
const hdd_sweep_plan *hdd_stability_job_map(const hdd_stability_job *job, const double **least)
{
    *least = job->complete ? job->least : NULL;
    return job->complete ? job->map_plan : NULL;
}
const hdd_sweep_plan *hdd_stability_job_bifurcation(const hdd_stability_job *job, size_t *nsamples, const double **Yp,
                                                    const double **Eh, const int **status)
{
    int have = job->complete && job->bif_plan;
    *nsamples = have ? job->opt.bif_samples : 0;
    *Yp = have ? job->Yp : NULL;
    *Eh = have ? job->Eh : NULL;
    *status = have ? job->bif_status : NULL;
    return have ? job->bif_plan : NULL;
}
const hdd_sweep_plan *hdd_stability_job_vibration_map(const hdd_stability_job *job, const double **type,
                                                      const hdd_sweep_results **res, const hdd_sweep_model **model)
{
    int have = job->complete && job->vt_plan;
    *type = have ? job->vt_type : NULL;
    *res = have ? job->vt_res : NULL;
    *model = hdd_sweep_actuator_model(job->act);
    return have ? job->vt_plan : NULL;
}
const hdd_floquet_result *hdd_stability_job_orbit(const hdd_stability_job *job)
{
    return job->orbit == 1 ? &job->fr : NULL;
}
int hdd_stability_job_orbit_failed(const hdd_stability_job *job)
{
    return job->orbit == 0;
}
size_t hdd_stability_job_notes(const hdd_stability_job *job, const char *const **notes)
{
    *notes = (const char *const *)job->notes;
    return job->nnotes;
}
size_t hdd_stability_job_warnings(const hdd_stability_job *job, const char *const **w)
{
    return hdd_sweep_actuator_warnings(job->act, w);
}
