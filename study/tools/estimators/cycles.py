"""Trent's cycle count: c = 2 L n / (t_n - t_0) from alternating extrema of the free surface."""
from __future__ import annotations

import math

import numpy as np

from .base import Estimate, _not_flat, _parabolic, _series


def _alternating_extrema(t, v, thr, pick, top_level):
    """Times/values of alternating-sign extrema of v beyond +-thr; see cycle_count for the rules."""
    s = np.where(v > thr, 1, np.where(v < -thr, -1, 0))
    idx = np.flatnonzero(s)
    if idx.size == 0:
        return np.empty(0), np.empty(0)
    # groups: maximal runs of same-sign lobes (sub-threshold gaps inside a group are ignored)
    change = np.flatnonzero(np.diff(s[idx]) != 0) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [idx.size]])
    times, values = [], []
    n = v.size
    for a, b in zip(starts, ends):
        i0, i1 = idx[a], idx[b - 1]
        if i0 == 0 or i1 == n - 1:
            continue   # lobe cut by the record start/end: its extremum is not trustworthy
        sg = s[i0]
        seg = sg * v[i0:i1 + 1]
        ip = i0 + int(np.argmax(seg))
        peak = sg * v[ip]
        if pick == "peak":
            tp = t[ip] + _parabolic(sg * v[ip - 1], peak, sg * v[ip + 1]) * (t[1] - t[0])
        else:  # "top": midpoint of the first and last crossings of top_level x peak
            lev = top_level * peak
            above = np.flatnonzero(seg >= lev) + i0
            j0, j1 = above[0], above[-1]
            y0, y1 = sg * v[j0 - 1], sg * v[j0]
            tl = t[j0 - 1] + (lev - y0) / (y1 - y0) * (t[j0] - t[j0 - 1]) if y1 != y0 else t[j0]
            y0, y1 = sg * v[j1], sg * v[j1 + 1]
            tr = t[j1] + (y0 - lev) / (y0 - y1) * (t[j1 + 1] - t[j1]) if y1 != y0 else t[j1]
            tp = 0.5 * (tl + tr)
        times.append(tp)
        values.append(v[ip])
    return np.array(times), np.array(values)


def cycle_count(t, v, length, n_cycles=None, t_start=None, *, min_fraction=0.3, pick="top",
                top_level=0.9) -> Estimate:
    """Trent's cycle count: c = 2 L n / (t_n - t_0) from n "complete cycles" of v.

    A complete cycle is the time between successive extrema of alternating sign of the
    free-surface velocity (a return trip 2 L; half the fundamental period).
    t: (n,) s, uniform step dt; v: (n,) m/s; length: L in m; n_cycles: number of cycles
    to use (default: all available); t_start: analyse only t >= t_start (s).
    Extrema: lobes where |v| > ``min_fraction`` x max|v| (max over t >= t_start);
    consecutive same-sign lobes are merged (keeps alternation, ignores wiggles); lobes
    touching the record ends are dropped. Time of a lobe: ``pick="top"`` (default) the
    midpoint of the first and last crossings of ``top_level`` x lobe peak (robust for
    flat-topped and noisy lobes); ``pick="peak"``: sample maximum refined by a parabola.

    Uncertainty (1 sigma): sqrt(u_scatter^2 + u_dt^2) with u_scatter = std(c_i)/sqrt(n)
    of the per-cycle speeds c_i = 2 L / (t_{i+1} - t_i) (0 when n = 1), and
    u_dt = c sqrt(2) dt / (t_n - t_0), each picked time taken as uncertain by one step dt.
    """
    t, v, dt = _series(t, v, what="cycle_count: v")
    if not length > 0:
        raise ValueError(f"cycle_count: length = {length!r}: must be a positive length in m")
    if pick not in ("top", "peak"):
        raise ValueError(f"cycle_count: pick = {pick!r}: allowed values are 'top', 'peak'")
    if n_cycles is not None and int(n_cycles) < 1:
        raise ValueError(f"cycle_count: n_cycles = {n_cycles!r}: must be >= 1")
    after = t >= t_start if t_start is not None else np.ones(t.size, dtype=bool)
    if np.count_nonzero(after) < 8:
        raise ValueError(f"cycle_count: record too short: fewer than 8 samples after t_start = {t_start} s")
    _not_flat(v[after], "cycle_count: v")
    # search the sub-record t >= t_start only: a lobe cut by t_start is dropped like one
    # cut by the record start
    ta, va = t[after], v[after]
    times, values = _alternating_extrema(ta, va, min_fraction * np.max(np.abs(va)), pick, top_level)
    need = 2 if n_cycles is None else int(n_cycles) + 1
    if times.size < need:
        raise ValueError(f"cycle_count: too few alternating extrema: found {times.size} above "
                         f"{min_fraction} x max|v| (t_start = {t_start}), need {need} for "
                         f"{need - 1} complete cycle(s)")
    if n_cycles is not None:
        times, values = times[:need], values[:need]
    n = times.size - 1
    span = times[-1] - times[0]
    c = 2.0 * length * n / span
    ci = 2.0 * length / np.diff(times)
    u_scatter = float(np.std(ci, ddof=1) / math.sqrt(n)) if n >= 2 else 0.0
    u_dt = c * math.sqrt(2.0) * dt / span
    k = np.arange(times.size)
    slope = np.polyfit(k, times, 1)[0] if n >= 2 else span
    info = {
        "n_cycles": n, "extremum_times": times.tolist(), "extremum_values": values.tolist(),
        "half_periods": np.diff(times).tolist(), "cycle_speeds": ci.tolist(),
        "u_scatter": u_scatter, "u_dt": u_dt, "c_linear_fit": 2.0 * length / slope,
        "t_start": t_start, "length": length, "pick": pick,
    }
    return Estimate(c, math.hypot(u_scatter, u_dt), "cycle_count", info)
