"""Probe regions of a disc assembly: the shared band layout (``common.regions``) applied
to the initial disc centres, refusing a band that would record nothing."""
from __future__ import annotations

import numpy as np

from common import regions as _bands
from common.errors import ConfigError
from common.regions import default_bands, names  # noqa: F401  (the layout used by dem.simulate)


def membership(y0: np.ndarray, bands: np.ndarray, field: str = "output.regions") -> np.ndarray:
    """(n_regions, N) mask of the discs whose initial centre ``y0`` lies in each band.

    A band holding no disc centre would give an all-NaN history, so it is a ConfigError:
    "outside the sample" when it lies beyond every centre, else "holds no disc".
    """
    y0 = np.asarray(y0, dtype=float)
    bands = np.asarray(bands, dtype=float)
    members = _bands.membership(y0, bands)
    for k in np.flatnonzero(~members.any(axis=1)):
        lo, hi = (float(b) for b in bands[k])
        span = f"disc centres span y = {y0.min():.6g} .. {y0.max():.6g} m"
        where = "lies outside the sample" if (hi < y0.min() or lo > y0.max()) else "holds no disc centre"
        raise ConfigError(f"{field}: region {k + 1} = [{lo:.6g}, {hi:.6g}] m {where} ({span}); "
                          "every probe band must hold at least one disc centre: change "
                          f"{field}.bands, or use fewer or thicker bands ({field}.n, {field}.thickness)")
    return members
