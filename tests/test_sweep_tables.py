"""Honest sweep tables: positive intervals with their seed counts, none from fewer than three
seeds, self-describing CSV and Markdown (title, column legend, notes), and a swept bond alpha
that keeps the per-point alpha and density and warns when the density was set for another alpha."""
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from scipy import stats

from study.paper import speed_table
from study.pipeline import sweep_table, sweeps

from study.tools import tables
from study.pipeline.collect import collect_sweep, dim_names
from sweep_fixtures import microstructure, poisson_alpha
from pathlib import Path

TINY = Path(__file__).resolve().parent / "data" / "tiny" / "sweeps"


def test_log_t_interval_stays_positive_where_student_t_goes_negative():
    x = np.array([100.0, 2984.0, 1542.0])
    m, lo, hi, n = tables.mean_interval(x)                       # Student t: below zero
    assert lo < 0 and n == 3
    g, glo, ghi, n = tables.mean_interval(x, method="log-t")
    y = np.log(x)
    h = stats.t.ppf(0.975, 2) * y.std(ddof=1) / math.sqrt(3)
    assert g == pytest.approx(math.exp(y.mean())) and glo == pytest.approx(math.exp(y.mean() - h))
    assert 0 < glo < g < ghi and ghi == pytest.approx(math.exp(y.mean() + h))
    assert math.isnan(tables.mean_interval(x[:2], method="log-t", min_n=3)[1])   # two seeds: no interval
    with pytest.raises(ValueError, match="positive"):
        tables.mean_interval([1.0, -1.0], method="log-t")


def test_two_seed_cells_say_too_few_and_every_cell_has_its_count(tmp_path):
    ds = microstructure(seeds=(0, 1))
    ds["wave_speed"].values[..., 1] *= 3.0                     # a wide spread: t would go negative
    sweep_table.write_sweep_table(ds, tmp_path / "t.csv", tmp_path / "t.md")
    md = (tmp_path / "t.md").read_text()
    assert "(n 2: too few for an interval)" in md and "[-" not in md
    rows = tables.read_rows(tmp_path / "t.csv")
    assert all(r["c_ci_low_m_s"] == "" for r in rows)
    ds3 = microstructure()
    ds3["wave_speed"].values[..., 2] *= 3.0
    rows = sweep_table.write_sweep_table(ds3, tmp_path / "u.csv", tmp_path / "u.md")
    ok = [r for r in rows if r["c_n"]]
    assert ok and all(0 < r["c_ci_low_m_s"] < r["c_mean_m_s"] < r["c_ci_high_m_s"] for r in ok)
    assert all(r["c_n"] == 3 for r in ok)
    assert "(n 3)" in (tmp_path / "u.md").read_text()


def test_interval_cell_rounds_mean_and_bounds_alike():
    assert tables.interval_cell(0.848, 0.81, 0.9, 5) == "0.848 [0.810, 0.900] (n 5)"
    assert tables.interval_cell(1542.4, 1489.2, 1600.0, 5) == "1542 [1489, 1600] (n 5)"
    assert tables.interval_cell(math.nan, math.nan, math.nan, 0) == ""


def test_sweep_table_describes_itself_in_csv_and_markdown(tmp_path):
    ds = poisson_alpha(attrs={"alpha_rho_warning": "bonds.alpha is swept (0.5, 0.9) ..."})
    sweep_table.write_sweep_table(ds, tmp_path / "t.csv", tmp_path / "t.md")
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert lines[0].startswith("# Sweep poisson_alpha: wave speed per point, estimator line_modes")
    comments = [l for l in lines if l.startswith("#")]
    for col in ("coordination: z:", "mechanical_coordination: z_mech:", "rho is the disc density",
                "log-t", "AlphaRhoMismatch"):
        assert any(col in l for l in comments), col
    # readers: the csv module through read_rows, pandas with comment="#"
    rows = tables.read_rows(tmp_path / "t.csv")
    df = pd.read_csv(tmp_path / "t.csv", comment="#")
    assert len(rows) == len(df) == 6 and list(df.columns)[:2] == ["poisson", "alpha"]
    md = (tmp_path / "t.md").read_text()
    assert md.startswith("**Sweep poisson_alpha")
    for k in ("- `z`:", "- `z_mech`:", "- `c / sqrt(E/rho)`: c over sqrt(E / rho)", "Student t on the logarithms",
              "WARNING AlphaRhoMismatch", "- `poisson`:", "- `alpha`:"):
        assert k in md, k


def test_a_swept_alpha_warns_when_rho_was_set_for_another_alpha():
    s = sweeps.load(TINY / "poisson_alpha.yaml")
    msg = sweeps.alpha_rho_warning(s, *sweeps.alpha_rho(s))
    assert "bonds.alpha is swept (0.6, 0.9)" in msg and "for alpha = 0.9" in msg and "at alpha = 0.6" in msg
    assert sweeps.alpha_rho_warning(s, 0.6, 27400.0).count("at alpha = 0.9") == 1
    tiny = sweeps.load(TINY / "tiny.yaml")                      # alpha not swept: nothing to say
    assert sweeps.alpha_rho_warning(tiny, *sweeps.alpha_rho(tiny)) == ""
    cal = {**s, "alpha_rho": {"source": "calibration", "route": "admissible"}}
    msg = sweeps.alpha_rho_warning(cal, 0.414, 18600.0)
    assert "calibrated by route admissible" in msg and "18600 kg/m3" in msg


def test_a_swept_alpha_keeps_the_per_point_alpha_and_density():
    """The point's variables never share a name with a swept dimension (alpha, density, ...), so
    collecting a sweep over bonds.alpha keeps both; with units and long_name."""
    from dem.config import load_raw
    from study.pipeline.point import run_point
    raw = load_raw(str(TINY / "base.yaml"))
    raw.update(seed=0, name="t")
    one = run_point(raw, dynamics=False, modal_speed=False, moduli=False, log=lambda m: None)
    dims = set(dim_names(sweeps.allowed_paths()).values())
    assert not dims & set(one.data_vars), dims & set(one.data_vars)
    s = sweeps.load(TINY / "poisson_alpha.yaml")
    def at(r):
        d = one.copy(deep=True)
        d["bond_alpha"].values = np.array(float(r["bonds.alpha"]))
        return d.expand_dims(job=1).assign_coords(point=("job", [r["point"]]))
    parts = [xr.concat([at(r) for r in s["rows"]], dim="job")]
    ds = collect_sweep(s, parts)
    assert "alpha" in ds.dims and ds["alpha"].attrs["config_path"] == "bonds.alpha"
    for v in ("bond_alpha", "disc_density"):
        assert ds[v].attrs["units"] and ds[v].attrs["long_name"] and ds[v].dims == ("poisson", "alpha", "seed")
    np.testing.assert_array_equal(ds["bond_alpha"].sel(alpha=0.6).values, 0.6)


def test_sweep_rows_default_to_the_headline_estimator_with_modal_beside():
    """sweep_rows / sweep_frame use the sweep schema's default estimator unless told, and keep
    the modal band mean beside the headline."""
    est = ["line_modes", "modal", "resonance"]
    cut = [2.5e-4, 5e-4]
    speed = np.array([[[1000.0, 1010.0], [1500.0, 1490.0], [1100.0, 1120.0]],    # cutoff x estimator x seed
                      [[1300.0, 1320.0], [1800.0, 1820.0], [1400.0, 1390.0]]])
    shape = (2, 2)
    var = lambda x: (("cutoff_gap", "seed"), np.asarray(x, float), {"units": "1", "long_name": "x"})
    ds = xr.Dataset({"wave_speed": (("cutoff_gap", "estimator", "seed"), speed),
                     "valid": var(np.ones(shape)), "bond_modulus": var(np.full(shape, 1e10)),
                     "density": var(np.full(shape, 2400.0)), "eq3_speed_bond": var(np.full(shape, 2000.0)),
                     "bond_count": var(np.full(shape, 400.0)), "coordination": var(np.full(shape, 3.0)),
                     "mechanical_coordination": var([[3.0, 3.1], [3.6, 3.7]]), "fem_speed": var(np.full(shape, 1.0)),
                     "misfit": var(np.zeros(shape))},
                    coords={"cutoff_gap": ("cutoff_gap", cut, {"config_path": "bonds.cutoff_gap"}),
                            "estimator": est, "seed": [0, 1]})
    rows = sweep_table.sweep_rows(ds)
    head = sweep_table.headline(ds)
    gmean = lambda x: pytest.approx(math.exp(np.mean(np.log(x))))      # the tables' geometric mean
    assert rows[0]["estimator"] == head
    j = est.index(head)
    assert rows[0]["c_mean_m_s"] == gmean(speed[0, j])
    assert head == "line_modes"                   # the sweep schema's default: the headline
    assert rows[0]["c_modal_m_s"] == gmean(speed[0, 1])
    ds.attrs["headline_estimator"] = "resonance"
    rows = sweep_table.sweep_rows(ds)
    assert rows[1]["estimator"] == "resonance" and rows[1]["c_mean_m_s"] == gmean(speed[1, 2])
    assert rows[1]["c_modal_m_s"] == gmean(speed[1, 1])
    md = sweep_table.sweep_markdown(rows, ["cutoff_gap"])
    assert "c modal band mean (m/s)" in md[0] and "estimator resonance" in sweep_table.sweep_title(ds)
    assert set(sweep_table.sweep_frame(ds)["estimator"]) == {"resonance"}


def test_paper_wave_speed_table_carries_its_title_and_column_legend(tmp_path):
    row = {k: 1.0 for k in speed_table.TABLE_COLUMNS}
    row.update(figure=8, route="admissible", estimator="modal", role="validation", n_seeds=5)
    speed_table.write_table([row], tmp_path / "w.csv", tmp_path / "w.md")
    lines = (tmp_path / "w.csv").read_text().splitlines()
    assert lines[0] == "# " + speed_table.TABLE_TITLE and any(l.startswith("# ci_low_m_s: 2.5 % percentile") for l in lines)
    assert [r["route"] for r in tables.read_rows(tmp_path / "w.csv")] == ["admissible"]
    md = (tmp_path / "w.md").read_text()
    assert md.startswith("**Wave speeds of the paper study") and "- `density_kg_m3`: disc density" in md
