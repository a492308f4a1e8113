/* keys.c: the scenario key table of `hddyn actuator` and its binding to parameters and
 * options. Alternative forms of one parameter (k | Omega1, c | zeta | eta1, r | R,
 * K1 | Omega2, K2 | eta2) share a group: the form given wins (io.h). Nondimensional forms
 * are converted with the thesis's definitions (2.12)-(2.25), w from rpm, zeta = c/(2 sqrt(kM)). */
#include <math.h>
#include <string.h>

#include "internal.h"

#define INF HUGE_VAL
#define OPEN HDD_KEY_MIN_OPEN

const hdd_key_spec hdd_actuator_key_table[] = {
    {"actuator", "M", HDD_KEY_REAL, "kg", "0.5", 0, INF, OPEN, NULL, NULL, "arm mass (Table 2.1)", 0.001, 2},
    {"actuator", "J", HDD_KEY_REAL, "kg m^2", "1e-3", 0, INF, OPEN, NULL, NULL,
     "arm moment of inertia about its centre of mass", 1e-07, 0.01},
    {"actuator", "l1", HDD_KEY_REAL, "m", "0.1", 0, INF, OPEN, NULL, NULL, "centre of mass to head", 0.01, 0.3},
    {"actuator", "l2", HDD_KEY_REAL, "m", "0.005", 0, INF, 0, NULL, NULL, "centre of mass to pivot bearing", 0, 0.05},
    {"actuator", "l3", HDD_KEY_REAL, "m", "0.09", 0, INF, 0, NULL, NULL, "centre of mass to servo (VCM) force", 0, 0.2},
    {"actuator", "l", HDD_KEY_REAL, "m", NULL, 0, INF, OPEN, NULL, NULL,
     "reference length for z3 = l theta / a and alpha = J/(M l^2); default l1", 0.01, 0.3},
    {"bearing", "contact", HDD_KEY_ENUM, "", "linear", 0, 0, 0, "linear|hertz", NULL,
     "contact law: linear spring-damper (thesis 2.5) or hertz (kh pen^1.5 + c pen')", 0, 0},
    {"bearing", "k", HDD_KEY_REAL, "N/m", "28.1e6", 0, INF, 0, NULL, "stiffness", "bearing contact stiffness", 10000,
     1e+10},
    {"bearing", "Omega1", HDD_KEY_REAL, "1", NULL, 0, INF, 0, NULL, "stiffness",
     "nondimensional bearing stiffness sqrt(4 pi^2 k/(M w^2)) (2.14)", 0, 0},
    {"bearing", "kh", HDD_KEY_REAL, "N/m^1.5", NULL, 0, INF, OPEN, NULL, NULL,
     "Hertz contact coefficient (contact = hertz only)", 1e+06, 1e+14},
    {"bearing", "c", HDD_KEY_REAL, "N s/m", "370", 0, INF, 0, NULL, "damping", "bearing damping in contact", 0, 100000},
    {"bearing", "zeta", HDD_KEY_REAL, "1", NULL, 0, INF, 0, NULL, "damping", "damping ratio c/(2 sqrt(k M))", 0, 2},
    {"bearing", "eta1", HDD_KEY_REAL, "1", NULL, 0, INF, 0, NULL, "damping", "2 pi c/(M w) (2.20)", 0, 0},
    {"bearing", "R", HDD_KEY_REAL, "1", "1e-2", 0, INF, 0, NULL, "clearance", "radial clearance / runout, r/a (2.22)",
     0, 100},
    {"bearing", "r", HDD_KEY_REAL, "m", NULL, 0, INF, 0, NULL, "clearance", "radial clearance", 0, 0.0001},
    {"servo", "K1", HDD_KEY_REAL, "N/m", "177e3", 0, INF, 0, NULL, "K1", "servo position gain", 0, 1e+08},
    {"servo", "Omega2", HDD_KEY_REAL, "1", NULL, 0, INF, 0, NULL, "K1", "sqrt(4 pi^2 K1/(M w^2)) (2.17)", 0, 0},
    {"servo", "K2", HDD_KEY_REAL, "N s/m", "141", 0, INF, 0, NULL, "K2", "servo velocity gain", 0, 100000},
    {"servo", "eta2", HDD_KEY_REAL, "1", NULL, 0, INF, 0, NULL, "K2", "2 pi K2/(M w) (2.23)", 0, 0},
    {"track", "rpm", HDD_KEY_REAL, "rpm", "3000", 0, INF, OPEN, NULL, NULL, "disk speed (runout frequency)", 500,
     30000},
    {"track", "a", HDD_KEY_REAL, "m", "1e-6", 0, INF, OPEN, NULL, NULL,
     "runout amplitude (sets the length scale; not given in the thesis)", 1e-08, 0.0001},
    {"track", "step", HDD_KEY_REAL, "a", "10", -1e6, 1e6, 0, NULL, NULL, "seek step in units of a (Appendix I: 10)",
     -10000, 10000},
    {"track", "seek_interval", HDD_KEY_REAL, "rev", "0", 0, INF, 0, NULL, NULL,
     "revolutions between successive seeks (same direction); 0 = one seek at tau = 0", 0, 0},
    {"track", "runout_phase_deg", HDD_KEY_REAL, "deg", "0", -INF, INF, 0, NULL, NULL,
     "phase phi of the runout a sin(w t + phi)", 0, 0},
    {"solver", "method", HDD_KEY_ENUM, "", "exact", 0, 0, 0, "exact|thesis|rkgill|cvode", NULL,
     "integrator (hertz contact needs cvode)", 0, 0},
    {"solver", "dt", HDD_KEY_REAL, "rev", "1e-3", 0, 1, OPEN, NULL, NULL,
     "output step (and fixed step of thesis/rkgill); 1/dt must be an integer", 0, 0},
    {"solver", "revolutions", HDD_KEY_REAL, "rev", "10", 0, 1e6, OPEN, NULL, NULL,
     "run length (a whole number of output steps)", 0, 0},
    {"solver", "rtol", HDD_KEY_REAL, "1", "1e-10", 0, 1, OPEN, NULL, NULL, "cvode relative tolerance", 0, 0},
    {"solver", "atol", HDD_KEY_REAL, "a", "1e-12", 0, 1, OPEN, NULL, NULL, "cvode absolute tolerance", 0, 0},
    {"solver", "max_events_per_step", HDD_KEY_INT, "1", "64", 1, 1e6, 0, NULL, NULL,
     "chattering bound: more contact transitions in one output step fail the run", 0, 0},
    {"metrics", "steady_revs", HDD_KEY_REAL, "rev", "4", 0, INF, OPEN, NULL, NULL,
     "steady window = the last steady_revs revolutions; longer than solver.revolutions is refused", 0, 0},
    {"metrics", "fundamental_max_amp", HDD_KEY_REAL, "1", "1.05", 0, INF, OPEN, NULL, NULL,
     "eh_amplification <= this (and separation) = fundamental impact vibration", 0, 0},
    {"metrics", "max_growth", HDD_KEY_REAL, "1", "2", 1, INF, OPEN, NULL, NULL,
     "instability test: the run fails (exit 1) when the peak of |Y_p|, |E_h| rises in each of the last revolutions "
     "(at least 2) by more than this factor in all",
     0, 0},
    {"metrics", "settle_tol", HDD_KEY_REAL, "a", "1e-2", 0, INF, OPEN, NULL, NULL,
     "settled once |E_h(tau) - E_h(tau-1)| <= settle_tol for good", 0, 0},
    {"output", "history", HDD_KEY_BOOL, "", "true", 0, 0, 0, NULL, NULL, "write history.csv", 0, 0},
    {"output", "max_events", HDD_KEY_INT, "1", "65536", 0, 1e7, 0, NULL, NULL,
     "contact transitions written to events.csv; later ones are counted, not written (said on stderr)", 0, 0},
    {"output", "plots", HDD_KEY_BOOL, "", "true", 0, 0, 0, NULL, NULL, "write Yp.png and Eh.png", 0, 0},
};

const size_t hdd_actuator_nkeys = sizeof hdd_actuator_key_table / sizeof hdd_actuator_key_table[0];

/* method's words are in the order of hdd_actuator_method */
#define SOLVER(member, field) HDD_KEY_BIND(hdd_actuator_options, member, field, "solver", #member)
#define METRIC(member) HDD_KEY_BIND(hdd_actuator_options, member, HDD_FIELD_DOUBLE, "metrics", #member)
const hdd_key_bind act_option_binds[] = {
    SOLVER(method, HDD_FIELD_INT),
    SOLVER(dt, HDD_FIELD_DOUBLE),
    SOLVER(revolutions, HDD_FIELD_DOUBLE),
    SOLVER(rtol, HDD_FIELD_DOUBLE),
    SOLVER(atol, HDD_FIELD_DOUBLE),
    SOLVER(max_events_per_step, HDD_FIELD_SIZE),
    HDD_KEY_BIND(hdd_actuator_options, max_events, HDD_FIELD_SIZE, "output", "max_events"),
    METRIC(steady_revs),
    METRIC(fundamental_max_amp),
    METRIC(settle_tol),
    METRIC(max_growth),
};
const size_t act_noption_binds = sizeof act_option_binds / sizeof act_option_binds[0];

const hdd_key_spec *hdd_actuator_keys(size_t *n)
{
    if (n) *n = hdd_actuator_nkeys;
    return hdd_actuator_key_table;
}

static int given(const hdd_scenario *sc, const char *sec, const char *key)
{
    return hdd_scenario_source(sc, sec, key) != HDD_SRC_NONE;
}

/* Given in a file or by --set (not a default). */
static int given_by_user(const hdd_scenario *sc, const char *sec, const char *key)
{
    hdd_key_source src = hdd_scenario_source(sc, sec, key);
    return src == HDD_SRC_FILE || src == HDD_SRC_SET;
}

/* Whole number of steps: |x/dt - round(x/dt)| small. */
static int whole_steps(double x, double dt)
{
    double q = x / dt;
    return fabs(q - nearbyint(q)) <= 1e-9 * fmax(1.0, fabs(q));
}

int hdd_actuator_params_from_scenario(const hdd_scenario *sc, hdd_actuator_params *p, hdd_actuator_options *o,
                                      int *out_history, hdd_error *err)
{
    hdd_actuator_params_default(p);
    hdd_actuator_options_default(o);
    hdd_actuator_dim *d = &p->dim;
    d->M = hdd_scenario_real(sc, "actuator", "M");
    d->J = hdd_scenario_real(sc, "actuator", "J");
    d->l1 = hdd_scenario_real(sc, "actuator", "l1");
    d->l2 = hdd_scenario_real(sc, "actuator", "l2");
    d->l3 = hdd_scenario_real(sc, "actuator", "l3");
    d->l = given(sc, "actuator", "l") ? hdd_scenario_real(sc, "actuator", "l") : d->l1;
    d->rpm = hdd_scenario_real(sc, "track", "rpm");
    d->a = hdd_scenario_real(sc, "track", "a");
    if (fabs(d->l2 - d->l3) <= 1e-12 * d->l)
        return hdd_scenario_fail(sc, "actuator", "l3", err,
                                 "l3 = l2 makes the model degenerate (the bearing "
                                 "carries no load in equilibrium)");
    const char *contact = hdd_scenario_text(sc, "bearing", "contact");
    p->contact = (contact && strcmp(contact, "hertz") == 0) ? HDD_ACTUATOR_CONTACT_HERTZ : HDD_ACTUATOR_CONTACT_LINEAR;
    const double w = HDD_TWO_PI * d->rpm / 60.0;
    const double g = HDD_TWO_PI * HDD_TWO_PI / (d->M * w * w), e = HDD_TWO_PI / (d->M * w);
    if (given(sc, "bearing", "Omega1")) {
        double W = hdd_scenario_real(sc, "bearing", "Omega1");
        d->k = W * W / g;
    } else {
        d->k = hdd_scenario_real(sc, "bearing", "k");
    }
    if (given(sc, "bearing", "zeta")) {
        if (!(d->k > 0))
            return hdd_scenario_fail(sc, "bearing", "zeta", err, "zeta needs a positive stiffness (k or Omega1)");
        d->c = 2.0 * hdd_scenario_real(sc, "bearing", "zeta") * sqrt(d->k * d->M);
    } else if (given(sc, "bearing", "eta1")) {
        d->c = hdd_scenario_real(sc, "bearing", "eta1") / e;
    } else {
        d->c = hdd_scenario_real(sc, "bearing", "c");
    }
    d->r = given(sc, "bearing", "r") ? hdd_scenario_real(sc, "bearing", "r")
                                     : hdd_scenario_real(sc, "bearing", "R") * d->a;
    if (given(sc, "servo", "Omega2")) {
        double W = hdd_scenario_real(sc, "servo", "Omega2");
        d->K1 = W * W / g;
    } else {
        d->K1 = hdd_scenario_real(sc, "servo", "K1");
    }
    d->K2 =
        given(sc, "servo", "eta2") ? hdd_scenario_real(sc, "servo", "eta2") / e : hdd_scenario_real(sc, "servo", "K2");
    d->kh = given(sc, "bearing", "kh") ? hdd_scenario_real(sc, "bearing", "kh") : 0.0;
    if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ && !(d->kh > 0))
        return hdd_scenario_fail(sc, "bearing", "contact", err, "contact = hertz needs bearing.kh (N/m^1.5)");
    p->step = hdd_scenario_real(sc, "track", "step");
    p->seek_interval = hdd_scenario_real(sc, "track", "seek_interval");
    p->runout_phase_deg = hdd_scenario_real(sc, "track", "runout_phase_deg");
    hdd_error e2;
    hdd_error_init(&e2, hdd_error_allocator(err));
    if (hdd_actuator_params_derive(p, HDD_ACTUATOR_FROM_DIM, &e2))
        return hdd_error_set(err, HDD_EPARSE, NULL, 0, "%s", e2.msg);

    int rc = hdd_scenario_bind(sc, act_option_binds, act_noption_binds, o, err);
    if (rc) return rc;
    if (!whole_steps(1.0, o->dt))
        return hdd_scenario_fail(sc, "solver", "dt", err, "1/dt = %.10g is not a whole number of steps per revolution",
                                 1.0 / o->dt);
    if (!whole_steps(o->revolutions, o->dt))
        return hdd_scenario_fail(sc, "solver", "revolutions", err, "%g revolutions is not a whole number of steps",
                                 o->revolutions);
    if (o->revolutions / o->dt > 1e9)
        return hdd_scenario_fail(sc, "solver", "revolutions", err, "more than 1e9 output steps");
    /* the steady window must lie inside the run: a longer one would take in the seek transient
     * and call it steady. Named at the key the user gave (steady_revs, or the run length when
     * the window is the default) */
    if (o->steady_revs > o->revolutions * (1 + 1e-12)) {
        if (given_by_user(sc, "metrics", "steady_revs"))
            return hdd_scenario_fail(sc, "metrics", "steady_revs", err,
                                     "the steady window of %g revolutions is longer than the run (solver.revolutions "
                                     "= %g): it would take in the seek transient; use at most %g",
                                     o->steady_revs, o->revolutions, o->revolutions);
        return hdd_scenario_fail(sc, "solver", "revolutions", err,
                                 "a run of %g revolutions is shorter than the steady window (metrics.steady_revs = %g, "
                                 "its default): run longer, or set metrics.steady_revs <= %g",
                                 o->revolutions, o->steady_revs, o->revolutions);
    }
    if (p->seek_interval > 0 && !whole_steps(p->seek_interval, o->dt))
        return hdd_scenario_fail(sc, "track", "seek_interval", err, "%g revolutions is not a whole number of steps",
                                 p->seek_interval);
    if (p->contact == HDD_ACTUATOR_CONTACT_HERTZ && o->method != HDD_ACTUATOR_CVODE)
        return hdd_scenario_fail(sc, "bearing", "contact", err,
                                 "hertz contact is nonlinear: only solver.method = cvode integrates it");
    if (out_history) *out_history = hdd_scenario_bool(sc, "output", "history") == 1;
    o->keep_history = 1;
    return HDD_OK;
}
