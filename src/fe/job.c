/* job.c: the `hddyn modal` command as a library job (fe_job.h): its options checked once,
 * here, with messages that name the option; the deck read; the modal analysis (modal.c) and the
 * FRF synthesis (frf_synth.c) run with a cancel flag; the output set written (write_results.c,
 * frf_synth.c) and the table of modes printed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/fe.h" /* before fe_frf.h's <complex.h>: its macro I is a field name of fe.h */
#include "hddyn/fe_frf.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_job.h"
#include "hddyn/fe_write.h"

#include "fe/fe_internal.h"

/* The deck reader's notes, one more when some were dropped, and the run's: plots fewer than asked. */
#define NOTES_MAX (HDD_FE_INP_NOTES_MAX + 2)

struct hdd_modal_job {
    hdd_allocator alloc; /* create's: the job and everything it holds, the results of a run too */
    char *deck;
    hdd_fe_options opt;
    hdd_fe_write_opts wo;
    hdd_fe_model *m;
    hdd_fe_modes *r; /* result */
    hdd_fe_inp_notes inp_notes;
    const char *notes[NOTES_MAX];
    size_t nnotes;
    char dropped_note[64], plots_note[128], limit[512];
    int frf;
    hdd_fe_frf_options fo;
    hdd_dof *in, *out;
    double zeta[HDD_MODAL_JOB_ZETA_MAX];
    hdd_frf_set *set; /* result with --frf */
};

void hdd_modal_job_opts_default(hdd_modal_job_opts *o)
{
    memset(o, 0, sizeof *o);
}

void hdd_modal_job_free(hdd_modal_job *job)
{
    if (!job) return;
    hdd_fe_modes_free(job->r);
    hdd_fe_model_free(job->m);
    hdd_fe_inp_notes_free(&job->inp_notes);
    hdd_frf_set_free(job->set);
    hdd_allocator a = job->alloc; /* job itself is freed through it last */
    hdd_mem_free(&a, job->in);
    hdd_mem_free(&a, job->out);
    hdd_mem_free(&a, job->deck);
    hdd_mem_free(&a, job);
}

/* An integer option in [lo, hi]. */
static int parse_count(const char *opt, const char *v, unsigned long long lo, unsigned long long hi,
                       unsigned long long *out, hdd_error *err)
{
    unsigned long long x;
    if (hdd_parse_unsigned(v, hi, &x) || x < lo)
        return hdd_error_set(err, HDD_EUSAGE, opt, 0, "%s wants an integer in [%llu, %llu], got '%s'", opt, lo, hi, v);
    *out = x;
    return HDD_OK;
}

/* A library parser's error, named by the option it parsed (its message says what is wrong). */
static int named(int rc, const char *opt, hdd_error *err)
{
    if (rc && err && !err->file[0]) snprintf(err->file, sizeof err->file, "%s", opt);
    return rc;
}

/* --damping Z1,Z2,...: up to HDD_MODAL_JOB_ZETA_MAX ratios in [0, 1). */
static int parse_damping(hdd_modal_job *job, const char *w, hdd_error *err)
{
    char buf[4096];
    size_t n = 0;
    int ok = strlen(w) < sizeof buf;
    if (ok) snprintf(buf, sizeof buf, "%s", w);
    for (char *s = buf, *e; ok && s; s = e) {
        e = strchr(s, ',');
        if (e) *e++ = '\0';
        double z;
        if (n == HDD_MODAL_JOB_ZETA_MAX || hdd_parse_real(s, &z) || !(z >= 0 && z < 1))
            ok = 0;
        else
            job->zeta[n++] = z;
    }
    if (!ok)
        return hdd_error_set(err, HDD_EUSAGE, "--damping", 0, "--damping wants up to %d ratios in [0, 1), got '%s'",
                             HDD_MODAL_JOB_ZETA_MAX, w);
    job->fo.zeta = job->zeta;
    job->fo.nzeta = n;
    return HDD_OK;
}

/* --frf-band LO:HI in Hz, 0 <= LO < HI. */
static int parse_band(hdd_modal_job *job, const char *w, hdd_error *err)
{
    char lo[64], hi[64];
    const char *c = strchr(w, ':');
    if (!c || (size_t)(c - w) >= sizeof lo || strlen(c + 1) >= sizeof hi) c = NULL;
    if (c) {
        memcpy(lo, w, (size_t)(c - w));
        lo[c - w] = '\0';
        snprintf(hi, sizeof hi, "%s", c + 1);
    }
    hdd_fe_frf_options *fo = &job->fo;
    if (!c || hdd_parse_real(lo, &fo->fmin_hz) || hdd_parse_real(hi, &fo->fmax_hz) || !(fo->fmin_hz >= 0) ||
        !(fo->fmax_hz > fo->fmin_hz))
        return hdd_error_set(err, HDD_EUSAGE, "--frf-band", 0,
                             "--frf-band wants LO:HI in Hz with 0 <= LO < HI, got '%s'", w);
    return HDD_OK;
}

/* The --frf options. */
static int frf_options(hdd_modal_job *job, const hdd_modal_job_opts *o, hdd_error *err)
{
    hdd_fe_frf_options_default(&job->fo);
    if (!o->frf) {
        const struct {
            const char *name, *value;
        } dep[] = {{"--frf-out", o->frf_out},
                   {"--damping", o->damping},
                   {"--frf-band", o->frf_band},
                   {"--frf-lines", o->frf_lines}};
        for (size_t i = 0; i < sizeof dep / sizeof dep[0]; i++)
            if (dep[i].value)
                return hdd_error_set(err, HDD_EUSAGE, dep[i].name, 0, "%s needs --frf IN (the force DOFs)",
                                     dep[i].name);
        return HDD_OK;
    }
    job->frf = 1;
    int rc = named(hdd_fe_frf_dofs_parse(o->frf, &job->in, &job->fo.nin, err), "--frf", err);
    if (!rc)
        rc = named(hdd_fe_frf_dofs_parse(o->frf_out ? o->frf_out : o->frf, &job->out, &job->fo.nout, err), "--frf-out",
                   err);
    if (rc) return rc;
    job->fo.in = job->in;
    job->fo.out = job->out;
    if (o->damping && (rc = parse_damping(job, o->damping, err))) return rc;
    if (o->frf_band && (rc = parse_band(job, o->frf_band, err))) return rc;
    unsigned long long n = 0;
    if (o->frf_lines) {
        if ((rc = parse_count("--frf-lines", o->frf_lines, 1, 10000000, &n, err))) return rc;
        job->fo.nlines = (size_t)n;
    }
    return HDD_OK;
}

/* The options of the modal analysis and its files. */
static int modal_options(hdd_modal_job *job, const hdd_modal_job_opts *o, hdd_error *err)
{
    hdd_fe_options_default(&job->opt);
    hdd_fe_write_opts_default(&job->wo);
    job->wo.deck = job->deck;
    unsigned long long n = 0;
    int rc;
    if (o->modes) {
        if ((rc = parse_count("--modes", o->modes, 1, 100000, &n, err))) return rc;
        job->opt.nmodes = (int)n;
    }
    if (o->plots) {
        if ((rc = parse_count("--plots", o->plots, 0, 1000, &n, err))) return rc;
        job->wo.nplots = (size_t)n;
    }
    if (o->maxiter) {
        if ((rc = parse_count("--maxiter", o->maxiter, 1, 1000000, &n, err))) return rc;
        job->opt.maxiter = (int)n;
    }
    if (o->dofs && (rc = named(hdd_fe_dofs_parse(o->dofs, &job->opt.dof_mask, err), "--dofs", err))) return rc;
    job->wo.dof_mask = job->opt.dof_mask;
    if (o->units && (rc = named(hdd_fe_units_parse(o->units, &job->wo.units, err), "--units", err))) return rc;
    if (o->solver) {
        if (strcmp(o->solver, "auto") == 0)
            job->opt.solver = HDD_FE_SOLVER_AUTO;
        else if (strcmp(o->solver, "dense") == 0)
            job->opt.solver = HDD_FE_SOLVER_DENSE;
        else if (strcmp(o->solver, "sparse") == 0)
            job->opt.solver = HDD_FE_SOLVER_SPARSE;
        else
            return hdd_error_set(err, HDD_EUSAGE, "--solver", 0, "--solver wants auto, dense or sparse, got '%s'",
                                 o->solver);
    }
    return HDD_OK;
}

int hdd_modal_job_create(const char *deck, const hdd_modal_job_opts *o, hdd_modal_job **out, hdd_error *err)
{
    *out = NULL;
    hdd_modal_job_opts none;
    if (!o) {
        hdd_modal_job_opts_default(&none);
        o = &none;
    }
    if (!deck) return hdd_error_set(err, HDD_EUSAGE, NULL, 0, "no deck given");
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_modal_job *job = hdd_mem_calloc(a, 1, sizeof *job);
    if (job) job->alloc = *a;
    if (!job || !(job->deck = hdd_mem_strdup(a, deck))) {
        hdd_mem_free(a, job);
        return hdd_error_nomem(err);
    }
    int rc = frf_options(job, o, err);
    if (!rc) rc = modal_options(job, o, err);
    if (!rc && (rc = hdd_fe_inp_read(job->deck, &job->m, &job->inp_notes, err)) && err && !err->file[0])
        snprintf(err->file, sizeof err->file, "%s", job->deck); /* a fault of the whole deck */
    if (rc) {
        hdd_modal_job_free(job);
        return rc;
    }
    for (size_t i = 0; i < job->inp_notes.n; i++)
        job->notes[job->nnotes++] = job->inp_notes.text[i];
    if (job->inp_notes.dropped) {
        snprintf(job->dropped_note, sizeof job->dropped_note, "%zu more notes not shown", job->inp_notes.dropped);
        job->notes[job->nnotes++] = job->dropped_note;
    }
    *out = job;
    return HDD_OK;
}

size_t hdd_modal_job_notes(const hdd_modal_job *job, const char *const **notes)
{
    *notes = job->notes;
    return job->nnotes;
}

static int interrupted(const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    return cancel && *cancel ? hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted") : HDD_OK;
}

int hdd_modal_job_run(hdd_modal_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    hdd_fe_modes_free(job->r);
    hdd_frf_set_free(job->set);
    job->r = NULL;
    job->set = NULL;
    job->limit[0] = '\0';
    job->opt.cancel = cancel;
    /* the steps, with the flag polled before each (and by the sparse eigensolver inside hdd_fe_modal) */
    int rc = interrupted(cancel, err);
    if (!rc && (rc = hdd_fe_modal_into(job->m, &job->opt, &job->alloc, &job->r, err)) && err && !err->file[0])
        snprintf(err->file, sizeof err->file, "%s", job->deck); /* a fault of the whole deck */
    if (!rc) rc = interrupted(cancel, err);
    if (!rc && job->frf && (rc = hdd_fe_frf_synthesise_into(job->m, job->r, &job->fo, &job->alloc, &job->set, err)) &&
        err && !err->file[0])
        snprintf(err->file, sizeof err->file, "%s", job->deck);
    if (!rc) rc = interrupted(cancel, err);
    if (rc) {
        hdd_fe_modes_free(job->r);
        hdd_frf_set_free(job->set);
        job->r = NULL;
        job->set = NULL;
        return rc;
    }
    const hdd_fe_modes *r = job->r;
    /* no silent clamp: fewer plots or modes than asked is said (a note; the limit sentence) */
    job->nnotes = job->inp_notes.n + (job->inp_notes.dropped ? 1 : 0);
    if (job->wo.nplots > r->nmodes && job->wo.nplots > 0) {
        snprintf(job->plots_note, sizeof job->plots_note, "%zu plots asked, %zu written (one per mode found)",
                 job->wo.nplots, r->nmodes);
        job->notes[job->nnotes++] = job->plots_note;
    }
    if (hdd_fe_modes_limited(r))
        snprintf(job->limit, sizeof job->limit,
                 "%zu modes requested, but the model has only %zu finite modes (%zu free DOFs, %zu of them with "
                 "mass): %zu computed",
                 r->nmodes_requested, r->nmodes_finite, r->ndof_free, r->nmodes_finite, r->nmodes);
    return HDD_OK;
}

int hdd_modal_job_write(const hdd_modal_job *job, hdd_outset *os, hdd_error *err)
{
    if (!job->r) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "modal job: nothing to write before a run");
    int rc = hdd_fe_write_results(os, job->m, job->r, &job->wo, err);
    return !rc && job->set ? hdd_fe_frf_write(os, job->set, err) : rc;
}

const char *hdd_modal_job_limit(const hdd_modal_job *job)
{
    return job->limit[0] ? job->limit : NULL;
}

const hdd_fe_model *hdd_modal_job_model(const hdd_modal_job *job)
{
    return job->m;
}

const hdd_fe_modes *hdd_modal_job_modes(const hdd_modal_job *job)
{
    return job->r;
}

const hdd_frf_set *hdd_modal_job_frf(const hdd_modal_job *job)
{
    return job->set;
}

void hdd_modal_job_print(const hdd_modal_job *job, FILE *f)
{
    const hdd_fe_model *m = job->m;
    const hdd_fe_modes *r = job->r;
    if (!r) return;
    const hdd_fe_unit_labels *u = hdd_fe_units_labels(job->wo.units);
    /* a named system labels each value; the default says "consistent units" once */
    const char *sp = u->length[0] ? " " : "";
    fprintf(f, "hddyn modal: %s: %zu nodes, %zu elements, %zu free DOFs; %s\n", job->deck, m->nnodes, m->nelems,
            r->ndof_free, r->solver);
    fprintf(f, "  total mass %.6g%s%s, centre of mass (%.6g, %.6g, %.6g)%s%s%s\n", r->total_mass, sp, u->mass,
            r->com[0], r->com[1], r->com[2], sp, u->length,
            u->length[0] ? "" : " (consistent units: the deck's own; --units names them)");
    fprintf(f, "  inertia about (%.6g, %.6g, %.6g)%s%s: Ixx %.6g, Iyy %.6g, Izz %.6g%s%s\n", r->ref[0], r->ref[1],
            r->ref[2], sp, u->length, r->inertia[0], r->inertia[4], r->inertia[8], sp, u->inertia);
    fprintf(f, "  %4s %14s  %s\n", "mode", "freq_hz", "effective mass fraction ux uy uz rx ry rz");
    for (size_t k = 0; k < r->nmodes; k++) {
        fprintf(f, "  %4zu %14.6g ", k + 1, r->freq_hz[k]);
        for (int d = 0; d < 6; d++) {
            double t = r->eff_total[d];
            if (t > 0)
                fprintf(f, " %5.3f", r->eff_mass[6 * k + (size_t)d] / t);
            else
                fprintf(f, " %5s", "-");
        }
        fprintf(f, "%s\n", r->rigid && r->rigid[k] ? "  rigid" : "");
    }
    const hdd_frf_set *s = job->set;
    if (s)
        fprintf(f,
                "  FRFs: %zu responses x %zu references on %zu lines %.6g-%.6g Hz (receptance, m/N for an SI deck)\n",
                s->nresp, s->nref, s->nf, s->freq_hz[0], s->freq_hz[s->nf - 1]);
}
