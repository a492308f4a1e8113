"""hddyn.sweep: parameter studies of the actuator or, for a servo scenario file (one with a
[plant] section), of the servo (the library's sweep job, as `hddyn sweep`), with a Python
progress callback."""
import re

import numpy as np

from . import _core as c
from ._core import ffi, lib


@ffi.def_extern()
def hdd_py_sweep_progress(ud, done, total):
    c.progress_call(ud, done, total)


def _table(job, owner):
    plan = lib.hdd_sweep_job_plan(job)
    model = lib.hdd_sweep_job_model(job)
    res = lib.hdd_sweep_job_results(job)
    n, nm = res.npoints, res.nmetrics
    out = {"point": np.arange(n)}
    for j in range(lib.hdd_sweep_plan_nparams(plan)):
        key = c.text(lib.hdd_sweep_plan_key(plan, j))
        vals = np.array([lib.hdd_sweep_plan_value(plan, i, j) for i in range(n)])
        if np.isnan(vals).any():  # a parameter of words (solver.method=exact,cvode)
            buf = ffi.new("char[]", 128)
            words = []
            for i in range(n):
                lib.hdd_sweep_plan_text(plan, i, j, buf, len(buf))
                words.append(ffi.string(buf).decode())
            vals = np.array(words, dtype=object)
        out[key] = vals
    cols, table = c.metric_columns(res, model, owner)
    out.update(cols)
    status = np.array([res.status[i] for i in range(n)])
    out["status"] = np.array(["ok" if s == 0 else c.text(lib.hdd_strerror(int(s))) for s in status], dtype=object)
    return out, table, status


def _servo_job(file, sets, models, o, err):
    """The sweep job over the servo model of a servo file (as cli/cmd_sweep.c makes it): the
    servo sweep object is the job's target and must outlive it, so the job's finaliser holds it."""
    keep_sets = [ffi.new("char[]", s) for s in sets]
    arr = ffi.new("char *[]", keep_sets) if keep_sets else ffi.NULL
    sv = ffi.new("hdd_servo_sweep **")
    c.check(lib.hdd_servo_sweep_create(str(file).encode(), arr, len(sets), sv, err), err)
    sv = ffi.gc(sv[0], lib.hdd_servo_sweep_free)
    mo = lib.HDD_SERVO_MODELS_ALL if models == "all" else lib.HDD_SERVO_MODELS_NOMINAL
    c.check(lib.hdd_servo_sweep_set_models(sv, mo, err), err)
    target = ffi.new("hdd_sweep_target *")
    lib.hdd_servo_sweep_target(sv, target)
    job = ffi.new("hdd_sweep_job **")
    c.check(lib.hdd_sweep_job_create_target(target, o, job, err), err)
    return ffi.gc(job[0], lambda j, _keep=(sv, target): lib.hdd_sweep_job_free(j))


_PLANT = re.compile(r"^[ \t]*\[plant\]", re.M)  # as hdd_servo_sweep_is_servo_file decides


def sweep(file=None, param=(), set=None, samples=0, seed=1, threads=0, out=None, resume=False, plots=None,
          progress=None, sync_interval=0.1, text=None, models=None):
    """A parameter study of the clearance actuator or the servo (as `hddyn sweep [FILE] --param
    KEY=SPEC ...`; docs/sweep.md): every point is the run `hddyn actuator FILE --set <set> --set
    <point>` makes or, when FILE is a servo scenario (it has a [plant] section), the run of
    `hddyn servo FILE [--models all] --set <set> --set <point>` (without its files).

    file: the base scenario (None: the built-in Table 2.1 default of the actuator); text: the
    actuator's base scenario as INI text instead of a file (its errors are named
    "<string>:line"; a servo scenario is swept from a file); set: {"section.key": value}
    overrides of the base; models: a servo file only, "nominal" (default: case 1 of the model
    family at each point; metrics rpe_pp_nm, nrpe_3sigma_nm, total_3sigma_nm, the same in %
    of the track (_pct), nrpe_3sigma_pred_nm, gain_margin_db, phase_margin_deg, crossover_hz,
    peak_sensitivity_db, stable) or "all" (every case of the family at each point, as --models
    all: each budget figure's _mean and _worst, gain_margin_db_worst, phase_margin_deg_worst,
    peak_sensitivity_db_worst, stable, nrpe_worst_case, cases; one unstable case fails the
    point); param: the swept keys, "KEY=SPEC" (list v1,v2,..., lin:a:b:n,
    log:a:b:n, normal:mean:sd, uniform:a:b), a list or one string; samples, seed: Monte Carlo
    draws per grid point; threads: OpenMP threads (0: OpenMP's default).
    out: the directory of the resume policy and the results (sweep.json, journal.*, then
    results.csv and the plots, as --out); resume=True continues the sweep in out. Without out
    the sweep runs in memory. plots: the metrics to plot, "max_abs_Eh,max_abs_Yp" (a servo file:
    "nrpe_3sigma_nm,rpe_pp_nm", ...) or "none" (None: the default, as --plot).
    progress: a function f(done, total) called while the sweep runs (from a worker thread, at
    most every 0.2 s and at the end); returning False or raising stops the sweep (the exception
    is raised again, the finished points stay in out's journal).

    Returns a dict: results (results.csv's columns: point, one per swept key, one per metric,
    status; metrics as views of the job's table), metrics (points x metrics, a view), npoints,
    nfailed, resumed (points found in the journal), notes and warnings (sentences)."""
    if isinstance(param, str):
        param = [param]
    if not param:
        raise TypeError("param: at least one 'KEY=SPEC' (as --param)")
    if file is not None and text is not None:
        raise TypeError("give file or text, not both")
    if resume and out is None:
        raise TypeError("resume needs out (the directory of the sweep to continue)")
    if models not in (None, "nominal", "all"):
        raise ValueError(f"models={models!r}: 'nominal' or 'all' (as --models)")
    if text is not None and _PLANT.search(text):
        raise TypeError("text= is an actuator scenario: a servo scenario ([plant]) is swept from a file (file=)")
    servo = file is not None and bool(lib.hdd_servo_sweep_is_servo_file(str(file).encode()))
    if models is not None and not servo:
        raise TypeError("models= needs a servo file (one with a [plant] section), as --models")
    err = c.new_err()
    keep = [ffi.new("char[]", p.encode()) for p in param]
    sets = c.set_strings(set)
    o = ffi.new("hdd_sweep_job_opts *")
    lib.hdd_sweep_job_opts_default(o)
    params = ffi.new("char *[]", keep)
    o.params, o.nparams = params, len(keep)
    o.samples, o.seed, o.threads = int(samples), int(seed), int(threads)
    plots_c = ffi.new("char[]", plots.encode()) if plots is not None else ffi.NULL
    o.plots = plots_c
    dir_c = ffi.new("char[]", str(out).encode()) if out is not None else ffi.NULL
    o.dir, o.resume, o.sync_interval = dir_c, 1 if resume else 0, float(sync_interval)
    if servo:
        job = _servo_job(file, sets, models, o, err)
        c.run_created_job("sweep", job, progress, err)
    else:
        job = c.run_job("sweep", file, text, sets, o, progress, err)
    if out is not None:
        c.write_out(lib.hdd_sweep_job_write, job, out, err)
    results, table, status = _table(job, job)
    notes = ffi.new("char ***")
    nn = lib.hdd_sweep_job_notes(job, ffi.cast("const char *const **", notes))
    warns = ffi.new("char ***")
    nw = lib.hdd_sweep_job_warnings(job, ffi.cast("const char *const **", warns))
    return {
        "results": results, "metrics": table, "npoints": int(lib.hdd_sweep_job_npoints(job)),
        "nfailed": int(lib.hdd_sweep_job_nfailed(job)), "resumed": int(lib.hdd_sweep_job_resumed(job)),
        "notes": [c.text(notes[0][i]) for i in range(nn)], "warnings": [c.text(warns[0][i]) for i in range(nw)],
    }
