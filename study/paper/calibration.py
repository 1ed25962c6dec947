"""Identification of the parameters the paper does not give: bond half-width alpha and particle
density rho, three routes (docs/calibration.md), fitted on the calibration seeds only.

* ``admissible`` (the headline): alpha = the admissibility bound, the smallest alpha_max
  (dem.cement: no cement shared by neighbouring bonds of a disc) over the calibration
  assemblies of every bond network of the study (R/4 and R/2). A rule, not a fit. rho is
  then fitted so that the Fig. 8 mean over the calibration seeds is 1460 m/s: one free parameter.
* ``one_parameter``: rho = 2400 kg/m^3 (Eq. 3) and alpha fitted to the Fig. 8 mean.
* ``two_parameter`` (reference, inadmissible): alpha from c(Fig 12)/c(Fig 11) = 1150/1440,
  then rho from Fig. 8.

Speeds come from the modes of the linearised column (no time integration): the paper's runs
are linear, so c scales as sqrt(E / rho) for the modal estimator; the ``line_modes`` estimator reads
the dominant line of the top-band velocity, whose pulse weighting is fixed in seconds, so rho is
iterated to a fixed point instead of one scaling step.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from study.tools.estimators import MODE_ESTIMATORS

from .cases import case_config
from .facts import CALIBRATIONS, RHO_EQ3, paper_table

ROUTES = CALIBRATIONS
HEADLINE_ROUTE = ROUTES[0]


class SeedSplitError(ValueError):
    """Calibration and validation seeds that are not two disjoint, non-empty lists."""


def check_seed_split(calibration_seeds, validation_seeds, run_seeds=None):
    """The seed lists as (calibration, validation) lists; raises :class:`SeedSplitError` naming
    the config field when they overlap or when a dynamics seed is in neither."""
    cal = [int(s) for s in calibration_seeds]
    val = [int(s) for s in validation_seeds]
    for name, seeds in (("calibration_seeds", cal), ("validation_seeds", val)):
        if not seeds:
            raise SeedSplitError(f"config field {name} = []: at least one seed is needed")
    both = sorted(set(cal) & set(val))
    if both:
        raise SeedSplitError(f"config fields calibration_seeds = {cal} and validation_seeds = {val} share "
                             f"seeds {both}: calibration and validation must use disjoint seeds")
    if run_seeds is not None:
        stray = sorted(set(int(s) for s in run_seeds) - set(cal) - set(val))
        if stray:
            raise SeedSplitError(f"config field seeds = {list(run_seeds)}: seeds {stray} are neither "
                                 f"calibration_seeds {cal} nor validation_seeds {val}")
    return cal, val


def route_parameters(path, route: str, field: str) -> tuple:
    """(alpha, rho) of calibration ``route`` in the calibration.json at ``path``; a named error
    (the config ``field`` that chose the route, its value and the routes there are) otherwise."""
    import json
    with open(path) as fh:
        cal = json.load(fh)
    if route not in cal or not isinstance(cal[route], dict):
        routes = [k for k, v in cal.items() if isinstance(v, dict) and "alpha" in v]
        raise ValueError(f"config field {field} = {route!r}: no such route in {path}; allowed: {routes}")
    return float(cal[route]["alpha"]), float(cal[route]["density"])


def fixed_or_route(spec: dict, calibration, field: str, error=ValueError) -> tuple:
    """(alpha, rho, source) of a study block: its ``alpha`` and ``density`` if both are set (source
    "config"), else the calibration route ``spec["calibration"]`` of the calibration.json at
    ``calibration`` (source: the route). ``error`` (a ValueError) names ``field`` otherwise."""
    a, r = spec.get("alpha"), spec.get("density")
    if (a is None) != (r is None):
        raise error(f"config fields {field}.alpha = {a!r} and {field}.density = {r!r}: set both (fixed "
                    f"values) or neither (the calibration route {field}.calibration)")
    if a is not None:
        return float(a), float(r), "config"
    if calibration is None:
        raise error(f"config field {field}.calibration = {spec.get('calibration')!r}: a calibration.json "
                    "is needed when alpha and density are not set")
    a, r = route_parameters(calibration, spec["calibration"], f"{field}.calibration")
    return a, r, str(spec["calibration"])


def speed_function(estimator: str):
    """The mode-based speed estimator ``f(model, state) -> dict(speed, ...)`` named ``estimator``."""
    from study.tools import modal
    if estimator == "modal":
        return modal.column_speed
    if estimator == "line_modes":
        fn = getattr(modal, "line_speed", None)
        if fn is None:
            raise ValueError("estimator = 'line_modes': study.tools.modal.line_speed is not available in this "
                             "version of the code; allowed here: 'modal'")
        return fn
    raise ValueError(f"estimator = {estimator!r}: a mode-based estimator is needed, one of {MODE_ESTIMATORS}")


def build_case(raw, alpha, rho, seed, assemblies=None):
    """(model, state) of one figure at (alpha, rho) on a seed's assembly."""
    from dem.simulate import build
    cfg = case_config(raw, alpha, rho, seed, (assemblies or {}).get(seed))
    cfg["output"]["progress"] = False
    return build(cfg)


def safe_speed(fn, model, state):
    """(speed, error): the estimator's speed, or NaN and its reason when it has none for this
    column (e.g. no disc in the top band: a seed's NaN, not a failed study)."""
    try:
        return float(fn(model, state)["speed"]), ""
    except ValueError as exc:
        return float("nan"), str(exc)


def _one_speed(args):
    raw, alpha, rho, seed, estimator, assemblies = args
    return safe_speed(speed_function(estimator), *build_case(raw, alpha, rho, seed, assemblies))[0]


_POOL = None


def parallel(workers: int):
    """Evaluate :func:`seed_speeds` on ``workers`` processes from now on (1: in this process).
    The numbers do not depend on it: each seed is computed on its own."""
    global _POOL
    if _POOL is not None:
        _POOL.shutdown()
        _POOL = None
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor
        _POOL = ProcessPoolExecutor(max_workers=int(workers))


def seed_speeds(raw, alpha, rho, seeds, estimator, assemblies=None) -> np.ndarray:
    """Per-seed speed (m/s) of one figure; NaN where the estimator returns none."""
    args = [(raw, alpha, rho, int(s), estimator, assemblies) for s in seeds]
    return np.array(list(_POOL.map(_one_speed, args)) if _POOL else [_one_speed(a) for a in args])


def admissibility(raw, seeds, assemblies=None, alpha=None) -> dict:
    """Per seed: alpha_max of the figure's bond network and (if ``alpha``) its overlap fraction."""
    from dem import cement
    out = {}
    for s in seeds:
        model, state = build_case(raw, None, None, s, assemblies)
        b = model.bonds
        row = {"alpha_max": cement.network_alpha_max(state.pos, model.width, b.i, b.j, model.radius)}
        if alpha is not None:
            row["overlap_fraction"] = cement.network_overlap_fraction(state.pos, model.width, b.i, b.j,
                                                                      model.radius, alpha)
        out[int(s)] = row
    return out


def fit_density(raw8, alpha, seeds, estimator, assemblies, target, rho0=RHO_EQ3, log=print,
                tol=1e-4, max_iter=8):
    """rho such that the Fig. 8 seed mean is ``target``: the update rho <- rho (c / target)^2 is
    exact for c ~ rho^-1/2 (modal) and a fixed-point iteration for the line estimator (whose
    dominant line can change with rho: then the best iterate is returned, not matched).
    Returns (rho, mean speed, iterations, matched)."""
    rho = float(rho0)
    best = None
    for k in range(1, max_iter + 1):
        c = float(np.nanmean(seed_speeds(raw8, alpha, rho, seeds, estimator, assemblies)))
        if not np.isfinite(c):
            raise RuntimeError(f"calibration: every seed's {estimator} speed failed for Fig. 8 at "
                               f"alpha = {alpha}, rho = {rho}")
        log(f"    rho = {rho:.1f} kg/m^3: c(Fig 8) = {c:.1f} m/s")
        if best is None or abs(c / target - 1) < abs(best[1] / target - 1):
            best = (rho, c)
        if abs(c / target - 1) <= tol:
            return rho, c, k, True
        rho *= (c / target) ** 2
    return best[0], best[1], max_iter, False


def _root(fn, lo, hi):
    """brentq on [lo, hi], or the better end when the target is not bracketed."""
    seen = {}

    def f(x):
        if x not in seen:
            seen[x] = fn(x)
        return seen[x]
    f_lo, f_hi = f(lo), f(hi)
    if f_lo * f_hi > 0:
        return (lo if abs(f_lo) < abs(f_hi) else hi), False
    return brentq(f, lo, hi, xtol=2e-4), True


def calibrate(figs: dict, seeds, estimator="modal", assemblies=None, routes=ROUTES,
              alpha_bounds=(0.02, 1.0), log=print) -> dict:
    """The routes' (alpha, rho) from the calibration ``seeds``; ``figs`` = {8, 11, 12: raw config}."""
    table = paper_table()
    target8 = table[8]["paper_m_s"]
    target_ratio = table[12]["paper_m_s"] / table[11]["paper_m_s"]
    seeds = [int(s) for s in seeds]
    out = {"estimator": estimator, "calibration_seeds": seeds, "targets": {
        "fig8_m_s": target8, "ratio_12_11": target_ratio}}
    lo, hi = alpha_bounds

    adm = {f"fig{f:02d}": admissibility(figs[f], seeds, assemblies) for f in (8, 11)}
    per_seed = {net: {s: r["alpha_max"] for s, r in v.items()} for net, v in adm.items()}
    bound = min(min(v.values()) for v in per_seed.values())
    out["admissibility"] = {
        "alpha_bound": bound,
        "rule": "smallest alpha_max over the calibration seeds' R/4 (Fig. 8) and R/2 (Fig. 11) networks",
        "alpha_max": {"R/4 (fig08)": per_seed["fig08"], "R/2 (fig11)": per_seed["fig11"]},
        "spread": {net: {"min": min(v.values()), "max": max(v.values()),
                         "mean": float(np.mean(list(v.values())))} for net, v in
                   (("R/4 (fig08)", per_seed["fig08"]), ("R/2 (fig11)", per_seed["fig11"]))}}
    log(f"  admissibility bound alpha = {bound:.4f}")

    def overlap(alpha):
        return {net: float(np.mean([r["overlap_fraction"] for r in
                                    admissibility(figs[f], seeds, assemblies, alpha).values()]))
                for net, f in (("R/4 (fig08)", 8), ("R/2 (fig11)", 11))}

    if "admissible" in routes:
        log("  admissible: rho from Fig. 8")
        rho, c8, it, ok = fit_density(figs[8], bound, seeds, estimator, assemblies, target8, log=log)
        out["admissible"] = {"alpha": bound, "density": rho, "fitted": ["density"], "matched": ok,
                             "fig8_mean_m_s": c8, "iterations": it, "admissible": True,
                             "overlap_fraction": overlap(bound)}

        # the cycle-convention readings (study.paper.cycle_convention): a "complete cycle" of 2L/c
        # means our 4 L f is the paper's speed; one of 4L/c means it is twice the paper's
        rho_b, c_b, _, ok_b = fit_density(figs[8], bound, seeds, estimator, assemblies, 2 * target8,
                                          rho / 4, log=log)
        out["cycle_readings"] = {
            "2L/c": {"alpha": bound, "density": rho, "speed_4Lf_m_s": c8, "matched": ok},
            "4L/c": {"alpha": bound, "density": rho_b, "speed_4Lf_m_s": c_b, "matched": ok_b}}

    if "one_parameter" in routes:
        seen8 = {}

        def speed8(alpha):
            c = float(np.nanmean(seed_speeds(figs[8], alpha, RHO_EQ3, seeds, estimator, assemblies)))
            seen8[alpha] = c
            log(f"  one_parameter: alpha = {alpha:.4f}: c(Fig 8, rho = 2400) = {c:.1f} m/s")
            return c - target8
        a1, ok1 = _root(speed8, lo, hi)
        out["one_parameter"] = {"alpha": float(a1), "density": RHO_EQ3, "fitted": ["alpha"], "matched": ok1,
                                "alpha_bounds": [lo, hi],
                                "fig8_mean_m_s": seen8[a1] if a1 in seen8 else float(speed8(a1) + target8),
                                "admissible": bool(a1 <= bound), "overlap_fraction": overlap(a1)}

    if "two_parameter" in routes:
        # the ratio is independent of rho for the modal estimator; evaluate it at a density that
        # gives paper-like speeds (the line estimator's pulse weighting is fixed in seconds)
        rho_ref = out.get("admissible", {}).get("density") or fit_density(
            figs[8], 0.9, seeds, estimator, assemblies, target8, log=log)[0]

        seen_r = {}

        def ratio(alpha):
            c11 = seed_speeds(figs[11], alpha, rho_ref, seeds, estimator, assemblies)
            c12 = seed_speeds(figs[12], alpha, rho_ref, seeds, estimator, assemblies)
            r = seen_r[alpha] = float(np.nanmean(c12 / c11))
            log(f"  two_parameter: alpha = {alpha:.4f}: c12/c11 = {r:.4f} (target {target_ratio:.4f})")
            return r - target_ratio
        a2, ok2 = _root(ratio, lo, hi)
        log("  two_parameter: rho from Fig. 8")
        rho2, c8, it, okr = fit_density(figs[8], a2, seeds, estimator, assemblies, target8, rho_ref, log=log)
        out["two_parameter"] = {"alpha": float(a2), "density": rho2, "fitted": ["alpha", "density"],
                                "matched": bool(ok2 and okr), "alpha_bounds": [lo, hi], "fig8_mean_m_s": c8,
                                "ratio_12_11": seen_r[a2] if a2 in seen_r else float(ratio(a2) + target_ratio),
                                "admissible": bool(a2 <= bound), "overlap_fraction": overlap(a2)}
    return out
