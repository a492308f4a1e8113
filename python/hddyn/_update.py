"""hddyn.update: finite-element model updating against target modes (the library's update
job, as `hddyn update DECK --target MODES --param ...`)."""
import numpy as np

from . import _core as c
from ._core import ffi, lib


def _state(s, np_, npairs, owner):
    return {
        "parameters": c.view(s.p, np_, owner),
        "fe_freq_hz": c.view(s.f_fe, npairs, owner),
        "fe_mode": np.array([s.fe_mode[i] + 1 for i in range(npairs)], dtype=np.int64),
        "mac": c.view(s.mac, npairs, owner),
        "cost": s.cost, "freq_rms": s.freq_rms,
        # sens[i + npairs j]: (p_j / f_i) d f_i / d p_j, pairs x parameters
        "sensitivity": c.strides_view(s.sens, (npairs, np_), (1, npairs), owner),
    }


def _deck_text(job, err):
    buf, size = ffi.new("char **"), ffi.new("size_t *")
    f = lib.open_memstream(buf, size)
    if f == ffi.NULL:
        raise MemoryError("open_memstream")
    rc = lib.hdd_update_job_write_deck(job, f, err)
    lib.fclose(f)
    try:
        text = ffi.string(buf[0], size[0]).decode(errors="replace") if buf[0] != ffi.NULL else ""
    finally:
        lib.free(buf[0])
    c.check(rc, err)
    return text


def update(deck, target, param=(), set=None, text=None, config=None, out=None):
    """Updates uncertain parameters of an FE deck until its modes match target modes (as
    `hddyn update DECK --target MODES --param ...`; Levenberg-Marquardt or BOBYQA; docs/ema.md).

    deck: the .inp deck; target: modes.csv (identified, or mode,freq_hz alone) or an output
    directory of `hddyn modal`; param: the parameters, "material.STEEL.E" or
    "mass.TIP=0.1:1" with bounds (a list, or one string); config/text/set: the update keys
    ({"update.method": "bobyqa", ...}, update.params too); out: also write the command's files
    (updated.inp, parameters.csv, sensitivity.csv, pairs.csv, history.csv, summary.json).
    Ctrl-C stops the iteration (KeyboardInterrupt).

    Returns a dict: parameters (name, lower, upper, start, final), pairs (target_mode,
    target_freq_hz), start and final states (parameters, fe_freq_hz, fe_mode, mac, cost,
    freq_rms, sensitivity pairs x parameters), history (iterations + 1 rows: cost, then the
    parameters), iterations, evaluations, at_bound, stop, method, and updated_deck (the text of
    updated.inp: the deck with the final values in their fields)."""
    err = c.new_err()
    sc = c.scenario(lib.hdd_update_keys, lib.hdd_update_nkeys, config, text, set, err)
    if isinstance(param, str):
        param = [param]
    keep = [ffi.new("char[]", p.encode()) for p in param]
    specs = ffi.new("char *[]", keep) if keep else ffi.NULL
    deck_c, target_c = str(deck).encode(), str(target).encode()
    job = c.make_run_write("update", lambda jp, e: lib.hdd_update_job_create(sc, deck_c, target_c, specs, len(keep), jp, e),
                           out, err)
    r = lib.hdd_update_job_result(job)
    n = ffi.new("size_t *")
    ps = lib.hdd_update_job_params(job, n)
    nprm, npairs = r.nparam, r.npairs
    return {
        "parameters": {
            "name": [c.text(ps[j].name) for j in range(n[0])],
            "lower": np.array([ps[j].lo for j in range(n[0])]),
            "upper": np.array([ps[j].hi for j in range(n[0])]),
            "start": c.view(r.start.p, nprm, job),
            "final": c.view(r.final.p, nprm, job),
        },
        "pairs": {"target_mode": np.array([r.target_mode[i] + 1 for i in range(npairs)], dtype=np.int64),
                  "target_freq_hz": c.view(r.f_target, npairs, job)},
        "start": _state(r.start, nprm, npairs, job),
        "final": _state(r.final, nprm, npairs, job),
        "history": c.view(r.history, (r.iterations + 1, 1 + nprm), job),
        "shapes": bool(r.shapes), "common_dofs": int(r.ncommon),
        "iterations": int(r.iterations), "evaluations": int(r.evaluations), "at_bound": int(r.at_bound),
        "stop": c.text(r.stop), "method": c.text(r.method),
        "updated_deck": _deck_text(job, err),
    }
