/* frf.h: frequency response functions from measured time histories (experimental modal
 * analysis, step one): channels read from CSV or Universal File Format dataset 58 files,
 * Welch-averaged auto and cross spectra with overlap (rectangular or Hann window), impact
 * records cut per hit with the force and exponential windows, and the H1, H2 and Hv
 * estimators with ordinary (one reference) or multiple (several references, MIMO)
 * coherence. Equations and sources in docs/theory.md section 9 (Bendat & Piersol, Random
 * Data; Ewins, Modal Testing); user documentation in docs/ema.md.
 *
 * FFTs are FFTW3 real-to-complex transforms: one plan per estimate, made with
 * fftw_plan_dft_r2c_1d(FFTW_ESTIMATE) on arrays owned by the estimate and destroyed with it
 * (those two arrays come from fftw_alloc_real/_complex, for FFTW's SIMD alignment, and FFTW's
 * planner allocates its own memory: neither goes through the context's allocator).
 * No wisdom is imported or exported and nothing global of FFTW is changed, so a host
 * program's own FFTW use is not disturbed. FFTW's rule applies: its planner (plan creation
 * and destruction) is not thread-safe, executing a plan is; a host that plans FFTW
 * transforms on several threads at once must serialise the calls into this module that
 * create or free an estimate (hdd_frf_estimate, hdd_frf_set_free do not execute other
 * threads' plans; they plan and destroy their own).
 *
 * Spectral density convention (Bendat & Piersol eq. 5.67, one-sided): for channels a, b
 * with windowed segments a_k, b_k of length N, window w, sample rate fs,
 *     G_ab(f) = (2 / (fs sum w^2)) * mean_k conj(A_k(f)) B_k(f),
 * the factor 2 omitted at 0 Hz and at the Nyquist line, which is scipy.signal.csd's
 * convention (scaling='density', onesided). FRF arrays are complex, receptance-like in the
 * units of response per unit reference.
 */
#ifndef HDDYN_FRF_H
#define HDDYN_FRF_H

#ifndef __cplusplus
#include <complex.h> /* for the sources; the prototypes use C99 double _Complex */
#endif
#include <stddef.h>
#include <stdio.h>

#include "hddyn/core.h"
#include "hddyn/io.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Degrees of freedom: node number and direction, written "3z", "12y", "7-x", "5rz". ---- */
typedef struct hdd_dof {
    long node; /* >= 1 */
    int dir;   /* 1..6 for +x, +y, +z, +rx, +ry, +rz; negative for the opposite sense; the
                  Universal File Format's direction codes */
} hdd_dof;

/* Parses a DOF label. Returns 0, or HDD_EPARSE when s is not one. */
int hdd_dof_parse(const char *s, hdd_dof *d);
/* Writes the label of d ("3z", "7-x") into buf. */
void hdd_dof_format(const hdd_dof *d, char *buf, size_t len);
/* 1 when a and b are the same node and the same axis (either sense); *sign is +1 or -1
 * (the relative sense) when they are. */
int hdd_dof_same_axis(const hdd_dof *a, const hdd_dof *b, int *sign);

/* ---- Time histories ---- */
#define HDD_FRF_MAX_CHANNELS 4096
#define HDD_FRF_MAX_SAMPLES ((size_t)1 << 28) /* per channel */

typedef struct hdd_frf_signals {
    size_t nch, ns; /* channels, samples per channel */
    double dt;      /* sampling interval, s */
    double t0;      /* time of the first sample, s */
    char **name;    /* channel names (CSV header, or the DOF label of a UFF record) */
    int *has_dof;   /* 1 when name is a DOF label (then dof[c] holds it) */
    hdd_dof *dof;
    double *x; /* x[i + ns * c]: sample i of channel c */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_frf_signals;

/* Reads time histories (the set and its arrays from err's allocator): a CSV file whose first
 * column is time_s (uniform: every interval within 1e-6 of the mean interval, relative) and whose
 * other columns are channels, or a Universal File Format file of dataset 58 time records (function
 * type 1, every record the same length and sampling). The format is recognised from the content.
 * Errors name the file and the line (CSV) or the record and line (UFF): HDD_EPARSE; HDD_ELIMIT for
 * sizes over the limits above; HDD_EIO when the file cannot be read. */
int hdd_frf_signals_read(const char *path, hdd_frf_signals **out, hdd_error *err);
void hdd_frf_signals_free(hdd_frf_signals *s);
/* Index of the channel called name, or -1. */
long hdd_frf_signals_find(const hdd_frf_signals *s, const char *name);

/* ---- Estimation ---- */
typedef enum hdd_frf_estimator { HDD_FRF_H1 = 0, HDD_FRF_H2, HDD_FRF_HV } hdd_frf_estimator;
typedef enum hdd_frf_window { HDD_FRF_WIN_RECT = 0, HDD_FRF_WIN_HANN } hdd_frf_window;

typedef struct hdd_frf_options {
    size_t nfft;                 /* segment (record) length in samples, >= 8; default 1024 */
    double overlap;              /* Welch overlap fraction in [0, 0.95]; default 0.5 */
    hdd_frf_window window;       /* Welch window; default Hann (periodic, as scipy's get_window) */
    hdd_frf_estimator estimator; /* default H1 */
    int detrend_mean;            /* subtract each segment's mean before windowing; default 0 */
    /* impact testing: records start at each hit of the first reference instead of Welch segments */
    int impact;              /* default 0 */
    double trigger;          /* hit: |force| rises through trigger x max|force| (0, 1); default 0.1 */
    double pretrigger_s;     /* record starts this long before the hit; default 0 */
    double force_window_s;   /* force window: reference channels kept for this long after the record
                                start, zero after; <= 0 keeps the whole record */
    double exp_tau_s;        /* exponential window exp(-t/tau) on every channel of the record (adds
                                1/tau to every pole's decay rate; docs/ema.md); <= 0: none */
    double fmin_hz, fmax_hz; /* band of the lines kept (0 Hz is never kept); default 0, HUGE_VAL */
    const volatile hdd_cancel_flag *cancel; /* polled per record and per block of lines (NULL: never):
                                               nonzero stops hdd_frf_estimate with HDD_EINTR, no set */
} hdd_frf_options;

void hdd_frf_options_default(hdd_frf_options *o);

/* An FRF matrix (nresp responses x nref references) on nf lines. Arrays are owned by the set. */
typedef struct hdd_frf_set {
    size_t nf, nresp, nref;
    size_t navg;     /* segments or hits averaged (0 when read from a file) */
    double *freq_hz; /* nf lines */
    char **resp_name, **ref_name;
    int *resp_has_dof, *ref_has_dof;
    hdd_dof *resp_dof, *ref_dof;
    double _Complex *H; /* H[f + nf * (o + nresp * i)]: response o, reference i */
    double *coh;       /* same layout: ordinary coherence with one reference, the multiple
                          coherence of response o on all references with several; NULL
                          when not known (read from a file without coherence) */
    /* spectra of the estimate (NULL when read from a file): */
    double _Complex *Gxx;  /* Gxx[f + nf * (i + nref * j)] = G_{x_i x_j} */
    double _Complex *Gxy;  /* Gxy[f + nf * (i + nref * o)] = G_{x_i y_o} */
    double *Gyy;          /* Gyy[f + nf * o] */
    double exp_tau_s;     /* exponential window time constant used (0: none) */
    size_t rejected_hits; /* impact: double hits left out */
    size_t skipped_hits;  /* impact: hits without a complete record */
    hdd_allocator alloc;  /* the allocator its arrays came from (set by the library; read-only) */
} hdd_frf_set;

/* Estimates the FRFs of the responses resp[0..nresp-1] on the references ref[0..nref-1]
 * (channel indices of s; ref_dof[i] with ref_has_dof[i] tells where reference i acts, NULL
 * arrays: the channel's own label if it is one). Errors: HDD_EINVAL for options out of range
 * or a record longer than the data, H2 with several references (use H1 or Hv), no hit found
 * in impact mode (HDD_EPARSE, naming the channel); HDD_ESINGULAR when the references'
 * cross-spectral matrix is singular at a line (references not independent: the message names
 * the frequency); HDD_ENUMERIC for data that are not finite. The set and the temporaries come
 * from err's allocator, except the FFT's two arrays (top of this header). */
int hdd_frf_estimate(const hdd_frf_signals *s, const size_t *ref, const hdd_dof *ref_dof, const int *ref_has_dof,
                     size_t nref, const size_t *resp, size_t nresp, const hdd_frf_options *o, hdd_frf_set **out,
                     hdd_error *err);
void hdd_frf_set_free(hdd_frf_set *f);
/* Creates a zeroed set of nf lines, nresp x nref (names NULL, has_dof 0, coh allocated), with the
 * spectra arrays when with_spectra, from err's allocator: for FRFs made by a program (synthesis,
 * tests). Names are strings owned by the set, from its allocator: set them with
 * hdd_mem_strdup(&set->alloc, ...); an array replaced or dropped (coh = NULL) is freed with
 * hdd_mem_free(&set->alloc, ...). Returns 0 or HDD_ENOMEM. */
int hdd_frf_set_create(size_t nf, size_t nresp, size_t nref, int with_spectra, hdd_frf_set **out, hdd_error *err);

/* Window value of w for sample i of n (periodic Hann: 0.5 - 0.5 cos(2 pi i / n)). */
double hdd_frf_window_value(hdd_frf_window w, size_t i, size_t n);

/* Column label of response o or reference i: the DOF label if it has one, else the name. */
void hdd_frf_set_label(const hdd_frf_set *f, int ref, size_t k, char *buf, size_t len);

/* frf.csv: freq_hz, then per FRF H_<resp>_<ref>_re,H_<resp>_<ref>_im, then coh_<resp>_<ref>
 * (reference-major: all responses of reference 1 first). */
int hdd_frf_write_csv(FILE *f, const hdd_frf_set *set);
/* spectra.csv: freq_hz, then G_<a>_<b>_re,_im for the reference pairs (i <= j), the
 * reference-response pairs and the response auto spectra (real). */
int hdd_frf_write_spectra_csv(FILE *f, const hdd_frf_set *set);
/* frf.uff: one dataset 58 record per FRF (function type 4), complex double (or single when
 * `single`), ASCII or binary 58b in the chosen byte order. An exponential window's time
 * constant is kept in ID line 4 as "exp_window_tau_s=<value>". */
int hdd_frf_write_uff(FILE *f, const hdd_frf_set *set, int binary, int single, int big_endian, hdd_error *err);
/* Reads FRFs (the set from err's allocator) from frf.csv (the layout above; coherence columns
 * optional) or a UFF file of dataset 58 records of function type 4 (FRF). Errors with file and
 * line or record: HDD_EPARSE; HDD_EIO. Lines must be uniform or not, as given; the frequency
 * column must increase. */
int hdd_frf_set_read(const char *path, hdd_frf_set **out, hdd_error *err);

/* ---- The `hddyn frf` job: scenario keys -> read -> estimate -> write. ---- */
extern const hdd_key_spec hdd_frf_keys[];
extern const size_t hdd_frf_nkeys;

typedef struct hdd_frf_job hdd_frf_job;

/* Reads the data file and binds the references: refs[k] is "NAME" or "NAME@DOF" (NAME a
 * channel of the data file). Every channel that is not a reference and whose name is a DOF
 * label is a response; other channels are left out (hdd_frf_job_print names them). Errors name the data file and line,
 * the --ref argument or the scenario key: HDD_EPARSE (exit 2). Computes nothing yet. */
int hdd_frf_job_create(const hdd_scenario *sc, const char *data_path, const char *const *refs, size_t nrefs,
                       hdd_frf_job **out, hdd_error *err);
/* Estimates the FRFs (hdd_frf_estimate). cancel (caller-owned, may be NULL: never) is polled per
 * record (segment or hit) and per block of lines: nonzero stops the run with HDD_EINTR and no
 * result (hdd_frf_job_write: HDD_EINVAL, as before a run). */
int hdd_frf_job_run(hdd_frf_job *job, const volatile hdd_cancel_flag *cancel, hdd_error *err);
/* frf.csv, frf.uff, summary.json, frf_mag/frf_phase/coherence plots, spectra.csv if asked. */
int hdd_frf_job_write(const hdd_frf_job *job, hdd_outset *os, hdd_error *err);
const hdd_frf_set *hdd_frf_job_result(const hdd_frf_job *job);
void hdd_frf_job_print(const hdd_frf_job *job, FILE *f);
void hdd_frf_job_free(hdd_frf_job *job);

#ifdef __cplusplus
}
#endif
#endif
