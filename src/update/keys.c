/* keys.c: the scenario keys of `hddyn update` (docs/ema.md); the job that reads them is job.c. */
#include <math.h>

#include "update_internal.h"

#define INF HUGE_VAL

const hdd_key_spec hdd_update_keys[] = {
    {"update", "params", HDD_KEY_TEXT, "", NULL, 0, 0, 0, NULL, NULL,
     "parameters to update, comma-separated NAME[=LO:HI] (as --param; both add up)", 0, 0},
    {"update", "method", HDD_KEY_ENUM, "", "lm", 0, 0, 0, "lm|bobyqa", NULL,
     "lm: Levenberg-Marquardt on finite-difference sensitivities; bobyqa: NLopt's derivative-free BOBYQA", 0, 0},
    {"update", "bound_factor", HDD_KEY_REAL, "1", "2", 1, INF, HDD_KEY_MIN_OPEN, NULL, NULL,
     "bounds of a parameter given without them: its deck value divided and multiplied by this", 0, 0},
    {"update", "mac_weight", HDD_KEY_REAL, "1", "0.1", 0, INF, 0, NULL, NULL,
     "weight w of the MAC rows sqrt(w) (1 - MAC) beside the relative frequency residuals (0: frequencies only)", 0, 0},
    {"update", "min_mac", HDD_KEY_REAL, "1", "0.5", 0, 1, 0, NULL, NULL,
     "target and FE modes pair (largest MAC first) when their MAC is at least this", 0, 0},
    {"update", "regularisation", HDD_KEY_REAL, "1", "0", 0, INF, 0, NULL, NULL,
     "alpha of the rows sqrt(alpha) (p / p0 - 1) that hold the parameters near the deck's values", 0, 0},
    {"update", "max_iter", HDD_KEY_INT, "1", "100", 1, 100000, 0, NULL, NULL,
     "Levenberg-Marquardt iterations (bobyqa: 20 (parameters + 1) x this evaluations)", 0, 0},
    {"update", "xtol", HDD_KEY_REAL, "1", "1e-10", 0, 0.1, HDD_KEY_MIN_OPEN, NULL, NULL,
     "converged when no parameter changes by more than this (relative)", 0, 0},
    {"update", "ftol", HDD_KEY_REAL, "1", "1e-10", 0, 0.1, HDD_KEY_MIN_OPEN, NULL, NULL,
     "converged when an accepted step lowers the cost by less than this (relative)", 0, 0},
    {"update", "fd_step", HDD_KEY_REAL, "1", "1e-05", 0, 0.1, HDD_KEY_MIN_OPEN | HDD_KEY_MAX_OPEN, NULL, NULL,
     "relative step of the central-difference sensitivities", 0, 0},
    {"update", "fe_modes", HDD_KEY_INT, "1", "0", 0, 100000, 0, NULL, NULL,
     "FE modes per eigensolution (0: target modes + 6, at least 10)", 0, 0},
    {"update", "dofs", HDD_KEY_TEXT, "", "all", 0, 0, 0, NULL, NULL,
     "DOFs kept at every node, as hddyn modal --dofs (ux,uy: the thesis's in-plane case)", 0, 0},
    {"output", "plots", HDD_KEY_ENUM, "", "png", 0, 0, 0, "png|svg|both|none", NULL, "plot file format", 0, 0},
};
const size_t hdd_update_nkeys = sizeof hdd_update_keys / sizeof hdd_update_keys[0];

/* method's words are in the order of hdd_update_method */
#define OPT(member, field) HDD_KEY_BIND(hdd_update_options, member, field, "update", #member)
const hdd_key_bind update_option_binds[] = {
    OPT(method, HDD_FIELD_INT),
    OPT(mac_weight, HDD_FIELD_DOUBLE),
    OPT(min_mac, HDD_FIELD_DOUBLE),
    OPT(regularisation, HDD_FIELD_DOUBLE),
    OPT(max_iter, HDD_FIELD_SIZE),
    OPT(xtol, HDD_FIELD_DOUBLE),
    OPT(ftol, HDD_FIELD_DOUBLE),
    OPT(fd_step, HDD_FIELD_DOUBLE),
    OPT(fe_modes, HDD_FIELD_SIZE),
};
const size_t update_noption_binds = sizeof update_option_binds / sizeof update_option_binds[0];
