"""A tiny sweep end to end through Snakemake: sweep.nc, tables, figures; NaN with a reason for
non-rigid points; the README snippet; collection of an unfinished sweep names what is missing."""
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from study.pipeline import sweeps
from study.pipeline.codehash import file_digest
from study.pipeline.collect import SweepIncomplete, collect_sweep
from study.tools.estimators import ESTIMATORS

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
TINY = ROOT / "tests" / "data" / "tiny"
SWEEP = TINY / "sweeps" / "tiny.yaml"


def _targets(res):
    s = res / "tiny_sweep"
    return [str(s / "sweep.nc"), str(s / "speed_vs_coordination.csv"), str(s / "points.csv"),
            *(str(s / "figures" / f"{f}.png") for f in ("speed_vs_coordination", "collapse",
                                                        "dem_fem_eq3", "modulus_vs_coordination"))]


def _snakemake(res, *args):
    return subprocess.run([str(SNAKEMAKE), "--cores", "2", *args, "--configfile", str(TINY / "config.yaml"),
                           "--config", f"results={res}", f'sweeps=["{SWEEP}"]'],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    res = tmp_path_factory.mktemp("sweep") / "results"
    r = _snakemake(res, *_targets(res))
    assert r.returncode == 0, r.stderr[-4000:]
    return res


def test_sweep_dataset_has_the_grid_as_dimensions_and_full_metadata(tiny):
    ds = xr.open_dataset(tiny / "tiny_sweep" / "sweep.nc")
    assert dict(ds.sizes) == {"cutoff_gap": 2, "intact_fraction": 1, "modulus": 2, "seed": 2,
                              "estimator": len(ESTIMATORS)}
    assert ds["cutoff_gap"].attrs["config_path"] == "bonds.cutoff_gap"
    for v in list(ds.data_vars) + list(ds.coords):
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    assert ds.attrs["Conventions"].startswith("CF")
    assert "bondwave" in ds.attrs["code_version"]
    assert "bonds.cutoff_gap" in ds.attrs["sweep_config"] and ds.attrs["missing_points"] == ""
    for v in ("wave_speed", "wave_speed_uncertainty", "C11", "C22", "C33", "anisotropy", "fem_speed",
              "eq3_speed_bond", "eq3_speed_fitted", "bond_count", "mechanical_coordination", "valid",
              "misfit"):
        assert v in ds, v
    assert int(ds["computed"].sum()) == 8


def test_non_rigid_points_have_nan_speeds_and_a_reason(tiny):
    ds = xr.open_dataset(tiny / "tiny_sweep" / "sweep.nc")
    bad = ds.sel(cutoff_gap=1.25e-4)            # 40 discs at R/8: fallen apart
    assert (bad["valid"] == 0).all()
    assert np.isnan(bad["wave_speed"]).all() and np.isnan(bad["fem_speed"]).all()
    assert all(str(r) for r in bad["invalid_reason"].values.ravel())
    good = ds.sel(cutoff_gap=5e-4)
    assert (good["valid"] == 1).all()
    assert (good["wave_speed"].sel(estimator="modal") > 0).all()
    assert (good["C22"] < good["C22_affine"]).all()          # relaxation only lowers the modulus
    # linear model: c scales as sqrt(E) at a fixed network, to round-off
    r = good["wave_speed"].sel(estimator="modal", modulus=2e10) / good["wave_speed"].sel(estimator="modal", modulus=1e10)
    np.testing.assert_allclose(r.values, np.sqrt(2), rtol=1e-6)


def test_tables_are_for_people(tiny):
    md = (tiny / "tiny_sweep" / "speed_vs_coordination.md").read_text()
    assert md.startswith("**Sweep tiny_sweep: wave speed per point, estimator line_modes")
    assert "| c (m/s) |" in md and not re.search(r"\de[+-]\d", md) and "[-" not in md    # no 1e+10, no negative bound
    assert "(n 1: too few for an interval)" in md or "(n 2: too few for an interval)" in md   # 2 seeds
    assert "- `z_mech`:" in md and "Student t on the logarithms" in md
    text = (tiny / "tiny_sweep" / "speed_vs_coordination.csv").read_text().splitlines()
    assert text[0].startswith("# Sweep tiny_sweep")            # self-describing: # comment lines
    csv = [l for l in text if not l.startswith("#")]
    assert csv[0].startswith("cutoff_gap,intact_fraction,modulus,n_seeds,n_valid")
    assert len(csv) == 1 + 4
    # the headline estimator (the sweep schema's default, line_modes), the modal band mean beside
    head = csv[0].split(",")
    assert "c_modal_m_s" in head and {r.split(",")[head.index("estimator")] for r in csv[1:]} == {"line_modes"}
    assert "c modal band mean (m/s)" in md


def test_readme_sweep_snippet_runs_on_the_tiny_sweep(tiny, monkeypatch):
    text = (ROOT / "README.md").read_text()
    sweeps_section = text[text.index("## Sweeps"):]
    code = re.findall(r"```py\n(.*?)```", sweeps_section, re.S)[0]
    code = code.replace("results/microstructure/sweep.nc", str(tiny / "tiny_sweep" / "sweep.nc"))
    ns = {}
    exec(compile(code, "README.md", "exec"), ns)
    c = ns["c"]
    assert np.isfinite(c).any()
    # a valid point without a headline speed says why (here: the tiny column's top probe band
    # holds no disc on seed 1, so there is no free-surface line to read)
    why = ns["ds"].estimator_errors.sel({k: c[k].item() for k in ("cutoff_gap", "intact_fraction", "modulus")})
    for speed, reason in zip(c.values, why.values):
        assert np.isfinite(speed) or "line_modes" in str(reason), (speed, reason)


def test_rerun_has_nothing_to_do(tiny):
    r = _snakemake(tiny, "-n", *_targets(tiny))
    assert "Nothing to be done" in r.stdout + r.stderr, r.stdout[-2000:]


def test_collecting_an_unfinished_sweep_names_the_missing_points(tiny):
    sweep = sweeps.load(SWEEP)
    parts = [xr.load_dataset(p) for p in sorted((tiny / "tiny_sweep" / "batches").glob("b*.nc"))]
    assert len(parts) == 2                       # batch: 4 -> 4 + 4 points
    with pytest.raises(SweepIncomplete, match=r"4 of 8 points have no result: p0004 .*; p0007"):
        collect_sweep(sweep, parts[:1])
    ds = collect_sweep(sweep, parts[:1], allow_missing=True)
    assert int(ds["computed"].sum()) == 4
    assert all(f"p000{k}" in ds.attrs["missing_points"] for k in range(4, 8))
    last = ds.sel(cutoff_gap=5e-4)
    assert (last["computed"] == 0).all() and np.isnan(last["wave_speed"]).all()
    assert set(last["point_id"].values.ravel()) == {"p0004", "p0005", "p0006", "p0007"}


def test_cli_seed_list_passes_validation(tmp_path):
    r = subprocess.run([str(SNAKEMAKE), "-n", "--quiet", "rules", "--config", "seeds=[0,1,2]",
                        f"results={tmp_path}"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]


def test_code_hash_ignores_docstrings_and_comments(tmp_path):
    a = tmp_path / "a.py"
    a.write_text('def f(x):\n    """Old words."""\n    return 2 * x  # why\n')
    h0 = file_digest(a)
    a.write_text('def f(x):\n    """New words, longer."""\n    # another comment\n    return 2 * x\n')
    assert file_digest(a) == h0
    a.write_text('def f(x):\n    """New words."""\n    return 3 * x\n')
    assert file_digest(a) != h0
