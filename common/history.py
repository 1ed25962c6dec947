"""Prescribed velocity histories: the DEM's driven disc sets and the FEM's driven edge.

A history is a table of breakpoints ``t`` (s) with values ``vx, vy`` (m/s) and
``omega`` (rad/s). Between breakpoints it is linear; a repeated time is a jump,
and the later value wins (so a square pulse is exact). After the last breakpoint
the last value holds; the paper's "then held fixed" is a last value of zero.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

SHAPES = ("square", "half_sine", "table")


@dataclass(frozen=True)
class History:
    t: np.ndarray       # (K,) s, non-decreasing
    values: np.ndarray  # (K, 3): vx, vy (m/s), omega (rad/s)

    def __call__(self, time) -> np.ndarray:
        """Values at ``time`` (scalar or array) as (..., 3)."""
        time = np.asarray(time, dtype=float)
        out = np.empty(time.shape + (3,))
        flat = time.ravel()
        res = out.reshape(-1, 3)
        for k in range(flat.size):
            res[k] = evaluate(self.t, self.values, flat[k])
        return out


def pulse(velocity=(0.0, -10.0), duration=10e-6, shape="square", omega=0.0,
          samples=64) -> History:
    """A pulse of peak ``velocity`` (m/s) lasting ``duration`` (s), then held at rest.

    ``square``: constant, then a jump to zero (Trent's Fig. 4 input).
    ``half_sine``: v(t) = v0 sin(pi t / duration), sampled at ``samples`` points.
    """
    if not duration > 0:
        raise ValueError(f"pulse.duration = {duration!r}: must be a positive time in s")
    v = np.array([velocity[0], velocity[1], omega], dtype=float)
    if shape == "square":
        t = np.array([0.0, duration, duration])
        vals = np.array([v, v, np.zeros(3)])
    elif shape == "half_sine":
        t = np.linspace(0.0, duration, samples)
        vals = np.sin(np.pi * t / duration)[:, None] * v[None, :]
        vals[-1] = 0.0
    else:
        raise ValueError(f"pulse.shape = {shape!r}: allowed values are 'square', 'half_sine'")
    return History(t, vals)


def table(t, values) -> History:
    """An explicit history; ``values`` is (K, 3) = vx, vy, omega."""
    t = np.asarray(t, dtype=float)
    values = np.asarray(values, dtype=float)
    if t.ndim != 1 or values.shape != (t.size, 3):
        raise ValueError(f"history table: t has shape {t.shape}, values {values.shape}; need (K,) and (K, 3)")
    if t.size == 0 or np.any(np.diff(t) < 0):
        raise ValueError("history table: t must be non-empty and non-decreasing")
    return History(t, values)


def from_config(cfg: dict) -> History:
    """Build a history from a resolved config mapping (defaults filled from the schema:
    ``history`` in dem/schemas/run.json, ``drive`` in continuum/schemas/run.json)."""
    shape = cfg["shape"]
    if shape == "table":
        return table(cfg["t"], cfg["values"])
    return pulse(cfg["velocity"], cfg["duration"], shape, cfg["omega"])


@njit(cache=True)
def evaluate(t, values, time):
    """Value of a history table at ``time``; later value wins at a repeated time."""
    k = np.searchsorted(t, time, side="right")  # first breakpoint strictly after time
    if k == 0:
        return values[0].copy()
    if k >= t.size:
        return values[t.size - 1].copy()
    t0 = t[k - 1]
    t1 = t[k]
    if t1 <= t0:
        return values[k - 1].copy()
    s = (time - t0) / (t1 - t0)
    return (1.0 - s) * values[k - 1] + s * values[k]
