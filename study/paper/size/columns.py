"""The columns of the size study: contact-free columns of the paper's microstructure at length L
and width factor W, and their speeds from the modes (``line_modes``, ``modal``) and from a short
time-of-flight run (``tof_threshold``, ``tof_xcorr``)."""
from __future__ import annotations

import math
import time

import numpy as np

from common.config import merge

PAPER_LENGTH = 32e-3           # m, Trent's sample
PAPER_DISCS = 270              # discs per paper length at the paper's width
PAPER_DRIVEN = 20              # "the lowermost 20 particles" at the paper's width


def column_discs(length, width_factor):
    """Discs of a column of ``length`` (m) at ``width_factor`` x the paper's width, at the
    paper's packing density (270 per 32 mm at 1x)."""
    return int(round(PAPER_DISCS * float(length) / PAPER_LENGTH * float(width_factor)))


def column_config(raw, length, width_factor, seed, alpha, rho, *, pulse=None, radius=1e-3):
    """Resolved run config of a contact-free column (raw: a paper figure's config).

    The driven layer is the lowest 20 x width_factor discs (the paper's bottom row); the drive
    the paper's 10 m/s square pulse of duration ``pulse`` (default: the figure's own pulse x
    L / 32 mm)."""
    from dem.assembly import default_width

    from ..cases import case_config
    if not (length > 0 and width_factor > 0):
        raise ValueError(f"column_config: length = {length!r} m and width_factor = "
                         f"{width_factor!r} must be positive")
    if pulse is None:
        pulse = float(raw["drive"][0]["history"]["duration"]) * length / PAPER_LENGTH
    over = {"assembly": {"source": "random",
                         "random": {"n": column_discs(length, width_factor), "radius": radius,
                                    "length": float(length),
                                    "width": default_width() * float(width_factor)}},
            "contacts": {"enabled": False},
            "drive": [{"name": "bottom", "select": {"lowest": int(round(PAPER_DRIVEN * width_factor))},
                       "components": ["vx", "vy", "omega"],
                       "history": {"shape": "square", "velocity": [0.0, -10.0], "duration": pulse}}],
            "output": {"progress": False}}
    return case_config(merge(raw, over), alpha, rho, seed)


def column_modes(model, state, length=None):
    """{line, modal, runner_up_ratio, ...} of a built column (speeds m/s, c = 4 L f with L the
    sample span unless ``length`` is given)."""
    from study.tools import modal
    line = modal.line_speed(model, state, length)
    band = modal.column_speed(model, state, length)
    return {"line_modes": line["speed"], "modal": band["speed"],
            "line_runner_up_ratio": line["runner_up_ratio"],
            "modal_dominant": 4 * line["length"] * band["frequency_dominant"],
            "span": line["length"]}


def tof_bands(y_drive, length, speed, pulse, n=8, thickness=4e-3):
    """Probe bands (m) for time of flight: from 2 band thicknesses above the driven line up to
    where the reflection from the free top meets the rising pulse (top - c tau / 2, with a
    band thickness to spare). Empty when fewer than 3 bands fit."""
    lo = y_drive + 2 * thickness
    hi = length - max(0.5 * speed * pulse, thickness) - thickness
    if hi - lo < 2 * thickness:
        return np.zeros((0, 2))
    centres = np.linspace(lo, hi, n)
    return np.column_stack([centres - thickness / 2, centres + thickness / 2])


def column_tof(cfg, speed_guess, pulse=1e-5, n_bands=8, assembly=None):
    """Time-of-flight speeds (m/s) of a short run of the column ``cfg``: a half-sine of
    ``pulse`` (s) at the driven layer, recorded until the pulse has passed the highest band.

    Returns {"tof_threshold", "tof_xcorr", "tof_run_time"} (NaN where the estimate failed)."""
    from dem.simulate import build, run

    from study.tools.estimators import base, flight
    model, state = build(cfg, assembly)
    y0 = model.pos0[:, 1]
    span = float((y0 + model.radius).max() - (y0 - model.radius).min())
    y_drive = float(y0[model.driven >= 0].mean())
    bands = tof_bands(y_drive, span, speed_guess, pulse, n_bands)
    nan = {"tof_threshold": math.nan, "tof_xcorr": math.nan, "tof_run_time": 0.0}
    if bands.shape[0] < 3:
        return nan
    t_end = 1.3 * (bands[-1, 1] - y_drive) / speed_guess + 2 * pulse
    over = {"drive": [merge(cfg["drive"][0], {"history": {"shape": "half_sine",
                                                          "velocity": [0.0, -1.0],
                                                          "duration": float(pulse)}})],
            "time": {"t_end": float(t_end)},
            "output": {"interval": float(pulse) / 50, "regions": {"bands": bands.tolist()},
                       "snapshots": [], "progress": False}}
    t0 = time.perf_counter()
    model, state = build(merge(cfg, over), assembly)
    ds = run(model, state)
    t = ds["time"].values
    V = ds["vy"].values
    heights = ds["region_height"].values - y_drive
    thr = base.safe(flight.tof_threshold, t, V, heights)
    xc = base.safe(flight.tof_xcorr, t, V, heights)
    return {"tof_threshold": thr.value, "tof_xcorr": xc.value,
            "tof_run_time": time.perf_counter() - t0}


class AssemblyUnavailable(ValueError):
    """The generator found no deposit of the column's length for this seed (its height fit)."""


def column_estimates(raws, length, width_factor, seed, alpha, rho, *, tof=True, tof_pulse=1e-5):
    """{figure: {estimator or diagnostic: value}} of one realisation (one assembly, each
    figure's bonds), with the run times (s). :class:`AssemblyUnavailable` if the generator's
    height fit fails for this seed (``dem.assembly.random_assembly``: no deposit in
    ``max_trials`` tops out within the length tolerance)."""
    from dem.assembly import HeightFitError
    from dem.simulate import build, make_assembly
    out = {}
    asm = None
    for fig, raw in raws.items():
        t0 = time.perf_counter()
        cfg = column_config(raw, length, width_factor, seed, alpha, rho)
        if asm is None:
            try:
                asm = make_assembly(cfg)
            except HeightFitError as e:
                raise AssemblyUnavailable(str(e)) from None
        model, state = build(cfg, asm)
        t1 = time.perf_counter()
        res = column_modes(model, state)
        res.update(n_discs=int(model.radius.size), build_time=t1 - t0,
                   modes_time=time.perf_counter() - t1)
        if tof:
            res.update(column_tof(cfg, res["line_modes"], tof_pulse, assembly=asm))
        else:
            res.update(tof_threshold=math.nan, tof_xcorr=math.nan, tof_run_time=0.0)
        out[fig] = res
    return out
