/* pivot.c: the pivot plant's model: the rigid arm of thesis (2.1)-(2.5) on the bearing with
 * clearance, with the arm's clamped-pivot modes coupled through their inertia (Craig-Bampton
 * with the pivot as a statically determinate interface: R. R. Craig and M. C. C. Bampton,
 * AIAA J. 6(7), 1968; R. R. Craig and A. J. Kurdila, Fundamentals of Structural Dynamics,
 * 2nd ed., Wiley 2006, section 19.3). Parameters, their check (the residual mass
 * M_bb - L^T L must be positive definite), the mass matrix, each contact regime's first-order
 * form, the linear plant for the frequency domain, the energy. docs/theory.md section 7. */
#include <math.h>
#include <string.h>

/* LAPACKE's complex types named here, so that its header does not include complex.h, whose
 * macro I clashes with fe.h's field names */
#define LAPACK_COMPLEX_CUSTOM
#define lapack_complex_float float _Complex
#define lapack_complex_double double _Complex
#include <lapacke.h>

#include "pivot_internal.h"

#define TWO_PI 6.283185307179586476925286766559


void hdd_servo_pivot_params_default(hdd_servo_pivot_params *p)
{
    memset(p, 0, sizeof *p);
    hdd_key_defaults(sp_keys, sp_nkeys, sp_rigid_binds, sp_nrigid_binds, p);
    hdd_key_defaults(sp_keys, sp_nkeys, sp_bearing_binds, sp_nbearing_binds, p);
    p->r = 0.0; /* the C default is the linear plant; the command's pivot.r is the thesis's clearance */
}

size_t hdd_servo_pivot_nstate(const hdd_servo_pivot_params *p) { return 2 * (2 + p->nmodes); }

void sp_mass_matrix(const hdd_servo_pivot_params *p, double *Mf)
{
    const size_t d = 2 + p->nmodes;
    memset(Mf, 0, d * d * sizeof *Mf);
    const double xg = p->l2;
    Mf[0] = p->M;
    Mf[1] = Mf[d] = p->M * xg;
    Mf[1 + d] = p->J + p->M * xg * xg;
    for (size_t i = 0; i < p->nmodes; i++) {
        const size_t j = 2 + i;
        Mf[j] = Mf[j * d] = p->modes[i].L_y;
        Mf[j + d] = Mf[1 + j * d] = p->modes[i].L_rz;
        Mf[j + j * d] = 1.0;
    }
}

int hdd_servo_pivot_params_check(const hdd_servo_pivot_params *p, hdd_error *err)
{
    const struct {
        const char *name;
        double v;
        int positive;
    } s[] = {{"M", p->M, 1}, {"J", p->J, 1}, {"l1", p->l1, 0}, {"l2", p->l2, 0}, {"l3", p->l3, 0},
             {"k", p->k, 0}, {"c", p->c, 0}, {"r", p->r, 0}};
    for (size_t i = 0; i < sizeof s / sizeof s[0]; i++) {
        if (!isfinite(s[i].v)) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: %s is not finite", s[i].name);
        if (i < 2 && !(s[i].v > 0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: %s = %g must be positive", s[i].name, s[i].v);
        if (i >= 5 && s[i].v < 0)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: %s = %g must not be negative", s[i].name,
                                 s[i].v);
    }
    if (p->nmodes > HDD_SERVO_PIVOT_MAX_MODES)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: %zu modes, at most %d", p->nmodes,
                             HDD_SERVO_PIVOT_MAX_MODES);
    for (size_t i = 0; i < p->nmodes; i++) {
        const hdd_servo_pivot_mode *m = &p->modes[i];
        const double v[6] = {m->freq_hz, m->zeta, m->phi_in, m->phi_out, m->L_y, m->L_rz};
        if (!hdd_all_finite(v, 6))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: mode %zu has a value that is not finite", i + 1);
        if (!(m->freq_hz > 0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: mode %zu: freq_hz = %g must be positive", i + 1,
                                 m->freq_hz);
        if (m->zeta < 0)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: mode %zu: zeta = %g must not be negative",
                                 i + 1, m->zeta);
    }
    /* residual mass M_bb - L^T L (2 x 2): the Schur complement of the identity block of M_f */
    double Mr[4];
    const double xg = p->l2;
    Mr[0] = p->M;
    Mr[1] = Mr[2] = p->M * xg;
    Mr[3] = p->J + p->M * xg * xg;
    for (size_t i = 0; i < p->nmodes; i++) {
        const hdd_servo_pivot_mode *m = &p->modes[i];
        Mr[0] -= m->L_y * m->L_y;
        Mr[1] -= m->L_y * m->L_rz;
        Mr[3] -= m->L_rz * m->L_rz;
    }
    Mr[2] = Mr[1];
    const double det = Mr[0] * Mr[3] - Mr[1] * Mr[1];
    if (!(Mr[0] > 0) || !(det > 1e-12 * Mr[0] * Mr[3]))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "pivot plant: the modes carry more inertia than the rigid arm has (residual mass "
                             "[[%g, %g], [%g, %g]] kg, kg m, kg m^2 is not positive definite): the rigid body "
                             "(M, J, l2) must be that of the model the modes come from",
                             Mr[0], Mr[1], Mr[2], Mr[3]);
    return HDD_OK;
}

int hdd_servo_pivot_regime(const hdd_servo_pivot_params *p, int side, double *A, double *b, double *f0,
                           hdd_error *err)
{
    if (side < -1 || side > 1) return hdd_error_set(err, HDD_EINVAL, NULL, 0, "pivot plant: side %d", side);
    int rc = hdd_servo_pivot_params_check(p, err);
    if (rc) return rc;
    const size_t d = 2 + p->nmodes, n = 2 * d;
    const sp_geometry g = sp_geometry_of(p);
    double Mf[26 * 26], R[26 * 54];
    sp_mass_matrix(p, Mf);
    /* right-hand sides of M_f p'' = -K p - C p' + Q F_m + Q0: columns -K (d), -C (d), Q, Q0 */
    const size_t nr = 2 * d + 2;
    memset(R, 0, d * nr * sizeof *R);
    const double dl = side ? 1.0 : 0.0;
    R[0 + 0 * d] = -dl * p->k;
    R[0 + d * d] = -dl * p->c;
    for (size_t i = 0; i < p->nmodes; i++) {
        const size_t j = 2 + i;
        const double w = TWO_PI * p->modes[i].freq_hz;
        R[j + j * d] = -w * w;
        R[j + (d + j) * d] = -2.0 * p->modes[i].zeta * w;
    }
    double *Q = R + 2 * d * d, *Q0 = Q + d;
    Q[0] = 1.0;
    Q[1] = g.xc;
    for (size_t i = 0; i < p->nmodes; i++) Q[2 + i] = p->modes[i].phi_in;
    Q0[0] = dl * p->k * (double)side * p->r;
    const lapack_int di = (lapack_int)d;
    lapack_int info = LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', di, (lapack_int)nr, Mf, di, R, di);
    if (info != 0)
        return hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "pivot plant: mass matrix not positive definite (info %d)",
                             (int)info);
    memset(A, 0, n * n * sizeof *A);
    for (size_t i = 0; i < d; i++) A[i + (d + i) * n] = 1.0;
    for (size_t j = 0; j < 2 * d; j++)
        for (size_t i = 0; i < d; i++) A[d + i + j * n] = R[i + j * d];
    for (size_t i = 0; i < d; i++) {
        b[i] = 0.0, f0[i] = 0.0;
        b[d + i] = Q[i];
        f0[d + i] = Q0[i];
    }
    return HDD_OK;
}

static void output_row(const hdd_servo_pivot_params *p, double *C)
{
    const size_t n = hdd_servo_pivot_nstate(p);
    const sp_geometry g = sp_geometry_of(p);
    memset(C, 0, n * sizeof *C);
    C[0] = -1.0;
    C[1] = -g.xh;
    for (size_t i = 0; i < p->nmodes; i++) C[2 + i] = -p->modes[i].phi_out;
}

int hdd_servo_pivot_linear(const hdd_servo_pivot_params *p, double *A, double *B, double *C, hdd_error *err)
{
    hdd_servo_pivot_params q = *p;
    q.r = 0.0;
    double f0[64];
    int rc = hdd_servo_pivot_regime(&q, 1, A, B, f0, err);
    if (rc) return rc;
    output_row(p, C);
    return HDD_OK;
}

void sp_output_row(const hdd_servo_pivot_params *p, double *C) { output_row(p, C); }

double hdd_servo_pivot_energy(const hdd_servo_pivot_params *p, const double *x)
{
    const size_t d = 2 + p->nmodes;
    double Mf[26 * 26];
    sp_mass_matrix(p, Mf);
    const double *v = x + d;
    double E = 0.0;
    for (size_t j = 0; j < d; j++)
        for (size_t i = 0; i < d; i++) E += 0.5 * v[i] * Mf[i + j * d] * v[j];
    for (size_t i = 0; i < p->nmodes; i++) {
        const double w = TWO_PI * p->modes[i].freq_hz;
        E += 0.5 * w * w * x[2 + i] * x[2 + i];
    }
    const double yp = x[0];
    const int s = yp >= p->r ? 1 : (yp <= -p->r ? -1 : 0);
    if (s) E += 0.5 * p->k * (yp - s * p->r) * (yp - s * p->r);
    return E;
}
