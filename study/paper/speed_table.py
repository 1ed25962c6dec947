"""The paper study's speed table (wave_speeds.csv/.md): per figure, calibration route, estimator
and seed role, the mean speed with its bootstrap interval, beside the paper's value and Eq. 3."""
from __future__ import annotations

import math

import numpy as np

from study.tools.tables import percent, write_rows

TABLE_COLUMNS = ("figure", "route", "estimator", "role", "paper_m_s", "mean_m_s", "ci_low_m_s",
                 "ci_high_m_s", "std_m_s", "n_seeds", "rel_error", "alpha", "alpha_ci_low", "alpha_ci_high",
                 "density_kg_m3", "density_ci_low", "density_ci_high", "bond_count", "coordination",
                 "detached", "eq3_bond_m_s", "eq3_over_paper")
TABLE_FORMATS = {"rel_error": percent}
ROLES = ("calibration", "validation")


def mode_rows(cal: dict, speeds: dict, n_boot=2000, seed=0) -> list:
    """Rows of the mode-based speeds: ``speeds`` = {route: {fig: mode_speeds Dataset}}; every
    mean with the joint bootstrap interval of its route (study.paper.validation.bootstrap)."""
    from continuum.elastic import eq3_speed

    from .facts import NU_EQ3, RHO_EQ3, paper_table
    from .validation import bootstrap, interval
    table = paper_table()
    rows = []
    for route, figs in speeds.items():
        for est in next(iter(figs.values()))["estimator"].values:
            b = bootstrap(cal, figs, route, str(est), n_boot, seed)
            a, a_lo, a_hi = interval(b["alpha"])
            r, r_lo, r_hi = interval(b["density"])
            fitted = cal[route].get("fitted", [])
            for f, ds in figs.items():
                for role in ROLES:
                    pick = np.asarray(ds["role"].values).astype(str) == role
                    v = ds["wave_speed"].sel(estimator=est).values[pick]
                    ok = v[np.isfinite(v)]
                    m, lo, hi = interval(b["mean"][(f, role)])
                    paper = table[f]["paper_m_s"]
                    eq3 = eq3_speed(table[f]["modulus"], NU_EQ3, RHO_EQ3)
                    rows.append({
                        "figure": int(f), "route": route, "estimator": str(est), "role": role,
                        "paper_m_s": paper, "mean_m_s": m, "ci_low_m_s": lo, "ci_high_m_s": hi,
                        "std_m_s": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                        "n_seeds": int(ok.size), "rel_error": m / paper - 1 if np.isfinite(paper) else math.nan,
                        "alpha": a, "alpha_ci_low": a_lo if "alpha" in fitted else math.nan,
                        "alpha_ci_high": a_hi if "alpha" in fitted else math.nan,
                        "density_kg_m3": r, "density_ci_low": r_lo if "density" in fitted else math.nan,
                        "density_ci_high": r_hi if "density" in fitted else math.nan,
                        "bond_count": float(ds["bond_count"].values[pick].mean()),
                        "coordination": float(ds["coordination"].values[pick].mean()),
                        "eq3_bond_m_s": eq3, "eq3_over_paper": eq3 / paper if paper else math.nan})
    return rows


def dynamics_rows(ds, cal: dict, scale_draws, roles: dict, n_boot=2000, seed=0) -> list:
    """Rows of the signal estimators of the DEM runs (``paper.nc``, one route): per role, the
    mean over that role's dynamics seeds with a bootstrap interval over those seeds times the
    route's density draws (``scale_draws`` = c(rho_b) / c(rho_hat), identity draw first)."""
    from study.tools.estimators import MODE_ESTIMATORS
    from .validation import interval
    rng = np.random.default_rng(seed)
    rows = []
    seeds = [int(s) for s in ds["seed"].values]
    scale_draws = np.asarray(scale_draws, float)
    for c in ds["calibration"].values:
        r = cal[str(c)]
        for f in ds["figure"].values:
            sub = ds.sel(calibration=c, figure=f)
            for e in ds["estimator"].values:
                if str(e) in MODE_ESTIMATORS:      # reported from the modes, on every seed
                    continue
                for role in ROLES:
                    pick = [k for k, s in enumerate(seeds) if roles.get(s) == role]
                    if not pick:
                        continue
                    v = sub["wave_speed"].sel(estimator=e).values[pick]
                    ok = v[np.isfinite(v)]
                    if ok.size:
                        I = rng.integers(0, ok.size, size=(scale_draws.size - 1, ok.size))
                        draws = np.r_[ok.mean(), ok[I].mean(axis=1)] * scale_draws
                        m, lo, hi = interval(draws)
                    else:
                        m = lo = hi = math.nan
                    paper = float(sub["paper_speed"])
                    eq3 = float(sub["eq3_speed"])
                    rows.append({
                        "figure": int(f), "route": str(c), "estimator": str(e), "role": role,
                        "paper_m_s": paper, "mean_m_s": m, "ci_low_m_s": lo, "ci_high_m_s": hi,
                        "std_m_s": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                        "n_seeds": int(ok.size),
                        "rel_error": m / paper - 1 if np.isfinite(paper) else math.nan,
                        "alpha": float(r["alpha"]), "density_kg_m3": float(r["density"]),
                        "bond_count": float(sub["bond_count"].values[pick].mean()),
                        "coordination": float(sub["coordination"].values[pick].mean()),
                        "detached": float(sub["detached"].values[pick].mean()),
                        "eq3_bond_m_s": eq3, "eq3_over_paper": eq3 / paper if paper else math.nan})
    return rows


TABLE_TITLE = ("Wave speeds of the paper study per figure, calibration route, estimator and seed role: "
               "mean with its bootstrap 95 % interval")
TABLE_LEGEND = {
    "figure": "figure number in Trent (1989)", "route": "calibration route (docs/calibration.md)",
    "estimator": "wave-speed estimator (docs/wavespeed.md)",
    "role": "calibration seeds (fit the route) or validation seeds (held out)",
    "paper_m_s": "speed the paper reports (m/s)",
    "mean_m_s": "mean speed over the role's seeds at the route's alpha and rho (m/s)",
    "ci_low_m_s": "2.5 % percentile of the bootstrap: seeds resampled jointly with the calibration "
                  "(study.paper.validation.bootstrap), so the interval holds the fitted parameters' uncertainty",
    "ci_high_m_s": "97.5 % percentile of the same bootstrap", "std_m_s": "standard deviation over the seeds",
    "n_seeds": "seeds with a speed", "rel_error": "mean / paper - 1",
    "alpha": "bond half-width alpha of the route; _ci_low/_ci_high: its bootstrap interval where fitted",
    "density_kg_m3": "disc density rho of the route (kg/m3); _ci_low/_ci_high: its bootstrap interval where fitted",
    "bond_count": "bonds, mean over the role's seeds", "coordination": "z = 2 B / N, mean over the role's seeds",
    "detached": "discs without a bond, mean (signal estimators)",
    "eq3_bond_m_s": ("the paper's own comparison: Eq. 3 speed of the bond material at nu 0.18 and "
                     "rho 2400 kg/m3 (the bond material's density, not the DEM's)"),
    "eq3_over_paper": ("the paper's own comparison: eq3_bond_m_s / paper_m_s (e.g. 3008 m/s against "
                       "Fig. 8's reported speed); not compared with mean_m_s, whose density differs")}


def write_table(rows, csv_path, md_path):
    """wave_speeds.csv (with ``#`` comment lines: title and column legend) and its Markdown twin
    (the same title and legend); written to temporary files and renamed."""
    write_rows(rows, csv_path, md_path, TABLE_COLUMNS, TABLE_FORMATS, title=TABLE_TITLE,
               legend={k: v for k, v in TABLE_LEGEND.items() if k in TABLE_COLUMNS})
