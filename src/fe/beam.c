/* beam.c: the B31 element, a 2-node 3D Timoshenko beam (theory.md 5.2).
 *
 * Stiffness: the exact two-node Timoshenko beam ("interdependent interpolation") with the
 * shear parameter Phi = 12 E I / (G A_s L^2) per bending plane (Przemieniecki, Theory of
 * Matrix Structural Analysis, 1968, sec. 5.6); it is free of shear locking and exact for
 * end loads. Mass: the consistent mass of the same interpolation, translational plus rotary
 * inertia (Friedman and Kosmatka, "An improved two-node Timoshenko beam finite element",
 * Computers & Structures 47, 1993, eqs. 18-19); axial and torsion linear. Section
 * properties from RECT, CIRC, PIPE, BOX shapes; shear coefficients after Cowper (1966);
 * torsion constants from Roark (RECT) and Bredt (BOX). */
#include "fe/fe_internal.h"

#include <math.h>
#include <string.h>

int hdd_fe_beam_section_props(const hdd_fe_beam_section *s, double nu, hdd_fe_beam_props *p, const char **why)
{
    memset(p, 0, sizeof *p);
    const double *d = s->dim;
    int nd = hdd_fe_beam_shape_ndim(s->shape);
    for (int i = 0; i < nd; i++)
        if (!(d[i] > 0)) {
            *why = "section dimensions must be positive";
            return HDD_EPARSE;
        }
    switch (s->shape) {
    case HDD_FE_RECT: {
        double a = d[0], b = d[1]; /* a along y = n1, b along z = n2 */
        double lo = fmax(a, b), sh = fmin(a, b);
        double k = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
        p->A = a * b;
        p->Izz = b * a * a * a / 12.0;
        p->Iyy = a * b * b * b / 12.0;
        p->J = lo * sh * sh * sh * (1.0 / 3.0 - 0.21 * (sh / lo) * (1.0 - pow(sh / lo, 4) / 12.0));
        p->Asy = p->Asz = k * p->A;
        break;
    }
    case HDD_FE_CIRC: {
        double r = d[0];
        double k = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
        p->A = M_PI * r * r;
        p->Iyy = p->Izz = M_PI * pow(r, 4) / 4.0;
        p->J = 2.0 * p->Iyy;
        p->Asy = p->Asz = k * p->A;
        break;
    }
    case HDD_FE_PIPE: {
        double r = d[0], t = d[1];
        if (t > r) {
            *why = "pipe wall thickness exceeds the outer radius";
            return HDD_EPARSE;
        }
        double ri = r - t, mm = ri / r, q = (1.0 + mm * mm) * (1.0 + mm * mm);
        double k = 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * mm * mm);
        p->A = M_PI * (r * r - ri * ri);
        p->Iyy = p->Izz = M_PI * (pow(r, 4) - pow(ri, 4)) / 4.0;
        p->J = 2.0 * p->Iyy;
        p->Asy = p->Asz = k * p->A;
        break;
    }
    case HDD_FE_BOX: {
        /* a along y, b along z; walls t1 (+y side), t2 (+z), t3 (-y), t4 (-z) */
        double a = d[0], b = d[1], t1 = d[2], t2 = d[3], t3 = d[4], t4 = d[5];
        if (t1 + t3 >= a || t2 + t4 >= b) {
            *why = "box wall thicknesses leave no inner cell";
            return HDD_EPARSE;
        }
        double ai = a - t1 - t3, bi = b - t2 - t4;
        double yi = 0.5 * (t3 - t1), zi = 0.5 * (t4 - t2); /* inner cell centre */
        double Ao = a * b, Ai = ai * bi;
        p->A = Ao - Ai;
        double yc = -Ai * yi / p->A, zc = -Ai * zi / p->A;
        p->Izz = b * a * a * a / 12.0 + Ao * yc * yc - (bi * ai * ai * ai / 12.0 + Ai * (yi - yc) * (yi - yc));
        p->Iyy = a * b * b * b / 12.0 + Ao * zc * zc - (ai * bi * bi * bi / 12.0 + Ai * (zi - zc) * (zi - zc));
        double am = a - 0.5 * (t1 + t3), bm = b - 0.5 * (t2 + t4);
        double Am = am * bm, circ = bm / t1 + am / t2 + bm / t3 + am / t4;
        p->J = 4.0 * Am * Am / circ;
        p->Asy = a * (t2 + t4); /* shear along y: flanges parallel to y */
        p->Asz = b * (t1 + t3);
        break;
    }
    default:
        *why = "unknown section shape";
        return HDD_EPARSE;
    }
    p->Ip = p->Iyy + p->Izz;
    if (!(p->A > 0 && p->Iyy > 0 && p->Izz > 0 && p->J > 0 && p->Asy > 0 && p->Asz > 0)) {
        *why = "section has no positive area or moments";
        return HDD_EPARSE;
    }
    return HDD_OK;
}

int hdd_fe_beam_frame(const double x1[3], const double x2[3], const double n1[3], double lam[9], double *L)
{
    double t[3] = {x2[0] - x1[0], x2[1] - x1[1], x2[2] - x1[2]};
    *L = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    double scale = fmax(fmax(fabs(x1[0]), fabs(x1[1])), fmax(fabs(x1[2]), 1e-300));
    scale = fmax(scale, fmax(fmax(fabs(x2[0]), fabs(x2[1])), fabs(x2[2])));
    if (!(*L > 1e-12 * scale)) {
        *L = 0;
        return HDD_EPARSE;
    }
    for (int i = 0; i < 3; i++)
        t[i] /= *L;
    double nn = sqrt(n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2]);
    if (!(nn > 0)) return HDD_EPARSE;
    double dot = (n1[0] * t[0] + n1[1] * t[1] + n1[2] * t[2]) / nn;
    double y[3];
    for (int i = 0; i < 3; i++)
        y[i] = n1[i] / nn - dot * t[i];
    double ny = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
    if (!(ny > 1e-6)) return HDD_EPARSE;
    for (int i = 0; i < 3; i++)
        y[i] /= ny;
    double z[3] = {t[1] * y[2] - t[2] * y[1], t[2] * y[0] - t[0] * y[2], t[0] * y[1] - t[1] * y[0]};
    for (int i = 0; i < 3; i++) {
        lam[i] = t[i];
        lam[3 + i] = y[i];
        lam[6 + i] = z[i];
    }
    return HDD_OK;
}

/* Adds the 4x4 bending block b (DOFs w1, th1, w2, th2, th = +dw/dx) at local indices idx,
 * multiplying rotation entries by sgn (-1 in the x-z plane where th_y = -dw/dx). */
static void put4(double *K, const int idx[4], const double b[16], double sgn)
{
    const double s[4] = {1.0, sgn, 1.0, sgn};
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++)
            K[idx[j] * 12 + idx[i]] += s[i] * s[j] * b[j * 4 + i];
}

static void bend_k(double EI, double L, double phi, double b[16])
{
    double c = EI / (L * L * L * (1.0 + phi));
    double v[16] = {12,     6 * L,
                    -12,    6 * L, /* column 1 */
                    6 * L,  (4 + phi) * L * L,
                    -6 * L, (2 - phi) * L * L, /* column 2 */
                    -12,    -6 * L,
                    12,     -6 * L, /* column 3 */
                    6 * L,  (2 - phi) * L * L,
                    -6 * L, (4 + phi) * L * L}; /* column 4 */
    for (int i = 0; i < 16; i++)
        b[i] = c * v[i];
}

static void bend_m(double rhoA, double rhoI, double L, double f, double b[16])
{
    double q = (1.0 + f) * (1.0 + f);
    double ct = rhoA * L / (210.0 * q), cr = rhoI / (30.0 * q * L);
    double m11 = 70 * f * f + 147 * f + 78, m12 = (35 * f * f + 77 * f + 44) * L / 4;
    double m13 = 35 * f * f + 63 * f + 27, m14 = -(35 * f * f + 63 * f + 26) * L / 4;
    double m22 = (7 * f * f + 14 * f + 8) * L * L / 4, m24 = -(7 * f * f + 14 * f + 6) * L * L / 4;
    double t[16] = {m11, m12, m13, m14, m12, m22, -m14, m24, m13, -m14, m11, -m12, m14, m24, -m12, m22};
    double r12 = (3 - 15 * f) * L, r22 = (10 * f * f + 5 * f + 4) * L * L, r24 = (5 * f * f - 5 * f - 1) * L * L;
    double r[16] = {36, r12, -36, r12, r12, r22, -r12, r24, -36, -r12, 36, -r12, r12, r24, -r12, r22};
    for (int i = 0; i < 16; i++)
        b[i] = ct * t[i] + cr * r[i];
}

/* G = T^T L T for T = diag(lam x 4), all 12x12 column-major. */
static void rotate12(const double lam[9], const double *Lm, double *G)
{
    double tmp[144];
    /* tmp = Lm T: tmp(i, 3b+c) = sum_k Lm(i, 3b+k) lam(k, c) */
    for (int i = 0; i < 12; i++)
        for (int blk = 0; blk < 4; blk++)
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 3; k++)
                    s += Lm[(3 * blk + k) * 12 + i] * lam[3 * k + c];
                tmp[(3 * blk + c) * 12 + i] = s;
            }
    /* G = T^T tmp: G(3b+c, j) = sum_k lam(k, c) tmp(3b+k, j) */
    for (int j = 0; j < 12; j++)
        for (int blk = 0; blk < 4; blk++)
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 3; k++)
                    s += lam[3 * k + c] * tmp[j * 12 + 3 * blk + k];
                G[j * 12 + 3 * blk + c] = s;
            }
}

int hdd_fe_beam_matrices(const double x1[3], const double x2[3], const double n1[3], const hdd_fe_beam_props *p,
                         double E, double G, double rho, double *K, double *M)
{
    double lam[9], L;
    if (hdd_fe_beam_frame(x1, x2, n1, lam, &L) != HDD_OK) return HDD_EPARSE;
    double Kl[144] = {0}, Ml[144] = {0}, b[16];
    /* axial (u) and torsion (theta_x) */
    const int ax[2] = {0, 6}, to[2] = {3, 9};
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < 2; i++) {
            double s = (i == j) ? 1.0 : -1.0, mm = (i == j) ? 2.0 : 1.0;
            Kl[ax[j] * 12 + ax[i]] = s * E * p->A / L;
            Kl[to[j] * 12 + to[i]] = s * G * p->J / L;
            Ml[ax[j] * 12 + ax[i]] = mm * rho * p->A * L / 6.0;
            Ml[to[j] * 12 + to[i]] = mm * rho * p->Ip * L / 6.0;
        }
    /* x-y plane: v and theta_z = +dv/dx */
    const int ixy[4] = {1, 5, 7, 11}, ixz[4] = {2, 4, 8, 10};
    double phy = 12.0 * E * p->Izz / (G * p->Asy * L * L);
    double phz = 12.0 * E * p->Iyy / (G * p->Asz * L * L);
    bend_k(E * p->Izz, L, phy, b);
    put4(Kl, ixy, b, 1.0);
    bend_m(rho * p->A, rho * p->Izz, L, phy, b);
    put4(Ml, ixy, b, 1.0);
    /* x-z plane: w and theta_y = -dw/dx */
    bend_k(E * p->Iyy, L, phz, b);
    put4(Kl, ixz, b, -1.0);
    bend_m(rho * p->A, rho * p->Iyy, L, phz, b);
    put4(Ml, ixz, b, -1.0);
    rotate12(lam, Kl, K);
    rotate12(lam, Ml, M);
    return HDD_OK;
}
