"""hddyn.modal: natural frequencies and mode shapes of a finite-element deck (as `hddyn modal`),
through the library's modal job (fe_job.h: hdd_modal_job), which checks the options, reads the
deck, solves, synthesises FRFs on request and writes the command's files."""
import numpy as np

from . import _core as c
from ._core import ffi, lib


def _text(v):
    """An option value as the command's text: numbers exactly (repr), lists comma-separated."""
    if v is None:
        return None
    if isinstance(v, str):
        return v
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_text(x) for x in v)
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    return repr(float(v))


def modal(deck, modes=10, dofs=None, solver=None, maxiter=None, units=None, plots=None, frf=None, frf_out=None,
          damping=None, frf_band=None, frf_lines=None, out=None):
    """Natural frequencies and mode shapes of an Abaqus/CalculiX deck (as `hddyn modal DECK`).

    modes: modes wanted (default 10; None: the deck's *FREQUENCY, else 10, as the command);
    dofs: DOFs kept at every node ("ux,uy,rz"); solver: "auto", "dense" or "sparse"; maxiter:
    ARPACK restarts; units: "SI", "mm-t-s", "in-lbf-s" (labels of the written files only);
    plots: mode-shape plots written with out= (default 6). frf: force DOFs ("11y" or a list) to
    synthesise receptance FRFs from the modes, with frf_out (response DOFs, default frf), damping
    (a ratio, or one per mode), frf_band ((lo, hi) in Hz) and frf_lines (as --frf-lines).
    out: also write the command's files (frequencies.csv, mode_shapes.csv, modes.vtu,
    summary.json, mode_K.png, with frf also frf.csv and frf.uff) there, as --out.

    Returns a dict: freq_hz (nmodes), rigid (bool), gen_mass, residual, node_ids (nnodes),
    shapes (nmodes x nnodes x 6: ux uy uz rx ry rz, largest translation +1), participation
    and effective_mass (nmodes x 6), total_mass, centre_of_mass, solver, notes (the deck
    reader's and the run's remarks), modes_limited (None, or why fewer modes than asked were
    computed), and with frf= "frf": an FRF dict as hddyn.frf's (freq_hz, H lines x responses
    x references, resp, ref), which hddyn.identify fits in memory. The arrays are read-only
    views of the job's own memory (no copies)."""
    err = c.new_err()
    o = ffi.new("hdd_modal_job_opts *")
    lib.hdd_modal_job_opts_default(o)
    if isinstance(frf_band, (list, tuple)) and len(frf_band) == 2:
        frf_band = f"{_text(frf_band[0])}:{_text(frf_band[1])}"
    keep = []  # the option texts live as long as the call
    for name, v in (("modes", modes), ("dofs", dofs), ("solver", solver), ("maxiter", maxiter), ("units", units),
                    ("plots", plots), ("frf", frf), ("frf_out", frf_out), ("damping", damping),
                    ("frf_band", frf_band), ("frf_lines", frf_lines)):
        t = _text(v)
        if t is not None:
            keep.append(ffi.new("char[]", t.encode()))
            setattr(o, name, keep[-1])
    job = c.make_run_write("modal", lambda jp, e: lib.hdd_modal_job_create(str(deck).encode(), o, jp, e), out, err)
    r = lib.hdd_modal_job_modes(job)
    m = lib.hdd_modal_job_model(job)
    nm, nn = r.nmodes, r.nnodes
    notes = ffi.new("char **[1]")
    nnotes = lib.hdd_modal_job_notes(job, ffi.cast("const char *const **", notes))
    limit = lib.hdd_modal_job_limit(job)
    res = {
        "freq_hz": c.view(r.freq_hz, nm, job),
        "rigid": np.array([bool(r.rigid[i]) for i in range(nm)]),
        "gen_mass": c.view(r.gen_mass, nm, job),
        "residual": c.view(r.residual, nm, job),
        "node_ids": np.array([lib.hdd_py_fe_model_node_id(m, i) for i in range(lib.hdd_py_fe_model_nnodes(m))]),
        "shapes": c.view(r.shape, (nm, nn, 6), job),
        "participation": c.view(r.partic, (nm, 6), job),
        "effective_mass": c.view(r.eff_mass, (nm, 6), job),
        "total_mass": r.total_mass,
        "centre_of_mass": np.array(list(r.com)),
        "solver": c.text(r.solver),
        "notes": [c.text(notes[0][i]) for i in range(nnotes)],
        "modes_limited": c.text(limit),
    }
    s = lib.hdd_modal_job_frf(job)
    if s != ffi.NULL:
        from ._ema import FRF, _frf_dict

        res["frf"] = FRF(_frf_dict(s, job), s, job)
    return res
