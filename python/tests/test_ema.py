"""hddyn.frf, identify, correlate and update: against the CLI's files for the same input (the
same numbers to the last digit written), against mathematics (Welch spectra as scipy computes
them, H1 = Gxy / Gxx; modes recovered from FRFs synthesised from known modes; MAC from the
shapes; parameters of a perturbed deck updated back to the truth), errors with file and line,
two analyses on two threads."""
import math

import numpy as np
import pytest

import hddyn
from conftest import floats, on_threads, read_csv, src

# a 3-DOF chain (masses 1, 1.5, 0.8 kg; springs 4e4, 3e4, 2e4 N/m; C = 2 M + 1e-4 K) as
# examples/ema/simulate_impact.py
M = np.diag([1.0, 1.5, 0.8])
KS = (4e4, 3e4, 2e4)
K = np.array([[KS[0] + KS[1], -KS[1], 0], [-KS[1], KS[1] + KS[2], -KS[2]], [0, -KS[2], KS[2]]])
C = 2.0 * M + 1e-4 * K


def modes():
    """Exact complex modes of the chain: poles and the residues of the receptance
    H(s) = sum_k R_k / (s - l_k) + conj: R_k = phi_k phi_k^T / (2 i w_d) for proportional damping
    with mass-normalised phi_k."""
    Lm = np.linalg.cholesky(M)
    Li = np.linalg.inv(Lm)
    w2, V = np.linalg.eigh(Li @ K @ Li.T)
    phi = Li.T @ V  # mass-normalised: phi^T M phi = I
    wn = np.sqrt(w2)
    zeta = np.array([(phi[:, k] @ C @ phi[:, k]) / (2 * wn[k]) for k in range(3)])
    lam = -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2)
    return lam, phi, wn / (2 * np.pi), zeta


def write_frf_csv(path, f, H, resp, ref):
    """frf.csv (hddyn's layout): freq_hz, then H_<resp>_<ref>_re, _im, reference-major."""
    cols, head = [f], ["freq_hz"]
    for i, b in enumerate(ref):
        for o, a in enumerate(resp):
            cols += [H[:, o, i].real, H[:, o, i].imag]
            head += [f"H_{a}_{b}_re", f"H_{a}_{b}_im"]
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(head), comments="", fmt="%.17g")


@pytest.fixture(scope="module")
def synth(tmp_path_factory):
    """Receptance FRFs of the chain's exact modes, driving point 1z, on 0.05 Hz lines to 100 Hz."""
    lam, phi, fn, zeta = modes()
    f = np.arange(1, 2001) * 0.05
    s = 2j * np.pi * f
    H = np.zeros((len(f), 3, 1), dtype=complex)
    for k in range(3):
        R = np.outer(phi[:, k], phi[:, k]) / (2j * lam[k].imag)
        H[:, :, 0] += R[:, 0] / (s[:, None] - lam[k]) + np.conj(R[:, 0]) / (s[:, None] - np.conj(lam[k]))
    d = tmp_path_factory.mktemp("synth")
    write_frf_csv(d / "frf.csv", f, H, ["1z", "2z", "3z"], ["1z"])
    return {"path": d / "frf.csv", "fn": fn, "zeta": zeta, "phi": phi, "H": H, "f": f}


def test_identify_recovers_known_modes(synth):
    r = hddyn.identify(synth["path"], set={"output.plots": "none"})
    assert len(r["freq_hz"]) == 3 and r["dof"] == ["1z", "2z", "3z"] and r["ref"] == ["1z"]
    np.testing.assert_allclose(r["freq_hz"], synth["fn"], rtol=1e-7)
    np.testing.assert_allclose(r["damping_ratio"], synth["zeta"], rtol=1e-5)
    assert r["mass_normalised"]
    for k in range(3):  # mass-normalised shapes: the modal mass from the driving point
        psi, phi = r["shapes"][:, k], synth["phi"][:, k]
        al = psi * np.sign((np.vdot(psi, phi)).real)
        np.testing.assert_allclose(al.real, phi, rtol=0, atol=1e-5 * np.abs(phi).max())
    # the synthesis reproduces the data
    assert np.max(r["rel_error"]) < 1e-6 and np.min(r["frac"]) > 1 - 1e-10
    lo = r["line0"]
    np.testing.assert_allclose(r["H_synth"], synth["H"][lo:lo + len(r["freq_fit_hz"])], rtol=1e-5,
                               atol=1e-6 * np.abs(synth["H"]).max())
    st = r["stabilisation"]
    assert set(st["mode"][st["mode"] > 0]) == {1, 2, 3} and np.all(st["label"][st["mode"] > 0] == "stable")


def test_identify_matches_cli(synth, cli, tmp_path):
    r = hddyn.identify(synth["path"], set={"output.plots": "none"}, out=tmp_path / "py")
    m = read_csv(cli("identify", synth["path"], "--set", "output.plots=none") / "modes.csv")
    np.testing.assert_array_equal(r["freq_hz"], floats(m["freq_hz"]))
    np.testing.assert_array_equal(r["damping_ratio"], floats(m["damping_ratio"]))
    for o, lab in enumerate(r["dof"]):
        np.testing.assert_array_equal(r["shapes"][o].real, floats(m[lab + "_re"]))
        np.testing.assert_array_equal(r["shapes"][o].imag, floats(m[lab + "_im"]))
    # out= writes the command's files, the same as the command's
    assert (tmp_path / "py" / "modes.csv").read_text() == (tmp_path / "out" / "modes.csv").read_text()


@pytest.fixture(scope="module")
def random_test(tmp_path_factory):
    """The chain under a white random force at DOF 1: exact zero-order-hold simulation."""
    fs, n = 256.0, 32768
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    B = np.concatenate([np.zeros(3), np.linalg.solve(M, [1.0, 0, 0])])
    ev, W = np.linalg.eig(A / fs)
    Ad = (W @ np.diag(np.exp(ev)) @ np.linalg.inv(W)).real
    Bd = (W @ np.diag((np.exp(ev) - 1) / ev) @ np.linalg.inv(W)).real @ B / fs
    u = np.random.default_rng(7).standard_normal(n)
    x = np.zeros(6)
    y = np.empty((n, 3))
    for i in range(n):
        y[i] = x[:3]
        x = Ad @ x + Bd * u[i]
    d = tmp_path_factory.mktemp("random")
    np.savetxt(d / "random.csv", np.column_stack([np.arange(n) / fs, u, y]), delimiter=",",
               header="time_s,force,1z,2z,3z", comments="", fmt="%.17g")
    return {"path": d / "random.csv", "fs": fs, "u": u, "y": y}


def test_frf_is_welch_h1_and_matches_cli(random_test, cli):
    ss = pytest.importorskip("scipy.signal")
    st = {"spectra.nfft": 1024, "output.plots": "none"}
    r = hddyn.frf(random_test["path"], ref="force@1z", set=st)
    assert r["resp"] == ["1z", "2z", "3z"] and r["ref"] == ["1z"] and r["H"].shape == (len(r["freq_hz"]), 3, 1)
    fs, u, y = random_test["fs"], random_test["u"], random_test["y"]
    kw = dict(fs=fs, window="hann", nperseg=1024, noverlap=512, detrend=False)
    f, Gxx = ss.welch(u, **kw)
    keep = np.isin(f, r["freq_hz"])
    np.testing.assert_allclose(r["Gxx"][:, 0, 0].real, Gxx[keep], rtol=1e-10)
    for o in range(3):
        _, Gxy = ss.csd(u, y[:, o], **kw)
        np.testing.assert_allclose(r["Gxy"][:, 0, o], Gxy[keep], rtol=1e-9, atol=1e-12 * np.abs(Gxy).max())
        np.testing.assert_allclose(r["H"][:, o, 0], Gxy[keep] / Gxx[keep], rtol=1e-9)
    args = ["frf", random_test["path"], "--ref", "force@1z"]
    for k, v in st.items():
        args += ["--set", f"{k}={v}"]
    csv_ = read_csv(cli(*args) / "frf.csv")
    np.testing.assert_array_equal(r["freq_hz"], floats(csv_["freq_hz"]))
    for o, lab in enumerate(r["resp"]):
        np.testing.assert_array_equal(r["H"][:, o, 0].real, floats(csv_[f"H_{lab}_1z_re"]))
        np.testing.assert_array_equal(r["coherence"][:, o, 0], floats(csv_[f"coh_{lab}_1z"]))
    assert not r["H"].flags.writeable  # a view of the C result


def test_identify_fits_an_frf_result_in_memory(random_test, tmp_path):
    st = {"identify.fmax_hz": 60, "output.plots": "none"}
    fr = hddyn.frf(random_test["path"], ref="force@1z", set={"spectra.nfft": 4096, "output.plots": "none"},
                   out=tmp_path / "frf")
    a = hddyn.identify(fr, set=st)
    b = hddyn.identify(tmp_path / "frf" / "frf.csv", set=st)
    np.testing.assert_array_equal(a["freq_hz"], b["freq_hz"])
    np.testing.assert_array_equal(a["shapes"], b["shapes"])
    _, _, fn, zeta = modes()
    # every mode found within 0.5 % (Welch H1 of a random test has leakage: the first, 1.7 %
    # damped mode spans a few lines and may come out as two poles)
    for f in fn:
        assert np.min(np.abs(a["freq_hz"] / f - 1)) < 5e-3


def test_correlate_mac(synth, cli, tmp_path):
    hddyn.identify(synth["path"], set={"output.plots": "none"}, out=tmp_path / "id")
    mcsv = tmp_path / "id" / "modes.csv"
    r = hddyn.correlate(mcsv, mcsv, set={"output.plots": "none"})
    sh = r["a"]["shapes"]
    mac = np.abs(sh.conj().T @ sh) ** 2 / np.outer(np.sum(np.abs(sh) ** 2, 0), np.sum(np.abs(sh) ** 2, 0))
    np.testing.assert_allclose(r["mac"], mac, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(np.diag(r["mac"]), 1, rtol=1e-12)
    assert list(r["pairs"]["a_mode"]) == [1, 2, 3] and list(r["pairs"]["b_mode"]) == [1, 2, 3]
    np.testing.assert_allclose(r["pairs"]["freq_diff_pct"], 0, atol=1e-12)
    auto = hddyn.correlate(mcsv, set={"output.plots": "none"})
    assert auto["b"] is None
    np.testing.assert_allclose(auto["mac"], r["mac"], rtol=1e-12, atol=1e-15)
    p = read_csv(cli("correlate", mcsv, mcsv, "--set", "output.plots=none") / "pairs.csv")
    np.testing.assert_array_equal(r["pairs"]["mac"], floats(p["mac"]))
    assert r["dof"] == ["1z", "2z", "3z"] and len(r["comac"]) == 3


def decks(tmp_path):
    s = open(src("examples", "modal", "cantilever_b31.inp")).read()
    s = s.replace("*MATERIAL, NAME=STEEL", "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 21\n*MASS, ELSET=TIP\n0.5\n*MATERIAL, NAME=STEEL")
    (tmp_path / "true.inp").write_text(s)
    (tmp_path / "wrong.inp").write_text(s.replace("2.1E11, 0.3", "2.5E11, 0.3").replace("TIP\n0.5", "TIP\n0.35"))
    return tmp_path / "true.inp", tmp_path / "wrong.inp"


def test_update_recovers_the_truth(tmp_path, cli):
    true, wrong = decks(tmp_path)
    m = hddyn.modal(true, modes=6)
    el = np.flatnonzero(~m["rigid"])[:4]
    tgt = tmp_path / "freqs.csv"
    np.savetxt(tgt, np.column_stack([np.arange(1, 5), m["freq_hz"][el]]), delimiter=",", header="mode,freq_hz",
               comments="", fmt=["%d", "%.17g"])
    prm = ["material.STEEL.E=1e11:4e11", "mass.TIP=0.1:1"]
    r = hddyn.update(wrong, tgt, param=prm, set={"output.plots": "none"})
    p = r["parameters"]
    assert p["name"] == ["material.STEEL.E", "mass.TIP"]
    np.testing.assert_allclose(p["final"], [2.1e11, 0.5], rtol=1e-8)
    np.testing.assert_array_equal(p["start"], [2.5e11, 0.35])
    assert r["final"]["cost"] < 1e-16 and r["history"].shape == (r["iterations"] + 1, 3)
    # the updated deck: the wrong deck with exactly the two value fields changed
    old, new = open(wrong).read().splitlines(), r["updated_deck"].splitlines()
    assert len(old) == len(new) and sum(a != b for a, b in zip(old, new)) == 2
    (tmp_path / "updated.inp").write_text(r["updated_deck"])
    again = hddyn.modal(tmp_path / "updated.inp", modes=6)
    np.testing.assert_allclose(again["freq_hz"][el], m["freq_hz"][el], rtol=1e-8)
    args = ["update", wrong, "--target", tgt, "--set", "output.plots=none"]
    for q in prm:
        args += ["--param", q]
    c = read_csv(cli(*args) / "parameters.csv")
    np.testing.assert_array_equal(p["final"], floats(c["final"]))


def test_errors_name_file_and_line(tmp_path, synth, random_test):
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.frf(random_test["path"], ref="hammer")
    assert e.value.exit_code == 2 and "hammer" in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.identify(synth["path"], text="[identify]\norder_max = 40\norder_min = 50\n")
    assert e.value.exit_code == 2 and e.value.file == "<string>" and e.value.line == 2
    bad = tmp_path / "bad.csv"
    bad.write_text("freq_hz,H_1z_1z_re,H_1z_1z_im\n1,0.5,0.1\n2,x,0.2\n")
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.identify(bad)
    assert e.value.exit_code == 2 and e.value.file == str(bad) and e.value.line == 3
    true, wrong = decks(tmp_path)
    tgt = tmp_path / "t.csv"
    tgt.write_text("mode,freq_hz\n1,10\n")
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.update(wrong, tgt, param="material.STEL.E")
    assert e.value.exit_code == 2 and "STEEL" in str(e.value)
    with pytest.raises(TypeError):
        hddyn.frf(random_test["path"], ref=None)


def test_two_threads_give_the_serial_answer(synth, random_test):
    jobs = [lambda: hddyn.identify(synth["path"], set={"output.plots": "none"})["freq_hz"],
            lambda: hddyn.frf(random_test["path"], ref="force@1z", set={"output.plots": "none"})["H"][:, 0, 0]]
    serial = [j() for j in jobs]
    for a, b in zip(on_threads(jobs), serial):
        np.testing.assert_array_equal(a, b)
