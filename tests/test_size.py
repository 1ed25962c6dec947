"""Size convergence (study.paper.size, study.pipeline.size, study.tools.stats): statistics, the lattice oracle, the machinery on a tiny case
and the output schema."""
import csv
import math

import numpy as np
import pytest
from scipy import stats

from common.io import read_netcdf, write_netcdf
from dem import bloch
from study.paper.facts import figure_config
from study.paper.size import cells, columns, dataset, figures, markdown
from study.pipeline import size
from study.tools import modal
from study.tools import stats as seed_stats
from study.tools.tables import mean_interval, write_rows

from helpers import lattice_column


# --- statistics ------------------------------------------------------------------------------
def test_mean_interval_is_the_student_t_interval_and_covers_95_percent():
    rng = np.random.default_rng(1)
    x = rng.normal(10.0, 2.0, 7)
    m, lo, hi, n = mean_interval(x)
    h = stats.t.ppf(0.975, 6) * x.std(ddof=1) / math.sqrt(7)
    assert n == 7 and m == pytest.approx(x.mean()) and hi - m == pytest.approx(h)
    assert m - lo == pytest.approx(h)
    # coverage of the true mean over many normal samples of 5: 95 % within its binomial error
    hits = 0
    trials = 4000
    for _ in range(trials):
        _, lo, hi, _ = mean_interval(rng.normal(3.0, 1.0, 5))
        hits += lo <= 3.0 <= hi
    assert abs(hits / trials - 0.95) < 3 * math.sqrt(0.95 * 0.05 / trials)
    # NaNs are dropped; one value has no interval
    assert mean_interval([np.nan, 2.0])[3] == 1 and math.isnan(mean_interval([2.0])[1])
    assert seed_stats.relative_half_width([1.0]) == math.inf
    with pytest.raises(ValueError, match="level"):
        mean_interval(x, level=1.5)


def test_sequential_seeds_stops_when_the_interval_is_reached_and_reports_the_cap():
    rng = np.random.default_rng(0)
    vals = 100 + rng.normal(0, 5, 200)
    seeds, got, reached = seed_stats.sequential_seeds(lambda s: {"a": vals[s]}, ["a"], target=0.03,
                                                min_seeds=3, max_seeds=50)
    n = len(seeds)
    assert reached and seeds == list(range(n))
    assert seed_stats.relative_half_width(vals[:n]) <= 0.03 < seed_stats.relative_half_width(vals[:n - 1])
    seeds, _, reached = seed_stats.sequential_seeds(lambda s: {"a": vals[s]}, ["a"], target=0.001,
                                              min_seeds=3, max_seeds=6)
    assert not reached and len(seeds) == 6
    with pytest.raises(ValueError, match="min_seeds"):
        seed_stats.sequential_seeds(lambda s: {}, ["a"], min_seeds=5, max_seeds=2)


def test_inverse_length_fit_recovers_the_intercept_and_its_interval_covers_it():
    L = np.array([0.032, 0.064, 0.128, 0.256])
    exact = 1500.0 + 8.0 / L
    fit = seed_stats.fit_inverse_length(L, exact, np.full(4, 10.0))
    assert fit["c_inf"] == pytest.approx(1500.0) and fit["a"] == pytest.approx(8.0)
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(400):
        fit = seed_stats.fit_inverse_length(L, exact + rng.normal(0, 10.0, 4), np.full(4, 10.0))
        hits += fit["c_inf_low"] <= 1500.0 <= fit["c_inf_high"]
    assert hits / 400 > 0.9                    # chi2 scaling only widens it: at least nominal-ish
    assert math.isnan(seed_stats.fit_inverse_length(L[:2], exact[:2], [1.0, 1.0])["c_inf"])


# --- oracle: the triangular lattice --------------------------------------------------------
def test_lattice_column_line_speed_converges_to_the_exact_speed_which_is_the_cell_c_inf():
    """On the triangular lattice the relaxed and the affine moduli coincide (a Bravais lattice
    has no non-affine relaxation), so the column's only size effect is dispersion of its
    fundamental, O((a/L)^2): the error of 4 L_a f must fall ~4x per doubling of L and vanish,
    and the periodic cell's sqrt(C22/rho) must be the exact long-wave speed."""
    errs = []
    for ny in (8, 16, 32):
        model, state, c, La = lattice_column(nx=4, ny=ny)
        r = columns.column_modes(model, state, length=La)
        errs.append(r["line_modes"] / c - 1)
    assert all(e < 0 for e in errs)                 # normal dispersion: below c
    assert abs(errs[-1]) < 2e-4
    for a, b in zip(errs, errs[1:]):
        assert 3.5 < a / b < 4.5                    # second order in a / L, not 1/L
    gap = 1e-4
    cell = bloch.lattice_cell(4, 8, 1e-3, gap)
    b = model.cfg["bonds"]
    bonds_cfg = dict(b, cutoff_gap=2 * gap)
    rho = float(model.mass[0] / (math.pi * model.radius[0] ** 2))
    assert cells.periodic_speed(cell, bonds_cfg, rho) == pytest.approx(c, rel=1e-6)


# --- the machinery on a tiny case -----------------------------------------------------------
def test_column_config_scales_the_discs_the_driven_layer_and_the_pulse():
    cfg = columns.column_config(figure_config(8), 0.064, 2, 3, 0.45, 1e4)
    r = cfg["assembly"]["random"]
    assert r["n"] == 270 * 2 * 2 and r["length"] == 0.064
    assert r["width"] == pytest.approx(2 * 47e-3, rel=1e-3)
    assert cfg["contacts"]["enabled"] is False and cfg["bonds"]["alpha"] == 0.45
    assert cfg["drive"][0]["select"] == {"lowest": 40}
    # the figure's own pulse (config/paper/base.yaml), scaled with L: 64 mm = 2 x the paper's 32 mm
    tau = figure_config(8)["drive"][0]["history"]["duration"]
    assert cfg["drive"][0]["history"]["duration"] == pytest.approx(2 * tau)
    assert cfg["material"]["density"] == 1e4 and cfg["seed"] == 3
    with pytest.raises(ValueError, match="length"):
        columns.column_config(figure_config(8), -1.0, 1, 0, 0.45, 1e4)


def test_tof_bands_stop_below_the_reflection_and_refuse_short_columns():
    b = columns.tof_bands(1e-3, 0.256, 1500.0, 2e-5)
    assert b.shape == (8, 2) and b[-1, 1] <= 0.256 - 0.5 * 1500 * 2e-5
    assert columns.tof_bands(1e-3, 0.02, 1500.0, 2e-5).shape == (0, 2)


@pytest.fixture(scope="module")
def tiny():
    spec = {"figures": [8], "lengths": [0.016, 0.032], "width_factors": [1], "target": 0.03,
            "min_seeds": 2, "max_seeds": 2, "first_seed": 0, "stop_on": ["line_modes"],
            "tof_min_length": 0.032, "tof_pulse": 5e-6, "tof_max_seeds": 8, "alpha": 0.45, "density": 1e4,
            "cells": {"heights": [0.016], "width_factors": [1], "min_seeds": 2, "max_seeds": 2}}
    return spec, size.run_study(spec, log=lambda m: None)


def test_tiny_study_records_every_estimator_and_the_cells(tiny):
    spec, ds = tiny
    sp = ds["speed"]
    assert sp.sizes == {"figure": 1, "length": 2, "width_factor": 1, "estimator": 4, "sample": 2}
    assert np.isfinite(sp.sel(estimator=["line_modes", "modal"])).all()
    assert np.isnan(sp.sel(length=0.016, estimator="tof_threshold")).all()   # below tof_min_length
    assert np.isfinite(sp.sel(length=0.032, estimator="tof_threshold")).all()
    assert list(ds["seed"].values.ravel()) == [0, 1, 0, 1]
    assert np.isfinite(ds["cell_speed"]).all()
    # speeds are physical: the modal/line speeds of the paper's microstructure at this rho
    assert (sp.sel(estimator="line_modes") > 500).all() and (sp.sel(estimator="line_modes") < 5000).all()
    assert ds.attrs["density"] == 1e4 and "config_json" in ds.attrs


def test_csv_has_exactly_the_schema_columns_and_the_netcdf_carries_units(tiny, tmp_path):
    spec, ds = tiny
    rows = dataset.summary_rows(ds)
    path = tmp_path / "size_convergence.csv"
    write_rows(rows, path, None, dataset.CSV_COLUMNS)
    with open(path) as fh:
        got = list(csv.DictReader(fh))
    assert tuple(got[0]) == ("figure", "length_m", "width_m", "n_seeds", "estimator", "mean_m_s",
                             "ci_low_m_s", "ci_high_m_s")
    est = {r["estimator"] for r in got}
    assert est == {"line_modes", "modal", "tof_threshold", "tof_xcorr", "c_inf_cell"}
    for r in got:
        assert float(r["ci_low_m_s"]) <= float(r["mean_m_s"]) <= float(r["ci_high_m_s"])
        assert int(r["n_seeds"]) == 2
    write_netcdf(ds, tmp_path / "s.nc")
    back = read_netcdf(tmp_path / "s.nc")
    for v in list(back.data_vars) + list(back.coords):
        assert back[v].attrs["units"] and back[v].attrs["long_name"]
    assert back["speed"].attrs["units"] == "m s-1" and back["length"].attrs["units"] == "m"


def test_column_speeds_scale_as_one_over_sqrt_density():
    raw = figure_config(8)
    a = columns.column_estimates({8: raw}, 0.016, 1, 0, 0.45, 1e4, tof=False)[8]
    b = columns.column_estimates({8: raw}, 0.016, 1, 0, 0.45, 4e4, tof=False)[8]
    assert b["line_modes"] == pytest.approx(a["line_modes"] / 2, rel=1e-9)
    assert b["modal"] == pytest.approx(a["modal"] / 2, rel=1e-9)


def test_figures_and_extrapolation_table_from_the_tiny_study(tiny, tmp_path):
    _, ds = tiny
    figures.plot_speed_vs_length(ds, tmp_path / "a.png")
    figures.plot_seed_spread(ds, tmp_path / "b.png")
    assert (tmp_path / "a.png").stat().st_size > 10_000 and (tmp_path / "b.png").stat().st_size > 10_000
    rows = dataset.extrapolations(ds)
    assert {r["estimator"] for r in rows} == set(dataset.COLUMN_ESTIMATORS)
    assert all(math.isnan(r["c_inf"]) for r in rows)          # two lengths: no 1/L fit claimed
    assert "| 8 | 1x | line_modes |" in markdown.extrapolation_markdown(rows)


def test_jobs_per_length_give_the_one_process_study_and_cap_the_time_of_flight(tiny):
    """The workflow's per-(L, W) and per-(H, W) jobs, through their JSON files, rebuild the
    one-process Dataset exactly; tof_max_seeds = 1 runs the time of flight on the first seed only."""
    import json
    spec, ds = tiny
    raws = size.study_figures(spec)
    parts = [{"kind": "column", "alpha": 0.45, "density": 1e4, "alpha_density_source": "config",
              "records": size.column_point(raws, spec, L, 1, 0.45, 1e4, log=lambda m: None)}
             for L in spec["lengths"]]
    parts.append({"kind": "cell", "alpha": 0.45, "density": 1e4, "alpha_density_source": "config",
                  "records": size.cell_point(raws, spec, 0.016, 1, 0.45, 1e4, log=lambda m: None)})
    back = size.collect_parts(json.loads(json.dumps(parts)), spec)
    np.testing.assert_array_equal(back["speed"].values, ds["speed"].values)
    np.testing.assert_array_equal(back["cell_speed"].values, ds["cell_speed"].values)
    assert back.attrs["alpha_density_source"] == "config"
    assert "| 8 | 1x | 32 | 2 |" in markdown.interval_markdown(back)
    capped = size.column_point(raws, {**spec, "tof_max_seeds": 1}, 0.032, 1, 0.45, 1e4, log=lambda m: None)
    tof = capped[0]["values"]["tof_threshold"]
    assert np.isfinite(tof[0]) and np.isnan(tof[1])
    np.testing.assert_array_equal(capped[0]["values"]["line_modes"],
                                  ds["speed"].sel(length=0.032, estimator="line_modes").values.ravel())
    bad = json.loads(json.dumps(parts))
    bad[0]["density"] = 2e4
    with pytest.raises(ValueError, match="different"):
        size.collect_parts(bad, spec)


def test_alpha_and_rho_come_from_the_calibration_route_unless_both_are_fixed(tmp_path):
    import json
    cal = tmp_path / "calibration.json"
    cal.write_text(json.dumps({"estimator": "line_modes", "admissible": {"alpha": 0.414, "density": 18600.0}}))
    assert size.alpha_rho({"calibration": "admissible"}, cal) == (0.414, 18600.0, "admissible")
    assert size.alpha_rho({"calibration": "admissible", "alpha": 0.45, "density": 1e4}, cal) == (0.45, 1e4, "config")
    with pytest.raises(ValueError, match="set both"):
        size.alpha_rho({"calibration": "admissible", "alpha": 0.45}, cal)
    with pytest.raises(ValueError, match="size_convergence.calibration = 'nope'.*allowed: \\['admissible'\\]"):
        size.alpha_rho({"calibration": "nope"}, cal)
    with pytest.raises(ValueError, match="calibration.json is needed"):
        size.alpha_rho({"calibration": "admissible"}, None)


def test_a_seed_without_an_assembly_is_skipped_counted_and_not_a_sample():
    vals = {0: 100.0, 1: None, 2: 101.0, 3: 99.0, 4: 100.5}
    skipped = []
    seeds, got, reached = seed_stats.sequential_seeds(lambda s: None if vals[s] is None else {"a": vals[s]}, ["a"],
                                                target=0.5, min_seeds=3, max_seeds=3, skipped=skipped,
                                                log=lambda m: None)
    assert seeds == [0, 2, 3] and got["a"] == [100.0, 101.0, 99.0] and skipped == [1] and reached
    # the generator's height-fit failure is that case, by type (not by message)
    from dem.assembly import HeightFitError, random_assembly
    with pytest.raises(HeightFitError):
        random_assembly(n=270, length=0.032, width=0.047, seed=0, max_trials=1, length_tolerance=1e-9)


def test_the_vectorised_stopping_rule_is_sequential_seeds_itself():
    # the coverage study below must simulate the rule the study runs, seed for seed
    rng = np.random.default_rng(3)
    for cv, target in ((0.05, 0.03), (0.15, 0.03), (0.02, 0.01)):
        x = 1.0 + cv * rng.standard_normal((40, 60))
        used, covered = seed_stats._stop_and_cover(x, target, 5)
        for row, n, cov in zip(x, used, covered):
            seeds, vals, _ = seed_stats.sequential_seeds(lambda s: {"a": row[s]}, ["a"], target=target,
                                                   min_seeds=5, max_seeds=60, log=None)
            assert len(seeds) == n
            m, lo, hi, _ = mean_interval(vals["a"])
            assert (lo <= 1.0 <= hi) == cov


def test_the_interval_covers_at_its_level_without_stopping_and_below_it_with():
    # a fixed number of seeds (the target is never met): the t-interval's own 95 %
    fixed = seed_stats.stopping_coverage(0.1, target=1e-9, max_seeds=8, reps=40000)
    assert fixed["capped"] == 1.0
    assert abs(fixed["coverage"] - 0.95) < 4 * fixed["coverage_se"]
    # stopping on the data: optimistic, most where it stops after a dozen seeds (the 2x
    # columns, 13-16 seeds), hardly where it needs a hundred (the 1x columns)
    mid = seed_stats.stopping_coverage(0.05, reps=40000)
    wide = seed_stats.stopping_coverage(0.15, reps=40000)
    assert 10 <= mid["median_seeds"] <= 15 and 80 <= wide["median_seeds"] <= 120
    assert mid["coverage"] < 0.95 - 6 * mid["coverage_se"]
    assert mid["coverage"] < wide["coverage"] - 4 * wide["coverage_se"]
    # fewer seeds before the rule may stop make it worse
    early = seed_stats.stopping_coverage(0.05, min_seeds=2, reps=40000)
    assert early["coverage"] < mid["coverage"] - 6 * mid["coverage_se"]
    with pytest.raises(ValueError, match="cv"):
        seed_stats.stopping_coverage(0.0)
