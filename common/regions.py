"""Velocity-probe regions: horizontal bands, as the shaded areas of Trent's Fig. 2.

Shared by the DEM (disc centres) and the FEM (mesh nodes). Membership is Lagrangian: a
point belongs to a region if its *initial* centre
lies in the band, so the probe follows the same material throughout a run.

Default layout (the paper does not give its bounds): ``n`` bands of thickness
``thickness`` (default 4 mm, about two particle layers) whose centres are evenly
spaced from the bottom of the sample to its top. Band 1 therefore holds the driven
bottom layer and band ``n`` touches the free surface.
"""
from __future__ import annotations

import numpy as np


def default_bands(y_bottom: float, y_top: float, n: int = 6, thickness: float = 4e-3):
    """Bands as an (n, 2) array of [y_lo, y_hi] in m; band 0 at the bottom."""
    if n < 1:
        raise ValueError(f"regions.n = {n!r}: must be an integer >= 1")
    if not thickness > 0:
        raise ValueError(f"regions.thickness = {thickness!r}: must be a positive length in m")
    if not y_top > y_bottom:
        raise ValueError(f"regions: y_top ({y_top}) must exceed y_bottom ({y_bottom})")
    h = min(thickness, (y_top - y_bottom) / n)
    if n == 1:
        lo = np.array([y_bottom])
    else:
        lo = y_bottom + np.arange(n) * (y_top - y_bottom - h) / (n - 1)
    return np.column_stack([lo, lo + h])


def membership(y: np.ndarray, bands: np.ndarray) -> np.ndarray:
    """(n_regions, N) boolean mask: particle centre y inside band [lo, hi]."""
    y = np.asarray(y)
    bands = np.asarray(bands, dtype=float)
    return (y[None, :] >= bands[:, :1]) & (y[None, :] <= bands[:, 1:])


def names(n: int) -> list[str]:
    return [f"region_{k + 1}" for k in range(n)]
