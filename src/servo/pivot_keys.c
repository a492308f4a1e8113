/* pivot_keys.c: the binding of the servo's [pivot] keys (HDD_SERVO_PIVOT_KEY_SPECS, servo_pivot.h;
 * docs/servo.md, `hddyn help servo`) to hdd_servo_pivot_kind. Errors name the key's file and
 * line; an FE directory that cannot be imported names the key that gave it and the FE file. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "pivot_internal.h"

const hdd_key_spec sp_keys[] = {HDD_SERVO_PIVOT_KEY_SPECS};
const size_t sp_nkeys = sizeof sp_keys / sizeof sp_keys[0];

#define PARAM(member) HDD_KEY_BIND(hdd_servo_pivot_params, member, HDD_FIELD_DOUBLE, "pivot", #member)
const hdd_key_bind sp_rigid_binds[] = {PARAM(M), PARAM(J), PARAM(l1), PARAM(l2), PARAM(l3)};
const size_t sp_nrigid_binds = sizeof sp_rigid_binds / sizeof sp_rigid_binds[0];
const hdd_key_bind sp_bearing_binds[] = {PARAM(k), PARAM(c), PARAM(r)};
const size_t sp_nbearing_binds = sizeof sp_bearing_binds / sizeof sp_bearing_binds[0];
const hdd_key_bind sp_option_binds[] = {
    HDD_KEY_BIND(hdd_servo_pivot_options, rho_h, HDD_FIELD_DOUBLE, "pivot", "rho_h"),
    HDD_KEY_BIND(hdd_servo_pivot_options, max_events_per_step, HDD_FIELD_SIZE, "pivot", "max_events_per_step"),
};
const size_t sp_noption_binds = sizeof sp_option_binds / sizeof sp_option_binds[0];

static int given(const hdd_scenario *sc, const char *key)
{
    const hdd_key_source s = hdd_scenario_source(sc, "pivot", key);
    return s == HDD_SRC_FILE || s == HDD_SRC_SET;
}

int hdd_servo_pivot_from_scenario(const hdd_scenario *sc, hdd_servo_pivot_kind *kind, hdd_error *err)
{
    hdd_servo_pivot_params *p = &kind->params;
    hdd_servo_pivot_options_default(&kind->options);
    int rc = hdd_scenario_bind(sc, sp_option_binds, sp_noption_binds, &kind->options, err);
    if (rc) return rc;
    const char *arm = hdd_scenario_text(sc, "pivot", "arm");
    const double zeta = hdd_scenario_real(sc, "pivot", "zeta");
    static const char *const fe_keys[] = {"fe_dir", "input_node", "output_node", "max_freq_hz"};
    const int is_rigid = strcmp(arm, "rigid") == 0, is_fe = strcmp(arm, "fe") == 0;
    if (!is_rigid)
        for (size_t i = 0; i < sp_nrigid_binds; i++)
            if (given(sc, sp_rigid_binds[i].key))
                return hdd_scenario_fail(sc, "pivot", sp_rigid_binds[i].key, err,
                                         "pivot.%s applies to arm = rigid only: the FE arm brings its own rigid body "
                                         "(docs/theory.md 7.1)",
                                         sp_rigid_binds[i].key);
    if (!is_fe)
        for (size_t i = 0; i < 4; i++)
            if (given(sc, fe_keys[i]))
                return hdd_scenario_fail(sc, "pivot", fe_keys[i], err, "pivot.%s applies to arm = fe only",
                                         fe_keys[i]);
    if (is_rigid) {
        hdd_servo_pivot_params_default(p);
        if ((rc = hdd_scenario_bind(sc, sp_rigid_binds, sp_nrigid_binds, p, err))) return rc;
    } else if (is_fe) {
        char dir[4096];
        if (hdd_scenario_source(sc, "pivot", "fe_dir") == HDD_SRC_NONE)
            return hdd_scenario_fail(sc, "pivot", "arm", err, "arm = fe needs pivot.fe_dir");
        if (hdd_scenario_path(sc, "pivot", "fe_dir", dir, sizeof dir))
            return hdd_scenario_fail(sc, "pivot", "fe_dir", err, "path too long");
        hdd_servo_pivot_params_default(p);
        hdd_servo_pivot_fe_spec spec = {(long)hdd_scenario_real(sc, "pivot", "input_node"), 2,
                                        (long)hdd_scenario_real(sc, "pivot", "output_node"), 2, zeta,
                                        hdd_scenario_real(sc, "pivot", "max_freq_hz"), 1e-9};
        hdd_error fe;
        hdd_error_init(&fe, hdd_error_allocator(err));
        rc = hdd_servo_pivot_read_fe(dir, &spec, p, &fe);
        if (rc) {
            char buf[HDD_ERROR_MSG_MAX + HDD_ERROR_FILE_MAX + 32];
            hdd_error_format(&fe, buf, sizeof buf);
            hdd_scenario_fail(sc, "pivot", "fe_dir", err, "%s", buf);
            return rc == HDD_ENOMEM ? rc : HDD_EPARSE;
        }
    } else {
        hdd_servo_pivot_thesis_arm(p, 0.0, zeta);
    }
    if ((rc = hdd_scenario_bind(sc, sp_bearing_binds, sp_nbearing_binds, p, err))) return rc;
    hdd_error pe;
    hdd_error_init(&pe, hdd_error_allocator(err));
    if (hdd_servo_pivot_params_check(p, &pe))
        return hdd_scenario_fail(sc, "pivot", is_rigid ? "J" : "arm", err, "%s", pe.msg);
    return HDD_OK;
}
