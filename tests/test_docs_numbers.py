"""tools.docs_numbers: the marked result numbers of the pages are regenerated from results/, a
stale page fails the check with a diff, and a missing file, column, key or marker is an error
that names it. Synthetic results folders keep this fast; the real one is checked in CI after
`make run` (tools/docs_check.sh)."""
import csv
import json
import re
from pathlib import Path

import pytest

from tools import docs_numbers as dn

ROOT = Path(__file__).resolve().parent.parent


def _csv(path, rows):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        fh.write("# a title\n# a column legend, as study.tools.tables may write one\n")
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def make_results(root: Path, alpha=0.4144, rho=18600.0, drop_column=None):
    """A results folder with the calibration, the wave-speed table, the checks and the cycle study."""
    cal = {"estimator": "line_modes", "calibration_seeds": list(range(10)), "targets": {"fig8_m_s": 1460.0, "ratio_12_11": 1150 / 1440},
           "admissibility": {"spread": {"R/4 (fig08)": {"min": 0.45, "max": 0.461, "mean": 0.455},
                                        "R/2 (fig11)": {"min": 0.414, "max": 0.431, "mean": 0.423}}},
           "admissible": {"alpha": alpha, "density": rho, "fitted": ["density"], "admissible": True,
                          "overlap_fraction": {"fig08": 0.0, "fig11": 0.0}},
           "one_parameter": {"alpha": 0.0509, "density": 2400.0, "fitted": ["alpha"], "admissible": True,
                             "overlap_fraction": {"fig08": 0.0, "fig11": 0.0}},
           "two_parameter": {"alpha": 0.965, "density": 28657.0, "fitted": ["alpha", "density"],
                             "admissible": False, "overlap_fraction": {"fig08": 0.84, "fig11": 0.89}}}
    (root / "paper").mkdir(parents=True)
    (root / "paper" / "calibration.json").write_text(json.dumps(cal))
    rows = []
    for route, a, r in (("admissible", alpha, rho), ("one_parameter", 0.0509, 2400.0),
                        ("two_parameter", 0.965, 28657.0)):
        for f, paper in ((8, 1460.0), (10, 1050.0), (11, 1440.0), (12, 1150.0)):
            for est, k in (("line_modes", 1.0), ("modal", 1.05)):
                for role in ("calibration", "validation"):
                    m = paper * k * (1.01 if role == "validation" else 1.0)
                    rows.append({"figure": f, "route": route, "estimator": est, "role": role,
                                 "paper_m_s": paper, "mean_m_s": m, "ci_low_m_s": 0.9 * m,
                                 "ci_high_m_s": 1.1 * m, "rel_error": m / paper - 1, "alpha": a,
                                 "alpha_ci_low": "" if route == "admissible" else 0.9 * a,
                                 "alpha_ci_high": "" if route == "admissible" else 1.1 * a,
                                 "density_kg_m3": r, "density_ci_low": 0.8 * r, "density_ci_high": 1.2 * r})
    if drop_column:
        for row in rows:
            del row[drop_column]
    _csv(root / "paper" / "wave_speeds.csv", rows)
    _csv(root / "paper" / "predictions.csv", [
        {"check": "Fig. 11 speed, validation seeds", "could_fail": "yes", "independent": True, "why": "",
         "value": 1403.0, "ci_low": 1255.0, "ci_high": 1591.0, "unit": "m/s", "target": "1440 ± 10 %", "passed": True},
        {"check": "crack sensitivity c12/c11, validation seeds", "could_fail": "yes", "independent": True,
         "why": "", "value": 0.884, "ci_low": 0.862, "ci_high": 0.895, "unit": "", "target": "0.7986 ± 3 %",
         "passed": False}])
    cycle = []
    for reading, density, pulse, extremum in (("2L/c", 18600.0, 23.0, 34.5), ("4L/c", 4650.0, 10.5, 16.4)):
        for seed, dp in ((0, -0.5), (1, 0.5)):
            cycle.append({"reading": reading, "seed": seed, "density_kg_m3": density,
                          "pulse_s": (pulse + dp) * 1e-6, "fig5c_faster_share": 0.85,
                          "fig8_first_extremum_s": (extremum + 2 * dp) * 1e-6})
    _csv(root / "paper" / "cycle_convention.csv", cycle)
    return root


PAGE = """# A page

α = <!-- results:alpha.admissible -->0.999<!-- /results --> and ρ =
<!-- results:rho.admissible -->1<!-- /results --> kg/m³; 4L/c: ρ <!-- results:cycle.4Lc.density -->4 820<!-- /results -->.

<!-- results:calibration_routes -->
stale
<!-- /results -->

Text after.
"""


def test_values_and_blocks_are_filled_from_the_results(tmp_path):
    R = dn.Results(make_results(tmp_path / "results"))
    out = dn.fill(PAGE, R)
    assert "<!-- results:alpha.admissible -->0.414<!-- /results -->" in out
    assert "<!-- results:rho.admissible -->18 600<!-- /results -->" in out
    assert "<!-- results:cycle.4Lc.density -->4650<!-- /results -->" in out
    assert "stale" not in out and "| `two_parameter` | 0.965 [0.868, 1.06] |" in out
    assert out.endswith("Text after.\n") and dn.fill(out, R) == out        # idempotent
    assert dn.VALUES["cycle.4Lc.pulse"](R) == "10.5 ± 0.7 µs"
    assert dn.VALUES["cycle.4Lc.extremum"](R) == "16.4 ± 1.4 µs"
    assert dn.VALUES["rho.admissible.interval"](R) == "18 600 [14 880, 22 320]"
    assert dn.VALUES["rel.fig12.one_parameter"](R) == "+1 %"
    assert dn.VALUES["speed.fig11"](R) == "1454 [1309, 1600] (+1.0 %)"
    assert "| c₁₂/c₁₁ (crack sensitivity) | 0.7986 | 0.884 [0.862, 0.895] (missed) |" in dn.BLOCKS["headline_speeds"](R)


def test_check_fails_with_a_diff_when_a_page_is_stale_and_passes_once_written(tmp_path, capsys):
    res = make_results(tmp_path / "results")
    root = tmp_path / "repo"
    (root / "docs").mkdir(parents=True)
    (root / "README.md").write_text(PAGE)
    argv = ["--results", str(res), "--root", str(root)]
    assert dn.main(argv + ["--check"]) == 1
    diff = capsys.readouterr().out
    assert "-α = <!-- results:alpha.admissible -->0.999" in diff and "+α = <!-- results:alpha.admissible -->0.414" in diff
    assert (root / "README.md").read_text() == PAGE                 # --check writes nothing
    assert dn.main(argv) == 0
    assert (root / "docs" / "results.md").exists()
    assert dn.main(argv + ["--check"]) == 0
    # new results (another alpha) make the committed pages stale again
    res2 = make_results(tmp_path / "results2", alpha=0.5)
    assert dn.main(["--results", str(res2), "--root", str(root), "--check"]) == 1


def test_a_missing_column_file_key_or_marker_is_named(tmp_path):
    R = dn.Results(make_results(tmp_path / "r1", drop_column="ci_low_m_s"))
    with pytest.raises(dn.ResultsError, match=r"wave_speeds\.csv: no column 'ci_low_m_s' \(columns: figure, "):
        dn.BLOCKS["headline_speeds"](R)
    with pytest.raises(dn.ResultsError, match=r"effective_medium\.csv: missing"):
        dn.BLOCKS["effective_medium"](R)
    R = dn.Results(make_results(tmp_path / "r2"))
    with pytest.raises(dn.ResultsError, match="unknown results marker 'no_such'"):
        dn.fill("<!-- results:no_such -->x<!-- /results -->", R)
    with pytest.raises(dn.ResultsError, match="not closed"):
        dn.fill("<!-- results:alpha.admissible -->0.4", R)
    with pytest.raises(dn.ResultsError, match="spans lines"):
        dn.fill("<!-- results:alpha.admissible -->\n0.4\n<!-- /results -->", R)
    del R.json("paper/calibration.json")["admissible"]["alpha"]
    with pytest.raises(dn.ResultsError, match="no key admissible/alpha"):
        dn.VALUES["alpha.admissible"](R)


def test_every_marker_in_the_repository_pages_is_known():
    """A marker the generator does not know would fail the CI check only after `make run`."""
    names = set()
    for page in dn.pages(ROOT):
        names |= set(re.findall(r"<!-- results:([A-Za-z0-9_./-]+) -->", page.read_text()))
    assert names <= set(dn.BLOCKS) | set(dn.VALUES), names - set(dn.BLOCKS) - set(dn.VALUES)


# --- the material speed: the make-run ladder in results/paper/, the full one recorded in docs/data/ --------
def _ladder_rows(sizes, speeds, l_rve, figures=(8, 11)):
    rows = []
    for f in figures:
        for k, (S, c) in enumerate(zip(sizes, speeds[f])):
            rows.append({"figure": f, "cell_size_m": S, "n_discs_mean": 400.0 * 4 ** k, "n_seeds": 10,
                         "c_P_m_s": c, "c_P_low_m_s": 0.99 * c, "c_P_high_m_s": 1.01 * c, "c_S_m_s": c / 2,
                         "c_S_low_m_s": 0.49 * c, "c_S_high_m_s": 0.51 * c, "c_P_x_m_s": 0.7 * c,
                         "C11_Pa": 1e9, "C22_Pa": 2e9 + 1e8 * k, "wrapping_probability": 1.0,
                         "c_P_change_per_doubling": "nan" if k == 0 else c / speeds[f][k - 1] - 1,
                         "c_P_half_width_rel": 0.01, "seam_excess_mean": -0.001, "seam_excess_low": -0.01,
                         "seam_excess_high": 0.008, "l_rve_m": l_rve[f] if l_rve[f] else "nan"})
    return rows


def _column_rows(figures=(8, 11)):
    return [{"figure": f, "length_m": L, "width_factor": 2, "n_seeds": 4, "c_static_m_s": 1100.0,
             "c_static_low_m_s": 1000.0, "c_static_high_m_s": 1200.0, "cell_size_m": 0.188,
             "static_over_cell": 1.02, "static_over_cell_low": 0.98, "static_over_cell_high": 1.06,
             "meets": 1, "c_cell_same_width_m_s": 1080.0, "static_over_same_width": 1.0 + 0.01 * L / 0.128,
             "static_over_same_width_low": 0.9, "static_over_same_width_high": 1.1,
             "excess_length_m": 0.012 - 0.01 * L}
            for f in figures for L in (0.128, 0.512)]


def make_material(results: Path, repo: Path, drop_column=None):
    """results/paper/ (the small ladder) and repo/docs/data/material_full/ (the recorded full one)."""
    small = _ladder_rows([0.047, 0.094], {8: [1200.0, 1150.0], 11: [1250.0, 1200.0]}, {8: None, 11: None})
    full = _ladder_rows([0.047, 0.094, 0.188], {8: [1200.0, 1100.0, 1000.0], 11: [1250.0, 1130.0, 1120.0]},
                        {8: None, 11: 0.094})
    if drop_column:
        for row in full:
            del row[drop_column]
    _csv(results / "paper" / "material_speed.csv", small)
    _csv(results / "paper" / "column_check.csv", _column_rows())
    rec = repo / "docs" / "data" / "material_full"
    _csv(rec / "material_speed.csv", full)
    _csv(rec / "column_check.csv", _column_rows())
    _csv(rec / "seam_check.csv", [{"figure": f, "cell_size_m": 0.094, "n_seeds": 6, "ratio": r, "ratio_low": r - 0.05,
                                   "ratio_high": r + 0.05, "seam_excess_short": -0.007, "seam_excess_tall": -0.01,
                                   "agrees": 1} for f, r in ((8, 1.048), (11, 1.03))])
    (rec / "provenance.json").write_text(json.dumps({"alpha": 0.414, "density_kg_m3": 18600.0, "made_utc": "2026-12-24T11:58:11+00:00",
                                                     "code_version": "bondwave (abc)", "alpha_density_source": "config"}))
    (repo / "config").mkdir(parents=True, exist_ok=True)
    (repo / "config" / "paper_results.csv").write_text(
        "figure,wave_speed_m_s,note\n8,1460,\n10,1050,\n11,1440,\n12,1150,\n")
    return dn.Results(results, repo)


def test_material_headline_stands_on_l_rve_or_is_an_upper_bound_at_the_largest_size(tmp_path):
    R = make_material(tmp_path / "results", tmp_path / "repo")
    head = dn.BLOCKS["material_headline"](R)
    assert "docs/data/material_full/" in head and "cells of 47, 94, 188 mm" in head and "α = 0.414, ρ = 18 600" in head
    # Fig. 8 never converges: the largest size, as an upper bound, and Trent's 32 mm as a lower bound of the ratio
    assert "| Fig. 8 | ≤ 1000 [990, 1010] | not converged at 188 mm | 500 [490, 510] | 1460 | ≥ 1.46 |" in head
    # Fig. 11 converges at 94 mm: the 94 mm row, not the largest
    assert "| Fig. 11 | 1130 [1119, 1141] | 94 mm | 565 [554, 576] | 1440 | 1.27 |" in head
    assert dn.VALUES["material.fig11"](R) == "1130 [1119, 1141] m/s"
    assert dn.VALUES["material.fig8.l_rve"](R) == "not converged at 188 mm"
    assert dn.VALUES["material.fig8.changes"](R) == "−8.3 %, −9.1 %"
    small = dn.BLOCKS["material_speed_small"](R)
    assert "results/paper/material_speed.csv" in small and "| Fig. 11 | ≤ 1200 [1188, 1212] | not converged at 94 mm |" in small
    ladder = dn.BLOCKS["material_ladder_full"](R)
    assert "| 8 | 94 | 1600 | 10 | 1100 [1089, 1111] | −8.3 % | ±1.0 % | 550 [539, 561] | 770 | 2.10 | −0.1 % [−1.0, +0.8] |" in ladder
    assert "| 47, 94, 188 | 400, 1600, 6400 | 10, 10, 10 |" in dn.BLOCKS["material_ladders"](R)
    assert "| 8 | 94 | 6 | 1.048 [0.998, 1.098] | −0.7 % | −1.0 % | yes |" in dn.BLOCKS["material_seam_full"](R)
    cols = dn.BLOCKS["material_columns_full"](R)
    assert "| 11 | 2 × | 512 | 4 | 1100 [1000, 1200] | 1080 | 1.040 [0.900, 1.100] | 6.9 | 188 mm: 1.020 [0.980, 1.060] | yes |" in cols
    assert dn.VALUES["material.columns.longest"](R) == "1.04 at L = 512 mm"
    assert dn.VALUES["material.seam.ratio"](R) == "1.03–1.05"


def test_material_blocks_name_a_missing_column_or_recording(tmp_path):
    R = make_material(tmp_path / "results", tmp_path / "repo", drop_column="l_rve_m")
    with pytest.raises(dn.ResultsError, match=r"material_full/material_speed\.csv: no column 'l_rve_m' \(columns: figure, "):
        dn.BLOCKS["material_headline"](R)
    dn.BLOCKS["material_speed_small"](R)                      # the make-run table still has it
    R = dn.Results(tmp_path / "results", tmp_path / "empty_repo")
    with pytest.raises(dn.ResultsError, match=r"material_full/material_speed\.csv: missing \(recorded by `make material-full`\)"):
        dn.BLOCKS["material_headline"](R)


def test_material_page_check_fails_when_the_recorded_ladder_changes(tmp_path, capsys):
    res, repo = tmp_path / "results", tmp_path / "repo"
    make_results(res)
    make_material(res, repo)
    (repo / "docs" / "material_speed.md").write_text(
        "Fig. 11: <!-- results:material.fig11 -->x<!-- /results -->\n\n<!-- results:material_headline -->\n<!-- /results -->\n")
    argv = ["--results", str(res), "--root", str(repo)]
    assert dn.main(argv) == 0 and dn.main(argv + ["--check"]) == 0
    assert "Fig. 11: <!-- results:material.fig11 -->1130 [1119, 1141] m/s<!-- /results -->" in (repo / "docs" / "material_speed.md").read_text()
    t = repo / "docs" / "data" / "material_full" / "material_speed.csv"
    t.write_text(t.read_text().replace("1130.0", "1131.0"))
    assert dn.main(argv + ["--check"]) == 1
    assert "+Fig. 11: <!-- results:material.fig11 -->1131 [1119, 1141] m/s" in capsys.readouterr().out   # the mean only changed


def test_record_material_copies_the_tables_with_their_provenance(tmp_path):
    from tools import record_material
    res = tmp_path / "material_full"
    _csv(res / "material_speed.csv", _ladder_rows([0.047], {8: [1200.0], 11: [1250.0]}, {8: None, 11: None}))
    _csv(res / "column_check.csv", _column_rows())
    (res / "material").mkdir()
    (res / "material" / "seam_check.json").write_text(json.dumps({"size": 0.094, "records": [
        {"seed": s, "figures": {"8": {"c_P_short": 1100.0 + s, "c_P_tall": 1050.0, "ratio": (1100.0 + s) / 1050.0,
                                      "seam_excess_short": -0.01, "seam_excess_tall": -0.02}}} for s in (0, 1, 2)]}))
    out = tmp_path / "data"
    prov = record_material.record(res, out, "snakemake material_full --cores 2", commit="abc")
    assert (out / "material_speed.csv").read_text() == (res / "material_speed.csv").read_text()
    assert prov["command"] == "snakemake material_full --cores 2" and prov["commit"] == "abc"
    assert json.loads((out / "provenance.json").read_text())["files"] == ["column_check.csv", "material_speed.csv", "seam_check.csv"]
    R = dn.Results(tmp_path, tmp_path)
    seam = R.table("data/seam_check.csv")
    assert seam.get(seam.one(figure=8), "ratio") == pytest.approx(1101.0 / 1050.0)
    (res / "column_check.csv").unlink()
    with pytest.raises(SystemExit, match="missing column_check.csv"):
        record_material.record(res, out, "x")
