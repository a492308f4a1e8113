"""Generates the C source of hddyn's cffi extension module (hddyn._hddyn).

Run by the project's CMake build (target hddyn_python): `python3 _build.py OUT.c`. CMake then
compiles OUT.c against the public headers and links it to libhddyn.so, so no setuptools or
distutils step is involved. The declarations the extension exposes are in _cdef.h.
"""
import os
import sys

import cffi

HERE = os.path.dirname(os.path.abspath(__file__))

PREAMBLE = r"""
#include <signal.h>
#include <hddyn/core.h>
#include <hddyn/io.h>
#include <hddyn/actuator.h>
#include <hddyn/fe.h>
#include <hddyn/fe_inp.h>
#include <hddyn/rotor.h>
#include <hddyn/rotordyn.h>
#include <hddyn/servo.h>
#include <hddyn/servo_loop.h>
#include <hddyn/servo_pivot.h>
#include <hddyn/sweep.h>
#include <hddyn/stability.h>
#include <hddyn/update.h>
/* after fe.h (update.h): complex.h's macro I would clash with fe.h's field I */
#include <hddyn/frf.h>
#include <hddyn/ema.h>
#include <stdio.h>
#include <stdlib.h>

/* small accessors the Python side needs (fields of public structs) */
static size_t hdd_py_fe_model_nnodes(const hdd_fe_model *m) { return m->nnodes; }
static long hdd_py_fe_model_node_id(const hdd_fe_model *m, size_t i) { return m->nodes[i].id; }
static const hdd_key_spec *hdd_py_spindle_keys(size_t *n)
{
    *n = hdd_spindle_nkeys;
    return hdd_spindle_keys;
}
static void hdd_py_fe_set_cancel(hdd_fe_options *o, const volatile hdd_cancel_flag *cancel) { o->cancel = cancel; }
"""


def main(out_c):
    ffi = cffi.FFI()
    with open(os.path.join(HERE, "_cdef.h")) as f:
        ffi.cdef(f.read())
    ffi.set_source("hddyn._hddyn", PREAMBLE)
    tmp = out_c + ".tmp"
    ffi.emit_c_code(tmp)
    os.replace(tmp, out_c)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: _build.py OUT.c")
    main(sys.argv[1])
