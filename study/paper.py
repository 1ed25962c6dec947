"""Trent's (1989) experiments: the paper's table of facts, its figure configs and the
acceptance checks of the paper study.

``config/paper_results.csv`` holds what the paper reports (speeds, bond counts, notes);
``config/paper/figNN.yaml`` the run settings. E, the cut-off and the intact fraction appear in
both; ``tests/test_study_paper.py`` checks that they agree.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

PAPER_CSV = Path(__file__).resolve().parent.parent / "config" / "paper_results.csv"
PAPER_CONFIGS = PAPER_CSV.parent / "paper"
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


def figure_config(fig: int, folder=PAPER_CONFIGS) -> dict:
    """The raw (unresolved) run config of a paper figure, config/paper/figNN.yaml."""
    from dem.config import load_raw
    return load_raw(Path(folder) / f"fig{int(fig):02d}.yaml")


def targets(ds, estimator="modal", calibration="two_parameter") -> list:
    """The study's acceptance checks as (name, value, goal, passed) rows."""
    sub = ds.sel(calibration=calibration, estimator=estimator)
    figs = [int(f) for f in ds["figure"].values]
    mean = {f: float(np.nanmean(sub["wave_speed"].sel(figure=f))) for f in figs}
    paper = {f: float(sub["paper_speed"].sel(figure=f)) for f in figs}
    rows = []
    for f, tol, kind in ((8, 0.03, "calibrated"), (12, 0.03, "calibrated"),
                         (10, 0.10, "predicted"), (11, 0.10, "predicted")):
        if f in figs:
            err = mean[f] / paper[f] - 1
            rows.append((f"Fig. {f} ({kind}) vs paper", f"{mean[f]:.0f} m/s ({100 * err:+.1f} %)",
                         f"within ±{100 * tol:.0f} % of {paper[f]:.0f}", abs(err) <= tol))
    if 8 in figs and 10 in figs:
        r = sub["wave_speed"].sel(figure=8) / sub["wave_speed"].sel(figure=10)
        rm = float(np.nanmean(r))
        rows.append(("c(20 GPa) / c(10 GPa), Figs. 8/10", f"{rm:.4f} (paper 1.39)",
                     "sqrt(2) = 1.4142 within 1 %", abs(rm / math.sqrt(2) - 1) <= 0.01))
    if 10 in figs and 11 in figs:
        d = (sub["wave_speed"].sel(figure=11) - sub["wave_speed"].sel(figure=10)).values
        rows.append(("more bonds -> faster (Fig. 11 > Fig. 10), every seed",
                     f"{int(np.sum(d > 0))}/{d.size} seeds", "all seeds", bool(np.all(d > 0))))
    if 11 in figs and 12 in figs:
        d = (sub["wave_speed"].sel(figure=12) - sub["wave_speed"].sel(figure=11)).values
        rows.append(("more damage -> slower (Fig. 12 < Fig. 11), every seed",
                     f"{int(np.sum(d < 0))}/{d.size} seeds", "all seeds", bool(np.all(d < 0))))
    return rows


def targets_markdown(rows) -> str:
    lines = ["| check | ours | goal | met |", "|---|---|---|---|"]
    lines += [f"| {n} | {v} | {g} | {'yes' if ok else '**no**'} |" for n, v, g, ok in rows]
    return "\n".join(lines)
