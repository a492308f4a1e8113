/* loop.c: the exact PES-rate equivalent of the servo's multirate loop (servo_loop.h) and its
 * stability and margins. The construction follows the signal flow of servo.h one block at a
 * time with the dlti operations (docs/theory.md section 8):
 *
 *   fast  [v; force] -> y at Tu:  plant_tu (ZOH with the input delay, x loop gain) after
 *                                 join(fast blocks, force shaping)
 *   lift  to Ts:                  v held over the m sub-periods, the force kept per phase
 *   pes = y + noise + sum flutter_k   (join with a unit gain and the flutter modes at Ts)
 *   close v = r - slow(pes)           (hdd_dlti_feedback)
 *
 * and the open loop L = slow x lift(fast blocks x plant_tu) is the loop broken at v. */
#include <math.h>
#include <string.h>

#include "hddyn/servo_loop.h"

static int unit_gain(double ts, hdd_dlti **out, hdd_error *err)
{
    int rc = hdd_dlti_create(0, 1, 1, ts, out, err);
    if (rc == 0) (*out)->D[0] = 1.0;
    return rc;
}

/* replaces *acc by series(*acc, g) and frees both inputs (g may be NULL: no-op) */
static int chain_into(hdd_dlti **acc, hdd_dlti *g, hdd_error *err)
{
    hdd_dlti *s;
    int rc = hdd_dlti_series(*acc, g, &s, err);
    hdd_dlti_free(g);
    if (rc) return rc;
    hdd_dlti_free(*acc);
    *acc = s;
    return HDD_OK;
}

static int join_into(hdd_dlti **acc, hdd_dlti *g, hdd_error *err)
{
    hdd_dlti *s;
    int rc = hdd_dlti_join(*acc, g, &s, err);
    hdd_dlti_free(g);
    if (rc) return rc;
    hdd_dlti_free(*acc);
    *acc = s;
    return HDD_OK;
}

/* the blocks of one rate in series at period T */
static int chain_of(const hdd_servo_controller *c, hdd_servo_rate rate, double T, hdd_dlti **out, hdd_error *err)
{
    int rc = unit_gain(T, out, err);
    if (rc) return rc;
    for (size_t b = 0; b < c->nblocks; b++) {
        const hdd_servo_block *bl = &c->blocks[b];
        if (bl->rate != rate) continue;
        hdd_dlti *g;
        size_t n = bl->n;
        rc = hdd_dlti_create(n, 1, 1, T, &g, err);
        if (rc) break;
        if (n) {
            memcpy(g->A, bl->A, n * n * sizeof(double));
            memcpy(g->B, bl->B, n * sizeof(double));
            memcpy(g->C, bl->C, n * sizeof(double));
        }
        g->D[0] = bl->D;
        rc = chain_into(out, g, err);
        if (rc) break;
    }
    if (rc) {
        hdd_dlti_free(*out);
        *out = NULL;
    }
    return rc;
}

/* a transfer function in z^-1 (num nb, den na) as a state space at T */
static int tf_zinv(const double *num, size_t nb, const double *den, size_t na, double T, hdd_dlti **out, hdd_error *err)
{
    size_t L = nb > na ? nb : na;
    double *nn = hdd_mem_calloc(hdd_error_allocator(err), 2 * L, sizeof(double));
    if (!nn) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
    memcpy(nn, num, nb * sizeof(double));
    memcpy(nn + L, den, na * sizeof(double));
    int rc = hdd_dlti_from_tf(nn, L, nn + L, L, T, out, err);
    hdd_mem_free(hdd_error_allocator(err), nn);
    return rc;
}

void hdd_servo_loop_free(hdd_servo_loop *l)
{
    if (!l) return;
    hdd_dlti_free(l->plant_tu);
    hdd_dlti_free(l->plant);
    hdd_dlti_free(l->slow);
    hdd_dlti_free(l->fast);
    hdd_dlti_free(l->open_loop);
    hdd_dlti_free(l->closed);
    hdd_margins_free(l->margins);
    const hdd_allocator a = l->alloc;
    hdd_mem_free(&a, l);
}

#include "loop_internal.h"

int hdd_servo_loop_create(const hdd_dlti *plant_c, double delay_s, double loopgain, const hdd_servo_controller *c,
                          const hdd_servo_timing *t, const hdd_servo_dist *d, const hdd_servo_loop_opts *opts,
                          hdd_servo_loop **out, hdd_error *err)
{
    *out = NULL;
    if (!plant_c || plant_c->ts != 0.0 || plant_c->m != 1 || plant_c->p != 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo loop: the plant must be a continuous SISO system");
    if (!c || !t || c->multirate < 1 || t->multirate != c->multirate || t->multirate > HDD_SERVO_MAX_MULTIRATE)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "servo loop: multirate factor %u of the timing and %u of the "
                             "controller must agree (1..%d)",
                             t ? t->multirate : 0u, c ? c->multirate : 0u, HDD_SERVO_MAX_MULTIRATE);
    if (!isfinite(loopgain) || !isfinite(delay_s) || delay_s < 0)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo loop: bad loop gain %g or delay %g s", loopgain, delay_s);
    double ts = hdd_servo_ts(t);
    if (!(ts > 0) || !isfinite(ts))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo loop: bad sampling period (rpm %g, %zu sectors)", t->rpm,
                             t->sectors);
    unsigned m = t->multirate;
    double tu = ts / m;
    /* the loop and its systems come from err's allocator (the systems record it themselves) */
    const hdd_allocator *a = hdd_error_allocator(err);
    hdd_servo_loop *l = hdd_mem_calloc(a, 1, sizeof *l);
    if (!l) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
    l->alloc = *a;
    l->ts = ts;
    l->tu = tu;
    l->m = m;
    l->loopgain = loopgain;
    hdd_dlti *fs = NULL, *g = NULL, *tmp = NULL;
    int rc;
    /* the plant at Tu with its delay and the loop gain; its Ts-rate equivalent */
    if ((rc = hdd_dlti_c2d_zoh(plant_c, tu, delay_s, &l->plant_tu, err))) goto fail;
    hdd_dlti_scale(l->plant_tu, loopgain);
    if ((rc = hdd_dlti_lift(l->plant_tu, m, NULL, &l->plant, err))) goto fail;
    /* the controller's chains */
    if ((rc = chain_of(c, HDD_SERVO_SLOW, ts, &l->slow, err))) goto fail;
    if ((rc = chain_of(c, HDD_SERVO_FAST, tu, &l->fast, err))) goto fail;
    /* the open loop, broken at v */
    if ((rc = hdd_dlti_series(l->fast, l->plant_tu, &tmp, err))) goto fail;
    hdd_dlti *lf;
    rc = hdd_dlti_lift(tmp, m, NULL, &lf, err);
    hdd_dlti_free(tmp);
    tmp = NULL;
    if (rc) goto fail;
    rc = hdd_dlti_series(l->slow, lf, &l->open_loop, err);
    hdd_dlti_free(lf);
    if (rc) goto fail;
    /* the fast part [v; force] -> y, lifted with v held and the force per phase */
    if (d && d->force_nnum && d->force_nden) {
        if ((rc = tf_zinv(d->force_num, d->force_nnum, d->force_den, d->force_nden, tu, &fs, err))) goto fail;
    } else if ((rc = unit_gain(tu, &fs, err))) {
        goto fail;
    }
    if ((rc = hdd_dlti_join(l->fast, fs, &tmp, err))) goto fail;
    hdd_dlti_free(fs);
    fs = NULL;
    {
        hdd_dlti *fast2;
        rc = hdd_dlti_series(tmp, l->plant_tu, &fast2, err);
        hdd_dlti_free(tmp);
        tmp = NULL;
        if (rc) goto fail;
        const int held[2] = {1, 0};
        rc = hdd_dlti_lift(fast2, m, held, &g, err);
        hdd_dlti_free(fast2);
        if (rc) goto fail;
    }
    /* pes = y + noise + flutter */
    if (d) {
        hdd_dlti *nz;
        if ((rc = unit_gain(ts, &nz, err))) goto fail;
        if ((rc = join_into(&g, nz, err))) goto fail;
        for (size_t k = 0; k < d->nflutter; k++) {
            const hdd_servo_flutter_mode *md = &d->flutter[k];
            double w = 2 * M_PI * md->freq_hz;
            hdd_dlti *fc, *fd;
            if ((rc = hdd_dlti_create(2, 1, 1, 0.0, &fc, err))) goto fail;
            fc->A[0 + 2 * 1] = 1.0;
            fc->A[1 + 2 * 0] = -w * w;
            fc->A[1 + 2 * 1] = -2 * md->zeta * w;
            fc->B[1] = md->asd * 2 * md->zeta * w * w;
            fc->C[0] = 1.0;
            rc = hdd_dlti_c2d_zoh(fc, ts, 0.0, &fd, err);
            hdd_dlti_free(fc);
            if (rc) goto fail;
            if ((rc = join_into(&g, fd, err))) goto fail;
        }
        l->nflutter = d->nflutter;
        l->w_force = d->force_asd * d->force_asd / (2 * tu);
        l->w_noise = d->noise_sigma * d->noise_sigma;
        l->w_flutter = 1.0 / (2 * ts);
    }
    /* close the loop: v = r - slow(pes) */
    if ((rc = hdd_dlti_feedback(g, l->slow, &l->closed, err))) goto fail;
    hdd_dlti_free(g);
    g = NULL;
    /* stability from the closed-loop poles */
    {
        size_t n = l->closed->n;
        double *re = hdd_mem_calloc(a, 2 * n + 2, sizeof(double));
        if (!re) {
            rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
            goto fail;
        }
        rc = hdd_dlti_poles(l->closed, re, re + n, err);
        if (rc) {
            hdd_mem_free(a, re);
            goto fail;
        }
        l->pole_radius = 0;
        for (size_t i = 0; i < n; i++) {
            double r = hypot(re[i], re[n + i]);
            if (r > l->pole_radius) {
                l->pole_radius = r;
                l->pole_re = re[i];
                l->pole_im = re[n + i];
            }
        }
        hdd_mem_free(a, re);
        l->stable = l->pole_radius < 1.0 - HDD_DLTI_STABLE_TOL;
    }
    /* margins: every crossover of L on (0, pi / Ts] */
    {
        hdd_margin_opts mo = {0};
        if (opts) mo = opts->margin;
        if (mo.wmin == 0) mo.wmin = 2 * M_PI * (opts && opts->fmin_hz > 0 ? opts->fmin_hz : 10.0) / 10.0;
        if ((rc = hdd_dlti_margins(l->open_loop, &mo, &l->margins, err))) goto fail;
    }
    if (d && l->stable && (rc = hdd_servo_loop_nrpe(l, opts, err))) goto fail;
    *out = l;
    return HDD_OK;
fail:
    hdd_dlti_free(fs);
    hdd_dlti_free(g);
    hdd_dlti_free(tmp);
    hdd_servo_loop_free(l);
    return rc;
}
