"""Probe regions of a disc assembly: the shared band layout (``common.regions``) applied
to the initial disc centres, with a recorded warning for a band that records nothing."""
from __future__ import annotations

import numpy as np

from common import regions as _bands
from common.warn import warn


def membership(y0: np.ndarray, bands: np.ndarray, field: str = "output.regions") -> np.ndarray:
    """(n_regions, N) mask of the discs whose initial centre ``y0`` lies in each band.

    A band holding no disc centre gives an all-NaN history: accepted (micro-systems of a
    few discs need no probes), but warned about and recorded in the output's ``warnings``.
    """
    y0 = np.asarray(y0, dtype=float)
    bands = np.asarray(bands, dtype=float)
    members = _bands.membership(y0, bands)
    for k in np.flatnonzero(~members.any(axis=1)):
        lo, hi = (float(b) for b in bands[k])
        where = "lies outside them" if (hi < y0.min() or lo > y0.max()) else "falls between them"
        warn(f"{field}: probe region {k + 1} = [{lo:.6g}, {hi:.6g}] m holds no disc centre (disc "
             f"centres span y = {y0.min():.6g} .. {y0.max():.6g} m; the band {where}), so its "
             f"velocity history is NaN; change {field}.bands, n or thickness")
    return members
