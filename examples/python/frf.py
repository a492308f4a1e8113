"""FRFs from a simulated hammer test (hddyn frf) from Python: the 3-DOF chain of
examples/ema/simulate_impact.py (exact zero-order-hold simulation with numpy), four hits at
DOF 1, 0.1 % noise on the responses; impact records with the force and exponential windows
(examples/ema/impact.ini), then the frequencies and damping identified from them.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/frf.py [--out DIR]

Writes impact.csv and the command's files (frf.csv, frf.uff, summary.json) in DIR and, when
matplotlib is installed, frf.png and coherence.png."""
import argparse
import os

import numpy as np

import hddyn

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_frf")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

M = np.diag([1.0, 1.5, 0.8])
K = np.array([[7e4, -3e4, 0], [-3e4, 5e4, -2e4], [0, -2e4, 2e4]])
C = 2.0 * M + 1e-4 * K
A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
B = np.concatenate([np.zeros(3), np.linalg.solve(M, [1.0, 0, 0])])
fs, N = 512.0, 8192
ev, W = np.linalg.eig(A / fs)                    # exact discretisation, input held per sample
Wi = np.linalg.inv(W)
Ad = (W @ np.diag(np.exp(ev)) @ Wi).real
Bd = (W @ np.diag((np.exp(ev) - 1) / ev) @ Wi).real @ B / fs
n = 700 + 4 * (N + 700)
u = np.zeros(n)
for h, a in enumerate([90, 120, 70, 100]):
    u[500 + h * (N + 700):504 + h * (N + 700)] = a * np.sin(np.pi * np.arange(1, 5) / 5)
x, y = np.zeros(6), np.empty((n, 3))
for i in range(n):
    y[i] = x[:3]
    x = Ad @ x + Bd * u[i]
y += 1e-3 * np.std(y, axis=0) * np.random.default_rng(3).standard_normal(y.shape)
data = os.path.join(args.out, "impact.csv")
np.savetxt(data, np.column_stack([np.arange(n) / fs, u, y]), delimiter=",", header="time_s,hammer,1z,2z,3z",
           comments="", fmt="%.10g")

fr = hddyn.frf(data, ref="hammer@1z", config=os.path.join(here, "..", "ema", "impact.ini"),
               set={"output.plots": "none"}, out=args.out)
print(f"{fr['navg']} hits averaged, {len(fr['freq_hz'])} lines, exponential window tau = {fr['exp_tau_s']:g} s")
id_ = hddyn.identify(fr, set={"identify.fmax_hz": 100, "output.plots": "none"})  # the FRFs in memory
lam = np.linalg.eigvals(A)
lam = lam[lam.imag > 0]
lam = lam[np.argsort(np.abs(lam))]
for k in range(len(id_["freq_hz"])):
    print(f"mode {k + 1}: {id_['freq_hz'][k]:9.4f} Hz (exact {abs(lam[k]) / (2 * np.pi):9.4f}), "
          f"damping {id_['damping_ratio'][k]:.5f} (exact {-lam[k].real / abs(lam[k]):.5f})")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    for o, lab in enumerate(fr["resp"]):
        ax.semilogy(fr["freq_hz"], np.abs(fr["H"][:, o, 0]), label=f"{lab}/{fr['ref'][0]}")
    ax.set_xlim(0, 100)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|H| (m/N)")
    ax.legend()
    fig.savefig(os.path.join(args.out, "frf.png"), dpi=100)
    fig, ax = plt.subplots()
    ax.plot(fr["freq_hz"], fr["coherence"][:, :, 0])
    ax.set_xlim(0, 100)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("coherence")
    fig.savefig(os.path.join(args.out, "coherence.png"), dpi=100)
