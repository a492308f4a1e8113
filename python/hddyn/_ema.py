"""Experimental modal analysis: hddyn.frf (FRFs from time histories), hddyn.identify (modal
parameters from FRFs), hddyn.correlate (MAC between mode sets); the library's frf, identify
and correlate jobs, as the commands of the same names."""
import threading

import numpy as np

from . import _core as c
from ._core import ffi, lib

STAB_LABELS = ("new", "f", "fd", "fv", "stable")  # hdd_ema_stab_label
# FFTW's planner is not thread-safe (frf.h): estimates (which plan and destroy their own FFT)
# are made one at a time, whichever Python thread asks
_FFTW_PLANNER = threading.Lock()


def _label(set_, ref, k):
    buf = ffi.new("char[]", 256)
    lib.hdd_frf_set_label(set_, ref, k, buf, len(buf))
    return ffi.string(buf).decode()


def _dof(d):
    buf = ffi.new("char[]", 64)
    lib.hdd_dof_format(ffi.addressof(d), buf, len(buf))
    return ffi.string(buf).decode()


def _frf_dict(s, owner):
    """An FRF set as numpy views (no copies): H and coherence (lines, responses, references)."""
    nf, no, ni = s.nf, s.nresp, s.nref
    out = {
        "freq_hz": c.view(s.freq_hz, nf, owner),
        # H[f + nf (o + nresp i)]: line-fastest, reference-slowest
        "H": c.strides_view(s.H, (nf, no, ni), (1, nf, nf * no), owner, "c16"),
        "coherence": c.strides_view(s.coh, (nf, no, ni), (1, nf, nf * no), owner) if s.coh != ffi.NULL else None,
        "resp": [_label(s, 0, o) for o in range(no)],
        "ref": [_label(s, 1, i) for i in range(ni)],
        "navg": int(s.navg), "exp_tau_s": s.exp_tau_s,
        "rejected_hits": int(s.rejected_hits), "skipped_hits": int(s.skipped_hits),
    }
    if s.Gxx != ffi.NULL:
        out["Gxx"] = c.strides_view(s.Gxx, (nf, ni, ni), (1, nf, nf * ni), owner, "c16")
        out["Gxy"] = c.strides_view(s.Gxy, (nf, ni, no), (1, nf, nf * ni), owner, "c16")
        out["Gyy"] = c.strides_view(s.Gyy, (nf, no), (1, nf), owner)
    return out


class FRF(dict):
    """The result of hddyn.frf: a dict (freq_hz, H, coherence, resp, ref, ...) that also holds
    the C FRF set, so that hddyn.identify can fit it without a file."""

    def __init__(self, d, cset, job):
        super().__init__(d)
        self._set = cset
        self._job = job


def _refs(ref):
    if ref is None:
        raise TypeError("ref: the reference channel(s), 'NAME' or 'NAME@DOF' (as --ref)")
    if isinstance(ref, str):
        ref = ref.split(",")
    return [r.encode() for r in ref]


def frf(data, ref, set=None, text=None, config=None, out=None):
    """Frequency response functions from measured time histories (as `hddyn frf DATA --ref ...`;
    docs/ema.md).

    data: a CSV file (time_s, then one column per channel) or a UFF 58 file of time records;
    ref: the reference channel(s): "NAME" or "NAME@DOF" (a list, or comma-separated, as --ref);
    config: INI file of the frf keys (--config), text: INI text, set: {"spectra.nfft": 2048, ...};
    out: also write the command's files (frf.csv, frf.uff, summary.json, plots) there.

    Returns an FRF (a dict): freq_hz (lines), H (complex, lines x responses x references),
    coherence (same shape: ordinary, or multiple with several references), resp and ref (DOF
    labels or names), navg, exp_tau_s, rejected_hits, skipped_hits, and the spectra Gxx
    (lines x refs x refs), Gxy (lines x refs x responses), Gyy (lines x responses); every array
    is a read-only view of the C result."""
    err = c.new_err()
    sc = c.scenario(lib.hdd_frf_keys, lib.hdd_frf_nkeys, config, text, set, err)
    refs = _refs(ref)
    keep = [ffi.new("char[]", r) for r in refs]
    refs_c = ffi.new("char *[]", keep)
    job = c.make_run_write("frf", lambda jp, e: lib.hdd_frf_job_create(sc, str(data).encode(), refs_c, len(keep), jp, e),
                           out, err, lock=_FFTW_PLANNER)
    s = lib.hdd_frf_job_result(job)
    return FRF(_frf_dict(s, job), s, job)


def _ema_dict(r, fs, owner):
    nm, nd, ni, nf = r.nmodes, r.ndof, r.nref, r.nf
    poles = [r.poles[p] for p in range(r.npoles)]
    stab = {
        "order": np.array([p.order for p in poles], dtype=np.int64),
        "freq_hz": np.array([p.freq_hz for p in poles]),
        "damping_ratio": np.array([p.damping for p in poles]),
        "label": np.array([STAB_LABELS[p.label] for p in poles], dtype=object),
        "physical": np.array([bool(p.physical) for p in poles]),
        "mode": np.array([p.cluster + 1 if p.cluster >= 0 else 0 for p in poles], dtype=np.int64),
    }
    return {
        "freq_hz": c.view(r.freq_hz, nm, owner),
        "damping_ratio": c.view(r.damping, nm, owner),
        "lambda": c.view(getattr(r, "lambda"), nm, owner, "c16"),  # a Python keyword as a field name
        "dof": [_label(fs, 0, o) for o in range(nd)],
        "ref": [_label(fs, 1, i) for i in range(ni)],
        # shape[d + ndof k]: DOFs x modes
        "shapes": c.strides_view(r.shape, (nd, nm), (1, nd), owner, "c16"),
        "mass_normalised": bool(r.mass_normalised),
        "poles_per_mode": np.array([r.cluster_size[k] for k in range(nm)], dtype=np.int64),
        # residue[o + ndof (j + nref k)]: DOFs x references x modes
        "residues": c.strides_view(r.residue, (nd, ni, nm), (1, nd, nd * ni), owner, "c16"),
        "lower": c.strides_view(r.lower, (nd, ni), (1, nd), owner),
        "upper": c.strides_view(r.upper, (nd, ni), (1, nd), owner),
        "stabilisation": stab, "orders": int(r.norders), "rank_deficient": int(r.rank_deficient),
        "freq_fit_hz": c.view(r.freq_fit_hz, nf, owner),
        # H_synth[k + nf (o + ndof j)]: lines x DOFs x references
        "H_synth": c.strides_view(r.H_synth, (nf, nd, ni), (1, nf, nf * nd), owner, "c16"),
        "frac": c.strides_view(r.frac, (nd, ni), (1, nd), owner),
        "rel_error": c.strides_view(r.rel_error, (nd, ni), (1, nd), owner),
        "line0": int(r.line0),
    }


def identify(frf, set=None, text=None, config=None, out=None):
    """Modal parameters from FRFs (as `hddyn identify FRF`; pLSCF poles, stabilisation,
    automatic or manual selection, LSFD shapes; docs/ema.md).

    frf: a frf.csv or UFF 58 file of FRFs, or the result of hddyn.frf (fitted in memory);
    config: INI file of the identify keys (--config), text: INI text,
    set: {"identify.fmax_hz": 100, "selection.bands_hz": [10, 20, 40, 50], ...};
    out: also write the command's files (modes.csv, stabilisation.csv, summary.json, plots).

    Returns a dict: freq_hz, damping_ratio, lambda (corrected poles) per mode; dof and ref
    labels; shapes (DOFs x modes, complex; mass-normalised when mass_normalised);
    residues (DOFs x references x modes), lower, upper residuals; stabilisation (order,
    freq_hz, damping_ratio, label, physical, mode per pole, as stabilisation.csv); freq_fit_hz,
    H_synth (lines x DOFs x references) and per FRF frac and rel_error."""
    err = c.new_err()
    sc = c.scenario(lib.hdd_identify_keys, lib.hdd_identify_nkeys, config, text, set, err)
    if isinstance(frf, FRF):
        keep = frf  # the set must outlive the job: the result holds both
        create = lambda jp, e: lib.hdd_identify_job_create_set(sc, frf._set, b"<hddyn.frf result>", jp, e)  # noqa: E731
    else:
        keep, path = None, str(frf).encode()
        create = lambda jp, e: lib.hdd_identify_job_create(sc, path, jp, e)  # noqa: E731
    job = c.make_run_write("identify", create, out, err)
    owner = (job, keep)
    d = _ema_dict(lib.hdd_identify_job_result(job), lib.hdd_identify_job_frf(job), _Owner(owner))
    return d


class _Owner:
    """Keeps several C objects alive as one array owner (a job and the FRF set it borrows)."""

    def __init__(self, objs):
        self.objs = objs


def _modes_dict(ms, owner):
    if ms == ffi.NULL:
        return None
    n, nd = ms.nmodes, ms.ndof
    return {"freq_hz": c.view(ms.freq_hz, n, owner), "dof": [_dof(ms.dof[d]) for d in range(nd)],
            "shapes": c.strides_view(ms.shape, (nd, n), (1, nd), owner, "c16")}


def correlate(a, b=None, set=None, text=None, config=None, out=None):
    """MAC, mode pairs and COMAC of two mode sets (as `hddyn correlate A [B]`; docs/ema.md).

    a, b: a modes.csv (hddyn identify's, or mode,freq_hz then DOF columns) or an output
    directory of `hddyn modal`; b None: the auto-MAC of a. config/text/set: the correlate keys
    ({"correlate.min_mac": 0.6, "correlate.match": "coordinates", ...}); out: also write
    mac.csv, pairs.csv, comac.csv, summary.json and mac.png there.

    Returns a dict: mac (modes of A x modes of B), dof (the common DOFs, A's labels), pairs
    (a_mode, b_mode 1-based, a_freq_hz, b_freq_hz, freq_diff_pct, mac, as pairs.csv), comac per
    common DOF, and the mode sets a and b (freq_hz, dof, shapes)."""
    err = c.new_err()
    sc = c.scenario(lib.hdd_correlate_keys, lib.hdd_correlate_nkeys, config, text, set, err)
    pb = str(b).encode() if b is not None else ffi.NULL
    job = c.make_run_write("correlate", lambda jp, e: lib.hdd_correlate_job_create(sc, str(a).encode(), pb, jp, e),
                           out, err)
    r = lib.hdd_correlate_job_result(job)
    A = _modes_dict(lib.hdd_correlate_job_modes(job, 0), job)
    B = _modes_dict(lib.hdd_correlate_job_modes(job, 1), job)
    fb = (B or A)["freq_hz"]
    pa = np.array([r.pa[p] for p in range(r.npairs)], dtype=np.int64)
    pbm = np.array([r.pb[p] for p in range(r.npairs)], dtype=np.int64)
    return {
        "mac": c.strides_view(r.mac, (r.na, r.nb), (1, r.na), job),  # mac[i + na j]
        "dof": [_dof(r.dof[d]) for d in range(r.ndof)],
        "pairs": {"a_mode": pa + 1, "b_mode": pbm + 1, "a_freq_hz": A["freq_hz"][pa], "b_freq_hz": fb[pbm],
                  "freq_diff_pct": c.view(r.freq_diff_pct, r.npairs, job), "mac": c.view(r.pair_mac, r.npairs, job)},
        "comac": c.view(r.comac, r.ndof, job),
        "a": A, "b": B,
    }
