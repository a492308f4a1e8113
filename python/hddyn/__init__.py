"""hddyn: vibration analysis of hard-disk-drive mechanics, from Python.

A thin layer over libhddyn (the C library the `hddyn` program is built on). Each function
runs one analysis with the same inputs as the command of the same name: an INI scenario
file or ``text=`` scenario text, and ``set={"section.key": value}`` overrides, and returns
numpy arrays and plain dicts. Large arrays are read-only views of the C result's own memory
(the result stays alive as long as an array refers to it). Errors raise :class:`HddynError`
carrying the library's "file:line: message" and the exit code the command would return (2 bad
input, 1 analysis failure). The C code runs with the GIL released (cffi's default), so runs on
several Python threads proceed in parallel; Ctrl-C stops a long run (the library polls a
cancel flag) and raises KeyboardInterrupt.

One module per area: _actuator, _modal, _spindle, _servo, _rotor, _ema (frf, identify,
correlate), _update, _sweep, _stability (and _core, what they share).
"""
import os as _os

from ._core import HddynError, ffi, lib
from ._actuator import HISTORY_COLUMNS, actuator
from ._ema import FRF, correlate, frf, identify
from ._modal import modal
from ._rotor import rotor
from ._servo import servo
from ._spindle import spindle
from ._stability import stability
from ._sweep import sweep
from ._update import update

__all__ = ["HddynError", "actuator", "modal", "spindle", "servo", "rotor", "frf", "identify", "correlate", "update", "sweep", "stability",
           "version", "blas", "blas_threads"]
__version__ = "0.1.0"


def blas_threads(n):
    """Asks OpenBLAS's pthread build for n threads in every later BLAS call of the process
    (numpy's too, when numpy runs on the same OpenBLAS). Returns True if it did, False for a
    BLAS that has nothing to set. On import hddyn asks for one thread, as the hddyn program
    does (its analyses parallelise over cases and points themselves, run faster on one BLAS
    thread, and so give the program's numbers bit for bit), unless OPENBLAS_NUM_THREADS is set."""
    return bool(lib.hdd_blas_set_threads(int(n)))


if not _os.environ.get("OPENBLAS_NUM_THREADS"):
    blas_threads(1)


def version():
    """The library's version string."""
    return __version__


def blas():
    """Which BLAS/LAPACK the library runs on (as `hddyn --version` says)."""
    buf = ffi.new("char[]", 512)
    lib.hdd_blas_describe(buf, len(buf))
    return ffi.string(buf).decode()
