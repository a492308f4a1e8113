/* family.c: the modal plant's table and its family of perturbed models (the IEEJ/NSS HDD
 * benchmark's 10 models x 3 loop gains, make_plant.m / evperf.m order), and its checks. */
#include <math.h>
#include <string.h>

#include "hddyn/servo.h"

size_t hdd_servo_family_size(const hdd_servo_modal *m)
{
    return m->ngains * m->nf * m->nz * m->ng;
}

int hdd_servo_family_case(const hdd_servo_modal *m, size_t c, hdd_servo_case *cs, hdd_servo_mode *modes)
{
    size_t total = hdd_servo_family_size(m);
    if (c >= total) return HDD_EINVAL;
    hdd_servo_case k;
    k.index = c;
    k.iG = c % m->ng;
    size_t r = c / m->ng;
    k.iZ = r % m->nz;
    r /= m->nz;
    k.iF = r % m->nf;
    k.igain = r / m->nf;
    k.model = (k.iF * m->nz + k.iZ) * m->ng + k.iG + 1;
    k.loopgain = m->loopgain[k.igain];
    if (cs) *cs = k;
    if (modes) {
        for (size_t i = 0; i < m->nmodes; i++) {
            const hdd_servo_mode *o = &m->modes[i];
            modes[i].freq_hz = o->freq_hz * (1.0 + m->dF[k.iF * m->nmodes + i]);
            modes[i].zeta = o->zeta * (1.0 + m->dZ[k.iZ * m->nmodes + i]);
            modes[i].gain = o->gain * (1.0 + m->dG[k.iG * m->nmodes + i]);
        }
    }
    return HDD_OK;
}

int hdd_servo_modal_validate(const hdd_servo_modal *m, hdd_error *err)
{
    if (m->nmodes < 1 || m->nmodes > HDD_SERVO_MAX_MODES || !m->modes)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "the modal plant needs 1 to %d modes (has %zu)",
                             HDD_SERVO_MAX_MODES, m->nmodes);
    if (!(isfinite(m->kp) && m->kp > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "plant input gain kp = %g must be finite and > 0", m->kp);
    if (!(isfinite(m->delay_s) && m->delay_s >= 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "plant input delay %g s must be finite and >= 0", m->delay_s);
    if (m->nf < 1 || m->nz < 1 || m->ng < 1 || m->ngains < 1 || !m->dF || !m->dZ || !m->dG || !m->loopgain)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "every perturbation table needs at least one row");
    for (size_t g = 0; g < m->ngains; g++)
        if (!(isfinite(m->loopgain[g]) && m->loopgain[g] > 0))
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "loop gain %zu = %g must be finite and > 0", g + 1,
                                 m->loopgain[g]);
    size_t total = hdd_servo_family_size(m);
    hdd_servo_mode md[HDD_SERVO_MAX_MODES];
    for (size_t c = 0; c < total; c++) {
        hdd_servo_case cs;
        hdd_servo_family_case(m, c, &cs, md);
        for (size_t i = 0; i < m->nmodes; i++) {
            if (!(isfinite(md[i].freq_hz) && md[i].freq_hz >= 0 && isfinite(md[i].zeta) && md[i].zeta >= 0 &&
                  isfinite(md[i].gain)))
                return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                                     "model %zu (dF row %zu, dZ row %zu, dG row %zu): mode %zu has f = %g Hz, "
                                     "zeta = %g, gain = %g (need f >= 0, zeta >= 0, finite)",
                                     cs.model, cs.iF + 1, cs.iZ + 1, cs.iG + 1, i + 1, md[i].freq_hz, md[i].zeta,
                                     md[i].gain);
        }
    }
    return HDD_OK;
}

void hdd_servo_modal_clear(hdd_servo_modal *m)
{
    if (!m) return;
    const hdd_allocator a = m->alloc;
    HDD_MEM_FREE_ALL(&a, m->modes, m->dF, m->dZ, m->dG, m->loopgain);
    memset(m, 0, sizeof *m);
}
