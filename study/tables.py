"""Tables as CSV and Markdown (written atomically), with numbers formatted for people."""
from __future__ import annotations

import csv
import math
import os

import numpy as np


def human(v) -> str:
    """A number as a person writes it: 1460, 0.987, 2.5e-4 -> '0.00025', 27 400 -> '27400'; NaN -> ''."""
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if not isinstance(v, (float, np.floating)):
        return str(v)
    if not math.isfinite(v):
        return ""
    a = abs(v)
    if a == 0:
        return "0"
    if a >= 100:
        return f"{v:.0f}"
    if a >= 1e-4:
        digits = max(0, 3 - int(math.floor(math.log10(a))) - 1)
        return f"{v:.{digits}f}"
    return f"{v:.3g}"


def write_rows(rows, csv_path, md_path, columns=None, fmt=None):
    """Any list of flat dicts as CSV and Markdown (atomic). CSV keeps 6 significant digits;
    Markdown uses ``fmt`` (default :func:`human`)."""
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
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(fmt(r.get(k, math.nan)) for k in columns) + " |" for r in rows]
    tmp = str(md_path) + ".tmp"
    with open(tmp, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    os.replace(tmp, md_path)


TABLE_COLUMNS = ("figure", "calibration", "estimator", "paper_m_s", "mean_m_s", "std_m_s",
                 "n_seeds", "rel_error", "bond_count", "coordination", "detached",
                 "eq3_bond_m_s", "eq3_over_mean", "alpha", "density_kg_m3")


def table_rows(ds) -> list:
    """One row per figure x calibration x estimator, as in wave_speeds.csv."""
    rows = []
    for c in ds["calibration"].values:
        for f in ds["figure"].values:
            for e in ds["estimator"].values:
                v = ds["wave_speed"].sel(calibration=c, figure=f, estimator=e).values
                ok = v[np.isfinite(v)]
                sub = ds.sel(calibration=c, figure=f)
                mean = float(ok.mean()) if ok.size else math.nan
                paper = float(sub["paper_speed"])
                eq3 = float(sub["eq3_speed"])
                rows.append({
                    "figure": int(f), "calibration": str(c), "estimator": str(e),
                    "paper_m_s": paper, "mean_m_s": mean,
                    "std_m_s": float(ok.std(ddof=1)) if ok.size > 1 else math.nan,
                    "n_seeds": int(ok.size),
                    "rel_error": mean / paper - 1 if np.isfinite(paper) else math.nan,
                    "bond_count": float(sub["bond_count"].mean()),
                    "coordination": float(sub["coordination"].mean()),
                    "detached": float(sub["detached"].mean()),
                    "eq3_bond_m_s": eq3, "eq3_over_mean": eq3 / mean if mean else math.nan,
                    "alpha": float(sub["alpha"].mean()), "density_kg_m3": float(sub["density"].mean())})
    return rows


def write_table(rows, csv_path, md_path):
    """wave_speeds.csv and its Markdown twin; written to temporary files and renamed."""
    write_rows(rows, csv_path, md_path, TABLE_COLUMNS)
