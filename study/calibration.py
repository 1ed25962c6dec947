"""Identification of the two parameters the paper does not give: bond half-width alpha and
particle density rho (docs/calibration.md).

The DEM is linear in the paper's runs (no fracture, small strains), so c scales exactly as
sqrt(E / rho): rho is identified from one set of runs by c(rho) = c(rho_ref) sqrt(rho_ref / rho).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .cases import case_config
from .measure import measure
from .paper import RHO_EQ3, paper_table


def _speeds(raw, alpha, rho, seeds, estimator, assemblies):
    """Seed speeds of one case. ``modal`` needs no time integration (linear model)."""
    from dem.simulate import build, simulate

    from . import modal
    out = []
    for s in seeds:
        cfg = case_config(raw, alpha, rho, s, assemblies.get(s) if assemblies else None)
        cfg["output"]["progress"] = False
        if estimator == "modal":
            out.append(modal.column_speed(*build(cfg))["speed"])
        else:
            out.append(measure(simulate(cfg), (estimator,))[estimator].value)
    return np.array(out)


def _root(fn, lo, hi):
    """brentq on [lo, hi], or the better end when the target is not bracketed."""
    f_lo, f_hi = fn(lo), fn(hi)
    if f_lo * f_hi > 0:
        return (lo if abs(f_lo) < abs(f_hi) else hi), False
    return brentq(fn, lo, hi, xtol=1e-3), True


def calibrate(figs: dict, seeds, estimator="modal", assemblies=None,
              alpha_bounds=(0.05, 1.0), alpha0=0.9, log=print) -> dict:
    """Both calibrations of the paper's missing parameters; ``figs`` = {8, 11, 12: raw config}.

    two_parameter: alpha from c(Fig 12)/c(Fig 11) = 1150/1440, then rho so that Fig 8
    averages 1460 m/s. The ratio does not depend on rho for a linear model, but the
    pulse length and record are fixed in seconds, so the ratio is evaluated at a density
    that already gives paper-like speeds (one Fig 8 pass at ``alpha0``).
    one_parameter: rho = 2400 kg/m^3 and alpha so that Fig 8 averages 1460 m/s.
    Seed averages skip estimates that failed (NaN); c ~ rho^-1/2 exactly, so each rho
    step is one evaluation. The alpha scan of both targets is a sweep of its own
    (config/sweeps/alpha_scan_fig*.yaml).
    """
    table = paper_table()
    target_ratio = table[12]["paper_m_s"] / table[11]["paper_m_s"]
    target8 = table[8]["paper_m_s"]
    history = []

    def mean_speed(fig, alpha, rho):
        c = _speeds(figs[fig], alpha, rho, seeds, estimator, assemblies)
        if not np.isfinite(c).any():
            raise RuntimeError(f"calibration: every seed's {estimator} estimate failed for "
                               f"Fig. {fig} at alpha = {alpha}, rho = {rho}")
        return float(np.nanmean(c)), c

    c8, _ = mean_speed(8, alpha0, RHO_EQ3)
    rho_ref = RHO_EQ3 * (c8 / target8) ** 2
    history.append({"what": "fig8_speed", "alpha": alpha0, "density": RHO_EQ3, "value": c8})
    log(f"  alpha0 = {alpha0}: c(Fig 8, rho = 2400) = {c8:.1f} m/s -> reference rho {rho_ref:.0f}")

    def ratio(alpha):
        _, c11 = mean_speed(11, alpha, rho_ref)
        _, c12 = mean_speed(12, alpha, rho_ref)
        r = float(np.nanmean(c12 / c11))
        history.append({"what": "ratio_12_11", "alpha": alpha, "density": rho_ref, "value": r})
        log(f"  alpha = {alpha:.4f}: c12/c11 = {r:.4f} (target {target_ratio:.4f})")
        return r - target_ratio

    def speed8(alpha):
        c, _ = mean_speed(8, alpha, RHO_EQ3)
        history.append({"what": "fig8_speed", "alpha": alpha, "density": RHO_EQ3, "value": c})
        log(f"  alpha = {alpha:.4f}: c(Fig 8, rho = 2400) = {c:.1f} m/s (target {target8:.0f})")
        return c - target8

    lo, hi = alpha_bounds
    alpha2, matched2 = _root(ratio, lo, hi)
    c8b, _ = mean_speed(8, alpha2, rho_ref)
    rho2 = rho_ref * (c8b / target8) ** 2
    log(f"  two_parameter: alpha = {alpha2:.4f}, rho = {rho2:.0f} kg/m^3")
    alpha1, matched1 = _root(speed8, lo, hi)
    log(f"  one_parameter: alpha = {alpha1:.4f}, rho = 2400 kg/m^3")
    return {
        "estimator": estimator, "seeds": [int(s) for s in seeds],
        "two_parameter": {"alpha": float(alpha2), "density": float(rho2),
                          "ratio_target": target_ratio, "matched": matched2,
                          "reference_density": float(rho_ref)},
        "one_parameter": {"alpha": float(alpha1), "density": RHO_EQ3, "matched": matched1},
        "history": history,
    }
