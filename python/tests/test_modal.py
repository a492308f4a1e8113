"""hddyn.modal through the library's modal job (fe_job.h): the files of out= are the command's
and hold the returned numbers; the FRFs of frf= are the modal sum of the returned modes,
H(w) = sum_k phi_o,k phi_i,k / (m_k (w_k^2 - w^2 + 2 i zeta w_k w)) with the generalised masses
m_k of the returned (unit-peak) shapes; a bad option raises HddynError naming the option."""
import csv
import os

import numpy as np
import pytest

import hddyn
from conftest import src

CANTILEVER = src("examples", "modal", "cantilever_b31.inp")


def test_out_writes_the_commands_files(tmp_path):
    m = hddyn.modal(CANTILEVER, modes=4, plots=0, out=tmp_path / "o")
    names = sorted(os.listdir(tmp_path / "o"))
    assert names == ["frequencies.csv", "mode_shapes.csv", "modes.vtu", "nodes.csv", "summary.json"]
    with open(tmp_path / "o" / "frequencies.csv") as f:
        rows = list(csv.DictReader(f))
    assert [float(r["freq_hz"]) for r in rows] == list(m["freq_hz"])  # the tables are exact to the last bit
    assert m["notes"] == [] and m["modes_limited"] is None


def test_frf_is_the_modal_sum():
    zeta = [0.02, 0.03, 0.04, 0.05]
    m = hddyn.modal(CANTILEVER, modes=4, frf="21z,11z", frf_out="21z", damping=zeta, frf_band=(1.0, 400.0),
                    frf_lines=800)
    s = m["frf"]
    assert s["H"].shape == (len(s["freq_hz"]), 1, 2) and s["resp"] == ["21z"] and s["ref"] == ["21z", "11z"]
    assert s["freq_hz"][0] >= 1.0 and s["freq_hz"][-1] == pytest.approx(400.0)
    ids = list(m["node_ids"])
    phi_o = m["shapes"][:, ids.index(21), 2]
    w = 2 * np.pi * s["freq_hz"]
    wk = 2 * np.pi * m["freq_hz"]
    for j, node in enumerate((21, 11)):
        phi_i = m["shapes"][:, ids.index(node), 2]
        H = sum(phi_o[k] * phi_i[k] / (m["gen_mass"][k] * (wk[k] ** 2 - w ** 2 + 2j * zeta[k] * wk[k] * w))
                for k in range(4))
        np.testing.assert_allclose(s["H"][:, 0, j], H, rtol=1e-9, atol=1e-12 * np.max(np.abs(H)))


def test_bad_option_names_it():
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.modal(CANTILEVER, frf="21z", damping=1.5)
    assert e.value.exit_code == 2 and e.value.file == "--damping" and "[0, 1)" in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.modal(CANTILEVER, damping=0.1)
    assert e.value.file == "--damping" and "needs --frf" in str(e.value)
    with pytest.raises(hddyn.HddynError) as e:
        hddyn.modal(CANTILEVER, modes=0)
    assert e.value.file == "--modes"


def test_modes_limited_and_deck_default():
    m = hddyn.modal(CANTILEVER, modes=500, dofs="uz")
    assert m["modes_limited"] is not None and "500 modes requested" in m["modes_limited"]
    d = hddyn.modal(CANTILEVER, modes=None)  # the deck's *FREQUENCY, as the command
    assert len(d["freq_hz"]) == 8  # *FREQUENCY 8
