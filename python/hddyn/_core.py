"""What every binding module shares: the cffi handles, the error type, scenario building,
running C with Ctrl-C handled, and numpy views of arrays that live in C objects."""
import threading

import numpy as np

from ._hddyn import ffi, lib

RPM = np.pi / 30  # rad/s per rpm


class HddynError(Exception):
    """A libhddyn failure: .code (the library's status), .exit_code (as the CLI), .file,
    .line and the message as str(e)."""

    def __init__(self, code, message, file=None, line=0):
        super().__init__(message)
        self.code = code
        self.exit_code = lib.hdd_status_exit_code(code)
        self.file = file
        self.line = line


def _raise(rc, err):
    buf = ffi.new("char[]", 8192)  # holds any hdd_error: file (4096) + message (1024)
    lib.hdd_error_format(err, buf, len(buf))
    msg = ffi.string(buf).decode(errors="replace") or ffi.string(lib.hdd_strerror(rc)).decode()
    f = ffi.string(err.file).decode(errors="replace") or None
    raise HddynError(rc, msg, f, int(err.line))


def check(rc, err):
    if rc != 0:
        _raise(rc, err)


def new_err():
    e = ffi.new("hdd_error *")
    lib.hdd_error_clear(e)
    return e


def interruptible(fn, cancel, err=None):
    """Runs fn() (which calls into C; cffi releases the GIL for the call) on a worker thread,
    so that the calling thread can take Ctrl-C: it then sets *cancel, waits for the library
    to stop, and re-raises KeyboardInterrupt, whose __cause__ is the library's HddynError
    (HDD_EINTR: "interrupted") when the C code stopped on the flag (err: its hdd_error)."""
    box = {}
    done = threading.Event()  # not Thread.join: an interrupted join can leave is_alive() wrong (3.11)

    def run():
        try:
            box["rc"] = fn()
        except BaseException as e:  # pragma: no cover - passed to the caller
            box["exc"] = e
        finally:
            done.set()

    t = threading.Thread(target=run, daemon=True)
    t.start()
    try:
        while not done.wait(0.05):
            pass
    except KeyboardInterrupt as ki:
        cancel[0] = 1
        done.wait()
        rc = box.get("rc", 0)
        if rc and err is not None:
            try:
                _raise(rc, err)
            except HddynError as he:
                raise ki from he
        raise
    if "exc" in box:
        raise box["exc"]
    return box["rc"]


def cancel_flag():
    return ffi.new("hdd_cancel_flag *", 0)


def set_value(v):
    """A Python value as the text of a --set assignment."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple, np.ndarray)):
        return ", ".join(repr(float(x)) for x in v)
    return str(v)


def set_strings(overrides):
    return [f"{k}={set_value(v)}".encode() for k, v in (overrides or {}).items()]


def scenario(specs, nspecs, file, text, overrides, err, base=None):
    """A scenario over the key table: `base` (built-in scenario text), then the file, then
    text=, then the set= overrides, as the command applies them."""
    sc = ffi.new("hdd_scenario **")
    check(lib.hdd_scenario_create(specs, nspecs, sc, err), err)
    sc = ffi.gc(sc[0], lib.hdd_scenario_free)
    if base is not None and file is None:
        check(lib.hdd_scenario_load_string(sc, base[0], base[1], err), err)
    if file is not None:
        check(lib.hdd_scenario_load_file(sc, str(file).encode(), err), err)
    if text is not None:
        check(lib.hdd_scenario_load_string(sc, b"<string>", text.encode(), err), err)
    for a in set_strings(overrides):
        check(lib.hdd_scenario_set(sc, a, err), err)
    return sc


def family_scenario(specs, nspecs, file, text, overrides, err, default=None):
    """A scenario with families of sections ([disk.NAME] ...): the file or text= (neither:
    `default`, a (name, text) pair of cdata), then set=."""
    if file is not None and text is not None:
        raise TypeError("give file or text, not both (sections of a family are expanded as one source)")
    sets = set_strings(overrides)
    keep = [ffi.new("char[]", s) for s in sets]
    arr = ffi.new("char *[]", keep) if keep else ffi.NULL
    sc = ffi.new("hdd_scenario **")
    path = str(file).encode() if file is not None else (b"<string>" if text is not None else ffi.NULL)
    txt = text.encode() if text is not None else ffi.NULL
    if file is None and text is None and default is not None:
        path, txt = default
    check(lib.hdd_scenario_create_families(specs, nspecs, path, txt, arr, len(sets), sc, err), err)
    return ffi.gc(sc[0], lib.hdd_scenario_free)


def owned(ptr, free):
    return ffi.gc(ptr, free)


class _View:
    """An array interface over memory a C object owns; holding `owner` keeps it alive as long
    as a numpy array made from this view (numpy keeps the view as the array's base)."""

    def __init__(self, ptr, shape, typestr, owner, strides=None):
        self.owner = owner
        self.__array_interface__ = {
            "data": (int(ffi.cast("uintptr_t", ptr)), True),  # read-only
            "shape": tuple(int(s) for s in shape),
            "typestr": typestr,
            "strides": strides,
            "version": 3,
        }


def view(ptr, shape, owner, dtype="f8", strides=None):
    """A read-only numpy array over C memory without a copy (owner: the cdata that frees it)."""
    if isinstance(shape, int):
        shape = (shape,)
    if any(int(s) == 0 for s in shape) or ptr == ffi.NULL:
        return np.zeros(shape, dtype=dtype)
    return np.asarray(_View(ptr, shape, "<" + dtype, owner, strides))


def copy(ptr, n, dtype="f8"):
    """A copy of n values (for small arrays that belong to a stack struct or a short-lived object)."""
    if n == 0 or ptr == ffi.NULL:
        return np.zeros(0, dtype=dtype)
    size = np.dtype(dtype).itemsize
    return np.frombuffer(ffi.buffer(ptr, n * size), dtype=dtype).copy()


def text(p):
    return ffi.string(p).decode(errors="replace") if p != ffi.NULL else None



def write_out(write, job, out, err):
    """Writes the command's files of `job` into the directory `out` (as the command's --out:
    every file to a temporary name, renamed when all are written), when out is not None."""
    if out is None:
        return
    os_ = ffi.new("hdd_outset **")
    check(lib.hdd_outset_create(str(out).encode(), os_, err), err)
    os_ = ffi.gc(os_[0], lib.hdd_outset_free)
    check(write(job, os_, err), err)
    check(lib.hdd_outset_commit(os_, err), err)


def make_run_write(kind, create, out, err, extra=(), lock=None):
    """The life of a job without a progress callback: create(jobp, err) makes hdd_<kind>_job
    (owned by the garbage collector from then on), hdd_<kind>_job_run(job, cancel, *extra, err)
    runs it with Ctrl-C (under `lock` when given), and its files go to `out` (write_out).
    Returns the job."""
    jp = ffi.new(f"hdd_{kind}_job **")
    check(create(jp, err), err)
    job = ffi.gc(jp[0], getattr(lib, f"hdd_{kind}_job_free"))
    cancel = cancel_flag()
    run = getattr(lib, f"hdd_{kind}_job_run")
    if lock is None:
        rc = interruptible(lambda: run(job, cancel, *extra, err), cancel, err)
    else:
        with lock:
            rc = interruptible(lambda: run(job, cancel, *extra, err), cancel, err)
    check(rc, err)
    write = getattr(lib, f"hdd_{kind}_job_write", None)
    if write is not None:
        write_out(write, job, out, err)
    return job


def category_labels(metric):
    """The labels of a category metric (hdd_sweep_metric), in the order of their indices."""
    return [text(metric.categories[q]) for q in range(metric.ncategories)]


def metric_columns(results, model, owner):
    """The metric columns of sweep results (an hdd_sweep_results and its hdd_sweep_model) as
    {name: column}: a read-only view of the C table per metric, a category metric as its
    labels (None where the point failed or has none). Returns (columns, table)."""
    n, nm = results.npoints, results.nmetrics
    table = strides_view(results.metrics, (n, nm), (nm, 1), owner)
    cols = {}
    for k in range(nm):
        mt = model.metrics[k]
        col = table[:, k]
        if mt.kind == lib.HDD_METRIC_CATEGORY:
            cats = category_labels(mt)
            col = np.array([cats[int(v)] if results.status[i] == 0 and v == v else None for i, v in enumerate(col)],
                           dtype=object)
        cols[text(mt.name)] = col
    return cols, table


def progress_call(ud, done, total):
    """The body of every C job's progress callback (the extern "Python" functions of the
    modules, called on the calling thread or a worker; cffi takes the GIL): calls the user's
    function, stops the run when it returns False, and keeps an exception to raise after it."""
    st = ffi.from_handle(ud)
    if st["error"] is not None:
        return
    try:
        if st["fn"](int(done), int(total)) is False:  # returning False stops the run
            st["cancel"][0] = 1
    except BaseException as e:  # kept, the run is stopped, raised after it
        st["error"] = e
        st["cancel"][0] = 1


def strides_view(ptr, shape, strides_items, owner, dtype="f8"):
    """A view with strides given in items (for the column-major layouts of the C results)."""
    size = np.dtype(dtype).itemsize
    return view(ptr, shape, owner, dtype, tuple(int(s) * size for s in strides_items))


def run_job(kind, file, text, sets, opts, progress, err):
    """Create the `kind` job (hdd_<kind>_job) from a file or INI text, run it with the Python
    progress callback and Ctrl-C, and return the job (owned by the garbage collector)."""
    keep_sets = [ffi.new("char[]", s) for s in sets]
    arr = ffi.new("char *[]", keep_sets) if keep_sets else ffi.NULL
    job = ffi.new(f"hdd_{kind}_job **")
    if text is not None:
        check(getattr(lib, f"hdd_{kind}_job_create_text")(b"<string>", text.encode(), arr, len(sets), opts, job, err), err)
    else:
        fp = str(file).encode() if file is not None else ffi.NULL
        check(getattr(lib, f"hdd_{kind}_job_create")(fp, arr, len(sets), opts, job, err), err)
    job = ffi.gc(job[0], getattr(lib, f"hdd_{kind}_job_free"))
    run_created_job(kind, job, progress, err)
    return job


def run_created_job(kind, job, progress, err):
    """Run a `kind` job made by the caller (hdd_<kind>_job_run) with the Python progress
    callback and Ctrl-C, as run_job does."""
    cancel = cancel_flag()
    st = {"fn": progress, "cancel": cancel, "error": None}
    handle = ffi.new_handle(st)
    cb = getattr(lib, f"hdd_py_{kind}_progress") if progress is not None else ffi.NULL
    run = getattr(lib, f"hdd_{kind}_job_run")
    rc = interruptible(lambda: run(job, cancel, cb, handle, err), cancel, err)
    if st["error"] is not None:
        raise st["error"]
    check(rc, err)
