/* job.c: the `hddyn servo` analysis as a library job: the scenario (keys.c) becomes the
 * plant's modal table and family, the controller chain, the disturbances and the timing, with
 * every error at the key's file:line; run simulates every selected case of the family (and
 * each disturbance alone, for the contributions), checks the closed loop's poles first and
 * evaluates the budget. Writing is in write.c. */
#include <errno.h>
#include <omp.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/servo_loop.h"
#include "servo_internal.h"

/* Frees what a run made (the job is as created again: no result to write). */
static void drop_results(hdd_servo_job *job)
{
    const hdd_allocator *a = &job->alloc;
    for (size_t i = 0; job->res && i < job->ncases; i++) {
        hdd_servo_loop_free(job->res[i].loop);
        hdd_servo_loop_free(job->res[i].loop_free);
    }
    hdd_mem_free(a, job->res);
    hdd_servo_dseq_free(job->seq);
    HDD_MEM_FREE_ALL(a, job->pes, job->u, job->y, job->rpe);
    job->res = NULL;
    job->seq = NULL;
    job->pes = job->u = job->y = job->rpe = NULL;
    job->pes_view = (hdd_servo_pes_view){0};
    job->ncases = 0;
}

void hdd_servo_job_free(hdd_servo_job *job)
{
    if (!job) return;
    hdd_servo_modal_clear(&job->plant.modal);
    hdd_servo_controller_clear(&job->ctrl);
    hdd_servo_dist_clear(&job->dist);
    drop_results(job);
    const hdd_allocator a = job->alloc;
    hdd_mem_free(&a, job);
}

static double *dup_list(const hdd_allocator *a, const double *v, size_t n, double scale)
{
    double *d = hdd_mem_malloc(a, (n ? n : 1) * sizeof(double));
    if (d)
        for (size_t i = 0; i < n; i++) d[i] = v[i] * scale;
    return d;
}

static size_t list_len(const hdd_scenario *sc, const char *sec, const char *key)
{
    const double *v;
    size_t n = 0;
    if (hdd_scenario_source(sc, sec, key) == HDD_SRC_NONE) return 0;
    hdd_scenario_list(sc, sec, key, &v, &n);
    return n;
}

static const double *list_of(const hdd_scenario *sc, const char *sec, const char *key)
{
    const double *v = NULL;
    size_t n;
    hdd_scenario_list(sc, sec, key, &v, &n);
    return v;
}

/* A perturbation table: a multiple of nmodes values; rows = len / nmodes. */
static int perturb_table(const hdd_scenario *sc, const hdd_allocator *a, const char *key, size_t nmodes, double **out,
                         size_t *rows, hdd_error *err)
{
    size_t n = list_len(sc, "plant", key);
    const double *v = list_of(sc, "plant", key);
    if (n == 1 && v[0] == 0) { /* the default: no perturbation */
        *rows = 1;
        *out = hdd_mem_calloc(a, nmodes, sizeof(double));
        return *out ? HDD_OK : hdd_error_nomem(err);
    }
    if (n == 0 || n % nmodes)
        return hdd_scenario_fail(sc, "plant", key, err,
                                 "has %zu values: give whole rows of %zu values (one per mode), row after row", n,
                                 nmodes);
    *rows = n / nmodes;
    *out = dup_list(a, v, n, 0.01);
    return *out ? HDD_OK : hdd_error_nomem(err);
}

/* the delay's whole periods must fit the history the loop keeps (every plant kind) */
static int check_delay(const hdd_scenario *sc, const hdd_servo_job *job, hdd_error *err)
{
    const double tu = hdd_servo_ts(&job->timing) / job->timing.multirate, delay = job->plant.modal.delay_s;
    if (delay > (HDD_SERVO_MAX_DELAY_PERIODS + 1) * tu * (1 - 1e-12))
        return hdd_scenario_fail(sc, "plant", "delay_s", err,
                                 "%g s is %.3g input periods of Tu = %g s; the %s plant represents at most %d "
                                 "whole periods plus a fraction",
                                 delay, delay / tu, tu, job->plant.ops->name, HDD_SERVO_MAX_DELAY_PERIODS);
    return HDD_OK;
}

static int build_plant(const hdd_scenario *sc, hdd_servo_job *job, hdd_error *err)
{
    /* the arm on the pivot with clearance (servo_pivot.h, src/servo/pivot_ops.c) */
    if (strcmp(hdd_scenario_text(sc, "plant", "kind"), "pivot") == 0) {
        int rc = hdd_servo_pivot_build_plant(sc, &job->plant, &job->pivot, err);
        return rc ? rc : check_delay(sc, job, err);
    }
    static const char *cols[3] = {"freq_hz", "zeta", "gain"};
    size_t n[3];
    int given = 0;
    for (int k = 0; k < 3; k++) {
        n[k] = list_len(sc, "plant", cols[k]);
        if (n[k]) given++;
    }
    if (given == 0)
        return hdd_scenario_fail(sc, "plant", "freq_hz", err,
                                 "the modal table is missing: give plant.freq_hz, plant.zeta and plant.gain (one "
                                 "value per mode each)");
    for (int k = 0; k < 3; k++) {
        if (n[k]) continue;
        int other = n[0] ? 0 : (n[1] ? 1 : 2);
        return hdd_scenario_fail(sc, "plant", cols[other], err,
                                 "the modal table has no column %s: plant.%s is required beside plant.%s", cols[k],
                                 cols[k], cols[other]);
    }
    for (int k = 1; k < 3; k++)
        if (n[k] != n[0])
            return hdd_scenario_fail(sc, "plant", cols[k], err,
                                     "the modal table's columns differ in length: %zu values, plant.freq_hz has %zu",
                                     n[k], n[0]);
    size_t nm = n[0];
    if (nm > HDD_SERVO_MAX_MODES)
        return hdd_scenario_fail(sc, "plant", "freq_hz", err, "%zu modes; at most %d", nm, HDD_SERVO_MAX_MODES);
    hdd_servo_modal *m = &job->plant.modal;
    m->alloc = job->alloc;
    m->nmodes = nm;
    m->modes = hdd_mem_calloc(&m->alloc, nm, sizeof *m->modes);
    if (!m->modes) return hdd_error_nomem(err);
    const double *f = list_of(sc, "plant", "freq_hz"), *z = list_of(sc, "plant", "zeta"),
                 *g = list_of(sc, "plant", "gain");
    for (size_t i = 0; i < nm; i++) {
        m->modes[i].freq_hz = f[i];
        m->modes[i].zeta = z[i];
        m->modes[i].gain = g[i];
        if (f[i] > 0 && z[i] <= 0)
            return hdd_scenario_fail(sc, "plant", "zeta", err,
                                     "mode %zu at %g Hz has damping %g: a resonance needs zeta > 0", i + 1, f[i], z[i]);
    }
    m->kp = hdd_scenario_real(sc, "plant", "kp");
    m->delay_s = hdd_scenario_real(sc, "plant", "delay_s");
    int rc;
    if ((rc = perturb_table(sc, &m->alloc, "dF_pct", nm, &m->dF, &m->nf, err)) ||
        (rc = perturb_table(sc, &m->alloc, "dZ_pct", nm, &m->dZ, &m->nz, err)) ||
        (rc = perturb_table(sc, &m->alloc, "dG_pct", nm, &m->dG, &m->ng, err)))
        return rc;
    m->ngains = list_len(sc, "plant", "loopgain");
    m->loopgain = dup_list(&m->alloc, list_of(sc, "plant", "loopgain"), m->ngains, 1.0);
    if (!m->loopgain) return hdd_error_nomem(err);
    job->plant.ops = &hdd_servo_modal_ops;
    job->plant.kind_data = NULL;
    job->plant.linear = 1;
    hdd_error e2;
    hdd_error_init(&e2, hdd_error_allocator(err));
    if (hdd_servo_modal_validate(m, &e2))
        return hdd_scenario_fail(sc, "plant", "dF_pct", err, "%s", e2.msg);
    return check_delay(sc, job, err);
}

static int given_key(const hdd_scenario *sc, const char *sec, const char *key)
{
    const hdd_key_source s = hdd_scenario_source(sc, sec, key);
    return s == HDD_SRC_FILE || s == HDD_SRC_SET;
}

static hdd_servo_rate block_rate(const hdd_scenario *sc, const char *sec, int *on)
{
    const char *r = hdd_scenario_text(sc, sec, "rate");
    *on = strcmp(r, "off") != 0;
    return strcmp(r, "fast") == 0 ? HDD_SERVO_FAST : HDD_SERVO_SLOW;
}

/* the period of a block's rate */
static double rate_period(const hdd_servo_job *job, hdd_servo_rate r)
{
    double ts = hdd_servo_ts(&job->timing);
    return r == HDD_SERVO_FAST ? ts / job->timing.multirate : ts;
}

/* Adds a designed block; a design error becomes a file:line error at `key`. */
static int add_designed(const hdd_scenario *sc, hdd_servo_job *job, const char *sec, const char *key, const char *name,
                        hdd_servo_rate rate, int rc_design, const hdd_error *de, const double *num, size_t nb,
                        const double *den, size_t na, hdd_error *err)
{
    if (rc_design) return hdd_scenario_fail(sc, sec, key, err, "%s", de->msg);
    hdd_error e2; /* the job's allocator: the first block sets the chain's (servo.h) */
    hdd_error_init(&e2, &job->alloc);
    int rc = hdd_servo_controller_add_tf(&job->ctrl, name, rate, num, nb, den, na, &e2);
    if (rc == HDD_ENOMEM) return hdd_error_nomem(err);
    if (rc) return hdd_scenario_fail(sc, sec, key, err, "%s", e2.msg);
    return HDD_OK;
}

static int build_controller(const hdd_scenario *sc, hdd_servo_job *job, hdd_error *err)
{
    job->ctrl.multirate = job->timing.multirate;
    int on, rc;
    hdd_servo_rate r;
    hdd_error de;
    double num[3], den[3];

    r = block_rate(sc, "pid", &on);
    if (on) {
        hdd_error_init(&de, hdd_error_allocator(err));
        rc = hdd_servo_design_pid(hdd_scenario_real(sc, "pid", "kp"), hdd_scenario_real(sc, "pid", "ki"),
                                  hdd_scenario_real(sc, "pid", "kd"), hdd_scenario_real(sc, "pid", "fd_hz"),
                                  rate_period(job, r), num, den, &de);
        if ((rc = add_designed(sc, job, "pid", "fd_hz", "pid", r, rc, &de, num, 3, den, 3, err))) return rc;
    }
    r = block_rate(sc, "pd", &on);
    if (on) {
        hdd_servo_design_pd(hdd_scenario_real(sc, "pd", "k1"), hdd_scenario_real(sc, "pd", "k2"), rate_period(job, r),
                            num, den);
        if ((rc = add_designed(sc, job, "pd", "k1", "pd", r, 0, NULL, num, 2, den, 2, err))) return rc;
    }
    r = block_rate(sc, "leadlag", &on);
    if (on) {
        hdd_error_init(&de, hdd_error_allocator(err));
        rc = hdd_servo_design_leadlag(hdd_scenario_real(sc, "leadlag", "k"), hdd_scenario_real(sc, "leadlag", "fz_hz"),
                                      hdd_scenario_real(sc, "leadlag", "fp_hz"), rate_period(job, r), num, den, &de);
        if ((rc = add_designed(sc, job, "leadlag", "fp_hz", "leadlag", r, rc, &de, num, 2, den, 2, err))) return rc;
    }
    for (int k = 1; k <= 8; k++) {
        char sec[8];
        snprintf(sec, sizeof sec, "tf%d", k);
        r = block_rate(sc, sec, &on);
        if (!on) continue;
        size_t nb = list_len(sc, sec, "num"), na = list_len(sc, sec, "den");
        if (given_key(sc, sec, "csv")) {
            if (nb || na)
                return hdd_scenario_fail(sc, sec, "csv", err, "give [%s] csv or num and den, not both", sec);
            char path[4096];
            if (hdd_scenario_path(sc, sec, "csv", path, sizeof path))
                return hdd_scenario_fail(sc, sec, "csv", err, "path too long");
            double *cn, *cd;
            if ((rc = hdd_servo_read_tf_csv(path, &cn, &nb, &cd, &na, err))) return rc;
            rc = add_designed(sc, job, sec, "csv", sec, r, 0, NULL, cn, nb, cd, na, err);
            hdd_mem_free(hdd_error_allocator(err), cn);
            hdd_mem_free(hdd_error_allocator(err), cd);
            if (rc) return rc;
            continue;
        }
        if (!nb) return hdd_scenario_fail(sc, sec, "rate", err, "[%s] is switched on but has no num (or csv)", sec);
        if (!na) return hdd_scenario_fail(sc, sec, "num", err, "[%s] has a num but no den", sec);
        if ((rc = add_designed(sc, job, sec, "den", sec, r, 0, NULL, list_of(sc, sec, "num"), nb,
                               list_of(sc, sec, "den"), na, err)))
            return rc;
    }
    for (int k = 1; k <= 4; k++) {
        char sec[8];
        snprintf(sec, sizeof sec, "ss%d", k);
        r = block_rate(sc, sec, &on);
        if (!on) continue;
        size_t n = list_len(sc, sec, "B");
        if (given_key(sc, sec, "csv")) {
            if (n || list_len(sc, sec, "A") || list_len(sc, sec, "C") || given_key(sc, sec, "D"))
                return hdd_scenario_fail(sc, sec, "csv", err, "give [%s] csv or A, B, C, D, not both", sec);
            char path[4096];
            if (hdd_scenario_path(sc, sec, "csv", path, sizeof path))
                return hdd_scenario_fail(sc, sec, "csv", err, "path too long");
            double A[HDD_SERVO_MAX_ORDER * HDD_SERVO_MAX_ORDER], B[HDD_SERVO_MAX_ORDER], C[HDD_SERVO_MAX_ORDER], D = 0;
            if ((rc = hdd_servo_read_ss_csv(path, HDD_SERVO_MAX_ORDER, &n, A, B, C, &D, err))) return rc;
            hdd_error_init(&de, &job->alloc);
            rc = hdd_servo_controller_add_ss(&job->ctrl, sec, r, n, A, B, C, D, &de);
            if (rc == HDD_ENOMEM) return hdd_error_nomem(err);
            if (rc) return hdd_scenario_fail(sc, sec, "csv", err, "%s", de.msg);
            continue;
        }
        if (!n) return hdd_scenario_fail(sc, sec, "rate", err, "[%s] is switched on but has no B (or csv)", sec);
        if (list_len(sc, sec, "A") != n * n)
            return hdd_scenario_fail(sc, sec, "A", err, "has %zu values; B has %zu, so A needs %zu (row by row)",
                                     list_len(sc, sec, "A"), n, n * n);
        if (list_len(sc, sec, "C") != n)
            return hdd_scenario_fail(sc, sec, "C", err, "has %zu values; B has %zu", list_len(sc, sec, "C"), n);
        if (n > HDD_SERVO_MAX_ORDER)
            return hdd_scenario_fail(sc, sec, "B", err, "order %zu; at most %d", n, HDD_SERVO_MAX_ORDER);
        double A[HDD_SERVO_MAX_ORDER * HDD_SERVO_MAX_ORDER];
        const double *Ar = list_of(sc, sec, "A");
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++) A[i + j * n] = Ar[i * n + j];
        hdd_error_init(&de, &job->alloc);
        rc = hdd_servo_controller_add_ss(&job->ctrl, sec, r, n, A, list_of(sc, sec, "B"), list_of(sc, sec, "C"),
                                         hdd_scenario_real(sc, sec, "D"), &de);
        if (rc == HDD_ENOMEM) return hdd_error_nomem(err);
        if (rc) return hdd_scenario_fail(sc, sec, "A", err, "%s", de.msg);
    }
    r = block_rate(sc, "lowpass", &on);
    if (on) {
        hdd_error_init(&de, hdd_error_allocator(err));
        rc = hdd_servo_design_lowpass(hdd_scenario_real(sc, "lowpass", "freq_hz"),
                                      hdd_scenario_real(sc, "lowpass", "zeta"), rate_period(job, r), num, den, &de);
        if ((rc = add_designed(sc, job, "lowpass", "freq_hz", "lowpass", r, rc, &de, num, 3, den, 3, err))) return rc;
    }
    r = block_rate(sc, "notch", &on);
    if (on) {
        size_t nn = list_len(sc, "notch", "freq_hz"), nd = list_len(sc, "notch", "depth_db"),
               nw = list_len(sc, "notch", "width");
        if (!nn) return hdd_scenario_fail(sc, "notch", "rate", err, "notches are switched on but notch.freq_hz is empty");
        if (nd != 1 && nd != nn)
            return hdd_scenario_fail(sc, "notch", nd ? "depth_db" : "freq_hz", err,
                                     "notch.depth_db has %zu values for %zu notches (give one, or one per notch)", nd,
                                     nn);
        if (nw != 1 && nw != nn)
            return hdd_scenario_fail(sc, "notch", nw ? "width" : "freq_hz", err,
                                     "notch.width has %zu values for %zu notches (give one, or one per notch)", nw, nn);
        const double *f = list_of(sc, "notch", "freq_hz"), *d = list_of(sc, "notch", "depth_db"),
                     *w = list_of(sc, "notch", "width");
        for (size_t i = 0; i < nn; i++) {
            char name[32];
            snprintf(name, sizeof name, "notch%zu", i + 1);
            hdd_error_init(&de, hdd_error_allocator(err));
            rc = hdd_servo_design_notch(f[i], d[nd == 1 ? 0 : i], w[nw == 1 ? 0 : i], rate_period(job, r), num, den,
                                        &de);
            if ((rc = add_designed(sc, job, "notch", "freq_hz", name, r, rc, &de, num, 3, den, 3, err))) return rc;
        }
    }
    if (job->ctrl.nblocks == 0)
        return hdd_scenario_fail(sc, "pid", "rate", err,
                                 "no controller block is switched on (set rate = slow or fast in [pid], [pd], "
                                 "[leadlag], [tf1]..[tf8], [ss1]..[ss4], [lowpass] or [notch])");
    /* order and stability of each block, reported at the block's section */
    hdd_error_init(&de, hdd_error_allocator(err));
    rc = hdd_servo_controller_validate(&job->ctrl, 1, &de);
    if (rc == HDD_ELAPACK) return hdd_error_set(err, rc, NULL, 0, "%s", de.msg);
    if (rc) {
        const char *bad = NULL;
        for (size_t k = 0; k < job->ctrl.nblocks; k++)
            if (strstr(de.msg, job->ctrl.blocks[k].name)) bad = job->ctrl.blocks[k].name;
        char sec[sizeof job->ctrl.blocks[0].name] = "pid";
        if (bad) {
            snprintf(sec, sizeof sec, "%s", bad);
            if (strncmp(sec, "notch", 5) == 0) sec[5] = '\0';
        }
        return hdd_scenario_fail(sc, sec, "rate", err, "%s", de.msg);
    }
    return HDD_OK;
}

static int read_rro_csv(const hdd_scenario *sc, hdd_servo_job *job, hdd_error *err)
{
    char path[1024];
    if (hdd_scenario_path(sc, "rro", "sequence_csv", path, sizeof path))
        return hdd_scenario_fail(sc, "rro", "sequence_csv", err, "path too long");
    FILE *f = fopen(path, "r");
    if (!f) return hdd_scenario_fail(sc, "rro", "sequence_csv", err, "cannot open %s: %s", path, strerror(errno));
    size_t ns = job->timing.sectors, got = 0;
    job->dist.rro_seq = hdd_mem_calloc(&job->dist.alloc, ns, sizeof(double));
    if (!job->dist.rro_seq) {
        fclose(f);
        return hdd_error_nomem(err);
    }
    char line[512];
    long ln = 0;
    int rc = HDD_OK;
    while (fgets(line, sizeof line, f)) {
        ln++;
        if (ln == 1) continue; /* header */
        char *p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == '\n' || *p == '\r' || *p == '\0') continue;
        char *comma = strchr(p, ',');
        double sec, v;
        if (comma) *comma = '\0';
        char *end = comma ? comma + 1 : NULL;
        if (end) end[strcspn(end, "\r\n")] = '\0';
        if (!comma || hdd_parse_real(p, &sec) || hdd_parse_real(end, &v)) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "expected 'sector,value' with two numbers");
            break;
        }
        if (sec != floor(sec) || sec < 0 || sec >= (double)ns || sec != (double)got) {
            rc = hdd_error_set(err, HDD_EPARSE, path, ln, "sector %g out of order (expected %zu, sectors 0..%zu)", sec,
                               got, ns - 1);
            break;
        }
        job->dist.rro_seq[got++] = v;
    }
    fclose(f);
    if (rc) return rc;
    if (got != ns)
        return hdd_error_set(err, HDD_EPARSE, path, ln, "%zu sectors; servo.sectors is %zu", got, ns);
    return HDD_OK;
}

/* The unbalance whirl of the thesis spindle at a station, as one more RRO harmonic. */
static int add_whirl(const hdd_scenario *sc, hdd_servo_job *job, hdd_error *err)
{
    size_t st = (size_t)hdd_scenario_real(sc, "rro", "whirl_station");
    job->whirl_station = st;
    if (!st) return HDD_OK;
    hdd_scenario *ss = NULL;
    hdd_spindle_job *sj = NULL;
    hdd_rotor_plan *plan = NULL;
    hdd_rotor_work *work = NULL;
    double *buf = NULL;
    int rc = hdd_scenario_create(hdd_spindle_keys, hdd_spindle_nkeys, &ss, err);
    if (rc) return rc;
    char set[128];
    snprintf(set, sizeof set, "spindle.rpm=%.17g", job->timing.rpm);
    if ((rc = hdd_scenario_set(ss, set, err))) goto done;
    if ((rc = hdd_spindle_job_create(ss, &sj, err))) goto done;
    const hdd_rotor_model *rm = hdd_spindle_job_model(sj);
    size_t n = rm->n;
    if (st > n) {
        rc = hdd_scenario_fail(sc, "rro", "whirl_station", err, "station %zu: the thesis spindle has %zu stations", st,
                               n);
        goto done;
    }
    buf = hdd_mem_malloc(hdd_error_allocator(err), 8 * n * sizeof(double));
    if (!buf) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    double *me = buf, *ph = buf + n, *zw = buf + 2 * n, *x = buf + 4 * n;
    for (size_t i = 0; i < n; i++) {
        me[i] = hdd_scenario_real(sc, "rro", "whirl_me");
        ph[i] = 0;
        zw[i] = hdd_scenario_real(sc, "rro", "whirl_zeta");
        zw[n + i] = zw[i];
    }
    hdd_rotor_excitation ex = {me, ph, zw, zw + n, 0, 1, 0};
    if ((rc = hdd_rotor_plan_create(rm, &ex, &plan, err)) || (rc = hdd_rotor_work_create(plan, &work, err))) goto done;
    if ((rc = hdd_rotor_response_modal(plan, work, job->timing.rpm, x, x + n, x + 2 * n, x + 3 * n))) {
        rc = hdd_error_set(err, rc, NULL, 0, "spindle whirl at %g rpm: %s", job->timing.rpm, hdd_strerror(rc));
        goto done;
    }
    double g = hdd_scenario_real(sc, "rro", "whirl_gain");
    double re = x[st - 1], im = x[n + st - 1];
    job->whirl_amp = g * hypot(re, im) / job->unit_m;
    job->whirl_phase = atan2(im, re);
    hdd_servo_dist *d = &job->dist;
    size_t k = d->nharm;
    double *o = hdd_mem_realloc(&d->alloc, d->harm_order, (k + 1) * sizeof(double));
    if (o) d->harm_order = o;
    double *a = hdd_mem_realloc(&d->alloc, d->harm_amp, (k + 1) * sizeof(double));
    if (a) d->harm_amp = a;
    double *p = hdd_mem_realloc(&d->alloc, d->harm_phase, (k + 1) * sizeof(double));
    if (p) d->harm_phase = p;
    if (!o || !a || !p) {
        rc = hdd_error_nomem(err);
        goto done;
    }
    d->harm_order[k] = 1;
    d->harm_amp[k] = job->whirl_amp;
    d->harm_phase[k] = job->whirl_phase;
    d->nharm = k + 1;
done:
    hdd_mem_free(hdd_error_allocator(err), buf);
    hdd_rotor_work_free(work);
    hdd_rotor_plan_free(plan);
    hdd_spindle_job_free(sj);
    hdd_scenario_free(ss);
    return rc;
}

static int build_dist(const hdd_scenario *sc, hdd_servo_job *job, hdd_error *err)
{
    hdd_servo_dist *d = &job->dist;
    const hdd_allocator *a = &d->alloc; /* the job's */
    size_t no = list_len(sc, "rro", "order"), na = list_len(sc, "rro", "amp"), np = list_len(sc, "rro", "phase_rad");
    if (no || na || np) {
        if (na != no)
            return hdd_scenario_fail(sc, "rro", na ? "amp" : "order", err, "rro.amp has %zu values, rro.order %zu", na,
                                     no);
        if (np != no)
            return hdd_scenario_fail(sc, "rro", np ? "phase_rad" : "order", err,
                                     "rro.phase_rad has %zu values, rro.order %zu", np, no);
        d->nharm = no;
        d->harm_order = dup_list(a, list_of(sc, "rro", "order"), no, 1);
        d->harm_amp = dup_list(a, list_of(sc, "rro", "amp"), no, 1);
        d->harm_phase = dup_list(a, list_of(sc, "rro", "phase_rad"), no, 1);
        if (!d->harm_order || !d->harm_amp || !d->harm_phase) return hdd_error_nomem(err);
        for (size_t k = 0; k < no; k++)
            if (d->harm_order[k] * job->timing.rpm / 60.0 >= 0.5 / hdd_servo_ts(&job->timing))
                return hdd_scenario_fail(sc, "rro", "order", err,
                                         "harmonic %g of %g rpm lies above the PES Nyquist frequency %g Hz",
                                         d->harm_order[k], job->timing.rpm, 0.5 / hdd_servo_ts(&job->timing));
    }
    int rc;
    if (hdd_scenario_source(sc, "rro", "sequence") != HDD_SRC_NONE) {
        size_t n = list_len(sc, "rro", "sequence");
        if (n != job->timing.sectors)
            return hdd_scenario_fail(sc, "rro", "sequence", err, "has %zu values; servo.sectors is %zu", n,
                                     job->timing.sectors);
        d->rro_seq = dup_list(a, list_of(sc, "rro", "sequence"), n, 1);
        if (!d->rro_seq) return hdd_error_nomem(err);
    } else if (hdd_scenario_source(sc, "rro", "sequence_csv") != HDD_SRC_NONE) {
        if ((rc = read_rro_csv(sc, job, err))) return rc;
    }
    if ((rc = add_whirl(sc, job, err))) return rc;

    d->force_asd = hdd_scenario_real(sc, "force", "asd");
    d->force_seed = (uint64_t)hdd_scenario_real(sc, "force", "seed");
    size_t fn = list_len(sc, "force", "num"), fd = list_len(sc, "force", "den");
    if (fn || fd) {
        if (!fn || !fd)
            return hdd_scenario_fail(sc, "force", fn ? "num" : "den", err,
                                     "the shaping filter needs both force.num and force.den");
        if (fn > HDD_SERVO_MAX_ORDER + 1 || fd > HDD_SERVO_MAX_ORDER + 1)
            return hdd_scenario_fail(sc, "force", "num", err, "order above %d", HDD_SERVO_MAX_ORDER);
        if (list_of(sc, "force", "den")[0] == 0)
            return hdd_scenario_fail(sc, "force", "den", err, "den[0] = 0: not causal");
        d->force_nnum = fn;
        d->force_nden = fd;
        d->force_num = dup_list(a, list_of(sc, "force", "num"), fn, 1);
        d->force_den = dup_list(a, list_of(sc, "force", "den"), fd, 1);
        if (!d->force_num || !d->force_den) return hdd_error_nomem(err);
        hdd_servo_controller tmp = {.multirate = 1};
        hdd_error de;
        hdd_error_init(&de, hdd_error_allocator(err));
        rc = hdd_servo_controller_add_tf(&tmp, "force shaping filter", HDD_SERVO_SLOW, d->force_num, fn, d->force_den,
                                         fd, &de);
        if (!rc) rc = hdd_servo_controller_validate(&tmp, 0, &de);
        hdd_servo_controller_clear(&tmp);
        if (rc == HDD_ENOMEM) return hdd_error_nomem(err);
        if (rc) return hdd_scenario_fail(sc, "force", "den", err, "%s", de.msg);
    }
    size_t mf = list_len(sc, "flutter", "freq_hz"), mz = list_len(sc, "flutter", "zeta"),
           ma = list_len(sc, "flutter", "asd");
    if (mf || mz || ma) {
        if (mz != mf || ma != mf)
            return hdd_scenario_fail(sc, "flutter", mz != mf ? "zeta" : "asd", err,
                                     "flutter.freq_hz, zeta and asd need one value per mode each (%zu, %zu, %zu)", mf,
                                     mz, ma);
        d->nflutter = mf;
        d->flutter = hdd_mem_calloc(a, mf, sizeof *d->flutter);
        if (!d->flutter) return hdd_error_nomem(err);
        for (size_t k = 0; k < mf; k++) {
            d->flutter[k].freq_hz = list_of(sc, "flutter", "freq_hz")[k];
            d->flutter[k].zeta = list_of(sc, "flutter", "zeta")[k];
            d->flutter[k].asd = list_of(sc, "flutter", "asd")[k];
        }
    }
    d->flutter_seed = (uint64_t)hdd_scenario_real(sc, "flutter", "seed");
    d->noise_sigma = hdd_scenario_real(sc, "noise", "sigma");
    d->noise_seed = (uint64_t)hdd_scenario_real(sc, "noise", "seed");
    return HDD_OK;
}

int hdd_servo_job_create(const hdd_scenario *sc, hdd_servo_models models, hdd_servo_job **out, hdd_error *err)
{
    *out = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_job *job = hdd_mem_calloc(a, 1, sizeof *job);
    if (!job) return hdd_error_nomem(err);
    /* the job and everything it owns (plant table, controller chain, disturbances, results) */
    job->alloc = *a;
    job->plant.modal.alloc = *a;
    job->ctrl.alloc = *a;
    job->dist.alloc = *a;
    int rc;
    job->models = models;
    hdd_servo_timing *t = &job->timing;
    t->rpm = hdd_scenario_real(sc, "servo", "rpm");
    t->sectors = (size_t)hdd_scenario_real(sc, "servo", "sectors");
    t->multirate = (unsigned)hdd_scenario_real(sc, "servo", "multirate");
    t->revolutions = (size_t)hdd_scenario_real(sc, "servo", "revolutions");
    t->skip_s = hdd_scenario_real(sc, "servo", "skip_ms") * 1e-3;
    job->pitch = hdd_scenario_real(sc, "servo", "track_pitch");
    job->plant.unit = strcmp(hdd_scenario_text(sc, "servo", "unit"), "m") == 0 ? HDD_SERVO_UNIT_M : HDD_SERVO_UNIT_TRACK;
    job->unit_m = job->plant.unit == HDD_SERVO_UNIT_M ? 1.0 : job->pitch;
    double nsamp = (double)t->revolutions * (double)t->sectors;
    if (nsamp * t->multirate > 5e8) {
        rc = hdd_scenario_fail(sc, "servo", "revolutions", err, "%.3g plant-input samples exceed the limit of 5e8",
                               nsamp * t->multirate);
        goto fail;
    }
    double ts = hdd_servo_ts(t);
    job->skip = (size_t)ceil(t->skip_s / ts - 1e-9);
    if ((double)job->skip + 2.0 * (double)t->sectors > nsamp) {
        rc = hdd_scenario_fail(sc, "servo", "skip_ms", err,
                               "dropping %g ms leaves fewer than 2 whole revolutions of the %zu simulated",
                               t->skip_s * 1e3, t->revolutions);
        goto fail;
    }
    if ((rc = build_plant(sc, job, err)) || (rc = build_controller(sc, job, err)) || (rc = build_dist(sc, job, err)))
        goto fail;
    size_t total = hdd_servo_family_size(&job->plant.modal);
    job->pes_case = (size_t)hdd_scenario_real(sc, "servo", "pes_case") - 1;
    if (job->pes_case >= total) {
        rc = hdd_scenario_fail(sc, "servo", "pes_case", err, "case %zu: the family has %zu cases", job->pes_case + 1,
                               total);
        goto fail;
    }
    if (models == HDD_SERVO_MODELS_NOMINAL && job->pes_case != 0) {
        rc = hdd_scenario_fail(sc, "servo", "pes_case", err, "case %zu is not run with --models nominal",
                               job->pes_case + 1);
        goto fail;
    }
    {
        double np = hdd_scenario_real(sc, "servo", "nrpe_spectral_points");
        if (np > 0 && np < 16) {
            rc = hdd_scenario_fail(sc, "servo", "nrpe_spectral_points", err,
                                   "%g intervals: the spectral cross-check needs at least 16 (or 0: skip it)", np);
            goto fail;
        }
        job->loop_opts.nspectral = (size_t)np;
        job->loop_opts.no_spectral = np == 0;
    }
    const char *plots = hdd_scenario_text(sc, "output", "plots");
    job->plot_png = strcmp(plots, "png") == 0 || strcmp(plots, "both") == 0;
    job->plot_svg = strcmp(plots, "svg") == 0 || strcmp(plots, "both") == 0;
    job->pes_csv = hdd_scenario_bool(sc, "output", "pes_csv") == 1;
    *out = job;
    return HDD_OK;
fail:
    hdd_servo_job_free(job);
    return rc;
}

/* ---- run ---- */

/* The frequency-domain analysis of servo_loop.h (margins at every crossover, |S| peak, lifted
 * closed-loop poles, predicted NRPE) is called here once it is in the library; until then the
 * margin columns are not written (write.c) rather than estimated. */

static int run_case(hdd_servo_job *job, size_t c, servo_case_result *r, double *pes, int keep,
                    const volatile hdd_cancel_flag *cancel, hdd_error *err)
{
    hdd_servo_sim *s = NULL;
    if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "case %zu: interrupted", c + 1);
    int rc = hdd_servo_sim_create(&job->plant, c, &job->ctrl, &job->timing, &s, err);
    if (rc) return rc;
    hdd_servo_sim_set_cancel(s, cancel);
    hdd_servo_family_case(&job->plant.modal, c, &r->v.cs, NULL);
    r->v.stable = -1;
    r->regime = "";
    const int pivot = job->plant.ops == &hdd_servo_pivot_ops;
    if ((job->plant.linear || pivot) && (rc = hdd_servo_job_loop_case(job, c, r, err))) {
        hdd_servo_sim_free(s);
        return rc;
    }
    /* the pivot plant with clearance is not linear: its linear regime in contact decides (an
     * unstable loop there is not simulated); the free regime is reported, not judged (a free
     * flight ends at the clearance, docs/servo.md) */
    if (!job->plant.linear && pivot && r->loop) {
        r->v.stable = r->loop->stable;
        r->v.rho = r->loop->pole_radius;
        r->v.pole_re = r->loop->pole_re;
        r->v.pole_im = r->loop->pole_im;
        r->regime = " in contact (the bearing's linear regime)";
        if (!r->v.stable) {
            hdd_servo_sim_free(s);
            return HDD_OK;
        }
    }
    if (job->plant.linear) {
        size_t N = hdd_servo_sim_nstate(s);
        double *re = hdd_mem_malloc(hdd_error_allocator(err), 2 * N * sizeof(double));
        if (!re) {
            hdd_servo_sim_free(s);
            return hdd_error_nomem(err);
        }
        double rho;
        rc = hdd_servo_sim_poles(s, re, re + N, &rho, err);
        if (!rc) {
            size_t imax = 0;
            for (size_t i = 0; i < N; i++)
                if (hypot(re[i], re[N + i]) > hypot(re[imax], re[N + imax])) imax = i;
            r->v.pole_re = re[imax];
            r->v.pole_im = re[N + imax];
            r->v.rho = rho;
            r->v.stable = rho < 1.0;
        }
        hdd_mem_free(hdd_error_allocator(err), re);
        if (rc || !r->v.stable) {
            hdd_servo_sim_free(s);
            return rc;
        }
    }
    const unsigned all = (1u << HDD_SERVO_NSRC) - 1;
    rc = hdd_servo_sim_run(s, job->seq, all, pes, keep ? job->u : NULL, keep ? job->y : NULL, err);
    if (!rc)
        rc = hdd_servo_budget_compute(pes, job->seq->n, job->timing.sectors, job->skip, keep ? job->rpe : NULL,
                                      &r->v.total, err);
    /* each source alone: superposition holds for a linear plant */
    if (!rc && job->plant.linear) {
        for (int k = 0; k < HDD_SERVO_NSRC && !rc; k++) {
            rc = hdd_servo_sim_run(s, job->seq, 1u << k, pes, NULL, NULL, err);
            if (!rc)
                rc = hdd_servo_budget_compute(pes, job->seq->n, job->timing.sectors, job->skip, NULL, &r->v.part[k],
                                              err);
        }
        r->v.have_parts = !rc;
        if (keep && !rc) rc = hdd_servo_sim_run(s, job->seq, all, pes, job->u, job->y, err);
    }
    hdd_servo_sim_free(s);
    return rc;
}

int hdd_servo_job_run(hdd_servo_job *job, const volatile hdd_cancel_flag *cancel, int threads, hdd_error *err)
{
    drop_results(job);
    if (cancel && *cancel) return hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted");
    /* the results are the job's: they come from its allocator, whatever err's is; so do the
     * workers' temporaries (the threads allocate from the job's recorded allocator) */
    const hdd_allocator *a = &job->alloc;
    hdd_error je;
    hdd_error_init(&je, a);
    int rc = hdd_servo_dseq_create(&job->dist, &job->timing, &job->seq, &je);
    if (rc) return hdd_servo_error_forward(err, &je, rc);
    size_t total = hdd_servo_family_size(&job->plant.modal);
    job->ncases = job->models == HDD_SERVO_MODELS_ALL ? total : 1;
    size_t n = job->seq->n;
    job->res = hdd_mem_calloc(a, job->ncases, sizeof *job->res);
    job->pes = hdd_mem_malloc(a, n * sizeof(double));
    job->y = hdd_mem_malloc(a, n * sizeof(double));
    job->u = hdd_mem_malloc(a, job->seq->nu * sizeof(double));
    job->rpe = hdd_mem_malloc(a, job->timing.sectors * sizeof(double));
    if (!job->res || !job->pes || !job->y || !job->u || !job->rpe) return hdd_error_nomem(err);
    job->pes_view = (hdd_servo_pes_view){.index = job->models == HDD_SERVO_MODELS_ALL ? job->pes_case : 0,
                                         .n = n,
                                         .nu = job->seq->nu,
                                         .unit_m = job->unit_m,
                                         .pes = job->pes,
                                         .u = job->u,
                                         .y = job->y,
                                         .rpe = job->rpe};
    memcpy(job->pes_view.src, job->seq->src, sizeof job->pes_view.src);
    int nth = threads > 0 ? threads : 0;
    int first_bad = -1;
    hdd_error e_first;
    hdd_error_init(&e_first, a);
    int rc_first = HDD_OK;
    int interrupted = 0; /* a case stopped on the flag: no result at all, whatever the other cases found */
    hdd_error e_intr;
    hdd_error_init(&e_intr, a);
#pragma omp parallel num_threads(nth > 0 ? nth : omp_get_max_threads()) if (job->ncases > 1)
    {
        double *buf = hdd_mem_malloc(a, n * sizeof(double));
#pragma omp for schedule(dynamic, 1)
        for (long i = 0; i < (long)job->ncases; i++) {
            hdd_error e;
            hdd_error_init(&e, a);
            size_t c = (size_t)i;
            int keep = c == job->pes_view.index;
            int r = buf ? run_case(job, c, &job->res[c], keep ? job->pes : buf, keep, cancel, &e) : HDD_ENOMEM;
            if (r == HDD_ENOMEM && !buf) hdd_error_set(&e, r, NULL, 0, "out of memory");
#pragma omp critical(servo_first_error)
            {
                if (r == HDD_EINTR && !interrupted) {
                    interrupted = 1;
                    e_intr = e;
                }
                int bad = r != HDD_OK || job->res[c].v.stable == 0;
                if (bad && (first_bad < 0 || (long)c < first_bad)) {
                    first_bad = (int)c;
                    rc_first = r;
                    e_first = e;
                }
            }
        }
        hdd_mem_free(a, buf);
    }
    if (interrupted) {
        drop_results(job);
        return hdd_error_set(err, HDD_EINTR, NULL, 0, "%s", e_intr.msg);
    }
    if (first_bad >= 0) {
        const servo_case_result *r = &job->res[first_bad];
        if (rc_first) return hdd_error_set(err, rc_first, e_first.file[0] ? e_first.file : NULL, e_first.line, "%s",
                                           e_first.msg);
        return hdd_error_set(err, HDD_EUNSTABLE, NULL, 0,
                             "case %d (model %zu, loop gain %g): the closed loop%s is unstable: pole z = %.9g%+.9gi, "
                             "|z| = %.9g >= 1 (at Ts = %g s: %.6g Hz)",
                             first_bad + 1, r->v.cs.model, r->v.cs.loopgain, r->regime ? r->regime : "", r->v.pole_re,
                             r->v.pole_im, r->v.rho, hdd_servo_ts(&job->timing),
                             atan2(fabs(r->v.pole_im), r->v.pole_re) / (2 * M_PI * hdd_servo_ts(&job->timing)));
    }
    return HDD_OK;
}

const hdd_servo_plant *hdd_servo_job_plant(const hdd_servo_job *job) { return &job->plant; }
const hdd_servo_controller *hdd_servo_job_controller(const hdd_servo_job *job) { return &job->ctrl; }
const hdd_servo_timing *hdd_servo_job_timing(const hdd_servo_job *job) { return &job->timing; }
const hdd_servo_dist *hdd_servo_job_dist(const hdd_servo_job *job) { return &job->dist; }
double hdd_servo_job_track_pitch(const hdd_servo_job *job) { return job->pitch; }
size_t hdd_servo_job_ncases(const hdd_servo_job *job) { return job->ncases; }
size_t hdd_servo_job_skip(const hdd_servo_job *job) { return job->skip; }

int hdd_servo_job_budget(const hdd_servo_job *job, size_t i, hdd_servo_case *cs, hdd_servo_budget *b)
{
    if (!job->res || i >= job->ncases) return HDD_EINVAL;
    if (cs) *cs = job->res[i].v.cs;
    if (b) *b = job->res[i].v.total;
    return HDD_OK;
}
