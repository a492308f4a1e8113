/* test_key_bind.c: keys bound to struct members (io.h hdd_key_bind): the key table's defaults
 * become the C defaults, a scenario fills the struct in one call, a binding that does not fit
 * its table is refused naming it; and every binding table of the library fits its key table and
 * gives the C defaults the documentation states. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

/* the headers over fe.h before those that include <complex.h> (its I) */
#include "hddyn/actuator.h"
#include "hddyn/io.h"
#include "hddyn/servo_pivot.h"
#include "hddyn/servo.h"
#include "hddyn/update.h"
#include "actuator/internal.h"
#include "servo/pivot_internal.h"
#include "update/update_internal.h"

#include "hddyn/ema.h"
#include "hddyn/rotordyn.h"
#include "ema/ema_internal.h"
#include "rotordyn/internal.h"

typedef enum colour { RED, GREEN, BLUE } colour;

typedef struct opts {
    double stiffness, damping;
    size_t steps;
    int method;
    colour c;
    int history;
    double untouched;
} opts;

static const hdd_key_spec specs[] = {
    {"bearing", "k", HDD_KEY_REAL, "N/m", "28.1e6", 0, HUGE_VAL, HDD_KEY_MIN_OPEN, NULL, NULL, "stiffness", 0, 0},
    {"bearing", "c", HDD_KEY_REAL, "N s/m", NULL, 0, HUGE_VAL, 0, NULL, NULL, "damping (optional)", 0, 0},
    {"solver", "steps", HDD_KEY_INT, "1", "10", 1, 1000, 0, NULL, NULL, "steps", 0, 0},
    {"solver", "method", HDD_KEY_ENUM, "", "thesis", 0, 0, 0, "exact|thesis|rkgill", NULL, "method", 0, 0},
    {"plot", "colour", HDD_KEY_ENUM, "", "blue", 0, 0, 0, "red|green|blue", NULL, "colour", 0, 0},
    {"output", "history", HDD_KEY_BOOL, "", "yes", 0, 0, 0, NULL, NULL, "write history", 0, 0},
    {"output", "title", HDD_KEY_TEXT, "", "x", 0, 0, 0, NULL, NULL, "a title", 0, 0},
    {"solver", "shift", HDD_KEY_INT, "1", "0", -5, 5, 0, NULL, NULL, "signed integer", 0, 0},
    {"solver", "wide", HDD_KEY_INT, "1", "0", 0, 1e12, 0, NULL, NULL, "wider than int", 0, 0},
};
#define NSPECS (sizeof specs / sizeof specs[0])
/* a table with a bug: its default lies outside its own range */
static const hdd_key_spec bad_specs[] = {
    {"solver", "bad", HDD_KEY_REAL, "1", "2", 0, 1, 0, NULL, NULL, "a default out of its range", 0, 0},
};

static const hdd_key_bind binds[] = {
    HDD_KEY_BIND(opts, stiffness, HDD_FIELD_DOUBLE, "bearing", "k"),
    HDD_KEY_BIND(opts, damping, HDD_FIELD_DOUBLE, "bearing", "c"),
    HDD_KEY_BIND(opts, steps, HDD_FIELD_SIZE, "solver", "steps"),
    HDD_KEY_BIND(opts, method, HDD_FIELD_INT, "solver", "method"),
    HDD_KEY_BIND(opts, c, HDD_FIELD_INT, "plot", "colour"),
    HDD_KEY_BIND(opts, history, HDD_FIELD_INT, "output", "history"),
};
#define NBINDS (sizeof binds / sizeof binds[0])

static void fill(opts *o)
{
    memset(o, 0, sizeof *o);
    o->damping = -7.0;
    o->untouched = 42.0;
}

static void test_defaults(void **state)
{
    (void)state;
    assert_int_equal(hdd_key_bind_check(specs, NSPECS, binds, NBINDS, NULL), HDD_OK);
    opts o;
    fill(&o);
    hdd_key_defaults(specs, NSPECS, binds, NBINDS, &o);
    assert_true(o.stiffness == 28.1e6);
    assert_true(o.damping == -7.0); /* no default: left as it was */
    assert_int_equal(o.steps, 10);
    assert_int_equal(o.method, 1); /* thesis: the second word */
    assert_int_equal(o.c, BLUE);
    assert_int_equal(o.history, 1);
    assert_true(o.untouched == 42.0);
}

static void test_scenario(void **state)
{
    (void)state;
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(specs, NSPECS, &sc, NULL), HDD_OK);
    assert_int_equal(hdd_scenario_load_string(sc, "t.ini",
                                              "[bearing]\nk = 1.5e7\n[solver]\nsteps = 250\nmethod = rkgill\n"
                                              "[plot]\ncolour = red\n[output]\nhistory = off\n",
                                              NULL),
                     HDD_OK);
    opts o;
    fill(&o);
    assert_int_equal(hdd_scenario_bind(sc, binds, NBINDS, &o, NULL), HDD_OK);
    assert_true(o.stiffness == 1.5e7);
    assert_true(o.damping == -7.0); /* optional, not given */
    assert_int_equal(o.steps, 250);
    assert_int_equal(o.method, 2);
    assert_int_equal(o.c, RED);
    assert_int_equal(o.history, 0);
    assert_true(o.untouched == 42.0);
    assert_int_equal(hdd_scenario_set(sc, "bearing.c=3.25", NULL), HDD_OK);
    assert_int_equal(hdd_scenario_bind(sc, binds, NBINDS, &o, NULL), HDD_OK);
    assert_true(o.damping == 3.25);
    hdd_scenario_free(sc);
}

/* Each kind of misfit is refused, naming the binding and why; the defaults skip it (the member
 * keeps its value) and the scenario refuses it. */
static void expect_misfit(const hdd_key_bind *b, const char *why)
{
    hdd_error err;
    hdd_error_init(&err, NULL);
    assert_int_equal(hdd_key_bind_check(specs, NSPECS, b, 1, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, b->key));
    if (!strstr(err.msg, why)) fail_msg("'%s' does not say '%s'", err.msg, why);
    opts o;
    fill(&o);
    opts before = o;
    hdd_key_defaults(specs, NSPECS, b, 1, &o);
    assert_memory_equal(&o, &before, sizeof o);
    hdd_scenario *sc = NULL;
    assert_int_equal(hdd_scenario_create(specs, NSPECS, &sc, NULL), HDD_OK);
    hdd_error_init(&err, NULL);
    assert_int_equal(hdd_scenario_bind(sc, b, 1, &o, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, b->key));
    assert_memory_equal(&o, &before, sizeof o);
    hdd_scenario_free(sc);
}

static void test_misfits(void **state)
{
    (void)state;
    static const struct {
        hdd_key_bind b;
        const char *why;
    } misfits[] = {
        {HDD_KEY_BIND(opts, stiffness, HDD_FIELD_DOUBLE, "bearing", "kk"), "not in the table"},
        {HDD_KEY_BIND(opts, stiffness, HDD_FIELD_DOUBLE, "solver", "method"), "REAL or INT"},
        {HDD_KEY_BIND(opts, stiffness, HDD_FIELD_INT, "solver", "steps"), "not an int"},
        {HDD_KEY_BIND(opts, method, HDD_FIELD_DOUBLE, "bearing", "k"), "not a double"},
        {HDD_KEY_BIND(opts, steps, HDD_FIELD_SIZE, "bearing", "k"), "INT key"},
        {HDD_KEY_BIND(opts, steps, HDD_FIELD_SIZE, "solver", "shift"), ">= 0"},
        {HDD_KEY_BIND(opts, method, HDD_FIELD_INT, "solver", "wide"), "exceeds int"},
        {HDD_KEY_BIND(opts, method, HDD_FIELD_INT, "output", "title"), "INT, BOOL or ENUM"},
        {HDD_KEY_BIND(opts, method, HDD_FIELD_SIZE, "solver", "steps"), "not a size_t"},
    };
    for (size_t i = 0; i < sizeof misfits / sizeof misfits[0]; i++)
        expect_misfit(&misfits[i].b, misfits[i].why);
    /* two bindings of one member */
    static const hdd_key_bind twice[] = {HDD_KEY_BIND(opts, steps, HDD_FIELD_SIZE, "solver", "steps"),
                                         HDD_KEY_BIND(opts, steps, HDD_FIELD_SIZE, "solver", "steps")};
    hdd_error err;
    hdd_error_init(&err, NULL);
    assert_int_equal(hdd_key_bind_check(specs, NSPECS, twice, 2, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, "binding 2 (solver.steps)"));
    /* a default out of its own range: the check names it; hdd_key_defaults skips it */
    static const hdd_key_bind bad_default = HDD_KEY_BIND(opts, stiffness, HDD_FIELD_DOUBLE, "solver", "bad");
    hdd_error_init(&err, NULL);
    assert_int_equal(hdd_key_bind_check(bad_specs, 1, &bad_default, 1, &err), HDD_EINVAL);
    assert_non_null(strstr(err.msg, "solver.bad"));
    assert_non_null(strstr(err.msg, "out of range"));
    opts o;
    fill(&o);
    hdd_key_defaults(bad_specs, 1, &bad_default, 1, &o);
    assert_true(o.stiffness == 0.0);
}

/* Every binding table of the library fits its key table. */
static void test_library_tables(void **state)
{
    (void)state;
    const struct {
        const char *name;
        const hdd_key_spec *specs;
        size_t nspecs;
        const hdd_key_bind *b;
        size_t nb;
    } t[] = {
        {"actuator", hdd_actuator_key_table, hdd_actuator_nkeys, act_option_binds, act_noption_binds},
        {"identify", hdd_identify_keys, hdd_identify_nkeys, ema_option_binds, ema_noption_binds},
        {"rotor", hdd_rotordyn_keys, hdd_rotordyn_nkeys, rd_opts_binds, rd_nopts_binds},
        {"update", hdd_update_keys, hdd_update_nkeys, update_option_binds, update_noption_binds},
        {"pivot rigid", sp_keys, sp_nkeys, sp_rigid_binds, sp_nrigid_binds},
        {"pivot bearing", sp_keys, sp_nkeys, sp_bearing_binds, sp_nbearing_binds},
        {"pivot options", sp_keys, sp_nkeys, sp_option_binds, sp_noption_binds},
        /* the servo's table holds the [pivot] keys as well */
        {"servo: pivot rigid", hdd_servo_keys, hdd_servo_nkeys, sp_rigid_binds, sp_nrigid_binds},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
        hdd_error err;
        hdd_error_init(&err, NULL);
        if (hdd_key_bind_check(t[i].specs, t[i].nspecs, t[i].b, t[i].nb, &err)) fail_msg("%s: %s", t[i].name, err.msg);
    }
}

/* The C defaults are those the headers document (and, being the tables', those of the commands).
 * Exact comparisons: a default string is read by strtod, which rounds correctly, so "1e-3" gives
 * the same double as the literal 1e-3. */
static void test_library_defaults(void **state)
{
    (void)state;
    hdd_actuator_options ao;
    hdd_actuator_options_default(&ao);
    assert_int_equal(ao.method, HDD_ACTUATOR_EXACT);
    assert_true(ao.dt == 1e-3 && ao.revolutions == 10.0 && ao.rtol == 1e-10 && ao.atol == 1e-12);
    assert_true(ao.steady_revs == 4.0 && ao.fundamental_max_amp == 1.05 && ao.settle_tol == 1e-2);
    assert_true(ao.max_growth == 2.0);
    assert_true(ao.max_events == 65536 && ao.max_events_per_step == 64);
    assert_true(ao.keep_history == 1 && ao.reference == 1 && ao.sample_every == 0 && ao.sample_offset == 0);

    hdd_ema_options eo;
    hdd_ema_options_default(&eo);
    assert_true(eo.order_min == 4 && eo.order_max == 40 && eo.order_step == 1);
    assert_true(eo.fmin_hz == 0 && eo.fmax_hz == HUGE_VAL);
    assert_true(eo.tol_freq == 0.01 && eo.tol_damp == 0.05 && eo.tol_vec == 0.02 && eo.max_damping == 0.3);
    assert_true(eo.cluster_tol == 0.003 && eo.min_fraction == 0.3);
    assert_true(eo.real_modes == 0 && eo.residuals == 1 && eo.line_weighting == 0);

    hdd_rotordyn_opts ro;
    hdd_rotordyn_opts_default(&ro);
    assert_int_equal(ro.nmodes, 6);
    assert_true(ro.wd_tol == 1e-7 && ro.zeta_max == 0.999 && ro.track_mac == 0.1 && ro.track_ratio == 2);
    assert_true(ro.track_resolved == 0.99 && ro.arpack_zeta == 0.5);
    assert_true(ro.track_refine == 8 && ro.solver == HDD_RD_SOLVER_AUTO);

    hdd_update_options uo;
    hdd_update_options_default(&uo);
    assert_int_equal(uo.method, HDD_UPDATE_LM);
    assert_true(uo.mac_weight == 0.1 && uo.min_mac == 0.5 && uo.regularisation == 0);
    assert_int_equal(uo.max_iter, 100);
    assert_true(uo.xtol == 1e-10 && uo.ftol == 1e-10 && uo.fd_step == 1e-5);
    assert_int_equal(uo.fe_modes, 0);

    hdd_servo_pivot_params pp;
    hdd_servo_pivot_params_default(&pp);
    assert_true(pp.M == 0.5 && pp.J == 1e-3 && pp.l1 == 0.1 && pp.l2 == 0.005 && pp.l3 == 0.09);
    assert_true(pp.k == 28.1e6 && pp.c == 370.0 && pp.r == 0.0);
    assert_int_equal(pp.nmodes, 0);
    hdd_servo_pivot_options po;
    hdd_servo_pivot_options_default(&po);
    assert_true(po.rho_h == 0.5);
    assert_int_equal(po.max_events_per_step, 256);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),       cmocka_unit_test(test_scenario),         cmocka_unit_test(test_misfits),
        cmocka_unit_test(test_library_tables), cmocka_unit_test(test_library_defaults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
