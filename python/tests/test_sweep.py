"""hddyn.sweep: every point is the actuator run of the same settings (hddyn.actuator), the
table equals `hddyn sweep`'s results.csv, the progress callback sees the points finish and can
stop the sweep, which then resumes from its journal to the same table; threads do not change
a number; Monte Carlo draws as the CLI's; errors."""
import numpy as np
import pytest

import hddyn
from conftest import floats, read_csv

RS = [0.0, 1e-3, 1e-2, 1e-1]
PARAM = "bearing.R=" + ",".join(repr(r) for r in RS)


def test_points_are_actuator_runs():
    r = hddyn.sweep(param=PARAM, set={"solver.revolutions": 8})
    res = r["results"]
    assert r["npoints"] == 4 and r["nfailed"] == 0 and list(res["bearing.R"]) == RS
    for i, R in enumerate(RS):
        s = hddyn.actuator(set={"solver.revolutions": 8, "bearing.R": R}, history=False)["summary"]
        for k in ("max_abs_Eh", "max_abs_Yp", "impacts_per_rev", "contact_fraction"):
            assert res[k][i] == s[k], (k, R)
        assert res["vibration_type"][i] == s["vibration_type"] and res["status"][i] == "ok"
    assert not r["metrics"].flags.writeable  # a view of the job's table


def test_matches_cli_and_threads(cli, tmp_path):
    p = "bearing.R=log:1e-4:1e-1:6"
    r1 = hddyn.sweep(param=p, threads=1, out=tmp_path / "py")
    r2 = hddyn.sweep(param=p, threads=2)
    np.testing.assert_array_equal(r1["metrics"], r2["metrics"])
    csv_ = read_csv(cli("sweep", "--param", p, "-j", "2") / "results.csv")
    for col, v in csv_.items():
        got = r1["results"][col]
        if got.dtype == object:
            assert list(got) == v, col
        else:
            np.testing.assert_array_equal(got, floats(v), err_msg=col)
    assert (tmp_path / "py" / "results.csv").read_text() == (tmp_path / "out" / "results.csv").read_text()


def test_progress_stop_and_resume(tmp_path):
    # 20 points of 1000 revolutions (~50 ms each): the callback comes every 0.2 s
    p, base = "bearing.R=lin:0:0.05:20", {"solver.revolutions": 1000}
    whole = hddyn.sweep(param=p, set=base, threads=1)
    seen = []

    def stop_early(done, total):
        seen.append((done, total))
        return done == 0  # False at the first report after a point finished: stop

    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(param=p, set=base, threads=1, out=tmp_path / "s", progress=stop_early, sync_interval=0)
    assert e.value.exit_code == 1 and "interrupt" in str(e.value)
    assert seen[0] == (0, 20) and all(t == 20 for _, t in seen) and 0 < seen[-1][0] < 20
    calls = []
    r = hddyn.sweep(param=p, set=base, threads=1, out=tmp_path / "s", resume=True, progress=lambda d, t: calls.append(d))
    assert seen[-1][0] <= r["resumed"] < 20 and calls[-1] == 20 and calls == sorted(calls)
    np.testing.assert_array_equal(r["metrics"], whole["metrics"])


def test_a_raising_callback_stops_and_raises():
    class Stop(Exception):
        pass

    def boom(done, total):
        raise Stop()

    with pytest.raises(Stop):
        hddyn.sweep(param="bearing.R=lin:0:0.05:8", threads=1, progress=boom)


def test_monte_carlo_matches_cli(cli):
    args = ["bearing.zeta=normal:0.3:0.01", "bearing.R=0.01,0.1"]
    r = hddyn.sweep(param=args, samples=3, seed=7)
    assert r["npoints"] == 6
    cmd = ["sweep", "--samples", "3", "--seed", "7"]
    for a in args:
        cmd += ["--param", a]
    csv_ = read_csv(cli(*cmd) / "results.csv")
    np.testing.assert_array_equal(r["results"]["bearing.zeta"], floats(csv_["bearing.zeta"]))
    np.testing.assert_array_equal(r["results"]["max_abs_Eh"], floats(csv_["max_abs_Eh"]))
    # common random numbers: the same draws at both clearances
    z = r["results"]["bearing.zeta"]
    np.testing.assert_array_equal(z[:3], z[3:])


def test_errors():
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(param="bearing.R=lin:0:1")
    assert e.value.exit_code == 2 and e.value.file == "--param"
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(param="bearing.Rx=1,2")
    assert e.value.exit_code == 2 and "Rx" in str(e.value)
    with pytest.raises(TypeError):
        hddyn.sweep()


def test_text_is_the_file(tmp_path):
    # the base scenario as text: the same sweep (table and sweep.json identity) as from a file
    # holding it; a bad line is named "<string>:line", as a file's is named FILE:line
    text = "# base\n[solver]\nrevolutions = 6\n[bearing]\nzeta = 0.1\n"
    f = tmp_path / "base.ini"
    f.write_text(text)
    p = "bearing.R=0,1e-3,1e-1"
    a = hddyn.sweep(file=f, param=p, out=tmp_path / "f")
    b = hddyn.sweep(text=text, param=p, out=tmp_path / "t")
    np.testing.assert_array_equal(a["metrics"], b["metrics"])
    assert list(b["results"]["vibration_type"]) == list(a["results"]["vibration_type"])
    assert (tmp_path / "f" / "results.csv").read_text() == (tmp_path / "t" / "results.csv").read_text()
    s = hddyn.actuator(set={"solver.revolutions": 6, "bearing.zeta": 0.1, "bearing.R": 1e-1}, history=False)["summary"]
    assert b["results"]["max_abs_Eh"][2] == s["max_abs_Eh"]
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.sweep(text="[solver]\nrevolutions = 6\n[bearing]\nzeta = x\n", param=p)
    assert e.value.exit_code == 2 and e.value.file == "<string>" and e.value.line == 4
    assert str(e.value).startswith("<string>:4:")
    with pytest.raises(TypeError):
        hddyn.sweep(file=f, text=text, param=p)
