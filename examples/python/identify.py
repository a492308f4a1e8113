"""Modal parameters from FRFs (hddyn identify) from Python: receptances of a 3-DOF spring-mass
chain synthesised from its exact modes (masses 1, 1.5, 0.8 kg, springs 4e4, 3e4, 2e4 N/m,
damping C = 2 M + 1e-4 K), written as frf.csv, identified, and set beside the exact values.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/identify.py [--out DIR]

Writes frf.csv and the command's files (modes.csv, stabilisation.csv, summary.json) in DIR and,
when matplotlib is installed, fit.png (data and synthesis at the driving point)."""
import argparse
import os

import numpy as np

import hddyn

ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_identify")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

M = np.diag([1.0, 1.5, 0.8])
K = np.array([[7e4, -3e4, 0], [-3e4, 5e4, -2e4], [0, -2e4, 2e4]])
C = 2.0 * M + 1e-4 * K
Li = np.linalg.inv(np.linalg.cholesky(M))
w2, V = np.linalg.eigh(Li @ K @ Li.T)
phi = Li.T @ V                                   # mass-normalised real modes
wn = np.sqrt(w2)
zeta = np.diag(phi.T @ C @ phi) / (2 * wn)
lam = -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2)

f = np.arange(1, 2001) * 0.05                    # 0.05 Hz lines to 100 Hz
s = 2j * np.pi * f
H = sum(np.outer(1 / (s - lam[k]), phi[:, k] * phi[0, k] / (2j * lam[k].imag))
        + np.outer(1 / (s - np.conj(lam[k])), np.conj(phi[:, k] * phi[0, k] / (2j * lam[k].imag))) for k in range(3))
cols = [f]
head = ["freq_hz"]
for o, dof in enumerate(("1z", "2z", "3z")):     # force at 1z, responses 1z 2z 3z
    cols += [H[:, o].real, H[:, o].imag]
    head += [f"H_{dof}_1z_re", f"H_{dof}_1z_im"]
path = os.path.join(args.out, "frf.csv")
np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(head), comments="", fmt="%.17g")

r = hddyn.identify(path, set={"output.plots": "none"}, out=args.out)
print("mode   freq_hz (exact)          damping (exact)")
for k in range(len(r["freq_hz"])):
    print(f"{k + 1:4d} {r['freq_hz'][k]:10.5f} ({wn[k] / (2 * np.pi):.5f}) {r['damping_ratio'][k]:12.6f} ({zeta[k]:.6f})")
print("mass-normalised shapes:" if r["mass_normalised"] else "shapes (not mass-normalised):")
print(np.round(r["shapes"].real, 5))
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    ax.semilogy(f, np.abs(H[:, 0]), label="data")
    ax.semilogy(r["freq_fit_hz"], np.abs(r["H_synth"][:, 0, 0]), "--", label="identified modes")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|H 1z/1z| (m/N)")
    ax.legend()
    fig.savefig(os.path.join(args.out, "fit.png"), dpi=100)
