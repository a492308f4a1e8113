"""The thesis's head-positioning servo (flexible arm on the pivot with clearance, PD law with a
notch) from Python: the position-error budget, the loop's margins, and how the NRPE moves
with the bearing clearance.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/servo.py [--out DIR]

Prints the budget and margins, writes budget_vs_clearance.csv, the PES case's open loop
(open_loop.csv) and, when matplotlib is installed, bode.png and pes.png."""
import argparse
import os

import numpy as np

import hddyn

ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_servo")
ap.add_argument("--revolutions", type=int, default=20)
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

base = {"servo.revolutions": args.revolutions, "output.plots": "none"}
r = hddyn.servo(set=base)  # the built-in scenario: examples/servo/thesis.ini
b, lp = r["budget"], r["loop"]
print(f"{r['summary']['plant_kind']} plant, {r['summary']['rpm']:g} rpm x {r['summary']['sectors']} sectors")
print(f"RPE p-p {b['rpe_pp_nm'][0]:.1f} nm, NRPE 3 sigma {b['nrpe_3sigma_nm'][0]:.1f} nm "
      f"({b['nrpe_3sigma_pct'][0]:.1f} % of the track pitch)")
print(f"phase margin {lp['phase_margin_deg']:.1f} deg at {lp['crossover_hz']:.0f} Hz, "
      f"gain margin {lp['gain_margin_db']:.1f} dB, |S| peak {lp['peak_sensitivity_db']:.2f} dB")

with open(os.path.join(args.out, "budget_vs_clearance.csv"), "w") as f:
    f.write("clearance_m,rpe_pp_nm,nrpe_3sigma_nm,tpe_pp_nm\n")
    for cl in (0.0, 5e-9, 10e-9, 20e-9):
        s = hddyn.servo(set=dict(base, **{"pivot.r": cl}))["budget"]
        f.write(f"{cl},{s['rpe_pp_nm'][0]},{s['nrpe_3sigma_nm'][0]},{s['tpe_pp_nm'][0]}\n")
        print(f"clearance {cl * 1e9:4.0f} nm: NRPE 3 sigma {s['nrpe_3sigma_nm'][0]:6.1f} nm")
fr = r["freqresp"]
L = fr["open_loop"]
np.savetxt(os.path.join(args.out, "open_loop.csv"),
           np.column_stack([fr["freq_hz"], 20 * np.log10(np.abs(L)), np.degrees(np.unwrap(np.angle(L)))]),
           delimiter=",", header="freq_hz,mag_db,phase_deg", comments="")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True)
    for name in ("plant", "controller", "open_loop"):
        a1.semilogx(fr["freq_hz"], 20 * np.log10(np.abs(fr[name])), label=name)
        a2.semilogx(fr["freq_hz"], np.degrees(np.unwrap(np.angle(fr[name]))))
    a1.set_ylabel("magnitude (dB)")
    a1.legend()
    a2.set_ylabel("phase (deg)")
    a2.set_xlabel("frequency (Hz)")
    fig.savefig(os.path.join(args.out, "bode.png"), dpi=100)
    fig, ax = plt.subplots()
    h = r["pes"]
    ax.plot(h["time_s"] * 1e3, h["pes_m"] * 1e9)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("PES (nm)")
    fig.savefig(os.path.join(args.out, "pes.png"), dpi=100)
