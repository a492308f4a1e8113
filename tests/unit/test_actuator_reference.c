/* test_actuator_reference.c: the R = 0 reference behind eh_amplification and plans made
 * like another.
 *  - The reference (one exact jump over the rows before the steady window, then the window
 *    stepped: reference.c, docs/theory.md 3.6) equals max |E_h| of a separate R = 0 run that
 *    steps every row, within 1e-10 * max(1, max |E_h|): both are exact up to roundoff. E_h
 *    (2.35) is a difference of terms of the order of the runout amplitude, 1 in these units
 *    (and of the seek S), so roundoff is measured against that scale, not against max |E_h|
 *    itself, which can be a small difference. The jump's exponential over ~6 revolutions is
 *    the block Pade exponential with ~8 squarings, whose rounding is of order
 *    eps ||A T|| 2^s ~ 1.4e-11 (docs/theory.md 3.7); its last digits depend on the BLAS's
 *    summation order. Observed |difference| / max(1, max |E_h|) at most 5e-14 (reference
 *    BLAS), 6.2e-12 (OpenBLAS 0.3.21 and BLIS 0.9, both "phase 30 deg, gains"); the stepped
 *    runs agree with each other to 4e-13 across the three. Cases: the base design, light
 *    damping (slow transient), a seek every 3 revolutions (jump to the first seek), a start
 *    state, a runout phase, dt = 1e-2 (several sub-steps per output step); a start off a seek
 *    boundary and a steady window covering the whole run take every step (the reference's own
 *    loop against act_run_exact), so they must agree bit for bit.
 *  - hdd_actuator_plan_create_like gives the plan of hdd_actuator_plan_create bit for bit
 *    (summary and history), whatever differs between the two parameter sets: R, zeta, the
 *    servo gains, dt, the phase, the method, the contact model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hddyn/actuator.h"

typedef struct variant {
    const char *name;
    double R, zeta, Omega2, seek, phase, dt, revs, steady;
    int start; /* 0: rest at 0; 1: a state at tau 2; 2: a state at tau 1 */
} variant;

static void params_of(const variant *v, hdd_actuator_params *p, hdd_actuator_options *o)
{
    hdd_actuator_params_default(p);
    hdd_actuator_options_default(o);
    if (v->zeta > 0) p->nd.zeta = v->zeta, p->nd.eta1 = 2.0 * v->zeta * p->nd.Omega1;
    if (v->Omega2 > 0) p->nd.Omega2 = v->Omega2;
    p->nd.R = v->R;
    assert_int_equal(hdd_actuator_params_derive(p, HDD_ACTUATOR_FROM_NONDIM, NULL), 0);
    p->seek_interval = v->seek;
    p->runout_phase_deg = v->phase;
    if (v->dt > 0) o->dt = v->dt;
    if (v->revs > 0) o->revolutions = v->revs;
    if (v->steady > 0) o->steady_revs = v->steady;
    o->keep_history = 0;
}

static void start_of(const variant *v, hdd_actuator_start *s)
{
    const double z[4] = {0.3, -2.0, 0.1, 1.5};
    s->tau0 = v->start == 1 ? 2.0 : 1.0;
    memcpy(s->z, z, sizeof z);
}

static double run_max_eh(const hdd_actuator_params *p, const hdd_actuator_options *o, const hdd_actuator_start *st,
                         int want_ref)
{
    hdd_error err;
    hdd_error_clear(&err);
    hdd_actuator_plan *pl = NULL;
    hdd_actuator_work *w = NULL;
    int rc = hdd_actuator_plan_create(p, o, &pl, &err);
    if (!rc) rc = hdd_actuator_work_create(pl, &w, &err);
    if (!rc) rc = hdd_actuator_execute(pl, w, st, NULL, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
    const hdd_actuator_summary *s = &hdd_actuator_work_result(w)->summary;
    double v = want_ref ? s->ref_max_abs_Eh : s->max_abs_Eh;
    hdd_actuator_work_free(w);
    hdd_actuator_plan_free(pl);
    return v;
}

static void test_reference_jump(void **state)
{
    (void)state;
    const variant vs[] = {
        {"base", 1e-2, 0, 0, 0, 0, 0, 0, 0, 0},
        {"light damping", 1e-2, 0.02, 0, 0, 0, 0, 0, 0, 0},
        {"seek every 3 rev", 1e-3, 0, 0, 3.0, 0, 0, 0, 0, 0},
        {"start state at tau 2", 5e-3, 0, 0, 0, 0, 0, 0, 0, 1},
        {"phase 30 deg, gains", 1e-2, 0, 25.0, 0, 30.0, 0, 12, 0, 0},
        {"dt 5e-4", 1e-2, 0.1, 0, 0, 0, 5e-4, 0, 0, 0},
        {"start off a seek boundary", 1e-2, 0, 0, 3.0, 0, 0, 0, 0, 2},
        {"window is the whole run", 1e-2, 0, 0, 0, 0, 0, 4, 4, 0},
        {"dt 1e-2 (sub-steps)", 1e-2, 0, 0, 0, 0, 1e-2, 0, 0, 0},
        {"dt 1e-2, off a seek boundary", 1e-2, 0, 0, 3.0, 0, 1e-2, 0, 0, 2},
    };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
        const variant *v = &vs[i];
        hdd_actuator_params p, p0;
        hdd_actuator_options o;
        params_of(v, &p, &o);
        p0 = p;
        p0.nd.R = 0;
        p0.dim.r = 0;
        hdd_actuator_start st, *sp = NULL;
        if (v->start) start_of(v, sp = &st);
        const double ref = run_max_eh(&p, &o, sp, 1);
        hdd_actuator_options o0 = o;
        o0.reference = 0;
        const double stepped = run_max_eh(&p0, &o0, sp, 0);
        const double rel = fabs(ref - stepped) / fmax(1.0, stepped);
        printf("%-28s reference %.17g, every step %.17g, difference / max(1, |E_h|) %.2e\n", v->name, ref, stepped,
               rel);
        assert_true(isfinite(ref) && ref > 0);
        if (v->start == 2 || v->steady >= (v->revs > 0 ? v->revs : 10))
            assert_true(ref == stepped); /* no jump: the same steps */
        else
            assert_true(rel <= 1e-10);
    }
}

static void run_into(const hdd_actuator_params *p, const hdd_actuator_options *o, const hdd_actuator_plan *like,
                     hdd_actuator_plan **pl, hdd_actuator_work **w)
{
    hdd_error err;
    hdd_error_clear(&err);
    int rc = like ? hdd_actuator_plan_create_like(p, o, like, pl, &err) : hdd_actuator_plan_create(p, o, pl, &err);
    if (!rc) rc = hdd_actuator_work_create(*pl, w, &err);
    if (!rc) rc = hdd_actuator_execute(*pl, *w, NULL, NULL, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    assert_int_equal(rc, 0);
}

static void test_create_like(void **state)
{
    (void)state;
    typedef struct change {
        const char *name;
        variant v;
        hdd_actuator_method m;
        int hertz;
    } change;
    const variant base = {"base", 1e-2, 0, 0, 0, 0, 0, 4, 2, 0};
    const change cs[] = {
        {"R", {"", 3e-2, 0, 0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"zeta", {"", 1e-2, 0.05, 0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"Omega2", {"", 1e-2, 0, 30.0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"dt", {"", 1e-2, 0, 0, 0, 0, 5e-4, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"phase", {"", 1e-2, 0, 0, 0, 45.0, 0, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"seeks", {"", 1e-2, 0, 0, 1.0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_EXACT, 0},
        {"thesis method", {"", 1e-2, 0, 0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_THESIS, 0},
        {"cvode method", {"", 1e-2, 0, 0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_CVODE, 0},
        {"hertz contact", {"", 1e-2, 0, 0, 0, 0, 0, 4, 2, 0}, HDD_ACTUATOR_CVODE, 1},
    };
    for (int dir = 0; dir < 2; dir++)
        for (size_t i = 0; i < sizeof cs / sizeof cs[0]; i++) {
            /* dir 0: the changed plan made like the base; dir 1: the base made like the changed */
            hdd_actuator_params pa, pb;
            hdd_actuator_options oa, ob;
            params_of(&base, &pa, &oa);
            params_of(&cs[i].v, &pb, &ob);
            ob.method = cs[i].m;
            if (cs[i].hertz) {
                pb.contact = HDD_ACTUATOR_CONTACT_HERTZ;
                pb.dim.kh = pb.dim.k / sqrt(pb.dim.r);
                assert_int_equal(hdd_actuator_params_derive(&pb, HDD_ACTUATOR_FROM_DIM, NULL), 0);
            }
            oa.keep_history = ob.keep_history = 1;
            const hdd_actuator_params *p1 = dir ? &pb : &pa, *p2 = dir ? &pa : &pb;
            const hdd_actuator_options *o1 = dir ? &ob : &oa, *o2 = dir ? &oa : &ob;
            hdd_actuator_plan *l = NULL, *x = NULL, *y = NULL;
            hdd_actuator_work *wl = NULL, *wx = NULL, *wy = NULL;
            run_into(p1, o1, NULL, &l, &wl);
            run_into(p2, o2, l, &x, &wx);
            run_into(p2, o2, NULL, &y, &wy);
            const hdd_actuator_result *rx = hdd_actuator_work_result(wx), *ry = hdd_actuator_work_result(wy);
            printf("like, %s (%s): max |E_h| %.17g, eh_amplification %.17g\n", cs[i].name, dir ? "reversed" : "forward",
                   rx->summary.max_abs_Eh, rx->summary.eh_amplification);
            assert_memory_equal(&rx->summary, &ry->summary, sizeof rx->summary);
            assert_int_equal(rx->nhistory, ry->nhistory);
            assert_memory_equal(rx->history, ry->history, rx->nhistory * HDD_ACTUATOR_HIST_COLS * sizeof(double));
            assert_memory_equal(rx->z_final, ry->z_final, sizeof rx->z_final);
            hdd_actuator_work_free(wl);
            hdd_actuator_work_free(wx);
            hdd_actuator_work_free(wy);
            hdd_actuator_plan_free(l);
            hdd_actuator_plan_free(x);
            hdd_actuator_plan_free(y);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_reference_jump), cmocka_unit_test(test_create_like)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
