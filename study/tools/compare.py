"""The DEM-FEM comparison: a DEM case against its homogeneous continuum twin
(``study.tools.link.fem_config``) and against Eq. 3.

For one case (all seeds of one calibration): the DEM's seed-averaged region histories against
the FEM's, a normalised RMS misfit over all regions and the arrival-time difference per
region (threshold picks); the speeds of both, the quasi-static speed sqrt(M / rho) and Eq. 3.
"""
from __future__ import annotations

import json
import math

import numpy as np

from continuum.elastic import E_nu_from_lame, eq3_speed

from . import estimators
from .runschema import acoustic_length, sample_length


def _arrivals(t, V):
    return estimators.arrival_times_threshold(t, V, 0.5)


def compare(fig: int, runs, speeds, moduli, fem, dem_estimator="modal") -> dict:
    """One row of comparison.csv, and the curves for the overlay figure."""
    # each seed has its own dt, hence its own output times: average on the FEM's grid
    t_d = fem["time"].values
    t_d = t_d[t_d <= min(float(r["time"].values[-1]) for r in runs)]
    interp = lambda t, tt, V: np.column_stack([np.interp(t, tt, V[:, k]) for k in range(V.shape[1])])
    V_d = np.mean([interp(t_d, r["time"].values, r["vy"].values) for r in runs], axis=0)
    t_f = fem["time"].values
    V_f = interp(t_d, t_f, fem["vy"].values)
    rms = lambda m: float(np.sqrt(np.nansum((V_d[m] - V_f[m]) ** 2) / np.nansum(V_d[m] ** 2)))
    misfit = rms(slice(None))
    # the first transit: pulse, arrival at the top and return to the base
    dem_cfg = json.loads(runs[0].attrs["config_json"])
    tau = float(dem_cfg["drive"][0]["history"].get("duration", 0.0))
    L_ac = float(np.mean([acoustic_length(r) for r in runs]))
    first = t_d <= tau + 2 * L_ac / math.sqrt(float(moduli["M"].mean()) / float(moduli["rho_eff"].mean()))
    misfit_first = rms(first)
    try:
        dt_arr = _arrivals(t_d, V_f) - _arrivals(t_d, V_d)
    except ValueError:
        dt_arr = np.full(V_d.shape[1], np.nan)
    c_dem = float(np.nanmean(speeds["wave_speed"].sel(estimator=dem_estimator)))
    lam, mu = float(moduli["lambda_"].mean()), float(moduli["mu"].mean())
    M, rho = float(moduli["M"].mean()), float(moduli["rho_eff"].mean())
    E_fit, nu_fit = E_nu_from_lame(lam, mu)
    E_bond = float(json.loads(runs[0].attrs["config_json"])["bonds"]["modulus"])
    c_static = math.sqrt(M / rho)
    length = fem.attrs.get("geometry.L", None)
    length = float(length) if length is not None else float(np.mean([acoustic_length(r) for r in runs]))
    res = estimators.safe(estimators.resonance, t_f, fem["vy"].values[:, -1], length)
    # the DEM's modal speed uses the paper's length convention (sample length); the FEM
    # column is the acoustic length long, so compare like with like:
    ratio_l = float(np.mean([acoustic_length(r) / sample_length(r) for r in runs]))
    row = {
        "figure": int(fig), "c_dem": c_dem, "c_dem_acoustic": c_dem * ratio_l,
        "c_static": c_static, "c_fem": res.value, "c_fem_uncertainty": res.uncertainty,
        "c_eq3_bond": eq3_speed(E_bond, 0.18, 2400.0), "c_eq3_fitted": eq3_speed(E_fit, nu_fit, rho),
        "misfit": misfit, "misfit_first_transit": misfit_first, "M_static": M, "M_dynamic": rho * (c_dem * ratio_l) ** 2,
        "lambda": lam, "mu": mu, "E_fit": E_fit, "nu_fit": nu_fit, "rho_eff": rho,
        "anisotropy": float(moduli["anisotropy"].mean()),
        "arrival_dt_s": [float(x) for x in dt_arr],
    }
    for k, x in enumerate(dt_arr):   # FEM minus DEM first-arrival time per band, microseconds
        row[f"arrival_dt_r{k + 1}_us"] = float(x) * 1e6
    row["ratio_dem_static"] = row["c_dem_acoustic"] / c_static
    row["ratio_fem_static"] = row["c_fem"] / c_static
    row["ratio_eq3_bond_dem"] = row["c_eq3_bond"] / c_dem
    return row, (t_d, V_d, V_f)


COLUMNS = ("figure", "c_dem", "c_dem_acoustic", "c_static", "c_fem", "c_eq3_bond", "c_eq3_fitted",
           "misfit", "misfit_first_transit", "ratio_dem_static", "ratio_fem_static", "ratio_eq3_bond_dem", "M_static",
           "M_dynamic", "E_fit", "nu_fit", "rho_eff", "anisotropy",
           *(f"arrival_dt_r{k}_us" for k in range(1, 7)))


def plot_overlay(fig_no, curves, title=None):
    """DEM (seed mean, solid) and FEM (dashed) region histories on one axis."""
    from matplotlib.figure import Figure
    t, V_d, V_f = curves
    fig = Figure(figsize=(3.5, 2.6), layout="constrained")
    ax = fig.add_subplot()
    for k in range(V_d.shape[1]):
        ax.plot(t * 1e6, V_d[:, k], color=f"C{k}", lw=0.8, label=f"region {k + 1}")
        ax.plot(t * 1e6, V_f[:, k], color=f"C{k}", lw=0.8, ls="--")
    ax.set_xlabel("time (µs)", fontsize=7)
    ax.set_ylabel("vertical velocity (m/s)", fontsize=7)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=5, ncol=6, frameon=False, title="solid: DEM (seed mean); dashed: FEM",
              title_fontsize=5, loc="upper center", bbox_to_anchor=(0.5, -0.22))
    ax.set_title(title or f"Fig. {fig_no}: DEM vs homogeneous continuum", fontsize=7)
    return fig
