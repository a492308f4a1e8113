/* loop_plant.c: the continuous plants the frequency-domain analysis discretises: one case of
 * the modal family (servo.h; the benchmark's P(s) = kp sum_i g_i / (s^2 + 2 zeta_i w_i s + w_i^2),
 * the delay applied by the discretisation), and servo-pivot's linear in-contact plant (r = 0). */
#include <math.h>
#include <string.h>

#include "hddyn/servo_loop.h"
#include "hddyn/servo_pivot.h"
#include "pivot_internal.h"


int hdd_servo_loop_modal_plant(const hdd_servo_modal *m, size_t icase, hdd_dlti **out, double *loopgain, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    *out = NULL;
    int rc = hdd_servo_modal_validate(m, err);
    if (rc) return rc;
    size_t nm = m->nmodes, n = 2 * nm;
    hdd_servo_mode *modes = hdd_mem_calloc(al, nm, sizeof *modes);
    if (!modes) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
    hdd_servo_case cs;
    rc = hdd_servo_family_case(m, icase, &cs, modes);
    if (rc == 0) rc = hdd_dlti_create(n, 1, 1, 0.0, out, err);
    if (rc) {
        hdd_mem_free(al, modes);
        return rc;
    }
    hdd_dlti *g = *out;
    for (size_t i = 0; i < nm; i++) {
        double w = 2 * M_PI * modes[i].freq_hz;
        size_t a = 2 * i;
        g->A[a + n * (a + 1)] = 1.0;
        g->A[a + 1 + n * a] = -w * w;
        g->A[a + 1 + n * (a + 1)] = -2 * modes[i].zeta * w;
        g->B[a + 1] = m->kp * modes[i].gain;
        g->C[a] = 1.0;
    }
    if (loopgain) *loopgain = cs.loopgain;
    hdd_mem_free(al, modes);
    return HDD_OK;
}

int hdd_servo_loop_pivot_plant(const struct hdd_servo_pivot_params *p, hdd_dlti **out, hdd_error *err)
{
    *out = NULL;
    int rc = hdd_servo_pivot_params_check(p, err);
    if (rc) return rc;
    size_t n = hdd_servo_pivot_nstate(p);
    rc = hdd_dlti_create(n, 1, 1, 0.0, out, err);
    if (rc) return rc;
    rc = hdd_servo_pivot_linear(p, (*out)->A, (*out)->B, (*out)->C, err);
    if (rc) {
        hdd_dlti_free(*out);
        *out = NULL;
    }
    return rc;
}

/* The free regime (|y_p| < r): the bearing carries nothing (k = c = 0 on y_p), and the arm is a
 * free body in the plane plus its modes. M_f p'' + C p' + K p = Q F with K and C zero in the rows
 * and columns of (y_p, psi) and Q = (1, x_c, phi_in): the rows 1, 2 give (M_f p'')_1 = F and
 * (M_f p'')_2 = x_c F, so z = m^T p, m = M_f (x_c e_1 - e_2), has z'' = 0 whatever the force: a
 * rigid drift (a rotation about the arm's centre of percussion for the coil force) that the
 * input cannot reach. Every state reachable from rest has m^T p = m^T p' = 0, so the plant is
 * restricted to that subspace: of y_p and psi the one with the larger |m_i| is eliminated,
 * p = T xi with xi the other d - 1 coordinates and T = columns e_k - (m_k / m_e) e_e, and the
 * rows of xi are kept: xi'' = S A1 T xi + S A2 T xi' + S b2 u (S selects the kept rows; A1, A2,
 * b2 the second-order blocks of hdd_servo_pivot_linear). The kept rigid coordinate's column of
 * A1 T, A2 T is exactly zero (the rigid columns of K and C are), so the reduced plant keeps an
 * exact double integrator and the loop's poles are those the controller acts on, not the drift's
 * double pole at z = 1 that the clearance bounds. */
int hdd_servo_loop_pivot_free_plant(const struct hdd_servo_pivot_params *p, hdd_dlti **out, hdd_error *err)
{
    const hdd_allocator *al = hdd_error_allocator(err);
    *out = NULL;
    hdd_servo_pivot_params q = *p;
    q.k = q.c = q.r = 0.0;
    int rc = hdd_servo_pivot_params_check(&q, err);
    if (rc) return rc;
    const size_t d = 2 + q.nmodes, n = 2 * d, dr = d - 1, nr = 2 * dr;
    double *buf = hdd_mem_calloc(al, n * n + d * d + 3 * n + d * dr, sizeof(double));
    if (!buf) return hdd_error_set(err, HDD_ENOMEM, NULL, 0, "servo loop: out of memory");
    double *A = buf, *Mf = A + n * n, *B = Mf + d * d, *C = B + n, *m = C + n, *T = m + n;
    if ((rc = hdd_servo_pivot_linear(&q, A, B, C, err))) goto done;
    sp_mass_matrix(&q, Mf);
    const sp_geometry g = sp_geometry_of(&q);
    for (size_t i = 0; i < d; i++) m[i] = g.xc * Mf[i] - Mf[i + d];
    const size_t e = fabs(m[0]) >= fabs(m[1]) ? 0 : 1;
    if (!(fabs(m[e]) > 0)) {
        rc = hdd_error_set(err, HDD_ESINGULAR, NULL, 0, "servo loop: the free regime's drift has no rigid component");
        goto done;
    }
    size_t keep[HDD_SERVO_PIVOT_MAX_MODES + 2];
    for (size_t i = 0, k = 0; i < d; i++)
        if (i != e) keep[k++] = i;
    for (size_t k = 0; k < dr; k++) {
        T[keep[k] + k * d] = 1.0;
        T[e + k * d] = -m[keep[k]] / m[e];
    }
    if ((rc = hdd_dlti_create(nr, 1, 1, 0.0, out, err))) goto done;
    hdd_dlti *s = *out;
    /* A = [[0, I], [A1, A2]]: A1 = A(d.., 0..d), A2 = A(d.., d..) */
    for (size_t k = 0; k < dr; k++) {
        s->A[k + (dr + k) * nr] = 1.0;
        for (size_t i = 0; i < dr; i++) {
            double a1 = 0.0, a2 = 0.0;
            for (size_t j = 0; j < d; j++) {
                a1 += A[d + keep[i] + j * n] * T[j + k * d];
                a2 += A[d + keep[i] + (d + j) * n] * T[j + k * d];
            }
            s->A[dr + i + k * nr] = a1;
            s->A[dr + i + (dr + k) * nr] = a2;
        }
        s->B[dr + k] = B[d + keep[k]];
        double c1 = 0.0, c2 = 0.0;
        for (size_t j = 0; j < d; j++) {
            c1 += C[j] * T[j + k * d];
            c2 += C[d + j] * T[j + k * d];
        }
        s->C[k] = c1;
        s->C[dr + k] = c2;
    }
done:
    hdd_mem_free(al, buf);
    return rc;
}
