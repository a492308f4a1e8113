/* shell.c: flat 3- and 4-node shell elements, membrane + Reissner-Mindlin bending
 * (theory.md 5.3).
 *
 * S4/S4R: membrane Q4 with Wilson's incompatible modes in Taylor's form (QM6: Taylor,
 * Beresford, Wilson, IJNME 10, 1976), which passes the patch test and is free of
 * in-plane shear locking; bending and transverse shear by MITC4 (Bathe and Dvorkin, IJNME
 * 21, 1985): covariant shear strains tied at the edge midpoints, 2x2 Gauss integration.
 * S3: constant-strain membrane; bending with linear rotations and the MITC3 shear field,
 * i.e. the shear strain interpolated in the lowest-order Nedelec (edge) space from its
 * tangential components along the edges (Lee and Bathe, Computers & Structures 82, 2004),
 * stabilised after Lyly, Stenberg and Vihinen (1993): shear modulus times
 * t^2 / (t^2 + 0.1 h^2). Drilling rotation: a penalty tying each node's drilling rotation
 * to the element's membrane rotation 0.5 (dv/dx - du/dy) at the centroid, stiffness
 * HDD_FE_DRILL * G * t * area, which keeps rigid rotations free of energy.
 * Mass: row-sum lumped (the consistent mass lumped onto the diagonal), rho t for the
 * translations and rho t^3 / 12 for the three rotations. With bilinear elements the lumped
 * mass partly cancels the stiffness error of the mesh; on the cantilever plate of `bench
 * modal` it is 4-5 times closer to the converged frequencies than the consistent mass at the
 * same mesh (20th mode, 40 x 40: 0.29 % against 1.35 %; 80 x 80: 0.07 % against 0.35 %). */
#include "fe/fe_internal.h"

#include <math.h>
#include <string.h>

#define NDOF_MAX 24

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static int normalise(double *v)
{
    double n = sqrt(dot3(v, v));
    if (!(n > 0)) return HDD_EPARSE;
    for (int i = 0; i < 3; i++)
        v[i] /= n;
    return HDD_OK;
}

/* Local frame (rows e1, e2, n of lam) and local 2D coordinates xl. */
static int shell_frame(int nn, const double (*x)[3], double lam[9], double xl[4][2])
{
    double c[3] = {0, 0, 0}, e1[3], e2[3], n[3];
    for (int k = 0; k < nn; k++)
        for (int d = 0; d < 3; d++)
            c[d] += x[k][d] / nn;
    if (nn == 3) {
        double a[3], b[3];
        for (int d = 0; d < 3; d++) {
            a[d] = x[1][d] - x[0][d];
            b[d] = x[2][d] - x[0][d];
        }
        cross3(a, b, n);
        memcpy(e1, a, sizeof e1);
    } else {
        double a[3], b[3];
        for (int d = 0; d < 3; d++) {
            a[d] = x[2][d] - x[0][d];
            b[d] = x[3][d] - x[1][d];
            e1[d] = 0.5 * (x[1][d] + x[2][d] - x[0][d] - x[3][d]);
        }
        cross3(a, b, n);
    }
    if (normalise(n) != HDD_OK) return HDD_EPARSE;
    double p = dot3(e1, n);
    for (int d = 0; d < 3; d++)
        e1[d] -= p * n[d];
    if (normalise(e1) != HDD_OK) return HDD_EPARSE;
    cross3(n, e1, e2);
    for (int d = 0; d < 3; d++) {
        lam[d] = e1[d];
        lam[3 + d] = e2[d];
        lam[6 + d] = n[d];
    }
    for (int k = 0; k < nn; k++) {
        double r[3] = {x[k][0] - c[0], x[k][1] - c[1], x[k][2] - c[2]};
        xl[k][0] = dot3(e1, r);
        xl[k][1] = dot3(e2, r);
    }
    return HDD_OK;
}

double hdd_fe_shell_area(int nn, const double (*x)[3])
{
    double a[3], b[3], n[3];
    for (int d = 0; d < 3; d++) {
        a[d] = x[nn == 3 ? 1 : 2][d] - x[0][d];
        b[d] = x[nn == 3 ? 2 : 3][d] - x[nn == 3 ? 0 : 1][d];
    }
    cross3(a, b, n);
    return 0.5 * sqrt(dot3(n, n));
}

/* Bilinear shape functions and derivatives in (xi, eta). */
static const double QXI[4] = {-1, 1, 1, -1}, QETA[4] = {-1, -1, 1, 1};

static void q4_shape(double xi, double eta, double N[4], double dNxi[4], double dNeta[4])
{
    for (int k = 0; k < 4; k++) {
        N[k] = 0.25 * (1 + xi * QXI[k]) * (1 + eta * QETA[k]);
        dNxi[k] = 0.25 * QXI[k] * (1 + eta * QETA[k]);
        dNeta[k] = 0.25 * QETA[k] * (1 + xi * QXI[k]);
    }
}

/* Jacobian J = [dx/dxi dy/dxi; dx/deta dy/deta] (row-major) and its determinant. */
static double q4_jac(const double xl[4][2], const double dNxi[4], const double dNeta[4], double J[4])
{
    J[0] = J[1] = J[2] = J[3] = 0;
    for (int k = 0; k < 4; k++) {
        J[0] += dNxi[k] * xl[k][0];
        J[1] += dNxi[k] * xl[k][1];
        J[2] += dNeta[k] * xl[k][0];
        J[3] += dNeta[k] * xl[k][1];
    }
    return J[0] * J[3] - J[1] * J[2];
}

/* K += w * B^T D B for B (nr x n, row-major rows of length n), D (nr x nr row-major). */
static void add_btdb(double *K, int ldk, const double *B, int nr, int n, const double *D, double w, const int *map)
{
    double DB[3 * NDOF_MAX];
    for (int r = 0; r < nr; r++)
        for (int j = 0; j < n; j++) {
            double s = 0;
            for (int q = 0; q < nr; q++)
                s += D[r * nr + q] * B[q * n + j];
            DB[r * n + j] = s;
        }
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            double s = 0;
            for (int r = 0; r < nr; r++)
                s += B[r * n + i] * DB[r * n + j];
            K[map[j] * ldk + map[i]] += w * s;
        }
}

/* Solves the 4x4 SPD system A X = B (B 4 x nb, column-major) by Gaussian elimination. */
static int solve4(double A[16], double *B, int nb)
{
    for (int c = 0; c < 4; c++) {
        double p = A[c * 4 + c];
        if (!(fabs(p) > 0)) return HDD_ESINGULAR;
        for (int r = c + 1; r < 4; r++) {
            double f = A[c * 4 + r] / p;
            for (int k = c; k < 4; k++)
                A[k * 4 + r] -= f * A[k * 4 + c];
            for (int k = 0; k < nb; k++)
                B[k * 4 + r] -= f * B[k * 4 + c];
        }
    }
    for (int c = 3; c >= 0; c--)
        for (int k = 0; k < nb; k++) {
            double s = B[k * 4 + c];
            for (int q = c + 1; q < 4; q++)
                s -= A[q * 4 + c] * B[k * 4 + q];
            B[k * 4 + c] = s / A[c * 4 + c];
        }
    return HDD_OK;
}

/* The plane-stress membrane (Dm), bending (Db) and transverse shear (Ds) matrices of an
 * isotropic plate from cm = E t / (1 - nu^2), cb = E t^3 / (12 (1 - nu^2)) and the shear
 * stiffness cs. */
static void plate_constitutive(double cm, double cb, double cs, double nu, double Dm[9], double Db[9], double Ds[4])
{
    const double dm[9] = {cm, cm * nu, 0, cm * nu, cm, 0, 0, 0, cm * (1 - nu) / 2};
    const double db[9] = {cb, cb * nu, 0, cb * nu, cb, 0, 0, 0, cb * (1 - nu) / 2};
    memcpy(Dm, dm, sizeof dm);
    memcpy(Db, db, sizeof db);
    Ds[0] = cs, Ds[1] = 0, Ds[2] = 0, Ds[3] = cs;
}

/* The element DOFs of the membrane (u, v: mapm, 2 per node) and of the plate (w, rx, ry: mapb,
 * 3 per node) among the 6 per node of nn nodes. */
static void shell_dof_maps(int nn, int *mapm, int *mapb)
{
    for (int k = 0; k < nn; k++) {
        mapm[2 * k] = 6 * k;
        mapm[2 * k + 1] = 6 * k + 1;
        mapb[3 * k] = 6 * k + 2;
        mapb[3 * k + 1] = 6 * k + 3;
        mapb[3 * k + 2] = 6 * k + 4;
    }
}

/* The strain rows of nn nodes from the shape functions' derivatives dNx, dNy in the element's
 * plane, row-major over the element DOFs of shell_dof_maps; B is zeroed by the caller.
 * Membrane (B: 3 x 2nn over u, v): eps_x = du/dx, eps_y = dv/dy, gamma_xy = du/dy + dv/dx.
 * Bending (B: 3 x 3nn over w, th_x, th_y): kappa_x = d(th_y)/dx, kappa_y = -d(th_x)/dy,
 * kappa_xy = d(th_y)/dy - d(th_x)/dx. */
static void membrane_rows(int nn, const double *dNx, const double *dNy, double *B)
{
    const int w = 2 * nn;
    for (int k = 0; k < nn; k++) {
        B[0 * w + 2 * k] = dNx[k];
        B[1 * w + 2 * k + 1] = dNy[k];
        B[2 * w + 2 * k] = dNy[k];
        B[2 * w + 2 * k + 1] = dNx[k];
    }
}

static void bending_rows(int nn, const double *dNx, const double *dNy, double *B)
{
    const int w = 3 * nn;
    for (int k = 0; k < nn; k++) {
        B[0 * w + 3 * k + 2] = dNx[k];
        B[1 * w + 3 * k + 1] = -dNy[k];
        B[2 * w + 3 * k + 1] = -dNx[k];
        B[2 * w + 3 * k + 2] = dNy[k];
    }
}

/* Local stiffness of the quadrilateral (24x24, column-major). */
static int quad_local(const double xl[4][2], double t, double E, double nu, double *K, double *area)
{
    const double g = 1.0 / sqrt(3.0);
    const double gp[2] = {-g, g};
    double G = E / (2 * (1 + nu));
    double cm = E * t / (1 - nu * nu), cb = E * t * t * t / (12 * (1 - nu * nu)), cs = 5.0 / 6.0 * G * t;
    double Dm[9], Db[9], Ds[4];
    plate_constitutive(cm, cb, cs, nu, Dm, Db, Ds);
    int mapm[8], mapb[12];
    shell_dof_maps(4, mapm, mapb);
    double N[4], dxi[4], deta[4], J0[4];
    q4_shape(0, 0, N, dxi, deta);
    double det0 = q4_jac(xl, dxi, deta, J0);
    if (!(det0 > 0)) return HDD_EPARSE;
    double J0i[4] = {J0[3] / det0, -J0[1] / det0, -J0[2] / det0, J0[0] / det0};
    /* Tying-point shear rows (covariant), each over the 12 bending DOFs (w, thx, thy). */
    double tyA[12], tyC[12], tyB[12], tyD[12];
    const double tp[4][2] = {{0, 1}, {0, -1}, {-1, 0}, {1, 0}};
    double *ty[4] = {tyA, tyC, tyB, tyD};
    for (int p = 0; p < 4; p++) {
        double J[4];
        q4_shape(tp[p][0], tp[p][1], N, dxi, deta);
        q4_jac(xl, dxi, deta, J);
        int along_xi = (p < 2);
        const double *dN = along_xi ? dxi : deta;
        double gx = along_xi ? J[0] : J[2], gy = along_xi ? J[1] : J[3];
        for (int k = 0; k < 4; k++) {
            /* gamma_cov = dw/dr + beta . g_r, beta_x = th_y, beta_y = -th_x */
            ty[p][3 * k] = dN[k];
            ty[p][3 * k + 1] = -N[k] * gy;
            ty[p][3 * k + 2] = N[k] * gx;
        }
    }
    double Kci[8 * 4] = {0}, Kii[16] = {0}, Kcc[64] = {0};
    *area = 0;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            double xi = gp[a], eta = gp[b], J[4];
            q4_shape(xi, eta, N, dxi, deta);
            double det = q4_jac(xl, dxi, deta, J);
            if (!(det > 0)) return HDD_EPARSE;
            *area += det;
            double Ji[4] = {J[3] / det, -J[1] / det, -J[2] / det, J[0] / det};
            double dNx[4], dNy[4];
            for (int k = 0; k < 4; k++) {
                dNx[k] = Ji[0] * dxi[k] + Ji[1] * deta[k];
                dNy[k] = Ji[2] * dxi[k] + Ji[3] * deta[k];
            }
            /* membrane, compatible part and incompatible modes (Taylor: J0, det0/det) */
            double Bc[3 * 8] = {0}, Bi[3 * 4] = {0};
            membrane_rows(4, dNx, dNy, Bc);
            double s0 = det0 / det;
            double p1x = J0i[0] * (-2 * xi) * s0, p1y = J0i[2] * (-2 * xi) * s0;
            double p2x = J0i[1] * (-2 * eta) * s0, p2y = J0i[3] * (-2 * eta) * s0;
            Bi[0 * 4 + 0] = p1x;
            Bi[0 * 4 + 1] = p2x;
            Bi[1 * 4 + 2] = p1y;
            Bi[1 * 4 + 3] = p2y;
            Bi[2 * 4 + 0] = p1y;
            Bi[2 * 4 + 1] = p2y;
            Bi[2 * 4 + 2] = p1x;
            Bi[2 * 4 + 3] = p2x;
            double DBi[12], DBc[24];
            for (int r = 0; r < 3; r++) {
                for (int j = 0; j < 4; j++) {
                    double s = 0;
                    for (int q = 0; q < 3; q++)
                        s += Dm[r * 3 + q] * Bi[q * 4 + j];
                    DBi[r * 4 + j] = s;
                }
                for (int j = 0; j < 8; j++) {
                    double s = 0;
                    for (int q = 0; q < 3; q++)
                        s += Dm[r * 3 + q] * Bc[q * 8 + j];
                    DBc[r * 8 + j] = s;
                }
            }
            for (int j = 0; j < 4; j++) {
                for (int i = 0; i < 8; i++) {
                    double s = 0;
                    for (int r = 0; r < 3; r++)
                        s += Bc[r * 8 + i] * DBi[r * 4 + j];
                    Kci[j * 8 + i] += det * s;
                }
                for (int i = 0; i < 4; i++) {
                    double s = 0;
                    for (int r = 0; r < 3; r++)
                        s += Bi[r * 4 + i] * DBi[r * 4 + j];
                    Kii[j * 4 + i] += det * s;
                }
            }
            for (int j = 0; j < 8; j++)
                for (int i = 0; i < 8; i++) {
                    double s = 0;
                    for (int r = 0; r < 3; r++)
                        s += Bc[r * 8 + i] * DBc[r * 8 + j];
                    Kcc[j * 8 + i] += det * s;
                }
            double Bb[3 * 12] = {0};
            bending_rows(4, dNx, dNy, Bb);
            add_btdb(K, 24, Bb, 3, 12, Db, det, mapb);
            /* MITC4 shear: covariant interpolation, then Cartesian = J^-1 [g_xi; g_eta] */
            double Bs[2 * 12];
            for (int j = 0; j < 12; j++) {
                double gxi = 0.5 * (1 + eta) * tyA[j] + 0.5 * (1 - eta) * tyC[j];
                double geta = 0.5 * (1 - xi) * tyB[j] + 0.5 * (1 + xi) * tyD[j];
                Bs[0 * 12 + j] = Ji[0] * gxi + Ji[1] * geta;
                Bs[1 * 12 + j] = Ji[2] * gxi + Ji[3] * geta;
            }
            add_btdb(K, 24, Bs, 2, 12, Ds, det, mapb);
        }
    /* static condensation of the incompatible modes: Kcc - Kci Kii^-1 Kic */
    double X[4 * 8];
    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 4; i++)
            X[j * 4 + i] = Kci[i * 8 + j];
    if (solve4(Kii, X, 8) != HDD_OK) return HDD_EPARSE;
    for (int j = 0; j < 8; j++)
        for (int i = 0; i < 8; i++) {
            double s = 0;
            for (int q = 0; q < 4; q++)
                s += Kci[q * 8 + i] * X[j * 4 + q];
            K[mapm[j] * 24 + mapm[i]] += Kcc[j * 8 + i] - s;
        }
    return HDD_OK;
}

/* Local stiffness of the triangle (18x18, column-major). */
static int tri_local(const double xl[3][2], double t, double E, double nu, double *K, double *area)
{
    double G = E / (2 * (1 + nu));
    double b[3], c[3];
    for (int k = 0; k < 3; k++) {
        int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        b[k] = xl[k1][1] - xl[k2][1];
        c[k] = xl[k2][0] - xl[k1][0];
    }
    double A2 = xl[1][0] * xl[2][1] - xl[2][0] * xl[1][1] - xl[0][0] * xl[2][1] + xl[2][0] * xl[0][1] +
                xl[0][0] * xl[1][1] - xl[1][0] * xl[0][1];
    if (!(A2 > 0)) return HDD_EPARSE;
    double A = 0.5 * A2;
    *area = A;
    double gx[3], gy[3]; /* gradients of the barycentric coordinates */
    for (int k = 0; k < 3; k++) {
        gx[k] = b[k] / A2;
        gy[k] = c[k] / A2;
    }
    double cm = E * t / (1 - nu * nu), cb = E * t * t * t / (12 * (1 - nu * nu));
    double h2 = 0;
    for (int k = 0; k < 3; k++) {
        int k1 = (k + 1) % 3;
        double dx = xl[k1][0] - xl[k][0], dy = xl[k1][1] - xl[k][1];
        h2 = fmax(h2, dx * dx + dy * dy);
    }
    double cs = 5.0 / 6.0 * G * t * t * t / (t * t + 0.1 * h2);
    double Dm[9], Db[9], Ds[4];
    plate_constitutive(cm, cb, cs, nu, Dm, Db, Ds);
    int mapm[6], mapb[9];
    shell_dof_maps(3, mapm, mapb);
    double Bm[3 * 6] = {0}, Bb[3 * 9] = {0};
    membrane_rows(3, gx, gy, Bm);
    bending_rows(3, gx, gy, Bb);
    add_btdb(K, 18, Bm, 3, 6, Dm, A, mapm);
    add_btdb(K, 18, Bb, 3, 9, Db, A, mapb);
    /* MITC3 shear: edge circulations c_e = (w_j - w_i) + L_e t_e . (beta_i + beta_j) / 2,
     * field gamma = sum_e c_e (l_i grad l_j - l_j grad l_i); 3 mid-edge quadrature points. */
    static const int ei[3] = {0, 1, 2}, ej[3] = {1, 2, 0};
    double C[3][9] = {{0}};
    for (int e = 0; e < 3; e++) {
        int i = ei[e], j = ej[e];
        double dx = xl[j][0] - xl[i][0], dy = xl[j][1] - xl[i][1];
        C[e][3 * i] -= 1.0;
        C[e][3 * j] += 1.0;
        /* beta = (th_y, -th_x): L t . beta = dx th_y - dy th_x */
        for (int n = 0; n < 2; n++) {
            int k = n ? j : i;
            C[e][3 * k + 1] += -0.5 * dy;
            C[e][3 * k + 2] += 0.5 * dx;
        }
    }
    for (int q = 0; q < 3; q++) {
        double l[3] = {0, 0, 0};
        l[ei[q]] = 0.5;
        l[ej[q]] = 0.5;
        double Bs[2 * 9] = {0};
        for (int e = 0; e < 3; e++) {
            int i = ei[e], j = ej[e];
            double nx = l[i] * gx[j] - l[j] * gx[i], ny = l[i] * gy[j] - l[j] * gy[i];
            for (int d = 0; d < 9; d++) {
                Bs[d] += nx * C[e][d];
                Bs[9 + d] += ny * C[e][d];
            }
        }
        add_btdb(K, 18, Bs, 2, 9, Ds, A / 3.0, mapb);
    }
    return HDD_OK;
}

/* Drilling penalty: g_i . d = th_z,i - omega_c, omega_c = 0.5 (dv/dx - du/dy) at centroid. */
static void add_drill(int nn, const double *dNx, const double *dNy, double kd, double *K)
{
    int n = 6 * nn;
    for (int i = 0; i < nn; i++) {
        double gvec[NDOF_MAX] = {0};
        for (int k = 0; k < nn; k++) {
            gvec[6 * k] = 0.5 * dNy[k];
            gvec[6 * k + 1] = -0.5 * dNx[k];
        }
        gvec[6 * i + 5] += 1.0;
        for (int c = 0; c < n; c++)
            for (int r = 0; r < n; r++)
                K[c * n + r] += kd * gvec[r] * gvec[c];
    }
}

/* Lumped mass in local axes. */
static void local_mass(int nn, const double xl[4][2], double t, double rho, double *M)
{
    int n = 6 * nn;
    double mt = rho * t, mr = rho * t * t * t / 12.0;
    double W[4][4] = {{0}};
    if (nn == 3) {
        double A =
            0.5 * fabs((xl[1][0] - xl[0][0]) * (xl[2][1] - xl[0][1]) - (xl[2][0] - xl[0][0]) * (xl[1][1] - xl[0][1]));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                W[i][j] = A / 12.0 * (i == j ? 2.0 : 1.0);
    } else {
        const double g = 1.0 / sqrt(3.0);
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) {
                double N[4], dxi[4], deta[4], J[4];
                q4_shape(a ? g : -g, b ? g : -g, N, dxi, deta);
                double det = q4_jac(xl, dxi, deta, J);
                for (int i = 0; i < 4; i++)
                    for (int j = 0; j < 4; j++)
                        W[i][j] += det * N[i] * N[j];
            }
    }
    /* row-sum lumping (see the file comment) */
    double rs[4] = {0, 0, 0, 0};
    for (int i = 0; i < nn; i++)
        for (int j = 0; j < nn; j++)
            rs[i] += W[i][j];
    for (int i = 0; i < nn; i++)
        for (int j = 0; j < nn; j++)
            W[i][j] = (i == j) ? rs[i] : 0.0;
    for (int i = 0; i < nn; i++)
        for (int j = 0; j < nn; j++)
            for (int d = 0; d < 6; d++)
                M[(6 * j + d) * n + 6 * i + d] = W[i][j] * (d < 3 ? mt : mr);
}

/* G = T^T L T for T = diag(lam) over 2 * nn 3-blocks; n = 6 * nn. */
static void rotate(int nn, const double lam[9], const double *Lm, double *G)
{
    int n = 6 * nn, nb = 2 * nn;
    double tmp[NDOF_MAX * NDOF_MAX];
    for (int i = 0; i < n; i++)
        for (int blk = 0; blk < nb; blk++)
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 3; k++)
                    s += Lm[(3 * blk + k) * n + i] * lam[3 * k + c];
                tmp[(3 * blk + c) * n + i] = s;
            }
    for (int j = 0; j < n; j++)
        for (int blk = 0; blk < nb; blk++)
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 3; k++)
                    s += lam[3 * k + c] * tmp[j * n + 3 * blk + k];
                G[j * n + 3 * blk + c] = s;
            }
}

int hdd_fe_shell_matrices(int nn, const double (*x)[3], double t, double E, double nu, double rho, double *K, double *M)
{
    if (nn != 3 && nn != 4) return HDD_EINVAL;
    double lam[9], xl[4][2];
    if (shell_frame(nn, x, lam, xl) != HDD_OK) return HDD_EPARSE;
    int n = 6 * nn;
    double Kl[NDOF_MAX * NDOF_MAX] = {0}, Ml[NDOF_MAX * NDOF_MAX] = {0};
    double area = 0;
    int rc = (nn == 4) ? quad_local(xl, t, E, nu, Kl, &area) : tri_local((const double(*)[2])xl, t, E, nu, Kl, &area);
    if (rc != HDD_OK) return rc;
    /* centroid gradients for the drilling penalty */
    double dNx[4], dNy[4];
    if (nn == 4) {
        double N[4], dxi[4], deta[4], J[4];
        q4_shape(0, 0, N, dxi, deta);
        double det = q4_jac(xl, dxi, deta, J);
        for (int k = 0; k < 4; k++) {
            dNx[k] = (J[3] * dxi[k] - J[1] * deta[k]) / det;
            dNy[k] = (-J[2] * dxi[k] + J[0] * deta[k]) / det;
        }
    } else {
        double A2 = 2 * area;
        for (int k = 0; k < 3; k++) {
            int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
            dNx[k] = (xl[k1][1] - xl[k2][1]) / A2;
            dNy[k] = (xl[k2][0] - xl[k1][0]) / A2;
        }
    }
    double G = E / (2 * (1 + nu));
    add_drill(nn, dNx, dNy, HDD_FE_DRILL * G * t * area, Kl);
    local_mass(nn, xl, t, rho, Ml);
    rotate(nn, lam, Kl, K);
    rotate(nn, lam, Ml, M);
    (void)n;
    return HDD_OK;
}
