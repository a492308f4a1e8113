"""Shared helpers of the package's tests: the source tree, and the `hddyn` program of the
same build (env HDDYN, as ctest sets it; else the one on PATH) to compare against."""
import csv
import json
import os
import shutil
import subprocess
import threading

import pytest

SRC = os.environ.get("HDD_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def src(*parts):
    return os.path.join(SRC, *parts)


@pytest.fixture
def cli(tmp_path):
    """cli(args..., out="name") runs `hddyn ARGS --out DIR --quiet` (one BLAS thread, as the
    package uses) and returns DIR; skips when no program is found. codes: the exit codes
    expected (default 0 only; a sweep with failed points exits 1)."""
    exe = os.environ.get("HDDYN") or shutil.which("hddyn")
    if not exe or not os.access(exe, os.X_OK):
        pytest.skip("no hddyn program to compare with")

    def run(*args, out="out", codes=(0,)):
        d = tmp_path / out
        env = dict(os.environ)
        env.pop("OPENBLAS_NUM_THREADS", None)
        rc = subprocess.run([exe, *map(str, args), "--out", str(d), "--quiet"], env=env).returncode
        assert rc in codes, f"hddyn {' '.join(map(str, args))}: exit {rc}, expected {codes}"
        return d

    return run


def read_csv(path):
    """A CSV file as {column: [text, ...]}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {h: [r[i] for r in rows[1:]] for i, h in enumerate(rows[0])}


def floats(col):
    return [float(x) if x != "" else float("nan") for x in col]


def read_json(path):
    with open(path) as f:
        return json.load(f)


def g9(x):
    """A number as summary.json's %.9g prints it, read back."""
    return float(f"{x:.9g}")


def on_threads(jobs):
    """Runs the functions `jobs` at once, each on a thread of its own, and returns their
    results in order (for the tests that the C code releases the GIL and shares nothing)."""
    out = [None] * len(jobs)

    def run(i):
        out[i] = jobs[i]()

    ts = [threading.Thread(target=run, args=(i,)) for i in range(len(jobs))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    return out
