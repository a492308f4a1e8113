/* test_dlti.c: the discrete-LTI module (src/dlti) against closed forms and independent
 * computations: transfer functions evaluated as polynomials, the double integrator's ZOH
 * equivalent with a fractional delay in closed form, the delayed discretisation against a fine
 * Runge-Kutta simulation of the continuous system, series / parallel / feedback identities on
 * the frequency response, lifting against the alias sum and against a fast-rate simulation,
 * margins of loops whose crossovers are known in closed form, the peak of |S| against a dense
 * grid, covariances against a scalar closed form and the truncated impulse-response sum, and
 * the error paths. The Octave peer on the benchmark loop is test_dlti_octave.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/dlti.h"

static double complex polyval(const double *c, size_t n, double complex z)
{
    double complex s = 0;
    for (size_t i = 0; i < n; i++)
        s = s * z + c[i];
    return s;
}

static double complex fr1(const hdd_dlti *g, double w)
{
    double complex H[64];
    assert_int_equal(hdd_dlti_freqresp(g, &w, 1, H, NULL), 0);
    return H[0];
}

static void test_tf_freqresp(void **state)
{
    (void)state;
    const double num[] = {0.5, -0.2, 0.3}, den[] = {2.0, -1.1, 0.5, -0.06};
    const double ts = 1e-3;
    hdd_dlti *g;
    assert_int_equal(hdd_dlti_from_tf(num, 3, den, 4, ts, &g, NULL), 0);
    assert_int_equal(g->n, 3);
    double w[50];
    double complex H[50];
    for (int k = 0; k < 50; k++)
        w[k] = 10.0 * pow(10.0, 2.5 * k / 49.0);
    assert_int_equal(hdd_dlti_freqresp(g, w, 50, H, NULL), 0);
    for (int k = 0; k < 50; k++) {
        double complex z = cexp(I * w[k] * ts);
        double complex ref = polyval(num, 3, z) / polyval(den, 4, z);
        assert_true(cabs(H[k] - ref) < 1e-13 * cabs(ref));
    }
    hdd_dlti_free(g);
    /* biproper: direct feedthrough num[0]/den[0] */
    const double nb[] = {72, -141.95, 70}, db[] = {1665, -1665, 0};
    assert_int_equal(hdd_dlti_from_tf(nb, 3, db, 3, ts, &g, NULL), 0);
    assert_true(fabs(g->D[0] - 72.0 / 1665) < 1e-16);
    for (int k = 0; k < 50; k++) {
        double complex z = cexp(I * w[k] * ts);
        double complex ref = polyval(nb, 3, z) / polyval(db, 3, z);
        assert_true(cabs(fr1(g, w[k]) - ref) < 1e-12 * cabs(ref));
    }
    hdd_dlti_free(g);
}

/* x'' = u: Phi = [1 T; 0 1]; with the delay f < T, G0 = [(T-f)^2/2; T-f],
 * G1 = [f^2/2 + (T-f) f; f]. With delay T + f the same matrices enter one sample later. */
static void test_double_integrator(void **state)
{
    (void)state;
    hdd_dlti *gc, *gd;
    assert_int_equal(hdd_dlti_create(2, 1, 1, 0.0, &gc, NULL), 0);
    gc->A[0 + 2 * 1] = 1.0;
    gc->B[1] = 1.0;
    gc->C[0] = 1.0;
    const double T = 0.1;
    /* no delay */
    assert_int_equal(hdd_dlti_c2d_zoh(gc, T, 0.0, &gd, NULL), 0);
    assert_int_equal(gd->n, 2);
    assert_true(fabs(gd->A[0] - 1) < 1e-15 && fabs(gd->A[2] - T) < 1e-15 && fabs(gd->A[1]) < 1e-15 &&
                fabs(gd->A[3] - 1) < 1e-15);
    assert_true(fabs(gd->B[0] - T * T / 2) < 1e-16 && fabs(gd->B[1] - T) < 1e-15);
    hdd_dlti_free(gd);
    const double fs[] = {0.03, 0.1 + 0.03};
    for (int c = 0; c < 2; c++) {
        double f = 0.03, h = T - f;
        assert_int_equal(hdd_dlti_c2d_zoh(gc, T, fs[c], &gd, NULL), 0);
        size_t N = gd->n;
        assert_int_equal(N, 3 + (size_t)c);
        double G0[2] = {h * h / 2, h}, G1[2] = {f * f / 2 + h * f, f};
        /* states: x (2), u[k-1], (u[k-2]) ; G0 multiplies u[k-d], G1 u[k-d-1] */
        for (size_t i = 0; i < 2; i++) {
            double g0 = c == 0 ? gd->B[i] : gd->A[i + N * 2];
            double g1 = c == 0 ? gd->A[i + N * 2] : gd->A[i + N * 3];
            assert_true(fabs(g0 - G0[i]) < 1e-15);
            assert_true(fabs(g1 - G1[i]) < 1e-15);
        }
        assert_true(fabs(gd->B[2] - 1.0) < 1e-16);
        hdd_dlti_free(gd);
    }
    hdd_dlti_free(gc);
}

/* A damped oscillator with a delayed ZOH input: the discrete model's output against an RK4
 * integration (1000 steps per sample, aligned with the instants where the delayed input
 * switches) of the continuous system. */
static void rk4_seg(const double *A, const double *B, double *x, double u, double t, int ns)
{
    double h = t / ns;
    for (int s = 0; s < ns; s++) {
        double k[4][2], y[2];
        for (int st = 0; st < 4; st++) {
            double c = st == 0 ? 0 : (st == 3 ? 1.0 : 0.5);
            for (int i = 0; i < 2; i++)
                y[i] = x[i] + (st ? c * h * k[st - 1][i] : 0);
            for (int i = 0; i < 2; i++)
                k[st][i] = A[i] * y[0] + A[i + 2] * y[1] + B[i] * u;
        }
        for (int i = 0; i < 2; i++)
            x[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] + k[3][i]);
    }
}

static void test_delay_simulation(void **state)
{
    (void)state;
    const double wn = 2 * M_PI * 50, ze = 0.1, T = 1e-3;
    hdd_dlti *gc;
    assert_int_equal(hdd_dlti_create(2, 1, 1, 0.0, &gc, NULL), 0);
    double A[4] = {0, -wn * wn, 1, -2 * ze * wn}, B[2] = {0, wn * wn};
    memcpy(gc->A, A, sizeof A);
    memcpy(gc->B, B, sizeof B);
    gc->C[0] = 1;
    gc->C[1] = 0.3;
    gc->D[0] = 0.2;
    const double delays[] = {0.0, 0.37e-3, 1.0e-3, 2.61e-3};
    enum { K = 60 };
    double u[K];
    srand(7);
    for (int k = 0; k < K; k++)
        u[k] = (double)rand() / RAND_MAX - 0.5;
    for (size_t c = 0; c < sizeof delays / sizeof delays[0]; c++) {
        double tau = delays[c];
        hdd_dlti *gd;
        assert_int_equal(hdd_dlti_c2d_zoh(gc, T, tau, &gd, NULL), 0);
        size_t N = gd->n;
        double xd[8] = {0}, xn[8];
        double xc[2] = {0, 0};
        int d = (int)floor(tau / T + 1e-12);
        double f = tau - d * T;
        double maxe = 0, maxy = 0;
        for (int k = 0; k < K; k++) {
            /* discrete output and update */
            double yd = gd->D[0] * u[k];
            for (size_t j = 0; j < N; j++)
                yd += gd->C[j] * xd[j];
            /* continuous output at t = kT: delayed input u(kT - tau) = u[k - d - (f > 0)] */
            int idx = k - d - (f > 1e-15 ? 1 : 0);
            double ud = idx >= 0 ? u[idx] : 0;
            double yc = xc[0] + 0.3 * xc[1] + 0.2 * ud;
            maxe = fmax(maxe, fabs(yd - yc));
            maxy = fmax(maxy, fabs(yc));
            for (size_t i = 0; i < N; i++) {
                double s = gd->B[i] * u[k];
                for (size_t j = 0; j < N; j++)
                    s += gd->A[i + N * j] * xd[j];
                xn[i] = s;
            }
            memcpy(xd, xn, N * sizeof(double));
            /* continuous: [kT, kT + f) with u[k-d-1], then [kT + f, (k+1)T) with u[k-d] */
            int i1 = k - d - 1, i0 = k - d;
            if (f > 1e-15) rk4_seg(A, B, xc, i1 >= 0 ? u[i1] : 0, f, 1000);
            rk4_seg(A, B, xc, i0 >= 0 ? u[i0] : 0, T - f, 1000);
        }
        assert_true(maxy > 0.1);
        /* RK4 with h = 1e-6 s, wn h = 3e-4: local error ~ (wn h)^5, far below 1e-11 */
        assert_true(maxe < 1e-11 * maxy);
        hdd_dlti_free(gd);
    }
    hdd_dlti_free(gc);
}

static hdd_dlti *tf(const double *num, size_t nn, const double *den, size_t nd, double ts)
{
    hdd_dlti *g;
    assert_int_equal(hdd_dlti_from_tf(num, nn, den, nd, ts, &g, NULL), 0);
    return g;
}

static void test_connections(void **state)
{
    (void)state;
    const double ts = 1e-4;
    const double n1[] = {0.2, 0.1}, d1[] = {1, -0.9};
    const double n2[] = {1, -1.2, 0.5}, d2[] = {1, -0.5, 0.3};
    hdd_dlti *g1 = tf(n1, 2, d1, 2, ts), *g2 = tf(n2, 3, d2, 3, ts), *s, *p, *f;
    assert_int_equal(hdd_dlti_series(g1, g2, &s, NULL), 0);
    assert_int_equal(hdd_dlti_parallel(g1, g2, &p, NULL), 0);
    assert_int_equal(hdd_dlti_feedback(g1, g2, &f, NULL), 0); /* y = g1 (r - g2 y) */
    for (int k = 0; k < 40; k++) {
        double w = 30.0 * pow(10.0, 3.0 * k / 39.0);
        double complex a = fr1(g1, w), b = fr1(g2, w);
        assert_true(cabs(fr1(s, w) - a * b) < 1e-13 * cabs(a * b));
        assert_true(cabs(fr1(p, w) - (a + b)) < 1e-13 * cabs(a + b));
        double complex t = a / (1 + a * b);
        assert_true(cabs(fr1(f, w) - t) < 1e-12 * cabs(t));
    }
    hdd_dlti_free(s);
    hdd_dlti_free(p);
    hdd_dlti_free(f);
    /* join: inputs stacked, outputs summed: the response row is [g1, g2] */
    hdd_dlti *jn;
    assert_int_equal(hdd_dlti_join(g1, g2, &jn, NULL), 0);
    assert_int_equal(jn->m, 2);
    for (int k = 0; k < 20; k++) {
        double w = 50.0 * pow(10.0, 3.0 * k / 19.0);
        double complex H2[2];
        assert_int_equal(hdd_dlti_freqresp(jn, &w, 1, H2, NULL), 0);
        assert_true(cabs(H2[0] - fr1(g1, w)) < 1e-13 * cabs(H2[0]));
        assert_true(cabs(H2[1] - fr1(g2, w)) < 1e-13 * cabs(H2[1]));
    }
    hdd_dlti_free(jn);
    /* exogenous input and extra output: plant [u; w] -> [y; z] with y = g1 (u + w), z = u
     * (z = r - g2 y); from w to y: g1 / (1 + g1 g2); from r to z: 1 / (1 + g1 g2) */
    hdd_dlti *pl;
    assert_int_equal(hdd_dlti_create(g1->n, 2, 2, ts, &pl, NULL), 0);
    memcpy(pl->A, g1->A, sizeof(double) * g1->n * g1->n);
    for (size_t i = 0; i < g1->n; i++)
        pl->B[i] = pl->B[i + g1->n] = g1->B[i];
    for (size_t j = 0; j < g1->n; j++)
        pl->C[0 + 2 * j] = g1->C[j];
    pl->D[0] = pl->D[2] = g1->D[0];
    pl->D[1] = 1.0; /* z = u */
    assert_int_equal(hdd_dlti_feedback(pl, g2, &f, NULL), 0);
    assert_int_equal(f->m, 2);
    assert_int_equal(f->p, 2);
    for (int k = 0; k < 20; k++) {
        double w = 100.0 * pow(10.0, 2.0 * k / 19.0);
        double complex a = fr1(g1, w), b = fr1(g2, w), H[4];
        assert_int_equal(hdd_dlti_freqresp(f, &w, 1, H, NULL), 0);
        double complex Sx = 1.0 / (1 + a * b);
        assert_true(cabs(H[0 + 2 * 1] - a * Sx) < 1e-12 * cabs(a * Sx)); /* w -> y */
        assert_true(cabs(H[1 + 2 * 0] - Sx) < 1e-12 * cabs(Sx));         /* r -> z */
    }
    hdd_dlti_free(f);
    hdd_dlti_free(pl);
    /* an algebraic loop without solution: D1 D2 = -1 */
    const double nk[] = {-1.0 / 0.2}, dk[] = {1};
    hdd_dlti *k0 = tf(nk, 1, dk, 1, ts), *g0;
    const double n0[] = {0.2}, d0[] = {1};
    g0 = tf(n0, 1, d0, 1, ts);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_dlti_feedback(g0, k0, &f, &e), HDD_ESINGULAR);
    assert_null(f);
    hdd_dlti_free(k0);
    hdd_dlti_free(g0);
    /* mismatches */
    hdd_dlti *g3 = tf(n1, 2, d1, 2, 2 * ts);
    assert_int_equal(hdd_dlti_series(g1, g3, &s, NULL), HDD_EINVAL);
    assert_int_equal(hdd_dlti_parallel(g1, g3, &s, NULL), HDD_EINVAL);
    assert_int_equal(hdd_dlti_join(g1, g3, &s, NULL), HDD_EINVAL);
    assert_int_equal(hdd_dlti_feedback(g1, g3, &s, NULL), HDD_EINVAL);
    hdd_dlti_free(g3);
    hdd_dlti_free(g1);
    hdd_dlti_free(g2);
}

/* Lifting: with every input held, the slow response equals the alias sum
 *     Gs(z) = (1/m) sum_k G(zeta_k) (1 + zeta_k^-1 + ... + zeta_k^-(m-1)),  zeta_k = z^(1/m) e^{j 2 pi k / m};
 * with inputs kept per phase, a fast-rate simulation decimated. */
static void test_lift(void **state)
{
    (void)state;
    const double T = 1e-4;
    const double num[] = {0.02, 0.05, -0.01}, den[] = {1, -1.7, 0.85};
    hdd_dlti *g = tf(num, 3, den, 3, T);
    for (size_t m = 1; m <= 3; m++) {
        double md = (double)m;
        hdd_dlti *s;
        assert_int_equal(hdd_dlti_lift(g, m, NULL, &s, NULL), 0);
        assert_true(fabs(s->ts - md * T) < 1e-18);
        for (int k = 0; k < 30; k++) {
            double w = 10.0 * pow(10.0, log10(M_PI / (md * T) / 10.0) * k / 29.0) * 0.999;
            double complex ref = 0;
            for (size_t a = 0; a < m; a++) {
                double complex zeta = cexp(I * (w * md * T + 2 * M_PI * (double)a) / md);
                double complex hold = 0;
                for (size_t i = 0; i < m; i++)
                    hold += cpow(zeta, -(double)i);
                ref += polyval(num, 3, zeta) / polyval(den, 3, zeta) * hold;
            }
            ref /= md;
            assert_true(cabs(fr1(s, w) - ref) < 1e-12 * cabs(ref));
        }
        hdd_dlti_free(s);
    }
    /* two inputs: input 0 held, input 1 lifted (m = 2: three slow inputs) */
    hdd_dlti *g2;
    assert_int_equal(hdd_dlti_create(2, 2, 1, T, &g2, NULL), 0);
    double A[4] = {0.9, -0.2, 0.1, 0.7}, B[4] = {1, 0.5, -0.3, 1}, C[2] = {1, -2}, D[2] = {0.1, 0.4};
    memcpy(g2->A, A, sizeof A);
    memcpy(g2->B, B, sizeof B);
    memcpy(g2->C, C, sizeof C);
    memcpy(g2->D, D, sizeof D);
    int held[2] = {1, 0};
    hdd_dlti *s2;
    assert_int_equal(hdd_dlti_lift(g2, 2, held, &s2, NULL), 0);
    assert_int_equal(s2->m, 3);
    double xf[2] = {0, 0}, xs[2] = {0, 0};
    srand(3);
    double maxe = 0;
    for (int k = 0; k < 50; k++) {
        double v = (double)rand() / RAND_MAX, w0 = (double)rand() / RAND_MAX, w1 = (double)rand() / RAND_MAX;
        double us[3] = {v, w0, w1};
        double ys = s2->C[0] * xs[0] + s2->C[1] * xs[1] + s2->D[0] * v + s2->D[1] * w0 + s2->D[2] * w1;
        double yf = C[0] * xf[0] + C[1] * xf[1] + D[0] * v + D[1] * w0;
        maxe = fmax(maxe, fabs(ys - yf));
        for (int ph = 0; ph < 2; ph++) {
            double u1 = ph ? w1 : w0, xn[2];
            for (int i = 0; i < 2; i++)
                xn[i] = A[i] * xf[0] + A[i + 2] * xf[1] + B[i] * v + B[i + 2] * u1;
            memcpy(xf, xn, sizeof xn);
        }
        double xn[2];
        for (int i = 0; i < 2; i++) {
            xn[i] = s2->A[i] * xs[0] + s2->A[i + 2] * xs[1];
            for (int j = 0; j < 3; j++)
                xn[i] += s2->B[i + 2 * j] * us[j];
        }
        memcpy(xs, xn, sizeof xn);
    }
    assert_true(maxe < 1e-12);
    hdd_dlti_free(s2);
    hdd_dlti_free(g2);
    hdd_dlti_free(g);
}

/* Dense complex reference C (zI - A)^-1 B + D in long double (Gaussian elimination with partial
 * pivoting on the original, unbalanced matrices), output i, input j. */
static double complex dense_ref(const hdd_dlti *g, double w, size_t i, size_t j)
{
    size_t n = g->n;
    long double complex *M = malloc((n * n + 1) * sizeof *M), *x = malloc((n + 1) * sizeof *x);
    assert_non_null(M);
    assert_non_null(x);
    long double th = (long double)w * g->ts;
    long double complex z = g->ts > 0 ? cosl(th) + I * sinl(th) : I * (long double)w;
    for (size_t r = 0; r < n; r++) {
        x[r] = g->B[r + n * j];
        for (size_t c = 0; c < n; c++)
            M[r + n * c] = (r == c ? z : 0) - g->A[r + n * c];
    }
    for (size_t k = 0; k < n; k++) {
        size_t pv = k;
        for (size_t r = k + 1; r < n; r++)
            if (cabsl(M[r + n * k]) > cabsl(M[pv + n * k])) pv = r;
        for (size_t c = 0; c < n; c++) {
            long double complex t = M[k + n * c];
            M[k + n * c] = M[pv + n * c];
            M[pv + n * c] = t;
        }
        long double complex t = x[k];
        x[k] = x[pv];
        x[pv] = t;
        for (size_t r = k + 1; r < n; r++) {
            long double complex l = M[r + n * k] / M[k + n * k];
            for (size_t c = k; c < n; c++)
                M[r + n * c] -= l * M[k + n * c];
            x[r] -= l * x[k];
        }
    }
    for (size_t r = n; r-- > 0;) {
        long double complex s = x[r];
        for (size_t c = r + 1; c < n; c++)
            s -= M[r + n * c] * x[c];
        x[r] = s / M[r + n * r];
    }
    long double complex y = g->D[i + g->p * j];
    for (size_t r = 0; r < n; r++)
        y += g->C[i + g->p * r] * x[r];
    free(M);
    free(x);
    return (double complex)y;
}

/* The modal evaluator (modal.c) and the Hessenberg one with left and right solves (freqresp.c)
 * against the long-double dense solve, on a system that has what the servo's loops have: a
 * ZOH double integrator (a defective eigenvalue pair at z = 1), a delay chain (a nilpotent
 * Jordan block at z = 0), lightly damped resonances at kilohertz scale, well separated real poles;
 * outputs and inputs of different counts, so both solve sides run. */
static void test_modal_freqresp(void **state)
{
    (void)state;
    const double T = 1e-4;
    const size_t n = 11, m = 3, p = 2;
    hdd_dlti *g;
    assert_int_equal(hdd_dlti_create(n, m, p, T, &g, NULL), 0);
    /* ZOH double integrator: [[1, T], [0, 1]] */
    g->A[0] = 1, g->A[0 + n * 1] = T, g->A[1 + n * 1] = 1;
    /* delay chain x2 <- x3 <- x4 <- u */
    g->A[2 + n * 3] = 1, g->A[3 + n * 4] = 1;
    /* two resonances r (cos, sin) at 3 kHz and 4.1 kHz, |z| = 0.999 and 0.99 */
    const double fr[2] = {3000, 4100}, rr[2] = {0.999, 0.99};
    for (int k = 0; k < 2; k++) {
        size_t o = 5 + 2 * (size_t)k;
        double th = 2 * M_PI * fr[k] * T;
        g->A[o + n * o] = rr[k] * cos(th), g->A[o + n * (o + 1)] = -rr[k] * sin(th) * 1e3;
        g->A[(o + 1) + n * o] = rr[k] * sin(th) * 1e-3, g->A[(o + 1) + n * (o + 1)] = rr[k] * cos(th);
    }
    g->A[9 + n * 9] = 0.5, g->A[10 + n * 10] = -0.3;
    g->A[0 + n * 9] = 0.2, g->A[5 + n * 10] = -0.7; /* couplings: not a direct sum */
    unsigned seed = 12345;
    for (size_t i = 0; i < n * m; i++) {
        seed = seed * 1103515245u + 12345u;
        g->B[i] = ((double)(seed >> 8) / 16777216.0) - 0.5;
    }
    for (size_t i = 0; i < p * n; i++) {
        seed = seed * 1103515245u + 12345u;
        g->C[i] = ((double)(seed >> 8) / 16777216.0) - 0.5;
    }
    g->D[1] = 0.25;
    hdd_dlti *gt; /* the transpose system (m outputs, p inputs): the other solve side */
    assert_int_equal(hdd_dlti_create(n, p, m, T, &gt, NULL), 0);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            gt->A[i + n * j] = g->A[j + n * i];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < m; j++)
            gt->C[j + m * i] = g->B[i + n * j];
        for (size_t j = 0; j < p; j++)
            gt->B[i + n * j] = g->C[j + p * i];
    }
    for (size_t i = 0; i < p; i++)
        for (size_t j = 0; j < m; j++)
            gt->D[j + m * i] = g->D[i + p * j];
    hdd_dlti *sys[2] = {g, gt};
    for (int s = 0; s < 2; s++) {
        hdd_dlti_fr *fm, *fh;
        assert_int_equal(hdd_dlti_fr_create_modal(sys[s], 0, 0, &fm, NULL), 0);
        assert_int_equal(hdd_dlti_fr_create(sys[s], &fh, NULL), 0);
        size_t big, fb;
        double cond;
        size_t nb = hdd_dlti_fr_blocks(fm, &big, &fb, &cond);
        print_message("modal form: %zu blocks, largest %zu, cond(X) %.3g\n", nb, big, cond);
        assert_true(nb >= 6);     /* the resonances and real poles split off */
        assert_true(big >= 2);    /* the Jordan blocks cannot be split */
        assert_true(cond >= 1 && cond < 1e8);
        assert_int_equal(hdd_dlti_fr_blocks(fh, NULL, NULL, &cond), 1);
        assert_true(cond == 1);
        double em = 0, eh = 0;
        double complex Hm[6], Hh[6];
        for (int k = 1; k <= 400; k++) {
            double w = M_PI / T * pow(10.0, -5.0 + 5.0 * k / 400.0); /* 5 decades up to Nyquist */
            assert_int_equal(hdd_dlti_fr_eval(fm, w, Hm), 0);
            assert_int_equal(hdd_dlti_fr_eval(fh, w, Hh), 0);
            for (size_t i = 0; i < sys[s]->p; i++)
                for (size_t j = 0; j < sys[s]->m; j++) {
                    double complex r = dense_ref(sys[s], w, i, j);
                    em = fmax(em, cabs(Hm[i + sys[s]->p * j] - r) / cabs(r));
                    eh = fmax(eh, cabs(Hh[i + sys[s]->p * j] - r) / cabs(r));
                }
        }
        hdd_dlti_fr_blocks(fm, NULL, &fb, NULL);
        print_message("largest relative error against the long-double solve: modal %.2e, Hessenberg %.2e (%zu of "
                      "400 modal evaluations recomputed)\n",
                      em, eh, fb);
        assert_true(em < 1e-9);
        assert_true(eh < 1e-9);
        hdd_dlti_fr_free(fm);
        hdd_dlti_fr_free(fh);
    }
    /* a continuous system (no shift) with a double integrator: G(s) = 1/s^2 + 2/(s + 3) */
    hdd_dlti *c;
    assert_int_equal(hdd_dlti_create(3, 1, 1, 0.0, &c, NULL), 0);
    c->A[0 + 3 * 1] = 1, c->A[2 + 3 * 2] = -3;
    c->B[1] = 1, c->B[2] = 2, c->C[0] = 1, c->C[2] = 1;
    hdd_dlti_fr *fc;
    assert_int_equal(hdd_dlti_fr_create_modal(c, 0, 0, &fc, NULL), 0);
    for (double w = 0.01; w < 1e4; w *= 1.7) {
        double complex H, s = I * w, r = 1 / (s * s) + 2 / (s + 3);
        assert_int_equal(hdd_dlti_fr_eval(fc, w, &H), 0);
        assert_true(cabs(H - r) < 1e-13 * cabs(r));
    }
    hdd_dlti_fr_free(fc);
    hdd_dlti_free(c);
    hdd_dlti_free(gt);
    hdd_dlti_free(g);
}

/* Where the modal terms cancel, the evaluator recomputes in the Hessenberg form:
 * G(z) = 1/(z - a) - 1/(z - b) with b - a = 1e-7 on a diagonal A (a basis with cond 1, two 1x1
 * blocks): the terms are 1e7 times |G|, above rtol = 1e-10, so every evaluation falls back and
 * returns the Hessenberg form's value exactly; with rtol = 0.5 none does. The arguments are checked. */
static void test_modal_fallback(void **state)
{
    (void)state;
    hdd_dlti *g;
    assert_int_equal(hdd_dlti_create(2, 1, 1, 1e-3, &g, NULL), 0);
    g->A[0] = 0.5, g->A[3] = 0.5 + 1e-7;
    g->B[0] = g->B[1] = 1, g->C[0] = 1, g->C[1] = -1;
    hdd_dlti_fr *fm, *fh, *fl;
    assert_int_equal(hdd_dlti_fr_create_modal(g, 0, 0, &fm, NULL), 0);
    assert_int_equal(hdd_dlti_fr_create_modal(g, 0, 0.5, &fl, NULL), 0);
    assert_int_equal(hdd_dlti_fr_create(g, &fh, NULL), 0);
    size_t big, fb;
    assert_int_equal(hdd_dlti_fr_blocks(fm, &big, NULL, NULL), 2);
    assert_int_equal(big, 1);
    for (int k = 1; k <= 50; k++) {
        double w = M_PI / 1e-3 * k / 50.0;
        double complex a, b, c;
        assert_int_equal(hdd_dlti_fr_eval(fm, w, &a), 0);
        assert_int_equal(hdd_dlti_fr_eval(fh, w, &b), 0);
        assert_int_equal(hdd_dlti_fr_eval(fl, w, &c), 0);
        assert_true(a == b);
        double complex z = cexp(I * w * 1e-3), r = -1e-7 / ((z - 0.5) * (z - 0.5 - 1e-7));
        assert_true(cabs(c - r) < 1e-7 * cabs(r)); /* the cancellation's own loss, about 1e-9 */
    }
    hdd_dlti_fr_blocks(fm, NULL, &fb, NULL);
    assert_int_equal(fb, 50);
    hdd_dlti_fr_blocks(fl, NULL, &fb, NULL);
    assert_int_equal(fb, 0);
    hdd_dlti_fr_free(fm);
    hdd_dlti_fr_free(fl);
    hdd_dlti_fr_free(fh);
    assert_int_equal(hdd_dlti_fr_create_modal(g, 0.5, 0, &fm, NULL), HDD_EINVAL);
    assert_null(fm);
    assert_int_equal(hdd_dlti_fr_create_modal(g, 0, 1.5, &fm, NULL), HDD_EINVAL);
    g->A[1] = NAN;
    assert_int_equal(hdd_dlti_fr_create_modal(g, 0, 0, &fm, NULL), HDD_ENUMERIC);
    hdd_dlti_free(g);
}

/* L(z) = k / (z (z - a)): phase crossover at cos(theta) = a / 2 with |L| = k; gain crossover at
 * |e^{j theta} - a| = k, i.e. cos(theta) = (1 + a^2 - k^2) / (2 a), PM = 180 - theta - arg(e^{j theta} - a). */
static void test_margins_closed_form(void **state)
{
    (void)state;
    const double T = 1e-3, a = 0.6, k = 0.5;
    const double num[] = {k}, den[] = {1, -a, 0};
    hdd_dlti *l = tf(num, 1, den, 3, T);
    hdd_margins *mg;
    assert_int_equal(hdd_dlti_margins(l, NULL, &mg, NULL), 0);
    assert_int_equal(mg->nphase, 1);
    assert_int_equal(mg->ngain, 1);
    double thp = acos(a / 2), thg = acos((1 + a * a - k * k) / (2 * a));
    assert_true(fabs(mg->phase[0].w * T - thp) < 1e-12);
    assert_true(fabs(mg->phase[0].margin - (-20 * log10(k))) < 1e-10);
    assert_true(fabs(mg->gain[0].w * T - thg) < 1e-12);
    double pm = 180 - (thg + atan2(sin(thg), cos(thg) - a)) * 180 / M_PI;
    assert_true(fabs(mg->gain[0].margin - pm) < 1e-9);
    assert_int_equal(mg->gain[0].rising, 0);
    assert_true(fabs(mg->gm_db + 20 * log10(k)) < 1e-10 && fabs(mg->pm_deg - pm) < 1e-9);
    /* peak |S| against a dense grid */
    double best = 0;
    for (int i = 1; i <= 2000000; i++) {
        double th = M_PI * i / 2000000.0;
        double complex z = cexp(I * th);
        double s = cabs(1.0 / (1.0 + k / (z * (z - a))));
        if (s > best) best = s;
    }
    assert_true(fabs(mg->peak_s_db - 20 * log10(best)) < 1e-8);
    hdd_margins_free(mg);
    hdd_dlti_free(l);
    /* L(z) = k / (z - a): the only phase crossover is at the Nyquist frequency,
     * GM = 20 log10((1 + a) / k) */
    const double den2[] = {1, -a};
    l = tf(num, 1, den2, 2, T);
    assert_int_equal(hdd_dlti_margins(l, NULL, &mg, NULL), 0);
    assert_int_equal(mg->nphase, 1);
    assert_true(fabs(mg->phase[0].w - M_PI / T) < 1e-9);
    assert_true(fabs(mg->phase[0].margin - 20 * log10((1 + a) / k)) < 1e-12);
    /* |L(1)| = k / (1 - a) > 1: one gain crossover, |e^{j theta} - a| = k, PM = 180 - arg(e^{j theta} - a) */
    assert_int_equal(mg->ngain, 1);
    assert_true(fabs(mg->gain[0].w * T - thg) < 1e-12);
    assert_true(fabs(mg->gain[0].margin - (180 - atan2(sin(thg), cos(thg) - a) * 180 / M_PI)) < 1e-9);
    hdd_margins_free(mg);
    hdd_dlti_free(l);
}

/* A loop with a resonance that lifts |L| over 1 again: every crossover found by the root
 * finder satisfies |L| = 1 (or Im L = 0) to 1e-12, and their number equals a brute-force
 * count on a grid 50 times finer. */
static void test_margins_multiple(void **state)
{
    (void)state;
    const double T = 1e-4;
    /* k / (z - 1) (integrator) times a resonance at 2 kHz with zeta 0.01, discretised by hand */
    double wr = 2 * M_PI * 2000, zr = 0.01;
    double r = exp(-zr * wr * T), th = wr * T * sqrt(1 - zr * zr);
    double d2[] = {1, -2 * r * cos(th), r * r};
    double g = (1 - 2 * r * cos(th) + r * r);
    const double ni[] = {0.06}, di[] = {1, -1};
    double nr[] = {g};
    hdd_dlti *a = tf(ni, 1, di, 2, T), *b = tf(nr, 1, d2, 3, T), *l;
    assert_int_equal(hdd_dlti_series(a, b, &l, NULL), 0);
    hdd_margin_opts o = {0};
    o.wmin = 2 * M_PI * 1.0;
    hdd_margins *mg;
    assert_int_equal(hdd_dlti_margins(l, &o, &mg, NULL), 0);
    assert_true(mg->ngain >= 3);
    for (size_t i = 0; i < mg->ngain; i++) {
        double complex L = fr1(l, mg->gain[i].w);
        assert_true(fabs(cabs(L) - 1) < 1e-11);
    }
    for (size_t i = 0; i < mg->nphase; i++) {
        double complex L = fr1(l, mg->phase[i].w);
        assert_true(fabs(cimag(L)) < 1e-11 * cabs(L) && creal(L) < 0);
    }
    /* brute-force count on 1e6 points */
    size_t N = 1000000, cg = 0, cp = 0;
    double wmax = M_PI / T, lr = log(wmax / o.wmin);
    double complex prev = fr1(l, o.wmin);
    for (size_t k = 1; k < N; k++) {
        double w = o.wmin * exp(lr * (double)k / (double)(N - 1));
        if (k == N - 1) break; /* Nyquist handled by the real-axis check */
        double complex L = fr1(l, w);
        if ((cabs(L) < 1) != (cabs(prev) < 1)) cg++;
        if ((cimag(L) < 0) != (cimag(prev) < 0) && creal(L) < 0) cp++;
        prev = L;
    }
    if (creal(fr1(l, wmax)) < 0) cp++;
    assert_int_equal(mg->ngain, cg);
    assert_int_equal(mg->nphase, cp);
    hdd_margins_free(mg);
    hdd_dlti_free(l);
    hdd_dlti_free(a);
    hdd_dlti_free(b);
}

static void test_poles_stability(void **state)
{
    (void)state;
    const double num[] = {1}, den[] = {1, -0.5, -0.14}; /* poles 0.7, -0.2 */
    hdd_dlti *g = tf(num, 1, den, 3, 1e-3);
    double re[2], im[2];
    assert_int_equal(hdd_dlti_poles(g, re, im, NULL), 0);
    double hi = fmax(re[0], re[1]), lo = fmin(re[0], re[1]);
    assert_true(fabs(hi - 0.7) < 1e-14 && fabs(lo + 0.2) < 1e-14 && im[0] == 0 && im[1] == 0);
    int st;
    double rad;
    assert_int_equal(hdd_dlti_stable(g, HDD_DLTI_STABLE_TOL, &st, &rad, NULL), 0);
    assert_int_equal(st, 1);
    assert_true(fabs(rad - 0.7) < 1e-14);
    hdd_dlti_free(g);
    const double di[] = {1, -1}; /* integrator: on the boundary, not stable */
    g = tf(num, 1, di, 2, 1e-3);
    assert_int_equal(hdd_dlti_stable(g, HDD_DLTI_STABLE_TOL, &st, &rad, NULL), 0);
    assert_int_equal(st, 0);
    double Y;
    assert_int_equal(hdd_dlti_covariance(g, NULL, &Y, NULL, NULL, NULL), HDD_EUNSTABLE);
    hdd_dlti_free(g);
}

static void test_covariance(void **state)
{
    (void)state;
    /* scalar: x+ = a x + b w, y = c x + d w: Y = c^2 b^2 / (1 - a^2) + d^2 */
    hdd_dlti *g;
    assert_int_equal(hdd_dlti_create(1, 1, 1, 1e-3, &g, NULL), 0);
    g->A[0] = 0.95;
    g->B[0] = 0.3;
    g->C[0] = 2;
    g->D[0] = 0.5;
    double Y, X, res;
    double W = 4.0;
    assert_int_equal(hdd_dlti_covariance(g, &W, &Y, &X, &res, NULL), 0);
    double Xr = 0.09 * 4 / (1 - 0.95 * 0.95);
    assert_true(fabs(X - Xr) < 1e-13 * Xr);
    assert_true(fabs(Y - (4 * Xr + 0.25 * 4)) < 1e-13 * Y);
    hdd_dlti_free(g);
    /* MIMO: 4 states, 2 inputs with a correlated W, 2 outputs, against the truncated sum
     * Y = sum_k C A^k B W B^T A^kT C^T + D W D^T */
    assert_int_equal(hdd_dlti_create(4, 2, 2, 1e-3, &g, NULL), 0);
    srand(11);
    for (int i = 0; i < 16; i++)
        g->A[i] = 0.25 * ((double)rand() / RAND_MAX - 0.5);
    for (int i = 0; i < 4; i++)
        g->A[i + 4 * i] += 0.6;
    for (int i = 0; i < 8; i++)
        g->B[i] = (double)rand() / RAND_MAX - 0.5;
    for (int i = 0; i < 8; i++)
        g->C[i] = (double)rand() / RAND_MAX - 0.5;
    for (int i = 0; i < 4; i++)
        g->D[i] = (double)rand() / RAND_MAX - 0.5;
    double W2[4] = {2.0, 0.3, 0.3, 1.0}, Y2[4], Xm[16];
    assert_int_equal(hdd_dlti_covariance(g, W2, Y2, Xm, &res, NULL), 0);
    assert_true(res < 1e-13);
    double Yr[4] = {0}, h[8], hn[8]; /* h = A^k B (4 x 2) */
    memcpy(h, g->B, sizeof h);
    for (int k = 0; k < 400; k++) {
        double ch[4]; /* C h (2 x 2) */
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                ch[i + 2 * j] = 0;
                for (int q = 0; q < 4; q++)
                    ch[i + 2 * j] += g->C[i + 2 * q] * h[q + 4 * j];
            }
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                for (int a = 0; a < 2; a++)
                    for (int b = 0; b < 2; b++)
                        Yr[i + 2 * j] += ch[i + 2 * a] * W2[a + 2 * b] * ch[j + 2 * b];
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 2; j++) {
                hn[i + 4 * j] = 0;
                for (int q = 0; q < 4; q++)
                    hn[i + 4 * j] += g->A[i + 4 * q] * h[q + 4 * j];
            }
        memcpy(h, hn, sizeof h);
    }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    Yr[i + 2 * j] += g->D[i + 2 * a] * W2[a + 2 * b] * g->D[j + 2 * b];
    for (int i = 0; i < 4; i++)
        assert_true(fabs(Y2[i] - Yr[i]) < 1e-12 * fabs(Yr[0] + Yr[3]));
    hdd_dlti_free(g);
}

/* A lightly damped 5 kHz mode (zeta 0.002) in SI units sampled at 26.4 kHz: position and
 * velocity differ by w ~ 3e4 in scale. The covariance must still match the impulse-response sum
 * sum_k (C A^k B)^2 to 1e-10. (Two states are not enough to make the unbalanced Schur solve
 * fail; the servo loop's 43 states are: test_servo_loop compares Lyapunov with the spectral
 * integral, which without the balancing differed by 2e-3.) */
static void test_covariance_badly_scaled(void **state)
{
    (void)state;
    const double w = 2 * M_PI * 5000, z = 0.002, T = 60.0 / (7200 * 220);
    hdd_dlti *gc, *gd;
    assert_int_equal(hdd_dlti_create(2, 1, 1, 0.0, &gc, NULL), 0);
    gc->A[2] = 1;
    gc->A[1] = -w * w;
    gc->A[3] = -2 * z * w;
    gc->B[1] = 2 * z * w * w;
    gc->C[0] = 1;
    assert_int_equal(hdd_dlti_c2d_zoh(gc, T, 0.0, &gd, NULL), 0);
    double Y, res;
    assert_int_equal(hdd_dlti_covariance(gd, NULL, &Y, NULL, &res, NULL), 0);
    double x[2] = {gd->B[0], gd->B[1]}, sum = 0;
    for (int k = 0; k < 400000; k++) {
        double yk = gd->C[0] * x[0] + gd->C[1] * x[1];
        sum += yk * yk;
        double x0 = gd->A[0] * x[0] + gd->A[2] * x[1];
        x[1] = gd->A[1] * x[0] + gd->A[3] * x[1];
        x[0] = x0;
    }
    assert_true(fabs(Y - sum) < 1e-10 * sum);
    assert_true(res < 1e-12);
    hdd_dlti_free(gc);
    hdd_dlti_free(gd);
}

static void test_errors(void **state)
{
    (void)state;
    hdd_dlti *g = NULL, *o = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_dlti_create(2, 0, 1, 1e-3, &g, &e), HDD_EINVAL);
    assert_null(g);
    assert_int_equal(hdd_dlti_create(2, 1, 1, -1.0, &g, NULL), HDD_EINVAL);
    const double num[] = {1, 2, 3}, den[] = {1, 2};
    assert_int_equal(hdd_dlti_from_tf(num, 3, den, 2, 1e-3, &g, NULL), HDD_EINVAL); /* improper */
    const double den0[] = {0, 1, 2};
    assert_int_equal(hdd_dlti_from_tf(num, 3, den0, 3, 1e-3, &g, NULL), HDD_EINVAL);
    /* c2d of a discrete system, negative delay */
    assert_int_equal(hdd_dlti_create(1, 1, 1, 1e-3, &g, NULL), 0);
    assert_int_equal(hdd_dlti_c2d_zoh(g, 1e-3, 0.0, &o, NULL), HDD_EINVAL);
    g->ts = 0;
    assert_int_equal(hdd_dlti_c2d_zoh(g, 1e-3, -1e-4, &o, NULL), HDD_EINVAL);
    g->A[0] = NAN;
    assert_int_equal(hdd_dlti_c2d_zoh(g, 1e-3, 0.0, &o, NULL), HDD_ENUMERIC);
    g->A[0] = 0;
    /* lifting a continuous system, margins of a MIMO loop, band above Nyquist */
    assert_int_equal(hdd_dlti_lift(g, 2, NULL, &o, NULL), HDD_EINVAL);
    g->ts = 1e-3;
    hdd_margins *mg;
    hdd_margin_opts op = {0};
    op.wmax = 2 * M_PI / 1e-3;
    assert_int_equal(hdd_dlti_margins(g, &op, &mg, NULL), HDD_EINVAL);
    hdd_dlti_free(g);
    assert_int_equal(hdd_dlti_create(1, 2, 1, 1e-3, &g, NULL), 0);
    assert_int_equal(hdd_dlti_margins(g, NULL, &mg, NULL), HDD_EINVAL);
    hdd_dlti_free(g);
    /* a frequency on a pole */
    const double ni[] = {1}, di[] = {1, -1};
    assert_int_equal(hdd_dlti_from_tf(ni, 1, di, 2, 1e-3, &g, NULL), 0);
    double w0 = 0;
    double complex H;
    assert_int_equal(hdd_dlti_freqresp(g, &w0, 1, &H, NULL), HDD_ESINGULAR);
    hdd_dlti_free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tf_freqresp),
        cmocka_unit_test(test_double_integrator),
        cmocka_unit_test(test_delay_simulation),
        cmocka_unit_test(test_connections),
        cmocka_unit_test(test_lift),
        cmocka_unit_test(test_modal_freqresp),
        cmocka_unit_test(test_modal_fallback),
        cmocka_unit_test(test_margins_closed_form),
        cmocka_unit_test(test_margins_multiple),
        cmocka_unit_test(test_poles_stability),
        cmocka_unit_test(test_covariance),
        cmocka_unit_test(test_covariance_badly_scaled),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
