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
