"""hddyn.spindle: whirl and torsion modes of the thesis's disk spindle (as `hddyn spindle`)."""
from . import _core as c
from ._core import ffi, lib


def spindle(file=None, set=None, text=None):
    """Whirl and torsion modes of the thesis's disk spindle (as `hddyn spindle`; thesis
    chapter 4, Table 4.2 by default). Returns a dict with whirl_hz, torsion_hz and the
    mass-normalised shapes (stations x modes) of each chain."""
    err = c.new_err()
    n = ffi.new("size_t *")
    specs = lib.hdd_py_spindle_keys(n)
    sc = c.scenario(specs, n[0], file, text, set, err)
    job = c.make_run_write("spindle", lambda jp, e: lib.hdd_spindle_job_create(sc, jp, e), None, err)
    out = {}
    for name, chain in (("whirl", lib.HDD_ROTOR_WHIRL), ("torsion", lib.HDD_ROTOR_TORSION)):
        md = lib.hdd_spindle_job_modes(job, chain)
        n = md.n
        out[name + "_hz"] = c.view(md.freq_hz, n, job)
        out[name + "_shapes"] = c.view(md.shapes, (n, n), job).T  # stored mode-major: shapes[mode][station]
    return out
