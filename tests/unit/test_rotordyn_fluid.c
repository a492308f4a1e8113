/* test_rotordyn_fluid.c: the short-bearing (Ocvirk) journal of rotordyn.h.
 *  - its closed-form coefficients against central finite differences of the film force
 *    itself (Reynolds's equation in the short-bearing limit, integrated over the film's
 *    positive-pressure half at the equilibrium the Sommerfeld number and the attitude angle
 *    give), which also checks that the film carries the load there;
 *  - the onset of oil whirl of a rigid symmetric rotor on two such bearings, found by
 *    bisection on the eigenvalues, against Lund's closed-form stability threshold; of a flexible
 *    (Jeffcott) rotor against the same threshold with the shaft in series; of Friswell's example
 *    5.9.6 against its equivalent Jeffcott rotor;
 *  - the error paths (no film at rest, parameters not > 0). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "hddyn/rotordyn.h"

#define RPM (M_PI / 30)

static const hdd_rd_short_bearing journal = {0.009, 0.0025, 0.004, 3e-6, 0.5};

/* Sommerfeld number of the short bearing at eccentricity ratio e */
static double sommerfeld(double e)
{
    return (1 - e * e) * (1 - e * e) / (e * sqrt(M_PI * M_PI * (1 - e * e) + 16 * e * e));
}

/* the speed at which the journal runs at eccentricity ratio e */
static double speed_of(const hdd_rd_short_bearing *b, double e)
{
    return 8 * b->load * b->clearance * b->clearance * sommerfeld(e) / (b->diameter * b->viscosity * pow(b->length, 3));
}

/* The film force on a journal at (x, y) moving at (xd, yd), spinning at omega about +z, in a
 * short bearing: the film thickness is h = c - x cos t - y sin t, Reynolds's equation with the
 * circumferential flow neglected gives integral over z of p = eta L^3 max(0, -G) / h^3 with
 * G = (omega / 2) dh/dt(angle) + dh/dt(time) = A sin t + B cos t, positive on the half where
 * G < 0 (the rest cavitates). F = -R integral of that times (cos t, sin t). G = r sin(t + d)
 * is negative exactly on (pi - d, 2 pi - d): composite Simpson over that interval. */
static void film_force(const hdd_rd_short_bearing *b, double omega, double x, double y, double xd, double yd,
                       double F[2])
{
    double A = omega * x / 2 - yd, B = -omega * y / 2 - xd, d = atan2(B, A);
    double t0 = M_PI - d, R = b->diameter / 2, c = b->clearance, L = b->length;
    const int n = 4000; /* even */
    double fx = 0, fy = 0, dt = M_PI / n;
    for (int i = 0; i <= n; i++) {
        double t = t0 + dt * i, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        double h = c - x * cos(t) - y * sin(t), G = A * sin(t) + B * cos(t);
        double p = b->viscosity * L * L * L * fmax(0, -G) / (h * h * h);
        fx += w * p * cos(t);
        fy += w * p * sin(t);
    }
    F[0] = -R * fx * dt / 3;
    F[1] = -R * fy * dt / 3;
}

static void test_coefficients_against_film(void **state)
{
    (void)state;
    const double eps[4] = {0.1, 0.3, 0.6, 0.9};
    for (int q = 0; q < 4; q++) {
        double omega = speed_of(&journal, eps[q]), k[4], c[4], e = 0;
        assert_int_equal(hdd_rotordyn_short_bearing(&journal, omega, k, c, &e), HDD_OK);
        assert_true(fabs(e - eps[q]) < 1e-12);
        /* equilibrium: the journal sits e c from the centre, the attitude angle
         * atan(pi sqrt(1 - e^2) / (4 e)) from the load line (-y) in the sense of rotation */
        double att = atan(M_PI * sqrt(1 - e * e) / (4 * e)), th = -M_PI / 2 + att;
        double cl = journal.clearance, x0 = e * cl * cos(th), y0 = e * cl * sin(th), F[2];
        film_force(&journal, omega, x0, y0, 0, 0, F);
        assert_true(fabs(F[0]) < 1e-9 * journal.load);
        assert_true(fabs(F[1] / journal.load - 1) < 1e-9);
        /* K = -dF/dx, C = -dF/dxdot by central differences, column by column */
        double kf[4], cf[4], hx = 1e-5 * cl, hv = 1e-5 * cl * omega, kmax = 0, cmax = 0;
        for (int j = 0; j < 2; j++) {
            double Fp[2], Fm[2];
            film_force(&journal, omega, x0 + (j == 0) * hx, y0 + (j == 1) * hx, 0, 0, Fp);
            film_force(&journal, omega, x0 - (j == 0) * hx, y0 - (j == 1) * hx, 0, 0, Fm);
            for (int i = 0; i < 2; i++)
                kf[2 * i + j] = -(Fp[i] - Fm[i]) / (2 * hx);
            film_force(&journal, omega, x0, y0, (j == 0) * hv, (j == 1) * hv, Fp);
            film_force(&journal, omega, x0, y0, -(j == 0) * hv, -(j == 1) * hv, Fm);
            for (int i = 0; i < 2; i++)
                cf[2 * i + j] = -(Fp[i] - Fm[i]) / (2 * hv);
        }
        for (int i = 0; i < 4; i++) {
            kmax = fmax(kmax, fabs(k[i]));
            cmax = fmax(cmax, fabs(c[i]));
        }
        for (int i = 0; i < 4; i++) {
            assert_true(fabs(kf[i] - k[i]) < 1e-7 * kmax);
            assert_true(fabs(cf[i] - c[i]) < 1e-7 * cmax);
        }
        /* the film pushes a forward-displaced journal forward: kxy > 0 > kyx at light load */
        if (e < 0.5) assert_true(k[HDD_RD_XY] > 0 && k[HDD_RD_YX] < 0);
    }
}

/* Lund's threshold for a mass m1 on one bearing with nondimensional coefficients
 * kb = K c / W, cb = C c omega / W: at the onset s = i gamma omega with
 *   keq = (kxx cyy + kyy cxx - kxy cyx - kyx cxy) / (cxx + cyy),
 *   gamma^2 = ((keq - kxx)(keq - kyy) - kxy kyx) / (cxx cyy - cxy cyx),
 *   m1 c omega^2 / W = keq / gamma^2. Returns gamma^2 and sets *keq. */
static double lund_of(const hdd_rd_short_bearing *jb, double e, double *keq)
{
    hdd_rd_short_bearing b = *jb;
    double omega = speed_of(&b, e), k[4], c[4];
    assert_int_equal(hdd_rotordyn_short_bearing(&b, omega, k, c, NULL), HDD_OK);
    double ks = b.clearance / b.load, cs = ks * omega;
    double kxx = k[0] * ks, kxy = k[1] * ks, kyx = k[2] * ks, kyy = k[3] * ks;
    double cxx = c[0] * cs, cxy = c[1] * cs, cyx = c[2] * cs, cyy = c[3] * cs;
    *keq = (kxx * cyy + kyy * cxx - kxy * cyx - kyx * cxy) / (cxx + cyy);
    return ((*keq - kxx) * (*keq - kyy) - kxy * kyx) / (cxx * cyy - cxy * cyx);
}

static double lund(double e, double *keq)
{
    return lund_of(&journal, e, keq);
}

static double bisect(double (*f)(double, double), double p, double lo, double hi)
{
    double flo = f(lo, p);
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
        double mid = 0.5 * (lo + hi), fm = f(mid, p);
        if ((fm > 0) == (flo > 0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

static double gamma2_of(double e, double unused)
{
    (void)unused;
    double keq;
    return lund(e, &keq);
}

/* m1 c omega(e)^2 / W - keq / gamma^2, for e below the eccentricity where gamma^2 = 0 */
static double threshold_gap(double e, double m1)
{
    double keq, g2 = lund(e, &keq), w = speed_of(&journal, e);
    return m1 * journal.clearance * w * w / journal.load - keq / g2;
}

/* the least damping ratio of the rotor's modes at omega */
static double zeta_min(hdd_rotordyn_plan *p, hdd_rd_modes *md, double omega, double *ratio)
{
    assert_int_equal(hdd_rotordyn_solve(p, omega, md, NULL), HDD_OK);
    double z = HUGE_VAL;
    for (size_t j = 0; j < md->nmodes; j++)
        if (md->zeta[j] < z) {
            z = md->zeta[j];
            if (ratio) *ratio = md->wd[j] / omega;
        }
    return z;
}

/* bearings 0 and 1 of m: short journals j at nodes n0 and n1 */
static void on_journals(hdd_rotordyn_model *m, size_t n0, size_t n1, const hdd_rd_short_bearing *j)
{
    for (size_t b = 0; b < 2; b++) {
        assert_int_equal(hdd_rotordyn_bearing_alloc(m, b, 1, NULL), HDD_OK);
        m->bearings[b].node = b ? n1 : n0;
        m->bearings[b].kind = HDD_RD_BEARING_SHORT;
        m->bearings[b].journal = *j;
    }
}

/* the plan of m for nmodes modes, and a result of that many (*md) */
static hdd_rotordyn_plan *plan_of(const hdd_rotordyn_model *m, size_t nmodes, hdd_rd_modes **md)
{
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = nmodes;
    hdd_rotordyn_plan *p = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(nmodes, 4 * m->nnodes, md, NULL), HDD_OK);
    return p;
}

/* The bisected onset of the least damping ratio of p's modes in (lo, hi) (rad/s), and the whirl
 * ratio wd / omega of the mode that goes unstable. */
static double onset_of(hdd_rotordyn_plan *p, hdd_rd_modes *md, double lo, double hi, double *ratio)
{
    assert_true(zeta_min(p, md, lo, NULL) > 0 && zeta_min(p, md, hi, NULL) < 0);
    for (int it = 0; it < 100 && hi - lo > 1e-13 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (zeta_min(p, md, mid, NULL) > 0)
            lo = mid;
        else
            hi = mid;
    }
    zeta_min(p, md, hi, ratio);
    return hi;
}

static void test_lund_onset(void **state)
{
    (void)state;
    /* two nodes of m1 each, tilts clamped, on two equal bearings: the symmetric (cylindrical)
     * modes do not bend the shaft and are those of m1 on one bearing; the antisymmetric ones
     * add the shaft's stiffness, which raises their threshold */
    const double m1 = 0.05;
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(2, 2, 2, &m, NULL), HDD_OK);
    m->z[1] = 0.01;
    m->od[0] = 0.004;
    m->E = 200e9;
    m->G = 200e9 / 2.6;
    m->rho = 0;
    for (size_t i = 0; i < 2; i++) {
        m->disks[i] = (hdd_rd_disk){i, m1, 0, 0};
        m->fixed[4 * i + 2] = m->fixed[4 * i + 3] = 1;
    }
    on_journals(m, 0, 1, &journal);
    hdd_rd_modes *md = NULL;
    hdd_rotordyn_plan *p = plan_of(m, 4, &md);
    /* the analytic threshold: gamma^2 > 0 below e* (about 0.756); the root of the gap in (0, e*) */
    double estar = bisect(gamma2_of, 0, 0.5, 0.95);
    assert_true(estar > 0.75 && estar < 0.76);
    double eon = bisect(threshold_gap, m1, 1e-4, estar * (1 - 1e-9)), keq;
    double won = speed_of(&journal, eon), gon = sqrt(lund(eon, &keq));
    /* the eigenvalues' onset: scan for the sign change of the least damping, then bisect */
    double ratio = 0, hi = onset_of(p, md, 0.5 * won, 2 * won, &ratio);
    print_message("onset %.10g rpm (Lund %.10g rpm), whirl ratio %.8f (gamma %.8f), e %.6f\n", hi / RPM, won / RPM,
                  ratio, gon, eon);
    assert_true(fabs(hi / won - 1) < 1e-8);
    assert_true(fabs(ratio - gon) < 1e-6);
    /* below the threshold eccentricity the journal is stable at any speed: zeta_min > 0 at e* */
    assert_true(zeta_min(p, md, speed_of(&journal, 0.9), NULL) > 0);
    hdd_rd_modes_free(md);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* Friswell et al.'s example 5.9.6 journal: D 100 mm, L 30 mm (L/D 0.3), c 0.1 mm, 0.1 Pa s, 525 N */
static const hdd_rd_short_bearing journal596 = {0.1, 0.03, 0.1, 1e-4, 525};

/* the flexible (Jeffcott) threshold: m1 c omega^2 / W - (c / W) kser / gamma^2 with
 * kser = (1 / keq + 1 / k1)^-1, p = {m1, k1} */
static double flex_p[2];
static double flex_gap(double e, double unused)
{
    (void)unused;
    double keq, g2 = lund_of(&journal596, e, &keq), w = speed_of(&journal596, e);
    double W = journal596.load, c = journal596.clearance, kdim = keq * W / c, kser = 1 / (1 / kdim + 1 / flex_p[1]);
    return flex_p[0] * c * w * w / W - kser * c / W / g2;
}
static double flex_gamma2(double e, double unused)
{
    (void)unused;
    double keq;
    return lund_of(&journal596, e, &keq);
}

/* A flexible rotor on two short bearings (the Jeffcott rotor of Lund, "Stability and damped critical
 * speeds of a flexible rotor in fluid-film bearings", J. Eng. Ind. 96 (1974) 509-517): a disk of
 * mass 2 m1 at the middle of a massless shaft of stiffness 2 k1 = 48 E I / l^3 there, journals of
 * no mass at the ends, on example 5.9.6's bearings. In the cylindrical whirl each half is m1 on a
 * spring k1 in series with one bearing, whose dynamic stiffness Z = K + i nu C at the threshold
 * s = i nu must equal the real k_eff = m1 nu^2 k1 / (k1 - m1 nu^2): Z then has a real eigenvalue,
 * which fixes keq and gamma = nu / omega exactly as for the rigid rotor, and the mass condition
 * becomes m1 nu^2 = (1 / keq + 1 / k1)^-1 (docs/theory.md 11.9). The FE onset (Euler-Bernoulli
 * cubic elements are exact for the massless shaft; dggev for the massless journals) matches that
 * root to 1e-8 and the whirl ratio gamma to 1e-6, and lies below the rigid rotor's (k1 -> inf). */
static void test_flexible_onset(void **state)
{
    (void)state;
    const double l = 1.5, od = 0.05, E = 211e9, M = 107.1;
    const double I = M_PI * pow(od, 4) / 64, k1 = 24 * E * I / (l * l * l), m1 = M / 2;
    hdd_rotordyn_model *m = NULL;
    assert_int_equal(hdd_rotordyn_model_create(3, 1, 2, &m, NULL), HDD_OK);
    for (size_t i = 0; i < 3; i++)
        m->z[i] = 0.5 * l * (double)i;
    m->od[0] = m->od[1] = od;
    m->E = E;
    m->G = E / 2.6;
    m->rho = 0;
    m->shear = 0;
    m->gyroscopic = 0;
    m->disks[0] = (hdd_rd_disk){1, M, 0, 0};
    on_journals(m, 0, 2, &journal596);
    hdd_rd_modes *md = NULL;
    hdd_rotordyn_plan *p = plan_of(m, 2, &md);
    assert_int_equal(hdd_rotordyn_plan_uses_ggev(p), 1);
    double estar = bisect(flex_gamma2, 0, 0.5, 0.95);
    flex_p[0] = m1;
    flex_p[1] = k1;
    double eon = bisect(flex_gap, 0, 1e-4, estar * (1 - 1e-9)), keq;
    double won = speed_of(&journal596, eon), gon = sqrt(lund_of(&journal596, eon, &keq));
    flex_p[1] = HUGE_VAL; /* rigid shaft */
    double erig = bisect(flex_gap, 0, 1e-4, estar * (1 - 1e-9)), wrig = speed_of(&journal596, erig);
    double ratio = 0, wfe = onset_of(p, md, 0.5 * won, 2 * won, &ratio);
    print_message("flexible onset %.10g rpm (closed form %.10g rpm, rigid shaft %.6g rpm), whirl ratio %.8f (gamma "
                  "%.8f), e %.6f\n",
                  wfe / RPM, won / RPM, wrig / RPM, ratio, gon, eon);
    assert_true(fabs(wfe / won - 1) < 1e-8);
    assert_true(fabs(ratio - gon) < 1e-6);
    assert_true(won < 0.9 * wrig); /* the shaft's flexibility lowers the threshold */
    hdd_rd_modes_free(md);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_model_free(m);
}

/* Friswell et al.'s example 5.9.6 (examples/rotor/friswell_5_9_6.ini: two disks on the 1.5 m
 * shaft of 5.9.1, six Timoshenko elements, on the journals above) against the short-bearing
 * stability theory through an equivalent Jeffcott rotor: the same total mass M (m1 = M / 2 per
 * bearing) and the same first natural frequency w_p on pinned supports (k1 = m1 w_p^2), whose
 * threshold follows from test_flexible_onset's equation. The reduction is not exact (the real
 * rotor is neither symmetric nor a point mass, its mass is spread along the mode), so the
 * tolerance is 5% on the onset speed and 0.02 on the whirl ratio; the measured differences are
 * 3.3% (2075 rpm against 2007) and 0.008 (0.504 against 0.512), and the rigid rotor's threshold
 * (8242 rpm) is four times off: the example's instability is the flexible rotor's oil whip. */
static void test_friswell_596_onset(void **state)
{
    (void)state;
    const char *path = HDD_SOURCE_DIR "/examples/rotor/friswell_5_9_6.ini";
    hdd_rotordyn_job *job = NULL, *pinned = NULL;
    assert_int_equal(hdd_rotordyn_job_load(path, NULL, 0, &job, NULL), HDD_OK);
    const hdd_rotordyn_model *m = hdd_rotordyn_job_model(job);
    const size_t nf = 4 * m->nnodes;
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    hdd_rotordyn_plan *p = NULL;
    hdd_rd_modes *md = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(o.nmodes, nf, &md, NULL), HDD_OK);
    double ratio = 0, wfe = onset_of(p, md, 1500 * RPM, 3000 * RPM, &ratio);
    /* the first natural frequency on pinned supports at the journals (their film is then idle) */
    const char *sets[] = {"support.a.node=0", "support.a.fixed=translations", "support.b.node=6",
                          "support.b.fixed=translations", "rotor.gyroscopic=false"};
    assert_int_equal(hdd_rotordyn_job_load(path, sets, 5, &pinned, NULL), HDD_OK);
    hdd_rotordyn_plan *pp = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(hdd_rotordyn_job_model(pinned), &o, &pp, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(pp, 100 * RPM, md, NULL), HDD_OK);
    assert_true(fabs(md->wd[1] - md->wd[0]) < 1e-9 * md->wd[0] && md->zeta[0] < 1e-9); /* x, y; undamped */
    const double M = hdd_rotordyn_model_mass(m), wp = md->wd[0];
    double estar = bisect(flex_gamma2, 0, 0.5, 0.95), keq;
    flex_p[0] = M / 2;
    flex_p[1] = M / 2 * wp * wp;
    double eon = bisect(flex_gap, 0, 1e-4, estar * (1 - 1e-9)), won = speed_of(&journal596, eon);
    double gon = sqrt(lund_of(&journal596, eon, &keq));
    flex_p[1] = HUGE_VAL;
    double wrig = speed_of(&journal596, bisect(flex_gap, 0, 1e-4, estar * (1 - 1e-9)));
    print_message("5.9.6: FE onset %.6g rpm, whirl ratio %.4f; equivalent Jeffcott (M %.4g kg, pinned %.5g Hz) "
                  "%.6g rpm, gamma %.4f; rigid %.5g rpm\n",
                  wfe / RPM, ratio, M, wp / (2 * M_PI), won / RPM, gon, wrig / RPM);
    assert_true(fabs(wfe / won - 1) < 0.05);
    assert_true(fabs(ratio - gon) < 0.02);
    assert_true(wfe < 0.5 * wrig);
    hdd_rd_modes_free(md);
    hdd_rotordyn_plan_free(p);
    hdd_rotordyn_plan_free(pp);
    hdd_rotordyn_job_free(job);
    hdd_rotordyn_job_free(pinned);
}

static void test_errors(void **state)
{
    (void)state;
    double k[4], c[4];
    assert_int_equal(hdd_rotordyn_short_bearing(&journal, 0, k, c, NULL), HDD_EINVAL);
    assert_int_equal(hdd_rotordyn_short_bearing(&journal, NAN, k, c, NULL), HDD_EINVAL);
    hdd_rd_short_bearing b = journal;
    b.load = 0;
    assert_int_equal(hdd_rotordyn_short_bearing(&b, 100, k, c, NULL), HDD_EINVAL);
    b = journal;
    b.clearance = -1;
    assert_int_equal(hdd_rotordyn_short_bearing(&b, 100, k, c, NULL), HDD_EINVAL);
    /* a bearing of that kind refuses 0 rpm through the model's interpolation too */
    hdd_rd_bearing br = {0};
    br.kind = HDD_RD_BEARING_SHORT;
    br.journal = journal;
    assert_int_equal(hdd_rotordyn_bearing_at(&br, 0, k, c), HDD_EINVAL);
    assert_int_equal(hdd_rotordyn_bearing_at(&br, 100, k, c), HDD_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_coefficients_against_film),
        cmocka_unit_test(test_lund_onset),
        cmocka_unit_test(test_flexible_onset),
        cmocka_unit_test(test_friswell_596_onset),
        cmocka_unit_test(test_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
