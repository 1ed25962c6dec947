"""python -m study measure: every estimator of a DEM or a FEM run file, printed and written
(netCDF or CSV, atomically, never over an existing file without --force); named errors for a
missing, unreadable or non-run file."""
import csv
import math
import subprocess
import sys

import pytest
import xarray as xr
import yaml

from study.cli import main
from study.tools.measure import measure

HEX = {"assembly": {"source": "hex", "hex": {"nx": 4, "ny": 12, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4, "alpha": 0.5},
       "drive": [{"select": {"lowest": 4}, "history": {"shape": "half_sine", "velocity": [0.0, -1.0],
                                                       "duration": 2e-6}}],
       "time": {"t_end": 1.5e-4}, "output": {"interval": 2.0e-7, "progress": False}}
FEM = {"material": {"rho": 2400.0, "E": 20.0e9, "nu": 0.18}, "geometry": {"W": 4e-3, "L": 24e-3},
       "mesh": {"h": 1e-3}, "drive": {"shape": "half_sine", "velocity": [0.0, -1.0], "duration": 2e-6},
       "time": {"t_end": 1.0e-4}, "output": {"interval": 2e-7}}


def _run(tmp_path_factory, module, cfg, name):
    folder = tmp_path_factory.mktemp(name)
    (folder / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    out = folder / f"{name}.nc"
    r = subprocess.run([sys.executable, "-m", module, "run", str(folder / "cfg.yaml"), "-o", str(out),
                        "-q"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def dem_run(tmp_path_factory):
    return _run(tmp_path_factory, "dem", HEX, "dem")


@pytest.fixture(scope="module")
def fem_run(tmp_path_factory):
    return _run(tmp_path_factory, "continuum", FEM, "fem")


@pytest.mark.parametrize("which", ["dem_run", "fem_run"])
def test_measure_prints_and_writes_every_estimator(which, request, tmp_path, capsys):
    run = request.getfixturevalue(which)
    with xr.open_dataset(run) as ds:
        est = measure(ds.load())
    nc, table = tmp_path / "speeds.nc", tmp_path / "speeds.csv"
    assert main(["measure", str(run), "-o", str(nc)]) == 0
    out = capsys.readouterr().out
    assert ("DEM run" if which == "dem_run" else "FEM run") in out
    for name, e in est.items():
        assert name in out
        if e.ok:
            assert f"{e.value:.6g}" in out
    with xr.open_dataset(nc) as s:
        assert list(s["estimator"].values) == list(est)
        for name, e in est.items():
            v = float(s["wave_speed"].sel(estimator=name))
            assert (math.isnan(v) and not e.ok) or v == pytest.approx(e.value, rel=1e-12)
        for v in list(s.data_vars) + list(s.coords):
            assert s[v].attrs.get("units") and s[v].attrs.get("long_name"), v
        assert s.attrs["code_version"].startswith("bondwave")
        assert s.attrs["param.measure.file"] == str(run.resolve())
        assert s.attrs["param.measure.engine"] == ("dem" if which == "dem_run" else "continuum")
    assert main(["measure", str(run), "-o", str(table)]) == 0
    lines = table.read_text().splitlines()
    assert lines[0].startswith("# wave speeds of") and lines[1].startswith("# columns:")
    rows = list(csv.DictReader(lines[2:]))
    assert [r["estimator"] for r in rows] == list(est)
    assert any(r["wave_speed_m_s"] for r in rows)
    for r in rows:
        assert bool(r["wave_speed_m_s"]) != bool(r["error"]), r


def test_measure_refuses_to_overwrite_without_force(dem_run, tmp_path, capsys):
    out = tmp_path / "speeds.csv"
    out.write_text("mine\n")
    assert main(["measure", str(dem_run), "-o", str(out)]) == 2
    assert "exists" in capsys.readouterr().err and out.read_text() == "mine\n"
    assert main(["measure", str(dem_run), "-o", str(out), "--force"]) == 0
    assert out.read_text().startswith("# wave speeds")
    assert main(["measure", str(dem_run), "-o", str(dem_run), "--force"]) == 2      # its input
    assert "input file" in capsys.readouterr().err
    assert main(["measure", str(dem_run), "-o", str(tmp_path / "speeds.txt")]) == 2
    assert ".nc (netCDF) or .csv" in capsys.readouterr().err
    assert not list(tmp_path.glob(".*tmp"))


def test_measure_named_errors(dem_run, tmp_path, capsys):
    trunc = tmp_path / "trunc.nc"
    trunc.write_bytes(dem_run.read_bytes()[:2000])
    text = tmp_path / "notes.nc"
    text.write_text("not a netCDF\n")
    other = tmp_path / "other.nc"
    xr.Dataset({"a": ("x", [1.0], {"units": "1", "long_name": "a"})}).to_netcdf(other, engine="h5netcdf")
    cases = [(tmp_path / "missing.nc", "does not exist"), (tmp_path, "is a directory"),
             (trunc, "not a readable netCDF"), (text, "not a readable netCDF"),
             (other, "not a run of python -m dem or python -m continuum")]
    for path, words in cases:
        out = tmp_path / "speeds.nc"
        assert main(["measure", str(path), "-o", str(out)]) == 2, path
        err = capsys.readouterr().err
        assert words in err and str(path) in err and "Traceback" not in err, err
        assert not out.exists()


def test_measure_module_entry_point(dem_run):
    r = subprocess.run([sys.executable, "-m", "study", "measure", str(dem_run)], capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "tof_threshold" in r.stdout


def test_measure_adds_the_mode_based_speeds_of_a_workflow_run(dem_run, tmp_path, capsys):
    """A run of the workflow (study.paper.cases.run_case) carries line_speed and modal_speed."""
    with xr.open_dataset(dem_run) as ds:
        ds = ds.load()
    s = lambda v, ln: ((), v, {"units": "m s-1", "long_name": ln})
    ds = ds.assign(line_speed=s(1460.0, "line"), line_speed_uncertainty=s(12.0, "line u"),
                   modal_speed=s(1500.0, "modal"), modal_speed_uncertainty=s(30.0, "modal u"))
    ds.attrs.update(calibration="admissible", figure=8, seed=3)
    run = tmp_path / "seed3.nc"
    ds.to_netcdf(run, engine="h5netcdf")
    out = tmp_path / "speeds.nc"
    assert main(["measure", str(run), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "line_modes" in text and "1460" in text and "modal" in text
    with xr.open_dataset(out) as sp:
        assert float(sp["wave_speed"].sel(estimator="line_modes")) == 1460.0
        assert float(sp["wave_speed_uncertainty"].sel(estimator="modal")) == 30.0
        assert sp.attrs["run_calibration"] == "admissible" and sp.attrs["run_seed"] == 3
