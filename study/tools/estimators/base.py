"""The estimate type and the input checks shared by every wave-speed estimator."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Estimate:
    """A wave speed ``value`` (m/s) with a one-sigma ``uncertainty`` (m/s).

    ``method`` names the estimator; ``info`` holds its intermediate numbers (or, for a
    failed estimate, ``{"error": reason}`` with value and uncertainty NaN).
    """
    value: float
    uncertainty: float
    method: str
    info: dict = field(default_factory=dict, compare=False)

    @property
    def ok(self) -> bool:
        """True when the estimate is a finite number."""
        return bool(np.isfinite(self.value))


def safe(fn, *args, **kw) -> Estimate:
    """Call ``fn(*args, **kw)``; a ``ValueError`` becomes ``Estimate(nan, nan, name, {"error": msg})``.

    ``name`` is ``fn.__name__`` (also through ``functools.partial``). Other exceptions
    (programming errors) propagate.
    """
    name = getattr(getattr(fn, "func", fn), "__name__", repr(fn))
    try:
        return fn(*args, **kw)
    except ValueError as exc:
        return Estimate(math.nan, math.nan, name, {"error": str(exc)})


def _series(t, v, what="v", min_samples=8):
    """Validated float copies of a uniformly sampled record; returns (t, v, dt)."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if t.ndim != 1 or v.shape[:1] != t.shape:
        raise ValueError(f"{what}: t has shape {t.shape} and {what} {v.shape}; need the same length n_time")
    if t.size < min_samples:
        raise ValueError(f"{what}: record too short: {t.size} samples, need at least {min_samples}")
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{what}: t contains non-finite times")
    bad = np.count_nonzero(~np.isfinite(v))
    if bad:
        raise ValueError(f"{what}: {bad} non-finite (NaN/inf) velocity samples")
    d = np.diff(t)
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not dt > 0 or np.any(np.abs(d - dt) > 1e-3 * dt):
        raise ValueError(f"{what}: t must be strictly increasing with a uniform step "
                         f"(step range {d.min():.3g}..{d.max():.3g} s)")
    return t, v, dt


def _not_flat(v, what):
    if v.size == 0 or np.ptp(v) == 0.0:
        raise ValueError(f"{what}: signal is flat (all samples equal {v.flat[0] if v.size else 'n/a'}); "
                         "no wave to measure")


def _regions(t, V, heights=None):
    t, V, dt = _series(t, V, what="V")
    if V.ndim != 2:
        raise ValueError(f"V: shape {V.shape}; need (n_time, n_regions)")
    for k in range(V.shape[1]):
        _not_flat(V[:, k], f"V region index {k}")
    if heights is not None:
        heights = np.asarray(heights, dtype=float)
        if heights.shape != (V.shape[1],):
            raise ValueError(f"heights: shape {heights.shape}; need ({V.shape[1]},), one per region")
    return t, V, dt, heights


def _use_mask(use, n):
    if use is None:
        return np.ones(n, dtype=bool)
    use = np.asarray(use)
    if use.dtype == bool:
        if use.shape != (n,):
            raise ValueError(f"use: boolean mask of shape {use.shape}; need ({n},)")
        return use.copy()
    idx = use.astype(int).ravel()
    if np.any((idx < -n) | (idx >= n)):
        raise ValueError(f"use: region indices {idx.tolist()} out of range for {n} regions")
    mask = np.zeros(n, dtype=bool)
    mask[idx] = True
    return mask


def _parabolic(y0, y1, y2):
    """Vertex offset (in samples, within [-0.5, 0.5]) of the parabola through 3 points."""
    den = y0 - 2.0 * y1 + y2
    if den >= 0.0 or not np.isfinite(den):
        return 0.0
    return float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))


def _half_level_bins(S, k):
    """(a, b): the nearest bins left and right of the peak at bin k where S falls to half of
    S[k] (or the ends of S); the -6 dB crossings lie in (a, a + 1) and (b - 1, b)."""
    half = 0.5 * S[k]
    a = k
    while a > 0 and S[a] > half:
        a -= 1
    b = k
    while b < S.size - 1 and S[b] > half:
        b += 1
    return a, b
