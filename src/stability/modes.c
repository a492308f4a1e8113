/* modes.c: eigenvalues of the actuator's linear regimes (LAPACK dgeev), their natural
 * frequencies and damping ratios. For an eigenvalue lambda = re + i im of dz/dtau = A z
 * (tau in revolutions), a mode behaves as exp(lambda tau): its undamped natural frequency is
 * |lambda| / (2 pi) per revolution and its damping ratio -re / |lambda| (for a pair of an
 * underdamped second-order mode lambda = -zeta w_n +- i w_n sqrt(1 - zeta^2)). */
#include <math.h>
#include <string.h>

#include "hddyn/stability.h"

#define HDD_TWO_PI 6.283185307179586476925286766559

int hdd_stability_modes(const hdd_actuator_params *p, int side, hdd_stability_mode m[4], hdd_error *err)
{
    /* eigenvalues and damping ratios from the actuator module, which also decides (for its
     * instability test) which eigenvalues are free flight's neutral drift: one rule for both */
    double re[4], im[4], zeta[4];
    int rc = hdd_actuator_regime_eig(p, side, re, im, zeta, err);
    if (rc) return rc;
    double revs_per_s = p->dim.rpm / 60.0;
    for (int i = 0; i < 4; i++) {
        double mag = hypot(re[i], im[i]);
        m[i].re = re[i];
        m[i].im = im[i];
        m[i].freq_hz = mag / HDD_TWO_PI * revs_per_s;
        m[i].damped_freq_hz = fabs(im[i]) / HDD_TWO_PI * revs_per_s;
        m[i].damping_ratio = zeta[i]; /* NAN for the zero eigenvalues of the rigid drift */
    }
    /* sort: natural frequency descending, then positive imaginary part first */
    for (int i = 1; i < 4; i++)
        for (int j = i; j > 0; j--) {
            const hdd_stability_mode *a = &m[j - 1], *b = &m[j];
            if (a->freq_hz > b->freq_hz || (a->freq_hz == b->freq_hz && a->im >= b->im)) break;
            hdd_stability_mode t = m[j - 1];
            m[j - 1] = m[j];
            m[j] = t;
        }
    return HDD_OK;
}

double hdd_stability_least_damping(const hdd_stability_mode m[4])
{
    double z = NAN;
    for (int i = 0; i < 4; i++)
        if (!isnan(m[i].damping_ratio) && (isnan(z) || m[i].damping_ratio < z)) z = m[i].damping_ratio;
    return z;
}
