/* test_rotordyn_orbits.c: the whirl orbits that the 3D mode pictures are drawn from
 * (hdd_rotordyn_mode_orbits) against each mode's eigenvector: the semi-axes are the singular
 * values of A = [Re U, -Im U; Re V, -Im V] (computed here in closed form), the sampled orbit is
 * the image of a regular polygon under A (its signed area is exactly (n/2) sin(2 pi / n) det A,
 * so its sense is that of det A: forward when positive), its first point is A (1, 0), and the
 * largest orbit has the radius asked for; the direction drawn agrees with the mode's whirl.
 * The rotor: Friswell et al. (2010) example 5.9.1 on anisotropic, damped bearings at 4000 rpm,
 * whose orbits are ellipses of either sense (and whose modes may be mixed). Then the picture:
 * the SVG of a forward mode is drawn in the forward colour only, of a backward mode in the
 * backward colour only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hddyn/rotordyn.h"
#include "support/files.h"
#include "support/rotor_models.h"

#define RPM (M_PI / 30)

static hdd_rd_modes *solve_at(const hdd_rotordyn_model *m, double rpm, size_t nmodes)
{
    hdd_rotordyn_opts o;
    hdd_rotordyn_opts_default(&o);
    o.nmodes = nmodes;
    hdd_rotordyn_plan *p = NULL;
    hdd_rd_modes *md = NULL;
    assert_int_equal(hdd_rotordyn_plan_create(m, &o, &p, NULL), HDD_OK);
    assert_int_equal(hdd_rd_modes_create(nmodes, 4 * m->nnodes, &md, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_solve(p, rpm * RPM, md, NULL), HDD_OK);
    hdd_rotordyn_plan_free(p);
    return md;
}

/* the semi-axes of the orbit of (U, V) scaled by s: singular values of the 2 x 2 matrix A */
static void svd2(double a, double b, double c, double d, double *smax, double *smin, double *det)
{
    double t = a * a + b * b + c * c + d * d, D = a * d - b * c, r = sqrt(fmax(t * t - 4 * D * D, 0));
    *smax = sqrt((t + r) / 2);
    *smin = sqrt(fmax((t - r) / 2, 0));
    *det = D;
}

static void test_orbits_against_eigenvectors(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = friswell_591(1e6, 3e6, 300);
    hdd_rd_modes *md = solve_at(m, 4000, 6);
    assert_int_equal(md->nmodes, 6);
    const size_t nn = m->nnodes, n = 48;
    const double R = 0.05, area_factor = 0.5 * (double)n * sin(2 * M_PI / (double)n);
    hdd_rd_orbits *o = NULL;
    assert_int_equal(hdd_rd_orbits_create(nn, n, &o, NULL), HDD_OK);
    int seen_fwd = 0, seen_bwd = 0, seen_ellipse = 0;
    for (size_t k = 0; k < md->nmodes; k++) {
        assert_int_equal(hdd_rotordyn_mode_orbits(md, k, R, o, NULL), HDD_OK);
        const double *re = md->shape_re + k * md->ndof, *im = md->shape_im + k * md->ndof;
        double amax = 0;
        int nfwd = 0, nbwd = 0;
        for (size_t i = 0; i < nn; i++) {
            double s = o->scale, smax, smin, det;
            svd2(s * re[4 * i], -s * im[4 * i], s * re[4 * i + 1], -s * im[4 * i + 1], &smax, &smin, &det);
            assert_true(fabs(o->major[i] - smax) <= 1e-12 * R);
            assert_true(fabs(o->minor[i] - smin) <= 1e-9 * R); /* smin loses digits to cancellation */
            amax = fmax(amax, o->major[i]);
            const double *x = o->x + i * n, *y = o->y + i * n;
            /* the first point is A (1, 0): the node's position at t = 0 */
            assert_true(fabs(x[0] - s * re[4 * i]) <= 1e-15 * R && fabs(y[0] - s * re[4 * i + 1]) <= 1e-15 * R);
            /* signed area of the drawn polygon (shoelace) against the affine image of the regular n-gon */
            double area = 0, rmax = 0, rmin = HUGE_VAL;
            for (size_t j = 0; j < n; j++) {
                size_t q = (j + 1) % n;
                area += 0.5 * (x[j] * y[q] - x[q] * y[j]);
                double r = hypot(x[j], y[j]);
                rmax = fmax(rmax, r);
                rmin = fmin(rmin, r);
            }
            assert_true(fabs(area - area_factor * det) <= 1e-12 * R * R);
            /* every drawn point lies on the ellipse between its axes; one within pi / n of the major axis */
            assert_true(rmax <= o->major[i] * (1 + 1e-12) && rmax >= o->major[i] * cos(M_PI / (double)n) - 1e-15);
            assert_true(rmin >= o->minor[i] * (1 - 1e-9) - 1e-15);
            /* the sense drawn: det A > 0 is counter-clockwise about +z, with the spin */
            if (o->major[i] > 1e-3 * R && fabs(det) > 1e-6 * o->major[i] * o->major[i]) {
                assert_int_equal(o->dir[i], det > 0 ? 1 : -1);
                nfwd += det > 0;
                nbwd += det < 0;
            }
            if (o->minor[i] > 0.05 * o->major[i] && o->minor[i] < 0.95 * o->major[i]) seen_ellipse = 1;
        }
        assert_true(fabs(amax - R) <= 1e-14 * R);
        /* the mode's whirl is what its nodes do */
        if (md->whirl[k] == HDD_RD_FORWARD) {
            assert_true(nfwd > 0 && nbwd == 0);
            seen_fwd = 1;
        } else if (md->whirl[k] == HDD_RD_BACKWARD) {
            assert_true(nbwd > 0 && nfwd == 0);
            seen_bwd = 1;
        }
    }
    assert_true(seen_fwd && seen_bwd && seen_ellipse);
    /* a mode that does not move: scale 0, nothing drawn off the axis */
    memset(md->shape_re, 0, md->ndof * sizeof(double));
    memset(md->shape_im, 0, md->ndof * sizeof(double));
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 0, R, o, NULL), HDD_OK);
    assert_true(o->scale == 0 && o->x[0] == 0 && o->major[0] == 0);
    /* errors */
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 6, R, o, &err), HDD_EINVAL);
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 0, NAN, o, &err), HDD_EINVAL);
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 0, -1, o, &err), HDD_EINVAL);
    md->shape_im[5] = NAN;
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 0, R, o, &err), HDD_ENUMERIC);
    hdd_rd_orbits *o2 = NULL;
    assert_int_equal(hdd_rd_orbits_create(nn + 1, n, &o2, NULL), HDD_OK);
    assert_int_equal(hdd_rotordyn_mode_orbits(md, 1, R, o2, &err), HDD_EINVAL); /* sizes differ */
    hdd_rd_orbits_free(o2);
    assert_int_equal(hdd_rd_orbits_create(nn, 2, &o2, &err), HDD_EINVAL);
    assert_null(o2);
    hdd_rd_orbits_free(o);
    hdd_rd_modes_free(md);
    hdd_rotordyn_model_free(m);
}

/* isotropic bearings: every orbit a circle, forward or backward as the mode */
static void test_orbits_isotropic_circles(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = friswell_591(1e6, 1e6, 0);
    hdd_rd_modes *md = solve_at(m, 4000, 4);
    hdd_rd_orbits *o = NULL;
    assert_int_equal(hdd_rd_orbits_create(m->nnodes, 36, &o, NULL), HDD_OK);
    for (size_t k = 0; k < md->nmodes; k++) {
        assert_int_equal(hdd_rotordyn_mode_orbits(md, k, 1, o, NULL), HDD_OK);
        assert_true(md->whirl[k] == (k % 2 ? HDD_RD_FORWARD : HDD_RD_BACKWARD)); /* 85.39 B, 87.80 F, ... */
        for (size_t i = 0; i < m->nnodes; i++) {
            if (o->major[i] < 1e-3) continue; /* near a node of the mode */
            assert_true(fabs(o->minor[i] - o->major[i]) <= 1e-9);
            assert_int_equal(o->dir[i], k % 2 ? 1 : -1);
        }
    }
    hdd_rd_orbits_free(o);
    hdd_rd_modes_free(md);
    hdd_rotordyn_model_free(m);
}

/* whether an SVG holds a colour "rgb(R%,G%,B%)" */
static int svg_has_colour(const char *path, const char *rgb)
{
    char *buf = test_slurp_must(path, NULL);
    int found = strstr(buf, rgb) != NULL;
    free(buf);
    return found;
}

static void test_plot_colours_follow_direction(void **state)
{
    (void)state;
    hdd_rotordyn_model *m = friswell_591(1e6, 1e6, 0);
    hdd_rd_modes *md = solve_at(m, 4000, 2); /* mode 1 backward, mode 2 forward */
    char dir[] = "/tmp/hddyn_orbits_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256];
    snprintf(path, sizeof path, "%s/w.svg", dir);
    /* cairo writes colours as percentages: forward (0, 90, 200), backward (213, 40, 30) */
    const char *fwd = "rgb(0%,35.294118%,78.431373%)", *bwd = "rgb(83.529412%,15.686275%,11.764706%)";
    assert_int_equal(hdd_rotordyn_plot_orbits(path, NULL, m, md, 1, NULL), HDD_OK);
    assert_true(svg_has_colour(path, bwd) && !svg_has_colour(path, fwd));
    /* the forward mode alone: swap it into the first place */
    size_t nd = md->ndof;
    memcpy(md->shape_re, md->shape_re + nd, nd * sizeof(double));
    memcpy(md->shape_im, md->shape_im + nd, nd * sizeof(double));
    md->wd[0] = md->wd[1];
    md->whirl[0] = md->whirl[1];
    assert_int_equal(hdd_rotordyn_plot_orbits(path, NULL, m, md, 1, NULL), HDD_OK);
    assert_true(svg_has_colour(path, fwd) && !svg_has_colour(path, bwd));
    /* PNG: written, and errors */
    snprintf(path, sizeof path, "%s/w.png", dir);
    assert_int_equal(hdd_rotordyn_plot_orbits(path, NULL, m, md, 2, NULL), HDD_OK);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    unsigned char sig[8];
    assert_int_equal(fread(sig, 1, 8, f), 8);
    fclose(f);
    assert_memory_equal(sig, "\x89PNG\r\n\x1a\n", 8);
    unlink(path);
    snprintf(path, sizeof path, "%s/w.svg", dir);
    unlink(path);
    hdd_error err;
    hdd_error_clear(&err);
    assert_int_equal(hdd_rotordyn_plot_orbits(path, NULL, m, md, 0, &err), HDD_EINVAL);
    md->shape_re[9] = NAN;
    assert_int_equal(hdd_rotordyn_plot_orbits(path, NULL, m, md, 1, &err), HDD_ENUMERIC);
    assert_int_equal(access(path, F_OK), -1);
    rmdir(dir);
    hdd_rd_modes_free(md);
    hdd_rotordyn_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_orbits_against_eigenvectors),
        cmocka_unit_test(test_orbits_isotropic_circles),
        cmocka_unit_test(test_plot_colours_follow_direction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
