/* loop_nrpe.c: the NRPE predicted from the disturbance spectra through the closed loop
 * (docs/theory.md section 8.10). The closed loop's inputs are independent white sequences at
 * Ts: the force per Tu phase (variance force_asd^2 / (2 Tu) each: white per Tu sample, kept
 * per phase by the lifting), the sensor noise (noise_sigma^2) and one unit-PSD input per flutter
 * mode (1 / (2 Ts): white of one-sided PSD 1/Hz held over a sample). The PES variance of each
 * source is computed twice:
 *   - Lyapunov: X = A X A^T + B W_s B^T, var_s = C X C^T + D W_s D^T (hdd_dlti_covariance);
 *   - spectral: var_s = (1/pi) int_0^pi sum_{j in s} |H_j(e^{j theta})|^2 W_j d theta, the
 *     trapezoid rule on a uniform grid (the integrand is smooth and 2 pi-periodic, so the rule
 *     converges geometrically once the grid resolves the lightest-damped closed-loop pole).
 * The integrand times 2 Ts is the one-sided PSD of the predicted NRPE (per Hz, f = theta /
 * (2 pi Ts)): hdd_servo_loop_nrpe_psd evaluates it at any frequencies, for the overlay on the
 * simulated NRPE's Welch spectrum.
 * In the time domain the same number is the NRPE 3 sigma that the budget estimates from a long
 * run (Astrom and Wittenmark, Computer-Controlled Systems, section 10.4). */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "loop_internal.h"

/* The closed loop's random inputs: source and per-sample variance of input j (src -1: the
 * reference input, no disturbance). */
typedef struct nrpe_inputs {
    size_t M;
    int *src;
    double *Wd;
    double complex *H;
    hdd_dlti_fr *fr;
    hdd_allocator alloc; /* of the call that made them (temporaries) */
} nrpe_inputs;

static void inputs_free(nrpe_inputs *in)
{
    hdd_dlti_fr_free(in->fr);
    HDD_MEM_FREE_ALL(&in->alloc, in->src, in->Wd, in->H);
}

static int inputs_create(const hdd_servo_loop *l, nrpe_inputs *in, hdd_error *err)
{
    memset(in, 0, sizeof *in);
    size_t M = l->closed->m, m = l->m;
    in->M = M;
    in->alloc = *hdd_error_allocator(err);
    in->Wd = hdd_mem_calloc(&in->alloc, M, sizeof(double));
    in->src = hdd_mem_calloc(&in->alloc, M, sizeof(int));
    in->H = hdd_mem_calloc(&in->alloc, M, sizeof(double complex));
    if (!in->Wd || !in->src || !in->H) {
        inputs_free(in);
        return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
    }
    for (size_t j = 0; j < M; j++) {
        in->src[j] = -1;
        if (j >= 1 && j <= m) {
            in->src[j] = HDD_SERVO_SRC_FORCE;
            in->Wd[j] = l->w_force;
        } else if (j == m + 1) {
            in->src[j] = HDD_SERVO_SRC_NOISE;
            in->Wd[j] = l->w_noise;
        } else if (j > m + 1) {
            in->src[j] = HDD_SERVO_SRC_FLUTTER;
            in->Wd[j] = l->w_flutter;
        }
    }
    /* the evaluator on the random inputs only (the reference input r, column 0, carries no
     * disturbance), in the modal form (dlti.h: O(n M) per frequency, within HDD_DLTI_MODAL_RTOL) */
    hdd_dlti *g = NULL;
    int rc = hdd_dlti_create(l->closed->n, M - 1, 1, l->ts, &g, err);
    if (!rc) {
        size_t n = g->n;
        memcpy(g->A, l->closed->A, n * n * sizeof(double));
        memcpy(g->B, l->closed->B + n, n * (M - 1) * sizeof(double));
        memcpy(g->C, l->closed->C, n * sizeof(double));
        memcpy(g->D, l->closed->D + 1, (M - 1) * sizeof(double));
        rc = hdd_dlti_fr_create_modal(g, 0, 0, &in->fr, err);
    }
    hdd_dlti_free(g);
    if (rc) inputs_free(in);
    return rc;
}

/* sum_j |H_j(e^{j theta})|^2 W_j per source into v[HDD_SERVO_NSRC] (added, weight wt) */
static int integrand(nrpe_inputs *in, double theta, double ts, double wt, double *v, hdd_error *err)
{
    if (hdd_dlti_fr_eval(in->fr, theta / ts, in->H) != HDD_OK)
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "servo loop: closed-loop pole on the unit circle");
    for (size_t j = 1; j < in->M; j++) /* H[j - 1]: input j of the closed loop */
        if (in->src[j] >= 0) {
            double a = cabs(in->H[j - 1]);
            v[in->src[j]] += wt * a * a * in->Wd[j];
        }
    return HDD_OK;
}

int hdd_servo_loop_nrpe(hdd_servo_loop *l, const hdd_servo_loop_opts *opts, hdd_error *err)
{
    const hdd_dlti *cl = l->closed;
    size_t M = cl->m;
    nrpe_inputs in;
    int rc = inputs_create(l, &in, err);
    if (rc) return rc;
    double *W = hdd_mem_calloc(hdd_error_allocator(err), M * M, sizeof(double));
    if (!W) {
        rc = hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
        goto done;
    }
    double vl[HDD_SERVO_NSRC] = {0}, vs[HDD_SERVO_NSRC] = {0};
    for (int s = 0; s < HDD_SERVO_NSRC; s++) {
        int any = 0;
        memset(W, 0, M * M * sizeof(double));
        for (size_t j = 0; j < M; j++)
            if (in.src[j] == s && in.Wd[j] > 0) {
                W[j + M * j] = in.Wd[j];
                any = 1;
            }
        if (!any) continue;
        double Y;
        if ((rc = hdd_dlti_covariance(cl, W, &Y, NULL, NULL, err))) goto done;
        vl[s] = Y;
    }
    double tl = 0;
    for (int s = 0; s < HDD_SERVO_NSRC; s++) {
        l->nrpe3_lyap[s] = 3 * sqrt(vl[s] > 0 ? vl[s] : 0);
        tl += vl[s] > 0 ? vl[s] : 0;
    }
    l->nrpe3_lyap_total = 3 * sqrt(tl);
    /* the spectral cross-check (trapezoid on N + 1 points of [0, pi]), unless switched off */
    if (opts && opts->no_spectral) {
        for (int s = 0; s < HDD_SERVO_NSRC; s++) l->nrpe3_spec[s] = NAN;
        l->nrpe3_spec_total = NAN;
    } else {
        size_t N = opts && opts->nspectral ? opts->nspectral : HDD_SERVO_LOOP_NSPECTRAL;
        if (N < 16) N = 16;
        for (size_t k = 0; k <= N && !rc; k++)
            rc = integrand(&in, M_PI * (double)k / (double)N, l->ts, (k == 0 || k == N) ? 0.5 : 1.0, vs, err);
        if (rc) goto done;
        double tsp = 0;
        for (int s = 0; s < HDD_SERVO_NSRC; s++) {
            vs[s] /= (double)N; /* (1/pi) sum wt |H|^2 W dtheta, dtheta = pi / N */
            l->nrpe3_spec[s] = 3 * sqrt(vs[s]);
            tsp += vs[s];
        }
        l->nrpe3_spec_total = 3 * sqrt(tsp);
        if (!isfinite(l->nrpe3_spec_total))
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "servo loop: the NRPE prediction is not finite");
    }
    if (!rc && !isfinite(l->nrpe3_lyap_total))
        rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "servo loop: the NRPE prediction is not finite");
done:
    hdd_mem_free(hdd_error_allocator(err), W);
    inputs_free(&in);
    return rc;
}

int hdd_servo_loop_nrpe_psd(const hdd_servo_loop *l, const double *freq_hz, size_t n, double *psd, double *psd_src,
                            hdd_error *err)
{
    if (!l->stable || !l->closed)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo loop: no NRPE spectrum of an unstable loop");
    nrpe_inputs in;
    int rc = inputs_create(l, &in, err);
    if (rc) return rc;
    const double nyq = 0.5 / l->ts;
    for (size_t k = 0; k < n && !rc; k++) {
        if (!(freq_hz[k] >= 0 && freq_hz[k] <= nyq * (1 + 1e-12))) {
            rc = hdd_error_set(err, HDD_EINVAL, NULL, 0, "servo loop: %g Hz is outside [0, %g] Hz (the PES band)",
                               freq_hz[k], nyq);
            break;
        }
        double v[HDD_SERVO_NSRC] = {0};
        /* one-sided PSD per Hz: var = int_0^{1/(2 Ts)} 2 Ts sum |H|^2 W df */
        rc = integrand(&in, 2 * M_PI * freq_hz[k] * l->ts, l->ts, 2 * l->ts, v, err);
        double t = 0;
        for (int s = 0; s < HDD_SERVO_NSRC; s++) {
            t += v[s];
            if (psd_src) psd_src[k * HDD_SERVO_NSRC + (size_t)s] = v[s];
        }
        psd[k] = t;
    }
    inputs_free(&in);
    return rc;
}
