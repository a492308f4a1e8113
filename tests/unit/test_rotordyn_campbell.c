/* test_rotordyn_campbell.c: the finite-element rotor over speed: mode tracking through a
 * crossing that a frequency sort swaps, critical speeds and the onset of instability,
 * unbalance response against a static solve and against the critical speed, eigenvalues
 * against a CVODE time integration, and the lumped limit against the thesis's chain
 * (Table 4.2 and hdd_rotor_modes_solve); the ARPACK path against the dense one on a lightly
 * and on a heavily damped rotor, and the one rule by which both decide which roots are modes;
 * which solver `auto` picks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <cvode/cvode.h>
#include <lapacke.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "hddyn/rotor.h"
#include "hddyn/rotordyn.h"

#define RPM (M_PI / 30)

/* A stiff symmetric shaft with a large thin disk at its centre on soft bearings: the
 * cylindrical (translation) and conical (tilt) modes are exactly uncoupled by symmetry, and
 * the backward conical branch falls through the flat cylindrical pair near 4900 rpm. */
static hdd_rotordyn_model *rigid_rotor(double kxy, double cxx)
{
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(5, 1, 2, &m, NULL), HDD_OK);
    for (size_t i = 0; i < 5; i++)
        m->z[i] = 0.125 * (double)i;
    for (size_t e = 0; e < 4; e++)
        m->od[e] = 0.1;
    m->E = 211e9;
    m->G = 81.2e9;
    m->rho = 7810;
    m->disks[0].node = 2;
    hdd_rotordyn_disk_annulus(0.02, 0.5, 0.1, 7810, &m->disks[0]);
    for (size_t b = 0; b < 2; b++) {
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 1, NULL), HDD_OK);
        m->bearings[b].node = b ? 4 : 0;
        m->bearings[b].k[HDD_RD_XX][0] = m->bearings[b].k[HDD_RD_YY][0] = 1e6;
        m->bearings[b].k[HDD_RD_XY][0] = kxy;
        m->bearings[b].k[HDD_RD_YX][0] = -kxy;
        m->bearings[b].c[HDD_RD_XX][0] = m->bearings[b].c[HDD_RD_YY][0] = cxx;
    }
    return m;
}

static hdd_rotordyn_plan *plan_of(const hdd_rotordyn_model *m, size_t nmodes)
{
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = nmodes;
    hdd_rotordyn_plan *p = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    return p;
}

static void test_tracking_through_crossing(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = rigid_rotor(0, 0);
    hdd_rotordyn_plan *p = plan_of(m, 4);
    double w[60];
    for (int k = 0; k < 60; k++)
        w[k] = (100 + 10000.0 * k / 59) * RPM;
    hdd_rd_campbell *c = NULL;
    assert_int_equal(hdd_rotordyn_campbell(p, w, 60, NULL, &c, NULL), HDD_OK);
    assert_int_equal(c->nbranches, 4);
    /* each branch keeps its whirl direction and is smooth; one of them (backward conical)
     * changes its rank in the frequency sort, which a sort would have swapped */
    int rank_changed = 0;
    for (size_t b = 0; b < 4; b++) {
        int whirl = -1;
        long rank0 = -1;
        double prev = -1, prev_d = 0;
        for (size_t k = 0; k < 60; k++) {
            long j = -1;
            for (size_t q = 0; q < c->at[k].nmodes; q++)
                if (c->branch[k * c->nmodes + q] == b) j = (long)q;
            assert_true(j >= 0);
            if (whirl < 0) whirl = c->at[k].whirl[j];
            assert_int_equal(c->at[k].whirl[j], whirl);
            if (rank0 < 0) rank0 = j;
            if (j != rank0) rank_changed = 1;
            double f = c->at[k].wd[j];
            if (k >= 2) {
                /* no jump: the second difference stays small next to the first */
                double d = f - prev;
                assert_true(fabs(d - prev_d) <= 0.2 * fabs(prev_d) + 1e-6 * f);
                prev_d = d;
            } else if (k == 1) {
                prev_d = f - prev;
            }
            prev = f;
        }
    }
    assert_true(rank_changed);
    assert_true(c->mac_min > 0.99);
    /* the crossing is a critical-speed-free region; 1X crossings exist for the flat branches */
    double h = 1;
    hdd_rd_critical *cr = NULL;
    size_t ncr = 0;
    assert_int_equal(hdd_rotordyn_criticals(c, &h, 1, &cr, &ncr, NULL), HDD_OK);
    assert_true(ncr >= 2);
    for (size_t i = 0; i < ncr; i++) {
        /* at the critical speed the branch's frequency equals the speed */
        size_t k = 0;
        while (k + 1 < 60 && w[k + 1] < cr[i].omega)
            k++;
        assert_true(cr[i].omega >= w[k] && cr[i].omega <= w[k + 1]);
    }
    hdd_mem_free(hdd_error_allocator(NULL), cr); /* made with the context NULL: the default */
    double on;
    size_t ob;
    assert_int_equal(hdd_rotordyn_onset(c, 1e-9, &on, &ob), 0); /* undamped, no cross-coupling */
    hdd_rd_campbell_free(c);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* Cross-coupled stiffness kxy = -kyx with direct damping: the forward modes lose damping with
 * speed only when kxy grows with speed; here a constant kxy destabilises the forward whirl
 * once k_xy exceeds the damping's c w: zeta of forward modes is below that of backward
 * ones, and the onset is where a forward branch's zeta crosses zero. */
static void test_cross_coupling_onset(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = rigid_rotor(0, 300);
    hdd_rotordyn_plan *p0 = plan_of(m, 4);
    hdd_rd_modes *md = NULL;
    assert_int_equal(hdd_rd_modes_create(4, 20, &md, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(p0, 1000 * RPM, md, NULL), HDD_OK);
    for (size_t k = 0; k < 4; k++)
        assert_true(md->zeta[k] > 0); /* damped, stable */
    hdd_rotordyn_plan_free(p0);
    hdd_rotordyn_model_free(m);
    /* kxy = -kyx > 0 feeds forward whirl: with the cylindrical mode at w, the energy balance
     * c w^2 = kxy w gives instability for kxy > c w (Friswell sec. 5.6) */
    m = rigid_rotor(2e5, 300);
    hdd_rotordyn_plan *p = plan_of(m, 4);
    assert_int_equal(hdd_rotordyn_solve(p, 1000 * RPM, md, NULL), HDD_OK);
    int fw_unstable = 0, bw_stable = 1;
    for (size_t k = 0; k < 4; k++) {
        if (md->whirl[k] == HDD_RD_FORWARD && md->zeta[k] < 0) fw_unstable = 1;
        if (md->whirl[k] == HDD_RD_BACKWARD && md->zeta[k] <= 0) bw_stable = 0;
    }
    assert_true(fw_unstable && bw_stable);
    hdd_rd_modes_free(md);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* Unbalance response: at low speed X / Omega^2 tends to the static deflection under
 * me (1, -i); on an isotropic rotor every orbit is a forward circle; on a lightly damped
 * rotor the response peaks at the forward 1X critical speed. */
static void test_unbalance(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = rigid_rotor(0, 50);
    hdd_rotordyn_plan *p = plan_of(m, 4);
    hdd_rd_unbalance u[2] = {{2, 1e-3, 30}, {4, 5e-4, -60}};
    double X[40], S[40], F[40] = {0};
    for (int k = 0; k < 2; k++) {
        double ph = u[k].phase_deg * M_PI / 180;
        F[4 * u[k].node] += u[k].me * cos(ph);
        F[20 + 4 * u[k].node] += u[k].me * sin(ph);
        F[4 * u[k].node + 1] += u[k].me * sin(ph); /* -i e^{i ph} = sin ph - i cos ph */
        F[20 + 4 * u[k].node + 1] -= u[k].me * cos(ph);
    }
    /* the difference is i Omega C K^-1 F + O(Omega^2): first order in Omega, and it halves
     * with Omega */
    double dW[2];
    for (int q = 0; q < 2; q++) {
        const double W = q ? 5e-3 : 1e-2;
        assert_int_equal(hdd_rotordyn_unbalance(p, W, 2, u, X, X + 20, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_static(p, W, F, F + 20, S, S + 20, NULL), HDD_OK);
        double d = 0, s = 0;
        for (int i = 0; i < 20; i++) {
            d = fmax(d, hypot(X[i] / (W * W) - S[i], X[20 + i] / (W * W) - S[20 + i]));
            s = fmax(s, hypot(S[i], S[20 + i]));
        }
        assert_true(s > 0 && d < 1e-5 * s);
        dW[q] = d;
    }
    assert_true(fabs(dW[0] / dW[1] - 2) < 0.05);
    /* forward circles */
    for (size_t n = 0; n < 5; n++) {
        double a, b;
        assert_int_equal(hdd_rotordyn_orbit(X[4 * n], X[20 + 4 * n], X[4 * n + 1], X[20 + 4 * n + 1], &a, &b), 1);
        assert_true(fabs(a - b) < 1e-9 * a);
    }
    /* the peak of the response over speed is at the forward critical speed */
    double w[400];
    for (int k = 0; k < 400; k++)
        w[k] = (200 + 8000.0 * k / 399) * RPM;
    hdd_rd_campbell *c = NULL;
    assert_int_equal(hdd_rotordyn_campbell(p, w, 400, NULL, &c, NULL), HDD_OK);
    double h = 1;
    hdd_rd_critical *cr = NULL;
    size_t ncr = 0;
    assert_int_equal(hdd_rotordyn_criticals(c, &h, 1, &cr, &ncr, NULL), HDD_OK);
    double wc = -1;
    for (size_t i = 0; i < ncr; i++)
        if (cr[i].whirl == HDD_RD_FORWARD) {
            wc = cr[i].omega;
            break;
        }
    assert_true(wc > 0);
    double best = 0, wbest = 0;
    for (int k = 0; k < 400; k++) {
        assert_int_equal(hdd_rotordyn_unbalance(p, w[k], 1, u, X, X + 20, NULL), HDD_OK);
        double a;
        hdd_rotordyn_orbit(X[8], X[28], X[9], X[29], &a, NULL);
        if (a > best) {
            best = a;
            wbest = w[k];
        }
    }
    assert_true(fabs(wbest - wc) < 1.5 * (w[1] - w[0]) + 0.01 * wc);
    hdd_mem_free(hdd_error_allocator(NULL), cr); /* made with the context NULL: the default */
    hdd_rd_campbell_free(c);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* ---- eigenvalues against a time integration ---- */
typedef struct ode {
    size_t n;
    const double *A; /* 2n x 2n first-order matrix */
} ode;

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
    (void)t;
    const ode *o = ud;
    size_t N = 2 * o->n;
    const double *z = N_VGetArrayPointer(y);
    double *dz = N_VGetArrayPointer(yd);
    for (size_t i = 0; i < N; i++) {
        double s = 0;
        for (size_t j = 0; j < N; j++)
            s += o->A[i + N * j] * z[j];
        dz[i] = s;
    }
    return 0;
}

static void test_eigen_against_cvode(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = rigid_rotor(1e5, 400);
    const double W = 3000 * RPM;
    size_t n = 20, N = 40;
    hdd_rotordyn_plan *p = plan_of(m, 4);
    hdd_rd_modes *md = NULL;
    assert_int_equal(hdd_rd_modes_create(4, n, &md, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(p, W, md, NULL), HDD_OK);
    /* the first-order matrix from the assembled matrices, independently of eigen.c */
    double M[400], G[400], K[400], C[400] = {0}, T[400], A[1600] = {0};
    hdd_rotordyn_assemble(m, M, G, K);
    assert_int_equal(hdd_rotordyn_assemble_bearings(m, W, K, C, NULL), HDD_OK);
    for (size_t i = 0; i < n; i++)
        A[i + N * (n + i)] = 1;
    lapack_int ipiv[20];
    double Mc[400];
    for (int pass = 0; pass < 2; pass++) {
        for (size_t i = 0; i < 400; i++)
            T[i] = pass ? C[i] + W * G[i] : K[i];
        memcpy(Mc, M, sizeof Mc);
        assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, 20, 20, Mc, 20, ipiv, T, 20), 0);
        for (size_t j = 0; j < n; j++)
            for (size_t i = 0; i < n; i++)
                A[(n + i) + N * (pass ? n + j : j)] = -T[i + n * j];
    }
    ode o = {n, A};
    SUNContext ctx;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    for (size_t k = 0; k < 4; k++) {
        double complex s = md->s_re[k] + I * md->s_im[k];
        N_Vector y = N_VNew_Serial((sunindextype)N, ctx);
        double *z = N_VGetArrayPointer(y), xmax = 0;
        for (size_t i = 0; i < n; i++) {
            double complex x = md->shape_re[k * n + i] + I * md->shape_im[k * n + i];
            z[i] = creal(x);
            z[n + i] = creal(s * x);
            xmax = fmax(xmax, cabs(x));
        }
        void *cv = CVodeCreate(CV_BDF, ctx);
        assert_non_null(cv);
        assert_int_equal(CVodeInit(cv, rhs, 0.0, y), CV_SUCCESS);
        assert_int_equal(CVodeSetUserData(cv, &o), CV_SUCCESS);
        assert_int_equal(CVodeSStolerances(cv, 1e-11, 1e-13 * xmax), CV_SUCCESS);
        SUNMatrix J = SUNDenseMatrix((sunindextype)N, (sunindextype)N, ctx);
        SUNLinearSolver LS = SUNLinSol_Dense(y, J, ctx);
        assert_int_equal(CVodeSetLinearSolver(cv, LS, J), CV_SUCCESS);
        assert_int_equal(CVodeSetMaxNumSteps(cv, 1000000), CV_SUCCESS);
        /* two periods: the free response of one mode is Re(x e^{s t}) */
        double Tend = 2 * 2 * M_PI / md->wd[k], t = 0;
        assert_true(CVode(cv, Tend, y, &t, CV_NORMAL) >= 0);
        double complex e = cexp(s * t), err = 0;
        for (size_t i = 0; i < n; i++) {
            double complex x = md->shape_re[k * n + i] + I * md->shape_im[k * n + i];
            err = fmax(creal(err), fabs(z[i] - creal(x * e)));
        }
        /* the amplitude changed by exp(-zeta wn t), which the check must see */
        assert_true(fabs(md->zeta[k]) > 1e-4);
        assert_true(creal(err) < 1e-7 * xmax);
        SUNLinSolFree(LS);
        SUNMatDestroy(J);
        N_VDestroy(y);
        CVodeFree(&cv);
    }
    SUNContext_Free(&ctx);
    hdd_rd_modes_free(md);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* The thesis spindle (the built-in scenario) with a massless shaft, point-mass disks (the
 * tilts locked, so Ip and Id do not enter), Euler-Bernoulli elements, one element per
 * segment: each element is the guided segment 12 E I / L^3 of the lumped chain. */
static void test_lumped_limit(void **state)
{
    (void)state;
    const char *sets[] = {"rotor.rho=0",    "rotor.shear=false",     "rotor.tilts=locked",
                          "rotor.refine=1", "analysis.speeds_rpm=0", "analysis.modes=16"};
    hdd_rotordyn_job *job = NULL;
    hdd_error e;
    hdd_error_clear(&e);
    int rc = hdd_rotordyn_job_load(NULL, sets, 6, &job, &e);
    if (rc) print_error("%s:%ld: %s\n", e.file, e.line, e.msg);
    assert_int_equal(rc, HDD_OK);
    assert_int_equal(hdd_rotordyn_job_run(job, NULL, &e), HDD_OK);
    const hdd_rd_campbell *c = hdd_rotordyn_job_campbell(job);
    assert_int_equal(c->at[0].nmodes, 16);
    hdd_rotor_geometry g = {8, 0.0635, 68.6e9, 26.5e9, 0.032, 0.028, 0.105, 0.00066, 2710};
    hdd_rotor_model *lm = NULL;
    assert_int_equal(hdd_rotor_model_from_geometry(&g, &lm, NULL), HDD_OK);
    hdd_rotor_modes *lw = NULL;
    assert_int_equal(hdd_rotor_modes_solve(lm, HDD_ROTOR_WHIRL, &lw, NULL), HDD_OK);
    static const double table42[8] = {19310, 57670, 94930, 129800, 160700, 186300, 205400, 217200};
    for (size_t k = 0; k < 8; k++) {
        double f1 = c->at[0].wd[2 * k] / (2 * M_PI), f2 = c->at[0].wd[2 * k + 1] / (2 * M_PI);
        assert_true(fabs(f1 / lw->freq_hz[k] - 1) < 1e-10);
        assert_true(fabs(f2 / lw->freq_hz[k] - 1) < 1e-10);
        assert_true(fabs(f1 / table42[k] - 1) < 1e-3);
    }
    hdd_rotor_modes_free(lw);
    hdd_rotor_model_free(lm);
    hdd_rotordyn_job_free(job);
}

/* ARPACK on the banded stiffness against the dense path on a damped, cross-coupled rotor
 * refined to 40 elements: the same eigenvalues (1e-9 of |s|), whirl and shapes (MAC within
 * 1e-10 of 1) at four speeds, residuals below 1e-12, the unbalance response and a static deflection by the banded
 * complex solve equal to zgesv's to 1e-10; an unsupported rotor
 * (no bearings: K singular) is HDD_ESINGULAR on that path. */
static void test_arpack_against_dense(void **state)
{
    (void)state;
    hdd_rotordyn_model *m0 = rigid_rotor(2e5, 500), *m = NULL;
    size_t ne = 40;
    assert_int_equal(hdd_rotordyn_model_create(ne + 1, 1, 2, &m, NULL), HDD_OK);
    for (size_t i = 0; i <= ne; i++)
        m->z[i] = 0.5 * (double)i / (double)ne;
    for (size_t e = 0; e < ne; e++)
        m->od[e] = 0.1;
    m->E = m0->E;
    m->G = m0->G;
    m->rho = m0->rho;
    m->disks[0] = m0->disks[0];
    m->disks[0].node = ne / 2;
    for (size_t b = 0; b < 2; b++) {
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 1, NULL), HDD_OK);
        m->bearings[b].node = b ? ne : 0;
        for (int j = 0; j < 4; j++) {
            m->bearings[b].k[j][0] = m0->bearings[b].k[j][0];
            m->bearings[b].c[j][0] = m0->bearings[b].c[j][0];
        }
    }
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = 8;
    o.solver = HDD_RD_SOLVER_DENSE;
    hdd_rotordyn_plan *pd = NULL, *pa = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pd, NULL), HDD_OK);
    o.solver = HDD_RD_SOLVER_ARPACK;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pa, NULL), HDD_OK);
    assert_string_equal(hdd_rotordyn_plan_solver(pa), "arpack");
    assert_string_equal(hdd_rotordyn_plan_solver(pd), "dgeev");
    size_t nf = 4 * (ne + 1);
    hdd_rd_modes *a = NULL, *d = NULL;
    assert_int_equal(hdd_rd_modes_create(8, nf, &a, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(8, nf, &d, NULL), HDD_OK);
    for (int k = 0; k < 4; k++) {
        double w = (1000 + 3000.0 * k) * RPM;
        assert_int_equal(hdd_rotordyn_solve(pd, w, d, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(pa, w, a, NULL), HDD_OK);
        assert_int_equal(a->nmodes, d->nmodes);
        assert_true(a->residual < 1e-12); /* about 1e-13 here (dense: 1e-14) */
        for (size_t j = 0; j < d->nmodes; j++) {
            assert_true(hypot(a->s_re[j] - d->s_re[j], a->s_im[j] - d->s_im[j]) < 1e-9 * d->wn[j]);
            assert_int_equal(a->whirl[j], d->whirl[j]);
            double mac = hdd_rotordyn_mac(nf, a->shape_re + j * nf, a->shape_im + j * nf, d->shape_re + j * nf,
                                          d->shape_im + j * nf);
            assert_true(mac > 1 - 1e-10);
        }
    }
    /* the unbalance response and the static deflection by the banded solve = by zgesv */
    hdd_rd_unbalance ub = {ne / 2, 1e-4, 30};
    double *X = malloc(8 * nf * sizeof(double));
    assert_non_null(X);
    for (int k = 0; k < 3; k++) {
        double w = (500 + 2500.0 * k) * RPM, num = 0, den = 0;
        if (k < 2) {
            assert_int_equal(hdd_rotordyn_unbalance(pd, w, 1, &ub, X, X + nf, NULL), HDD_OK);
            assert_int_equal(hdd_rotordyn_unbalance(pa, w, 1, &ub, X + 2 * nf, X + 3 * nf, NULL), HDD_OK);
        } else {
            double *F = X + 4 * nf;
            memset(F, 0, 2 * nf * sizeof(double));
            F[4 * (ne / 2)] = 100;
            F[nf + 4 * (ne / 2) + 1] = -50;
            assert_int_equal(hdd_rotordyn_static(pd, w, F, F + nf, X, X + nf, NULL), HDD_OK);
            assert_int_equal(hdd_rotordyn_static(pa, w, F, F + nf, X + 2 * nf, X + 3 * nf, NULL), HDD_OK);
        }
        for (size_t i = 0; i < 2 * nf; i++) {
            num = fmax(num, fabs(X[i] - X[2 * nf + i]));
            den = fmax(den, fabs(X[i]));
        }
        assert_true(den > 0 && num < 1e-10 * den);
    }
    free(X);
    hdd_rd_modes_free(a);
    hdd_rd_modes_free(d);
    hdd_rotordyn_plan_free(pa);
    hdd_rotordyn_plan_free(pd);
    /* no bearings: rigid-body motion, K singular */
    m->nbearings = 0;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pa, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(8, nf, &a, NULL), HDD_OK);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_rotordyn_solve(pa, 1000 * RPM, a, &err), HDD_ESINGULAR);
    m->nbearings = 2;
    hdd_rd_modes_free(a);
    hdd_rotordyn_plan_free(pa);
    hdd_rotordyn_model_free(m);
    hdd_rotordyn_model_free(m0);
}

/* A heavily damped rotor (Friswell 5.9.1's shaft in 40 elements, 1 MN/m and 10 kN s/m bearings
 * at 4000 rpm): the dense path's six lowest modes by wd include a pair of local bearing modes
 * with wd 5.9 Hz but |s| 2043 Hz (zeta 0.99998). The roots of least |s| that ARPACK computes first
 * do not hold them: with the default arpack_zeta (0.5) it reports what it can guarantee
 * (complete_zeta 0.97), every mode it reports is a root of the dense problem, and every dense
 * mode it lacks has a damping ratio above complete_zeta; asked for 0.99999 it widens its search
 * and finds the dense path's six; asked for 1 it widens to its limit and says how far it got. */
/* Friswell 5.9.1's shaft and disks in ne elements on 1 MN/m bearings with damping c (N s/m) */
static hdd_rotordyn_model *friswell_damped(size_t ne, double c)
{
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(ne + 1, 2, 2, &m, NULL), HDD_OK);
    for (size_t i = 0; i <= ne; i++)
        m->z[i] = 1.5 * (double)i / (double)ne;
    for (size_t e = 0; e < ne; e++)
        m->od[e] = 0.05;
    m->E = 211e9;
    m->G = 81.2e9;
    m->rho = 7810;
    m->disks[0].node = ne / 3;
    hdd_rotordyn_disk_annulus(0.07, 0.28, 0.05, 7810, &m->disks[0]);
    m->disks[1].node = 2 * ne / 3;
    hdd_rotordyn_disk_annulus(0.07, 0.35, 0.05, 7810, &m->disks[1]);
    for (size_t b = 0; b < 2; b++) {
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 1, NULL), HDD_OK);
        m->bearings[b].node = b ? ne : 0;
        m->bearings[b].k[HDD_RD_XX][0] = m->bearings[b].k[HDD_RD_YY][0] = 1e6;
        m->bearings[b].c[HDD_RD_XX][0] = m->bearings[b].c[HDD_RD_YY][0] = c;
    }
    return m;
}

static void test_arpack_heavily_damped(void **state)
{
    (void)state;
    size_t ne = 40, nf = 4 * (ne + 1);
    hdd_rotordyn_model *m = friswell_damped(ne, 1e4);
    const double w = 4000 * RPM;
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    assert_true(o.arpack_zeta == 0.5);
    /* every root with wd above the round-off floor, however near real: the search mechanism, not
     * the default selection (zeta_max 0.999 drops these bearing modes on both paths alike:
     * test_same_modes_heavily_damped) */
    o.zeta_max = 1;
    /* the dense reference: the six lowest by wd, and the twelve lowest */
    o.solver = HDD_RD_SOLVER_DENSE;
    o.nmodes = 12;
    hdd_rotordyn_plan *p = NULL;
    hdd_rd_modes *d12 = NULL, *d = NULL, *a = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(12, nf, &d12, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(p, w, d12, NULL), HDD_OK);
    assert_true(d12->complete_zeta == 1);
    hdd_rotordyn_plan_free(p);
    o.nmodes = 6;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(6, nf, &d, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(p, w, d, NULL), HDD_OK);
    hdd_rotordyn_plan_free(p);
    assert_int_equal(d->nmodes, 6);
    int heavy = 0;
    for (size_t j = 0; j < 6; j++)
        heavy += d->zeta[j] > 0.9999 && d->wn[j] > 100 * d->wd[j];
    assert_true(heavy >= 2); /* the case is what it claims */
    assert_int_equal(hdd_rd_modes_create(6, nf, &a, NULL), HDD_OK);
    o.solver = HDD_RD_SOLVER_ARPACK;
    const double targets[3] = {0.5, 0.99999, 1};
    for (int t = 0; t < 3; t++) {
        o.arpack_zeta = targets[t];
        assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(p, w, a, NULL), HDD_OK);
        hdd_rotordyn_plan_free(p);
        assert_int_equal(a->nmodes, 6);
        assert_true(a->residual < 1e-10);
        /* every mode ARPACK reports is a root of the dense problem */
        for (size_t j = 0; j < a->nmodes; j++) {
            int found = 0;
            for (size_t q = 0; q < d12->nmodes; q++)
                found |= hypot(a->s_re[j] - d12->s_re[q], a->s_im[j] - d12->s_im[q]) < 1e-8 * d12->wn[q];
            assert_true(found);
        }
        /* every dense mode it lacks is more heavily damped than its guarantee */
        int missing = 0;
        for (size_t q = 0; q < d->nmodes; q++) {
            int found = 0;
            for (size_t j = 0; j < a->nmodes; j++)
                found |= hypot(a->s_re[j] - d->s_re[q], a->s_im[j] - d->s_im[q]) < 1e-8 * d->wn[q];
            if (!found) {
                missing++;
                assert_true(d->zeta[q] > a->complete_zeta);
            }
        }
        if (t == 0) {
            assert_true(a->complete_zeta >= 0.5 && a->complete_zeta < 0.9999);
            assert_true(missing >= 2);
        } else if (t == 1) {
            assert_true(a->complete_zeta >= 0.99999);
            assert_int_equal(missing, 0);
        } else {
            assert_true(a->complete_zeta < 1); /* at its limit: it says how far it got */
            assert_int_equal(missing, 0);
        }
    }
    o.arpack_zeta = 1.5;
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, &err), HDD_EINVAL);
    assert_null(p);
    hdd_rd_modes_free(a);
    hdd_rd_modes_free(d);
    hdd_rd_modes_free(d12);
    hdd_rotordyn_model_free(m);
}

/* The rule that decides which roots are vibration modes (hdd_rotordyn_root_is_mode), at its
 * boundaries: wd against sqrt(1 - zeta_max^2) |s| and against wd_tol times the floor. */
static void test_root_rule(void **state)
{
    (void)state;
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    assert_true(o.zeta_max == 0.999 && o.wd_tol == 1e-7);
    const double r = sqrt(1 - 0.999 * 0.999); /* 0.0447 */
    /* s = -a + i b with b / |s| just above and just below r */
    double b = 1.001 * r / sqrt(1 - 1.001 * 1.001 * r * r), b2 = 0.999 * r / sqrt(1 - 0.999 * 0.999 * r * r);
    assert_true(hdd_rotordyn_root_is_mode(&o, -1, b, 1));
    assert_false(hdd_rotordyn_root_is_mode(&o, -1, b2, 1));
    assert_false(hdd_rotordyn_root_is_mode(&o, -1, 0, 1));     /* real */
    assert_false(hdd_rotordyn_root_is_mode(&o, 0, -1, 1));     /* the conjugate member */
    assert_true(hdd_rotordyn_root_is_mode(&o, 0, 0.2, 1e6));   /* undamped, above the floor 0.1 */
    assert_false(hdd_rotordyn_root_is_mode(&o, 0, 0.09, 1e6)); /* round-off of a rigid-body root */
    assert_true(hdd_rotordyn_root_is_mode(&o, 1, 10, 1));      /* unstable modes are modes */
    o.zeta_max = 1;
    assert_true(hdd_rotordyn_root_is_mode(&o, -1, 1e-6, 1)); /* only the floor left */
    /* the floor: sqrt(|K| / |M|) + |D| / |M| */
    assert_true(fabs(hdd_rotordyn_root_floor(4, 8, 64) - 6) < 1e-15);
    assert_true(hdd_rotordyn_root_floor(0, 1, 1) == 0);
}

/* One rule on both paths: Friswell 5.9.1's shaft in 40 elements on 1 MN/m, 30 kN s/m bearings.
 * Its spectrum holds near-real roots: the x and y copies of an overdamped bearing mode, a double
 * real root at rest, which the gyroscopic coupling splits into a complex pair with a wd that
 * grows with speed (at 4000 rpm s = -35.4 +/- 0.0058i 1/s: |s| = 5.63 Hz, wd = 0.0009 Hz), and
 * pairs at |s| = 5.36 Hz and 16.7 kHz. ARPACK computes the first; the dense path used to drop it
 * (wd below 1e-7 of the largest |s| it had, 16.7 kHz) and ARPACK to report it (1e-7 of the largest
 * |s| it had computed, 0.2 kHz): two rules. Now the same six modes come back on both paths at
 * every speed from 0 to 4000 rpm (eigenvalues equal to 1e-9 of |s|), none above zeta_max, and
 * they are the dense path's roots with every root above zeta_max taken out, in order. */
static void test_same_modes_heavily_damped(void **state)
{
    (void)state;
    size_t ne = 40, nf = 4 * (ne + 1);
    hdd_rotordyn_model *m = friswell_damped(ne, 3e4);
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.solver = HDD_RD_SOLVER_DENSE;
    hdd_rotordyn_plan *pd = NULL, *pa = NULL, *pall = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pd, NULL), HDD_OK);
    o.solver = HDD_RD_SOLVER_ARPACK;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pa, NULL), HDD_OK);
    o.solver = HDD_RD_SOLVER_DENSE;
    o.zeta_max = 1;
    o.nmodes = 16;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &pall, NULL), HDD_OK);
    hdd_rd_modes *d = NULL, *a = NULL, *all = NULL;
    assert_int_equal(hdd_rd_modes_create(6, nf, &d, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(6, nf, &a, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(16, nf, &all, NULL), HDD_OK);
    int slow_root = 0;
    for (int k = 0; k <= 8; k++) {
        double w = 500.0 * k * RPM;
        assert_int_equal(hdd_rotordyn_solve(pd, w, d, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(pa, w, a, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(pall, w, all, NULL), HDD_OK);
        assert_int_equal(d->nmodes, 6);
        assert_int_equal(a->nmodes, 6);
        for (size_t j = 0; j < 6; j++) {
            assert_true(hypot(a->s_re[j] - d->s_re[j], a->s_im[j] - d->s_im[j]) < 1e-9 * d->wn[j]);
            assert_true(d->zeta[j] <= 0.999 && a->zeta[j] <= 0.999);
        }
        /* the default set is the full one without its near-real roots */
        size_t q = 0, nearreal = 0;
        for (size_t i = 0; i < all->nmodes; i++) {
            if (all->zeta[i] > 0.999) {
                nearreal++;
                slow_root |= w > 0 && all->wd[i] < 0.001 * 2 * M_PI && fabs(all->wn[i] / (2 * M_PI) - 5.63) < 0.01;
                continue;
            }
            if (q < 6) {
                assert_true(all->s_re[i] == d->s_re[q] && all->s_im[i] == d->s_im[q]);
                q++;
            }
        }
        assert_int_equal(q, 6);
        if (k > 0) assert_true(nearreal >= 1); /* the case is what it claims */
    }
    assert_true(slow_root); /* the 0.0009 Hz root at 4000 rpm */
    hdd_rd_modes_free(d);
    hdd_rd_modes_free(a);
    hdd_rd_modes_free(all);
    hdd_rotordyn_plan_free(pd);
    hdd_rotordyn_plan_free(pa);
    hdd_rotordyn_plan_free(pall);
    hdd_rotordyn_model_free(m);
}

/* solver = auto (hdd_rotordyn_auto_arpack): the rule at the measured crossover points of
 * docs/rotor.md, ARPACK for a rotor of the bench's size (50 elements, 204 free DOFs, 10 modes)
 * and dense for a tiny one (4 elements, 20 DOFs), and on both the other solver finds the same
 * modes (eigenvalues to 1e-9 of |s|, whirl, every one a mode by the shared rule). */
static void test_solver_auto(void **state)
{
    (void)state;
    assert_true(hdd_rotordyn_auto_arpack(204, 10));  /* the bench: 13x faster by ARPACK */
    assert_true(hdd_rotordyn_auto_arpack(44, 4));    /* 1.7x */
    assert_true(hdd_rotordyn_auto_arpack(124, 20));  /* 2.8x */
    assert_true(hdd_rotordyn_auto_arpack(404, 30));  /* 1.7x */
    assert_false(hdd_rotordyn_auto_arpack(204, 30)); /* ARPACK 2.7x slower */
    assert_false(hdd_rotordyn_auto_arpack(404, 50)); /* 2.2x slower */
    assert_true(hdd_rotordyn_auto_arpack(804, 50));  /* 2.7x faster */
    assert_false(hdd_rotordyn_auto_arpack(84, 20));  /* 1.15x faster, the rule's largest miss */
    {   /* the bench-sized rotor on bearings without stiffness (singular K): dense */
        hdd_rotordyn_model *f = friswell_damped(50, 1e2);
        for (size_t b = 0; b < 2; b++)
            f->bearings[b].k[HDD_RD_XX][0] = f->bearings[b].k[HDD_RD_YY][0] = 0;
        hdd_rotordyn_opts o;
        hdd_rotordyn_opts_default(&o);
        o.nmodes = 10;
        hdd_rotordyn_plan *p = NULL;
        assert_int_equal(hdd_rotordyn_plan_create(f, &o, &p, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(p), "dgeev");
        hdd_rotordyn_plan_free(p);
        f->bearings[1].k[HDD_RD_XX][0] = f->bearings[1].k[HDD_RD_YY][0] = 1e6; /* one bearing: still singular */
        assert_int_equal(hdd_rotordyn_plan_create(f, &o, &p, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(p), "dgeev");
        hdd_rotordyn_plan_free(p);
        f->bearings[1].k[HDD_RD_XX][0] = f->bearings[1].k[HDD_RD_YY][0] = 0;
        f->fixed[0] = 1; /* one fixed translation: K still singular (the shaft turns about it): dense */
        assert_int_equal(hdd_rotordyn_plan_create(f, &o, &p, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(p), "dgeev");
        hdd_rotordyn_plan_free(p);
        /* both translations fixed at the two end nodes (pinned-pinned): K nonsingular, ARPACK
         * runs and its first mode equals the dense path's */
        size_t last = HDD_RD_NDOF_NODE * (f->nnodes - 1);
        f->fixed[1] = f->fixed[last] = f->fixed[last + 1] = 1;
        assert_int_equal(hdd_rotordyn_plan_create(f, &o, &p, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(p), "arpack");
        hdd_rotordyn_opts od = o;
        od.solver = HDD_RD_SOLVER_DENSE;
        hdd_rotordyn_plan *pd = NULL;
        assert_int_equal(hdd_rotordyn_plan_create(f, &od, &pd, NULL), HDD_OK);
        size_t nf = hdd_rotordyn_plan_ndof(p);
        hdd_rd_modes *ma = NULL, *md = NULL;
        assert_int_equal(hdd_rd_modes_create(o.nmodes, nf, &ma, NULL), HDD_OK);
        assert_int_equal(hdd_rd_modes_create(o.nmodes, nf, &md, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(p, 1000 * RPM, ma, NULL), HDD_OK);
        assert_int_equal(hdd_rotordyn_solve(pd, 1000 * RPM, md, NULL), HDD_OK);
        /* the same tolerance as the supported rotors below: both are backward-stable solves */
        assert_true(hypot(ma->s_re[0] - md->s_re[0], ma->s_im[0] - md->s_im[0]) < 1e-9 * md->wn[0]);
        hdd_rd_modes_free(ma);
        hdd_rd_modes_free(md);
        hdd_rotordyn_plan_free(pd);
        hdd_rotordyn_plan_free(p);
        hdd_rotordyn_model_free(f);
    }
    assert_false(hdd_rotordyn_auto_arpack(39, 2));   /* tiny */
    assert_false(hdd_rotordyn_auto_arpack(100, 26)); /* nmodes near n / 4 */
    struct {
        hdd_rotordyn_model *m;
        size_t nmodes;
        const char *solver;
    } c[2] = {{friswell_damped(50, 1e2), 10, "arpack"}, {rigid_rotor(0, 50), 4, "dgeev"}};
    for (int i = 0; i < 2; i++) {
        hdd_rotordyn_opts o;
        hdd_rotordyn_opts_default(&o);
        o.nmodes = c[i].nmodes;
        hdd_rotordyn_plan *pa = NULL, *po = NULL;
        assert_int_equal(hdd_rotordyn_plan_create(c[i].m, &o, &pa, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(pa), c[i].solver);
        o.solver = i == 0 ? HDD_RD_SOLVER_DENSE : HDD_RD_SOLVER_ARPACK;
        assert_int_equal(hdd_rotordyn_plan_create(c[i].m, &o, &po, NULL), HDD_OK);
        assert_string_equal(hdd_rotordyn_plan_solver(po), i == 0 ? "dgeev" : "arpack");
        size_t n = hdd_rotordyn_plan_nfree(pa), nf = hdd_rotordyn_plan_ndof(pa);
        assert_int_equal(n, i == 0 ? 204 : 20);
        hdd_rd_modes *a = NULL, *b = NULL;
        assert_int_equal(hdd_rd_modes_create(o.nmodes, nf, &a, NULL), HDD_OK);
        assert_int_equal(hdd_rd_modes_create(o.nmodes, nf, &b, NULL), HDD_OK);
        for (int k = 0; k < 3; k++) {
            double w = (500 + 4000.0 * k) * RPM;
            assert_int_equal(hdd_rotordyn_solve(pa, w, a, NULL), HDD_OK);
            assert_int_equal(hdd_rotordyn_solve(po, w, b, NULL), HDD_OK);
            assert_int_equal(a->nmodes, o.nmodes);
            assert_int_equal(b->nmodes, o.nmodes);
            for (size_t j = 0; j < a->nmodes; j++) {
                assert_true(hypot(a->s_re[j] - b->s_re[j], a->s_im[j] - b->s_im[j]) < 1e-9 * b->wn[j]);
                assert_int_equal(a->whirl[j], b->whirl[j]);
                assert_true(hdd_rotordyn_root_is_mode(&o, a->s_re[j], a->s_im[j], 0));
            }
        }
        hdd_rd_modes_free(a);
        hdd_rd_modes_free(b);
        hdd_rotordyn_plan_free(pa);
        hdd_rotordyn_plan_free(po);
        hdd_rotordyn_model_free(c[i].m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tracking_through_crossing),
        cmocka_unit_test(test_cross_coupling_onset),
        cmocka_unit_test(test_unbalance),
        cmocka_unit_test(test_eigen_against_cvode),
        cmocka_unit_test(test_lumped_limit),
        cmocka_unit_test(test_arpack_against_dense),
        cmocka_unit_test(test_arpack_heavily_damped),
        cmocka_unit_test(test_root_rule),
        cmocka_unit_test(test_same_modes_heavily_damped),
        cmocka_unit_test(test_solver_auto),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
