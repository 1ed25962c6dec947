"""The material's speed in the size study: c_inf = sqrt(C22 / rho_wave) of doubly periodic
cells of the column generator's packing (``dem.bloch.deposit_cell`` + ``periodic_moduli``)."""
from __future__ import annotations

import math

from common.config import merge


def periodic_speed(cell, bonds_cfg, rho):
    """c_inf = sqrt(C22 / rho_wave) (m/s) of a doubly periodic cell under ``bonds_cfg``:
    the relaxed periodic modulus (``dem.bloch.periodic_moduli``) over the wrapping backbone's
    mass per cell area; NaN where the bonded network does not wrap the cell."""
    from dem import bloch

    from ..dispersion import cell_case
    sub, sb, rec = cell_case(cell, bonds_cfg)
    if not (rec["wraps_x"] and rec["wraps_y"]):
        return math.nan
    C = bloch.periodic_moduli(sub, sb)
    rho_w = rho * math.pi * float((sub.radius ** 2).sum()) / sub.area
    return math.sqrt(C[1, 1] / rho_w)


def cell_speeds(bonds_by_fig, rho, height, width_factor, seed, radius=1e-3):
    """{figure: c_inf} (m/s) of one periodic deposit cell (``dem.bloch.deposit_cell``, the
    column generator's packing) under each figure's bonds (:func:`periodic_speed`)."""
    from dem import bloch
    from dem.assembly import default_width
    cell, _ = bloch.deposit_cell(height=height, width=default_width() * width_factor,
                                 radius=radius, seed=seed)
    return {fig: periodic_speed(cell, b, rho) for fig, b in bonds_by_fig.items()}


def raw_bonds(raw, alpha):
    """The resolved bond settings of a figure's raw config with bond half-width ``alpha``."""
    from dem.config import resolve
    return resolve(merge(raw, {"bonds": {"alpha": float(alpha)}}))["bonds"]
