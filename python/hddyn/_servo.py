"""hddyn.servo: the sampled-data track-following servo and its position-error budget
(the library's servo job, as `hddyn servo`)."""
import math

import numpy as np

from . import _core as c
from ._core import ffi, lib

SOURCES = ("rro", "force", "flutter", "noise")
_BUDGET = ("rpe_pp", "nrpe_3sigma", "tpe_pp", "pes_3sigma")


def _loop_dict(l, to_pct):
    """One regime's frequency-domain analysis (summary.json's "margins")."""
    if l == ffi.NULL:
        return None
    mg = l.margins
    two_pi = 2 * math.pi
    g = [mg.gain[i] for i in range(mg.ngain)]
    p = [mg.phase[i] for i in range(mg.nphase)]

    def cross(xs):
        return {
            "freq_hz": np.array([x.w / two_pi for x in xs]),
            "mag_db": np.array([x.mag_db for x in xs]),
            "phase_deg": np.array([x.phase_deg for x in xs]),
            "margin": np.array([x.margin for x in xs]),
            "rising": np.array([bool(x.rising) for x in xs], dtype=bool),
        }

    pred = {"lyapunov": 100 * l.nrpe3_lyap_total / to_pct, "spectral": 100 * l.nrpe3_spec_total / to_pct}
    for k in range(1, len(SOURCES)):
        pred[SOURCES[k]] = 100 * l.nrpe3_lyap[k] / to_pct
    return {
        "gain_crossovers": cross(g),  # margin: phase margin, deg
        "phase_crossovers": cross(p),  # margin: gain margin, dB
        "gain_margin_db": mg.gm_db,  # the smallest |margin| of each kind (NaN: none)
        "phase_margin_deg": mg.pm_deg,
        "crossover_hz": g[0].w / two_pi if g else math.nan,
        "peak_sensitivity_db": mg.peak_s_db,
        "peak_sensitivity_hz": mg.peak_s_w / two_pi,
        "stable": bool(l.stable),
        "closed_loop_pole_modulus": l.pole_radius,
        "nrpe_3sigma_pred_pct": pred,
    }


def _freqresp(job, i, free, err):
    fr = ffi.new("hdd_servo_loop_fr **")
    c.check(lib.hdd_servo_job_freqresp(job, i, free, fr, err), err)
    fr = ffi.gc(fr[0], lib.hdd_servo_loop_fr_free)
    n = fr.n
    return {
        "freq_hz": c.view(fr.freq_hz, n, fr),
        "plant": c.view(fr.plant, n, fr, "c16"),
        "controller": c.view(fr.controller, n, fr, "c16"),
        "open_loop": c.view(fr.open_loop, n, fr, "c16"),
        "sensitivity": c.view(fr.sens, n, fr, "c16"),
        "complementary": c.view(fr.comp, n, fr, "c16"),
    }


def servo(file=None, set=None, text=None, models="nominal", threads=0, out=None):
    """The head-positioning servo in track following (as `hddyn servo`; docs/servo.md).

    file: INI scenario (None: the built-in thesis scenario, examples/servo/thesis.ini);
    text: scenario text; set: {"servo.revolutions": 20, ...} overrides (applied last);
    models: "nominal" (case 1) or "all" (every member of the plant family); threads: OpenMP
    threads over the cases (0: OpenMP's default); out: also write the command's files (pes.csv,
    budget.csv, margins.csv, freqresp.csv, summary.json, plots, ...) into that directory.

    Returns a dict:
      budget: per case run, numpy arrays with budget.csv's columns (case, model, loopgain,
        rpe_pp_nm, rpe_pp_pct, nrpe_3sigma_nm, ..., pes_3sigma_pct and <source>_rpe_pp_pct,
        <source>_nrpe_3sigma_pct for each disturbance alone, NaN for a nonlinear plant) and
        stable, closed_loop_pole_modulus;
      margins: per case, margins.csv's frequency-domain columns (gain_margin_db,
        phase_margin_deg, crossover_hz, peak_sensitivity_db);
      loop, loop_free: the PES case's loop analysis (every crossover, margins, |S| peak,
        closed-loop stability, predicted NRPE), loop_free for the pivot's free regime or None;
      freqresp: the PES case's complex responses (freq_hz, plant, controller, open_loop,
        sensitivity, complementary) on freqresp.csv's grid;
      pes: the PES case's time history (pes.csv's columns: time_s, pes_m, pes_track, u,
        y_track, rro_track, flutter_track, noise_track, force; views of the job's arrays
        where no unit conversion is needed);
      rpe: sector, rpe_nm, rpe_pct; summary: summary.json's settings and mean/worst."""
    if models not in ("nominal", "all"):
        raise ValueError(f"models={models!r}: 'nominal' or 'all'")
    err = c.new_err()
    base = (b"built-in thesis scenario", lib.hdd_servo_pivot_default_scenario())
    sc = c.scenario(lib.hdd_servo_keys, lib.hdd_servo_nkeys, file, text, set, err, base=base)
    mo = lib.HDD_SERVO_MODELS_ALL if models == "all" else lib.HDD_SERVO_MODELS_NOMINAL
    job = c.make_run_write("servo", lambda jp, e: lib.hdd_servo_job_create(sc, mo, jp, e), out, err,
                           extra=(int(threads),))

    pitch = lib.hdd_servo_job_track_pitch(job)
    pv = ffi.new("hdd_servo_pes_view *")
    c.check(lib.hdd_servo_job_pes(job, pv), err)
    um = pv.unit_m
    to_pct = pitch / um  # position units per track pitch

    def pct(v):  # the same arithmetic as the C writers: 100 v unit_m / pitch
        return 100.0 * v * um / pitch

    def nm(v):
        return 1e9 * v * um

    ncases = lib.hdd_servo_job_ncases(job)
    cv = ffi.new("hdd_servo_case_view *")
    views = []
    for i in range(ncases):
        c.check(lib.hdd_servo_job_case(job, i, cv), err)
        views.append(ffi.new("hdd_servo_case_view *", cv[0]))
    b = {"case": np.array([v.cs.index + 1 for v in views]), "model": np.array([v.cs.model for v in views]),
         "loopgain": np.array([v.cs.loopgain for v in views])}
    for q in _BUDGET:
        b[q + "_nm"] = np.array([nm(getattr(v.total, q)) for v in views])
        b[q + "_pct"] = np.array([pct(getattr(v.total, q)) for v in views])
    for k, s in enumerate(SOURCES):
        for q in ("rpe_pp", "nrpe_3sigma"):
            b[f"{s}_{q}_pct"] = np.array([pct(getattr(v.part[k], q)) if v.have_parts else math.nan for v in views])
    b["stable"] = np.array([None if v.stable < 0 else bool(v.stable) for v in views], dtype=object)
    b["closed_loop_pole_modulus"] = np.array([v.rho if v.stable >= 0 else math.nan for v in views])
    b["revolutions_evaluated"] = np.array([v.total.revolutions for v in views])
    mcols = ("gain_margin_db", "phase_margin_deg", "crossover_hz", "peak_sensitivity_db")
    loops = [_loop_dict(v.loop, to_pct) for v in views]
    margins = {"model": b["model"], "loopgain": b["loopgain"]}
    for col in mcols:
        margins[col] = np.array([l[col] if l else math.nan for l in loops])

    pi = pv.index
    n, nu, m = pv.n, pv.nu, lib.hdd_servo_job_timing(job).multirate
    t = lib.hdd_servo_job_timing(job)
    ts = lib.hdd_servo_ts(t)
    tr = um / pitch
    ns = t.sectors
    pes = c.view(pv.pes, n, job)
    u = c.view(pv.u, nu, job)
    hist = {
        "time_s": np.arange(n) * ts,
        "pes": pes,  # position units (the plant's output unit, summary["unit"])
        "pes_m": pes * um,
        "pes_track": pes * tr,
        "u": u[::m],  # at the PES instants, as pes.csv
        "u_fast": u,  # every plant-input sample (Tu = Ts / m)
        "y_track": c.view(pv.y, n, job) * tr,
        "rro_track": c.view(pv.src[lib.HDD_SERVO_SRC_RRO], n, job) * tr,
        "flutter_track": c.view(pv.src[lib.HDD_SERVO_SRC_FLUTTER], n, job) * tr,
        "noise_track": c.view(pv.src[lib.HDD_SERVO_SRC_NOISE], n, job) * tr,
        "force": c.view(pv.src[lib.HDD_SERVO_SRC_FORCE], nu, job)[::m],
    }
    # rpe.csv: RPE of absolute sector k (the budget's RPE[j] starts at the first kept sample)
    skip = lib.hdd_servo_job_skip(job)
    rpe_kept = c.view(pv.rpe, ns, job)
    rpe_abs = rpe_kept[(np.arange(ns) + ns - skip % ns) % ns]
    rpe = {"sector": np.arange(ns), "rpe_nm": nm(rpe_abs), "rpe_pct": pct(rpe_abs)}

    plant = lib.hdd_servo_job_plant(job)
    summary = {
        "plant_kind": c.text(plant.ops.name), "rpm": t.rpm, "sectors": ns, "multirate": m, "ts_s": ts,
        "revolutions": t.revolutions, "skipped_samples": skip,
        "revolutions_evaluated": int(views[0].total.revolutions), "track_pitch_m": pitch,
        "unit": "m" if plant.unit == lib.HDD_SERVO_UNIT_M else "track", "cases": ncases,
        "pes_case": int(views[pi].cs.index + 1),
    }
    for q in _BUDGET:
        v = b[q + "_pct"]
        iw = int(np.argmax(v))  # the first of equal worst, as the C writer
        total = 0.0
        for x in v:  # summed in order, as the C writer does
            total += float(x)
        summary[q + "_pct"] = {"mean": total / len(v), "worst": float(v[iw]),
                               "worst_case": int(b["case"][iw])}
    free = _loop_dict(views[pi].loop_free, to_pct)
    out = {
        "summary": summary, "budget": b, "margins": margins, "loop": loops[pi], "loop_free": free,
        "pes": hist, "rpe": rpe,
        "freqresp": _freqresp(job, pi, 0, err) if views[pi].loop != ffi.NULL else None,
    }
    return out
