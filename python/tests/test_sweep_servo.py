"""hddyn.sweep of a servo scenario (a file with a [plant] section), as `hddyn sweep FILE`: the
table equals the CLI's results.csv bit for bit (nominal case and --models all), every point
is the hddyn.servo run of the same settings (the mean and worst over the family recomputed
from its per-case budget and margins), an unstable point fails with status "unstable", bad
files and points raise with file:line, and the progress callback and Ctrl-C stop the sweep,
which then resumes from its journal to the same table."""
import os
import signal
import threading

import numpy as np
import pytest

import hddyn
from conftest import floats, read_csv, src

THESIS = src("examples", "servo", "thesis.ini")
IEEJ = src("examples", "servo", "ieej_v1.ini")
# the thesis servo at 12 revolutions: the pivot clearance x the notch frequency; the notch
# moved off the coupled 939 Hz mode leaves the loop in contact unstable (2 failed points)
NOMINAL = ["pivot.r=0,1e-8", "notch.freq_hz=939,2500"]
# the IEEJ benchmark's family reduced to its three loop gains (1, 1.1, 0.9), 5 revolutions
FAMILY = {"servo.revolutions": 5, "plant.dF_pct": [0] * 7, "plant.dG_pct": [0] * 7}
KPS = "plant.kp=3.744882e9,3.3e9"


def cli_args(file, params, sets, *extra):
    args = ["sweep", file, *extra]
    for p in params:
        args += ["--param", p]
    for k, v in sets.items():
        args += ["--set", f"{k}={hddyn._core.set_value(v)}"]
    return args


def same_as_csv(res, path):
    """Every column of results.csv equals the returned one (numbers bitwise: the CSV holds the
    shortest round-trip form)."""
    csv_ = read_csv(path)
    assert list(res) == list(csv_), (list(res), list(csv_))
    for col, v in csv_.items():
        got = res[col]
        if got.dtype == object:
            assert list(got) == v, col
        else:
            np.testing.assert_array_equal(got, floats(v), err_msg=col)


def test_nominal_matches_cli(cli, tmp_path):
    sets = {"servo.revolutions": 12}
    r = hddyn.sweep(THESIS, param=NOMINAL, set=sets, threads=2, plots="none", out=tmp_path / "py")
    assert r["npoints"] == 4 and r["nfailed"] == 2
    res = r["results"]
    assert list(res["status"]) == ["ok", "unstable", "ok", "unstable"]
    assert np.isnan(r["metrics"][[1, 3]]).all() and (res["stable"][[0, 2]] == 1).all()
    d = cli(*cli_args(THESIS, NOMINAL, sets, "-j", "2", "--plot", "none"), codes=(1,))
    same_as_csv(res, d / "results.csv")
    assert (tmp_path / "py" / "results.csv").read_text() == (d / "results.csv").read_text()
    # a point is the nominal servo run of the same settings
    for i in (0, 2):
        s = hddyn.servo(THESIS, set=dict(sets, **{"pivot.r": res["pivot.r"][i], "notch.freq_hz": 939,
                                                  "output.plots": "none"}))
        for k in ("rpe_pp_nm", "nrpe_3sigma_nm", "rpe_pp_pct", "nrpe_3sigma_pct"):
            assert res[k][i] == pytest.approx(s["budget"][k][0], rel=1e-14), k
        assert res["gain_margin_db"][i] == s["margins"]["gain_margin_db"][0]
        assert res["phase_margin_deg"][i] == s["margins"]["phase_margin_deg"][0]


def test_models_all_matches_cli_and_the_family(cli):
    r = hddyn.sweep(IEEJ, models="all", param=KPS, set=FAMILY, threads=2)
    res = r["results"]
    want = ["point", "plant.kp"] + [m + s for m in ("rpe_pp_nm", "nrpe_3sigma_nm", "total_3sigma_nm", "rpe_pp_pct",
                                                    "nrpe_3sigma_pct", "total_3sigma_pct", "nrpe_3sigma_pred_nm")
                                    for s in ("_mean", "_worst")] + \
        ["gain_margin_db_worst", "phase_margin_deg_worst", "peak_sensitivity_db_worst", "stable", "nrpe_worst_case",
         "cases", "status"]
    assert list(res) == want and r["nfailed"] == 0 and list(res["cases"]) == [3, 3]
    same_as_csv(res, cli(*cli_args(IEEJ, [KPS], FAMILY, "--models", "all", "-j", "2", "--plot", "none"))
                / "results.csv")
    # the mean and worst of each point against the servo run of the whole family
    for i, kp in enumerate((3.744882e9, 3.3e9)):
        s = hddyn.servo(IEEJ, set=dict(FAMILY, **{"plant.kp": kp, "output.plots": "none"}), models="all")
        b, m = s["budget"], s["margins"]
        for q in ("rpe_pp_pct", "nrpe_3sigma_pct", "rpe_pp_nm", "nrpe_3sigma_nm"):
            v = list(b[q])
            assert res[q + "_mean"][i] == pytest.approx(sum(v) / len(v), rel=1e-13), q
            assert res[q + "_worst"][i] == pytest.approx(max(v), rel=1e-13), q
        assert res["nrpe_worst_case"][i] == b["case"][int(np.argmax(b["nrpe_3sigma_pct"]))]
        assert res["gain_margin_db_worst"][i] == min(m["gain_margin_db"])
        assert res["phase_margin_deg_worst"][i] == min(m["phase_margin_deg"])
        assert res["peak_sensitivity_db_worst"][i] == max(m["peak_sensitivity_db"])
    # --models nominal is case 1 of the family
    n = hddyn.sweep(IEEJ, models="nominal", param=KPS, set=FAMILY)["results"]
    s = hddyn.servo(IEEJ, set=dict(FAMILY, **{"plant.kp": 3.3e9, "output.plots": "none"}), models="all")
    assert n["nrpe_3sigma_pct"][1] == pytest.approx(s["budget"]["nrpe_3sigma_pct"][0], rel=1e-14)


def test_bad_servo_file_and_points(tmp_path):
    bad = tmp_path / "bad.ini"
    bad.write_text(open(IEEJ).read().replace("rpm = 7200", "rpm = -1"))
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(bad, param=KPS, models="all")
    assert e.value.exit_code == 2 and e.value.file == str(bad) and e.value.line == 9
    assert str(e.value).startswith(f"{bad}:9:")
    # a servo key the actuator does not know is taken; a key the servo does not know is refused
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(THESIS, param="bearing.R=0.01,0.02")
    assert e.value.exit_code == 2 and "bearing" in str(e.value)
    # a point the servo refuses (a notch above the Nyquist frequency) stops it before anything runs
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(THESIS, param="notch.freq_hz=939,1e6", out=tmp_path / "n")
    assert e.value.exit_code == 2 and e.value.file == "--param" and "point 1" in str(e.value)
    assert not (tmp_path / "n").exists()
    with pytest.raises(ValueError):
        hddyn.sweep(THESIS, param=NOMINAL, models="some")
    with pytest.raises(TypeError):  # --models needs a servo file
        hddyn.sweep(param="bearing.R=0.01,0.02", models="all")
    with pytest.raises(TypeError):  # a servo scenario is swept from a file
        hddyn.sweep(text=open(THESIS).read(), param=NOMINAL)


# 30 points of 60 revolutions of the thesis servo: about 2 s on one thread
LONG = {"param": "pivot.r=lin:0:1e-8:30", "set": {"servo.revolutions": 60}, "threads": 1}


@pytest.fixture(scope="module")
def long_whole():
    return hddyn.sweep(THESIS, **LONG)


def test_progress_stop_and_resume(tmp_path, long_whole):
    seen = []

    def stop_early(done, total):
        seen.append((done, total))
        return done == 0

    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(THESIS, out=tmp_path / "s", progress=stop_early, sync_interval=0, **LONG)
    assert e.value.exit_code == 1 and "interrupt" in str(e.value)
    assert seen[0] == (0, 30) and 0 < seen[-1][0] < 30
    r = hddyn.sweep(THESIS, out=tmp_path / "s", resume=True, **LONG)
    assert seen[-1][0] <= r["resumed"] < 30
    np.testing.assert_array_equal(r["metrics"], long_whole["metrics"])


def test_ctrl_c_stops_and_resumes(tmp_path, long_whole):
    # SIGINT after 0.5 s: the points in flight finish and are journaled, the rest do not run
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.sweep(THESIS, out=tmp_path / "c", sync_interval=0, **LONG)
    timer.cancel()
    cause = e.value.__cause__
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1 and "interrupted" in str(cause)
    assert not (tmp_path / "c" / "results.csv").exists()
    r = hddyn.sweep(THESIS, out=tmp_path / "c", resume=True, **LONG)
    assert r["resumed"] < 30
    np.testing.assert_array_equal(r["metrics"], long_whole["metrics"])
