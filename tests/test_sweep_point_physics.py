"""Physics of one sweep point (issue 26 section 4): Eq. 3 at one density, c proportional to
sqrt(E) exactly, and the per-point admissibility alpha <= alpha_max."""
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

TINY = Path(__file__).parent / "data" / "tiny" / "sweeps"


def _raw(**bonds):
    from dem.config import load_raw
    raw = load_raw(str(TINY / "base.yaml"))
    raw.update(seed=0, name="physics")
    raw["bonds"].update(bonds)
    return raw


def _point(**bonds):
    from study.pipeline.point import run_point
    return run_point(_raw(**bonds), dynamics=False, fem={"enabled": False}, log=lambda m: None)


@pytest.fixture(scope="module")
def pair():
    """The tiny point at E and 4E (modes and moduli, no time integration)."""
    return _point(modulus=2.0e10), _point(modulus=8.0e10)


def test_speed_scales_exactly_as_sqrt_E(pair):
    """E is a scale in a linear model: 4E doubles every mode-based speed, to round-off."""
    a, b = pair
    assert int(a["valid"]) == 1
    for est in ("line_modes", "modal"):
        ca = float(a["wave_speed"].sel(estimator=est))
        cb = float(b["wave_speed"].sel(estimator=est))
        assert math.isfinite(ca) and ca > 0
        assert cb / ca == pytest.approx(2.0, rel=1e-12, abs=0), est
    assert float(b["static_speed"]) / float(a["static_speed"]) == pytest.approx(2.0, rel=1e-12, abs=0)
    assert float(b["C22"]) / float(a["C22"]) == pytest.approx(4.0, rel=1e-12, abs=0)
    # the density-free ratios do not move with E
    assert float(b["C22_over_M_eq3"]) == pytest.approx(float(a["C22_over_M_eq3"]), rel=1e-12, abs=0)
    qa = float(a["wave_speed"].sel(estimator="modal")) / float(a["eq3_speed_bulk"])
    qb = float(b["wave_speed"].sel(estimator="modal")) / float(b["eq3_speed_bulk"])
    assert qb == pytest.approx(qa, rel=1e-12, abs=0)


def test_eq3_is_evaluated_at_the_bulk_density_of_the_point(pair):
    from continuum.elastic import eq3_speed
    from study.pipeline.point import p_wave_modulus
    a = pair[0]
    rho = float(a["bulk_density"])
    assert rho == pytest.approx(float(a["rho_eff"]), rel=1e-12)     # the rho of sqrt(C22 / rho_eff)
    assert 0.5 * 27400.0 < rho < 27400.0                           # disc density x area fraction
    nu = 0.18
    assert float(a["eq3_speed_bulk"]) == pytest.approx(float(eq3_speed(2e10, nu, rho)), rel=1e-14)
    assert float(a["eq3_speed_bond"]) == pytest.approx(3008.0, abs=1.0)   # the paper's own comparison
    assert float(a["C22_over_M_eq3"]) == pytest.approx(float(a["C22"]) / p_wave_modulus(2e10, nu), rel=1e-14)
    # c_static / c_Eq3 at one density is exactly sqrt(C22 / M_Eq3)
    assert float(a["static_speed"]) / float(a["eq3_speed_bulk"]) == pytest.approx(
        math.sqrt(float(a["C22_over_M_eq3"])), rel=1e-12)
    for v in ("eq3_speed_bulk", "bulk_density", "C22_over_M_eq3", "admissible", "cement_overlap_share", "alpha_max"):
        assert a[v].attrs["units"] and a[v].attrs["long_name"], v


def _synthetic(speed_over_eq3, admissible=(True, True, True), share=(0.0, 0.0, 0.0)):
    """A one-point sweep (cutoff_gap x seed) with eq3_speed_bulk at its own rho."""
    from continuum.elastic import eq3_speed
    seeds = [0, 1, 2]
    E, rho_disc, rho_bulk = 2e10, 18600.0, 18600.0 * 0.83
    eq3 = float(eq3_speed(E, 0.18, rho_bulk))
    dims = ("cutoff_gap", "seed")
    one = lambda v: (dims, np.array([v], float), {"units": "1", "long_name": "synthetic"})
    per = lambda v: (dims, np.array([v], float), {"units": "1", "long_name": "synthetic"})
    c = np.array([[eq3 * speed_over_eq3 * (1 + 0.01 * s) for s in seeds]])
    ws = np.stack([c, c], axis=1)          # cutoff_gap x estimator x seed
    ds = xr.Dataset(
        {"wave_speed": (("cutoff_gap", "estimator", "seed"), ws, {"units": "m s-1", "long_name": "synthetic"}),
         "valid": per([1, 1, 1]), "bond_modulus": per([E] * 3), "disc_density": per([rho_disc] * 3),
         "bond_alpha": per([0.414] * 3), "bond_count": per([100] * 3), "coordination": per([4.0] * 3),
         "mechanical_coordination": per([3.9] * 3), "fem_speed": per([np.nan] * 3), "misfit": per([np.nan] * 3),
         "eq3_speed_bond": per([3008.0] * 3),
         "eq3_speed_bulk": per([eq3 * (1 + 0.01 * s) for s in seeds]),
         "C22_over_M_eq3": per([0.25] * 3),
         "admissible": (dims, np.array([admissible], bool), {"units": "1", "long_name": "synthetic"}),
         "cement_overlap_share": per(list(share)),
         "invalid_reason": (dims, np.array([["", "", ""]], dtype=object), {"units": "1", "long_name": "synthetic"})},
        coords={"cutoff_gap": ("cutoff_gap", [3e-4], {"units": "m", "long_name": "cut-off", "config_path": "bonds.cutoff_gap"}),
                "seed": seeds, "estimator": ["line_modes", "modal"],
                "point_id": (dims, np.array([["p0", "p1", "p2"]], dtype=object))})
    ds.attrs["headline_estimator"] = "line_modes"
    return ds


def test_dem_speed_equal_to_eq3_at_its_own_density_gives_ratio_one():
    from study.pipeline.sweep_table import sweep_rows
    row, = sweep_rows(_synthetic(1.0))
    assert row["c_over_c_eq3"] == 1.0                       # exactly: same rho on both sides
    assert row["C22_over_M_eq3"] == pytest.approx(0.25, rel=1e-14)
    row, = sweep_rows(_synthetic(0.5))
    assert row["c_over_c_eq3"] == pytest.approx(0.5, rel=1e-14)


def test_a_file_without_the_one_density_eq3_gets_no_ratio():
    """eq3_speed_bond (2400 kg/m3) is never used to divide a DEM speed at another density."""
    from study.pipeline.sweep_table import sweep_rows
    row, = sweep_rows(_synthetic(1.0).drop_vars("eq3_speed_bulk"))
    assert math.isnan(row["c_over_c_eq3"])


def test_the_table_marks_an_inadmissible_point(tmp_path):
    from study.pipeline.sweep_table import sweep_rows, write_sweep_table
    row, = sweep_rows(_synthetic(1.0))
    assert row["admissible"] is True
    ds = _synthetic(1.0, admissible=(True, False, True), share=(0.0, 0.017, 0.0))
    row, = sweep_rows(ds)
    assert row["admissible"] is False and row["cement_overlap_share_max"] == pytest.approx(0.017)
    write_sweep_table(ds, tmp_path / "t.csv", tmp_path / "t.md")
    md = (tmp_path / "t.md").read_text()
    assert "NO: alpha > alpha_max (1.7 % pairs overlap)" in md and "- `admissible`:" in md
    assert "bulk density" in md and "same rho" in md
    assert "WARNING inadmissible: on 1 of 3 runs" in md
    assert "WARNING inadmissible: on 1 of 3 runs" in (tmp_path / "t.csv").read_text()
    write_sweep_table(_synthetic(1.0), tmp_path / "ok.csv", tmp_path / "ok.md")
    assert "inadmissible" not in (tmp_path / "ok.md").read_text()


def test_alpha_above_alpha_max_flags_the_point_inadmissible():
    """The tiny network at alpha 0.9 (its base config) overlaps; at alpha just below its own
    alpha_max it does not."""
    ds = _point()
    amax = float(ds["alpha_max"])
    assert 0 < amax < 0.9
    assert ds["admissible"].dtype == bool and not bool(ds["admissible"])
    assert 0 < float(ds["cement_overlap_share"]) <= 1
    ok = _point(alpha=0.999 * amax)
    assert bool(ok["admissible"]) and float(ok["cement_overlap_share"]) == 0.0
    assert float(ok["alpha_max"]) == pytest.approx(amax, rel=1e-12)   # alpha does not move the network


def test_admissible_survives_netcdf(tmp_path):
    ds = _point(modulus=2e10)
    ds.drop_vars(["invalid_reason", "estimator_errors"]).to_netcdf(tmp_path / "p.nc")
    back = xr.open_dataset(tmp_path / "p.nc")
    assert back["admissible"].dtype == bool and not bool(back["admissible"])
    assert back["admissible"].attrs["long_name"] and back["cement_overlap_share"].attrs["units"] == "1"


def test_admissibility_reaches_sweep_nc_and_the_table(tmp_path):
    """A tiny sweep over alpha (0.6, 0.9), both above the tiny networks' alpha_max: collected,
    written, read back as sweep.nc, every point is flagged and the table says so."""
    from study.pipeline import sweeps
    from study.pipeline.collect import collect_sweep
    from study.pipeline.point import run_point
    from study.pipeline.sweep_table import sweep_rows
    s = sweeps.load(TINY / "poisson_alpha.yaml")
    alpha, rho = sweeps.alpha_rho(s)
    jobs = []
    for r in s["rows"]:
        raw = sweeps.point_config(s, r, alpha, rho)
        d = run_point(raw, dynamics=False, modal_speed=False, moduli=False, log=lambda m: None)
        jobs.append(d.expand_dims(job=1).assign_coords(point=("job", [r["point"]], {"units": "1", "long_name": "job id"})))
    from common.io import read_parts, write_netcdf
    write_netcdf(xr.concat(jobs, dim="job"), tmp_path / "batch.nc")       # as workflow/scripts do
    ds = collect_sweep(s, read_parts([tmp_path / "batch.nc"]))
    write_netcdf(ds, tmp_path / "sweep.nc")
    back = xr.open_dataset(tmp_path / "sweep.nc")
    assert back["admissible"].dtype == bool and not back["admissible"].values.any()
    assert (back["cement_overlap_share"] > 0).all()
    assert (back["alpha_max"] < 0.6).all()
    for v in ("admissible", "cement_overlap_share", "alpha_max"):
        assert back[v].attrs["units"] and back[v].attrs["long_name"], v
    rows = sweep_rows(ds)
    assert len(rows) == 4 and all(r["admissible"] is False for r in rows)
    # a point not computed: admissibility unknown (NaN), not "admissible"
    part = read_parts([tmp_path / "batch.nc"])[0].isel(job=slice(1, None))
    gap = collect_sweep(s, [part], allow_missing=True)
    rows = sweep_rows(gap)
    assert sum(r["admissible"] is False for r in rows) == 4      # seed 1 of the first point still flags it
