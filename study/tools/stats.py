"""Statistics of seed samples: t-interval half-widths, seeds drawn until an interval is narrow
enough (and what that stopping rule does to the interval's coverage), and the weighted
c(L) = c_inf + a / L extrapolation through seed means. See docs/size_convergence.md."""
from __future__ import annotations

import math

import numpy as np

from .tables import mean_interval


def relative_half_width(x, level=0.95):
    """Half-width of the t-interval over the mean (inf below two finite values)."""
    m, lo, hi, n = mean_interval(x, level)
    return math.inf if n < 2 or m == 0 else 0.5 * (hi - lo) / abs(m)


def fit_inverse_length(length, mean, se, level=0.95):
    """Weighted least squares c(L) = c_inf + a / L through seed means (m/s) with standard
    errors ``se`` (m/s). Returns {"c_inf", "a" (m^2/s), "c_inf_low", "c_inf_high" (t interval
    with n - 2 degrees of freedom, covariance scaled by the reduced chi^2 when it exceeds 1),
    "chi2_red", "n"}; NaN when fewer than 3 finite points."""
    from scipy import stats
    L, c, s = (np.asarray(v, float) for v in (length, mean, se))
    ok = np.isfinite(L) & np.isfinite(c) & np.isfinite(s) & (s > 0)
    L, c, s = L[ok], c[ok], s[ok]
    nan = {"c_inf": math.nan, "a": math.nan, "c_inf_low": math.nan, "c_inf_high": math.nan,
           "chi2_red": math.nan, "n": int(L.size)}
    if L.size < 3:
        return nan
    A = np.column_stack([np.ones_like(L), 1.0 / L]) / s[:, None]
    coef, *_ = np.linalg.lstsq(A, c / s, rcond=None)
    cov = np.linalg.inv(A.T @ A)
    chi2 = float(np.sum((A @ coef - c / s) ** 2) / (L.size - 2))
    cov = cov * max(chi2, 1.0)
    h = float(stats.t.ppf(0.5 + level / 2, L.size - 2) * math.sqrt(cov[0, 0]))
    return {"c_inf": float(coef[0]), "a": float(coef[1]), "c_inf_low": float(coef[0] - h),
            "c_inf_high": float(coef[0] + h), "chi2_red": chi2, "n": int(L.size)}


def sequential_seeds(evaluate, stop_on, *, target=0.03, min_seeds=3, max_seeds=20, first=0,
                     level=0.95, log=print, skipped=None):
    """Evaluate seeds first, first + 1, ... until every estimator in ``stop_on`` has a
    relative t half-width <= ``target`` (after at least ``min_seeds``), or ``max_seeds``.

    ``evaluate(seed) -> {estimator: speed}``, or None for a seed that has no sample (its
    assembly could not be made): that seed is appended to ``skipped`` (a list, if given) and
    does not count; at most 2 x max_seeds seeds are tried. Returns (seeds, {estimator:
    [speeds]}, reached). (A stopping rule that looks at the data makes the interval slightly
    optimistic; the cap and the achieved half-width are reported beside it.)
    """
    if not 0 < target < 1 or not 1 <= int(min_seeds) <= int(max_seeds):
        raise ValueError(f"sequential_seeds: target = {target!r} must be in (0, 1) and "
                         f"1 <= min_seeds ({min_seeds}) <= max_seeds ({max_seeds})")
    seeds, values = [], {}
    reached = False
    for seed in range(int(first), int(first) + 2 * int(max_seeds)):
        if len(seeds) >= int(max_seeds):
            break
        res = evaluate(seed)
        if res is None:
            if skipped is not None:
                skipped.append(seed)
            continue
        seeds.append(seed)
        for k, v in res.items():
            values.setdefault(k, []).append(float(v))
        if len(seeds) >= int(min_seeds):
            widths = [relative_half_width(values.get(k, []), level) for k in stop_on]
            if all(w <= target for w in widths):
                reached = True
                break
    return seeds, values, reached


def _stop_and_cover(x, target, min_seeds, level=0.95, truth=1.0):
    """``sequential_seeds``' rule on each row of ``x`` (reps, max_seeds), vectorised: the seeds
    it uses (its stopping n, or max_seeds) and whether that n's t-interval holds ``truth``."""
    from scipy import stats
    x = np.asarray(x, float)
    reps, n_max = x.shape
    n = np.arange(1, n_max + 1)
    y = x - truth                     # centred sums: the variance without cancellation
    ybar = np.cumsum(y, 1) / n
    var = (np.cumsum(y * y, 1) - n * ybar * ybar) / np.maximum(n - 1, 1)
    m = truth + ybar
    half = stats.t.ppf(0.5 + level / 2, np.maximum(n - 1, 1)) * np.sqrt(np.maximum(var, 0.0) / n)
    ok = (n >= max(int(min_seeds), 2)) & (half <= target * np.abs(m))
    stop = np.where(ok.any(1), ok.argmax(1), n_max - 1)
    r = np.arange(reps)
    return stop + 1, np.abs(m[r, stop] - truth) <= half[r, stop]


def stopping_coverage(cv, *, target=0.03, min_seeds=5, max_seeds=200, level=0.95, reps=20000,
                      seed=0):
    """What ``sequential_seeds`` does to its interval: the fraction of ``reps`` runs on normal
    samples (mean 1, relative spread ``cv``) whose reported ``level`` t-interval holds the mean.

    Stopping when the interval first looks narrow enough favours samples whose spread came out
    low, so the coverage falls below ``level`` (docs/size_convergence.md). Returns {"coverage",
    "coverage_se", "median_seeds", "capped"} (capped: the share that reached ``max_seeds``)."""
    if not (cv > 0 and reps >= 1):
        raise ValueError(f"stopping_coverage: cv = {cv!r} must be > 0 and reps = {reps!r} >= 1")
    x = 1.0 + cv * np.random.default_rng(seed).standard_normal((int(reps), int(max_seeds)))
    used, covered = _stop_and_cover(x, target, min_seeds, level)
    c = float(covered.mean())
    return {"coverage": c, "coverage_se": math.sqrt(c * (1 - c) / covered.size),
            "median_seeds": float(np.median(used)), "capped": float(np.mean(used == max_seeds))}
