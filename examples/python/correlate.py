"""MAC between two FE mode sets (hddyn correlate) from Python: the steel cantilever of
examples/modal/cantilever_b31.inp against the same beam with a 0.5 kg tip mass; both solved by
hddyn.modal, their in-plane translations written as modes.csv files, then correlated.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/correlate.py [--out DIR]

Prints the pairs (frequency shift, MAC), writes a.csv, b.csv and the command's files (mac.csv,
pairs.csv, comac.csv, summary.json) in DIR and, when matplotlib is installed, mac.png."""
import argparse
import os

import numpy as np

import hddyn

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_correlate")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

deck = os.path.join(here, "..", "modal", "cantilever_b31.inp")
text = open(deck).read()
tip = os.path.join(args.out, "tip_mass.inp")
with open(tip, "w") as f:
    f.write(text.replace("*MATERIAL, NAME=STEEL", "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 21\n*MASS, ELSET=TIP\n0.5\n"
                         "*MATERIAL, NAME=STEEL"))


def modes_csv(m, path):
    """mode,freq_hz, then one real column per DOF (node + y, node + z)."""
    cols, head = [np.arange(1, len(m["freq_hz"]) + 1), m["freq_hz"]], ["mode", "freq_hz"]
    for q, node in enumerate(m["node_ids"]):
        for d, axis in ((1, "y"), (2, "z")):
            cols.append(m["shapes"][:, q, d])
            head.append(f"{node}{axis}")
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=",".join(head), comments="", fmt="%.12g")


modes_csv(hddyn.modal(deck, modes=6), os.path.join(args.out, "a.csv"))
modes_csv(hddyn.modal(tip, modes=6), os.path.join(args.out, "b.csv"))
r = hddyn.correlate(os.path.join(args.out, "a.csv"), os.path.join(args.out, "b.csv"),
                    set={"output.plots": "none"}, out=args.out)
p = r["pairs"]
print(f"{len(r['dof'])} common DOFs")
for a, b, fa, fb, d, mac in zip(p["a_mode"], p["b_mode"], p["a_freq_hz"], p["b_freq_hz"], p["freq_diff_pct"], p["mac"]):
    print(f"A {a} ({fa:8.2f} Hz) - B {b} ({fb:8.2f} Hz): {d:+6.2f} %, MAC {mac:.4f}")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    im = ax.imshow(r["mac"], vmin=0, vmax=1, cmap="viridis")
    ax.set_xlabel("B mode (index)")
    ax.set_ylabel("A mode (index)")
    fig.colorbar(im, label="MAC")
    fig.savefig(os.path.join(args.out, "mac.png"), dpi=100)
