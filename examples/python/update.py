"""FE model updating (hddyn update) from Python: the steel cantilever of
examples/modal/cantilever_b31.inp with a 0.5 kg tip mass is the "test"; the same deck with E
19 % high and the tip mass 30 % low is the model. Its E and tip mass are updated until its
first four elastic frequencies match the test's.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/update.py [--out DIR]

Prints the parameters before and after, writes updated.inp and the command's files
(parameters.csv, pairs.csv, history.csv, summary.json) in DIR and, when matplotlib is installed,
history.png."""
import argparse
import os

import numpy as np

import hddyn

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_update")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

text = open(os.path.join(here, "..", "modal", "cantilever_b31.inp")).read()
text = text.replace("*MATERIAL, NAME=STEEL", "*ELEMENT, TYPE=MASS, ELSET=TIP\n100, 21\n*MASS, ELSET=TIP\n0.5\n"
                    "*MATERIAL, NAME=STEEL")
true, wrong = os.path.join(args.out, "true.inp"), os.path.join(args.out, "wrong.inp")
open(true, "w").write(text)
open(wrong, "w").write(text.replace("2.1E11, 0.3", "2.5E11, 0.3").replace("TIP\n0.5", "TIP\n0.35"))

m = hddyn.modal(true, modes=6)
f = m["freq_hz"][~m["rigid"]][:4]
target = os.path.join(args.out, "target.csv")
np.savetxt(target, np.column_stack([np.arange(1, 5), f]), delimiter=",", header="mode,freq_hz", comments="",
           fmt=["%d", "%.12g"])
r = hddyn.update(wrong, target, param=["material.STEEL.E=1e11:4e11", "mass.TIP=0.1:1"],
                 set={"output.plots": "none"}, out=args.out)
p = r["parameters"]
for name, a, b in zip(p["name"], p["start"], p["final"]):
    print(f"{name:18s} {a:12.6g} -> {b:12.6g}")
print(f"{r['method']}: {r['iterations']} iterations, {r['evaluations']} eigensolutions; {r['stop']}")
print("frequency residuals (%):", np.round(100 * (r["final"]["fe_freq_hz"] / r["pairs"]["target_freq_hz"] - 1), 8))
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    ax.semilogy(r["history"][:, 0] + 1e-30)
    ax.set_xlabel("iteration")
    ax.set_ylabel("cost")
    fig.savefig(os.path.join(args.out, "history.png"), dpi=100)
