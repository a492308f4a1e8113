/* params.c: actuator parameters in dimensional and nondimensional form (thesis (2.12)-(2.25)),
 * the regime matrices derived from the dimensional equations (2.1)-(2.8) (docs/theory.md
 * sections 0.1 and 3.2, which correct the typos of Appendix I), the vector field, and names. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/io.h"

#include "internal.h"

void hdd_actuator_params_default(hdd_actuator_params *p)
{
    memset(p, 0, sizeof *p);
    /* Table 2.1; w from 3000 rpm; runout a = 1 um (not given: it only scales r and y) */
    p->dim.M = 0.5;
    p->dim.J = 1e-3;
    p->dim.l1 = 0.1;
    p->dim.l2 = 0.005;
    p->dim.l3 = 0.09;
    p->dim.l = 0.1;
    p->dim.k = 28.1e6;
    p->dim.c = 370.0;
    p->dim.K1 = 177e3;
    p->dim.K2 = 141.0;
    p->dim.rpm = 3000.0;
    p->dim.a = 1e-6;
    p->dim.r = 1e-2 * p->dim.a;
    p->contact = HDD_ACTUATOR_CONTACT_LINEAR;
    p->step = 10.0;
    p->seek_interval = 0.0;
    p->runout_phase_deg = 0.0;
    (void)hdd_actuator_params_derive(p, HDD_ACTUATOR_FROM_DIM, NULL);
}

/* One rule on one field of the parameters, checked by check_fields. */
typedef enum { NEED_POSITIVE, NEED_NONNEGATIVE, NEED_FINITE } need_kind;
typedef struct {
    const char *name;
    double v;
    need_kind need;
} field_check;

#define NFIELDS(f) (sizeof(f) / sizeof *(f))

/* The first of the n fields that breaks its rule, as HDD_EINVAL with a message naming the field,
 * its value and the rule; HDD_OK when every field keeps its rule. */
static int check_fields(const field_check *f, size_t n, hdd_error *err)
{
    static const char *const rule[] = {"positive and finite", "non-negative and finite", "finite"};
    for (size_t i = 0; i < n; i++) {
        const double v = f[i].v;
        int ok = isfinite(v) && (f[i].need == NEED_FINITE || v > 0 || (f[i].need == NEED_NONNEGATIVE && v == 0));
        if (!ok)
            return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: %s = %g must be %s", f[i].name, v,
                                 rule[f[i].need]);
    }
    return HDD_OK;
}

int hdd_actuator_params_derive(hdd_actuator_params *p, hdd_actuator_form from, hdd_error *err)
{
    hdd_actuator_dim *d = &p->dim;
    hdd_actuator_nondim *n = &p->nd;
    const field_check geometry[] = {{"M", d->M, NEED_POSITIVE},       {"J", d->J, NEED_POSITIVE},
                                    {"l1", d->l1, NEED_POSITIVE},     {"l", d->l, NEED_POSITIVE},
                                    {"l2", d->l2, NEED_NONNEGATIVE},  {"l3", d->l3, NEED_NONNEGATIVE},
                                    {"rpm", d->rpm, NEED_POSITIVE},   {"a", d->a, NEED_POSITIVE}};
    int rc = check_fields(geometry, NFIELDS(geometry), err);
    if (rc) return rc;
    if (fabs(d->l2 - d->l3) <= 1e-12 * d->l)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0,
                             "actuator: l2 = l3 makes the bearing carry no load in equilibrium (degenerate model)");
    const double w = HDD_TWO_PI * d->rpm / 60.0;
    const double g = HDD_TWO_PI * HDD_TWO_PI / (d->M * w * w); /* 4 pi^2 / (M w^2) */
    const double e = HDD_TWO_PI / (d->M * w);                  /* 2 pi / (M w) */
    n->alpha = d->J / (d->M * d->l * d->l);
    n->L1 = d->l1 / d->l;
    n->L2 = d->l2 / d->l;
    n->L3 = d->l3 / d->l;
    if (from == HDD_ACTUATOR_FROM_DIM) {
        const field_check dim[] = {{"k", d->k, NEED_NONNEGATIVE},   {"kh", d->kh, NEED_NONNEGATIVE},
                                   {"c", d->c, NEED_NONNEGATIVE},   {"r", d->r, NEED_NONNEGATIVE},
                                   {"K1", d->K1, NEED_NONNEGATIVE}, {"K2", d->K2, NEED_NONNEGATIVE}};
        if ((rc = check_fields(dim, NFIELDS(dim), err))) return rc;
        n->Omega1 = sqrt(g * d->k);
        n->Omegah = sqrt(g * d->kh * sqrt(d->a));
        n->eta1 = e * d->c;
        n->zeta = d->k > 0 ? d->c / (2.0 * sqrt(d->k * d->M)) : 0.0;
        n->Omega2 = sqrt(g * d->K1);
        n->eta2 = e * d->K2;
        n->R = d->r / d->a;
    } else if (from == HDD_ACTUATOR_FROM_NONDIM) {
        const field_check nondim[] = {{"Omega1", n->Omega1, NEED_NONNEGATIVE}, {"Omegah", n->Omegah, NEED_NONNEGATIVE},
                                      {"eta1", n->eta1, NEED_NONNEGATIVE},     {"Omega2", n->Omega2, NEED_NONNEGATIVE},
                                      {"eta2", n->eta2, NEED_NONNEGATIVE},     {"R", n->R, NEED_NONNEGATIVE}};
        if ((rc = check_fields(nondim, NFIELDS(nondim), err))) return rc;
        d->k = n->Omega1 * n->Omega1 / g;
        d->kh = n->Omegah * n->Omegah / (g * sqrt(d->a));
        d->c = n->eta1 / e;
        d->K1 = n->Omega2 * n->Omega2 / g;
        d->K2 = n->eta2 / e;
        d->r = n->R * d->a;
        n->zeta = d->k > 0 ? d->c / (2.0 * sqrt(d->k * d->M)) : 0.0;
    } else {
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: unknown parameter form %d", (int)from);
    }
    if (p->contact != HDD_ACTUATOR_CONTACT_LINEAR && p->contact != HDD_ACTUATOR_CONTACT_HERTZ)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: unknown contact model %d", (int)p->contact);
    if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ && !(d->kh > 0))
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: hertz contact needs bearing.kh > 0");
    const field_check seek[] = {{"step", p->step, NEED_FINITE},
                                {"seek_interval", p->seek_interval, NEED_NONNEGATIVE},
                                {"runout_phase_deg", p->runout_phase_deg, NEED_FINITE}};
    return check_fields(seek, NFIELDS(seek), err);
}

int hdd_actuator_regime_get(const hdd_actuator_params *p, int side, hdd_actuator_regime *out, hdd_error *err)
{
    if (side < -1 || side > 1)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: contact side %d is not -1, 0 or +1", side);
    if (side != 0 && p->contact == HDD_ACTUATOR_CONTACT_HERTZ)
        return hdd_error_set(err, HDD_EINVAL, NULL, 0, "actuator: hertz contact has no linear regime matrix");
    const hdd_actuator_nondim *n = &p->nd;
    const double dl = side != 0 ? 1.0 : 0.0; /* delta of (2.5) */
    const double W1 = n->Omega1 * n->Omega1 * dl, E1 = n->eta1 * dl;
    const double W2 = n->Omega2 * n->Omega2, E2 = n->eta2;
    const double L1 = n->L1, L2 = n->L2, L3 = n->L3, ia = 1.0 / n->alpha;
    memset(out, 0, sizeof *out);
    double *A = out->A; /* column-major: A[i + 4 j] */
    A[0 + 4 * 1] = 1.0;
    A[2 + 4 * 3] = 1.0;
    /* z2' = F + F_m with F = -delta [W1 (z1 + L2 z3 - side R) + E1 (z2 + L2 z4)] and
     * F_m = W2 (S + sin - L1 z3 + z1) + E2 (2 pi cos - L1 z4 + z2);  z4' = (L2 F + L3 F_m) / alpha */
    const double rowF[4] = {-W1, -E1, -W1 * L2, -E1 * L2};
    const double rowM[4] = {W2, E2, -W2 * L1, -E2 * L1};
    for (int j = 0; j < 4; j++) {
        A[1 + 4 * j] = rowF[j] + rowM[j];
        A[3 + 4 * j] = ia * (L2 * rowF[j] + L3 * rowM[j]);
    }
    const double F0 = W1 * (double)side * n->R; /* -delta lambda R Omega1^2 with lambda = -side */
    out->f0[1] = F0;
    out->f0[3] = ia * L2 * F0;
    out->fs[1] = W2;
    out->fs[3] = ia * L3 * W2;
    out->fsin[1] = W2;
    out->fsin[3] = ia * L3 * W2;
    out->fcos[1] = HDD_TWO_PI * E2;
    out->fcos[3] = ia * L3 * HDD_TWO_PI * E2;
    return HDD_OK;
}

void act_field_s(const hdd_actuator_params *p, int side, double S, double sn, double cs, const double z[4],
                 double dz[4])
{
    const hdd_actuator_nondim *n = &p->nd;
    const double Yp = z[0] + n->L2 * z[2], Ypd = z[1] + n->L2 * z[3];
    double F = 0.0;
    if (side != 0) {
        const double sg = (double)side;
        if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ) {
            double pen = sg * Yp - n->R;
            if (pen < 0) pen = 0; /* on the boundary side */
            F = -sg * n->Omegah * n->Omegah * pen * sqrt(pen) - n->eta1 * Ypd;
        } else {
            F = -n->Omega1 * n->Omega1 * (Yp - sg * n->R) - n->eta1 * Ypd;
        }
    }
    const double Fm = n->Omega2 * n->Omega2 * (S + sn - n->L1 * z[2] + z[0]) +
                      n->eta2 * (HDD_TWO_PI * cs - n->L1 * z[3] + z[1]);
    dz[0] = z[1];
    dz[1] = F + Fm;
    dz[2] = z[3];
    dz[3] = (n->L2 * F + n->L3 * Fm) / n->alpha;
}

double hdd_actuator_seek_position(const hdd_actuator_params *p, double tau)
{
    if (tau < 0) return 0.0;
    if (p->seek_interval <= 0) return p->step;
    return p->step * (floor(tau / p->seek_interval) + 1.0);
}

void hdd_actuator_field(const hdd_actuator_params *p, int side, double tau, const double z[4], double dz[4])
{
    const double th = HDD_TWO_PI * tau + p->runout_phase_deg * (HDD_TWO_PI / 360.0);
    act_field_s(p, side, hdd_actuator_seek_position(p, tau), sin(th), cos(th), z, dz);
}

double hdd_actuator_Yp(const hdd_actuator_params *p, const double z[4]) { return z[0] + p->nd.L2 * z[2]; }

double hdd_actuator_Eh(const hdd_actuator_params *p, double tau, const double z[4])
{
    const double th = HDD_TWO_PI * tau + p->runout_phase_deg * (HDD_TWO_PI / 360.0);
    return hdd_actuator_seek_position(p, tau) + sin(th) - (p->nd.L1 * z[2] - z[0]);
}

int hdd_actuator_side_of(const hdd_actuator_params *p, const double z[4])
{
    const double Yp = z[0] + p->nd.L2 * z[2], v = z[1] + p->nd.L2 * z[3], R = p->nd.R;
    if (R <= 0) return (Yp > 0 || (Yp == 0 && v >= 0)) ? 1 : -1;
    if (Yp > R || (Yp == R && v > 0)) return 1;
    if (Yp < -R || (Yp == -R && v < 0)) return -1;
    if (Yp == R && v == 0) return 1;
    if (Yp == -R && v == 0) return -1;
    return 0;
}

const char *hdd_actuator_method_name(hdd_actuator_method m)
{
    switch (m) {
    case HDD_ACTUATOR_EXACT: return "exact";
    case HDD_ACTUATOR_THESIS: return "thesis";
    case HDD_ACTUATOR_RKGILL: return "rkgill";
    case HDD_ACTUATOR_CVODE: return "cvode";
    }
    return "unknown";
}

int hdd_actuator_method_parse(const char *name, hdd_actuator_method *m)
{
    static const hdd_actuator_method all[] = {HDD_ACTUATOR_EXACT, HDD_ACTUATOR_THESIS, HDD_ACTUATOR_RKGILL,
                                              HDD_ACTUATOR_CVODE};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        if (name && strcmp(name, hdd_actuator_method_name(all[i])) == 0) {
            *m = all[i];
            return HDD_OK;
        }
    return HDD_EINVAL;
}

const char *hdd_actuator_vibration_name(hdd_actuator_vibration v)
{
    switch (v) {
    case HDD_ACTUATOR_SINUSOIDAL: return "sinusoidal";
    case HDD_ACTUATOR_FUNDAMENTAL_IMPACT: return "fundamental_impact";
    case HDD_ACTUATOR_HIGH_FREQUENCY_IMPACT: return "high_frequency_impact";
    case HDD_ACTUATOR_NO_CONTACT: return "no_contact";
    }
    return "unknown";
}

void hdd_actuator_options_default(hdd_actuator_options *o)
{
    memset(o, 0, sizeof *o);
    o->keep_history = 1; /* not keys */
    o->reference = 1;
    hdd_key_defaults(hdd_actuator_key_table, hdd_actuator_nkeys, act_option_binds, act_noption_binds, o);
}

int hdd_actuator_params_describe(const hdd_actuator_params *p, int markup, char *buf, size_t len)
{
    const hdd_actuator_nondim *nd = &p->nd;
    char R[48], O1[48], z[48], Oh[48], kh[48], e1[48], O2[48], e2[48];
    hdd_fmt_real_plain(R, sizeof R, nd->R, 4);
    hdd_fmt_real_plain(O2, sizeof O2, nd->Omega2, 5);
    hdd_fmt_real_plain(e2, sizeof e2, nd->eta2, 4);
    const char *nR = "R", *nO2 = markup ? "#gW#d2#u" : "Omega2", *ne2 = markup ? "#gy#d2#u" : "eta2";
    if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ) {
        hdd_fmt_real_plain(kh, sizeof kh, p->dim.kh, 4);
        hdd_fmt_real_plain(Oh, sizeof Oh, nd->Omegah, 5);
        hdd_fmt_real_plain(e1, sizeof e1, nd->eta1, 4);
        return snprintf(buf, len, "%s = %s, Hertz contact k%s = %s N/m%s (%s = %s), %s = %s, %s = %s, %s = %s", nR, R,
                        markup ? "#dh#u" : "h", kh, markup ? "#u1.5#d" : "^1.5", markup ? "#gW#dh#u" : "Omegah", Oh,
                        markup ? "#gy#d1#u" : "eta1", e1, nO2, O2, ne2, e2);
    }
    hdd_fmt_real_plain(O1, sizeof O1, nd->Omega1, 5);
    hdd_fmt_real_plain(z, sizeof z, nd->zeta, 4);
    return snprintf(buf, len, "%s = %s, %s = %s, %s = %s, %s = %s, %s = %s", nR, R, markup ? "#gW#d1#u" : "Omega1", O1,
                    markup ? "#gz" : "zeta", z, nO2, O2, ne2, e2);
}
