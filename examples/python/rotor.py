"""Campbell diagram, critical speeds and unbalance response of Friswell et al.'s example
5.9.1 (two disks on a 1.5 m shaft) from Python.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/rotor.py [--out DIR] [SCENARIO]

Prints the critical speeds, writes campbell.csv (speed, one column per tracked branch) and,
when matplotlib is installed, campbell.png."""
import argparse
import os

import numpy as np

import hddyn

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser()
ap.add_argument("scenario", nargs="?", default=os.path.join(here, "..", "rotor", "friswell_5_9_1.ini"))
ap.add_argument("--out", default="out/python_rotor")
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

r = hddyn.rotor(args.scenario, set={"output.plots": "none"})
cr = r["critical_speeds"]
for b, w, h, s in zip(cr["branch"], cr["whirl"], cr["harmonic"], cr["speed_rpm"]):
    print(f"branch {b} ({w}) crosses {h:g}X at {s:8.1f} rpm")
on = r["stability"]["onset_rpm"]
print("stable over the range" if on is None else f"onset of instability at {on:.0f} rpm")

cb = r["campbell"]
nb = int(cb["branch"].max())
table = np.full((len(cb["speed_rpm"]), nb), np.nan)  # a column per tracked branch
for k in range(len(cb["speed_rpm"])):
    for j in range(cb["nmodes"][k]):
        table[k, cb["branch"][k, j] - 1] = cb["wd_hz"][k, j]
np.savetxt(os.path.join(args.out, "campbell.csv"), np.column_stack([cb["speed_rpm"], table]), delimiter=",",
           header="speed_rpm," + ",".join(f"branch{b + 1}_hz" for b in range(nb)), comments="")
if r["unbalance"] is not None:
    u = r["unbalance"]
    k = int(np.argmax(u["major_m"].max(axis=1)))
    print(f"largest unbalance orbit: {u['major_m'][k].max() * 1e6:.2f} um at {u['speed_rpm'][k]:.0f} rpm")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    ax.plot(cb["speed_rpm"], table)
    ax.plot(cb["speed_rpm"], cb["speed_rpm"] / 60, "k--", label="1X")
    ax.set_xlabel("speed (rpm)")
    ax.set_ylabel("damped natural frequency (Hz)")
    ax.legend()
    fig.savefig(os.path.join(args.out, "campbell.png"), dpi=100)
