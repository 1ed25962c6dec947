"""measure(): every wave-speed estimate of one run, DEM or FEM.

Both engines write the same run-output schema (``study.tools.runschema``): region histories
``vy`` (time x region, region numbered 1.. from the driven bottom), ``region_height`` and the
energies ``energy_work_boundary`` and ``energy_total``. Heights are measured from the
driven line; the free-surface band is the last region.
"""
from __future__ import annotations

import math

from . import estimators
from .runschema import acoustic_length, check_run, drive_height, sample_length

# The paper's reading of Fig. 8: three complete cycles from the first extremum.
ESTIMATOR_OPTIONS = {"cycle_count": {"n_cycles": 3}}


def measure(ds, names=estimators.RECORD_ESTIMATORS, options=None) -> dict:
    """All record-based wave-speed estimates of one run: {name: Estimate}. ``options`` default to
    ESTIMATOR_OPTIONS (cycle count over 3 cycles, as the paper)."""
    check_run(ds)
    t = ds["time"].values
    V = ds["vy"].values
    heights = ds["region_height"].values - drive_height(ds)
    est = estimators.all_estimates(t, V, heights, sample_length(ds),
                                   options=ESTIMATOR_OPTIONS if options is None else options)
    return {k: est[k] for k in names}


def mode_estimates(run) -> dict:
    """{name: Estimate} of the mode-based estimators (MODE_ESTIMATORS) that a run carries: the
    speeds a run of the workflow (study.paper.cases.run_case) computed from its column's modes,
    ``line_modes`` (the headline dominant line; ``line`` is the same line read off the record)
    and ``modal`` (the band mean). Empty for a run without them (a FEM run, a bare DEM run)."""
    est = {}
    info = lambda **keys: {k: float(run[v]) for k, v in keys.items() if v in run}
    if "line_speed" in run:
        est["line_modes"] = estimators.Estimate(
            float(run["line_speed"]), float(run["line_speed_uncertainty"]), "line_modes",
            info(runner_up_ratio="line_runner_up_ratio"))
    if "modal_speed" in run:
        est["modal"] = estimators.Estimate(float(run["modal_speed"]), float(run["modal_speed_uncertainty"]),
                                          "modal", info(mass_fraction="modal_mass_fraction"))
    return est


def speed_dataset(run) -> "xr.Dataset":
    """Wave speeds (every estimator) and topology of one run, as a small Dataset.

    Estimators: RECORD_ESTIMATORS (``line`` = dominant_line on the free-surface record), then
    the mode-based ones the run carries (:func:`mode_estimates`); ``line_runner_up_ratio`` flags
    split fundamentals."""
    import xarray as xr

    from dem import topology
    est = measure(run)
    est.update(mode_estimates(run))
    names = list(est)
    n = run.sizes["particle"]
    i, j = run["bond_i"].values, run["bond_j"].values
    topo = topology.report(n, i, j)
    length = sample_length(run)
    width = float(run.attrs["width"])
    rho_eff = float(run["mass"].values.sum() / (width * length)) if width > 0 else math.nan
    scalar = lambda v, u, ln: ((), float(v), {"units": u, "long_name": ln})
    ds = xr.Dataset(
        {"wave_speed": ("estimator", [est[k].value for k in names],
                        {"units": "m s-1", "long_name": "macroscopic longitudinal wave speed"}),
         "wave_speed_uncertainty": ("estimator", [est[k].uncertainty for k in names],
                                    {"units": "m s-1", "long_name": "uncertainty of the wave speed: one sigma; line_modes: identification range (docs/wavespeed.md)"}),
         "line_runner_up_ratio": scalar(float(run["line_runner_up_ratio"]) if "line_runner_up_ratio" in run
                                        else math.nan, "1",
                                        "second-strongest / dominant free-surface line amplitude (modes)"),
         "bond_count": scalar(len(i), "1", "number of bonds"),
         "coordination": scalar(2.0 * len(i) / n, "1", "mean coordination number 2 B / N"),
         "detached": scalar(len(topo["detached"]), "1", "particles with no bond"),
         "small_clusters": scalar(len(topo["cluster_sizes"]), "1",
                                  "bonded clusters not connected to the largest one"),
         "sample_length": scalar(length, "m", "sample length L used by the estimators"),
         "acoustic_length": scalar(acoustic_length(run), "m",
                                   "free surface to driven-layer centre line"),
         "rho_eff": scalar(rho_eff, "kg m-3", "particle mass per sample area"),
         "density": scalar(run.attrs["param.material.density"], "kg m-3", "disc density"),
         "alpha": scalar(run.attrs["param.bonds.alpha"], "1", "bond half-width alpha")},
        coords={"estimator": ("estimator", names, {"units": "1", "long_name": "wave-speed estimator"})},
        attrs={k: run.attrs[k] for k in ("code_version", "calibration", "figure", "seed")
               if k in run.attrs})
    ds.attrs["estimator_errors"] = "; ".join(f"{k}: {est[k].info['error']}" for k in names
                                             if "error" in est[k].info)
    return ds
