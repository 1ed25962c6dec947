"""Config validation, CLI, atomic netCDF output, VTU series."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from continuum import config
from common.errors import ConfigError
from continuum.run import run, setup

ROOT = Path(__file__).resolve().parents[1]
MATERIAL = {"rho": 2400.0, "E": 20e9, "nu": 0.18}
SMALL = {"material": MATERIAL, "geometry": {"W": 4e-3, "L": 8e-3}, "mesh": {"h": 1e-3},
         "time": {"t_end": 10e-6}}


def _with(**sections):
    cfg = json.loads(json.dumps(SMALL))
    for k, v in sections.items():
        cfg[k] = v
    return cfg


# ------------------------------------------------------------------ config

def test_defaults_come_from_schema():
    d = config.defaults()
    assert d["geometry"] == {"W": 0.035, "L": 0.032}
    assert d["mesh"] == {"h": 0.0005}
    assert d["boundary"] == {"lateral": "rollers"}
    assert d["drive"] == {"shape": "square", "velocity": [0.0, -10.0], "duration": 1e-05, "omega": 0.0}
    assert d["time"] == {"t_end": 0.0002, "dt": None, "safety": 0.9, "dt_method": "eigsh"}
    assert d["regions"] == {"n": 6, "thickness": 0.004, "bands": None}
    assert d["output"] == {"interval": None} and d["snapshots"] == {"times": [], "fields": True}
    r = config.resolve({"material": MATERIAL})
    assert r["material_derived"]["M"] == pytest.approx(2.1716e10, rel=1e-4)


@pytest.mark.parametrize("mat", [{"rho": 2400.0, "lam": 4766949152.542373, "mu": 8474576271.186441},
                                 {"rho": 2400.0, "M": 21716101694.915257, "nu": 0.18},
                                 {"rho": 2400.0, "E": 20e9, "nu": 0.18}])
def test_three_material_parametrisations_agree(mat):
    d = config.resolve({"material": mat})["material_derived"]
    assert d["lam"] == pytest.approx(4766949152.542373, rel=1e-12)
    assert d["mu"] == pytest.approx(8474576271.186441, rel=1e-12)


@pytest.mark.parametrize("patch,field,value", [
    ({"mesh": {"h": 0.0}}, "mesh.h", "0.0"),
    ({"mesh": {"h": -1e-3}}, "mesh.h", "-0.001"),
    ({"mesh": {"h": 5e-3}}, "mesh.h", "0.005"),              # > W = 4 mm
    ({"mesh": {"h": "fine"}}, "mesh.h", "'fine'"),
    ({"mesh": {"size": 1e-3}}, "mesh.size", "0.001"),         # unknown key
    ({"geometry": {"W": -1.0}}, "geometry.W", "-1.0"),
    ({"geometry": {"L": float("nan")}}, "geometry.L", "nan"),
    ({"material": {"rho": 2400.0, "E": 20e9}}, "material", "{'E'"),
    ({"material": {"rho": 2400.0, "E": 20e9, "nu": 0.5}}, "material.nu", "0.5"),
    ({"material": {"E": 20e9, "nu": 0.2}}, "material.rho", "None"),
    ({"material": {"rho": 2400.0, "lam": -9e9, "mu": 1e9}}, "material.lam", "-9000000000.0"),
    ({"drive": {"shape": "triangle"}}, "drive.shape", "'triangle'"),
    ({"drive": {"velocity": [0.0, -10.0, 1.0]}}, "drive.velocity", "[0.0, -10.0, 1.0]"),
    ({"drive": {"velocity": [2.0, -10.0]}}, "drive.velocity", "[2.0, -10.0]"),   # rollers
    ({"drive": {"duration": 0}}, "drive.duration", "0"),
    ({"drive": {"shape": "table", "values": [[0, -1, 0]]}}, "drive.t", "None"),
    ({"drive": {"shape": "table", "t": [0, 1e-6], "values": [[0, -1, 0]]}}, "drive.values", "[[0, -1, 0]]"),
    ({"drive": {"shape": "table", "t": [1e-6, 0], "values": [[0, -1, 0], [0, 0, 0]]}}, "drive.t", "[1e-06, 0]"),
    ({"time": {"t_end": 0}}, "time.t_end", "0"),
    ({"time": {"t_end": 1e-5, "safety": 1.5}}, "time.safety", "1.5"),
    ({"time": {"t_end": 1e-5, "dt": 1e-3}}, "time.dt", "0.001"),                # above dt_crit
    ({"output": {"interval": 1.0}}, "output.interval", "1.0"),
    ({"snapshots": {"times": [1.0]}}, "snapshots.times[0]", "1.0"),
    ({"regions": {"n": 0}}, "regions.n", "0"),
    ({"regions": {"bands": [[0.0, 1e-3], [5.1e-3, 5.2e-3]]}}, "regions.bands[1]", "[0.0051, 0.0052]"),
    ({"regions": {"bands": [[0.0, 9e-3]]}}, "regions.bands[0]", "[0.0, 0.009]"),
])
def test_bad_config_fields_are_named(patch, field, value):
    with pytest.raises(ConfigError) as exc:
        setup(_with(**patch))
    msg = str(exc.value)
    assert exc.value.field == field, msg
    assert msg.startswith(f"{field} = {value}"), msg
    assert ": must be " in msg


@pytest.mark.parametrize("patch, pages, field, value, allowed", [
    ({"time": {"t_end": 1e-3}}, 100, "output.interval", "None",
     "a time in s (null samples every step), long enough"),
    ({"time": {"t_end": 1e-3}, "output": {"interval": 1e-7}}, 100, "output.interval", "1e-07",
     "long enough"),
    ({"snapshots": {"times": [0.0, 5e-6, 1e-5]}, "output": {"interval": 1e-5}}, 2, "snapshots.times",
     "'3 times'", "few enough"),
])
def test_records_too_large_for_memory_name_the_field_to_change(monkeypatch, patch, pages, field,
                                                                value, allowed):
    import os
    size = {"SC_PAGE_SIZE": 4096, "SC_PHYS_PAGES": pages}      # a machine of 400 kB or 8 kB
    monkeypatch.setattr(os, "sysconf", lambda name: size[name])
    with pytest.raises(ConfigError) as exc:
        setup(_with(**patch))
    msg = str(exc.value)
    assert exc.value.field == field, msg
    assert msg.startswith(f"{field} = {value}: must be {allowed} for the records to fit in memory"), msg
    assert f"more than half of the {4096 * pages / 1e9:.3g} GB of this machine" in msg


def test_a_mesh_too_fine_for_its_column_is_named_with_short_figures():
    with pytest.raises(ConfigError) as exc:
        setup(_with(geometry={"W": 1e300, "L": 8e-3}))
    msg = str(exc.value)
    assert msg.startswith("mesh.h = 0.001: must be coarse enough to give at most 4000000 nodes")
    assert "(this h gives 9e+303, for W = 1e+300 m and L = 0.008 m)" in msg and len(msg) < 200


def test_dt_error_names_value_and_critical_value():
    with pytest.raises(ValueError) as exc:
        setup(_with(time={"t_end": 1e-5, "dt": 1e-3}))
    assert "time.dt = 0.001" in str(exc.value) and "dt_crit = " in str(exc.value)


def test_user_dt_and_output_interval():
    s = setup(_with(time={"t_end": 10e-6, "safety": 0.5}, output={"interval": 1e-6}))
    assert s.dt <= 0.5 * s.dt_crit
    assert s.stride * s.dt == pytest.approx(1e-6, rel=1e-12)     # exact output times
    assert s.n_steps * s.dt == pytest.approx(10e-6, rel=1e-12)
    ds = run(_with(time={"t_end": 10e-6, "dt": 0.5 * s.dt_crit}))
    assert ds.attrs["numerics.dt"] == 0.5 * s.dt_crit
    assert ds.sizes["time"] == ds.attrs["numerics.n_steps"] + 1


def test_yaml_reads_exponent_floats():
    cfg = config.load_yaml("geometry: {W: 35e-3, L: 3.2E-2}\nmesh: {h: 5e-4}\nregions: {n: 6}\n")
    assert cfg == {"geometry": {"W": 0.035, "L": 0.032}, "mesh": {"h": 0.0005}, "regions": {"n": 6}}
    with pytest.raises(ConfigError, match="YAML"):
        config.load_yaml("a: [1, 2")


# ------------------------------------------------------------------ netCDF

@pytest.fixture(scope="module")
def written(tmp_path_factory):
    d = tmp_path_factory.mktemp("nc")
    out = d / "FEM.nc"
    ds = run(_with(snapshots={"times": [0.0, 5e-6, 10e-6]}), out=out)
    return out, ds


def test_netcdf_round_trip_units_and_long_names(written):
    out, ds = written
    back = xr.open_dataset(out, engine="h5netcdf")
    try:
        names = list(back.data_vars) + list(back.coords)
        for name in ("time", "region", "vy", "region_height", "region_count", "energy_kinetic_translational",
                     "energy_strain", "energy_work_boundary", "snapshot_vy", "snapshot_time"):
            assert name in names
        for name in names:
            assert back[name].attrs.get("units"), name
            assert back[name].attrs.get("long_name"), name
        assert back["vy"].dims == ("time", "region")
        assert back["time"].dtype == np.float64
        np.testing.assert_array_equal(back["vy"].values, ds["vy"].values)
        params = json.loads(back.attrs["parameters"])
        assert params["config"]["mesh"]["h"] == 1e-3
        assert params["numerics"]["dt"] == back.attrs["numerics.dt"]
        assert back.attrs["mesh.h"] == 1e-3 and back.attrs["boundary.lateral"] == "rollers"
        assert back.attrs["code_version"].startswith("bondwave")
        lo, hi, ym = (back[k].values for k in ("region_y_lo", "region_y_hi", "region_height"))
        assert np.all((lo <= ym) & (ym <= hi))
        assert np.allclose(back["snapshot_time"].values, [0.0, 5e-6, 10e-6], atol=0.51 * back.attrs["numerics.dt"])
    finally:
        back.close()


def test_snapshots_and_vtu_series(written):
    import meshio
    out, ds = written
    pvd = out.with_name("FEM_fields") / "FEM.pvd"
    assert pvd.exists()
    files = [line.split('file="')[1].split('"')[0] for line in pvd.read_text().splitlines() if "file=" in line]
    assert len(files) == 3
    m = meshio.read(pvd.parent / files[1])
    assert m.points.shape == (ds.sizes["node"], 3)
    np.testing.assert_allclose(m.point_data["velocity"][:, 1], ds["snapshot_vy"].values[1])
    np.testing.assert_allclose(m.point_data["displacement"][:, 0], ds["snapshot_ux"].values[1])
    # driven bottom nodes sit exactly at the imposed displacement -10 m/s * t
    bottom = ds["node_y"].values == 0
    t1 = float(ds["snapshot_time"][1])
    assert np.allclose(ds["snapshot_uy"].values[1][bottom], -10.0 * t1, rtol=1e-12)


def test_existing_output_is_not_overwritten(written, tmp_path):
    out, _ = written
    before = out.read_bytes()
    with pytest.raises(FileExistsError, match="--force"):
        run(_with(snapshots={"times": [0.0, 5e-6, 10e-6]}), out=out)
    assert out.read_bytes() == before
    target = tmp_path / "x.nc"
    target.write_text("old")
    run(SMALL, out=target, overwrite=True)
    assert xr.open_dataset(target, engine="h5netcdf").sizes["region"] == 6


def test_failed_run_leaves_no_output(tmp_path, monkeypatch):
    out = tmp_path / "FEM.nc"

    def interrupted(n, n_steps):
        if n > 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run(SMALL, out=out, progress=interrupted)
    assert list(tmp_path.iterdir()) == []

    def broken_write(self, *a, **k):          # serialisation fails (the netCDF is made in memory)
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken_write)
    with pytest.raises(OSError, match="disk full"):
        run(_with(snapshots={"times": [5e-6]}), out=out)     # also no orphaned VTU series
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("new_fields", [True, False])
def test_a_forced_rewrite_replaces_the_old_run_whole_or_keeps_it_whole(tmp_path, monkeypatch,
                                                                       new_fields):
    # --force over a run with fields: if the new netCDF cannot be written, the old netCDF
    # stays, and so do the fields it points to (set aside, not deleted, until then). If it
    # succeeds, the old fields go with the old run, even when the new run writes none (they
    # would look like its own)
    out = tmp_path / "FEM.nc"
    run(_with(snapshots={"times": [5e-6]}), out=out)
    fdir = out.with_name("FEM_fields")
    before = out.read_bytes(), {p.name: p.read_bytes() for p in fdir.iterdir()}
    new = _with(snapshots={"times": [2e-6, 8e-6]}) if new_fields else _with()

    def broken_write(self, *a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken_write)
    with pytest.raises(OSError, match="disk full"):
        run(new, out=out, overwrite=True)
    assert out.read_bytes() == before[0]
    assert {p.name: p.read_bytes() for p in fdir.iterdir()} == before[1]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["FEM.nc", "FEM_fields"]
    monkeypatch.undo()
    ds = run(new, out=out, overwrite=True)                # and it can succeed
    if new_fields:
        assert len(list(fdir.glob("*.vtu"))) == 2
        assert sorted(p.name for p in tmp_path.iterdir()) == ["FEM.nc", "FEM_fields"]
    else:
        assert "fields_file" not in ds.attrs
        assert sorted(p.name for p in tmp_path.iterdir()) == ["FEM.nc"]


def test_a_fields_folder_with_no_run_behind_it_is_left_alone(tmp_path):
    orphan = tmp_path / "NEW_fields"
    orphan.mkdir()
    (orphan / "keep.txt").write_text("mine")
    run(_with(), out=tmp_path / "NEW.nc", overwrite=True)
    assert (orphan / "keep.txt").read_text() == "mine"


# ------------------------------------------------------------------ CLI

def _cli(*args, cwd):
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "continuum", *map(str, args)], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def test_cli_run_force_and_errors(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text("material: {rho: 2400, E: 20e9, nu: 0.18}\ngeometry: {W: 4e-3, L: 8e-3}\n"
                    "mesh: {h: 1e-3}\ntime: {t_end: 5e-6}\n")
    bad = tmp_path / "bad.yaml"
    bad.write_text("material: {rho: 2400, E: 20e9, nu: 0.18}\nmesh: {h: -1e-3}\n")
    out = tmp_path / "FEM.nc"

    r = _cli("run", bad, "-o", out, cwd=tmp_path)
    assert r.returncode == 2 and "mesh.h = -0.001" in r.stderr and not out.exists()

    r = _cli("run", tmp_path / "missing.yaml", "-o", out, cwd=tmp_path)
    assert r.returncode == 2 and "missing.yaml" in r.stderr and not out.exists()

    r = _cli("run", good, "-o", out, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stderr and out.exists()
    first = out.read_bytes()

    r = _cli("run", good, "-o", out, cwd=tmp_path)
    assert r.returncode == 2 and "--force" in r.stderr and out.read_bytes() == first

    r = _cli("run", good, "-o", out, "--force", "-q", cwd=tmp_path)
    assert r.returncode == 0 and r.stderr == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["FEM.nc", "bad.yaml", "good.yaml"]

    r = _cli("run", "--help", cwd=tmp_path)
    assert r.returncode == 0 and "--force" in r.stdout
    r = _cli("run", good, cwd=tmp_path)                  # missing -o
    assert r.returncode == 2
