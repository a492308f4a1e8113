/* dplant.c: exact discretisation of the modal plant at the plant-input period Tu with a
 * zero-order hold and an input delay Td = d Tu + tau (d whole periods, 0 <= tau < Tu), and
 * the modal plant kind (hdd_servo_modal_ops) that steps it.
 *
 * Each mode is its own 2x2 block (q, q'), A = [0 1; -w^2 -2 zeta w], b = (0, kp g). Over one
 * period the held input is u[k-d-1] during the first tau seconds and u[k-d] during the rest,
 * so (Franklin, Powell and Workman, Digital Control of Dynamic Systems, 3rd ed., sec. 4.3.4)
 *     x[k+1] = Phi x[k] + G1 u[k-d-1] + G0 u[k-d],  Phi = e^{A Tu},
 *     G0 = int_0^{Tu - tau} e^{A s} ds b,  G1 = e^{A (Tu - tau)} int_0^{tau} e^{A s} ds b.
 * The exponentials come from the augmented matrix [[A, b], [0, 0]] (Van Loan 1978,
 * hdd_expm_block), so the rigid-body mode (w = 0) needs no special case. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "hddyn/expm.h"
#include "hddyn/servo.h"

void hdd_servo_dplant_free(hdd_servo_dplant *dp)
{
    if (!dp) return;
    const hdd_allocator a = dp->alloc;
    HDD_MEM_FREE_ALL(&a, dp->phi, dp->g0, dp->g1, dp);
}

/* Phi = exp(A t) and G = int_0^t exp(A s) ds b of one mode. The exponential is taken in the
 * balanced coordinates (q, q'/s), s = w (or 1/t for a rigid-body mode), with a unit input
 * column, so the augmented matrix has entries of one size (as ssbal does before the benchmark's
 * c2d); the result is transformed back: Phi = T Phi' T^-1, G = T G' kp g / s, T = diag(1, s). */
int hdd_servo_mode_expm(hdd_expm_work *w, double freq_hz, double zeta, double bgain, double t, double Phi[4],
                        double G[2], hdd_error *err)
{
    if (t <= 0) {
        Phi[0] = Phi[3] = 1;
        Phi[1] = Phi[2] = 0;
        G[0] = G[1] = 0;
        return HDD_OK;
    }
    double om = 2.0 * M_PI * freq_hz;
    double sc = om > 1.0 / t ? om : 1.0 / t;
    double A[4] = {0, -om * om / sc, sc, -2.0 * zeta * om};
    double b[2] = {0, 1};
    double S[1] = {0}, P[4], Gs[2];
    int rc = hdd_expm_block(w, 2, 1, A, 2, b, 2, S, 1, t, P, 2, Gs, 2, err);
    Phi[0] = P[0];
    Phi[1] = P[1] * sc;
    Phi[2] = P[2] / sc;
    Phi[3] = P[3];
    G[0] = Gs[0] * bgain / sc;
    G[1] = Gs[1] * bgain;
    return rc;
}

int hdd_servo_dplant_create(const hdd_servo_modal *m, size_t icase, double tu, hdd_servo_dplant **out,
                            hdd_error *err)
{
    *out = NULL;
    if (!(isfinite(tu) && tu > 0)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "input period %g s must be > 0", tu);
    int rc = hdd_servo_modal_validate(m, err);
    if (rc) return rc;
    double q = m->delay_s / tu;
    double dfl = floor(q);
    double tau = m->delay_s - dfl * tu;
    /* a delay of a whole number of periods up to round-off: no fractional part */
    if (tu - tau <= 8.0 * DBL_EPSILON * fmax(m->delay_s, tu)) {
        dfl += 1.0;
        tau = 0;
    }
    if (tau <= 8.0 * DBL_EPSILON * fmax(m->delay_s, tu)) tau = 0;
    if (dfl > HDD_SERVO_MAX_DELAY_PERIODS)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "input delay %g s is %.0f whole input periods of %g s; at most %d can be represented",
                             m->delay_s, dfl, tu, HDD_SERVO_MAX_DELAY_PERIODS);
    hdd_servo_case cs;
    hdd_servo_mode md[HDD_SERVO_MAX_MODES];
    if (hdd_servo_family_case(m, icase, &cs, md))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "case %zu is outside the family of %zu", icase + 1,
                             hdd_servo_family_size(m));
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_dplant *dp = hdd_mem_calloc(a, 1, sizeof *dp);
    hdd_expm_work *w = NULL;
    if (!dp) return hdd_error_nomem(err);
    dp->alloc = *a;
    size_t n = m->nmodes;
    dp->nmodes = n;
    dp->tu = tu;
    dp->delay_int = (size_t)dfl;
    dp->tau = tau;
    dp->phi = hdd_mem_malloc(a, 4 * n * sizeof(double));
    dp->g0 = hdd_mem_malloc(a, 2 * n * sizeof(double));
    dp->g1 = hdd_mem_malloc(a, 2 * n * sizeof(double));
    if (!dp->phi || !dp->g0 || !dp->g1) {
        rc = hdd_error_nomem(err);
        goto fail;
    }
    if ((rc = hdd_expm_work_create(3, &w, err))) goto fail;
    for (size_t i = 0; i < n; i++) {
        double Pa[4], Ga[2], Pb[4], Gb[2];
        if ((rc = hdd_servo_mode_expm(w, md[i].freq_hz, md[i].zeta, m->kp * md[i].gain, tu, dp->phi + 4 * i, Ga, err)) ||
            (rc = hdd_servo_mode_expm(w, md[i].freq_hz, md[i].zeta, m->kp * md[i].gain, tu - tau, Pa, dp->g0 + 2 * i, err)) ||
            (rc = hdd_servo_mode_expm(w, md[i].freq_hz, md[i].zeta, m->kp * md[i].gain, tau, Pb, Gb, err)))
            goto fail;
        dp->g1[2 * i] = Pa[0] * Gb[0] + Pa[2] * Gb[1];
        dp->g1[2 * i + 1] = Pa[1] * Gb[0] + Pa[3] * Gb[1];
        (void)Ga;
        (void)Pb;
    }
    hdd_expm_work_free(w);
    *out = dp;
    return HDD_OK;
fail:
    hdd_expm_work_free(w);
    hdd_servo_dplant_free(dp);
    return rc;
}

/* ---- the modal plant kind ---- */

typedef struct modal_state {
    hdd_servo_dplant *dp;
    double *x;           /* 2 per mode */
    hdd_allocator alloc; /* of the context that created it (destroy has none) */
} modal_state;

static int modal_create(const hdd_servo_plant *p, size_t icase, double tu, double tau, void **state, hdd_error *err)
{
    *state = NULL;
    const hdd_allocator *a = hdd_error_allocator(err);
    modal_state *s = hdd_mem_calloc(a, 1, sizeof *s);
    if (!s) return hdd_error_nomem(err);
    s->alloc = *a;
    int rc = hdd_servo_dplant_create(&p->modal, icase, tu, &s->dp, err);
    if (rc) {
        hdd_mem_free(a, s);
        return rc;
    }
    if (fabs(s->dp->tau - tau) > 1e-9 * tu) {
        const double dtau = s->dp->tau;
        hdd_servo_dplant_free(s->dp);
        hdd_mem_free(a, s);
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "delay split %g s does not match the plant's %g s", tau,
                             dtau);
    }
    s->x = hdd_mem_calloc(a, 2 * p->modal.nmodes, sizeof(double));
    if (!s->x) {
        hdd_servo_dplant_free(s->dp);
        hdd_mem_free(a, s);
        return hdd_error_nomem(err);
    }
    *state = s;
    return HDD_OK;
}

static void modal_reset(void *state)
{
    modal_state *s = state;
    memset(s->x, 0, 2 * s->dp->nmodes * sizeof(double));
}

static int modal_step(void *state, double u0, double u1, double *y, hdd_error *err)
{
    (void)err;
    modal_state *s = state;
    const double *P = s->dp->phi, *g0 = s->dp->g0, *g1 = s->dp->g1;
    double *x = s->x, sum = 0;
    size_t n = s->dp->nmodes;
    for (size_t i = 0; i < n; i++, P += 4, g0 += 2, g1 += 2, x += 2) {
        double a = x[0], b = x[1];
        double q = P[0] * a + P[2] * b + g1[0] * u0 + g0[0] * u1;
        x[1] = P[1] * a + P[3] * b + g1[1] * u0 + g0[1] * u1;
        x[0] = q;
        sum += q;
    }
    *y = sum;
    return HDD_OK;
}

static size_t modal_nstate(const void *state) { return 2 * ((const modal_state *)state)->dp->nmodes; }
static double *modal_vector(void *state) { return ((modal_state *)state)->x; }
static double modal_output(const void *state)
{
    const modal_state *s = state;
    double y = 0;
    for (size_t i = 0; i < s->dp->nmodes; i++) y += s->x[2 * i];
    return y;
}

static void modal_destroy(void *state)
{
    modal_state *s = state;
    if (!s) return;
    const hdd_allocator a = s->alloc;
    hdd_servo_dplant_free(s->dp);
    hdd_mem_free(&a, s->x);
    hdd_mem_free(&a, s);
}

const hdd_servo_plant_ops hdd_servo_modal_ops = {"modal", modal_create, modal_reset, modal_step,
                                                 modal_nstate, modal_vector, modal_output, modal_destroy};
