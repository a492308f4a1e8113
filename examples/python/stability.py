"""The stability of the clearance actuator (hddyn stability) from Python: the contact regime's
least damping ratio over the servo gains with its stability boundary, the periodic orbit
under runout with its Floquet multipliers at a small clearance, and a bifurcation diagram of
the head error against the clearance ratio, with a progress line while it runs.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/stability.py [--out DIR]

Writes the command's files (summary.json, modes.csv, stability_map.csv/.png, bifurcation.csv,
bifurcation_*.png) into DIR and, when matplotlib is installed, boundary.png and
bifurcation_eh.png."""
import argparse
import sys

import numpy as np

import hddyn

ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_stability")
ap.add_argument("--points", type=int, default=25, help="bifurcation points (default 25)")
args = ap.parse_args()


def progress(done, total):
    sys.stderr.write(f"\r{done}/{total} points")
    sys.stderr.flush()


r = hddyn.stability(parts="modes,map,orbit,bifurcation", set={"bearing.R": 1e-3},
                    map_x="servo.Omega2=lin:1:40:40", map_y="servo.eta2=lin:0:30:31",
                    bif=f"bearing.R=log:1e-5:1e-1:{args.points}", bif_transient_revs=40, bif_samples=12,
                    out=args.out, progress=progress)
sys.stderr.write("\n")
for name in ("contact", "free_flight"):
    m = r[name]
    print(f"{name:12s}: " + ", ".join(f"{f:7.1f} Hz (zeta {z:.4f})" for f, z in zip(m["freq_hz"][::2], m["damping_ratio"][::2])))
o = r["orbit"]
if o is not None:
    print(f"orbit at R = 1e-3: period {o['period_rev']} rev, {o['transitions']} transitions, "
          f"|multipliers| {np.abs(o['multipliers']).round(4)}, {'stable' if o['stable'] else 'unstable'}")
else:
    print("orbit at R = 1e-3: none found:", "; ".join(r["notes"]))
m = r["stability_map"]
z = m["least_damping_ratio"]
print(f"stability map: {np.count_nonzero(z < 0)} of {z.size} points with an unstable contact regime")
for note in r["notes"]:
    print("note:", note)
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    c = ax.pcolormesh(m["x_values"], m["y_values"], z.T, shading="auto", cmap="RdBu")
    ax.contour(m["x_values"], m["y_values"], z.T, levels=[0], colors="k")
    fig.colorbar(c, label="least damping ratio (contact)")
    ax.set_xlabel(m["x"])
    ax.set_ylabel(m["y"])
    fig.savefig(args.out + "/boundary.png", dpi=100)
    b = r["bifurcation"]
    fig, ax = plt.subplots()
    ax.semilogx(np.repeat(b["values"], b["Eh"].shape[1]), b["Eh"].ravel(), ".", ms=2)
    ax.set_xlabel("clearance ratio R = r/a")
    ax.set_ylabel("E_h, once per revolution")
    fig.savefig(args.out + "/bifurcation_eh.png", dpi=100)
