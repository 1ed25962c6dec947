"""Exact solutions used to verify both the DEM and the FEM.

:func:`dalembert_fixed_free`: the 1-D wave in a column whose base velocity is prescribed
and whose top is free (method of images).
"""
from __future__ import annotations

import numpy as np

__all__ = ["dalembert_fixed_free"]


def _history_function(history, component):
    """A vectorised g(s) from a callable or a common.history.History (later value wins at a jump)."""
    if hasattr(history, "t") and hasattr(history, "values"):
        ht = np.asarray(history.t, dtype=float)
        hv = np.asarray(history.values, dtype=float)
        hv = hv[:, component] if hv.ndim == 2 else hv

        def g(s):
            s = np.asarray(s, dtype=float)
            k = np.searchsorted(ht, s, side="right")        # first breakpoint strictly after s
            k0 = np.clip(k - 1, 0, ht.size - 1)
            k1 = np.clip(k, 0, ht.size - 1)
            t0, t1 = ht[k0], ht[k1]
            w = np.where(t1 > t0, (s - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0.0)
            w = np.clip(w, 0.0, 1.0)
            return (1.0 - w) * hv[k0] + w * hv[k1]
        return g
    if callable(history):
        return lambda s: np.asarray(history(s), dtype=float)
    raise ValueError("history: need a callable g(t) -> velocity (m/s) or a common.history.History")


def dalembert_fixed_free(t, y, c, length, history, component=1):
    """Exact velocity v(y, t) (m/s) of a 1-D fixed-free column driven at y = 0.

    Wave equation v_tt = c^2 v_yy on 0 <= y <= L, at rest for t < 0, with
    v(0, t) = g(t) (prescribed; g = 0 after the pulse means a fixed end) and a free
    end at y = L (zero stress, so dv/dy = 0). By images (the fixed end reflects velocity
    with sign -1, the free end with sign +1)::

        v(y, t) = sum_{k>=0} (-1)^k [ g(t - (2kL + y)/c) + g(t - (2(k+1)L - y)/c) ]

    with g(s) = 0 for s < 0. It gives v(0, t) = g(t) and v(L, t) = 2 sum (-1)^k
    g(t - (2k+1)L/c): the free surface moves at twice the incident velocity.

    t: (n_time,) s; y: scalar or (n_y,) heights in m (0..L); c: m/s; length: L in m;
    history: vectorised callable g(t) (m/s) or a common.history.History (``component``
    1 = vy). Returns an (n_time, n_y) array.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    y = np.atleast_1d(np.asarray(y, dtype=float))
    if not (c > 0 and length > 0):
        raise ValueError(f"dalembert_fixed_free: c = {c!r} m/s and length = {length!r} m must be positive")
    if np.any((y < 0) | (y > length)):
        raise ValueError(f"dalembert_fixed_free: heights must lie in [0, L = {length}] m")
    g = _history_function(history, component)

    def g0(s):
        return np.where(s >= 0.0, g(np.maximum(s, 0.0)), 0.0)

    tt = t[:, None]
    yy = y[None, :]
    out = np.zeros((t.size, y.size))
    kmax = int(max(0.0, t.max()) * c / (2.0 * length)) + 1
    for k in range(kmax + 1):
        sign = -1.0 if k % 2 else 1.0
        out += sign * (g0(tt - (2 * k * length + yy) / c) + g0(tt - (2 * (k + 1) * length - yy) / c))
    return out


