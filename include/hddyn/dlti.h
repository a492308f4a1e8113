/* dlti.h: real linear time-invariant state-space systems, discrete (and continuous as the input
 * to the discretisation), for the frequency-domain analysis of sampled loops.
 *
 *     x[k+1] = A x[k] + B u[k],   y[k] = C x[k] + D u[k]        (ts > 0: sample time, s)
 *     x'     = A x    + B u,      y    = C x    + D u           (ts == 0: continuous)
 *
 * Arrays are column-major with leading dimensions n (A, B) and p (C, D). The module gives the
 * exact zero-order-hold discretisation with a fractional input delay, series connection,
 * feedback with exogenous inputs, the m-times hold / decimate lifting of a fast-rate system to
 * the slow rate (with held and lifted inputs), frequency responses at z = exp(j w ts) through a
 * Hessenberg form, poles and stability, all gain and phase crossovers of a SISO loop with their
 * margins, the peak of the sensitivity, and the output covariance under white noise by the
 * discrete Lyapunov equation (SLICOT SB03MD). The equations are in docs/theory.md
 * ("Servo: the sampled loop in the frequency domain"); sources: G. F. Franklin, J. D. Powell and
 * M. L. Workman, Digital Control of Dynamic Systems, 3rd ed., 1998; K. J. Astrom and
 * B. Wittenmark, Computer-Controlled Systems, 3rd ed., 1997.
 *
 * The header does not include <complex.h> (its macro I would clash with identifiers such as fe.h's
 * inertia array I); the complex arguments are C99's double _Complex.
 *
 * Every function that makes a system returns a new object through *out (the caller frees it
 * with hdd_dlti_free); inputs are const and never kept. A new object's arrays, and a call's
 * temporaries, come from the allocator of the call's err (docs/api.md, "Memory"); the object
 * records it and its _free releases through it. Status: 0, HDD_EINVAL (dimensions,
 * sample times that do not match, a negative delay), HDD_ENOMEM, HDD_ENUMERIC (a value not
 * finite), HDD_ESINGULAR (an algebraic loop that cannot be solved), HDD_ELAPACK, HDD_EUNSTABLE
 * (a variance asked of an unstable system), with detail in err.
 */
#ifndef HDDYN_DLTI_H
#define HDDYN_DLTI_H

#include <stddef.h>

#include "hddyn/core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hdd_dlti {
    size_t n, m, p; /* states, inputs, outputs (n may be 0: a static gain) */
    double ts;      /* sample time [s]; 0 for a continuous system */
    double *A;      /* n x n */
    double *B;      /* n x m */
    double *C;      /* p x n */
    double *D;      /* p x m */
    hdd_allocator alloc; /* the allocator its arrays came from (set by the library; read-only) */
} hdd_dlti;

/* A zero system of the given size (m, p >= 1). Returns 0, HDD_EINVAL (m or p 0, ts < 0 or not
 * finite), HDD_ENOMEM. */
int hdd_dlti_create(size_t n, size_t m, size_t p, double ts, hdd_dlti **out, hdd_error *err);
void hdd_dlti_free(hdd_dlti *g); /* accepts NULL */
int hdd_dlti_copy(const hdd_dlti *g, hdd_dlti **out, hdd_error *err);

/* SISO transfer function num(z)/den(z) in descending powers (num[0] z^nn + ... ; den[0] != 0,
 * nn <= nd: proper) as a state space in controllable canonical form, sample time ts. */
int hdd_dlti_from_tf(const double *num, size_t nnum, const double *den, size_t nden, double ts, hdd_dlti **out,
                     hdd_error *err);

/* Exact ZOH equivalent, sample time ts > 0, of the continuous system gc (ts == 0) whose input
 * is delayed by delay >= 0 s: delay = d ts + f with 0 <= f < ts. The inputs held over the last
 * d + (f > 0) samples become states (m of them per sample), so the result has
 * n + m (d + (f > 0)) states. With f > 0:
 *     x[k+1] = Phi x[k] + G0 u[k-d] + G1 u[k-d-1],  Phi = e^{A ts},
 *     G0 = int_0^{ts-f} e^{A s} ds B,  G1 = e^{A (ts-f)} int_0^{f} e^{A s} ds B,
 * from matrix exponentials of the (balanced) augmented [[A, B], [0, 0]] (expm.h). */
int hdd_dlti_c2d_zoh(const hdd_dlti *gc, double ts, double delay, hdd_dlti **out, hdd_error *err);

/* Series connection y = g2(g1(u)): g1's outputs feed g2's inputs (g1->p == g2->m, same ts). */
int hdd_dlti_series(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err);

/* Parallel sum y = g1(u) + g2(u) (same m, p, ts). */
int hdd_dlti_parallel(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err);

/* Join y = g1(u1) + g2(u2): inputs stacked [u1; u2], outputs summed (same p, ts). */
int hdd_dlti_join(const hdd_dlti *g1, const hdd_dlti *g2, hdd_dlti **out, hdd_error *err);

/* Scales the outputs: D, C *= k (in place). */
void hdd_dlti_scale(hdd_dlti *g, double k);

/* Feedback with exogenous inputs. g has inputs [u (nu = k->p); w (g->m - nu)] and outputs
 * [y (ny = k->m); z (g->p - ny)]; the loop closes u = r - k(y). The result has inputs [r; w]
 * and outputs [y; z], states [x_g; x_k]. HDD_ESINGULAR if I + Dg_yu Dk is singular (an
 * algebraic loop without solution). */
int hdd_dlti_feedback(const hdd_dlti *g, const hdd_dlti *k, hdd_dlti **out, hdd_error *err);

/* Lifting of a fast system g (sample time T) to the slow rate m T: the output is kept at every
 * m-th sample (decimation, phase 0), and each input either held constant over the m fast
 * samples (held[i] != 0: one slow input) or kept as m separate inputs, one per fast phase
 * j = 0..m-1 (held[i] == 0, ordered input-major: input i phase 0, ..., phase m-1). held NULL
 * means every input held. With every input held this is A^m, sum_k A^k B, C, D; a lifted
 * input's phase j enters through A^(m-1-j) B (and D for phase 0 only). m >= 1. */
int hdd_dlti_lift(const hdd_dlti *g, size_t m, const int *held, hdd_dlti **out, hdd_error *err);

/* Frequency response H(e^{j w ts}) (discrete) or H(j w) (continuous) at nw angular
 * frequencies w [rad/s]: H[(i + p j) + p m k] is output i / input j at w[k]. The system is
 * reduced once to Hessenberg form (LAPACK dgehrd/dormhr); each frequency is then an O(n^2)
 * complex Hessenberg solve, with no allocation in the loop. HDD_ESINGULAR if a frequency hits
 * a pole (the pivot underflows). */
int hdd_dlti_freqresp(const hdd_dlti *g, const double *w, size_t nw, double _Complex *H, hdd_error *err);

/* A frequency-response evaluator for many single evaluations (root finders): the Hessenberg form
 * is computed once by hdd_dlti_fr_create (copies of the matrices, g is not kept); each
 * hdd_dlti_fr_eval writes Hk (p x m, leading dimension p) = G at angular frequency w [rad/s],
 * without allocating, and returns 0 or HDD_ESINGULAR (w on a pole). Not shareable between threads. */
typedef struct hdd_dlti_fr hdd_dlti_fr;
int hdd_dlti_fr_create(const hdd_dlti *g, hdd_dlti_fr **out, hdd_error *err);
int hdd_dlti_fr_eval(hdd_dlti_fr *f, double w, double _Complex *Hk);
void hdd_dlti_fr_free(hdd_dlti_fr *f);

/* The same evaluator on the block-diagonal (modal) form of A: real Schur form, then SLICOT MB03RD's
 * well-conditioned block diagonalisation (elements of each coupling solution at most pmax; clustered
 * and defective eigenvalues stay in one block), so that each evaluation costs O(n (m + p)) for
 * small blocks instead of O(n^2). Every evaluation estimates its rounding (eps cond(X) times the
 * sum of the blocks' term magnitudes, X the basis) and recomputes the frequency in the Hessenberg
 * form when that exceeds rtol |G| (entry by entry): the response is accurate to rtol, where the
 * modal terms cancel too. pmax 0 = HDD_DLTI_MODAL_PMAX, rtol 0 = HDD_DLTI_MODAL_RTOL. Returns 0,
 * HDD_EINVAL (pmax < 1, rtol outside (0, 1)), HDD_ENOMEM, HDD_ENUMERIC, HDD_ELAPACK. */
#define HDD_DLTI_MODAL_PMAX 1000.0
#define HDD_DLTI_MODAL_RTOL 1e-10
int hdd_dlti_fr_create_modal(const hdd_dlti *g, double pmax, double rtol, hdd_dlti_fr **out, hdd_error *err);
/* The evaluator's blocks: returns their number (1 for the Hessenberg form of n > 0 states);
 * *largest the largest order, *fallbacks the evaluations recomputed in the Hessenberg form so far,
 * *cond the condition number estimate of the modal basis (1 for the Hessenberg form). Any may be NULL. */
size_t hdd_dlti_fr_blocks(const hdd_dlti_fr *f, size_t *largest, size_t *fallbacks, double *cond);

/* Poles: the n eigenvalues of A (LAPACK dgeev), re/im arrays of n. */
int hdd_dlti_poles(const hdd_dlti *g, double *re, double *im, hdd_error *err);

/* Default tolerance of hdd_dlti_stable: a discrete system is stable when every pole has
 * |z| < 1 - tol (continuous: Re s < -tol / ts-free scale, see below). 1e-9 keeps a pole that
 * rounding moved from exactly 1 (an integrator) out of "stable". */
#define HDD_DLTI_STABLE_TOL 1e-9

/* Stability from the poles: *stable = 1 if max |pole| < 1 - tol (discrete) or max Re pole < -tol
 * (continuous); *radius gets max |pole| (discrete) or max Re pole (continuous). n == 0 is stable. */
int hdd_dlti_stable(const hdd_dlti *g, double tol, int *stable, double *radius, hdd_error *err);

/* One crossover of a SISO open loop L. */
typedef struct hdd_crossover {
    double w;         /* angular frequency [rad/s] */
    double mag_db;    /* 20 log10 |L| at w */
    double phase_deg; /* arg L in (-180, 180] */
    double margin;    /* gain crossover (|L| = 1): phase margin 180 + arg L, wrapped to (-180, 180] [deg];
                         phase crossover (arg L = 180): gain margin -20 log10 |L| [dB] */
    int rising;       /* gain crossover: 1 if |L| rises through 1 with w; phase crossover: 1 if Im L
                         goes from negative to positive with w */
} hdd_crossover;

/* Options of hdd_dlti_margins. */
typedef struct hdd_margin_opts {
    double wmin, wmax; /* search band [rad/s]; wmax <= pi / ts for a discrete loop; 0 = defaults:
                          wmin = 1e-4 wmax, wmax = pi / ts (discrete) */
    size_t ngrid;      /* log-spaced bracketing grid; 0 = 20000 */
    double xtol;       /* relative tolerance in w of the root finder; 0 = 1e-13 */
    double phase_tol;  /* a grid point w bounds a phase-crossover bracket only when L is resolved off
                          the real axis: |Im L| > tol |L|, tol = max(phase_tol, n eps / (w ts)) for a
                          discrete loop of n states (the rounding of z = e^{j w ts} near z = 1, where
                          integrators have their poles), phase_tol for a continuous one; L(-1) counts
                          only when |L(-1)| > phase_tol |L| one grid step below Nyquist (not a rounded
                          zero at z = -1); in (0, 0.01), 0 = 1e-8 */
} hdd_margin_opts;

typedef struct hdd_margins {
    size_t ngain, nphase;
    hdd_crossover *gain;  /* every gain crossover in the band, by frequency */
    hdd_crossover *phase; /* every phase crossover (Im L changes sign with Re L < 0: arg L crosses
                             -180 deg mod 360), by frequency; one at wmax = pi / ts is included when
                             Re L(-1) < 0 (L is real there) and L(-1) is not a rounded zero */
    double gm_db;         /* the smallest |gain margin| of the phase crossovers, signed; NAN if none */
    double pm_deg;        /* the smallest |phase margin| of the gain crossovers, signed; NAN if none */
    double peak_s_db;     /* max over the band of 20 log10 |1 / (1 + L)| */
    double peak_s_w;      /* its angular frequency [rad/s] */
    hdd_allocator alloc;  /* the allocator its arrays came from (set by the library; read-only) */
} hdd_margins;

/* Every gain crossover and phase crossover of the SISO loop l in the band, bracketed by sign
 * changes of log|L| and Im L on a log grid and each refined by a safeguarded secant/bisection
 * (Brent) root finder to xtol; the peak of |S| refined by golden section around the grid's
 * maximum. opts NULL = defaults. The result is freed with hdd_margins_free. */
int hdd_dlti_margins(const hdd_dlti *l, const hdd_margin_opts *opts, hdd_margins **out, hdd_error *err);
void hdd_margins_free(hdd_margins *m);

/* Steady-state output covariance Y (p x p, leading dimension p) of the stable discrete system g
 * driven by zero-mean white noise with input covariance W (m x m; NULL = identity) per sample:
 *     X = A X A^T + B W B^T  (SLICOT SB03MD, Bartels-Stewart on the real Schur form),
 *     Y = C X C^T + D W D^T.
 * X (n x n, may be NULL) receives the state covariance. HDD_EUNSTABLE if g is not stable.
 * The equation is solved in a diagonally balanced basis (LAPACK dgebal); *resid (may be NULL) gets
 * ||A X A^T - X + B W B^T||_F / ||B W B^T||_F in that basis. */
int hdd_dlti_covariance(const hdd_dlti *g, const double *W, double *Y, double *X, double *resid, hdd_error *err);

#ifdef __cplusplus
}
#endif
#endif
