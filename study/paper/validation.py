"""Calibration and validation speeds from the modes, with bootstrap 95 % intervals.

:func:`mode_speeds`: per seed (calibration and validation), one figure of one route: the
mode-based speeds (no time integration), their derivative in alpha (for routes that fit alpha)
and the cement admissibility of the network at the route's alpha.

:func:`bootstrap`: the calibration redone on resampled calibration seeds, jointly with resampled
validation seeds, so that every predicted mean carries the uncertainty of the fitted parameters.
rho enters as c ~ rho^-1/2 (exact for the modal estimator, a first-order statement for the line
estimator, whose pulse weighting is fixed in seconds); a fitted alpha enters through the per-seed
derivative dc/dalpha: first order about the fitted value, with the median of the calibration
seeds' derivatives (a mean moves by the mean slope; the median ignores a seed whose dominant line
jumps inside the difference step), and clipped to the fit's alpha bounds.
"""
from __future__ import annotations

import math

import numpy as np

from study.tools.estimators import MODE_ESTIMATORS

from .calibration import admissibility, build_case, safe_speed, speed_function
from .facts import RHO_EQ3, paper_table


def available_estimators(names=MODE_ESTIMATORS) -> list:
    out = []
    for n in names:
        try:
            speed_function(n)
        except ValueError:
            continue
        out.append(n)
    return out


def mode_speeds(raw, fig, route, cal, cal_seeds, val_seeds, estimators, assemblies=None, rel_step=0.01):
    """Dataset (seed x estimator) of one figure under one route's (alpha, rho)."""
    import xarray as xr
    alpha, rho = float(cal[route]["alpha"]), float(cal[route]["density"])
    fitted_alpha = "alpha" in cal[route].get("fitted", [])
    seeds = list(cal_seeds) + list(val_seeds)
    fns = {e: speed_function(e) for e in estimators}
    c = np.full((len(seeds), len(fns)), math.nan)
    dc = np.zeros_like(c)
    h = rel_step * alpha
    nb = np.zeros(len(seeds))
    z = np.zeros(len(seeds))
    errors = []
    for k, s in enumerate(seeds):
        model, state = build_case(raw, alpha, rho, s, assemblies)
        nb[k], z[k] = model.bonds.n, 2.0 * model.bonds.n / model.radius.size
        for m, (name, fn) in enumerate(fns.items()):
            c[k, m], err = safe_speed(fn, model, state)
            if err:
                errors.append(f"seed {s} {name}: {err}")
        if fitted_alpha and k < len(cal_seeds):
            a_up, a_dn = min(alpha + h, 1.0), alpha - h          # alpha <= 1 (the schema)
            up = build_case(raw, a_up, rho, s, assemblies)
            dn = build_case(raw, a_dn, rho, s, assemblies)
            for m, fn in enumerate(fns.values()):
                dc[k, m] = (safe_speed(fn, *up)[0] - safe_speed(fn, *dn)[0]) / (a_up - a_dn)
    if fitted_alpha:
        # validation seeds: the calibration seeds' mean derivative (the bootstrap moves means by it)
        dc[len(cal_seeds):] = np.nanmean(dc[:len(cal_seeds)], axis=0)
    adm = admissibility(raw, seeds, assemblies, alpha)
    role = ["calibration"] * len(cal_seeds) + ["validation"] * len(val_seeds)
    ds = xr.Dataset(
        {"wave_speed": (("seed", "estimator"), c, {"units": "m s-1", "long_name": "mode-based wave speed"}),
         "dspeed_dalpha": (("seed", "estimator"), dc,
                           {"units": "m s-1", "long_name": "derivative of the speed in alpha (central "
                            "difference, one-sided at alpha = 1, on each calibration seed; their mean on the "
                            "validation seeds; 0 where alpha is not fitted)"}),
         "bond_count": ("seed", nb, {"units": "1", "long_name": "number of bonds"}),
         "coordination": ("seed", z, {"units": "1", "long_name": "mean coordination number 2 B / N"}),
         "alpha_max": ("seed", [adm[s]["alpha_max"] for s in seeds],
                       {"units": "1", "long_name": "largest alpha without cement overlap (dem.cement)"}),
         "overlap_fraction": ("seed", [adm[s]["overlap_fraction"] for s in seeds],
                              {"units": "1", "long_name": "share of adjacent bond pairs whose cement overlaps"})},
        coords={"seed": ("seed", seeds, {"units": "1", "long_name": "assembly seed"}),
                "estimator": ("estimator", list(fns), {"units": "1", "long_name": "wave-speed estimator"}),
                "role": ("seed", role, {"units": "1", "long_name": "calibration or validation seed"})})
    ds.attrs = {"figure": int(fig), "route": route, "alpha": alpha, "density": rho,
                "alpha_step": h if fitted_alpha else 0.0, "estimator_errors": "; ".join(errors)}
    return ds


def _resample(rng, n, size):
    return rng.integers(0, n, size=(size, n))


def bootstrap(cal: dict, speeds: dict, route: str, estimator: str, n_boot=2000, seed=0) -> dict:
    """Joint bootstrap of one route: {"alpha", "density": (B,) arrays, "mean": {(fig, role): (B,)},
    "point": {(fig, role): mean}, "ratio": {role: (B,)}}. ``speeds`` = {fig: mode_speeds Dataset}."""
    table = paper_table()
    target8 = table[8]["paper_m_s"]
    target_ratio = table[12]["paper_m_s"] / table[11]["paper_m_s"]
    r = cal[route]
    a0, rho0 = float(r["alpha"]), float(r["density"])
    fitted = r.get("fitted", [])
    any_ds = next(iter(speeds.values()))
    roles = np.asarray(any_ds["role"].values).astype(str)
    idx = {k: np.flatnonzero(roles == k) for k in ("calibration", "validation")}
    c = {f: d["wave_speed"].sel(estimator=estimator).values for f, d in speeds.items()}
    # the median derivative over the calibration seeds: robust to a seed whose dominant line
    # switches inside the difference step (a jump, not a slope)
    dc = {f: np.nanmedian(d["dspeed_dalpha"].sel(estimator=estimator).values[idx["calibration"]])
          for f, d in speeds.items()}
    rng = np.random.default_rng(seed)
    draws = {k: idx[k][_resample(rng, idx[k].size, n_boot)] for k in idx}
    # the identity draw first: the point estimate goes through the same formulas
    draws = {k: np.vstack([idx[k][None, :], v]) for k, v in draws.items()}
    C = draws["calibration"]
    mean = lambda x, I: np.nanmean(x[I], axis=1)
    if "alpha" in fitted and route == "one_parameter":
        d_alpha = (target8 - mean(c[8], C)) / dc[8]
    elif "alpha" in fitted:
        ratio = mean(c[12] / c[11], C)
        dratio = (dc[12] * mean(c[11], C) - mean(c[12], C) * dc[11]) / mean(c[11], C) ** 2
        d_alpha = (target_ratio - ratio) / dratio
    else:
        d_alpha = np.zeros(C.shape[0])
    if "alpha" in fitted:
        # the fit's own bounds: a resample whose target lies beyond them gets the bound (as the fit)
        lo, hi = r.get("alpha_bounds", (0.0, 1.0))
        d_alpha = np.clip(a0 + d_alpha, lo, hi) - a0
        if not r.get("matched", True):
            d_alpha[0] = 0.0                     # the point estimate is the fit's bound itself
    at = lambda f, I: np.nanmean(c[f][I], axis=1) + dc[f] * d_alpha
    scale = target8 / at(8, C) if "density" in fitted else np.ones(C.shape[0])
    rho = rho0 / scale ** 2 if "density" in fitted else np.full(C.shape[0], RHO_EQ3)
    out = {"alpha": a0 + d_alpha, "density": rho, "scale": scale, "mean": {}, "ratio": {}}
    for f in speeds:
        for k, I in draws.items():
            out["mean"][(f, k)] = at(f, I) * scale
    if 11 in speeds and 12 in speeds:
        for k, I in draws.items():
            out["ratio"][k] = (np.nanmean(c[12][I] / c[11][I], axis=1)
                               + (dc[12] * mean(c[11], I) - mean(c[12], I) * dc[11]) / mean(c[11], I) ** 2
                               * d_alpha)
    return out


def interval(x) -> tuple:
    """(point, low, high): the identity draw and the 2.5/97.5 % percentiles of the resamples."""
    x = np.asarray(x, float)
    rest = x[1:][np.isfinite(x[1:])]
    if rest.size == 0:
        return float(x[0]), math.nan, math.nan
    lo, hi = np.percentile(rest, [2.5, 97.5])
    return float(x[0]), float(lo), float(hi)
