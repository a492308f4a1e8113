"""hddyn.stability: the stability of the clearance actuator (the library's stability job, as
`hddyn stability`): the regimes' modes, a stability map over two keys, the periodic orbit and
its Floquet multipliers, a bifurcation diagram and a vibration-type map, with a Python
progress callback."""
import numpy as np

from . import _core as c
from ._core import ffi, lib

PARTS = ("modes", "map", "orbit", "bifurcation", "vtype")


@ffi.def_extern()
def hdd_py_stability_progress(ud, done, total):
    c.progress_call(ud, done, total)


def _modes(job, side):
    m = lib.hdd_stability_job_modes(job, side)
    rows = [m[i] for i in range(4)]
    return {
        "eigenvalue": np.array([complex(r.re, r.im) for r in rows]),
        "freq_hz": np.array([r.freq_hz for r in rows]),
        "damped_freq_hz": np.array([r.damped_freq_hz for r in rows]),
        "damping_ratio": np.array([r.damping_ratio for r in rows]),
    }


def _axes(plan):
    """The plan's keys and grid values: ([key, ...], [values of key j, ...])."""
    nk = lib.hdd_sweep_plan_nparams(plan)
    keys = [c.text(lib.hdd_sweep_plan_key(plan, j)) for j in range(nk)]
    vals = [np.array([lib.hdd_sweep_plan_grid_value(plan, j, i) for i in range(lib.hdd_sweep_plan_grid_n(plan, j))])
            for j in range(nk)]
    return keys, vals


def _grid(plan, values, owner):
    """Per-point values of a two-key plan as an (nx, ny) array [ix, iy]: a view of the C array
    when the points run in either axis order, else a copy."""
    nx, ny = lib.hdd_sweep_plan_grid_n(plan, 0), lib.hdd_sweep_plan_grid_n(plan, 1)
    n = nx * ny
    ix = np.array([lib.hdd_sweep_plan_grid_index(plan, k, 0) for k in range(n)])
    iy = np.array([lib.hdd_sweep_plan_grid_index(plan, k, 1) for k in range(n)])
    k = np.arange(n)
    if np.array_equal(ix, k % nx) and np.array_equal(iy, k // nx):
        return c.strides_view(values, (nx, ny), (1, nx), owner)
    if np.array_equal(iy, k % ny) and np.array_equal(ix, k // ny):
        return c.strides_view(values, (nx, ny), (ny, 1), owner)
    flat = c.view(values, n, owner)
    out = np.full((nx, ny), np.nan)
    out[ix, iy] = flat
    return out


def _map(job):
    least = ffi.new("double **")
    plan = lib.hdd_stability_job_map(job, ffi.cast("const double **", least))
    if plan == ffi.NULL:
        return None
    keys, (x, y) = _axes(plan)
    return {"x": keys[0], "y": keys[1], "x_values": x, "y_values": y, "least_damping_ratio": _grid(plan, least[0], job)}


def _bifurcation(job):
    ns = ffi.new("size_t *")
    yp, eh, status = ffi.new("double **"), ffi.new("double **"), ffi.new("int **")
    plan = lib.hdd_stability_job_bifurcation(job, ns, ffi.cast("const double **", yp), ffi.cast("const double **", eh),
                                             ffi.cast("const int **", status))
    if plan == ffi.NULL:
        return None
    n, k = lib.hdd_sweep_plan_npoints(plan), int(ns[0])
    keys, _ = _axes(plan)
    st = [int(status[0][i]) for i in range(n)]
    return {
        "parameter": keys[0], "values": np.array([lib.hdd_sweep_plan_value(plan, i, 0) for i in range(n)]),
        "Yp": c.view(yp[0], (n, k), job), "Eh": c.view(eh[0], (n, k), job),
        "status": np.array(["ok" if s == 0 else c.text(lib.hdd_strerror(s)) for s in st], dtype=object),
    }


def _vibration_map(job):
    tp = ffi.new("double **")
    res = ffi.new("hdd_sweep_results **")
    model = ffi.new("hdd_sweep_model **")
    plan = lib.hdd_stability_job_vibration_map(job, ffi.cast("const double **", tp),
                                               ffi.cast("const hdd_sweep_results **", res),
                                               ffi.cast("const hdd_sweep_model **", model))
    if plan == ffi.NULL:
        return None
    keys, (x, y) = _axes(plan)
    r, m = res[0], model[0]
    n, nm = r.npoints, r.nmetrics
    points = {keys[0]: np.array([lib.hdd_sweep_plan_value(plan, i, 0) for i in range(n)]),
              keys[1]: np.array([lib.hdd_sweep_plan_value(plan, i, 1) for i in range(n)])}
    cols, _ = c.metric_columns(r, m, job)
    points.update(cols)
    cats = [c.category_labels(m.metrics[q]) for q in range(nm) if m.metrics[q].kind == lib.HDD_METRIC_CATEGORY]
    cats = cats[-1] if cats else []
    points["status"] = np.array(["ok" if r.status[i] == 0 else c.text(lib.hdd_strerror(int(r.status[i])))
                                 for i in range(n)], dtype=object)
    index = _grid(plan, tp[0], job)  # the type's index per grid cell, NAN for a failed point
    names = np.array([[cats[int(v)] if v == v else None for v in row] for row in index], dtype=object)
    return {"x": keys[0], "y": keys[1], "x_values": x, "y_values": y, "vibration_type": names, "type_index": index,
            "points": points}


def _orbit(job):
    fr = lib.hdd_stability_job_orbit(job)
    if fr == ffi.NULL:
        return None
    mult = np.array([complex(fr.mult_re[i], fr.mult_im[i]) for i in range(4)])
    return {
        "period_rev": int(fr.period_rev), "detected": bool(fr.detected), "tau0": fr.tau0,
        "z0": np.array(list(fr.z0)), "monodromy": np.array(list(fr.monodromy)).reshape(4, 4, order="F"),
        "multipliers": mult, "max_modulus": fr.max_modulus, "stable": bool(fr.stable),
        "transitions": int(fr.transitions), "iterations": int(fr.iterations), "residual": fr.residual,
    }


def _spec(v):
    return ffi.new("char[]", v.encode()) if v is not None else ffi.NULL


def stability(file=None, set=None, text=None, parts=None, map_x=None, map_y=None, bif=None, vmap_x=None,
              vmap_y=None, bif_transient_revs=60, bif_samples=16, orbit_transient_revs=60, orbit_max_period=16,
              threads=0, out=None, progress=None):
    """The stability of the actuator scenario (as `hddyn stability [FILE] --set ...`;
    docs/sweep.md): the regimes' eigenvalues, and the parts asked for.

    file or text: the actuator scenario (a file, or its INI text, whose errors are named
    "<string>:line"; neither: the built-in Table 2.1 default); set: {"section.key": value}
    overrides. parts: "modes,map,orbit,bifurcation,vtype" or a list of them (None: all).
    map_x, map_y: the stability map's two keys, "KEY=SPEC" (lin:a:b:n, log:a:b:n, v1,v2,...;
    None: servo.Omega2=lin:1:40:79 x servo.eta2=lin:0:30:61); bif: the bifurcation diagram's key
    (bearing.R=log:1e-5:1e-1:81); vmap_x, vmap_y: the vibration map's keys
    (bearing.R=log:1e-5:1e-1:17 x bearing.zeta=lin:0.02:0.3:8). bif_transient_revs,
    bif_samples, orbit_transient_revs, orbit_max_period: as --bif-transient, --bif-samples,
    --orbit-transient, --orbit-max-period; threads: OpenMP threads of the bifurcation and
    vibration maps (0: OpenMP's default). out: writes the command's files there.
    progress: f(done, total), points finished of the run's (the maps' points, the orbit as
    one), at most every 0.2 s and at the end; returning False or raising stops the run.

    Returns a dict: contact and free_flight (the four modes of each regime: eigenvalue per
    revolution, freq_hz, damped_freq_hz, damping_ratio; by natural frequency, descending),
    contact_least_damping_ratio, free_flight_least_damping_ratio; stability_map (x, y keys,
    x_values, y_values, least_damping_ratio[ix, iy]: a view of the job's array), orbit (period_rev,
    multipliers, max_modulus, stable, monodromy 4x4, z0, tau0, ...; None when none was found
    or not asked for), orbit_failed (the command's exit 1), bifurcation (parameter, values,
    Yp and Eh [point, sample], status), vibration_map (x, y, x_values, y_values,
    vibration_type[ix, iy] by name, type_index, points: every actuator metric per point);
    a part not asked for is None. notes and warnings (sentences)."""
    if file is not None and text is not None:
        raise TypeError("give file or text, not both")
    err = c.new_err()
    o = ffi.new("hdd_stability_job_opts *")
    lib.hdd_stability_job_opts_default(o)
    if parts is not None:
        if not isinstance(parts, str):
            parts = ",".join(parts)
        bits = ffi.new("unsigned *")
        c.check(lib.hdd_stability_parts_parse(parts.encode(), bits, err), err)
        o.parts = bits[0]
    keep = [_spec(v) for v in (map_x, map_y, bif, vmap_x, vmap_y)]
    o.map_x, o.map_y, o.bif, o.vmap_x, o.vmap_y = keep
    for name, v in (("bif_samples", bif_samples), ("orbit_max_period", orbit_max_period)):
        if int(v) < 0:
            raise ValueError(f"{name} must be positive")
    o.bif_transient_revs, o.bif_samples = float(bif_transient_revs), int(bif_samples)
    o.orbit_transient_revs, o.orbit_max_period = float(orbit_transient_revs), int(orbit_max_period)
    o.threads = int(threads)
    sets = c.set_strings(set)
    job = c.run_job("stability", file, text, sets, o, progress, err)
    c.write_out(lib.hdd_stability_job_write, job, out, err)
    contact, free = _modes(job, 1), _modes(job, 0)
    least = [float(lib.hdd_stability_least_damping(lib.hdd_stability_job_modes(job, side))) for side in (1, 0)]
    notes = ffi.new("char ***")
    nn = lib.hdd_stability_job_notes(job, ffi.cast("const char *const **", notes))
    warns = ffi.new("char ***")
    nw = lib.hdd_stability_job_warnings(job, ffi.cast("const char *const **", warns))
    return {
        "contact": contact, "free_flight": free,
        "contact_least_damping_ratio": least[0], "free_flight_least_damping_ratio": least[1],
        "stability_map": _map(job), "orbit": _orbit(job), "orbit_failed": bool(lib.hdd_stability_job_orbit_failed(job)),
        "bifurcation": _bifurcation(job), "vibration_map": _vibration_map(job),
        "notes": [c.text(notes[0][i]) for i in range(nn)], "warnings": [c.text(warns[0][i]) for i in range(nw)],
    }
