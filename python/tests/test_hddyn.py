"""Tests of the Python package: each function against the theory or the thesis it
implements, the same numbers as the C library's own outputs, errors as exceptions with
file:line, Ctrl-C, and runs on several threads. Run by tests/cli/python_pkg.sh (build tree)
and tests/cli/install_tree.sh (installed tree) with Debian's /usr/bin/python3 -m pytest."""
import math
import os
import signal
import threading

import numpy as np
import pytest

import hddyn

SRC = os.environ.get("HDD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def test_actuator_no_clearance_is_sinusoidal():
    r = hddyn.actuator(set={"bearing.R": 0})
    s = r["summary"]
    assert s["vibration_type"] == "sinusoidal"
    assert s["impacts_per_rev"] == 0 and s["contact_fraction"] == 1.0
    h = r["history"]
    # 10 revolutions at dt = 1e-3 revolutions: 10001 rows from tau = 0 to 10
    assert len(h["tau"]) == 10001 and h["tau"][0] == 0 and h["tau"][-1] == pytest.approx(10)
    # E_h = (y_tr - y_h)/a with y_tr = S + sin(2 pi tau): the steady window's max |E_h|
    # is what the summary reports
    steady = h["tau"] >= 6 - 1e-12
    assert np.max(np.abs(h["Eh"][steady])) == pytest.approx(s["max_abs_Eh"], rel=1e-12)


def test_actuator_clearance_larger_error_and_events():
    r0 = hddyn.actuator(set={"bearing.R": 0}, history=False)["summary"]
    r = hddyn.actuator(set={"bearing.R": 0.1})
    s = r["summary"]
    assert "history" in r and s["events"] > 0 and s["onsets"] > 0
    assert s["max_abs_Eh"] > r0["max_abs_Eh"]
    ev = r["events"]
    assert len(ev["tau"]) == s["events"] and np.all(np.diff(ev["tau"]) >= 0)
    # onsets and separations alternate on the way in and out of contact
    assert abs(int(ev["onset"].sum()) - int((~ev["onset"]).sum())) <= 1


def test_actuator_file_and_set_agree():
    a = hddyn.actuator(os.path.join(SRC, "examples", "actuator", "base.ini"), history=False)["summary"]
    b = hddyn.actuator(history=False)["summary"]
    assert a == b


def test_spindle_table_4_2():
    s = hddyn.spindle()
    whirl = [19310, 57670, 94930, 129800, 160700, 186300, 205400, 217200]
    torsion = [1921, 5705, 9315, 12630, 15540, 17930, 19700, 20800]
    np.testing.assert_allclose(s["whirl_hz"], whirl, rtol=1e-3)
    np.testing.assert_allclose(s["torsion_hz"], torsion, rtol=1e-3)
    # mass-normalised shapes are orthogonal: with equal disk masses, phi^T phi = I / m
    phi = s["whirl_shapes"]
    g = phi.T @ phi
    np.testing.assert_allclose(g / g[0, 0], np.eye(8), atol=1e-10)


def test_modal_cantilever_euler_bernoulli():
    m = hddyn.modal(os.path.join(SRC, "examples", "modal", "cantilever_b31.inp"), modes=4)
    E, rho, L, a, b = 210e9, 7850.0, 1.0, 0.020, 0.010
    A = a * b
    f = []
    for I in (a * b**3 / 12, b * a**3 / 12):
        for bl in (1.8751, 4.6941):
            f.append(bl**2 / (2 * math.pi * L**2) * math.sqrt(E * I / (rho * A)))
    # 20 B31 elements: the second bending mode is 0.22 % low (discretisation, shear)
    np.testing.assert_allclose(np.sort(m["freq_hz"]), np.sort(f), rtol=3e-3)
    assert m["shapes"].shape == (4, 21, 6)
    assert np.all(m["shapes"][:, 0, :] == 0)  # clamped root
    assert np.max(m["residual"]) < 1e-10
    assert m["total_mass"] == pytest.approx(rho * A * L, rel=1e-12)


def test_errors_carry_file_and_line(tmp_path):
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.actuator(set={"bearing.zta": 1})
    assert e.value.exit_code == 2 and "zta" in str(e.value)
    bad = tmp_path / "bad.ini"
    bad.write_text("[bearing]\nR = 1e-3\nzeta = -1\n")
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.actuator(bad)
    assert e.value.exit_code == 2 and e.value.line == 3 and str(bad) in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.modal(os.path.join(SRC, "tests", "bad", "deck_dof_range.inp"))
    assert e.value.exit_code == 2 and e.value.line == 5
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.spindle(tmp_path / "missing.ini")
    assert "missing.ini" in str(e.value)


def test_threads_give_the_serial_answer():
    Rs = [0.0, 1e-3, 1e-2, 1e-1]
    serial = [hddyn.actuator(set={"bearing.R": R}, history=False)["summary"] for R in Rs]
    out = [None] * len(Rs)

    def run(i):
        out[i] = hddyn.actuator(set={"bearing.R": Rs[i]}, history=False)["summary"]

    ts = [threading.Thread(target=run, args=(i,)) for i in range(len(Rs))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert out == serial


def test_ctrl_c_stops_a_long_run():
    # a run of 2e5 revolutions takes minutes; SIGINT after 0.3 s must stop it promptly
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.actuator(set={"solver.revolutions": 200000}, history=False)
    timer.cancel()
    cause = e.value.__cause__  # stopped by the library's cancel flag, not run to the end
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1
