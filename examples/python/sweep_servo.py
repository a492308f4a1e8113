"""A parameter study of the head-positioning servo (hddyn sweep over a servo scenario) from
Python: the IEEJ benchmark's 30-model family (10 plants x 3 loop gains) at every point while the
plant gain Kp moves +-15 % about its nominal value, as

    hddyn sweep examples/servo/ieej_v1.ini --models all --param plant.kp=lin:...

would run it: the mean and worst NRPE 3 sigma over the family, the smallest margins (signed, as
margins.csv gives them per case), the largest |S| peak and which case is the worst, with a
progress line; at +15 % one case of the family is unstable and the point fails.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_servo.py [--out DIR] [--points N]

Writes the command's files (sweep.json, journal.*, results.csv) into DIR and, when matplotlib
is installed, nrpe_vs_kp.png."""
import argparse
import os
import sys

import hddyn

HERE = os.path.dirname(os.path.abspath(__file__))
IEEJ = os.path.join(HERE, "..", "servo", "ieej_v1.ini")
KP = 3.744882e9  # track/(s^2 A), the benchmark's nominal plant gain

ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_sweep_servo")
ap.add_argument("--points", type=int, default=3)
ap.add_argument("--revolutions", type=int, default=10)
args = ap.parse_args()


def progress(done, total):
    sys.stderr.write(f"\r{done}/{total} points")
    sys.stderr.flush()


r = hddyn.sweep(IEEJ, models="all", param=f"plant.kp=lin:{0.85 * KP!r}:{1.15 * KP!r}:{args.points}",
                set={"servo.revolutions": args.revolutions}, plots="none", out=args.out, progress=progress)
sys.stderr.write("\n")
res = r["results"]
print(f"{r['npoints']} points x {int(res['cases'][0])} cases, {r['nfailed']} failed")
for i in range(r["npoints"]):
    if res["status"][i] != "ok":
        print(f"Kp = {res['plant.kp'][i]:.4g}: {res['status'][i]}")
        continue
    print(f"Kp = {res['plant.kp'][i]:.4g}: NRPE 3 sigma mean {res['nrpe_3sigma_pct_mean'][i]:.2f} worst "
          f"{res['nrpe_3sigma_pct_worst'][i]:.2f} %TP (case {int(res['nrpe_worst_case'][i])}), "
          f"worst margins GM {res['gain_margin_db_worst'][i]:.2f} dB, PM {res['phase_margin_deg_worst'][i]:.1f} deg, "
          f"largest |S| peak {res['peak_sensitivity_db_worst'][i]:.2f} dB")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    kp = res["plant.kp"] / KP
    ax.plot(kp, res["nrpe_3sigma_pct_mean"], "o-", label="mean over the family")
    ax.plot(kp, res["nrpe_3sigma_pct_worst"], "s-", label="worst case")
    ax.set_xlabel("plant gain Kp / nominal")
    ax.set_ylabel("NRPE 3 sigma [% of the track pitch]")
    ax.legend()
    fig.savefig(os.path.join(args.out, "nrpe_vs_kp.png"), dpi=100)
