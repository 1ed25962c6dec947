"""Trent's (1989) experiments: the paper's table of facts, its figure configs and the
acceptance checks of the paper study.

``config/paper_results.csv`` holds what the paper reports (speeds, bond counts, notes);
``config/paper/figNN.yaml`` the run settings. E, the cut-off and the intact fraction appear in
both; ``tests/test_study_paper.py`` checks that they agree. The study's checks against these
facts are in ``study.paper.predictions``.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

PAPER_CSV = Path(__file__).resolve().parents[2] / "config" / "paper_results.csv"
PAPER_CONFIGS = PAPER_CSV.parent / "paper"
RHO_EQ3 = 2400.0           # kg/m^3, the paper's Eq. 3 density
NU_EQ3 = 0.18
CALIBRATIONS = ("admissible", "one_parameter", "two_parameter")   # study.paper.calibration; the first is the headline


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
