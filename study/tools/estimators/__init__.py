"""Macroscopic wave-speed estimators for a driven fixed-free column, each with an uncertainty.

Setting (Trent 1989): a column of acoustic length ``L`` (m) is driven at its bottom
by a short velocity pulse and then held fixed; its top is a free surface. Region
velocity histories ``V[:, k]`` (m/s) are recorded at times ``t`` (s, uniform step)
in horizontal bands at mean heights ``heights[k]`` (m) above the driven layer.

:data:`REGISTRY` is the one list of the study's estimators, by name, with where each reads its
speed (:data:`ESTIMATORS` is its names in order; :data:`MODE_ESTIMATORS` and
:data:`RECORD_ESTIMATORS` the two kinds):

* ``line_modes`` (modes)  -- the headline: c = 4 L f, f the strongest line of the free-surface
  velocity computed from the modes of the linearised column (``study.tools.modal.line_speed``).
* ``modal`` (modes)       -- c = 4 L f of the effective-mass-weighted band mean of the modes
  (``study.tools.modal.column_speed``).
* ``line`` (record)       -- :func:`dominant_line`: c = 4 L f, f the strongest spectral line of a
  long free-surface record (the record-based twin of ``line_modes``).
* ``resonance`` (record)  -- :func:`resonance`: c = 4 L f, f the fundamental of the free-surface
  velocity.
* ``cycle_count`` (record) -- :func:`cycle_count`: c = 2 L n / (t_last - t_first), Trent's method.
* ``tof_threshold`` (record) -- time of flight, threshold picks vs height, c = 1/slope.
* ``tof_xcorr`` (record)  -- time of flight, cross-correlation lags vs height.

The mode-based ones need the model, not a record: a run of the workflow carries them
(``line_speed``, ``modal_speed``; ``study.tools.measure.mode_estimates`` reads them back). The
record-based ones (all return :class:`Estimate`, value and uncertainty in m/s) raise
``ValueError`` naming what is missing (flat or short signal, too few extrema, ...);
:func:`safe` turns that into a NaN estimate carrying the reason, and :func:`all_estimates`
runs all of RECORD_ESTIMATORS that way. The exact 1-D solution they are
verified against is :func:`common.exact.dalembert_fixed_free`.
See docs/wavespeed.md for formulas, defaults and the uncertainty definitions.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .base import Estimate, safe
from .cycles import cycle_count
from .line import LEAK_FLOOR, MIN_PERIODS, dominant_line
from .flight import (arrival_times_threshold, arrival_times_xcorr, time_of_flight, tof_threshold,
                     tof_xcorr)
from .resonance import LEAKAGE_FRACTION, NOISE_COEFFICIENT, resonance

__all__ = [
    "REGISTRY", "ESTIMATORS", "MODE_ESTIMATORS", "RECORD_ESTIMATORS",
    "Estimate", "safe", "dominant_line", "resonance", "cycle_count",
    "arrival_times_threshold", "arrival_times_xcorr", "time_of_flight", "tof_threshold",
    "tof_xcorr", "all_estimates", "LEAKAGE_FRACTION", "NOISE_COEFFICIENT", "LEAK_FLOOR", "MIN_PERIODS",
]

# The one list of the study's wave-speed estimators: name -> what it reads the speed from,
# "modes" (the linearised column's modes, no time integration) or "record" (a run's region
# histories). The order is the order of every table and dataset (mode-based first).
REGISTRY = {
    "line_modes": "modes",
    "modal": "modes",
    "line": "record",
    "resonance": "record",
    "cycle_count": "record",
    "tof_threshold": "record",
    "tof_xcorr": "record",
}
ESTIMATORS = tuple(REGISTRY)
MODE_ESTIMATORS = tuple(k for k, v in REGISTRY.items() if v == "modes")
RECORD_ESTIMATORS = tuple(k for k, v in REGISTRY.items() if v == "record")


def all_estimates(t, V, heights, length, free_surface_index=-1, *, tof_exclude_free_surface=True,
                  options=None) -> dict:
    """Run every estimator in RECORD_ESTIMATORS; returns {name: Estimate}, NaN + info["error"] on failure.

    t: (n_time,) s; V: (n_time, n_regions) m/s; heights: (n_regions,) m; length: L in m;
    free_surface_index: column of V used by line, resonance and cycle_count. The time-of-flight
    fits leave that region out when ``tof_exclude_free_surface`` (default; its first pulse
    overlaps its own reflection) and at least 3 regions remain. ``options`` maps an
    estimator name to extra keyword arguments for it.
    """
    options = dict(options or {})
    unknown = set(options) - set(RECORD_ESTIMATORS)
    if unknown:
        raise ValueError(f"all_estimates: options for unknown estimator(s) {sorted(unknown)}; "
                         f"known: {RECORD_ESTIMATORS}")
    V = np.asarray(V, dtype=float)
    if V.ndim != 2:
        return {name: Estimate(math.nan, math.nan, name, {"error": f"V: shape {V.shape}; need (n_time, n_regions)"})
                for name in RECORD_ESTIMATORS}
    nreg = V.shape[1]
    out = {}
    try:
        vs = V[:, free_surface_index]
    except IndexError:
        msg = f"free_surface_index = {free_surface_index!r}: no such region (have {nreg})"
        out["line"] = Estimate(math.nan, math.nan, "line", {"error": msg})
        out["resonance"] = Estimate(math.nan, math.nan, "resonance", {"error": msg})
        out["cycle_count"] = Estimate(math.nan, math.nan, "cycle_count", {"error": msg})
    else:
        out["line"] = replace(safe(dominant_line, t, vs, length, **options.get("line", {})), method="line")
        out["resonance"] = safe(resonance, t, vs, length, **options.get("resonance", {}))
        out["cycle_count"] = safe(cycle_count, t, vs, length, **options.get("cycle_count", {}))
    tof_kw = {}
    if tof_exclude_free_surface and nreg - 1 >= 3 and -nreg <= free_surface_index < nreg:
        mask = np.ones(nreg, dtype=bool)
        mask[free_surface_index] = False
        tof_kw["use"] = mask
    out["tof_threshold"] = safe(tof_threshold, t, V, heights, **{**tof_kw, **options.get("tof_threshold", {})})
    out["tof_xcorr"] = safe(tof_xcorr, t, V, heights, **{**tof_kw, **options.get("tof_xcorr", {})})
    return {name: out[name] for name in RECORD_ESTIMATORS}
