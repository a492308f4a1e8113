"""hddyn.rotor against `hddyn rotor`'s files (campbell.csv, critical_speeds.csv,
unbalance.csv, summary.json: the same numbers to the last digit written), against Friswell's
example 5.9.1, the closed-form torsional and axial modes of a clamped shaft, and the
unbalance response against the dynamic-stiffness equation; the FDB spindle's onset of
instability; errors, threads, Ctrl-C."""
import math
import os
import signal
import threading

import numpy as np
import pytest

import hddyn
from conftest import floats, on_threads, read_csv, read_json, src

FRISWELL = src("examples", "rotor", "friswell_5_9_1.ini")
FDB = src("examples", "rotor", "fdb_spindle.ini")
FDB_SHORT = {"analysis.speed_range_rpm": [1200, 60000, 25], "response.speed_range_rpm": [1200, 12000, 4],
             "output.plots": "none"}


@pytest.fixture(scope="module")
def friswell():
    return hddyn.rotor(FRISWELL, shapes=True)


def test_friswell_matches_cli(friswell, cli):
    d = cli("rotor", FRISWELL, "--set", "output.plots=none")
    r = friswell
    cb = r["campbell"]
    rows = read_csv(d / "campbell.csv")
    keep = cb["branch"] > 0  # every speed has its six modes here
    assert keep.all()
    np.testing.assert_array_equal(np.repeat(cb["speed_rpm"], 6), floats(rows["speed_rpm"]))
    for col in ("wn_hz", "wd_hz", "damping_ratio", "log_dec"):
        np.testing.assert_array_equal(cb[col].ravel(), floats(rows[col]), err_msg=col)
    assert list(cb["branch"].ravel()) == [int(x) for x in rows["branch"]]
    assert list(cb["whirl"].ravel()) == rows["whirl"]
    cs = read_csv(d / "critical_speeds.csv")
    np.testing.assert_array_equal(r["critical_speeds"]["speed_rpm"], floats(cs["speed_rpm"]))
    assert list(r["critical_speeds"]["whirl"]) == cs["whirl"]
    u = read_csv(d / "unbalance.csv")
    ub = r["unbalance"]
    sel = ub["input_node"]
    for col in ("amp_x_m", "amp_y_m", "major_m", "minor_m", "phase_x_deg", "phase_y_deg"):
        np.testing.assert_allclose(ub[col][:, sel].ravel(), floats(u[col]), rtol=1e-14, atol=1e-300, err_msg=col)
    j = read_json(d / "summary.json")
    assert r["first_forward_critical_rpm"] == j["first_forward_critical_rpm"]
    assert r["stability"]["onset_rpm"] is None and j["stability"]["onset_rpm"] is None
    assert r["model"]["mass_kg"] == j["model"]["mass_kg"] and r["max_residual"] == j["analysis_range"]["max_residual"]


def test_friswell_book_values(friswell):
    # Friswell et al. (2010) example 5.9.1: whirl frequencies (rad/s) at 0 and 4000 rpm, as
    # printed to two decimals (716.786 is printed 716.78)
    wd = friswell["campbell"]["wd_hz"] * 2 * math.pi
    s = friswell["campbell"]["speed_rpm"]
    assert s[0] == 0 and s[-1] == 4000
    np.testing.assert_allclose(wd[0], [86.66, 86.66, 274.31, 274.31, 716.78, 716.78], atol=0.01)
    np.testing.assert_allclose(wd[-1], [85.39, 87.80, 251.78, 294.71, 600.18, 827.08], atol=0.01)
    # shapes: unit 2-norm; a gyroscopic pair splits into a backward and a forward whirl
    sh = friswell["campbell"]["shapes"]
    np.testing.assert_allclose(np.linalg.norm(sh, axis=1), 1, rtol=1e-12)
    assert set(friswell["campbell"]["whirl"][-1, :2]) == {"backward", "forward"}


def test_unbalance_solves_the_dynamic_stiffness(friswell):
    # a circular orbit of an isotropic rotor: forward whirl of radius |U| = |V|, V = -i U
    ub = friswell["unbalance"]
    X = ub["X"]
    U, V = X[:, :, 0], X[:, :, 1]
    np.testing.assert_allclose(V, -1j * U, rtol=1e-9, atol=1e-12 * np.abs(U).max())
    np.testing.assert_allclose(ub["major_m"], np.abs(U), rtol=1e-9)
    # far below the first critical speed the response is quasi-static: me W^2 / k_rotor grows as W^2
    lo = ub["speed_rpm"][:2]
    a = np.abs(U[:2, 2])
    assert a[1] / a[0] == pytest.approx((lo[1] / lo[0]) ** 2, rel=0.05)


def test_torsion_and_axial_closed_form():
    text = ("[rotor]\nnodes_z = 0, 1\nouter_diameter = 0.05\nrefine = 40\ntorsion = true\n"
            "[support.base]\nnode = 0\n[analysis]\nspeeds_rpm = 0, 1000\nmodes = 3\n[output]\nplots = none\n")
    r = hddyn.rotor(text=text)
    for name, mod in (("torsion_hz", 81.2e9), ("axial_hz", 211e9)):
        f = r[name]
        assert len(f) == 3
        for k in range(3):
            exact = (2 * k + 1) / 4 * math.sqrt(mod / 7810)  # clamped-free bar, L = 1 m
            assert 0 < f[k] / exact - 1 < 1.5 * ((2 * k + 1) * math.pi / 80) ** 2 / 12
    assert hddyn.rotor(text=text.replace("torsion = true\n", ""))["torsion_hz"] is None


def test_fdb_onset_of_oil_whirl(cli):
    r = hddyn.rotor(FDB, set=FDB_SHORT)
    st = r["stability"]
    assert st["onset_rpm"] is not None and 7200 < st["onset_rpm"] < 60000
    args = ["rotor", FDB]
    for k, v in FDB_SHORT.items():
        args += ["--set", f"{k}={hddyn._core.set_value(v)}"]
    j = read_json(cli(*args) / "summary.json")
    assert st["onset_rpm"] == j["stability"]["onset_rpm"] and st["branch"] == j["stability"]["branch"]
    # above the onset the branch whirls forward at half the running speed with negative damping
    cb = r["campbell"]
    above = cb["speed_rpm"] > st["onset_rpm"]
    col = cb["branch"][above] == st["branch"]
    assert col.any()
    assert np.all(cb["damping_ratio"][above][col] < 0)
    ratio = cb["wd_hz"][above][col] * 60 / np.repeat(cb["speed_rpm"][above], col.sum(axis=1))
    np.testing.assert_allclose(ratio, 0.5, atol=0.02)


def test_errors_name_file_and_line(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text(open(FRISWELL).read().replace("node = 4\n", "node = 40\n"))
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.rotor(bad)
    assert e.value.exit_code == 2 and e.value.file == str(bad) and e.value.line > 0 and "40" in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.rotor(FRISWELL, set={"analysis.modez": 3})
    assert e.value.exit_code == 2 and "modez" in str(e.value)
    with pytest.raises(TypeError):
        hddyn.rotor(FRISWELL, text="[rotor]\n")


def test_two_threads_give_the_serial_answer():
    sets = [{"analysis.modes": 4, "output.plots": "none"}, dict(FDB_SHORT)]
    files = [FRISWELL, FDB]
    jobs = [lambda i=i: hddyn.rotor(files[i], set=sets[i])["campbell"]["wd_hz"] for i in range(2)]
    serial = [j() for j in jobs]
    for a, b in zip(on_threads(jobs), serial):
        np.testing.assert_array_equal(a, b)


def test_default_is_the_thesis_spindle():
    r = hddyn.rotor(set={"analysis.speed_range_rpm": [0, 10000, 3], "output.plots": "none"})
    assert r["model"]["nodes"] > 2 and r["campbell"]["wd_hz"].shape[0] == 3


def test_ctrl_c_stops_a_long_campbell():
    # 20000 speeds of the FDB spindle take well over a minute; SIGINT after 0.5 s stops it
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.rotor(FDB, set=dict(FDB_SHORT, **{"analysis.speed_range_rpm": [1200, 60000, 20000]}))
    timer.cancel()
    cause = e.value.__cause__
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1
