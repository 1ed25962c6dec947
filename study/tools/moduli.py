"""Quasi-static moduli of a built column: ``dem.homogenise.effective_moduli`` called with the
model and state instead of their arrays (positions, radii, width, bonds, masses)."""
from __future__ import annotations

import numpy as np


def moduli_of(model, state, *, affine=False) -> dict:
    """The relaxed effective moduli of the bond network of ``model`` (``dem.simulate.build``)
    at ``state``: ``dem.homogenise.effective_moduli``'s record (C, M = C22, E, nu, rho_eff,
    c_static, ...). ``affine``: every disc follows the homogeneous strain (no relaxation, no
    rotation), the affine (Voigt) bound."""
    from dem import homogenise
    kw = {"boundary": np.ones(model.radius.size, bool)} if affine else {}
    return homogenise.effective_moduli(state.pos, model.radius, model.width, model.bonds, model.mass, **kw)
