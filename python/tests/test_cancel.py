"""Ctrl-C and the cancel flag for the jobs whose _run took no flag before (docs/api.md rule 5):
every wrapper hands the C run the flag that Ctrl-C sets (a flag set before the run gives the
library's "interrupted" error, exit code 1, and no out= files), the C functions take it as their
second parameter, and SIGINT during a long identify stops the fit at the next model order
(KeyboardInterrupt whose __cause__ is the library's error)."""
import os
import signal
import threading

import numpy as np
import pytest

import hddyn
from hddyn import _core
from hddyn._core import ffi, lib
from test_ema import decks, random_test, synth  # noqa: F401  (fixtures and the deck helper)


@pytest.fixture
def preset_flag(monkeypatch):
    """Every run through _core.interruptible starts with its flag already set (as if Ctrl-C
    came before the C code polled it)."""
    real = _core.interruptible

    def preset(fn, cancel, err=None):
        cancel[0] = 1
        return real(fn, cancel, err)

    monkeypatch.setattr(_core, "interruptible", preset)


def _expect_interrupted(run, out):
    with pytest.raises(hddyn.HddynError) as e:
        run()
    assert e.value.exit_code == 1 and "interrupted" in str(e.value)
    assert not out.exists() or not any(out.iterdir())  # nothing written


def test_wrappers_pass_their_flag(preset_flag, tmp_path, synth, random_test):  # noqa: F811
    no = {"output.plots": "none"}
    _expect_interrupted(lambda: hddyn.spindle(set=no), tmp_path / "sp")
    _expect_interrupted(lambda: hddyn.servo(set={"servo.revolutions": 12, **no}, out=tmp_path / "sv"), tmp_path / "sv")
    _expect_interrupted(lambda: hddyn.frf(random_test["path"], ref="force@1z", set=no, out=tmp_path / "frf"),
                        tmp_path / "frf")
    _expect_interrupted(lambda: hddyn.identify(synth["path"], set=no, out=tmp_path / "id"), tmp_path / "id")
    a = tmp_path / "a.csv"
    a.write_text("mode,freq_hz,1z,2z,3z\n1,10,1,2,1\n2,30,1,0,-1\n")
    _expect_interrupted(lambda: hddyn.correlate(a, a, set=no, out=tmp_path / "co"), tmp_path / "co")
    true, wrong = decks(tmp_path)
    tgt = tmp_path / "t.csv"
    tgt.write_text("mode,freq_hz\n1,10\n")
    _expect_interrupted(lambda: hddyn.update(wrong, tgt, param="material.STEEL.E", set=no, out=tmp_path / "up"),
                        tmp_path / "up")


def test_runs_take_the_flag_second(synth):  # noqa: F811
    # the C signature the bindings were generated from: hdd_X_job_run(job, cancel, ...)
    for kind in ("spindle", "servo", "update", "frf", "identify", "correlate"):
        t = ffi.typeof(getattr(lib, f"hdd_{kind}_job_run"))
        assert t.args[1] == ffi.typeof("hdd_cancel_flag *"), (kind, ffi.getctype(t.args[1]))
    # a job driven through the C API as a C program would: a set flag, HDD_EINTR, no result
    err = _core.new_err()
    sc = _core.scenario(lib.hdd_identify_keys, lib.hdd_identify_nkeys, None, None, {"output.plots": "none"}, err)
    job = ffi.new("hdd_identify_job **")
    _core.check(lib.hdd_identify_job_create(sc, str(synth["path"]).encode(), job, err), err)
    job = ffi.gc(job[0], lib.hdd_identify_job_free)
    flag = _core.cancel_flag()
    flag[0] = 1
    assert lib.hdd_identify_job_run(job, flag, err) == lib.HDD_EINTR
    assert lib.hdd_identify_job_result(job) == ffi.NULL
    flag[0] = 0
    assert lib.hdd_identify_job_run(job, flag, err) == 0 and lib.hdd_identify_job_result(job) != ffi.NULL


def test_ctrl_c_stops_a_long_identify(tmp_path):
    # 8 FRFs on 1000 lines fitted at every order up to 400: the companion eigenproblems take
    # tens of seconds; SIGINT after 0.3 s stops the fit at the next model order
    f = 0.4 * np.arange(1, 1001)
    w = 2j * np.pi * f
    cols, head = [f], ["freq_hz"]
    for o in range(8):
        h = np.zeros(len(f), dtype=complex)
        for r in range(12):
            wr = 2 * np.pi * (20 + 30 * r)
            lam = -0.01 * wr + 1j * wr * np.sqrt(1 - 1e-4)
            R = np.sin((r + 1) * (o + 1) * 0.1) / (2j * lam.imag)
            h += R / (w - lam) + np.conj(R) / (w - np.conj(lam))
        cols += [h.real, h.imag]
        head += [f"H_{o + 1}z_1z_re", f"H_{o + 1}z_1z_im"]
    path = tmp_path / "frf.csv"
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(head), comments="", fmt="%.17g")
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.identify(path, set={"identify.order_min": 1, "identify.order_max": 400, "output.plots": "none"},
                       out=tmp_path / "id")
    timer.cancel()
    cause = e.value.__cause__  # the library stopped on the flag, it did not run to the end
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1 and "interrupted" in str(cause)
    assert not (tmp_path / "id").exists()
