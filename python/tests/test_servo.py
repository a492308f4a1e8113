"""hddyn.servo against `hddyn servo`'s files for the same scenario (the same numbers to the
printed digits), against the benchmark's budget definitions recomputed from the returned PES
history, and the loop identities S = 1/(1 + L), S + T = 1; errors, threads, Ctrl-C."""
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import hddyn
from conftest import floats, g9, read_csv, read_json, src

# the IEEJ benchmark at 5 revolutions (the loop analysis dominates: ~1 s per case)
IEEJ = src("examples", "servo", "ieej_v1.ini")
SHORT = {"servo.revolutions": 5, "output.plots": "none"}


@pytest.fixture(scope="module")
def thesis():
    return hddyn.servo(set={"output.plots": "none"})


def test_default_matches_cli(thesis, cli):
    d = cli("servo", "--set", "output.plots=none")
    r = thesis
    b = read_csv(d / "budget.csv")
    for col, v in b.items():  # every column of budget.csv, to the last digit written
        np.testing.assert_array_equal(np.asarray(r["budget"][col], dtype=float), floats(v), err_msg=col)
    j = read_json(d / "summary.json")
    for q in ("rpe_pp_pct", "nrpe_3sigma_pct", "tpe_pp_pct", "pes_3sigma_pct"):
        assert g9(r["summary"][q]["mean"]) == j[q]["mean"] and r["summary"][q]["worst_case"] == j[q]["worst_case"]
    for k in ("plant_kind", "rpm", "sectors", "multirate", "revolutions", "skipped_samples",
              "revolutions_evaluated", "track_pitch_m", "unit", "cases"):
        assert r["summary"][k] == j[k], k
    for name, key in (("loop", "margins"), ("loop_free", "margins_free")):
        lp, jm = r[name], j[key]
        assert [g9(x) for x in lp["gain_crossovers"]["freq_hz"]] == jm["gain_crossovers_hz"]
        assert [g9(x) for x in lp["gain_crossovers"]["margin"]] == jm["phase_margins_deg"]
        assert [g9(x) for x in lp["phase_crossovers"]["freq_hz"]] == jm["phase_crossovers_hz"]
        assert [g9(x) for x in lp["phase_crossovers"]["margin"]] == jm["gain_margins_db"]
        assert g9(lp["peak_sensitivity_db"]) == jm["peak_sensitivity_db"] and lp["stable"] == jm["stable"]
        assert float(f"{lp['closed_loop_pole_modulus']:.12g}") == jm["closed_loop_pole_modulus"]
    m = read_csv(d / "margins.csv")
    for col in ("gain_margin_db", "phase_margin_deg", "crossover_hz", "peak_sensitivity_db"):
        assert [float(f"{x:.6g}") for x in r["margins"][col]] == floats(m[col]), col
    fr = read_csv(d / "freqresp.csv")
    # freqresp.csv has 10 significant digits
    assert [float(f"{x:.10g}") for x in r["freqresp"]["freq_hz"]] == floats(fr["freq_hz"])
    for name in ("plant", "controller", "open_loop"):
        mag = 20 * np.log10(np.abs(r["freqresp"][name]))
        np.testing.assert_allclose(mag, floats(fr[name + "_mag_db"]), rtol=1e-9, atol=1e-9, err_msg=name)
    p = read_csv(d / "pes.csv")
    for col in ("pes_m", "pes_track", "u", "y_track", "rro_track", "flutter_track", "noise_track", "force"):
        assert [float(f"{x:.9g}") for x in r["pes"][col]] == floats(p[col]), col
    rp = read_csv(d / "rpe.csv")
    np.testing.assert_array_equal(r["rpe"]["rpe_pct"], floats(rp["rpe_pct"]))


def budget_from_pes(pes, sectors, skip):
    """The benchmark's PES_PlotTD.m: whole revolutions after the skip, RPE per sector."""
    rd = (len(pes) - skip) // sectors
    x = np.asarray(pes[skip:skip + rd * sectors]).reshape(rd, sectors)
    rpe = x.mean(axis=0)
    return {"rpe_pp": rpe.max() - rpe.min(), "nrpe_3sigma": 3 * math.sqrt(np.mean(x.var(axis=0, ddof=1))),
            "tpe_pp": x.max() - x.min(), "pes_3sigma": 3 * x.std(ddof=1)}


def test_budget_is_the_benchmarks_definition(thesis):
    r = thesis
    s = r["summary"]
    got = budget_from_pes(r["pes"]["pes"], s["sectors"], s["skipped_samples"])
    to_nm = r["pes"]["pes_m"][1] / r["pes"]["pes"][1] * 1e9
    for q, v in got.items():
        assert v * to_nm == pytest.approx(r["budget"][q + "_nm"][0], rel=1e-9), q
    # PES = plant output + RRO + flutter + noise, sample by sample (track units)
    h = r["pes"]
    np.testing.assert_allclose(h["pes_track"], h["y_track"] + h["rro_track"] + h["flutter_track"] + h["noise_track"],
                               rtol=0, atol=1e-12 * np.max(np.abs(h["pes_track"])))
    # the PES history is a view of the job's memory, not a copy
    assert not h["pes"].flags.writeable and h["pes"].base is not None


def test_loop_identities(thesis):
    fr = thesis["freqresp"]
    L, S, T = fr["open_loop"], fr["sensitivity"], fr["complementary"]
    np.testing.assert_allclose(S * (1 + L), 1, rtol=1e-10)
    np.testing.assert_allclose(S + T, 1, rtol=0, atol=1e-10)
    # at the gain crossover |L| = 1: the grid brackets it
    fc = thesis["loop"]["crossover_hz"]
    f = fr["freq_hz"]
    k = np.searchsorted(f, fc)
    assert abs(L[k - 1]) >= 1 >= abs(L[k]) or abs(L[k - 1]) <= 1 <= abs(L[k])
    assert thesis["loop"]["phase_margin_deg"] == pytest.approx(180 + np.angle(L[k], deg=True), abs=2)


def test_family_linear_plant_and_cli(cli):
    # the IEEJ plant family reduced to its three loop gains
    s = dict(SHORT, **{"plant.dF_pct": [0] * 7, "plant.dG_pct": [0] * 7})
    r = hddyn.servo(IEEJ, set=s, models="all", threads=2)
    assert r["summary"]["cases"] == 3 and list(r["budget"]["loopgain"]) == [1, 1.1, 0.9]
    args = ["servo", IEEJ, "--models", "all", "-j", "2"]
    for k, v in s.items():
        args += ["--set", f"{k}={hddyn._core.set_value(v)}"]
    b = read_csv(cli(*args) / "budget.csv")
    for col, v in b.items():
        np.testing.assert_array_equal(np.asarray(r["budget"][col], dtype=float), floats(v), err_msg=col)
    # a linear plant: every source's part is there, and the parts' NRPE variances add up
    # to the total's within the cross terms of one finite realisation
    parts = sum(r["budget"][f"{q}_nrpe_3sigma_pct"] ** 2 for q in hddyn._servo.SOURCES)
    np.testing.assert_allclose(np.sqrt(parts), r["budget"]["nrpe_3sigma_pct"], rtol=0.1)
    assert all(r["budget"]["stable"])


def test_errors_name_file_and_line(tmp_path):
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.servo(text="[servo]\nrpm = 7200\nsectorz = 3\n")
    assert e.value.exit_code == 2 and e.value.file == "<string>" and e.value.line == 3 and "sectorz" in str(e.value)
    bad = tmp_path / "bad.ini"
    bad.write_text(open(IEEJ).read().replace("rpm = 7200", "rpm = -1"))
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.servo(bad)
    assert e.value.exit_code == 2 and e.value.file == str(bad) and e.value.line == 9
    with pytest.raises(ValueError):
        hddyn.servo(models="some")
    # an unstable loop is an analysis failure (exit 1), with no budget
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.servo(IEEJ, set=dict(SHORT, **{"plant.loopgain": 40}))
    assert e.value.exit_code == 1 and "unstable" in str(e.value)


def test_two_threads_give_the_serial_answer():
    sets = [dict(SHORT, **{"servo.rpm": rpm}) for rpm in (7200, 5400)]
    serial = [hddyn.servo(IEEJ, set=s)["budget"]["nrpe_3sigma_nm"][0] for s in sets]
    out = [None, None]

    def run(i):
        out[i] = hddyn.servo(IEEJ, set=sets[i])["budget"]["nrpe_3sigma_nm"][0]

    ts = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert out == serial and serial[0] != serial[1]


def test_ctrl_c_stops_a_long_run():
    # 4000 revolutions of the thesis servo (1.6e6 PES samples) take several seconds; SIGINT
    # after 0.5 s stops the simulation at the next revolution (the library's cancel flag)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        hddyn.servo(set={"servo.revolutions": 4000, "output.pes_csv": False})
    timer.cancel()
    cause = e.value.__cause__  # the library stopped on the flag, it did not run to the end
    assert isinstance(cause, hddyn.HddynError) and cause.exit_code == 1 and "interrupted" in str(cause)
