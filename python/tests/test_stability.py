"""hddyn.stability: the map's values are the least damping ratios of the contact regime that a
modes-only run gives at each point, and change sign where the regime's eigenvalues cross the
imaginary axis; the modes are consistent (damping ratio -Re/|lambda|, frequencies from the
disk speed); at R = 0 the bearing never leaves contact, so the monodromy matrix is exp(A_c T)
and the Floquet multipliers are exp(lambda_i T), lambda_i the contact eigenvalues; the
bifurcation diagram's samples are the actuator run's state at whole revolutions; the vibration
map's points are hddyn.actuator runs; the files equal the command's; progress, stop and
Ctrl-C; errors name the text's line."""
import os
import signal
import threading

import numpy as np
import pytest

import hddyn
from conftest import floats, read_csv, read_json


def test_map_points_are_modes_runs():
    r = hddyn.stability(parts="map", map_x="servo.Omega2=5,20,40", map_y="servo.eta2=0,5.64,30")
    m = r["stability_map"]
    assert (m["x"], m["y"]) == ("servo.Omega2", "servo.eta2") and m["least_damping_ratio"].shape == (3, 3)
    assert not m["least_damping_ratio"].flags.writeable  # a view of the job's array
    assert r["orbit"] is None and r["bifurcation"] is None and r["vibration_map"] is None
    for i, w2 in enumerate(m["x_values"]):
        for j, e2 in enumerate(m["y_values"]):
            one = hddyn.stability(parts="modes", set={"servo.Omega2": w2, "servo.eta2": e2})
            assert m["least_damping_ratio"][i, j] == one["contact_least_damping_ratio"], (w2, e2)
            z = one["contact"]["damping_ratio"]
            assert one["contact_least_damping_ratio"] == z.min()
            # the sign of the least damping ratio is the sign of -max Re(lambda)
            assert np.sign(m["least_damping_ratio"][i, j]) == -np.sign(one["contact"]["eigenvalue"].real.max())


def test_modes_are_consistent():
    r = hddyn.stability(parts="modes")
    rev_s = 3000 / 60  # the base configuration's disk speed (disk.rpm = 3000), rev/s
    for regime in ("contact", "free_flight"):
        d = r[regime]
        lam = d["eigenvalue"]
        nz = np.abs(lam) > 1e-6 * np.abs(lam).max()
        np.testing.assert_allclose(d["freq_hz"][nz], np.abs(lam[nz]) * rev_s / (2 * np.pi), rtol=1e-12)
        np.testing.assert_allclose(d["damped_freq_hz"][nz], np.abs(lam[nz].imag) * rev_s / (2 * np.pi), rtol=1e-12)
        np.testing.assert_allclose(d["damping_ratio"][nz], -lam[nz].real / np.abs(lam[nz]), rtol=1e-12)
        assert np.isnan(d["damping_ratio"][~nz]).all()
        assert np.all(np.diff(d["freq_hz"]) <= 0)  # by natural frequency, descending
    # Table 2.1: 1200.6 Hz (zeta 0.032) and 198.8 Hz (0.500) in contact, 177.2 Hz and a rigid
    # drift (a double zero) in free flight (docs/theory.md 4.3)
    assert abs(r["contact"]["freq_hz"][0] - 1200.6) < 0.1 and abs(r["contact"]["freq_hz"][2] - 198.8) < 0.1
    assert abs(r["free_flight"]["freq_hz"][0] - 177.2) < 0.1
    assert np.count_nonzero(np.isnan(r["free_flight"]["damping_ratio"])) == 2


def test_floquet_at_no_clearance_is_the_contact_exponential():
    r = hddyn.stability(parts="orbit", set={"bearing.R": 0}, orbit_transient_revs=20)
    o = r["orbit"]
    assert o is not None and not r["orbit_failed"] and o["period_rev"] == 1 and o["stable"]
    T = o["period_rev"]
    want = np.exp(r["contact"]["eigenvalue"] * T)
    got = o["multipliers"]
    for w in want:  # each exp(lambda T) is a multiplier
        assert np.min(np.abs(got - w)) < 1e-9 * max(1.0, abs(w)), (w, got)
    np.testing.assert_allclose(np.sort(np.abs(np.linalg.eigvals(o["monodromy"]))), np.sort(np.abs(got)),
                               rtol=1e-9, atol=1e-15)
    assert o["max_modulus"] == pytest.approx(np.abs(got).max(), rel=1e-14) and o["residual"] <= 1e-10 * (1 + np.linalg.norm(o["z0"]))


def test_bifurcation_samples_are_the_run_at_whole_revolutions():
    trans, ns = 6, 3
    r = hddyn.stability(parts="bifurcation", bif="bearing.R=0,1e-3,1e-2", bif_transient_revs=trans,
                        bif_samples=ns, threads=2)
    b = r["bifurcation"]
    assert b["parameter"] == "bearing.R" and list(b["values"]) == [0, 1e-3, 1e-2] and b["Yp"].shape == (3, ns)
    assert list(b["status"]) == ["ok"] * 3
    for i, R in enumerate(b["values"]):
        h = hddyn.actuator(set={"bearing.R": R, "solver.revolutions": trans + ns - 1})["history"]
        for k in range(ns):
            row = np.argmin(np.abs(h["tau"] - (trans + k)))
            assert abs(h["tau"][row] - (trans + k)) < 1e-9
            assert abs(b["Yp"][i, k] - h["Yp"][row]) <= 1e-12 * max(1, abs(h["Yp"][row])), (R, k)
            assert abs(b["Eh"][i, k] - h["Eh"][row]) <= 1e-12 * max(1, abs(h["Eh"][row])), (R, k)
    # R = 0 is linear and stable: after the transient the samples repeat (a period-1 orbit)
    assert np.ptp(b["Yp"][0]) < 1e-3 * np.abs(b["Yp"][0]).max()


def test_vibration_map_points_are_actuator_runs():
    r = hddyn.stability(parts="vtype", vmap_x="bearing.R=0,1e-1", vmap_y="bearing.zeta=0.05,0.2", threads=2,
                        set={"solver.revolutions": 8})
    v = r["vibration_map"]
    assert v["vibration_type"].shape == (2, 2)
    pts = v["points"]
    for i in range(4):
        R, zeta = pts["bearing.R"][i], pts["bearing.zeta"][i]
        s = hddyn.actuator(set={"solver.revolutions": 8, "bearing.R": R, "bearing.zeta": zeta}, history=False)["summary"]
        assert pts["vibration_type"][i] == s["vibration_type"] and pts["max_abs_Eh"][i] == s["max_abs_Eh"]
        ix, iy = list(v["x_values"]).index(R), list(v["y_values"]).index(zeta)
        assert v["vibration_type"][ix, iy] == s["vibration_type"]
    assert v["vibration_type"][0, 0] == "sinusoidal"  # R = 0: always in contact


def test_files_match_cli(cli, tmp_path):
    opts = dict(parts="modes,map,bifurcation", map_x="servo.Omega2=lin:2:40:4", map_y="servo.eta2=0,30",
                bif="bearing.R=0,1e-3", bif_transient_revs=4, bif_samples=2)
    r = hddyn.stability(out=tmp_path / "py", **opts)
    d = cli("stability", "--parts", "modes,map,bifurcation", "--map-x", opts["map_x"], "--map-y", opts["map_y"],
            "--bif", opts["bif"], "--bif-transient", "4", "--bif-samples", "2")
    for f in ("modes.csv", "stability_map.csv", "bifurcation.csv", "summary.json"):
        assert (tmp_path / "py" / f).read_text() == (d / f).read_text(), f
    csv_ = read_csv(d / "stability_map.csv")
    least = r["stability_map"]["least_damping_ratio"]
    xs, ys = list(r["stability_map"]["x_values"]), list(r["stability_map"]["y_values"])
    for x, y, z in zip(floats(csv_["servo.Omega2"]), floats(csv_["servo.eta2"]), floats(csv_["least_damping_ratio"])):
        assert least[xs.index(x), ys.index(y)] == z
    assert read_json(d / "summary.json")["contact_least_damping_ratio"] == pytest.approx(
        r["contact_least_damping_ratio"], rel=1e-8)


def test_progress_and_stop():
    seen = []
    opts = dict(parts="map,bifurcation", map_x="servo.Omega2=2,40", map_y="servo.eta2=0,30",
                bif="bearing.R=lin:0:0.01:6", bif_transient_revs=200, bif_samples=2, threads=1)
    hddyn.stability(progress=lambda d, t: seen.append((d, t)), **opts)
    assert seen[0] == (0, 10) and seen[-1] == (10, 10) and all(t == 10 for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.stability(progress=lambda d, t: False, **opts)
    assert e.value.exit_code == 1 and "interrupt" in str(e.value)

    class Stop(Exception):
        pass

    def boom(d, t):
        raise Stop()

    with pytest.raises(Stop):
        hddyn.stability(progress=boom, **opts)


def test_ctrl_c_stops_a_long_diagram():
    # 400 points of 2000 revolutions take minutes; SIGINT after 0.5 s must stop them promptly
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.stability(parts="bifurcation", bif="bearing.R=lin:0:0.01:400", bif_transient_revs=2000, threads=1)
    timer.cancel()
    cause = e.value.__cause__
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1 and "interrupted" in str(cause)


def test_text_and_errors(tmp_path):
    text = "[bearing]\nR = 1e-3\n"
    a = hddyn.stability(parts="modes", text=text)
    f = tmp_path / "s.ini"
    f.write_text(text)
    b = hddyn.stability(parts="modes", file=f)
    np.testing.assert_array_equal(a["contact"]["eigenvalue"], b["contact"]["eigenvalue"])
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.stability(parts="modes", text="[bearing]\n\nR = abc\n")
    assert e.value.exit_code == 2 and e.value.file == "<string>" and e.value.line == 3
    assert str(e.value).startswith("<string>:3:")
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.stability(parts="modes,foo")
    assert e.value.exit_code == 2 and "foo" in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.stability(map_x="solver.method=exact,cvode")
    assert e.value.exit_code == 2
