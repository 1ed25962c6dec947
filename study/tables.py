"""Tables as CSV and Markdown (written atomically), with numbers formatted for people."""
from __future__ import annotations

import csv
import math
import os

import numpy as np


def human(v) -> str:
    """A number as a person writes it: 1460, 27400, 3.49, 0.848, 0.00025; NaN -> ''.
    Three significant digits below 100; values that are zero to within rounding noise
    (|v| < 1e-12, e.g. a relative error of -2e-14) print as 0."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if not isinstance(v, (float, np.floating)):
        return str(v)
    if not math.isfinite(v):
        return ""
    a = abs(v)
    if a < 1e-12:
        return "0"
    if a >= 100:
        return f"{v:.0f}"
    if a < 1e-4:
        return f"{v:.3g}"
    digits = max(0, 2 - int(math.floor(math.log10(a))))        # three significant digits
    text = f"{v:.{digits}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def percent(v) -> str:
    """A relative quantity as a signed percentage with one decimal: -0.0081 -> '-0.8 %'."""
    if not isinstance(v, (float, np.floating, int, np.integer)) or not math.isfinite(v):
        return ""
    p = round(100 * float(v), 1)
    return "0.0 %" if p == 0 else f"{p:+.1f} %"


def write_rows(rows, csv_path, md_path=None, columns=None, fmt=None):
    """Any list of flat dicts as CSV and (unless ``md_path`` is None) Markdown, atomically.
    CSV keeps 6 significant digits; Markdown uses ``fmt`` (default :func:`human`; a dict
    {column: formatter} sets some columns, the others use :func:`human`)."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    plain = lambda v: ("" if isinstance(v, float) and math.isnan(v) else
                       f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v))
    tmp = str(csv_path) + ".tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: plain(r.get(k, math.nan)) for k in columns})
    os.replace(tmp, csv_path)
    if md_path is None:
        return
    tmp = str(md_path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(markdown(rows, columns, fmt))
    os.replace(tmp, md_path)


def markdown(rows, columns=None, fmt=None) -> str:
    """Flat dicts as a Markdown table; ``fmt`` as in :func:`write_rows`."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    cell = lambda k, v: (fmt[k] if isinstance(fmt, dict) and k in fmt else
                         human if isinstance(fmt, dict) else fmt)(v)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(k, r.get(k, math.nan)) for k in columns) + " |" for r in rows]
    return "\n".join(lines) + "\n"


TABLE_COLUMNS = ("figure", "route", "estimator", "role", "paper_m_s", "mean_m_s", "ci_low_m_s",
                 "ci_high_m_s", "std_m_s", "n_seeds", "rel_error", "alpha", "alpha_ci_low", "alpha_ci_high",
                 "density_kg_m3", "density_ci_low", "density_ci_high", "bond_count", "coordination",
                 "detached", "eq3_bond_m_s", "eq3_over_mean")
TABLE_FORMATS = {"rel_error": percent}
ROLES = ("calibration", "validation")


def mode_rows(cal: dict, speeds: dict, n_boot=2000, seed=0) -> list:
    """Rows of the mode-based speeds: ``speeds`` = {route: {fig: mode_speeds Dataset}}; every
    mean with the joint bootstrap interval of its route (study.validation.bootstrap)."""
    from continuum.elastic import eq3_speed

    from .paper import NU_EQ3, RHO_EQ3, paper_table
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
                        "eq3_bond_m_s": eq3, "eq3_over_mean": eq3 / m if m else math.nan})
    return rows


def dynamics_rows(ds, cal: dict, scale_draws, roles: dict, n_boot=2000, seed=0) -> list:
    """Rows of the signal estimators of the DEM runs (``paper.nc``, one route): per role, the
    mean over that role's dynamics seeds with a bootstrap interval over those seeds times the
    route's density draws (``scale_draws`` = c(rho_b) / c(rho_hat), identity draw first)."""
    from .calibration import MODE_ESTIMATORS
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
                        "eq3_bond_m_s": eq3, "eq3_over_mean": eq3 / m if m else math.nan})
    return rows


def write_table(rows, csv_path, md_path):
    """wave_speeds.csv and its Markdown twin; written to temporary files and renamed."""
    write_rows(rows, csv_path, md_path, TABLE_COLUMNS, TABLE_FORMATS)


# --- sweeps ---------------------------------------------------------------------------
def mean_interval(x, level=0.95):
    """(mean, low, high, n) of the finite values: Student-t interval of the mean.

    n = 0: all NaN; n = 1: the interval is NaN (one value says nothing about its spread)."""
    from scipy import stats
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    n = x.size
    if not 0.0 < level < 1.0:
        raise ValueError(f"mean_interval: level = {level!r}; need 0 < level < 1")
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    m = float(x.mean())
    if n == 1:
        return m, math.nan, math.nan, 1
    h = float(stats.t.ppf(0.5 + level / 2, n - 1) * x.std(ddof=1) / math.sqrt(n))
    return m, m - h, m + h, n


def headline(ds=None) -> str:
    """The estimator a sweep's tables and figures use by default: the Dataset's
    ``headline_estimator`` attribute if it has one, else the default of the sweep schema's
    ``estimator:`` (workflow/schemas/sweep.schema.yaml, the one home of that default)."""
    if ds is not None and ds.attrs.get("headline_estimator"):
        return str(ds.attrs["headline_estimator"])
    from .sweeps import _sweep_schema
    return str(_sweep_schema()["properties"]["estimator"]["default"])


def sweep_frame(ds, estimator=None):
    """One row per (point, seed) of a sweep Dataset, swept parameters as columns (pandas);
    ``estimator`` default: :func:`headline`."""
    sub = ds.sel(estimator=estimator or headline(ds))
    keep = [v for v in sub.data_vars if sub[v].dtype.kind in "fiub" and set(sub[v].dims) == set(sub["valid"].dims)]
    df = sub[keep].to_dataframe().reset_index()
    return df


def sweep_rows(ds, estimator=None) -> list:
    """Speed against microstructure: one row per parameter point, mean and 95 % interval over
    seeds of the valid runs; sorted by the swept parameters other than the cut-off, then by
    the mechanical coordination. Normalised by sqrt(E / rho) and by Eq. 3 of the bond material.
    ``estimator`` (default :func:`headline`) gives ``c_*``; the modal band mean is kept beside
    it as ``c_modal_*`` (the same numbers as ``c_*`` when the headline is modal)."""
    estimator = estimator or headline(ds)
    df = sweep_frame(ds, estimator)
    modal = sweep_frame(ds, "modal") if "modal" in ds["estimator"].values else None
    params = [c for c in ds.coords if ds[c].attrs.get("config_path")]
    rows = []
    for key, g in df.groupby(params, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        ok = g[g["valid"] == 1]
        c = ok["wave_speed"].to_numpy()
        m, lo, hi, n = mean_interval(c)
        norm = c / np.sqrt(ok["bond_modulus"].to_numpy() / ok["density"].to_numpy())
        n_m, n_lo, n_hi, _ = mean_interval(norm)
        q_m, q_lo, q_hi, _ = mean_interval(c / ok["eq3_speed_bond"].to_numpy())
        row = {p: float(v) for p, v in zip(params, key)}
        row.update({
            "n_seeds": int(len(g)), "n_valid": n,
            "bond_count": float(g["bond_count"].mean()),
            "coordination": float(g["coordination"].mean()),
            "mechanical_coordination": float(ok["mechanical_coordination"].mean()) if n else math.nan,
            "c_mean_m_s": m, "c_ci_low_m_s": lo, "c_ci_high_m_s": hi,
            "c_over_sqrt_E_rho": n_m, "c_over_sqrt_E_rho_ci_low": n_lo, "c_over_sqrt_E_rho_ci_high": n_hi,
            "c_over_c_eq3": q_m, "c_over_c_eq3_ci_low": q_lo, "c_over_c_eq3_ci_high": q_hi,
            "c_fem_m_s": mean_interval(ok["fem_speed"])[0], "misfit": mean_interval(ok["misfit"])[0],
            "why_invalid": "; ".join(sorted({str(r) for r in _reasons(ds, g)})), "estimator": estimator})
        if modal is not None:
            sel = np.ones(len(modal), bool)
            for p, v in zip(params, key):
                sel &= (modal[p] == v).to_numpy()
            mg = modal[sel]
            mm, mlo, mhi, _ = mean_interval(mg.loc[mg["valid"] == 1, "wave_speed"].to_numpy())
            row.update({"c_modal_m_s": mm, "c_modal_ci_low_m_s": mlo, "c_modal_ci_high_m_s": mhi})
        rows.append(row)
    others = [p for p in params if p != "cutoff_gap"]
    rows.sort(key=lambda r: tuple(r[p] for p in others) + (
        r["mechanical_coordination"] if math.isfinite(r["mechanical_coordination"]) else -1.0,))
    return rows


def _reasons(ds, g):
    """The invalidity reasons of a group's points (first clause only, for the table)."""
    if "invalid_reason" not in ds:
        return []
    ids = set(g.loc[g["valid"] != 1, "point_id"]) if "point_id" in g else set()
    flat = ds["invalid_reason"].values.ravel()
    pid = ds["point_id"].values.ravel()
    return [str(r).split(":")[0] for r, p in zip(flat, pid) if p in ids and str(r)]


def sweep_markdown(rows, params, radius=1e-3) -> list:
    """The sweep table for people: E in GPa, cut-off in disc radii, speeds with their interval."""
    out = []
    for r in rows:
        o = {}
        if "modulus" in r:
            o["E (GPa)"] = human(r["modulus"] / 1e9)
        if "intact_fraction" in r:
            o["intact"] = human(r["intact_fraction"])
        if "cutoff_gap" in r:
            o["cut-off (R)"] = human(r["cutoff_gap"] / radius)
        for k in params:
            if k not in ("modulus", "intact_fraction", "cutoff_gap"):
                o[k] = human(r[k])
        o["seeds valid"] = f"{r['n_valid']}/{r['n_seeds']}"
        o["z"] = human(r["coordination"])
        o["z_mech"] = human(r["mechanical_coordination"])
        ci = lambda m, lo, hi: "" if not math.isfinite(m) else (
            human(m) if not math.isfinite(lo) else f"{human(m)} [{human(lo)}, {human(hi)}]")
        o["estimator"] = r.get("estimator", "")
        o["c (m/s), 95 % interval"] = ci(r["c_mean_m_s"], r["c_ci_low_m_s"], r["c_ci_high_m_s"])
        if "c_modal_m_s" in r and r.get("estimator") != "modal":
            o["c modal band mean (m/s)"] = ci(r["c_modal_m_s"], r["c_modal_ci_low_m_s"], r["c_modal_ci_high_m_s"])
        o["c / sqrt(E/rho)"] = ci(r["c_over_sqrt_E_rho"], r["c_over_sqrt_E_rho_ci_low"],
                                  r["c_over_sqrt_E_rho_ci_high"])
        o["c / c_Eq3"] = ci(r["c_over_c_eq3"], r["c_over_c_eq3_ci_low"], r["c_over_c_eq3_ci_high"])
        o["c_FEM (m/s)"] = human(r["c_fem_m_s"])
        o["why no speed"] = r["why_invalid"]
        out.append(o)
    return out


def write_markdown(rows, path):
    """Pre-formatted rows (strings) as a Markdown table (atomic)."""
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(r.get(c, "")) for c in cols) + " |" for r in rows]
    tmp = str(path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    os.replace(tmp, path)
