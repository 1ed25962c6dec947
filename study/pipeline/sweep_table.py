"""The sweep table (results/<sweep>/sweep_table.csv/.md): speed against microstructure, one row
per parameter point of a sweep Dataset (sweep.nc), the geometric mean over the valid seeds with
its interval, and the sweep's headline estimator."""
from __future__ import annotations

import math

import numpy as np

from study.tools.tables import (INTERVALS, MIN_SEEDS, _decimals, human, interval_cell, mean_interval,
                                write_markdown, write_rows)


def headline(ds=None) -> str:
    """The estimator a sweep's tables and figures use by default: the Dataset's
    ``headline_estimator`` attribute if it has one, else the default of the sweep schema's
    ``estimator:`` (workflow/schemas/sweep.schema.yaml, the one home of that default)."""
    if ds is not None and ds.attrs.get("headline_estimator"):
        return str(ds.attrs["headline_estimator"])
    from .sweeps import _sweep_schema
    return str(_sweep_schema()["properties"]["estimator"]["default"])


ESTIMATOR_NAMES = {"line_modes": "line_modes (dominant free-surface line of the modes)",
                   "modal": "modal (band mean of the column modes)"}
INTERVAL = "log-t"     # the sweep tables' and figures' interval (INTERVALS)


def estimator_name(name) -> str:
    """An estimator's name with a few words on what it is (docs/wavespeed.md)."""
    return ESTIMATOR_NAMES.get(str(name), str(name))


def swept(ds) -> list:
    """The swept parameters of a sweep Dataset: its coordinates that carry a ``config_path``."""
    return [c for c in ds.coords if ds[c].attrs.get("config_path")]


def sweep_frame(ds, estimator=None):
    """One row per (point, seed) of a sweep Dataset, swept parameters as columns (pandas);
    ``estimator`` default: :func:`headline`. Files from before the per-point ``bond_alpha`` and
    ``disc_density`` were kept get them from ``alpha`` / ``density``."""
    sub = ds.sel(estimator=estimator or headline(ds))
    keep = [v for v in sub.data_vars if sub[v].dtype.kind in "fiub" and set(sub[v].dims) == set(sub["valid"].dims)]
    df = sub[keep].to_dataframe().reset_index()
    for new, old in (("bond_alpha", "alpha"), ("disc_density", "density")):
        if new not in df and old in df:
            df[new] = df[old]
    return df


def _stat(x, positive=True):
    """(mean, low, high, n) of one cell of a sweep table: :data:`INTERVAL`, at least
    :data:`MIN_SEEDS` values for an interval."""
    x = np.asarray(x, float)
    return mean_interval(x, method=INTERVAL if positive else "t", min_n=MIN_SEEDS)


def sweep_rows(ds, estimator=None) -> list:
    """Speed against microstructure: one row per parameter point, the geometric mean over the
    valid seeds with its 95 % log-t interval (:data:`INTERVAL`; none below :data:`MIN_SEEDS`
    values) and the number of values behind it (``*_n``); sorted by the swept parameters other
    than the cut-off, then by the mechanical coordination. Normalised by sqrt(E / rho) (E the
    bond modulus, rho the disc density) and by Eq. 3 of the bond material.
    ``estimator`` (default :func:`headline`) gives ``c_*``; the modal band mean is kept beside
    it as ``c_modal_*`` (the same numbers as ``c_*`` when the headline is modal)."""
    estimator = estimator or headline(ds)
    df = sweep_frame(ds, estimator)
    modal = sweep_frame(ds, "modal") if "modal" in ds["estimator"].values else None
    params = swept(ds)
    rows = []
    for key, g in df.groupby(params, sort=True):
        key = key if isinstance(key, tuple) else (key,)
        ok = g[g["valid"] == 1]
        c = ok["wave_speed"].to_numpy()
        m, lo, hi, n = _stat(c)
        norm = c / np.sqrt(ok["bond_modulus"].to_numpy() / ok["disc_density"].to_numpy())
        n_m, n_lo, n_hi, _ = _stat(norm)
        q_m, q_lo, q_hi, _ = _stat(c / _eq3_one_density(ok))
        d_m, d_lo, d_hi, _ = _stat(ok["C22_over_M_eq3"].to_numpy()) if "C22_over_M_eq3" in ok else (math.nan,) * 3 + (0,)
        adm = g["admissible"].to_numpy(float) if "admissible" in g else np.full(len(g), np.nan)
        share = g["cement_overlap_share"].to_numpy(float) if "cement_overlap_share" in g else adm
        row = {p: (float(v) if isinstance(v, (int, float, np.number, bool, np.bool_)) else str(v))
               for p, v in zip(params, key)}
        row.update({
            "n_seeds": int(len(g)), "n_valid": int(len(ok)),
            "bond_alpha": float(g["bond_alpha"].mean()) if "bond_alpha" in g else math.nan,
            "disc_density": float(g["disc_density"].mean()),
            "bond_count": float(g["bond_count"].mean()),
            "coordination": float(g["coordination"].mean()),
            "mechanical_coordination": float(ok["mechanical_coordination"].mean()) if len(ok) else math.nan,
            "estimator": estimator, "c_n": n,
            "c_mean_m_s": m, "c_ci_low_m_s": lo, "c_ci_high_m_s": hi,
            "c_over_sqrt_E_rho": n_m, "c_over_sqrt_E_rho_ci_low": n_lo, "c_over_sqrt_E_rho_ci_high": n_hi,
            "c_over_c_eq3": q_m, "c_over_c_eq3_ci_low": q_lo, "c_over_c_eq3_ci_high": q_hi,
            "C22_over_M_eq3": d_m, "C22_over_M_eq3_ci_low": d_lo, "C22_over_M_eq3_ci_high": d_hi,
            # a point is admissible only if every seed's network is (alpha <= its alpha_max)
            "admissible": (bool(np.all(adm[np.isfinite(adm)] > 0)) if np.isfinite(adm).any() else math.nan),
            "cement_overlap_share_max": float(np.nanmax(share)) if np.isfinite(share).any() else math.nan,
            "c_fem_m_s": _stat(ok["fem_speed"])[0],
            "misfit_median": float(np.nanmedian(ok["misfit"])) if np.isfinite(ok["misfit"]).any() else math.nan,
            "why_invalid": "; ".join(sorted({str(r) for r in _reasons(ds, g)}))})
        if modal is not None:
            sel = np.ones(len(modal), bool)
            for p, v in zip(params, key):
                sel &= (modal[p] == v).to_numpy()
            mg = modal[sel]
            mm, mlo, mhi, mn = _stat(mg.loc[mg["valid"] == 1, "wave_speed"].to_numpy())
            row.update({"c_modal_n": mn, "c_modal_m_s": mm, "c_modal_ci_low_m_s": mlo, "c_modal_ci_high_m_s": mhi})
        rows.append(row)
    others = [p for p in params if p != "cutoff_gap"]
    rows.sort(key=lambda r: tuple(r[p] for p in others) + (
        r["mechanical_coordination"] if math.isfinite(r["mechanical_coordination"]) else -1.0,))
    return rows


def _eq3_one_density(ok):
    """Eq. 3 at the density of the DEM speed, per seed: ``eq3_speed_bulk`` (study.pipeline.point: the
    bulk density of the column, nu = bonds.poisson); files without it: NaN (their only Eq. 3
    column, ``eq3_speed_bond``, is the paper's own comparison at 2400 kg/m3, a different density)."""
    if "eq3_speed_bulk" in ok:
        return ok["eq3_speed_bulk"].to_numpy(float)
    return np.full(len(ok), np.nan)


def _reasons(ds, g):
    """The invalidity reasons of a group's points (first clause only, for the table)."""
    if "invalid_reason" not in ds:
        return []
    ids = set(g.loc[g["valid"] != 1, "point_id"]) if "point_id" in g else set()
    flat = ds["invalid_reason"].values.ravel()
    pid = ds["point_id"].values.ravel()
    return [str(r).split(":")[0] for r, p in zip(flat, pid) if p in ids and str(r)]


def _fixed(v, d):
    return "" if not math.isfinite(v) else f"{v:.{d}f}"


def sweep_markdown(rows, params, radius=1e-3) -> list:
    """The sweep table for people: E in GPa, cut-off in disc radii, speeds with their interval
    and seed count (:func:`interval_cell`); coordinations to two decimals, speeds to three
    significant digits."""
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
        if "alpha" not in params:           # a swept alpha is its own column (the swept value wins)
            o["alpha"] = human(r["bond_alpha"])
        if "density" not in params:
            o["rho (kg/m3)"] = human(r["disc_density"])
        o["runs valid"] = f"{r['n_valid']}/{r['n_seeds']}"
        o["z"] = _fixed(r["coordination"], 2)
        o["z_mech"] = _fixed(r["mechanical_coordination"], 2)
        o["c (m/s)"] = interval_cell(r["c_mean_m_s"], r["c_ci_low_m_s"], r["c_ci_high_m_s"], r["c_n"])
        if "c_modal_m_s" in r and r.get("estimator") != "modal":
            o["c modal band mean (m/s)"] = interval_cell(r["c_modal_m_s"], r["c_modal_ci_low_m_s"],
                                                         r["c_modal_ci_high_m_s"], r["c_modal_n"])
        o["c / sqrt(E/rho)"] = interval_cell(r["c_over_sqrt_E_rho"], r["c_over_sqrt_E_rho_ci_low"],
                                             r["c_over_sqrt_E_rho_ci_high"], r["c_n"])
        o["c / c_Eq3"] = interval_cell(r["c_over_c_eq3"], r["c_over_c_eq3_ci_low"], r["c_over_c_eq3_ci_high"], r["c_n"])
        if "C22_over_M_eq3" in r:
            o["C22 / M_Eq3"] = interval_cell(r["C22_over_M_eq3"], r["C22_over_M_eq3_ci_low"],
                                             r["C22_over_M_eq3_ci_high"], r["c_n"])
        if "admissible" in r:
            a = r["admissible"]
            o["admissible"] = ("" if not isinstance(a, bool) else "yes" if a else
                               f"NO: alpha > alpha_max ({human(100 * r['cement_overlap_share_max'])} % pairs overlap)")
        o["c_FEM (m/s)"] = "" if not math.isfinite(r["c_fem_m_s"]) else f"{r['c_fem_m_s']:.{_decimals(r['c_fem_m_s'])}f}"
        o["DEM-FEM misfit"] = _fixed(r["misfit_median"], 2)
        o["why no speed"] = r["why_invalid"]
        out.append(o)
    return out


_Z = "mean coordination 2 B / N over every disc (all seeds of the point)"
_ZM = ("mechanical coordination: bonds per disc on the load-bearing backbone (the spanning "
       "cluster without dead ends), mean over the valid seeds")
_RHO = ("rho is the disc density material.density of the point (the calibrated or fixed value, "
        "column rho / disc_density), not the bond material's 2400 kg/m3 nor rho_eff")

_EQ3_ONE_RHO = ("c / c_Eq3 at one density: Eq. 3 of the bond material (E = bonds.modulus, nu = bonds.poisson) "
                "at the column's bulk density (particle mass / sample area = disc density x area fraction, "
                "the density of the DEM speed sqrt(C22 / rho)), so both sides use the same rho")
_C22_M_EQ3 = ("density-free C22 / M_Eq3: the column's quasi-static modulus C22 over "
              "M_Eq3 = E (1 - nu) / ((1 + nu)(1 - 2 nu)) of the bond material")
_ADM = ("whether alpha <= alpha_max (dem.cement) of every seed's bond network; NO: cement of "
        "neighbouring bonds overlaps (share of adjacent bond pairs, largest over the seeds)")


def sweep_title(ds, estimator=None) -> str:
    name = str(ds.attrs.get("title", "sweep")).replace("bondwave sweep ", "")
    return (f"Sweep {name}: wave speed per point, estimator {estimator_name(estimator or headline(ds))}; "
            f"geometric mean over the valid seeds with its 95 % interval")


def sweep_notes(ds) -> list:
    """The table's notes: the interval, the seed rule, and the alpha/rho warning if any."""
    notes = [f"Interval: {INTERVALS[INTERVAL]}; a mean of fewer than {MIN_SEEDS} seeds has no interval "
             "(too few to estimate a spread). (n k): k seeds behind the cell.",
             "Empty cells: no valid seed (the network is not rigid; see why no speed), or the estimator "
             "found no speed on any valid seed."]
    if "admissible" in ds:
        a = np.asarray(ds["admissible"].values, float).ravel()
        a = a[np.isfinite(a)]
        bad = int((a == 0).sum())
        if bad:
            notes.append(f"WARNING inadmissible: on {bad} of {a.size} runs alpha exceeds alpha_max of the bond "
                         "network (neighbouring bonds share cement); those points are marked in the admissible column.")
    w = ds.attrs.get("alpha_rho_warning", "")
    if w:
        notes.append(f"WARNING AlphaRhoMismatch: {w}")
    return notes


def sweep_legend(ds, estimator=None, markdown=False) -> dict:
    """{column: meaning} of the sweep table (CSV columns, or the Markdown columns)."""
    est = estimator_name(estimator or headline(ds))
    params = swept(ds)
    if markdown:
        leg = {"E (GPa)": "bond Young's modulus bonds.modulus", "intact": "intact bond fraction bonds.intact_fraction",
               "cut-off (R)": "bond cut-off gap bonds.cutoff_gap in disc radii"}
        for p in params:
            if p not in ("modulus", "intact_fraction", "cutoff_gap"):
                leg[p] = f"{ds[p].attrs.get('long_name', p)} ({ds[p].attrs['config_path']}, {ds[p].attrs.get('units', '1')})"
        leg.setdefault("alpha", "bond half-width alpha of the point (bonds.alpha)")
        leg.setdefault("rho (kg/m3)", "disc density of the point (material.density)")
        leg.update({
            "runs valid": "seeds whose bond network is rigid / seeds run",
            "z": _Z, "z_mech": _ZM,
            "c (m/s)": f"DEM wave speed, estimator {est}, paper's length convention",
            "c modal band mean (m/s)": "the modal band mean beside the headline",
            "c / sqrt(E/rho)": f"c over sqrt(E / rho), E the bond modulus; {_RHO}",
            "c / c_Eq3": _EQ3_ONE_RHO,
            "C22 / M_Eq3": _C22_M_EQ3,
            "admissible": _ADM,
            "c_FEM (m/s)": "resonance speed of the homogenised FEM twin (acoustic length), geometric mean",
            "DEM-FEM misfit": "median over the valid seeds of the normalised RMS misfit of the region histories",
            "why no speed": "first clause of the invalidity reason of the point's invalid seeds"})
        if estimator == "modal":
            leg.pop("c modal band mean (m/s)")
        return leg
    leg = {p: f"{ds[p].attrs.get('long_name', p)} ({ds[p].attrs['config_path']}, {ds[p].attrs.get('units', '1')})"
           for p in params}
    leg.update({
        "n_seeds": "seeds run", "n_valid": "seeds whose bond network is rigid",
        "bond_alpha": "bond half-width alpha (1)", "disc_density": "disc density material.density (kg m-3)",
        "bond_count": "bonds, mean over seeds", "coordination": "z: " + _Z, "mechanical_coordination": "z_mech: " + _ZM,
        "estimator": f"headline wave-speed estimator: {est}", "c_n": "seeds with a speed behind c_*",
        "c_mean_m_s": "geometric mean of the DEM speed over the valid seeds (m s-1)",
        "c_ci_low_m_s": "low end of its 95 % log-t interval (empty below 3 seeds)",
        "c_ci_high_m_s": "high end of its 95 % log-t interval",
        "c_over_sqrt_E_rho": f"c / sqrt(E / rho) and interval (_ci_low, _ci_high); {_RHO}",
        "c_over_c_eq3": _EQ3_ONE_RHO + "; geometric mean and interval (_ci_low, _ci_high)",
        "C22_over_M_eq3": _C22_M_EQ3 + "; geometric mean and interval over the valid seeds",
        "admissible": _ADM, "cement_overlap_share_max": "largest share over the seeds of adjacent bond pairs "
                                                         "whose cement overlaps at the point's alpha (1)",
        "c_fem_m_s": "FEM twin resonance speed, geometric mean (m s-1)",
        "misfit_median": "DEM-FEM normalised RMS misfit, median over the valid seeds (1)",
        "why_invalid": "invalidity reasons of the invalid seeds",
        "c_modal_n": "the modal band mean: seeds, geometric mean and interval as c_*"})
    return leg


def write_sweep_table(ds, csv_path, md_path, estimator=None, radius=1e-3):
    """The sweep table: CSV in SI with ``#`` comment lines (title, column legend, notes) and the
    Markdown for people with the same title, legend and notes."""
    estimator = estimator or headline(ds)
    rows = sweep_rows(ds, estimator)
    title, notes = sweep_title(ds, estimator), sweep_notes(ds)
    write_rows(rows, csv_path, None, title=title, legend=sweep_legend(ds, estimator), notes=notes)
    write_markdown(sweep_markdown(rows, swept(ds), radius), md_path, title,
                   sweep_legend(ds, estimator, markdown=True), notes)
    return rows
