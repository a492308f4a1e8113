/* test_servo_pivot.c: the servo's pivot plant (src/servo/pivot*.c).
 *  - the model: without modes the field is the thesis's (2.1)-(2.5) evaluated in SI units; the
 *    rigid-arm bearing mode of Table 2.1 (1201 Hz); the residual-mass check refuses the thesis's
 *    rigid body with the FE arm's modes (they carry more inertia than it has);
 *  - r = 0 equals the linear plant (hdd_servo_pivot_linear, zero-order hold by an independent
 *    block exponential) to round-off, and the planned Taylor terms sum to the exponential;
 *  - the solution at every sample against CVODE (rtol 1e-12, root finding, re-initialised at
 *    every transition and sample; the field assembled here from the equations, not from the
 *    plan) to 1e-9 of each component's range, with the same transitions at the same times;
 *  - every transition on its boundary to round-off (| |y_p| - r | <= 4 ulp of r);
 *  - energy: constant across free flights (undamped modes, zero input), and over a whole run
 *    with impacts when the bearing has no damping;
 *  - the FE import: in memory, from the files `hddyn modal` writes, the shipped table of the
 *    thesis arm; its errors (missing file, column, node, wrong DOF);
 *  - bad parameters; no allocation in the step; chattering bound. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "hddyn/expm.h"
#include "hddyn/fe.h"
#include "hddyn/fe_inp.h"
#include "hddyn/fe_write.h"
#include "hddyn/io.h"
#include "hddyn/servo_pivot.h"
#include "support/tag_alloc.h"
#include "servo/pivot_internal.h"

#define TWO_PI 6.283185307179586

extern void dgesv_(const int *n, const int *nrhs, double *a, const int *lda, int *ipiv, double *b, const int *ldb,
                   int *info);
extern void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
                   double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
                   const int *lwork, int *info);

/* ---- the field from the equations (independent of pivot.c's matrices) --------------------- */

typedef struct field {
    const hdd_servo_pivot_params *p;
    double F;
    int side;
} field;

static void accel(const hdd_servo_pivot_params *p, int side, double F, const double *x, double *xd)
{
    const size_t N = p->nmodes, d = 2 + N;
    double Mf[26 * 26] = {0}, rhs[26] = {0};
    const double xg = p->l2, xc = p->l2 - p->l3;
    const double *q = x + 2, *v = x + d;
    /* kinetic energy of the rigid arm (1/2) M (y_p' + xg psi')^2 + (1/2) J psi'^2 plus the modes'
     * inertial coupling */
    Mf[0] = p->M;
    Mf[d] = Mf[1] = p->M * xg;
    Mf[1 + d] = p->J + p->M * xg * xg;
    for (size_t i = 0; i < N; i++) {
        Mf[2 + i] = Mf[(2 + i) * d] = p->modes[i].L_y;
        Mf[2 + i + d] = Mf[1 + (2 + i) * d] = p->modes[i].L_rz;
        Mf[2 + i + (2 + i) * d] = 1.0;
    }
    /* bearing (2.5): F_b = -delta [k (y_p + lambda r) + c y_p'], lambda = -side */
    const double Fb = side ? -(p->k * (x[0] - side * p->r) + p->c * v[0]) : 0.0;
    rhs[0] = F + Fb;
    rhs[1] = xc * F;
    for (size_t i = 0; i < N; i++) {
        const double w = TWO_PI * p->modes[i].freq_hz;
        rhs[2 + i] = p->modes[i].phi_in * F - 2.0 * p->modes[i].zeta * w * v[2 + i] - w * w * q[i];
    }
    int n = (int)d, one = 1, ipiv[26], info;
    dgesv_(&n, &one, Mf, &n, ipiv, rhs, &n, &info);
    assert_int_equal(info, 0);
    memcpy(xd, v, d * sizeof *xd);
    memcpy(xd + d, rhs, d * sizeof *xd);
}

static int rhs_fn(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
    (void)t;
    const field *f = ud;
    accel(f->p, f->side, f->F, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
    return 0;
}

static int roots_fn(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    (void)t;
    const field *f = ud;
    const double yp = N_VGetArrayPointer(y)[0];
    g[0] = yp - f->p->r;
    g[1] = yp + f->p->r;
    return 0;
}

/* ---- a closed loop driving the plant: discrete PD on the head error (thesis 2.7 digitised),
 * the track a seek of 10 a plus a runout a sin(w t), a = 1 um, w = 2 pi 50 rad/s ------------- */

typedef struct loop {
    hdd_servo_pivot_plan *pl;
    hdd_servo_pivot_work *w;
    size_t nsteps;
    double *u;   /* nsteps inputs */
    double *x;   /* (nsteps + 1) x n states */
    double *ev_t; int *ev_kind; double *ev_dev; size_t nev, cap;
} loop;

static double track(double t) { return 10e-6 + 1e-6 * sin(TWO_PI * 50.0 * t); }

static void loop_run(loop *L, const hdd_servo_pivot_params *p, double T, double tau, size_t nsteps)
{
    hdd_error e;
    hdd_error_clear(&e);
    memset(L, 0, sizeof *L);
    assert_int_equal(hdd_servo_pivot_plan_create(p, T, tau, NULL, &L->pl, &e), 0);
    assert_int_equal(hdd_servo_pivot_work_create(L->pl, &L->w, &e), 0);
    const size_t n = hdd_servo_pivot_plan_nstate(L->pl);
    L->nsteps = nsteps;
    L->u = calloc(nsteps, sizeof *L->u);
    L->x = calloc((nsteps + 1) * n, sizeof *L->x);
    L->cap = 100000;
    L->ev_t = calloc(L->cap, sizeof *L->ev_t);
    L->ev_kind = calloc(L->cap, sizeof *L->ev_kind);
    L->ev_dev = calloc(L->cap, sizeof *L->ev_dev);
    const double K1 = 177e3, K2 = 141.0;
    double e_prev = track(0.0) - hdd_servo_pivot_head(L->pl, L->w);
    memcpy(L->x, hdd_servo_pivot_state(L->w), n * sizeof *L->x);
    for (size_t k = 0; k < nsteps; k++) {
        const double t = (double)k * T;
        const double err_k = track(t) - hdd_servo_pivot_head(L->pl, L->w);
        const double u = K1 * err_k + K2 * (err_k - e_prev) / T;
        e_prev = err_k;
        L->u[k] = u;
        /* with a split tau the previous input acts over [0, tau) (an input delay of tau) */
        assert_int_equal(hdd_servo_pivot_step(L->pl, L->w, k ? L->u[k - 1] : 0.0, u, &e), 0);
        memcpy(L->x + (k + 1) * n, hdd_servo_pivot_state(L->w), n * sizeof *L->x);
        size_t ne;
        const hdd_servo_pivot_event *ev = hdd_servo_pivot_step_events(L->w, &ne);
        for (size_t j = 0; j < ne && L->nev < L->cap; j++) {
            L->ev_t[L->nev] = ev[j].t;
            L->ev_kind[L->nev] = ev[j].onset;
            /* off its boundary by more than the round-off of a root located to 2 ulp of the
             * scaled time: | |y_p| - r | / (r + |y_p'| h) */
            L->ev_dev[L->nev] = fabs(fabs(ev[j].y_p) - p->r) / (p->r + fabs(ev[j].v_p) * L->pl->seg[1].h);
            L->nev++;
        }
    }
}

static void loop_free(loop *L)
{
    hdd_servo_pivot_work_free(L->w);
    hdd_servo_pivot_plan_free(L->pl);
    free(L->u), free(L->x), free(L->ev_t), free(L->ev_kind), free(L->ev_dev);
}

/* ---- tests ------------------------------------------------------------------------------------ */

/* Without modes: the field equals (2.1)-(2.5) in the thesis's variables (y_g, theta). */
static void test_thesis_equations(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_params_default(&p);
    p.r = 2e-8;
    double A[16], b[4], f0[4];
    const double x[4] = {3e-8, -2e-7, 1.5e-4, 4e-3}; /* y_p, psi, y_p', psi' */
    const double F = 0.7;
    for (int side = -1; side <= 1; side++) {
        assert_int_equal(hdd_servo_pivot_regime(&p, side, A, b, f0, NULL), 0);
        double xd[4];
        for (int i = 0; i < 4; i++) {
            xd[i] = b[i] * F + f0[i];
            for (int j = 0; j < 4; j++) xd[i] += A[i + 4 * j] * x[j];
        }
        /* thesis: theta = -psi, y_g = y_p - l2 theta */
        const double th = -x[1], thd = -x[3];
        const double ypd = x[2];
        (void)th;
        const double Fb = side ? -(p.k * (x[0] + (-side) * p.r) + p.c * ypd) : 0.0;
        const double ygdd = (Fb + F) / p.M;            /* (2.1) */
        const double thdd = (p.l2 * Fb + p.l3 * F) / p.J; /* (2.2) */
        const double ypdd = ygdd + p.l2 * thdd;        /* (2.3) */
        assert_true(fabs(xd[0] - ypd) < 1e-20);
        assert_true(fabs(xd[1] + thd) < 1e-20);
        assert_true(fabs(xd[2] - ypdd) <= 1e-12 * fabs(ypdd));
        assert_true(fabs(xd[3] + thdd) <= 1e-12 * fabs(thdd));
    }
    /* the head (2.4): y_h = l1 theta - y_g */
    hdd_servo_pivot_plan *pl;
    hdd_servo_pivot_work *w;
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 1e-4, 0.0, NULL, &pl, NULL), 0);
    assert_int_equal(hdd_servo_pivot_work_create(pl, &w, NULL), 0);
    hdd_servo_pivot_work_reset(w, x);
    const double th = -x[1], yg = x[0] - p.l2 * th;
    assert_true(fabs(hdd_servo_pivot_head(pl, w) - (p.l1 * th - yg)) < 1e-18);
    hdd_servo_pivot_work_free(w);
    hdd_servo_pivot_plan_free(pl);
}

static void eigen_hz(const double *A, int n, double *f)
{
    double a[52 * 52], wr[52], wi[52], work[52 * 8], dummy[1];
    memcpy(a, A, (size_t)(n * n) * sizeof *a);
    int one = 1, lwork = 52 * 8, info;
    dgeev_("N", "N", &n, a, &n, wr, wi, dummy, &one, dummy, &one, work, &lwork, &info);
    assert_int_equal(info, 0);
    for (int i = 0; i < n; i++) f[i] = hypot(wr[i], wi[i]) / TWO_PI;
}

/* The rigid-arm bearing frequency sqrt(k (1/M + l2^2/J)) / 2 pi = 1201 Hz in contact; the
 * FE arm's coupled modes; the thesis's rigid body refused with the FE arm's modes. */
static void test_frequencies_and_consistency(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_params_default(&p);
    double A[52 * 52], B[52], C[52], f[52];
    assert_int_equal(hdd_servo_pivot_linear(&p, A, B, C, NULL), 0);
    eigen_hz(A, 4, f);
    double ftop = 0;
    for (int i = 0; i < 4; i++) ftop = fmax(ftop, f[i]);
    const double fb = sqrt(p.k * (1 / p.M + p.l2 * p.l2 / p.J)) / TWO_PI;
    assert_true(fabs(ftop - fb) < 1e-9 * fb);
    assert_true(fabs(fb - 1201.0) < 1.0);
    /* the FE arm: each coupled frequency above its clamped one (releasing the rotation and
     * adding the bearing raises the elastic modes: the clamped modes are a constraint of it) */
    hdd_servo_pivot_thesis_arm(&p, 0.0, 0.0);
    assert_int_equal(hdd_servo_pivot_linear(&p, A, B, C, NULL), 0);
    const int n = (int)hdd_servo_pivot_nstate(&p);
    eigen_hz(A, n, f);
    int nz = 0;
    for (int i = 0; i < n; i++) nz += f[i] < 1e-6;
    assert_int_equal(nz, 2); /* the free rotation about the pivot */
    /* the continuous PD law (2.7) on the head destabilises the coupled 936 Hz mode below a modal
     * damping of about 0.1 (docs/theory.md 7.5): A - b (K1 C + K2 C A) (C b = 0) */
    const double zetas[3] = {0.02, 0.05, 0.1}, growth[3] = {164.1, 71.8, -1.0};
    for (int z = 0; z < 3; z++) {
        hdd_servo_pivot_thesis_arm(&p, 0.0, zetas[z]);
        assert_int_equal(hdd_servo_pivot_linear(&p, A, B, C, NULL), 0);
        double CA[52] = {0}, Acl[52 * 52], wr[52], wi[52], work[52 * 8], dummy[1];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) CA[j] += C[i] * A[i + n * j];
        for (int j = 0; j < n; j++)
            for (int i = 0; i < n; i++) Acl[i + n * j] = A[i + n * j] - B[i] * (177e3 * C[j] + 141.0 * CA[j]);
        int one = 1, lwork = 52 * 8, info, nn = n;
        dgeev_("N", "N", &nn, Acl, &nn, wr, wi, dummy, &one, dummy, &one, work, &lwork, &info);
        double re = -INFINITY, fhz = 0;
        for (int i = 0; i < n; i++)
            if (wr[i] > re) re = wr[i], fhz = hypot(wr[i], wi[i]) / TWO_PI;
        print_message("continuous PD, zeta %.2f: largest real part %.1f 1/s at %.1f Hz\n", zetas[z], re, fhz);
        if (growth[z] > 0) assert_true(fabs(re - growth[z]) < 0.1 && fabs(fhz - 936) < 2);
        else assert_true(re < 0);
    }
    /* the thesis's rigid body (J about the pivot 1.0125e-3) with these modes (sum L_rz^2 =
     * 1.21e-3 kg m^2) is inconsistent */
    hdd_servo_pivot_params q;
    hdd_servo_pivot_params_default(&q);
    q.nmodes = p.nmodes;
    memcpy(q.modes, p.modes, sizeof q.modes);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_pivot_params_check(&q, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "more inertia"));
}

/* r = 0: the plan is the linear plant's zero-order hold, computed here by the block exponential
 * of (A, B) from hdd_servo_pivot_linear; a closed loop of 2000 samples agrees to round-off. */
static void test_r0_equals_linear(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 0.0, 0.1);
    const double T = 1.0 / (50.0 * 400.0);
    const size_t n = hdd_servo_pivot_nstate(&p);
    double A[52 * 52], B[52], C[52], Phi[52 * 52], G[52], S[1] = {0.0}, f[52];
    assert_int_equal(hdd_servo_pivot_linear(&p, A, B, C, NULL), 0);
    /* the block exponential of (A, B) in balanced units (velocities divided by the largest
     * eigenvalue modulus, any scale: this is the reference, not the plan's scaling) */
    eigen_hz(A, (int)n, f);
    double rho = 0;
    for (size_t i = 0; i < n; i++) rho = fmax(rho, TWO_PI * f[i]);
    const size_t d = n / 2;
    double As[52 * 52], Bs[52];
    for (size_t j = 0; j < n; j++) {
        for (size_t i = 0; i < n; i++) As[i + n * j] = A[i + n * j] * (j >= d ? rho : 1.0) / (i >= d ? rho : 1.0);
        Bs[j] = B[j] / (j >= d ? rho : 1.0);
    }
    hdd_expm_work *ew;
    assert_int_equal(hdd_expm_work_create(n + 1, &ew, NULL), 0);
    assert_int_equal(hdd_expm_block(ew, n, 1, As, n, Bs, n, S, 1, T, Phi, n, G, n, NULL), 0);
    hdd_expm_work_free(ew);
    for (size_t j = 0; j < n; j++) {
        for (size_t i = 0; i < n; i++) Phi[i + n * j] *= (i >= d ? rho : 1.0) / (j >= d ? rho : 1.0);
        G[j] *= j >= d ? rho : 1.0;
    }
    loop L;
    loop_run(&L, &p, T, 0.0, 2000);
    /* the one-step map: the plan's rows against (Phi, G), in balanced units per column */
    const sp_regime *rg = &L.pl->seg[1].reg[2];
    assert_int_equal(L.pl->seg[1].m, 1);
    double wmap = 0;
    for (size_t j = 0; j <= n; j++) {
        const double *ref = j < n ? Phi + n * j : G, *got = rg->E + n * j;
        double cmax = 0, dmax = 0;
        for (size_t i = 0; i < n; i++) {
            const double sc = (i >= d ? 1.0 / rho : 1.0) * (j < n && j >= d ? rho : 1.0);
            cmax = fmax(cmax, fabs(ref[i]) * sc);
            dmax = fmax(dmax, fabs(ref[i] - got[i]) * sc);
        }
        wmap = fmax(wmap, dmax / cmax);
    }
    double x[52] = {0}, xn[52], maxdev = 0, maxx = 0, maxy = 0, maxdy = 0;
    for (size_t k = 0; k < L.nsteps; k++) {
        for (size_t i = 0; i < n; i++) {
            xn[i] = G[i] * L.u[k];
            for (size_t j = 0; j < n; j++) xn[i] += Phi[i + n * j] * x[j];
        }
        memcpy(x, xn, n * sizeof *x);
        double y = 0, yl = 0;
        for (size_t i = 0; i < n; i++) y += C[i] * x[i], yl += C[i] * L.x[(k + 1) * n + i];
        maxy = fmax(maxy, fabs(y));
        maxdy = fmax(maxdy, fabs(y - yl));
        for (size_t i = 0; i < n; i++) {
            maxdev = fmax(maxdev, fabs(x[i] - L.x[(k + 1) * n + i]) / (fabs(x[i]) + 1e-300));
            maxx = fmax(maxx, fabs(x[i]));
        }
    }
    (void)maxdev, (void)maxx;
    print_message("r = 0 vs the linear plant's ZOH: one-step map %.2g (balanced, per column); closed loop of 2000 "
                  "samples: head %.3g of its range %.3g m\n",
                  wmap, maxdy / maxy, maxy);
    assert_true(wmap < 1e-13);
    assert_true(maxdy <= 1e-10 * maxy);
    assert_int_equal(hdd_servo_pivot_events_total(L.w), 0);
    loop_free(&L);
}

/* The planned Taylor terms of each regime sum to its exponential rows. */
static void test_taylor_sums_to_expm(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.02);
    hdd_servo_pivot_plan *pl;
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 5e-5, 1.7e-5, NULL, &pl, NULL), 0);
    const size_t n = pl->n, na = n + 2;
    for (int q = 0; q < 6; q++) {
        const sp_segment *sg = &pl->seg[q / 3];
        if (q % 3 == 0) {
            print_message("segment %d: %zu sub-steps, rho h %.3f, terms %d\n", q / 3, sg->m, pl->rho * sg->h,
                          sg->reg[0].nterms);
            assert_true(pl->rho * sg->h <= 0.5);
        }
        const sp_regime *rg = &sg->reg[q % 3];
        /* in the balanced units (velocities / rho), relative to each column's largest entry */
        double worst = 0;
        const double sc = pl->rho;
        for (size_t j = 0; j < na; j++) {
            const double dj = j >= pl->d && j < n ? sc : 1.0;
            double colmax = 0;
            for (size_t i = 0; i < n; i++) colmax = fmax(colmax, fabs(rg->E[i + j * n]) * dj / (i >= pl->d ? sc : 1.0));
            for (size_t i = 0; i < n; i++) {
                double s = 0;
                for (int k = rg->nterms - 1; k >= 0; k--) s += rg->T[(size_t)k * n * na + i + j * n];
                worst = fmax(worst, fabs(s - rg->E[i + j * n]) * dj / (i >= pl->d ? sc : 1.0) / colmax);
            }
        }
        print_message("regime %d: |sum T_k - E| %.2g of the column\n", q % 3 - 1, worst);
        assert_true(worst < 1e-12);
    }
    hdd_servo_pivot_plan_free(pl);
}

/* CVODE with root finding over the same held inputs. */
static void cvode_case(double tau_frac)
{
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.1); /* R = r / a = 1e-2, the thesis's base clearance */
    const double T = 1.0 / (50.0 * 400.0), tau = tau_frac * T;
    const size_t nsteps = 600;
    loop L;
    loop_run(&L, &p, T, tau, nsteps);
    const size_t n = hdd_servo_pivot_plan_nstate(L.pl);
    print_message("transitions in %zu samples: %zu\n", nsteps, L.nev);
    assert_true(L.nev > 20);
    SUNContext ctx;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    N_Vector y = N_VNew_Serial((sunindextype)n, ctx), at = N_VNew_Serial((sunindextype)n, ctx);
    double *yv = N_VGetArrayPointer(y), *av = N_VGetArrayPointer(at);
    double range[52] = {0};
    for (size_t k = 0; k <= nsteps; k++)
        for (size_t i = 0; i < n; i++) range[i] = fmax(range[i], fabs(L.x[k * n + i]));
    for (size_t i = 0; i < n; i++) av[i] = 1e-14 * range[i];
    memset(yv, 0, n * sizeof *yv);
    field f = {&p, 0.0, 0};
    void *mem = CVodeCreate(CV_BDF, ctx);
    assert_int_equal(CVodeInit(mem, rhs_fn, 0.0, y), CV_SUCCESS);
    CVodeSetUserData(mem, &f);
    CVodeSVtolerances(mem, 1e-12, at);
    SUNMatrix J = SUNDenseMatrix((sunindextype)n, (sunindextype)n, ctx);
    SUNLinearSolver LS = SUNLinSol_Dense(y, J, ctx);
    CVodeSetLinearSolver(mem, LS, J);
    CVodeSetMaxNumSteps(mem, 1000000);
    CVodeRootInit(mem, 2, roots_fn);
    double worst = 0, worst_t = 0;
    size_t nev = 0;
    sunrealtype t = 0;
    for (size_t j = 0; j < 2 * nsteps; j++) {
        const size_t k = j / 2;
        if (j % 2 == 0 && tau == 0) continue;
        f.F = j % 2 ? L.u[k] : (k ? L.u[k - 1] : 0.0);
        const double tout = j % 2 ? (double)(k + 1) * T : (double)k * T + tau;
        CVodeReInit(mem, t, y);
        CVodeSetStopTime(mem, tout);
        while (t < tout) {
            int flag = CVode(mem, tout, y, &t, CV_NORMAL);
            assert_true(flag >= 0);
            if (flag == CV_ROOT_RETURN) {
                int info[2] = {0, 0};
                CVodeGetRootInfo(mem, info);
                const int sd = info[0] ? 1 : -1;
                if (nev < L.nev) worst_t = fmax(worst_t, fabs(t - L.ev_t[nev]));
                nev++;
                f.side = f.side == 0 ? sd : 0;
                CVodeReInit(mem, t, y);
            }
        }
        if (j % 2)
            for (size_t i = 0; i < n; i++) worst = fmax(worst, fabs(yv[i] - L.x[(k + 1) * n + i]) / range[i]);
    }
    print_message("tau = %.2f T: CVODE vs exact: state %.3g of each component's range, event times %.3g s (%zu vs "
                  "%zu events)\n",
                  tau_frac, worst, worst_t, nev, L.nev);
    assert_int_equal(nev, L.nev);
    assert_true(worst < 1e-9);
    assert_true(worst_t < 1e-9 * T);
    CVodeFree(&mem);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(y);
    N_VDestroy(at);
    SUNContext_Free(&ctx);
    loop_free(&L);
}

static void test_against_cvode(void **state)
{
    (void)state;
    cvode_case(0.0);
    cvode_case(0.37); /* an input delay of 0.37 T: the previous input over [0, 0.37 T) */
}

/* Transitions on their boundary to round-off, in a longer closed loop with many of them. */
static void test_events_on_boundary(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.1);
    loop L;
    loop_run(&L, &p, 1.0 / (50.0 * 400.0), 0.0, 4000);
    double worst = 0;
    for (size_t j = 0; j < L.nev; j++) worst = fmax(worst, L.ev_dev[j]);
    print_message("%zu transitions, max | |y_p| - r | / (r + |y_p'| h) = %.3g = %.2f eps\n", L.nev, worst,
                  worst / 2.220446049250313e-16);
    assert_true(L.nev > 50);
    assert_true(worst <= 4.0 * 2.220446049250313e-16);
    /* onsets and separations alternate */
    for (size_t j = 1; j < L.nev; j++) assert_int_not_equal(L.ev_kind[j], L.ev_kind[j - 1]);
    loop_free(&L);
}

/* Energy: undamped modes, zero input. Free flight keeps it to round-off; with an undamped
 * bearing (c = 0) a run with impacts keeps it too; with the thesis's c it falls only in contact. */
static void test_energy(void **state)
{
    (void)state;
    for (int undamped = 0; undamped <= 1; undamped++) {
        hdd_servo_pivot_params p;
        hdd_servo_pivot_thesis_arm(&p, 1e-6, 0.0);
        if (undamped) p.c = 0.0;
        hdd_servo_pivot_plan *pl;
        hdd_servo_pivot_work *w;
        assert_int_equal(hdd_servo_pivot_plan_create(&p, 5e-5, 0.0, NULL, &pl, NULL), 0);
        assert_int_equal(hdd_servo_pivot_work_create(pl, &w, NULL), 0);
        const size_t n = pl->n, d = pl->d;
        double x0[52] = {0};
        x0[d] = 2e-3;       /* y_p' m/s: reaches the clearance in 0.5 ms */
        x0[d + 1] = 0.05;   /* psi' rad/s */
        x0[2] = 1e-7;       /* first mode displaced */
        hdd_servo_pivot_work_reset(w, x0);
        const double E0 = hdd_servo_pivot_energy(&p, x0);
        double worst_free = 0, worst_all = 0;
        size_t free_steps = 0, contact_steps = 0;
        for (int k = 0; k < 4000; k++) {
            double xs[52];
            memcpy(xs, hdd_servo_pivot_state(w), n * sizeof *xs);
            const int s0 = hdd_servo_pivot_side(w);
            const double Es = hdd_servo_pivot_energy(&p, xs);
            assert_int_equal(hdd_servo_pivot_step(pl, w, 0.0, 0.0, NULL), 0);
            size_t ne;
            hdd_servo_pivot_step_events(w, &ne);
            const double Ee = hdd_servo_pivot_energy(&p, hdd_servo_pivot_state(w));
            if (s0 == 0 && ne == 0) {
                worst_free = fmax(worst_free, fabs(Ee - Es) / E0);
                free_steps++;
            } else
                contact_steps++;
            worst_all = fmax(worst_all, fabs(Ee - E0) / E0);
            if (!undamped && s0 == 0 && ne == 0) assert_true(Ee <= E0 * (1 + 1e-12));
        }
        print_message("%s bearing: %zu free steps, energy kept to %.2g; %zu steps with contact, %zu transitions; "
                      "whole run %.2g\n",
                      undamped ? "undamped" : "damped", free_steps, worst_free, contact_steps,
                      hdd_servo_pivot_events_total(w), worst_all);
        assert_true(free_steps > 100 && hdd_servo_pivot_events_total(w) > 4);
        assert_true(worst_free < 1e-12);
        if (undamped) assert_true(worst_all < 1e-10);
        else assert_true(worst_all > 1e-3); /* contact damping took energy */
        hdd_servo_pivot_work_free(w);
        hdd_servo_pivot_plan_free(pl);
    }
}

/* ---- FE import --------------------------------------------------------------------------------- */

typedef struct fe_fixture {
    hdd_fe_model *m;
    hdd_fe_modes *r;
    char dir[256];
} fe_fixture;

static int fe_setup(void **state)
{
    fe_fixture *fx = calloc(1, sizeof *fx);
    char deck[512];
    snprintf(deck, sizeof deck, "%s/examples/thesis/arm.inp", HDD_SOURCE_DIR);
    hdd_error e;
    hdd_error_clear(&e);
    if (hdd_fe_inp_read(deck, &fx->m, NULL, &e)) return -1;
    hdd_fe_options o;
    hdd_fe_options_default(&o);
    if (hdd_fe_modal(fx->m, &o, &fx->r, &e)) return -1;
    snprintf(fx->dir, sizeof fx->dir, "/tmp/hddyn_test_pivot_%ld", (long)getpid());
    hdd_outset *os;
    hdd_fe_write_opts wo;
    hdd_fe_write_opts_default(&wo);
    wo.nplots = 0;
    if (hdd_outset_create(fx->dir, &os, &e) || hdd_fe_write_results(os, fx->m, fx->r, &wo, &e) ||
        hdd_outset_commit(os, &e))
        return -1;
    hdd_outset_free(os);
    *state = fx;
    return 0;
}

static int fe_teardown(void **state)
{
    fe_fixture *fx = *state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", fx->dir);
    if (system(cmd) != 0) return -1;
    hdd_fe_modes_free(fx->r);
    hdd_fe_model_free(fx->m);
    free(fx);
    return 0;
}

static const hdd_servo_pivot_fe_spec arm_spec = {17, 2, 11, 2, 0.02, 0.0, 1e-9};

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

static double params_diff(const hdd_servo_pivot_params *a, const hdd_servo_pivot_params *b)
{
    assert_int_equal(a->nmodes, b->nmodes);
    double w = fmax(fmax(rel(a->M, b->M), rel(a->J, b->J)), fmax(rel(a->l1, b->l1), rel(a->l3, b->l3)));
    w = fmax(w, rel(a->l2, b->l2));
    for (size_t i = 0; i < a->nmodes; i++) {
        const hdd_servo_pivot_mode *x = &a->modes[i], *y = &b->modes[i];
        w = fmax(w, rel(x->freq_hz, y->freq_hz));
        w = fmax(w, fmax(rel(x->phi_in, y->phi_in), rel(x->phi_out, y->phi_out)));
        w = fmax(w, fmax(rel(x->L_y, y->L_y), rel(x->L_rz, y->L_rz)));
        assert_true(x->zeta == y->zeta);
    }
    return w;
}

static void test_fe_import(void **state)
{
    fe_fixture *fx = *state;
    hdd_error e;
    hdd_error_clear(&e);
    hdd_servo_pivot_params mem, file, table;
    hdd_servo_pivot_params_default(&mem);
    hdd_servo_pivot_params_default(&file);
    assert_int_equal(hdd_servo_pivot_from_fe(fx->m, fx->r, &arm_spec, &mem, &e), 0);
    assert_int_equal(hdd_servo_pivot_read_fe(fx->dir, &arm_spec, &file, &e), 0);
    hdd_servo_pivot_thesis_arm(&table, 0.0, 0.02);
    const double d1 = params_diff(&file, &mem), d2 = params_diff(&table, &mem);
    print_message("FE import: files vs memory %.2g, shipped table vs memory %.2g (relative)\n", d1, d2);
    assert_int_equal(mem.nmodes, 4);
    assert_true(d1 < 1e-9 && d2 < 1e-9);
    /* the mass-normalised shapes: the couplings' effective masses are the FE's */
    for (size_t i = 0; i < mem.nmodes; i++) {
        /* mode numbers of the in-plane modes in the deck's solution */
        static const size_t idx[4] = {1, 4, 5, 9};
        assert_true(rel(mem.modes[i].L_y * mem.modes[i].L_y, fx->r->eff_mass[6 * idx[i] + 1]) < 1e-12);
        assert_true(rel(mem.modes[i].L_rz * mem.modes[i].L_rz, fx->r->eff_mass[6 * idx[i] + 5]) < 1e-12);
    }
    /* the rigid body: the deck's total mass and inertia about the pivot */
    assert_true(rel(mem.M, fx->r->total_mass) < 1e-12);
    assert_true(rel(mem.J + mem.M * mem.l2 * mem.l2, fx->r->inertia[8]) < 1e-12);
}

static void expect_fail(const char *dir, const hdd_servo_pivot_fe_spec *s, int code, const char *file_part,
                        const char *msg_part)
{
    hdd_servo_pivot_params p;
    hdd_servo_pivot_params_default(&p);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_pivot_read_fe(dir, s, &p, &e), code);
    char buf[2048];
    hdd_error_format(&e, buf, sizeof buf);
    print_message("  %s\n", buf);
    if (file_part) assert_non_null(strstr(e.file, file_part));
    assert_non_null(strstr(e.msg, msg_part));
}

static void test_fe_errors(void **state)
{
    fe_fixture *fx = *state;
    char dir[300], cmd[2400];
    snprintf(dir, sizeof dir, "%s_bad", fx->dir);
    hdd_servo_pivot_fe_spec s = arm_spec;
    expect_fail("/nonexistent/dir", &s, HDD_EPARSE, "frequencies.csv", "cannot open");
    s.out_node = 99;
    expect_fail(fx->dir, &s, HDD_EPARSE, "nodes.csv", "node 99 is not in the FE model");
    s = arm_spec;
    s.in_dof = 1;
    expect_fail(fx->dir, &s, HDD_EINVAL, NULL, "must be uy");
    s = arm_spec;
    /* a directory without nodes.csv (an older hddyn modal) */
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -r '%s' '%s' && rm '%s/nodes.csv'", dir, fx->dir, dir, dir);
    assert_int_equal(system(cmd), 0);
    expect_fail(dir, &s, HDD_EPARSE, "nodes.csv", "cannot open");
    /* frequencies.csv without partic_rz */
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s' && cp -r '%s' '%s' && sed -i '1s/partic_rz/partic_qq/' '%s/frequencies.csv'", dir, fx->dir,
             dir, dir);
    assert_int_equal(system(cmd), 0);
    expect_fail(dir, &s, HDD_EPARSE, "frequencies.csv", "partic_rz");
    /* a shape row cut short */
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && cp -r '%s' '%s' && sed -i '3s/,[^,]*$//;3s/,[^,]*,[^,]*,[^,]*,[^,]*$//' '%s/mode_shapes.csv'",
             dir, fx->dir, dir, dir);
    assert_int_equal(system(cmd), 0);
    hdd_servo_pivot_fe_spec s2 = arm_spec;
    s2.in_node = 2; /* row 3 is node 2 of mode 1 */
    expect_fail(dir, &s2, HDD_EPARSE, "mode_shapes.csv", "not a number");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
    /* an FE solution with rigid modes (pivot not clamped) */
    hdd_fe_modes r = *fx->r;
    int rig[16] = {1};
    r.rigid = rig;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_params_default(&p);
    hdd_error e;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_pivot_from_fe(fx->m, &r, &arm_spec, &p, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "clamped"));
}

static void test_bad_params(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_error e;
    const struct {
        const char *what;
        double *field;
        double v;
    } cases[] = {{"r", &p.r, -1e-9}, {"M", &p.M, 0.0}, {"J", &p.J, -1.0}, {"k", &p.k, -1.0}, {"c", &p.c, NAN}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        hdd_servo_pivot_params_default(&p);
        *cases[i].field = cases[i].v;
        hdd_error_clear(&e);
        hdd_servo_pivot_plan *pl = NULL;
        assert_int_equal(hdd_servo_pivot_plan_create(&p, 1e-4, 0.0, NULL, &pl, &e), HDD_EINVAL);
        assert_null(pl);
        assert_non_null(strstr(e.msg, cases[i].what));
    }
    hdd_servo_pivot_thesis_arm(&p, 0.0, 0.01);
    p.modes[1].zeta = -0.1;
    hdd_error_clear(&e);
    assert_int_equal(hdd_servo_pivot_params_check(&p, &e), HDD_EINVAL);
    assert_non_null(strstr(e.msg, "mode 2"));
    hdd_servo_pivot_thesis_arm(&p, 0.0, 0.01);
    hdd_servo_pivot_plan *pl = NULL;
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 0.0, 0.0, NULL, &pl, &e), HDD_EINVAL);
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 1e-4, 1e-4, NULL, &pl, &e), HDD_EINVAL);
}

/* ---- no allocation in the step; chattering bound ----------------------------------------- */

/* plan and work are made under the checking allocator A, the steps get a context of another, B:
 * neither may make a block while stepping */
static void test_no_alloc_and_chatter(void **state)
{
    (void)state;
    hdd_servo_pivot_params p;
    hdd_servo_pivot_thesis_arm(&p, 1e-8, 0.02);
    hdd_servo_pivot_plan *pl;
    hdd_servo_pivot_work *w;
    tag_three al;
    tag_three_init(&al);
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 5e-5, 0.0, NULL, &pl, &al.ea), 0);
    assert_int_equal(hdd_servo_pivot_work_create(pl, &w, &al.ea), 0);
    const long made = atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc);
    assert_true(made > 0);
    for (int k = 0; k < 400; k++) {
        const double u = k < 200 ? 2.0 : -2.0;
        assert_int_equal(hdd_servo_pivot_step(pl, w, u, u, &al.eb), 0);
    }
    assert_int_equal(atomic_load(&al.A.nalloc) + atomic_load(&al.A.nrealloc), made);
    assert_int_equal(atomic_load(&al.B.nalloc) + atomic_load(&al.B.nrealloc), 0);
    assert_true(hdd_servo_pivot_events_total(w) > 0);
    hdd_servo_pivot_work_free(w);
    hdd_servo_pivot_plan_free(pl);
    assert_int_equal(atomic_load(&al.A.live), 0);
    /* a bound of one transition per period: the first period with two fails, naming the time */
    hdd_servo_pivot_options o;
    hdd_servo_pivot_options_default(&o);
    o.max_events_per_step = 1;
    assert_int_equal(hdd_servo_pivot_plan_create(&p, 5e-4, 0.0, &o, &pl, NULL), 0);
    assert_int_equal(hdd_servo_pivot_work_create(pl, &w, NULL), 0);
    hdd_error e;
    hdd_error_clear(&e);
    int rc = 0;
    for (int k = 0; k < 2000 && rc == 0; k++) rc = hdd_servo_pivot_step(pl, w, k % 2 ? 20.0 : -20.0, k % 2 ? 20.0 : -20.0, &e);
    assert_int_equal(rc, HDD_ENOCONV);
    assert_non_null(strstr(e.msg, "chattering"));
    hdd_servo_pivot_work_free(w);
    hdd_servo_pivot_plan_free(pl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_thesis_equations),
        cmocka_unit_test(test_frequencies_and_consistency),
        cmocka_unit_test(test_r0_equals_linear),
        cmocka_unit_test(test_taylor_sums_to_expm),
        cmocka_unit_test(test_against_cvode),
        cmocka_unit_test(test_events_on_boundary),
        cmocka_unit_test(test_energy),
        cmocka_unit_test(test_bad_params),
        cmocka_unit_test(test_no_alloc_and_chatter),
        cmocka_unit_test_setup_teardown(test_fe_import, fe_setup, fe_teardown),
        cmocka_unit_test_setup_teardown(test_fe_errors, fe_setup, fe_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
