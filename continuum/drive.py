"""The driven bottom edge: prescribed velocity from a ``common.history.History``.

The FEM imposes the *displacement* ``G(t) = int_0^t g(s) ds`` of the driven
nodes exactly at every step time (``g`` = (vx, vy) of the history, omega is
ignored: a continuum edge has no particle spins). The leapfrog velocity of a
driven DOF over a step is therefore the exact mean of ``g`` over that step,
``v_{n+1/2} = (G(t_{n+1}) - G(t_n)) / dt``, which equals ``g(t_{n+1/2})``
wherever ``g`` is linear and keeps the total imposed displacement exact
across the jumps of a square pulse.

Semantics follow ``common.history.evaluate``: linear between breakpoints, constant
``values[0]`` before the first and the last value after the last breakpoint.
"""
from __future__ import annotations

import numpy as np

from common.history import History


def _antiderivative(history: History, time) -> np.ndarray:
    """P(t) with P' = (vx, vy), P(t[0]) = 0, as (..., 2)."""
    tb = np.asarray(history.t, dtype=float)
    vb = np.asarray(history.values, dtype=float)[:, :2]
    seg = 0.5 * (vb[1:] + vb[:-1]) * np.diff(tb)[:, None]            # trapezoid per segment
    P = np.concatenate([np.zeros((1, 2)), np.cumsum(seg, axis=0)])   # at each breakpoint
    time = np.asarray(time, dtype=float)
    flat = time.ravel()
    out = np.empty((flat.size, 2))
    k = np.searchsorted(tb, flat, side="right")
    before = k == 0
    after = k >= tb.size
    inside = ~(before | after)
    out[before] = vb[0] * (flat[before] - tb[0])[:, None]
    out[after] = P[-1] + vb[-1] * (flat[after] - tb[-1])[:, None]
    ki = k[inside]
    t0, t1 = tb[ki - 1], tb[ki]
    dt = flat[inside] - t0
    s = np.where(t1 > t0, dt / np.where(t1 > t0, t1 - t0, 1.0), 0.0)
    v0, v1 = vb[ki - 1], vb[ki]
    out[inside] = P[ki - 1] + dt[:, None] * (v0 + 0.5 * s[:, None] * (v1 - v0))
    return out.reshape(time.shape + (2,))


def displacement(history: History, time) -> np.ndarray:
    """Imposed displacement ``G(t) = int_0^t (vx, vy) ds`` in m, shape (..., 2)."""
    return _antiderivative(history, time) - _antiderivative(history, 0.0)


def velocity(history: History, time) -> np.ndarray:
    """Prescribed (vx, vy) in m/s at ``time`` (via the numba ``common.history.evaluate``)."""
    return history(time)[..., :2]
