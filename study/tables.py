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


def _comment_lines(title=None, legend=None, notes=()) -> list:
    """The self-description of a table: its title, one line per column, then notes."""
    out = [title] if title else []
    out += [f"{k}: {v}" for k, v in (legend or {}).items()]
    out += [n for n in notes if n]
    return out


def write_rows(rows, csv_path, md_path=None, columns=None, fmt=None, title=None, legend=None, notes=()):
    """Any list of flat dicts as CSV and (unless ``md_path`` is None) Markdown, atomically.
    CSV keeps 6 significant digits; Markdown uses ``fmt`` (default :func:`human`; a dict
    {column: formatter} sets some columns, the others use :func:`human`). ``title``, ``legend``
    ({column: meaning}) and ``notes`` describe the table: ``# `` comment lines at the top of the
    CSV (read it with :func:`read_rows`, or pandas ``read_csv(path, comment="#")``), and a
    heading and a list under the Markdown table."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    plain = lambda v: ("" if isinstance(v, float) and math.isnan(v) else
                       f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v))
    tmp = str(csv_path) + ".tmp"
    with open(tmp, "w", newline="") as fh:
        for line in _comment_lines(title, legend, notes):
            fh.write("# " + " ".join(str(line).split()) + "\n")
        w = csv.DictWriter(fh, columns)
        w.writeheader()
        for r in rows:
            w.writerow({k: plain(r.get(k, math.nan)) for k in columns})
    os.replace(tmp, csv_path)
    if md_path is None:
        return
    tmp = str(md_path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(markdown(rows, columns, fmt, title, legend, notes))
    os.replace(tmp, md_path)


def read_rows(path) -> list:
    """The rows of a CSV written by :func:`write_rows` (dicts of strings), skipping its ``#``
    comment lines."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def _describe_md(title=None, legend=None, notes=()):
    head = f"**{title}**\n\n" if title else ""
    tail = "".join(f"- `{k}`: {v}\n" for k, v in (legend or {}).items())
    tail += "".join(f"- {n}\n" for n in notes if n)
    return head, ("\n" + tail if tail else "")


def markdown(rows, columns=None, fmt=None, title=None, legend=None, notes=()) -> str:
    """Flat dicts as a Markdown table; ``fmt``, ``title``, ``legend``, ``notes`` as in
    :func:`write_rows`."""
    columns = list(columns or rows[0])
    fmt = fmt or human
    cell = lambda k, v: (fmt[k] if isinstance(fmt, dict) and k in fmt else
                         human if isinstance(fmt, dict) else fmt)(v)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(k, r.get(k, math.nan)) for k in columns) + " |" for r in rows]
    head, tail = _describe_md(title, legend, notes)
    return head + "\n".join(lines) + "\n" + tail


TABLE_COLUMNS = ("figure", "route", "estimator", "role", "paper_m_s", "mean_m_s", "ci_low_m_s",
                 "ci_high_m_s", "std_m_s", "n_seeds", "rel_error", "alpha", "alpha_ci_low", "alpha_ci_high",
                 "density_kg_m3", "density_ci_low", "density_ci_high", "bond_count", "coordination",
                 "detached", "eq3_bond_m_s", "eq3_over_paper")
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
                        "eq3_bond_m_s": eq3, "eq3_over_paper": eq3 / paper if paper else math.nan})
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
                  "(study.validation.bootstrap), so the interval holds the fitted parameters' uncertainty",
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


# --- sweeps ---------------------------------------------------------------------------
MIN_SEEDS = 3          # fewer finite values than this: a mean, no interval (too few to say)
INTERVALS = {
    "t": "Student-t 95 % interval of the arithmetic mean over seeds",
    "log-t": ("95 % interval of the geometric mean over seeds: Student t on the logarithms, "
              "back-transformed (positive for a positive quantity)"),
}


def mean_interval(x, level=0.95, method="t", min_n=2):
    """(mean, low, high, n) of the finite values of ``x``; the one home of the seed intervals.

    ``method="t"``: the arithmetic mean with its Student-t interval. ``method="log-t"`` (for a
    positive quantity: a speed, a modulus, a ratio of two): the geometric mean, and the Student-t
    interval of the mean of the logarithms taken back by exp, so the interval stays above zero
    and is asymmetric as the spread of a positive quantity is; a value <= 0 is an error.
    n = 0: all NaN; n < ``min_n`` (at least 2): the mean with a NaN interval (too few values to
    say anything about their spread; :data:`MIN_SEEDS` for the sweep tables)."""
    from scipy import stats
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    n = x.size
    if not 0.0 < level < 1.0:
        raise ValueError(f"mean_interval: level = {level!r}; need 0 < level < 1")
    if method not in INTERVALS:
        raise ValueError(f"mean_interval: method = {method!r}; one of {sorted(INTERVALS)}")
    if method == "log-t" and (x <= 0).any():
        raise ValueError(f"mean_interval: method 'log-t' needs positive values, got {x[x <= 0][:3]}")
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    y = np.log(x) if method == "log-t" else x
    m = float(y.mean())
    back = math.exp if method == "log-t" else float
    if n < max(2, int(min_n)):
        return back(m), math.nan, math.nan, n
    h = float(stats.t.ppf(0.5 + level / 2, n - 1) * y.std(ddof=1) / math.sqrt(n))
    return back(m), back(m - h), back(m + h), n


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
    """Eq. 3 at the density of the DEM speed, per seed: ``eq3_speed_bulk`` (study.point: the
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


def _decimals(v, sig=3) -> int:
    """Decimals that give ``v`` ``sig`` significant digits (none at 10^sig and above)."""
    a = abs(v)
    if not math.isfinite(a) or a == 0:
        return 0
    return max(0, sig - 1 - int(math.floor(math.log10(a))))


def interval_cell(m, lo, hi, n, sig=3) -> str:
    """A mean, its interval and its count as one Markdown cell, all to the decimals of the mean
    (three significant digits): ``1542 [1489, 1600] (n 5)``; below :data:`MIN_SEEDS` values
    ``1542 (n 2: too few for an interval)``; no value: empty."""
    if not n or not math.isfinite(m):
        return ""
    d = _decimals(m, sig)
    f = lambda v: f"{v:.{d}f}"
    if n < MIN_SEEDS or not (math.isfinite(lo) and math.isfinite(hi)):
        return f"{f(m)} (n {n}: too few for an interval)"
    return f"{f(m)} [{f(lo)}, {f(hi)}] (n {n})"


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


def write_markdown(rows, path, title=None, legend=None, notes=()):
    """Pre-formatted rows (strings) as a Markdown table (atomic), with an optional title, a
    legend of the columns present and notes."""
    cols = list(rows[0])
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(r.get(c, "")) for c in cols) + " |" for r in rows]
    head, tail = _describe_md(title, {k: v for k, v in (legend or {}).items() if k in cols}, notes)
    tmp = str(path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write(head + "\n".join(lines) + "\n" + tail)
    os.replace(tmp, path)
