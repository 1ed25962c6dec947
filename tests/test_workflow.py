"""The Snakemake workflow: a dry run of the whole default DAG, and a tiny study end to end."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def _snakemake(*args, cwd=ROOT):
    return subprocess.run([str(SNAKEMAKE), "--cores", "2", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=600)


def test_dry_run_of_the_default_study(tmp_path):
    r = _snakemake("-n", "--quiet", "rules", "--config", f"results={tmp_path / 'results'}")
    assert r.returncode == 0, r.stderr[-3000:]
    text = r.stdout + r.stderr
    for rule in ("assembly", "calibrate", "dem_run", "wave_speed", "collect", "table", "report"):
        assert rule in text


def test_bad_study_config_names_the_field(tmp_path):
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["seeds"] = []
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(cfg))
    r = _snakemake("-n", "--configfile", str(p))
    assert r.returncode != 0
    assert "seeds" in r.stdout + r.stderr


def test_tiny_study_end_to_end(tmp_path):
    cfg = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "config.yaml").read_text())
    cfg["results"] = str(tmp_path / "results")
    cfg["paper_configs"] = str(ROOT / "tests" / "data" / "tiny" / "paper")   # the copy moved
    p = tmp_path / "tiny.yaml"
    p.write_text(yaml.safe_dump(cfg))
    r = _snakemake("--configfile", str(p))
    assert r.returncode == 0, r.stderr[-4000:]
    res = tmp_path / "results"
    from common.io import read_netcdf
    paper = read_netcdf(res / "paper" / "paper.nc")
    assert set(paper.dims) >= {"calibration", "figure", "seed", "estimator"}
    for v in list(paper.data_vars) + list(paper.coords):
        assert "units" in paper[v].attrs and "long_name" in paper[v].attrs, v
    speeds = paper["wave_speed"].sel(estimator="modal").values
    assert (speeds > 0).all()
    table = [l for l in (res / "paper" / "wave_speeds.csv").read_text().splitlines()
             if not l.startswith("#")]                     # the title and column legend
    assert table[0].startswith("figure,route,estimator,role,paper_m_s,mean_m_s,ci_low_m_s,ci_high_m_s")
    from study.tools.estimators import MODE_ESTIMATORS
    from study.paper.validation import available_estimators
    signal = [e for e in paper["estimator"].values if e not in MODE_ESTIMATORS]
    # mode-based: 3 figures x both roles; signal estimators: the one dynamics seed is a calibration seed
    assert len(table) == 1 + 3 * 2 * len(available_estimators()) + 3 * len(signal)
    assert "free parameters fitted: 1 (density)" in (res / "paper" / "predictions.md").read_text()
    assert (res / "report.md").read_text().startswith("# bondwave study report")
    assert (res / "paper" / "figures" / "fig08_histories.svg").exists()
    # the dispersion of the periodic cells, one figure per case (the tiny packing is too
    # sparse to wrap its cell: NaN and a failed oracle flag, never a number)
    disp = read_netcdf(res / "paper" / "dispersion.nc")
    assert disp.omega.dims == ("figure", "seed", "direction", "branch", "k")
    assert set(disp["figure"].values) == {8, 11, 12} and list(disp["seed"].values) == [0]
    for v in list(disp.data_vars) + list(disp.coords):
        assert "units" in disp[v].attrs and "long_name" in disp[v].attrs, v
    ok = disp.oracle_pass.values == 1
    assert np.all(np.abs(disp.oracle_rel_error.values[ok]) <= 0.005)
    assert np.all(np.isnan(disp.speed_k0.values[~ok]))
    for f in ("08", "11", "12"):
        assert (res / "paper" / "figures" / f"dispersion_fig{f}.png").stat().st_size > 0
    # a rerun has nothing to do
    r = _snakemake("--configfile", str(p), "-n")
    assert "Nothing to be done" in r.stdout + r.stderr
