"""Every table the workflow writes describes itself (issue 28): a title, a legend entry for
every column in the CSV's ``#`` comment lines and in the Markdown, and ``read_rows`` gives the
rows back. Synthetic rows; the column sets come from the study functions where that is cheap."""
import math
import re

import numpy as np
import pandas as pd
import pytest

from study.paper import column_check as cc
from study.tools import compare
from study.paper import cycle_convention, emt, material, predictions
from study.paper.size import dataset as size_dataset
from study.paper.legends import TABLES, describe
from study.tools.tables import read_rows, write_rows


def _cycle_rows():
    return [{"reading": r, "seed": s, "alpha": 0.414, "density_kg_m3": 27400.0, "speed_4Lf_m_s": 1500.0,
             "pulse_s": 1.1e-5 + 1e-7 * s, "fig5c_faster_share": 0.6, "fig8_first_extremum_s": 2.6e-5 + 1e-7 * s}
            for r in ("2L/c", "4L/c") for s in (0, 1, 2)]


def _emt_rows():
    return [{"cutoff_R": c, "intact_fraction": 1.0, "seed": s, "wraps": True, "z": 3.0 + c + 0.01 * s,
             "z_cluster": 3.1 + c, "z_mech": 3.2 + c + 0.02 * s, "C22": 1e9 * (1 + c + 0.1 * s),
             "C22_affine": 2e9, "G": 4e8 * (1 + c), "G_affine": 8e8, "ratio_C22": 0.5 + c, "ratio_G": 0.5,
             "c_P": 1500.0 + 10 * s, "c_P_affine": 2000.0} for c in (0.25, 0.5) for s in (0, 1, 2)]


def _rows(name):
    """Synthetic rows of table ``name`` with its real columns."""
    if name == "predictions":
        return [predictions._row("Fig. 8 speed, validation seeds", "yes", "held out", 1450.0, 1400.0, 1500.0,
                                 "1440 +- 10 %", True, "m/s"),
                predictions._row("crack sensitivity c12/c11", "no", "fitted", 0.8, math.nan, math.nan, "0.8", False)]
    if name == "cycle_convention":
        return _cycle_rows()
    if name == "cycle_convention_summary":
        return cycle_convention.summary(_cycle_rows())
    if name == "sensitivity":
        return [{"choice": "time step", "value": v, "unit": "1", "quantity": "c(Fig. 8)", "mean": 1440.0 + v,
                 "std": 5.0, "n": 3, "quantity_unit": "m/s"} for v in (0.1, 0.2)]
    if name == "alpha_scan":
        return [{"alpha": a, "ratio_12_11": 0.8 - 0.1 * a, "fig8_speed_rho2400": 5000.0 * a} for a in (0.3, 0.4)]
    if name == "effective_medium":
        return emt.summary(_emt_rows(), 1e10)
    if name == "effective_medium_fit":
        return [{"intact_fraction": 1.0, "modulus": "C22/E", "coordination": "z_mech",
                 **emt.bootstrap_fit([(np.array([3.0, 4.0]), np.array([0.1, 0.3 + 0.01 * s])) for s in range(3)],
                                     n_boot=50)}]
    if name == "size_convergence":
        return [{"figure": 8, "length_m": 0.016, "width_m": 0.047, "n_seeds": 3, "estimator": "modal",
                 "mean_m_s": 1440.0, "ci_low_m_s": 1400.0, "ci_high_m_s": 1480.0}]
    if name == "comparison":
        return [{c: (8 if c == "figure" else 1.5 + k) for k, c in enumerate(compare.COLUMNS)}]
    if name == "fem_convergence":
        return [{"h_m": 1e-3, "phase_speed_error": 1e-2, "observed_order": math.nan},
                {"h_m": 5e-4, "phase_speed_error": 2.5e-3, "observed_order": 2.0}]
    raise KeyError(name)


COLUMNS = {"size_convergence": size_dataset.CSV_COLUMNS, "comparison": compare.COLUMNS}


@pytest.mark.parametrize("name", sorted(TABLES))
def test_every_table_has_a_title_a_legend_of_every_column_and_reads_back(name, tmp_path):
    rows = _rows(name)
    columns = list(COLUMNS.get(name, rows[0]))
    desc = describe(name, columns)
    assert set(desc["legend"]) == set(columns), set(columns) - set(desc["legend"])
    csv, md = tmp_path / "t.csv", tmp_path / "t.md"
    write_rows(rows, csv, md, columns, **desc)
    lines = csv.read_text().splitlines()
    assert lines[0] == "# " + desc["title"]
    comments = [l for l in lines if l.startswith("#")]
    for c in columns:
        assert any(l.startswith(f"# {c}: ") for l in comments), c
    text = md.read_text()
    assert text.startswith(f"**{desc['title']}**")
    for c in columns:
        assert f"- `{c}`: " in text, c
    # the rows come back, through read_rows and pandas, as the CSV's plain numbers
    back = read_rows(csv)
    plain = lambda v: ("" if isinstance(v, float) and math.isnan(v) else
                       f"{v:.6g}" if isinstance(v, (float, np.floating)) else str(v))
    assert back == [{c: plain(r[c]) for c in columns} for r in rows]
    assert len(pd.read_csv(csv, comment="#")) == len(rows)


def _covered(legend, columns):
    """Columns named by a legend whose keys may group several ("a, b", "a / b")."""
    names = {n for k in legend for n in re.split(r"\s*[,/]\s*", k)}
    return [c for c in columns if c not in names]


@pytest.mark.parametrize("columns,legend,title", [
    (material.SPEED_COLUMNS, material.SPEED_LEGEND, "Material speed of the paper's microstructures"),
    (cc.CHECK_COLUMNS, cc.CHECK_LEGEND, "Static column check of the material speed")])
def test_material_tables_carry_the_header_and_keep_full_precision(columns, legend, title, tmp_path):
    assert _covered(legend, columns) == []
    row = {c: (1 / 3 if i % 2 else i) for i, c in enumerate(columns)}
    path = tmp_path / "m.csv"
    material.write_csv([row], columns, path, title, legend, ["alpha = 0.4140, disc density rho = 27400 kg/m3"])
    lines = path.read_text().splitlines()
    assert lines[0] == "# " + title and "disc density rho" in path.read_text()
    comments = [l for l in lines if l.startswith("#")]
    assert len(comments) == 1 + len(legend) + 1
    back = read_rows(path)
    assert back == [{c: str(row[c]) for c in columns}]          # values as written before: full precision


def test_predictions_reads_the_cycle_table_back_through_its_header(tmp_path):
    """workflow/scripts/predictions.py reads cycle_convention.csv with read_rows: the '#' title
    must not become the header, and the summary of the rows read back is the summary written."""
    rows = _cycle_rows()
    path = tmp_path / "cycle_convention.csv"
    write_rows(rows, path, None, **describe("cycle_convention", rows[0]))
    back = [{k: (v if k == "reading" else float(v) if v else float("nan")) for k, v in r.items()}
            for r in read_rows(path)]                            # as predictions.py does
    got, want = cycle_convention.summary(back), cycle_convention.summary(rows)
    assert [g["reading"] for g in got] == ["2L/c", "4L/c"]
    for g, w in zip(got, want):
        for k, v in w.items():
            assert g[k] == (v if isinstance(v, (str, bool)) else pytest.approx(v, rel=1e-5, nan_ok=True)), k


@pytest.mark.parametrize("name", sorted(TABLES))
def test_docs_numbers_reads_every_table_by_column_past_its_header(name, tmp_path):
    """tools/docs_numbers.py reads every results CSV through Results.table: columns by name,
    the '#' title and legend skipped."""
    from tools import docs_numbers as dn
    rows = _rows(name)
    columns = list(COLUMNS.get(name, rows[0]))
    write_rows(rows, tmp_path / "t.csv", None, columns, **describe(name, columns))
    t = dn.Results(tmp_path, tmp_path).table("t.csv")
    assert t.columns == columns and len(t.rows) == len(rows)
    t.need(*columns)
