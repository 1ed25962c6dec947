"""Driven disc sets: which discs a ``drive`` entry moves (``select``), and the engine's
allocation-free history evaluation (``evaluate_into``).

The velocity histories themselves are shared with the FEM and live in ``common.history``.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from common.errors import ConfigError


def select(sel: dict, pos: np.ndarray, name: str) -> np.ndarray:
    """Sorted indices of the discs picked by a ``drive[].select`` mapping (exactly one of
    ``lowest``, ``ids``, ``y_below``). Picking no disc, or every disc (nothing left free
    to carry a wave), is a ConfigError naming the entry."""
    n = pos.shape[0]
    field = f"drive[{name}].select"
    if len(sel) != 1:
        raise ConfigError(field, sel, "exactly one of lowest, ids, y_below")
    (key, val), = sel.items()
    if key == "ids":
        ids = np.asarray(val, dtype=np.int64)
        if ids.size and (ids.max() >= n or ids.min() < 0):
            raise ConfigError(f"{field}.ids", val, f"disc indices in [0, N - 1 = {n - 1}]")
        ids = np.unique(ids)
    elif key == "lowest":
        if not 1 <= val <= n:
            raise ConfigError(f"{field}.lowest", val, f"between 1 and N = {n} discs")
        ids = np.sort(np.lexsort((pos[:, 0], pos[:, 1]))[:val])
    elif key == "y_below":
        ids = np.flatnonzero(pos[:, 1] < val)
    else:
        raise ConfigError(field, sel, "exactly one of lowest, ids, y_below")
    if ids.size == 0:
        raise ConfigError(f"{field}.{key}", val, f"a selection of at least one disc (it picks none; "
                          f"disc centres span y = {pos[:, 1].min():.6g} .. {pos[:, 1].max():.6g} m)")
    if ids.size == n:
        raise ConfigError(f"{field}.{key}", val, f"a selection that leaves some of the N = {n} discs "
                          "free (it picks every disc, so no wave can travel)")
    return ids


@njit(cache=True)
def evaluate_into(t, values, time, out):
    """Write a history table's value at ``time`` into out (3,), allocation-free (the engine's step loop).

    The same arithmetic as ``common.history.evaluate``: linear between breakpoints, the
    later value at a repeated time, the end values held outside the table.
    """
    k = np.searchsorted(t, time, side="right")  # first breakpoint strictly after time
    if k == 0:
        out[:] = values[0]
        return
    if k >= t.size:
        out[:] = values[t.size - 1]
        return
    t0 = t[k - 1]
    t1 = t[k]
    if t1 <= t0:
        out[:] = values[k - 1]
        return
    s = (time - t0) / (t1 - t0)
    for c in range(out.size):
        out[c] = (1.0 - s) * values[k - 1, c] + s * values[k, c]
