/* identify_keys.c: the scenario keys of `hddyn identify` (docs/ema.md); the job that reads them is
 * job.c. The model orders share their range (1 to HDD_EMA_MAX_ORDER) and the stabilisation and
 * selection tolerances their kind (a positive ratio up to a bound), each stated once here. */
#include <math.h>

#include "ema_internal.h"

#define INF HUGE_VAL
#define ORDER_KEY(key, def, doc) \
    {"identify", key, HDD_KEY_INT, "1", def, 1, HDD_EMA_MAX_ORDER, 0, NULL, NULL, doc, 0, 0}
#define TOL_KEY(sec, key, def, max, doc) \
    {sec, key, HDD_KEY_REAL, "1", def, 0, max, HDD_KEY_MIN_OPEN, NULL, NULL, doc, 0, 0}

const hdd_key_spec hdd_identify_keys[] = {
    ORDER_KEY("order_min", "4", "lowest pLSCF model order (each order n gives n x references poles)"),
    ORDER_KEY("order_max", "40", "highest model order"),
    ORDER_KEY("order_step", "1", "order increment"),
    {"identify", "fmin_hz", HDD_KEY_REAL, "Hz", "0", 0, INF, 0, NULL, NULL, "lowest line fitted", 0, 0},
    {"identify", "fmax_hz", HDD_KEY_REAL, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "highest line fitted (default: the FRFs' last line)", 0, 0},
    {"identify", "modes", HDD_KEY_ENUM, "", "complex", 0, 0, 0, "complex|real", NULL,
     "complex modes, or real (normal) modes: purely imaginary residues", 0, 0},
    {"identify", "residuals", HDD_KEY_BOOL, "", "true", 0, 0, 0, NULL, NULL,
     "lower (-LR / w^2) and upper (UR) residual terms for the modes outside the band", 0, 0},
    {"identify", "weighting", HDD_KEY_ENUM, "", "uniform", 0, 0, 0, "uniform|line", NULL,
     "pLSCF equation weights: uniform (each response scaled by its rms), or line: also 1 / mean |H|^2 per line "
     "(for FRF errors proportional to the FRF)", 0, 0},
    TOL_KEY("stabilisation", "tol_freq", "0.01", 1,
            "stable in frequency: |df| / f to the nearest pole of the previous order"),
    TOL_KEY("stabilisation", "tol_damp", "0.05", 10, "stable in damping: |dzeta| / zeta"),
    TOL_KEY("stabilisation", "tol_vec", "0.02", 1, "stable in participation: 1 - MAC of the participation vectors"),
    TOL_KEY("stabilisation", "max_damping", "0.3", 1, "physical poles have 0 < zeta <= max_damping"),
    TOL_KEY("selection", "cluster_tol", "0.003", 0.5,
            "stable poles whose frequencies differ by less than this (relative) join one cluster"),
    TOL_KEY("selection", "min_fraction", "0.3", 1,
            "a cluster is a mode when its poles come from at least this fraction of the orders"),
    {"selection", "bands_hz", HDD_KEY_REAL_LIST, "Hz", NULL, 0, INF, 0, NULL, NULL,
     "manual selection: pairs lo, hi; one mode per band (the largest cluster in it)", 0, 0},
    {"selection", "poles_hz", HDD_KEY_REAL_LIST, "Hz", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "manual selection: one mode per frequency (the nearest stable cluster, within 10%)", 0, 0},
    {"window", "exp_tau_s", HDD_KEY_REAL, "s", NULL, 0, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "exponential window of the FRFs to correct for (default: frf.uff's exp_window_tau_s, else none)", 0, 0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
};
const size_t hdd_identify_nkeys = sizeof hdd_identify_keys / sizeof hdd_identify_keys[0];

#define ORDER(member) HDD_KEY_BIND(hdd_ema_options, member, HDD_FIELD_SIZE, "identify", #member)
#define TOL(section, member) HDD_KEY_BIND(hdd_ema_options, member, HDD_FIELD_DOUBLE, section, #member)
const hdd_key_bind ema_option_binds[] = {
    ORDER(order_min),
    ORDER(order_max),
    ORDER(order_step),
    HDD_KEY_BIND(hdd_ema_options, fmin_hz, HDD_FIELD_DOUBLE, "identify", "fmin_hz"),
    HDD_KEY_BIND(hdd_ema_options, fmax_hz, HDD_FIELD_DOUBLE, "identify", "fmax_hz"),
    HDD_KEY_BIND(hdd_ema_options, real_modes, HDD_FIELD_INT, "identify", "modes"),         /* complex|real */
    HDD_KEY_BIND(hdd_ema_options, residuals, HDD_FIELD_INT, "identify", "residuals"),
    HDD_KEY_BIND(hdd_ema_options, line_weighting, HDD_FIELD_INT, "identify", "weighting"), /* uniform|line */
    TOL("stabilisation", tol_freq),
    TOL("stabilisation", tol_damp),
    TOL("stabilisation", tol_vec),
    TOL("stabilisation", max_damping),
    TOL("selection", cluster_tol),
    TOL("selection", min_fraction),
};
const size_t ema_noption_binds = sizeof ema_option_binds / sizeof ema_option_binds[0];
