/* eig.c: eigenvalues of the actuator's linear regimes (LAPACK dgeev) and their damping
 * ratios, the one place that decides which eigenvalues are the free regime's neutral drift.
 *
 * For an eigenvalue lambda = re + i im of dz/dtau = A_s z (tau in revolutions) a mode behaves
 * as exp(lambda tau); its damping ratio is -re / |lambda| (for an underdamped second-order mode
 * lambda = -zeta w_n +- i w_n sqrt(1 - zeta^2)) and it grows by exp(re) per revolution. Free
 * flight has a defective double zero eigenvalue: the rigid drift of the arm inside the
 * clearance, a combination of y_g and theta that the servo force does not accelerate (it is
 * neutral: a drift at constant velocity at most, which contact then stops). Rounding moves a
 * defective double eigenvalue by O(sqrt(eps) |A|) ~ 1e-8 |A|, so |lambda| <= 1e-6 max|A_ij|
 * counts as zero and has no damping ratio (docs/theory.md section 4.3). */
#include <math.h>
#include <string.h>

#include "hddyn/eig.h"
#include "internal.h"

int act_regime_eig_A(const double A[16], double rpm, act_regime_eig *out, hdd_error *err)
{
    if (!hdd_all_finite(A, 16))
        return hdd_error_set(err, HDD_ENUMERIC, NULL, 0, "actuator: regime matrix is not finite");
    int rc = hdd_eig_values(4, A, out->re, out->im, err);
    if (rc) return rc;
    double scale = 0;
    for (int k = 0; k < 16; k++)
        scale = fmax(scale, fabs(A[k]));
    out->rho = 0;
    out->least_damping = NAN;
    out->least_freq_hz = NAN;
    out->least_re = NAN;
    for (int i = 0; i < 4; i++) {
        const double mag = hypot(out->re[i], out->im[i]);
        out->rho = fmax(out->rho, mag);
        out->damping[i] = mag > 1e-6 * scale ? -out->re[i] / mag : NAN;
        if (!isnan(out->damping[i]) && (isnan(out->least_damping) || out->damping[i] < out->least_damping)) {
            out->least_damping = out->damping[i];
            out->least_freq_hz = mag / HDD_TWO_PI * rpm / 60.0;
            out->least_re = out->re[i];
        }
    }
    return HDD_OK;
}

int hdd_actuator_regime_eig(const hdd_actuator_params *p, int side, double re[4], double im[4], double damping[4],
                            hdd_error *err)
{
    hdd_actuator_regime reg;
    int rc = hdd_actuator_regime_get(p, side, &reg, err);
    if (rc) return rc;
    act_regime_eig e;
    if ((rc = act_regime_eig_A(reg.A, p->dim.rpm, &e, err))) return rc;
    memcpy(re, e.re, sizeof e.re);
    memcpy(im, e.im, sizeof e.im);
    memcpy(damping, e.damping, sizeof e.damping);
    return HDD_OK;
}
