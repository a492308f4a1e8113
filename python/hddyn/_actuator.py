"""hddyn.actuator: the clearance actuator of thesis chapter 2 (as `hddyn actuator`)."""
import numpy as np

from . import _core as c
from ._core import ffi, lib

HISTORY_COLUMNS = ("tau", "Yp", "Eh", "z1", "z2", "z3", "z4", "contact")


def actuator(file=None, set=None, text=None, history=True):
    """The clearance actuator of thesis chapter 2 (as `hddyn actuator`).

    file: INI scenario (None: the built-in Table 2.1 default); text: scenario text;
    set: {"bearing.R": 1e-3, ...} overrides (applied last). Returns a dict with
    "summary" (metrics and the vibration type), "history" (a dict of numpy arrays
    tau, Yp, Eh, z1..z4, contact: read-only views of the run's own history, no copy; absent
    with history=False), "events" (tau, side, onset, impact_velocity arrays) and
    "settling_rev" (per seek; NaN = did not settle)."""
    err = c.new_err()
    n = ffi.new("size_t *")
    specs = lib.hdd_actuator_keys(n)
    sc = c.scenario(specs, n[0], file, text, set, err)
    p = ffi.new("hdd_actuator_params *")
    o = ffi.new("hdd_actuator_options *")
    hist = ffi.new("int *")
    c.check(lib.hdd_actuator_params_from_scenario(sc, p, o, hist, err), err)
    o.keep_history = 1 if history else 0
    plan = ffi.new("hdd_actuator_plan **")
    c.check(lib.hdd_actuator_plan_create(p, o, plan, err), err)
    plan = ffi.gc(plan[0], lib.hdd_actuator_plan_free)
    work = ffi.new("hdd_actuator_work **")
    c.check(lib.hdd_actuator_work_create(plan, work, err), err)
    work = ffi.gc(work[0], lib.hdd_actuator_work_free)
    cancel = c.cancel_flag()
    rc = c.interruptible(lambda: lib.hdd_actuator_execute(plan, work, ffi.NULL, cancel, err), cancel, err)
    c.check(rc, err)
    r = lib.hdd_actuator_work_result(work)
    s = r.summary
    summary = {
        "max_abs_Yp": s.max_abs_Yp, "max_abs_Eh": s.max_abs_Eh, "impacts_per_rev": s.impacts_per_rev,
        "contact_fraction": s.contact_fraction, "ref_max_abs_Eh": s.ref_max_abs_Eh,
        "eh_amplification": s.eh_amplification,
        "vibration_type": c.text(lib.hdd_actuator_vibration_name(s.vibration_type)),
        "events": int(s.events), "onsets": int(s.onsets), "separations_steady": int(s.separations_steady),
        "tau_final": r.tau_final,
    }
    out = {"summary": summary}
    ncol = lib.HDD_ACTUATOR_HIST_COLS
    if history and r.nhistory:
        a = c.view(r.history, (r.nhistory, ncol), work)  # the work (and so the array) lives as long as `a`
        out["history"] = {col: a[:, i] for i, col in enumerate(HISTORY_COLUMNS)}
    ev = [r.events[i] for i in range(r.nevents)]
    out["events"] = {
        "tau": np.array([e.tau for e in ev]), "side": np.array([e.side for e in ev], dtype=int),
        "onset": np.array([e.kind == 1 for e in ev], dtype=bool),
        "impact_velocity": np.array([e.impact_velocity for e in ev]),
    }
    out["settling_rev"] = np.array([r.settling_rev[i] for i in range(r.nseeks)])
    return out
