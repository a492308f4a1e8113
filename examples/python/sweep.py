"""A parameter study of the clearance actuator (hddyn sweep) from Python: the steady-window
head positioning error against the clearance ratio R = r/a over four decades, with a progress
line while it runs; the sweep is resumable from DIR (run it again after Ctrl-C with --resume).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep.py [--out DIR] [--resume]

Writes the command's files (sweep.json, journal.*, results.csv, max_abs_Eh.png, ...) into DIR
and, when matplotlib is installed, eh_vs_R.png."""
import argparse
import sys

import hddyn

ap = argparse.ArgumentParser()
ap.add_argument("--out", default="out/python_sweep")
ap.add_argument("--resume", action="store_true")
ap.add_argument("--points", type=int, default=9)
args = ap.parse_args()


def progress(done, total):
    sys.stderr.write(f"\r{done}/{total} points")
    sys.stderr.flush()


r = hddyn.sweep(param=f"bearing.R=log:1e-4:1e-1:{args.points}", set={"solver.revolutions": 10},
                out=args.out, resume=args.resume, progress=progress)
sys.stderr.write("\n")
res = r["results"]
for R, eh, kind in zip(res["bearing.R"], res["max_abs_Eh"], res["vibration_type"]):
    print(f"R = {R:9.3g}: max|Eh| = {eh:.5f} ({kind})")
try:
    import matplotlib.pyplot as plt
except ImportError:
    plt = None
if plt is not None:
    fig, ax = plt.subplots()
    ax.loglog(res["bearing.R"], res["max_abs_Eh"], "o-")
    ax.set_xlabel("clearance ratio R = r/a")
    ax.set_ylabel("max |E_h| (steady window)")
    fig.savefig(args.out + "/eh_vs_R.png", dpi=100)
