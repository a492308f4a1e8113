/* sim.c: the sampled-data loop in the time domain (the loop of servo.h): per PES sample the
 * slow controller blocks, then m plant-input periods of the fast blocks and the plant, with
 * the input delay's whole periods in a history of past inputs and its fraction in the plant's
 * step. Everything is allocated at creation; a run allocates nothing. The closed-loop poles
 * are the eigenvalues of the one-sample transition matrix, formed by stepping basis vectors
 * through the same step (LAPACK dgeev). */
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "hddyn/servo.h"

struct hdd_servo_sim {
    const hdd_servo_plant *plant;
    const hdd_servo_controller *ctrl;
    hdd_servo_case cs;
    void *pstate;
    size_t np;          /* plant states (linear kinds), 0 otherwise */
    size_t d;           /* whole periods of the delay */
    double *hist;       /* d + 1 past inputs: hist[0] = u[k-1], ... hist[d] = u[k-d-1] */
    double *cx;         /* controller states, block after block */
    size_t *coff;       /* offset of each block's states in cx */
    double *tmp;        /* HDD_SERVO_MAX_ORDER */
    size_t ncx, nslow;
    unsigned m;
    size_t sectors;
    double y;           /* plant output at the current PES instant */
    double *M, *wr, *wi; /* poles workspace (linear kinds) */
    const volatile hdd_cancel_flag *cancel; /* polled once per revolution (NULL: never) */
    hdd_allocator alloc; /* of the context that created it: every member comes from it */
};

size_t hdd_servo_sim_nstate(const hdd_servo_sim *s)
{
    return s->np + s->d + 1 + s->ncx;
}

void hdd_servo_sim_free(hdd_servo_sim *s)
{
    if (!s) return;
    const hdd_allocator a = s->alloc;
    if (s->pstate) s->plant->ops->destroy(s->pstate);
    HDD_MEM_FREE_ALL(&a, s->hist, s->cx, s->coff, s->tmp, s->M, s->wr, s->wi, s);
}

int hdd_servo_sim_create(const hdd_servo_plant *p, size_t icase, const hdd_servo_controller *c,
                         const hdd_servo_timing *t, hdd_servo_sim **out, hdd_error *err)
{
    *out = NULL;
    int rc;
    if (c->multirate != t->multirate)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "controller multirate %u differs from the timing's %u",
                             c->multirate, t->multirate);
    if ((rc = hdd_servo_controller_validate(c, 1, err))) return rc;
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_sim *s = hdd_mem_calloc(a, 1, sizeof *s);
    if (!s) return hdd_error_nomem(err);
    s->alloc = *a;
    s->plant = p;
    s->ctrl = c;
    s->m = t->multirate;
    s->sectors = t->sectors;
    if ((rc = hdd_servo_family_case(&p->modal, icase, &s->cs, NULL))) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "case %zu is outside the family", icase + 1);
        goto fail;
    }
    double ts = hdd_servo_ts(t), tu = ts / t->multirate;
    double q = p->modal.delay_s / tu, dfl = floor(q), tau = p->modal.delay_s - dfl * tu;
    if (tu - tau <= 8.0 * 2.2e-16 * fmax(p->modal.delay_s, tu)) {
        dfl += 1;
        tau = 0;
    }
    if (tau <= 8.0 * 2.2e-16 * fmax(p->modal.delay_s, tu)) tau = 0;
    if (dfl > HDD_SERVO_MAX_DELAY_PERIODS) {
        rc = hdd_error_set(err, HDD_EINVAL, NULL, 0,
                           "input delay %g s is %.0f whole input periods of %g s; at most %d can be represented",
                           p->modal.delay_s, dfl, tu, HDD_SERVO_MAX_DELAY_PERIODS);
        goto fail;
    }
    s->d = (size_t)dfl;
    if ((rc = p->ops->create(p, icase, tu, tau, &s->pstate, err))) goto fail;
    s->np = p->ops->nstate ? p->ops->nstate(s->pstate) : 0;
    s->hist = hdd_mem_calloc(a, s->d + 1, sizeof(double));
    s->coff = hdd_mem_calloc(a, c->nblocks + 1, sizeof(size_t));
    s->tmp = hdd_mem_calloc(a, HDD_SERVO_MAX_ORDER, sizeof(double));
    if (!s->hist || !s->coff || !s->tmp) goto nomem;
    for (size_t k = 0; k < c->nblocks; k++) {
        s->coff[k] = s->ncx;
        s->ncx += c->blocks[k].n;
        if (c->blocks[k].rate == HDD_SERVO_SLOW) s->nslow = k + 1;
    }
    s->coff[c->nblocks] = s->ncx;
    s->cx = hdd_mem_calloc(a, s->ncx ? s->ncx : 1, sizeof(double));
    if (!s->cx) goto nomem;
    if (p->linear && p->ops->state_vector && p->ops->output) {
        size_t N = hdd_servo_sim_nstate(s);
        s->M = hdd_mem_malloc(a, N * N * sizeof(double));
        s->wr = hdd_mem_malloc(a, N * sizeof(double));
        s->wi = hdd_mem_malloc(a, N * sizeof(double));
        if (!s->M || !s->wr || !s->wi) goto nomem;
    }
    *out = s;
    return HDD_OK;
nomem:
    rc = hdd_error_nomem(err);
fail:
    hdd_servo_sim_free(s);
    return rc;
}

/* One block: out = C x + D e, x <- A x + B e. */
static inline double block_step(const hdd_servo_block *b, double *x, double *tmp, double e)
{
    size_t n = b->n;
    double out = b->D * e;
    for (size_t i = 0; i < n; i++) out += b->C[i] * x[i];
    if (n == 0) return out;
    for (size_t i = 0; i < n; i++) tmp[i] = b->B[i] * e;
    for (size_t j = 0; j < n; j++) {
        double xj = x[j];
        const double *a = b->A + j * n;
        for (size_t i = 0; i < n; i++) tmp[i] += a[i] * xj;
    }
    memcpy(x, tmp, n * sizeof(double));
    return out;
}

/* One PES period from the current state: pes = y + dout, force[0..m-1] at the input (NULL: 0).
 * Returns the plant step's status. */
static inline int sim_period(hdd_servo_sim *s, double pes, const double *force, double *u, hdd_error *err)
{
    const hdd_servo_controller *c = s->ctrl;
    double v = -pes;
    for (size_t k = 0; k < s->nslow; k++) v = block_step(&c->blocks[k], s->cx + s->coff[k], s->tmp, v);
    double lg = s->cs.loopgain, y = s->y;
    size_t d = s->d;
    for (unsigned j = 0; j < s->m; j++) {
        double w = v;
        for (size_t k = s->nslow; k < c->nblocks; k++) w = block_step(&c->blocks[k], s->cx + s->coff[k], s->tmp, w);
        double uk = lg * (w + (force ? force[j] : 0.0));
        if (u) u[j] = uk;
        double u0 = s->hist[d], u1 = d ? s->hist[d - 1] : uk;
        for (size_t i = d; i > 0; i--) s->hist[i] = s->hist[i - 1];
        s->hist[0] = uk;
        int rc = s->plant->ops->step(s->pstate, u0, u1, &y, err);
        if (rc) return rc;
    }
    s->y = y;
    return HDD_OK;
}

static void sim_reset(hdd_servo_sim *s)
{
    s->plant->ops->reset(s->pstate);
    memset(s->hist, 0, (s->d + 1) * sizeof(double));
    memset(s->cx, 0, (s->ncx ? s->ncx : 1) * sizeof(double));
    s->y = 0;
}

int hdd_servo_sim_run(hdd_servo_sim *s, const hdd_servo_dseq *seq, unsigned mask, double *pes, double *u, double *y,
                      hdd_error *err)
{
    if (seq->nu != seq->n * s->m)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "disturbance sequence made for another multirate factor");
    sim_reset(s);
    const double *rro = (mask & (1u << HDD_SERVO_SRC_RRO)) ? seq->src[HDD_SERVO_SRC_RRO] : NULL;
    const double *fl = (mask & (1u << HDD_SERVO_SRC_FLUTTER)) ? seq->src[HDD_SERVO_SRC_FLUTTER] : NULL;
    const double *no = (mask & (1u << HDD_SERVO_SRC_NOISE)) ? seq->src[HDD_SERVO_SRC_NOISE] : NULL;
    const double *fo = (mask & (1u << HDD_SERVO_SRC_FORCE)) ? seq->src[HDD_SERVO_SRC_FORCE] : NULL;
    for (size_t n = 0; n < seq->n; n++) {
        double p = s->y;
        if (y) y[n] = p;
        if (rro) p += rro[n];
        if (fl) p += fl[n];
        if (no) p += no[n];
        pes[n] = p;
        int rc = sim_period(s, p, fo ? fo + n * s->m : NULL, u ? u + n * s->m : NULL, err);
        if (rc) return rc;
        if (n % s->sectors == 0 && s->cancel && *s->cancel)
            return hdd_error_set(err, HDD_EINTR, NULL, 0, "case %zu: interrupted after %zu samples", s->cs.index + 1, n);
        if (n % s->sectors == 0 && !isfinite(s->y))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0,
                                 "case %zu (model %zu, loop gain %g): the response is no longer finite after %zu "
                                 "samples: the closed loop diverges",
                                 s->cs.index + 1, s->cs.model, s->cs.loopgain, n);
    }
    if (!isfinite(s->y))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "case %zu: the response is not finite", s->cs.index + 1);
    return HDD_OK;
}

void hdd_servo_sim_set_cancel(hdd_servo_sim *s, const volatile hdd_cancel_flag *cancel) { s->cancel = cancel; }

/* The full state as one vector: plant, delay history, controller. */
static void state_get(hdd_servo_sim *s, double *v)
{
    memcpy(v, s->plant->ops->state_vector(s->pstate), s->np * sizeof(double));
    memcpy(v + s->np, s->hist, (s->d + 1) * sizeof(double));
    memcpy(v + s->np + s->d + 1, s->cx, s->ncx * sizeof(double));
}

static void state_set(hdd_servo_sim *s, const double *v)
{
    memcpy(s->plant->ops->state_vector(s->pstate), v, s->np * sizeof(double));
    memcpy(s->hist, v + s->np, (s->d + 1) * sizeof(double));
    memcpy(s->cx, v + s->np + s->d + 1, s->ncx * sizeof(double));
}

int hdd_servo_sim_poles(hdd_servo_sim *s, double *re, double *im, double *rho, hdd_error *err)
{
    if (!s->M) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "closed-loop poles need a linear plant kind");
    size_t N = hdd_servo_sim_nstate(s);
    for (size_t j = 0; j < N; j++) {
        memset(s->wr, 0, N * sizeof(double));
        s->wr[j] = 1;
        state_set(s, s->wr);
        double yv = s->plant->ops->output(s->pstate);
        s->y = yv;
        int rc = sim_period(s, yv, NULL, NULL, err);
        if (rc) return rc;
        state_get(s, s->M + j * N);
    }
    lapack_int n = (lapack_int)N;
    lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, s->M, n, re, im, NULL, 1, NULL, 1);
    sim_reset(s);
    if (info) return hdd_error_set(err, HDD_ELAPACK, NULL, 0, "dgeev of the closed-loop matrix failed (%d)", (int)info);
    double r = 0;
    for (size_t i = 0; i < N; i++) r = fmax(r, hypot(re[i], im[i]));
    *rho = r;
    return HDD_OK;
}
