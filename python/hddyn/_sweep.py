"""hddyn.sweep: parameter studies of the actuator (the library's sweep job, as `hddyn sweep`),
with a Python progress callback."""
import numpy as np

from . import _core as c
from ._core import ffi, lib


@ffi.def_extern()
def hdd_py_sweep_progress(ud, done, total):
    """The C job's progress callback: called on a worker thread (cffi takes the GIL)."""
    st = ffi.from_handle(ud)
    if st["error"] is not None:
        return
    try:
        if st["fn"](int(done), int(total)) is False:  # returning False stops the sweep
            st["cancel"][0] = 1
    except BaseException as e:  # kept, the sweep is stopped, raised after the run
        st["error"] = e
        st["cancel"][0] = 1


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
    table = c.strides_view(res.metrics, (n, nm), (nm, 1), owner)
    status = np.array([res.status[i] for i in range(n)])
    for k in range(nm):
        mt = model.metrics[k]
        name = c.text(mt.name)
        col = table[:, k]
        if mt.kind == lib.HDD_METRIC_CATEGORY:
            cats = [c.text(mt.categories[q]) for q in range(mt.ncategories)]
            col = np.array([cats[int(v)] if s == 0 and v == v else None for v, s in zip(col, status)], dtype=object)
        out[name] = col
    out["status"] = np.array(["ok" if s == 0 else c.text(lib.hdd_strerror(int(s))) for s in status], dtype=object)
    return out, table, status


def sweep(file=None, param=(), set=None, samples=0, seed=1, threads=0, out=None, resume=False, plots=None,
          progress=None, sync_interval=0.1, text=None):
    """A parameter study of the clearance actuator (as `hddyn sweep [FILE] --param KEY=SPEC ...`;
    docs/sweep.md): every point is the run `hddyn actuator FILE --set <set> --set <point>` makes.

    file: the base scenario (None: the built-in Table 2.1 default); text: the base scenario's INI
    text instead of a file (its errors are named "<string>:line"); set: {"section.key": value}
    overrides of the base; param: the swept keys, "KEY=SPEC" (list v1,v2,..., lin:a:b:n,
    log:a:b:n, normal:mean:sd, uniform:a:b), a list or one string; samples, seed: Monte Carlo
    draws per grid point; threads: OpenMP threads (0: OpenMP's default).
    out: the directory of the resume policy and the results (sweep.json, journal.*, then
    results.csv and the plots, as --out); resume=True continues the sweep in out. Without out
    the sweep runs in memory. plots: "max_abs_Eh,max_abs_Yp" or "none" (None: the default).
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
