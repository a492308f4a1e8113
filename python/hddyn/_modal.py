"""hddyn.modal: natural frequencies and mode shapes of a finite-element deck (as `hddyn modal`)."""
import numpy as np

from . import _core as c
from ._core import ffi, lib


def modal(deck, modes=10, dofs=None):
    """Natural frequencies and mode shapes of an Abaqus/CalculiX deck (as `hddyn modal`).

    Returns a dict: freq_hz (nmodes), rigid (bool), gen_mass, residual, node_ids (nnodes),
    shapes (nmodes x nnodes x 6: ux uy uz rx ry rz, largest translation +1), participation
    and effective_mass (nmodes x 6), total_mass, centre_of_mass, solver. The arrays are
    read-only views of the solution's own memory (no copies)."""
    err = c.new_err()
    m = ffi.new("hdd_fe_model **")
    c.check(lib.hdd_fe_inp_read(str(deck).encode(), m, ffi.NULL, err), err)
    m = ffi.gc(m[0], lib.hdd_fe_model_free)
    o = ffi.new("hdd_fe_options *")
    lib.hdd_fe_options_default(o)
    o.nmodes = int(modes)
    if dofs is not None:
        mask = ffi.new("unsigned *")
        c.check(lib.hdd_fe_dofs_parse(dofs.encode(), mask, err), err)
        o.dof_mask = mask[0]
    cancel = c.cancel_flag()
    lib.hdd_py_fe_set_cancel(o, cancel)
    res = ffi.new("hdd_fe_modes **")
    rc = c.interruptible(lambda: lib.hdd_fe_modal(m, o, res, err), cancel, err)
    c.check(rc, err)
    r = ffi.gc(res[0], lib.hdd_fe_modes_free)
    nm, nn = r.nmodes, r.nnodes
    return {
        "freq_hz": c.view(r.freq_hz, nm, r),
        "rigid": np.array([bool(r.rigid[i]) for i in range(nm)]),
        "gen_mass": c.view(r.gen_mass, nm, r),
        "residual": c.view(r.residual, nm, r),
        "node_ids": np.array([lib.hdd_py_fe_model_node_id(m, i) for i in range(lib.hdd_py_fe_model_nnodes(m))]),
        "shapes": c.view(r.shape, (nm, nn, 6), r),
        "participation": c.view(r.partic, (nm, 6), r),
        "effective_mass": c.view(r.eff_mass, (nm, 6), r),
        "total_mass": r.total_mass,
        "centre_of_mass": np.array(list(r.com)),
        "solver": c.text(r.solver),
    }
