"""The cffi module's declarations are the public headers': every function and struct the headers
of the package (python/hddyn/_build.py HEADERS) declare, read again here from the source tree's
include/hddyn through the same preprocessing, is in the built module with the same C type
(function signatures, struct fields and their types); the hand-written part (_cdef_extra.h)
declares no libhddyn name; and the comparison reports a planted difference (a parameter
dropped, a field's type changed, a function missing), so it would see a binding that drifted."""
import importlib.util
import os
import re
import shutil

import cffi
import pytest

from conftest import src
from hddyn._hddyn import ffi as built_ffi
from hddyn._hddyn import lib as built_lib


def _generator():
    spec = importlib.util.spec_from_file_location("hdd_build", src("python", "hddyn", "_build.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _cc():
    cc = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not cc:
        pytest.skip("no C compiler to preprocess the headers with")
    return cc


@pytest.fixture(scope="module")
def header_cdef():
    return _generator().cdef_text(_cc(), src("include"))


def drift(cdef, ffi, lib):
    """Differences between the declarations of `cdef` (text) and the built module (ffi, lib)."""
    parsed = cffi.FFI()
    parsed.cdef(cdef)
    decls = parsed._parser._declarations
    out = []
    nfun = nstruct = 0
    for key, (tp, _) in decls.items():
        kind, _, name = key.partition(" ")
        if kind == "function":
            nfun += 1
            if not hasattr(lib, name):
                out.append(f"function {name}: not in the module")
                continue
            try:
                fp = tp.as_function_pointer() if hasattr(tp, "as_function_pointer") else tp
                want = ffi.typeof(fp.get_c_name())
            except ffi.error as e:
                out.append(f"function {name}: {e}")
                continue
            got = ffi.typeof(getattr(lib, name))
            if got is not want:
                out.append(f"function {name}: module {got.cname}, header {want.cname}")
        elif kind in ("struct", "union") and getattr(tp, "fldnames", None) is not None:
            nstruct += 1
            try:
                t = ffi.typeof(f"{kind} {name}")
            except ffi.error as e:
                out.append(f"{kind} {name}: {e}")
                continue
            fields = [(n, f.type) for n, f in (t.fields or [])]
            try:
                want = [(n, ffi.typeof(ft.get_c_name())) for n, ft in zip(tp.fldnames, tp.fldtypes) if n]
            except ffi.error as e:
                out.append(f"{kind} {name}: {e}")
                continue
            if [n for n, _ in fields] != [n for n, _ in want]:
                out.append(f"{kind} {name}: fields {[n for n, _ in fields]}, header {[n for n, _ in want]}")
            else:
                for (n, a), (_, b) in zip(fields, want):
                    if a is not b:
                        out.append(f"{kind} {name}.{n}: module {a.cname}, header {b.cname}")
    return out, nfun, nstruct


def test_module_declares_what_the_headers_declare(header_cdef):
    bad, nfun, nstruct = drift(header_cdef, built_ffi, built_lib)
    assert not bad, "\n".join(bad)
    assert nfun > 300 and nstruct > 40  # the headers' functions and structs were seen at all


def test_the_hand_written_part_declares_no_library_name():
    text = open(src("python", "hddyn", "_cdef_extra.h")).read()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    names = re.findall(r"\b(hdd_\w+)\s*\(", text)
    assert names and all(n.startswith("hdd_py_") for n in names), names


def test_a_drifted_declaration_is_reported(header_cdef):
    # a parameter dropped, as a hand-kept copy that missed a header change would have it
    old = re.search(r"int hdd_sweep_job_run\([^;]*\);", header_cdef).group(0)
    cut = header_cdef.replace(old, "int hdd_sweep_job_run(hdd_sweep_job *job, hdd_error *err);")
    bad, _, _ = drift(cut, built_ffi, built_lib)
    assert any(b.startswith("function hdd_sweep_job_run:") for b in bad) and len(bad) == 1, bad
    # a field's type changed
    s = re.search(r"typedef struct hdd_stability_mode \{[^}]*\}", header_cdef).group(0)
    cut = header_cdef.replace(s, s.replace("double damping_ratio;", "float damping_ratio;"))
    bad, _, _ = drift(cut, built_ffi, built_lib)
    assert bad == ["struct hdd_stability_mode.damping_ratio: module double, header float"], bad
    # a function the module does not have
    bad, _, _ = drift(header_cdef + "\nint hdd_no_such_function(int x);\n", built_ffi, built_lib)
    assert bad == ["function hdd_no_such_function: not in the module"], bad
