/* dist.c: the disturbance sequences of a run: the repeatable runout (spindle harmonics and a
 * per-sector sequence, the same every revolution), the force disturbance (white noise at the
 * plant-input period, optionally shaped), the disk flutter (a sum of lightly damped modes, each
 * driven by its own white-noise stream held over a PES sample and discretised exactly), and the
 * PES sensor noise. White noise of one-sided PSD S per Hz sampled at period T has the per-sample
 * sigma sqrt(S / (2 T)) (the benchmark's whitenoise.m). The numbers come from the library's own
 * counter-based generator (Philox4x32-10, see hdd_servo_normals), so a run is reproducible on any
 * machine and any thread count. */
#include <math.h>
#include <string.h>

#include "hddyn/expm.h"
#include "hddyn/servo.h"
#include "hddyn/sweep.h"

const char *hdd_servo_source_name(hdd_servo_source s)
{
    static const char *names[HDD_SERVO_NSRC] = {"rro", "force", "flutter", "noise"};
    return (unsigned)s < HDD_SERVO_NSRC ? names[s] : "?";
}

double hdd_servo_ts(const hdd_servo_timing *t)
{
    return 60.0 / (t->rpm * (double)t->sectors);
}

void hdd_servo_dist_clear(hdd_servo_dist *d)
{
    if (!d) return;
    const hdd_allocator a = d->alloc;
    HDD_MEM_FREE_ALL(&a, d->harm_order, d->harm_amp, d->harm_phase, d->rro_seq, d->force_num, d->force_den, d->flutter);
    memset(d, 0, sizeof *d);
}

void hdd_servo_normals(uint64_t seed, uint64_t stream, double *z, size_t n)
{
    for (size_t j = 0; 2 * j < n; j++) {
        double u[2];
        hdd_sweep_uniform2(seed, (uint64_t)j, stream, u);
        double r = sqrt(-2.0 * log(u[0])), a = 2.0 * M_PI * u[1];
        z[2 * j] = r * cos(a);
        if (2 * j + 1 < n) z[2 * j + 1] = r * sin(a);
    }
}

/* stream ids: the source in the high 32 bits, the mode (flutter) in the low ones, so that two
 * sources never share numbers even under one seed */
static uint64_t stream_id(hdd_servo_source s, size_t k)
{
    return ((uint64_t)s << 32) | (uint64_t)k;
}

void hdd_servo_dseq_free(hdd_servo_dseq *s)
{
    if (!s) return;
    const hdd_allocator a = s->alloc;
    for (int k = 0; k < HDD_SERVO_NSRC; k++) hdd_mem_free(&a, s->src[k]);
    hdd_mem_free(&a, s);
}

int hdd_servo_dseq_create(const hdd_servo_dist *d, const hdd_servo_timing *t, hdd_servo_dseq **out, hdd_error *err)
{
    *out = NULL;
    if (!(t->rpm > 0) || t->sectors < 2 || t->multirate < 1 || t->revolutions < 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "bad timing (rpm %g, %zu sectors, m %u, %zu revolutions)",
                             t->rpm, t->sectors, t->multirate, t->revolutions);
    double ts = hdd_servo_ts(t), tu = ts / t->multirate, frot = t->rpm / 60.0;
    const hdd_allocator *al = hdd_error_allocator(err);
    hdd_servo_dseq *s = hdd_mem_calloc(al, 1, sizeof *s);
    hdd_expm_work *w = NULL;
    double *z = NULL;
    int rc = HDD_OK;
    if (!s) return hdd_error_nomem(err);
    s->alloc = *al;
    s->n = t->revolutions * t->sectors;
    s->nu = s->n * t->multirate;
    for (int k = 0; k < HDD_SERVO_NSRC; k++) {
        s->src[k] = hdd_mem_calloc(al, k == HDD_SERVO_SRC_FORCE ? s->nu : s->n, sizeof(double));
        if (!s->src[k]) goto nomem;
    }
    z = hdd_mem_malloc(al, s->nu * sizeof(double));
    if (!z) goto nomem;

    /* RRO: one revolution, repeated exactly */
    double *rro = s->src[HDD_SERVO_SRC_RRO];
    for (size_t k = 0; k < t->sectors; k++) {
        double v = d->rro_seq ? d->rro_seq[k] : 0.0, tk = (double)k * ts;
        for (size_t h = 0; h < d->nharm; h++)
            v += d->harm_amp[h] * sin(2 * M_PI * d->harm_order[h] * frot * tk + d->harm_phase[h]);
        rro[k] = v;
    }
    for (size_t r = 1; r < t->revolutions; r++) memcpy(rro + r * t->sectors, rro, t->sectors * sizeof(double));

    /* force: white at Tu, then the shaping filter (direct form II transposed) */
    double *f = s->src[HDD_SERVO_SRC_FORCE];
    if (d->force_asd > 0) {
        hdd_servo_normals(d->force_seed, stream_id(HDD_SERVO_SRC_FORCE, 0), f, s->nu);
        double sig = d->force_asd / sqrt(2.0 * tu);
        for (size_t i = 0; i < s->nu; i++) f[i] *= sig;
        if (d->force_nnum) {
            double b[HDD_SERVO_MAX_ORDER + 1] = {0}, a[HDD_SERVO_MAX_ORDER + 1] = {0}, st[HDD_SERVO_MAX_ORDER + 1] = {0};
            size_t len = d->force_nnum > d->force_nden ? d->force_nnum : d->force_nden;
            if (len > HDD_SERVO_MAX_ORDER + 1 || d->force_den[0] == 0) {
                rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "force shaping filter: order above %d or den[0] = 0",
                                   HDD_SERVO_MAX_ORDER);
                goto fail;
            }
            for (size_t i = 0; i < d->force_nnum; i++) b[i] = d->force_num[i] / d->force_den[0];
            for (size_t i = 0; i < d->force_nden; i++) a[i] = d->force_den[i] / d->force_den[0];
            for (size_t i = 0; i < s->nu; i++) {
                double x = f[i], y = b[0] * x + st[0];
                for (size_t k = 1; k < len; k++) st[k - 1] = st[k] + b[k] * x - a[k] * y;
                f[i] = y;
            }
        }
    }

    /* flutter: mode k gets stream k; input held over Ts, unit one-sided PSD */
    double *fl = s->src[HDD_SERVO_SRC_FLUTTER];
    if (d->nflutter) {
        if ((rc = hdd_expm_work_create(3, &w, err))) goto fail;
        for (size_t k = 0; k < d->nflutter; k++) {
            const hdd_servo_flutter_mode *md = &d->flutter[k];
            double om = 2 * M_PI * md->freq_hz, P[4], G[2];
            if ((rc = hdd_servo_mode_expm(w, md->freq_hz, md->zeta, md->asd * 2 * md->zeta * om * om, ts, P, G, err)))
                goto fail;
            hdd_servo_normals(d->flutter_seed, stream_id(HDD_SERVO_SRC_FLUTTER, k), z, s->n);
            double sig = 1.0 / sqrt(2.0 * ts), x0 = 0, x1 = 0;
            for (size_t i = 0; i < s->n; i++) {
                fl[i] += x0;
                double e = sig * z[i];
                double n0 = P[0] * x0 + P[2] * x1 + G[0] * e;
                x1 = P[1] * x0 + P[3] * x1 + G[1] * e;
                x0 = n0;
            }
        }
    }

    /* sensor noise */
    double *no = s->src[HDD_SERVO_SRC_NOISE];
    if (d->noise_sigma > 0) {
        hdd_servo_normals(d->noise_seed, stream_id(HDD_SERVO_SRC_NOISE, 0), no, s->n);
        for (size_t i = 0; i < s->n; i++) no[i] *= d->noise_sigma;
    }
    for (int k = 0; k < HDD_SERVO_NSRC; k++)
        if (!hdd_all_finite(s->src[k], k == HDD_SERVO_SRC_FORCE ? s->nu : s->n)) {
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "the %s disturbance is not finite",
                               hdd_servo_source_name((hdd_servo_source)k));
            goto fail;
        }
    hdd_mem_free(al, z);
    hdd_expm_work_free(w);
    *out = s;
    return HDD_OK;
nomem:
    rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "out of memory for %zu disturbance samples", s->n);
fail:
    hdd_mem_free(al, z);
    hdd_expm_work_free(w);
    hdd_servo_dseq_free(s);
    return rc;
}
