/* test_rotordyn_track.c: Campbell tracking through an avoided crossing (veering) and through true
 * crossings, against the closed form of a two-mass model built from rotor elements.
 *
 * The model: two rigid disks of mass m on the two nodes of one massless Euler-Bernoulli shaft
 * element of length L with both nodes' tilts clamped, so that the element is a spring of stiffness
 * kc = 12 E I / L^3 between the two translations; the disk at node 0 on a bearing whose kxx is
 * tabulated over speed (linear from k_lo to k_hi: the speed is the sweep parameter), the one at
 * node 1 on kxx = k2. Without gyroscopic terms the x plane is the textbook two-mass system
 *     m u'' + [k1 + kc, -kc; -kc, k2 + kc] u = 0,
 * lambda = omega^2: lambda_+- = (k1 + k2) / (2m) + kc / m +- sqrt(((k1 - k2) / (2m))^2 + (kc / m)^2).
 * The uncoupled levels (k1 + kc) / m and (k2 + kc) / m cross at k1 = k2; the coupling kc keeps
 * the eigenvalues apart by lambda_+ - lambda_- >= 2 kc / m (the minimum at k1 = k2, where the
 * lower mode is the in-phase one), and the eigenvectors turn through 90 degrees across a width of
 * about 2 kc in k1: a veering, over which a branch keeps its eigenvalue curve and changes its
 * shape's character. The y plane (when not clamped) is the same system with the bearing's kyy: it
 * is exactly uncoupled from x, so its levels cross the x levels (true crossings). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "hddyn/rotordyn.h"

#define RPM (M_PI / 30)
#define MASS 1.0
#define K2 1e6
#define W0 (1000 * RPM)
#define W1 (7000 * RPM)

static double kc_of(double od)
{
    return 12 * 211e9 * (M_PI * pow(od, 4) / 64); /* L = 1 */
}

/* k1 at speed w: the bearing table's linear interpolation */
static double k1_at(double w, double k_lo, double k_hi)
{
    return k_lo + (w - W0) / (W1 - W0) * (k_hi - k_lo);
}

/* ky0 = 0: y clamped (one plane); else the y bearing stiffness at node 0 */
static hdd_rotordyn_model *two_mass(double od, double k_lo, double k_hi, double ky0)
{
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(2, 2, 2, &m, NULL), HDD_OK);
    m->z[0] = 0;
    m->z[1] = 1;
    m->od[0] = od;
    m->E = 211e9;
    m->G = 81.2e9;
    m->rho = 0;
    m->shear = 0;
    m->gyroscopic = 0;
    for (size_t i = 0; i < 2; i++) {
        m->disks[i] = (hdd_rd_disk){i, MASS, 1e-3, 1e-3};
        m->fixed[4 * i + 2] = m->fixed[4 * i + 3] = 1;
        if (ky0 == 0) m->fixed[4 * i + 1] = 1;
    }
    assert_int_equal(hdd_rotordyn_bearing_alloc(m, 0, 2, NULL), HDD_OK);
    m->bearings[0].node = 0;
    m->bearings[0].speeds[0] = W0;
    m->bearings[0].speeds[1] = W1;
    m->bearings[0].k[HDD_RD_XX][0] = k_lo;
    m->bearings[0].k[HDD_RD_XX][1] = k_hi;
    m->bearings[0].k[HDD_RD_YY][0] = m->bearings[0].k[HDD_RD_YY][1] = ky0;
    assert_int_equal(hdd_rotordyn_bearing_alloc(m, 1, 1, NULL), HDD_OK);
    m->bearings[1].node = 1;
    m->bearings[1].k[HDD_RD_XX][0] = m->bearings[1].k[HDD_RD_YY][0] = K2;
    assert_int_equal(hdd_rotordyn_model_validate(m, NULL), HDD_OK);
    return m;
}

/* closed form of one plane with k1 at node 0: lambda_-, lambda_+ and unit eigenvectors (u0, u1) */
static void plane(double k1, double kc, double lam[2], double v[2][2])
{
    double mid = (k1 + K2) / (2 * MASS) + kc / MASS, r = hypot((k1 - K2) / (2 * MASS), kc / MASS);
    lam[0] = mid - r;
    lam[1] = mid + r;
    for (int q = 0; q < 2; q++) {
        /* row 1 of (K - lambda M) v = 0: (k1 + kc - lambda m) v0 = kc v1 */
        double a = kc, b = k1 + kc - lam[q] * MASS, n = hypot(a, b);
        v[q][0] = a / n;
        v[q][1] = b / n;
    }
}

/* MAC of mode j's shape at speed k with the real vector (u0, u1) of the x plane */
static double mac_x(const hdd_rd_modes *md, size_t j, const double v[2])
{
    const double *re = md->shape_re + j * md->ndof, *im = md->shape_im + j * md->ndof;
    double cr = re[0] * v[0] + re[4] * v[1], ci = im[0] * v[0] + im[4] * v[1], n = 0;
    for (size_t i = 0; i < md->ndof; i++)
        n += re[i] * re[i] + im[i] * im[i];
    return (cr * cr + ci * ci) / n;
}

static double *grid(size_t n)
{
    double *w = malloc(n * sizeof *w);
    assert_non_null(w);
    for (size_t k = 0; k < n; k++)
        w[k] = W0 + (W1 - W0) * (double)k / (double)(n - 1);
    w[n - 1] = W1;
    return w;
}

static hdd_rd_campbell *campbell(const hdd_rotordyn_model *m, size_t nmodes, size_t refine, const double *w, size_t n)
{
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = nmodes;
    o.track_refine = refine;
    hdd_rotordyn_plan *p = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    hdd_rd_campbell *c = NULL;
    assert_int_equal(hdd_rotordyn_campbell(p, w, n, NULL, &c, NULL), HDD_OK);
    hdd_rotordyn_plan_free(p);
    return c;
}

/* the index of branch b's mode at speed k, -1 if none */
static long mode_of(const hdd_rd_campbell *c, size_t k, size_t b)
{
    for (size_t j = 0; j < c->at[k].nmodes; j++)
        if (c->branch[k * c->nmodes + j] == b) return (long)j;
    return -1;
}

/* A veering resolved by the grid: kc / k2 = 0.02, k1 from 0.7 k2 to 1.3 k2 over 121 speeds, the
 * middle one at k1 = k2. The tracked branches are the eigenvalue curves (the frequency sort, no
 * swap); each branch's eigenvector is continuous (MAC between neighbouring speeds >= 0.99, equal to
 * the closed form's) while it turns through 90 degrees over the sweep; the frequencies equal the
 * closed form, and the least gap lambda_+ - lambda_- is 2 kc / m at k1 = k2. */
static void test_veering_resolved(void **state)
{
    (void)state;
    const double od = 0.02, kc = kc_of(od), lo = 0.7 * K2, hi = 1.3 * K2;
    const size_t n = 121;
    hdd_rotordyn_model *m = two_mass(od, lo, hi, 0);
    double *w = grid(n);
    hdd_rd_campbell *c = campbell(m, 2, 8, w, n);
    assert_int_equal(c->nbranches, 2);
    assert_int_equal(c->nundecided, 0);
    assert_int_equal(c->nrefine, 0); /* nothing to bisect */
    double vprev[2][2] = {{0}}, gapmin = HUGE_VAL;
    size_t kmin = 0;
    for (size_t k = 0; k < n; k++) {
        const hdd_rd_modes *md = &c->at[k];
        assert_int_equal(md->nmodes, 2);
        double lam[2], v[2][2];
        plane(k1_at(w[k], lo, hi), kc, lam, v);
        for (size_t j = 0; j < 2; j++) {
            assert_int_equal(c->branch[k * 2 + j], j); /* the curves do not cross */
            assert_true(fabs(md->wd[j] - sqrt(lam[j])) < 1e-10 * sqrt(lam[j]));
            assert_true(mac_x(md, j, v[j]) > 1 - 1e-12);
            if (k > 0) {
                double d = vprev[j][0] * v[j][0] + vprev[j][1] * v[j][1];
                const hdd_rd_modes *mp = &c->at[k - 1];
                size_t nf = md->ndof;
                double mac = hdd_rotordyn_mac(nf, mp->shape_re + j * nf, mp->shape_im + j * nf, md->shape_re + j * nf,
                                              md->shape_im + j * nf);
                assert_true(mac >= 0.99);
                assert_true(fabs(mac - d * d) < 1e-10);
            }
        }
        memcpy(vprev, v, sizeof v);
        double gap = md->wd[1] * md->wd[1] - md->wd[0] * md->wd[0];
        if (gap < gapmin) {
            gapmin = gap;
            kmin = k;
        }
    }
    assert_int_equal(kmin, (n - 1) / 2);
    assert_true(fabs(gapmin - 2 * kc / MASS) < 1e-7 * 2 * kc / MASS);
    /* the lower mode at k1 = k2 is the in-phase one, and across the sweep it turned from the disk
     * at node 0 to the disk at node 1 */
    const double inphase[2] = {M_SQRT1_2, M_SQRT1_2}, u0[2] = {1, 0}, u1[2] = {0, 1};
    assert_true(mac_x(&c->at[kmin], 0, inphase) > 1 - 1e-9);
    assert_true(mac_x(&c->at[0], 0, u0) > 0.99 && mac_x(&c->at[n - 1], 0, u1) > 0.99);
    hdd_rd_campbell_free(c);
    free(w);
    hdd_rotordyn_model_free(m);
}

/* A narrower veering (kc / k2 = 0.0063) on a grid too coarse for it: 4 speeds, k1 = 0.7, 0.9,
 * 1.1, 1.3 k2. From 0.9 to 1.1 the eigenvectors turn by nearly 90 degrees (the closed form's MAC
 * of the lower modes is 0.016): by the MAC of the two speeds alone the lower mode continues as the upper one, which
 * would draw a crossing. Bisection resolves it (the branches stay on their curves, as the mathematics says for kc > 0);
 * with bisection off the step is flagged, not guessed silently. */
static void test_veering_coarse(void **state)
{
    (void)state;
    const double od = 0.015, kc = kc_of(od), lo = 0.7 * K2, hi = 1.3 * K2;
    hdd_rotordyn_model *m = two_mass(od, lo, hi, 0);
    double *w = grid(4);
    double lam[2], va[2][2], vb[2][2];
    plane(k1_at(w[1], lo, hi), kc, lam, va);
    plane(k1_at(w[2], lo, hi), kc, lam, vb);
    double d = va[0][0] * vb[0][0] + va[0][1] * vb[0][1];
    assert_true(d * d < 0.05); /* the case is what it claims */
    hdd_rd_campbell *c = campbell(m, 2, 8, w, 4);
    assert_int_equal(c->nundecided, 0);
    assert_true(c->nrefine > 0);
    assert_true(c->mac_min >= 0.99); /* the matches kept are the resolved sub-steps' */
    assert_int_equal(c->nbranches, 2);
    for (size_t k = 0; k < 4; k++)
        for (size_t j = 0; j < 2; j++)
            assert_int_equal(c->branch[k * 2 + j], j);
    hdd_rd_campbell_free(c);
    c = campbell(m, 2, 0, w, 4);
    assert_int_equal(c->nrefine, 0);
    assert_int_equal(c->nundecided, 1);
    assert_true(c->undecided[2] && !c->undecided[1] && !c->undecided[3]);
    hdd_rd_campbell_free(c);
    free(w);
    hdd_rotordyn_model_free(m);
}

/* Weakly coupled modes: kc / k2 = 2e-6, a veering 4e-6 k2 wide in k1. On the grid of the previous
 * test no speed comes near it: at every speed each mode is one disk's to within (kc / (k1 - k2))^2,
 * and from one speed to the next the shapes continue by character with MAC 1 - 1e-9. No sampling
 * can tell this from a true crossing, and the tracker draws one: the branches swap their frequency
 * order, each keeps its disk, nothing is flagged. When a speed lands on the veering's centre
 * (k1 = k2, grid 0.8, 1.0, 1.2 k2), the modes there are the in-phase and anti-phase combinations,
 * half of each disk, and no bisection between that speed and its neighbours (where the modes are
 * one disk's) decides which is which: the steps are flagged. */
static void test_weak_coupling(void **state)
{
    (void)state;
    const double od = 0.002, kc = kc_of(od), lo = 0.7 * K2, hi = 1.3 * K2;
    assert_true(kc / K2 < 3e-6);
    hdd_rotordyn_model *m = two_mass(od, lo, hi, 0);
    double *w = grid(4);
    hdd_rd_campbell *c = campbell(m, 2, 8, w, 4);
    assert_int_equal(c->nundecided, 0);
    assert_int_equal(c->nbranches, 2);
    const double u0[2] = {1, 0}, u1[2] = {0, 1};
    for (size_t k = 0; k < 4; k++) {
        double lam[2], v[2][2];
        plane(k1_at(w[k], lo, hi), kc, lam, v);
        long j0 = mode_of(c, k, 0), j1 = mode_of(c, k, 1);
        assert_true(j0 >= 0 && j1 >= 0);
        /* branch 0 is the disk at node 0 throughout: lower below k1 = k2, upper above */
        assert_int_equal(j0, k1_at(w[k], lo, hi) < K2 ? 0 : 1);
        assert_true(mac_x(&c->at[k], (size_t)j0, u0) > 1 - 1e-8);
        assert_true(mac_x(&c->at[k], (size_t)j1, u1) > 1 - 1e-8);
        assert_true(fabs(c->at[k].wd[j0] - sqrt(lam[j0])) < 1e-10 * sqrt(lam[j0]));
    }
    hdd_rd_campbell_free(c);
    free(w);
    /* a speed at the centre */
    hdd_rotordyn_model_free(m);
    m = two_mass(od, 0.8 * K2, 1.2 * K2, 0);
    w = grid(3);
    c = campbell(m, 2, 8, w, 3);
    const double inphase[2] = {M_SQRT1_2, M_SQRT1_2};
    assert_true(fabs(k1_at(w[1], 0.8 * K2, 1.2 * K2) - K2) < 1e-9 * K2);
    assert_true(mac_x(&c->at[1], 0, inphase) > 0.99);
    assert_true(c->nundecided >= 1);
    hdd_rd_campbell_free(c);
    free(w);
    hdd_rotordyn_model_free(m);
}

/* True crossings: with y free and kyy = 1.1525 k2 at node 0, the y plane's two levels are constant
 * and exactly uncoupled from x (no gyroscopic terms, no cross-coupled bearings), so the rising x
 * branches cross them where k1 = kyy: the x lower branch the y lower level, the x upper the y
 * upper (the two planes are then the same system).
 * Every branch stays in its plane (zero shape in the other), with the closed-form frequency; the
 * x pair still veers (no swap between them); branches of different planes swap their frequency
 * order, which a sort by frequency would have drawn as branches jumping between planes. */
static void test_true_crossing(void **state)
{
    (void)state;
    const double od = 0.02, kc = kc_of(od), lo = 0.7 * K2, hi = 1.3 * K2, ky = 1.1525 * K2; /* between grid points */
    const size_t n = 121;
    hdd_rotordyn_model *m = two_mass(od, lo, hi, ky);
    double *w = grid(n);
    hdd_rd_campbell *c = campbell(m, 4, 8, w, n);
    assert_int_equal(c->nbranches, 4);
    assert_int_equal(c->nundecided, 0);
    double lamy[2], vy[2][2];
    plane(ky, kc, lamy, vy);
    int swaps = 0;
    long plane_of[4] = {-1, -1, -1, -1}, level_of[4] = {-1, -1, -1, -1};
    for (size_t k = 0; k < n; k++) {
        const hdd_rd_modes *md = &c->at[k];
        assert_int_equal(md->nmodes, 4);
        double lamx[2], vx[2][2];
        plane(k1_at(w[k], lo, hi), kc, lamx, vx);
        for (size_t b = 0; b < 4; b++) {
            long j = mode_of(c, k, b);
            assert_true(j >= 0);
            const double *re = md->shape_re + (size_t)j * md->ndof, *im = md->shape_im + (size_t)j * md->ndof;
            double ax = hypot(hypot(re[0], im[0]), hypot(re[4], im[4]));
            double ay = hypot(hypot(re[1], im[1]), hypot(re[5], im[5]));
            long pl = ax > ay ? 0 : 1;
            assert_true(fmin(ax, ay) < 1e-9 * fmax(ax, ay)); /* one plane only */
            if (plane_of[b] < 0) plane_of[b] = pl;
            assert_int_equal(pl, plane_of[b]);
            /* which level of its plane: the closed form's frequency */
            const double *lam = pl ? lamy : lamx;
            long lev = fabs(md->wd[j] - sqrt(lam[0])) < fabs(md->wd[j] - sqrt(lam[1])) ? 0 : 1;
            assert_true(fabs(md->wd[j] - sqrt(lam[lev])) < 1e-10 * sqrt(lam[lev]));
            if (level_of[b] < 0) level_of[b] = lev;
            assert_int_equal(lev, level_of[b]); /* x: the veering keeps each branch on its curve */
        }
        if (k > 0)
            for (size_t b1 = 0; b1 < 4; b1++)
                for (size_t b2 = 0; b2 < 4; b2++) {
                    long p1 = mode_of(c, k - 1, b1), p2 = mode_of(c, k - 1, b2), q1 = mode_of(c, k, b1),
                         q2 = mode_of(c, k, b2);
                    if (p1 < p2 && q1 > q2) {
                        swaps++;
                        assert_true(plane_of[b1] != plane_of[b2]);
                    }
                }
    }
    assert_int_equal(swaps, 2);
    hdd_rd_campbell_free(c);
    free(w);
    hdd_rotordyn_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_veering_resolved),
        cmocka_unit_test(test_veering_coarse),
        cmocka_unit_test(test_weak_coupling),
        cmocka_unit_test(test_true_crossing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
