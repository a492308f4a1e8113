/* estimate.c: auto and cross spectra by Welch's method (segments with overlap, a window,
 * averaged periodograms) or per impact hit (force and exponential windows), and the FRF
 * estimators H1, H2, Hv with coherence (Bendat & Piersol, Random Data, 4th ed., sections
 * 6.1, 7.2 and 11.5; Ewins, Modal Testing, section 3.10; docs/theory.md section 9).
 *
 * One FFTW r2c plan (FFTW_ESTIMATE, no wisdom) is made per estimate on arrays of its own and
 * destroyed before return; every workspace is allocated before the record loop. */
#include <complex.h>
#include <fftw3.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "frf_internal.h"

#define LINE_BLOCK 1024 /* lines between two polls of the cancel flag */

void hdd_frf_options_default(hdd_frf_options *o)
{
    memset(o, 0, sizeof *o);
    o->nfft = 1024;
    o->overlap = 0.5;
    o->window = HDD_FRF_WIN_HANN;
    o->estimator = HDD_FRF_H1;
    o->trigger = 0.1;
    o->fmin_hz = 0;
    o->fmax_hz = HUGE_VAL;
}

double hdd_frf_window_value(hdd_frf_window w, size_t i, size_t n)
{
    if (w == HDD_FRF_WIN_HANN) return 0.5 - 0.5 * cos(2.0 * acos(-1.0) * (double)i / (double)n);
    return 1.0;
}

void frf_free_names(const hdd_allocator *a, char **v, size_t n)
{
    if (!v) return;
    for (size_t k = 0; k < n; k++)
        hdd_mem_free(a, v[k]);
    hdd_mem_free(a, v);
}

void hdd_frf_set_free(hdd_frf_set *f)
{
    if (!f) return;
    const hdd_allocator a = f->alloc;
    hdd_mem_free(&a, f->freq_hz);
    frf_free_names(&a, f->resp_name, f->nresp);
    frf_free_names(&a, f->ref_name, f->nref);
    HDD_MEM_FREE_ALL(&a, f->resp_has_dof, f->ref_has_dof, f->resp_dof, f->ref_dof, f->H, f->coh, f->Gxx, f->Gxy, f->Gyy,
                     f);
}

void frf_summarise(const hdd_frf_set *s, size_t o, size_t i, frf_summary *out)
{
    hdd_frf_set_label(s, 0, o, out->resp, sizeof out->resp);
    hdd_frf_set_label(s, 1, i, out->ref, sizeof out->ref);
    double m = 0, mn = 1;
    for (size_t k = 0; k < s->nf; k++) {
        double c = s->coh[k + s->nf * (o + s->nresp * i)];
        m += c;
        if (c < mn) mn = c;
    }
    out->coh_mean = m / (double)s->nf;
    out->coh_min = mn;
}

void hdd_frf_set_label(const hdd_frf_set *f, int ref, size_t k, char *buf, size_t len)
{
    const int *has = ref ? f->ref_has_dof : f->resp_has_dof;
    const hdd_dof *d = ref ? f->ref_dof : f->resp_dof;
    char *const *nm = ref ? f->ref_name : f->resp_name;
    if (has && has[k])
        hdd_dof_format(&d[k], buf, len);
    else
        snprintf(buf, len, "%s", nm ? nm[k] : "?");
}

int hdd_frf_set_create(size_t nf, size_t nresp, size_t nref, int with_spectra, hdd_frf_set **out, hdd_error *err)
{
    return frf_set_create(nf, nresp, nref, with_spectra, hdd_error_allocator(err), out, err);
}

int frf_set_create(size_t nf, size_t nresp, size_t nref, int with_spectra, const hdd_allocator *ra, hdd_frf_set **out,
                   hdd_error *err)
{
    *out = NULL;
    hdd_frf_set *f = hdd_mem_calloc(ra, 1, sizeof *f);
    if (!f) return hdd_error_nomem(err);
    f->alloc = *ra;
    const hdd_allocator *a = &f->alloc;
    f->nf = nf;
    f->nresp = nresp;
    f->nref = nref;
    f->freq_hz = hdd_mem_calloc(a, nf, sizeof(double));
    f->resp_name = hdd_mem_calloc(a, nresp, sizeof(char *));
    f->ref_name = hdd_mem_calloc(a, nref, sizeof(char *));
    f->resp_has_dof = hdd_mem_calloc(a, nresp, sizeof(int));
    f->ref_has_dof = hdd_mem_calloc(a, nref, sizeof(int));
    f->resp_dof = hdd_mem_calloc(a, nresp, sizeof(hdd_dof));
    f->ref_dof = hdd_mem_calloc(a, nref, sizeof(hdd_dof));
    f->H = hdd_mem_calloc(a, nf * nresp * nref, sizeof(double complex));
    f->coh = hdd_mem_calloc(a, nf * nresp * nref, sizeof(double));
    int ok = f->freq_hz && f->resp_name && f->ref_name && f->resp_has_dof && f->ref_has_dof && f->resp_dof &&
             f->ref_dof && f->H && f->coh;
    if (ok && with_spectra) {
        f->Gxx = hdd_mem_calloc(a, nf * nref * nref, sizeof(double complex));
        f->Gxy = hdd_mem_calloc(a, nf * nref * nresp, sizeof(double complex));
        f->Gyy = hdd_mem_calloc(a, nf * nresp, sizeof(double));
        ok = f->Gxx && f->Gxy && f->Gyy;
    }
    if (!ok) {
        hdd_frf_set_free(f);
        return hdd_error_nomem(err);
    }
    *out = f;
    return 0;
}

/* Impact records: starts of complete records at the hits of force channel x (ns samples).
 * Returns the number of records; *rejected counts double hits (a second rise through the
 * trigger level within a record) and *skipped hits without a complete record. */
static size_t find_hits(const double *x, size_t ns, size_t nfft, size_t pre, double trigger, size_t *starts,
                        size_t maxrec, size_t *rejected, size_t *skipped)
{
    double peak = 0;
    for (size_t i = 0; i < ns; i++)
        if (fabs(x[i]) > peak) peak = fabs(x[i]);
    double thr = trigger * peak;
    size_t n = 0, i = 0;
    *rejected = *skipped = 0;
    int below = 1;
    if (!(peak > 0)) return 0;
    while (i < ns) {
        int above = fabs(x[i]) >= thr;
        if (above && below) {
            if (i < pre) {
                (*skipped)++;
                below = 0;
                i++;
                continue;
            }
            size_t st = i - pre;
            if (st + nfft > ns) {
                (*skipped)++;
                break;
            }
            /* end of the pulse, then any later rise inside the record is a double hit */
            size_t j = i;
            while (j < st + nfft && fabs(x[j]) >= thr)
                j++;
            int dbl = 0;
            for (; j < st + nfft; j++)
                if (fabs(x[j]) >= thr) {
                    dbl = 1;
                    break;
                }
            if (dbl)
                (*rejected)++;
            else if (n < maxrec)
                starts[n++] = st;
            i = st + nfft;
            below = fabs(x[i - 1]) < thr;
            continue;
        }
        below = !above;
        i++;
    }
    return n;
}

/* The options against the data: 0 or HDD_EINVAL / HDD_ENUMERIC with the reason. */
static int check_input(const hdd_frf_signals *s, size_t nref, size_t nresp, const hdd_frf_options *o, hdd_error *err)
{
    const size_t N = o->nfft, ns = s->ns;
    if (nref < 1 || nresp < 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "no reference or no response channel");
    if (N < 8) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "record length %zu: at least 8 samples", N);
    if (N > ns)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "record length %zu is longer than the data (%zu samples)", N,
                             ns);
    if (!(o->overlap >= 0 && o->overlap <= 0.95))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "overlap %g outside [0, 0.95]", o->overlap);
    if (o->estimator == HDD_FRF_H2 && nref > 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "H2 is defined for one reference; with %zu references use H1 or Hv", nref);
    if (o->impact && !(o->trigger > 0 && o->trigger < 1))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "trigger level %g outside (0, 1)", o->trigger);
    for (size_t c = 0; c < s->nch; c++)
        if (!hdd_all_finite(s->x + ns * c, ns))
            return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "channel '%s' holds a value that is not finite",
                                 s->name[c]);
    return HDD_OK;
}

/* The lines kmin..kmax of spacing df = fs / N inside [fmin_hz, fmax_hz] (never line 0). */
static int band_lines(const hdd_frf_signals *s, const hdd_frf_options *o, size_t *kmin, size_t *kmax, double *df,
                      hdd_error *err)
{
    const size_t N = o->nfft;
    *df = 1.0 / s->dt / (double)N;
    *kmin = (size_t)ceil(o->fmin_hz / *df - 1e-9);
    *kmax = N / 2;
    if (*kmin < 1) *kmin = 1;
    if (isfinite(o->fmax_hz) && o->fmax_hz / *df < (double)*kmax) *kmax = (size_t)floor(o->fmax_hz / *df + 1e-9);
    if (*kmin > *kmax)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the band [%g, %g] Hz holds no line of spacing %g Hz",
                             o->fmin_hz, o->fmax_hz, *df);
    return HDD_OK;
}

/* The records' first samples (*starts, the caller's: from err's allocator): Welch segments every
 * N - round(overlap N) samples, or one record per usable hit of the first reference. */
static int record_starts(const hdd_frf_signals *s, size_t ref0, const hdd_frf_options *o, size_t **starts,
                         size_t *nrec, size_t *rejected, size_t *skipped, hdd_error *err)
{
    const size_t N = o->nfft, ns = s->ns;
    size_t maxrec = (ns - N) / 1 + 1;
    size_t step = N - (size_t)floor(o->overlap * (double)N + 0.5);
    if (step < 1) step = 1;
    if (!o->impact) maxrec = (ns - N) / step + 1;
    *nrec = *rejected = *skipped = 0;
    *starts = hdd_mem_malloc(hdd_error_allocator(err), maxrec * sizeof(size_t));
    if (!*starts) return hdd_error_nomem(err);
    if (!o->impact) {
        for (size_t st = 0; st + N <= ns; st += step)
            (*starts)[(*nrec)++] = st;
        return HDD_OK;
    }
    double pre = o->pretrigger_s > 0 ? floor(o->pretrigger_s / s->dt + 0.5) : 0;
    *nrec = find_hits(s->x + ns * ref0, ns, N, (size_t)pre, o->trigger, *starts, maxrec, rejected, skipped);
    if (*nrec) return HDD_OK;
    hdd_mem_free(hdd_error_allocator(err), *starts);
    *starts = NULL;
    return hdd_error_set(err, HDD_EPARSE, NULL, 0,
                         "no usable hit in reference channel '%s' (trigger %g x max|force|, records of %zu "
                         "samples; %zu double hits rejected, %zu hits without a complete record)",
                         s->name[ref0], o->trigger, N, *rejected, *skipped);
}

/* Every array of one estimate, made before the record loop: the FFT's input, output and plan,
 * the two windows, the band spectra of the record's channels, and the per-line LAPACK work. */
typedef struct est_work {
    const hdd_allocator *a; /* the call's */
    size_t N, nf, nref, nr1;
    double *in;
    double complex *spec;
    double *wref, *wresp;
    double complex *X; /* nf x (nref + nresp): the record's band spectra, references first */
    double complex *A, *B;
    double *ev, *rwork;
    lapack_int lwork;
    double complex *work;
    fftw_plan plan;
} est_work;

static void est_work_free(est_work *w)
{
    if (w->plan) fftw_destroy_plan(w->plan);
    fftw_free(w->in);
    fftw_free(w->spec);
    HDD_MEM_FREE_ALL(w->a, w->wref, w->wresp, w->X, w->A, w->B, w->ev, w->rwork, w->work);
}

/* w must be zeroed with w->a set (est_work_free is then safe whatever this returns) */
static int est_work_init(est_work *w, size_t N, size_t nf, size_t nref, size_t nresp, hdd_error *err)
{
    const size_t nc = nref + nresp, nr1 = nref + 1;
    w->N = N;
    w->nf = nf;
    w->nref = nref;
    w->nr1 = nr1;
    w->in = fftw_alloc_real(N);
    w->spec = (double complex *)fftw_alloc_complex(N / 2 + 1);
    w->wref = hdd_mem_malloc(w->a, N * sizeof(double));
    w->wresp = hdd_mem_malloc(w->a, N * sizeof(double));
    w->X = hdd_mem_malloc(w->a, nc * nf * sizeof(double complex));
    w->A = hdd_mem_malloc(w->a, nr1 * nr1 * sizeof(double complex));
    w->B = hdd_mem_malloc(w->a, nref * nresp * sizeof(double complex));
    w->ev = hdd_mem_malloc(w->a, nr1 * sizeof(double));
    w->rwork = hdd_mem_malloc(w->a, (3 * nr1) * sizeof(double));
    w->lwork = (lapack_int)(4 * nr1 + 64);
    w->work = hdd_mem_malloc(w->a, (size_t)w->lwork * sizeof(double complex));
    if (!w->in || !w->spec || !w->wref || !w->wresp || !w->X || !w->A || !w->B || !w->ev || !w->rwork || !w->work)
        return hdd_error_nomem(err);
    w->plan = fftw_plan_dft_r2c_1d((int)N, w->in, (fftw_complex *)w->spec, FFTW_ESTIMATE);
    if (!w->plan) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "FFTW could not plan a transform of %zu points", N);
    return HDD_OK;
}

/* The windows of references and responses (Hann or none; impact: exponential on both, the force
 * window on the references); returns their power sum s2 of the spectral scaling. */
static double fill_windows(est_work *w, const hdd_frf_signals *s, const hdd_frf_options *o)
{
    double s2 = 0;
    for (size_t i = 0; i < w->N; i++) {
        if (o->impact) {
            double t = (double)i * s->dt;
            double e = o->exp_tau_s > 0 ? exp(-t / o->exp_tau_s) : 1.0;
            w->wresp[i] = e;
            w->wref[i] = (o->force_window_s > 0 && t >= o->force_window_s) ? 0.0 : e;
            s2 += 1.0;
        } else {
            w->wref[i] = w->wresp[i] = hdd_frf_window_value(o->window, i, w->N);
            s2 += w->wref[i] * w->wref[i];
        }
    }
    return s2;
}

/* One record from sample st: each channel detrended (optionally), windowed and transformed
 * into X, and its products added to the raw sums of Gxx, Gxy and Gyy. */
static void add_record(est_work *w, hdd_frf_set *f, const hdd_frf_signals *s, const size_t *ref, const size_t *resp,
                       size_t nresp, size_t st, size_t kmin, int detrend)
{
    const size_t N = w->N, nf = w->nf, nref = w->nref, nc = nref + nresp;
    for (size_t c = 0; c < nc; c++) {
        const double *x = s->x + s->ns * (c < nref ? ref[c] : resp[c - nref]) + st;
        const double *win = c < nref ? w->wref : w->wresp;
        double mean = 0;
        if (detrend) {
            for (size_t i = 0; i < N; i++)
                mean += x[i];
            mean /= (double)N;
        }
        for (size_t i = 0; i < N; i++)
            w->in[i] = (x[i] - mean) * win[i];
        fftw_execute(w->plan);
        memcpy(w->X + nf * c, w->spec + kmin, nf * sizeof(double complex));
    }
    const double complex *X = w->X;
    for (size_t j = 0; j < nref; j++)
        for (size_t i = 0; i < nref; i++) {
            double complex *g = f->Gxx + nf * (i + nref * j);
            const double complex *xi = X + nf * i, *xj = X + nf * j;
            for (size_t k = 0; k < nf; k++)
                g[k] += conj(xi[k]) * xj[k];
        }
    for (size_t q = 0; q < nresp; q++) {
        const double complex *y = X + nf * (nref + q);
        for (size_t i = 0; i < nref; i++) {
            double complex *g = f->Gxy + nf * (i + nref * q);
            const double complex *xi = X + nf * i;
            for (size_t k = 0; k < nf; k++)
                g[k] += conj(xi[k]) * y[k];
        }
        double *g = f->Gyy + nf * q;
        for (size_t k = 0; k < nf; k++)
            g[k] += creal(y[k]) * creal(y[k]) + cimag(y[k]) * cimag(y[k]);
    }
}

/* The one-sided spectral densities from the raw sums (2 / (fs s2 nrec), 1 at the Nyquist line)
 * and the lines' frequencies. */
static void scale_spectra(hdd_frf_set *f, size_t N, size_t kmin, double df, double fs, double s2, size_t nrec)
{
    const size_t nf = f->nf, nref = f->nref, nresp = f->nresp;
    for (size_t k = 0; k < nf; k++) {
        size_t line = kmin + k;
        f->freq_hz[k] = (double)line * df;
        double scale = ((N % 2 == 0 && line == N / 2) ? 1.0 : 2.0) / (fs * s2 * (double)nrec);
        for (size_t q = 0; q < nref * nref; q++)
            f->Gxx[k + nf * q] *= scale;
        for (size_t q = 0; q < nref * nresp; q++)
            f->Gxy[k + nf * q] *= scale;
        for (size_t q = 0; q < nresp; q++)
            f->Gyy[k + nf * q] *= scale;
    }
}

/* Line k with one reference: H1 = Gxy / Gxx, H2 = Gyy / Gyx, or Hv, and the coherence. */
static int estimate_line_one_ref(hdd_frf_set *f, size_t k, const hdd_frf_signals *s, const size_t *resp,
                                 hdd_frf_estimator est, hdd_error *err)
{
    const size_t nf = f->nf, nresp = f->nresp;
    const double fk = f->freq_hz[k];
    double gxx = creal(f->Gxx[k]);
    if (!(gxx > 0)) return hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "the reference's spectrum is zero at %g Hz", fk);
    for (size_t q = 0; q < nresp; q++) {
        double complex gxy = f->Gxy[k + nf * q];
        double gyy = f->Gyy[k + nf * q], a2 = creal(gxy * conj(gxy));
        double complex h;
        if (est == HDD_FRF_H1)
            h = gxy / gxx;
        else {
            if (!(a2 > 0))
                return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                                     "the cross spectrum of '%s' is zero at %g Hz (H2/Hv undefined)", s->name[resp[q]],
                                     fk);
            if (est == HDD_FRF_H2)
                h = gyy / conj(gxy);
            else { /* Hv = (Gyy - Gxx + sqrt(D)) / (2 Gyx), D = (Gxx - Gyy)^2 + 4 |Gxy|^2, in the
                      form without cancellation when Gxx > Gyy */
                double sd = sqrt((gxx - gyy) * (gxx - gyy) + 4 * a2);
                h = gxx >= gyy ? 2 * gxy / (sd + gxx - gyy) : (gyy - gxx + sd) / (2 * conj(gxy));
            }
        }
        f->H[k + nf * q] = h;
        f->coh[k + nf * q] = gyy > 0 ? a2 / (gxx * gyy) : 0;
    }
    return HDD_OK;
}

/* Line k with several references: H1^T = Gxx^{-1} Gxy (Hermitian positive definite: Cholesky)
 * and the multiple coherence; Hv: the eigenvector of the least eigenvalue of [Gxx Gxy; Gyx Gyy]
 * per response (total least squares). */
static int estimate_line_refs(est_work *w, hdd_frf_set *f, size_t k, hdd_frf_estimator est, hdd_error *err)
{
    const size_t nf = f->nf, nref = f->nref, nresp = f->nresp, nr1 = w->nr1;
    const double fk = f->freq_hz[k];
    double complex *A = w->A, *B = w->B;
    for (size_t j = 0; j < nref; j++)
        for (size_t i = 0; i < nref; i++)
            A[i + nref * j] = f->Gxx[k + nf * (i + nref * j)];
    for (size_t q = 0; q < nresp; q++)
        for (size_t i = 0; i < nref; i++)
            B[i + nref * q] = f->Gxy[k + nf * (i + nref * q)];
    lapack_int info = LAPACKE_zposv_work(LAPACK_COL_MAJOR, 'U', (lapack_int)nref, (lapack_int)nresp, A,
                                         (lapack_int)nref, B, (lapack_int)nref);
    if (info != 0)
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0,
                             "the references' cross-spectral matrix is singular at %g Hz: the %zu references are not "
                             "independent (correlated or identical excitation)",
                             fk, nref);
    for (size_t q = 0; q < nresp; q++) {
        double gyy = f->Gyy[k + nf * q], pred = 0;
        for (size_t i = 0; i < nref; i++) {
            f->H[k + nf * (q + nresp * i)] = B[i + nref * q];
            pred += creal(conj(f->Gxy[k + nf * (i + nref * q)]) * B[i + nref * q]);
        }
        double mc = gyy > 0 ? pred / gyy : 0;
        for (size_t i = 0; i < nref; i++)
            f->coh[k + nf * (q + nresp * i)] = mc;
    }
    if (est != HDD_FRF_HV) return HDD_OK;
    for (size_t q = 0; q < nresp; q++) {
        for (size_t j = 0; j < nref; j++)
            for (size_t i = 0; i < nref; i++)
                A[i + nr1 * j] = f->Gxx[k + nf * (i + nref * j)];
        for (size_t i = 0; i < nref; i++) {
            A[i + nr1 * nref] = f->Gxy[k + nf * (i + nref * q)];
            A[nref + nr1 * i] = conj(f->Gxy[k + nf * (i + nref * q)]);
        }
        A[nref + nr1 * nref] = f->Gyy[k + nf * q];
        info = LAPACKE_zheev_work(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)nr1, A, (lapack_int)nr1, w->ev, w->work,
                                  w->lwork, w->rwork);
        double complex last = A[nref];
        if (info != 0 || !(cabs(last) > 1e-12))
            return hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "Hv: no finite total-least-squares FRF at %g Hz", fk);
        for (size_t i = 0; i < nref; i++)
            f->H[k + nf * (q + nresp * i)] = -A[i] / last;
    }
    return HDD_OK;
}

/* The channels' names and DOFs into the set (a reference's DOF given by the caller first). */
static int name_channels(hdd_frf_set *f, const hdd_frf_signals *s, const size_t *ref, const hdd_dof *ref_dof,
                         const int *ref_has_dof, const size_t *resp, hdd_error *err)
{
    for (size_t i = 0; i < f->nref; i++) {
        if (!(f->ref_name[i] = hdd_mem_strdup(&f->alloc, s->name[ref[i]])))
            return hdd_error_nomem(err);
        if (ref_has_dof && ref_has_dof[i]) {
            f->ref_has_dof[i] = 1;
            f->ref_dof[i] = ref_dof[i];
        } else if (s->has_dof[ref[i]]) {
            f->ref_has_dof[i] = 1;
            f->ref_dof[i] = s->dof[ref[i]];
        }
    }
    for (size_t q = 0; q < f->nresp; q++) {
        if (!(f->resp_name[q] = hdd_mem_strdup(&f->alloc, s->name[resp[q]])))
            return hdd_error_nomem(err);
        f->resp_has_dof[q] = s->has_dof[resp[q]];
        f->resp_dof[q] = s->dof[resp[q]];
    }
    return HDD_OK;
}

int hdd_frf_estimate(const hdd_frf_signals *s, const size_t *ref, const hdd_dof *ref_dof, const int *ref_has_dof,
                     size_t nref, const size_t *resp, size_t nresp, const hdd_frf_options *o, hdd_frf_set **out,
                     hdd_error *err)
{
    return frf_estimate(s, ref, ref_dof, ref_has_dof, nref, resp, nresp, o, hdd_error_allocator(err), out, err);
}

int frf_estimate(const hdd_frf_signals *s, const size_t *ref, const hdd_dof *ref_dof, const int *ref_has_dof,
                 size_t nref, const size_t *resp, size_t nresp, const hdd_frf_options *o, const hdd_allocator *ra,
                 hdd_frf_set **out, hdd_error *err)
{
    *out = NULL;
    const size_t N = o->nfft;
    size_t kmin, kmax, nrec, rejected, skipped, *starts = NULL;
    double df;
    int rc = check_input(s, nref, nresp, o, err);
    if (!rc) rc = band_lines(s, o, &kmin, &kmax, &df, err);
    if (!rc) rc = record_starts(s, ref[0], o, &starts, &nrec, &rejected, &skipped, err);
    if (rc) return rc;
    const size_t nf = kmax - kmin + 1;
    hdd_frf_set *f = NULL;
    est_work w;
    memset(&w, 0, sizeof w);
    w.a = hdd_error_allocator(err);
    rc = frf_set_create(nf, nresp, nref, 1, ra, &f, err);
    if (!rc) rc = est_work_init(&w, N, nf, nref, nresp, err);
    if (!rc) {
        const double s2 = fill_windows(&w, s, o);
        for (size_t r = 0; !rc && r < nrec; r++) {
            if (o->cancel && *o->cancel)
                rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted at record %zu of %zu", r + 1, nrec);
            else add_record(&w, f, s, ref, resp, nresp, starts[r], kmin, o->detrend_mean);
        }
        f->navg = nrec;
        f->exp_tau_s = o->impact && o->exp_tau_s > 0 ? o->exp_tau_s : 0;
        if (!rc) scale_spectra(f, N, kmin, df, 1.0 / s->dt, s2, nrec);
    }
    /* the estimators, line by line */
    for (size_t k = 0; !rc && k < nf; k++) {
        if (k % LINE_BLOCK == 0 && o->cancel && *o->cancel) {
            rc = hdd_error_set(err, HDD_EINTR, NULL, 0, "interrupted at line %zu of %zu", k + 1, nf);
            break;
        }
        rc = nref == 1 ? estimate_line_one_ref(f, k, s, resp, o->estimator, err)
                       : estimate_line_refs(&w, f, k, o->estimator, err);
    }
    if (!rc) rc = name_channels(f, s, ref, ref_dof, ref_has_dof, resp, err);
    if (!rc) {
        f->rejected_hits = rejected;
        f->skipped_hits = skipped;
        if (!hdd_all_finite((const double *)f->H, 2 * nf * nresp * nref))
            rc = hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "the FRF estimate is not finite");
    }
    est_work_free(&w);
    hdd_mem_free(hdd_error_allocator(err), starts);
    if (rc) {
        hdd_frf_set_free(f);
        return rc;
    }
    *out = f;
    return 0;
}
