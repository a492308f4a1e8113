"""hddyn.rotor: the gyroscopic finite-element rotor (the library's rotor job, as `hddyn rotor`)."""
import math

import numpy as np

from . import _core as c
from ._core import ffi, lib

_RPM = math.pi / 30
_HZ = 1 / (2 * math.pi)
WHIRL = ("forward", "backward", "mixed")


def _campbell(camp, shapes):
    """The Campbell table as (speeds x modes) arrays; a speed with fewer modes than asked is
    padded with NaN (branch -1)."""
    ns, nm = camp.nspeeds, camp.nmodes
    speed = np.empty(ns)
    cols = {k: np.full((ns, nm), np.nan) for k in ("wn_hz", "wd_hz", "damping_ratio", "log_dec", "s_re", "s_im")}
    branch = np.full((ns, nm), -1, dtype=np.int64)
    whirl = np.full((ns, nm), "", dtype=object)
    nmodes = np.zeros(ns, dtype=np.int64)
    residual = np.empty(ns)
    ndof = camp.at[0].ndof if ns else 0
    sh = np.full((ns, ndof, nm), np.nan + 0j) if shapes else None
    for k in range(ns):
        md = camp.at[k]
        n = md.nmodes
        nmodes[k] = n
        speed[k] = md.omega / _RPM
        residual[k] = md.residual
        wn, wd = c.copy(md.wn, n), c.copy(md.wd, n)
        cols["wn_hz"][k, :n] = wn * _HZ
        cols["wd_hz"][k, :n] = wd * _HZ
        cols["damping_ratio"][k, :n] = c.copy(md.zeta, n)
        cols["log_dec"][k, :n] = c.copy(md.logdec, n)
        cols["s_re"][k, :n] = c.copy(md.s_re, n)
        cols["s_im"][k, :n] = c.copy(md.s_im, n)
        for j in range(n):
            branch[k, j] = camp.branch[k * nm + j] + 1
            whirl[k, j] = WHIRL[md.whirl[j]]
        if shapes and n:
            sh[k, :, :n].real = c.copy(md.shape_re, ndof * n).reshape(n, ndof).T
            sh[k, :, :n].imag = c.copy(md.shape_im, ndof * n).reshape(n, ndof).T
    out = {"speed_rpm": speed, "nmodes": nmodes, "branch": branch, "whirl": whirl, "residual": residual}
    out.update(cols)
    if shapes:
        out["shapes"] = sh  # (speed, DOF 4 node + (u, v, theta, psi), mode), unit 2-norm
    return out


def rotor(file=None, set=None, text=None, shapes=False, out=None):
    """Campbell diagram, critical speeds, onset of instability and unbalance response of a
    gyroscopic FE rotor (as `hddyn rotor`; docs/rotor.md).

    file: INI scenario (None: the built-in thesis spindle, examples/rotor/thesis_spindle.ini);
    text: scenario text instead of a file; set: {"analysis.modes": 8, "disk.left.node": 3, ...}
    overrides. shapes=True adds the complex mode shapes of every speed to the Campbell table;
    out: also write the command's files (campbell.csv, ..., summary.json, plots) there.

    Returns a dict:
      campbell: speed_rpm (nspeeds), and (nspeeds x nmodes) arrays mode by mode as
        campbell.csv: branch (1-based), wn_hz, wd_hz, damping_ratio, log_dec, whirl; s_re, s_im
        (eigenvalues, 1/s), nmodes per speed, residual per speed;
      critical_speeds: branch, whirl, harmonic, speed_rpm (as critical_speeds.csv);
      stability: onset_rpm (None when stable over the range), branch, zeta_tol;
      unbalance: None, or speed_rpm (nresp), z_m (mesh nodes), X (complex, nresp x nodes x 4:
        u, v, theta, psi), amp_x_m, phase_x_deg, amp_y_m, phase_y_deg, major_m, minor_m
        (nresp x nodes), input_node (the mesh node of each input node, as unbalance.csv lists);
      torsion_hz, axial_hz (rotor.torsion = true) or None; model: mass_kg, nodes, z_m;
      first_forward_critical_rpm, first_backward_critical_rpm, max_residual, mac_min."""
    err = c.new_err()
    default = (ffi.cast("char *", lib.hdd_rotordyn_default_name), lib.hdd_rotordyn_default_text())
    sc = c.family_scenario(lib.hdd_rotordyn_keys, lib.hdd_rotordyn_nkeys, file, text, set, err, default=default)
    job = c.make_run_write("rotordyn", lambda jp, e: lib.hdd_rotordyn_job_create(sc, jp, e), out, err)

    camp = lib.hdd_rotordyn_job_campbell(job)
    n = ffi.new("size_t *")
    cr = lib.hdd_rotordyn_job_criticals(job, n)
    crit = [cr[i] for i in range(n[0])]
    crits = {
        "branch": np.array([x.branch + 1 for x in crit], dtype=np.int64),
        "whirl": np.array([WHIRL[x.whirl] for x in crit], dtype=object),
        "harmonic": np.array([x.harmonic for x in crit]),
        "speed_rpm": np.array([x.omega / _RPM for x in crit]),
    }
    r = ffi.new("hdd_rd_results *")
    c.check(lib.hdd_rotordyn_job_results(job, r), err)
    m = lib.hdd_rotordyn_job_model(job)
    nn = m.nnodes
    z = c.copy(m.z, nn)

    def first(whirl):
        for x in crit:
            if x.harmonic == 1 and x.whirl == whirl:
                return x.omega / _RPM
        return None

    unb = None
    if r.nresp:
        nr, nd = r.nresp, r.ndof
        re = c.view(r.resp_re, (nr, nd), job)
        im = c.view(r.resp_im, (nr, nd), job)
        X = np.empty((nr, nd), dtype=complex)  # not re + 1j im, which turns a -0.0 imaginary part into +0.0
        X.real, X.imag = re, im
        X = X.reshape(nr, nn, 4)
        U, V = X[:, :, 0], X[:, :, 1]
        major = np.empty((nr, nn))
        minor = np.empty((nr, nn))
        a, b = ffi.new("double *"), ffi.new("double *")
        for k in range(nr):
            for i in range(nn):
                lib.hdd_rotordyn_orbit(U[k, i].real, U[k, i].imag, V[k, i].real, V[k, i].imag, a, b)
                major[k, i], minor[k, i] = a[0], b[0]
        unb = {
            "speed_rpm": c.copy(r.resp_speeds, nr) / _RPM, "z_m": z, "X": X,
            "amp_x_m": np.hypot(U.real, U.imag), "phase_x_deg": np.arctan2(U.imag, U.real) * 180 / math.pi,
            "amp_y_m": np.hypot(V.real, V.imag), "phase_y_deg": np.arctan2(V.imag, V.real) * 180 / math.pi,
            "major_m": major, "minor_m": minor, "input_node": np.arange(0, nn, r.refine),
        }
    chains = [c.copy(r.chain_hz[q], r.nchain[q]) if r.torsion else None for q in range(2)]
    return {
        "campbell": _campbell(camp, shapes),
        "critical_speeds": crits,
        "first_forward_critical_rpm": first(lib.HDD_RD_FORWARD),
        "first_backward_critical_rpm": first(lib.HDD_RD_BACKWARD),
        "stability": {"onset_rpm": r.onset / _RPM if r.unstable else None,
                      "branch": r.onset_branch + 1 if r.unstable else None, "zeta_tol": r.zeta_tol},
        "unbalance": unb,
        "torsion_hz": chains[0], "axial_hz": chains[1],
        "operating_rpm": r.operating / _RPM if r.operating > 0 else None,
        "model": {"mass_kg": lib.hdd_rotordyn_model_mass(m), "nodes": nn, "z_m": z},
        "max_residual": r.max_residual, "mac_min": camp.mac_min,
    }
