"""The paper study: Trent's six experiments as configs, wave-speed measurement, and the
identification of the two parameters the paper does not give (bond half-width alpha,
particle density rho).

Speeds use the paper's length convention: L = sample length (bottom of the lowest disc to
the top of the highest, 32 mm), as in "the wave must travel 64 mm for a complete cycle".
The fixed end is really the driven layer's centre line about one radius higher, so the
acoustic length is ~3 % shorter; ``length_acoustic`` is recorded beside it.

The DEM is linear in the paper's runs (no fracture, small strains), so c scales exactly as
sqrt(E / rho): rho is identified from one set of runs by c(rho) = c(rho_ref) sqrt(rho_ref / rho).
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from . import wavespeed
from .config import merge, resolve

PAPER_CSV = Path(__file__).resolve().parent.parent / "config" / "paper_results.csv"
RHO_EQ3 = 2400.0           # kg/m^3, the paper's Eq. 3 density
NU_EQ3 = 0.18
CALIBRATIONS = ("two_parameter", "one_parameter")


def paper_table(path=PAPER_CSV) -> dict:
    """{figure: row} from the paper's experiments table (SI units)."""
    rows = {}
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            rows[int(r["figure"])] = {
                "figure": int(r["figure"]), "assembly_figure": int(r["assembly_figure"]),
                "cutoff_gap": float(r["bond_cutoff_gap_m"]), "bond_count": int(r["bond_count"]),
                "modulus": float(r["bond_modulus_Pa"]), "intact_fraction": float(r["intact_fraction"]),
                "damped": r["damping"].strip() == "damped",
                "paper_m_s": float(r["wave_speed_m_s"]) if r["wave_speed_m_s"].strip() else math.nan,
                "note": r["note"]}
    return rows


def figure_config(fig: int, folder="config/paper") -> dict:
    """The raw (unresolved) run config of a paper figure, config/paper/figNN.yaml."""
    from .config import load_raw
    return load_raw(Path(folder) / f"fig{fig:02d}.yaml")


def case_config(raw: dict, alpha: float, rho: float, seed: int,
                assembly_csv: str | None = None) -> dict:
    """A resolved run config: a figure's config with the calibrated alpha, rho and a seed."""
    over = {"name": f"{raw.get('name', 'run')}_seed{seed}", "seed": int(seed),
            "material": {"density": float(rho)}, "bonds": {"alpha": float(alpha)}}
    cfg = merge(raw, over)
    if assembly_csv is not None:
        cfg["assembly"] = {"source": "csv", "csv": {"path": str(assembly_csv)}}
    return resolve(cfg)


def sample_length(ds) -> float:
    y, r = ds["y0"].values, ds["radius"].values
    return float((y + r).max() - (y - r).min())


def acoustic_length(ds) -> float:
    y, r = ds["y0"].values, ds["radius"].values
    driven = ds["driven_set"].values >= 0
    return float((y + r).max() - y[driven].mean())


def measure(ds, estimators=wavespeed.ESTIMATORS) -> dict:
    """All wave-speed estimates of one run: {name: Estimate}. Heights are measured from the
    driven layer's centre line; the free-surface band is the last region."""
    t = ds["time"].values
    V = ds["vy"].values
    driven = ds["driven_set"].values >= 0
    y_drive = float(ds["y0"].values[driven].mean()) if driven.any() else 0.0
    heights = ds["region_height"].values - y_drive
    est = wavespeed.all_estimates(t, V, heights, sample_length(ds))
    return {k: est[k] for k in estimators}


def _speeds(raw, alpha, rho, seeds, estimator, assemblies):
    from .simulate import simulate
    out = []
    for s in seeds:
        cfg = case_config(raw, alpha, rho, s, assemblies.get(s) if assemblies else None)
        cfg["output"]["progress"] = False
        out.append(measure(simulate(cfg), (estimator,))[estimator].value)
    return np.array(out)


def _root(fn, lo, hi):
    """brentq on [lo, hi], or the better end when the target is not bracketed."""
    f_lo, f_hi = fn(lo), fn(hi)
    if f_lo * f_hi > 0:
        return (lo if abs(f_lo) < abs(f_hi) else hi), False
    return brentq(fn, lo, hi, xtol=1e-3), True


def calibrate(figs: dict, seeds, estimator="resonance", assemblies=None,
              alpha_bounds=(0.05, 1.0), log=print) -> dict:
    """Both calibrations of the paper's missing parameters; ``figs`` = {8, 11, 12: raw config}.

    two_parameter: alpha from c(Fig 12)/c(Fig 11) = 1150/1440 (independent of rho and E),
    then rho so that Fig 8 averages 1460 m/s. one_parameter: rho = 2400 kg/m^3 and alpha so
    that Fig 8 averages 1460 m/s. Seed-averaged, with the paper's estimator (resonance).
    """
    table = paper_table()
    target_ratio = table[12]["paper_m_s"] / table[11]["paper_m_s"]
    target8 = table[8]["paper_m_s"]
    history = []

    def ratio(alpha):
        c11 = _speeds(figs[11], alpha, RHO_EQ3, seeds, estimator, assemblies)
        c12 = _speeds(figs[12], alpha, RHO_EQ3, seeds, estimator, assemblies)
        r = float(np.mean(c12 / c11))
        history.append({"what": "ratio_12_11", "alpha": alpha, "value": r})
        log(f"  alpha = {alpha:.4f}: c12/c11 = {r:.4f} (target {target_ratio:.4f})")
        return r - target_ratio

    def speed8(alpha):
        c = float(np.mean(_speeds(figs[8], alpha, RHO_EQ3, seeds, estimator, assemblies)))
        history.append({"what": "fig8_speed_rho2400", "alpha": alpha, "value": c})
        log(f"  alpha = {alpha:.4f}: c(Fig 8, rho = 2400) = {c:.1f} m/s (target {target8:.0f})")
        return c - target8

    lo, hi = alpha_bounds
    alpha2, matched2 = _root(ratio, lo, hi)
    c8 = float(np.mean(_speeds(figs[8], alpha2, RHO_EQ3, seeds, estimator, assemblies)))
    rho2 = RHO_EQ3 * (c8 / target8) ** 2       # c ~ rho^-1/2 exactly for the linear model
    alpha1, matched1 = _root(speed8, lo, hi)
    return {
        "estimator": estimator, "seeds": [int(s) for s in seeds],
        "two_parameter": {"alpha": float(alpha2), "density": float(rho2),
                          "ratio_target": target_ratio, "matched": matched2,
                          "fig8_speed_at_2400": c8},
        "one_parameter": {"alpha": float(alpha1), "density": RHO_EQ3, "matched": matched1},
        "history": history,
    }
