"""CLI and config errors: named fields, no partial or overwritten outputs, full records."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from common import io as dio
from common.errors import ConfigError
from dem.config import load, resolve

HEX = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4},
       "drive": [{"select": {"lowest": 6}}],
       "time": {"t_end": 2.0e-5}, "output": {"interval": 1.0e-6, "progress": False}}


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "dem", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def _write(tmp_path, cfg, name="run.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(cfg))
    return p


def test_run_writes_a_complete_record(tmp_path):
    cfg = _write(tmp_path, HEX)
    out = tmp_path / "run.nc"
    r = _cli("run", str(cfg), "-o", str(out))
    assert r.returncode == 0, r.stderr
    ds = dio.read_netcdf(out)
    for v in list(ds.data_vars) + list(ds.coords):
        assert ds[v].attrs.get("units") and ds[v].attrs.get("long_name"), v
    rec = json.loads(ds.attrs["config_json"])
    assert rec == load(cfg)          # the full resolved parameter set, defaults included
    assert ds.attrs["code_version"].startswith("bondwave")
    assert ds.sizes["bond"] == 3 * 6 * 8 - 2 * 6
    # an existing output is never silently replaced
    before = out.read_bytes()
    r = _cli("run", str(cfg), "-o", str(out))
    assert r.returncode == 2 and "exists" in r.stderr
    assert out.read_bytes() == before


@pytest.mark.parametrize("patch,field,words", [
    ({"bonds": {"alpha": 1.5}}, "bonds.alpha", "1.5"),
    ({"bonds": {"alpha": 0.9, "intact_fractoin": 0.9}}, "bonds", "intact_fractoin"),
    ({"damping": {"type": "viscous"}}, "damping.type", "rayleigh"),
    ({"time": {"t_end": -1.0}}, "time.t_end", "-1.0"),
    ({"time": {"dt": 1.0}}, "time.dt", "critical"),
])
def test_bad_config_named_error_and_no_output(tmp_path, patch, field, words):
    cfg = json.loads(json.dumps(HEX))
    for k, v in patch.items():
        cfg[k] = {**cfg.get(k, {}), **v}
    out = tmp_path / "bad.nc"
    r = _cli("run", str(_write(tmp_path, cfg)), "-o", str(out))
    assert r.returncode == 2
    assert field in r.stderr and words in r.stderr, r.stderr
    assert not out.exists()
    assert not list(tmp_path.glob("*.tmp"))


def test_missing_config_file(tmp_path):
    r = _cli("run", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "x.nc"))
    assert r.returncode == 2 and "does not exist" in r.stderr


def test_yaml_floats_and_include(tmp_path):
    (tmp_path / "base.yaml").write_text("bonds:\n  modulus: 5.5e10\n  alpha: 0.5\n")
    (tmp_path / "top.yaml").write_text("include: base.yaml\nbonds:\n  alpha: 0.7\n")
    cfg = load(tmp_path / "top.yaml")
    assert cfg["bonds"]["modulus"] == 5.5e10 and cfg["bonds"]["alpha"] == 0.7


def test_interrupted_write_leaves_nothing(tmp_path, monkeypatch):
    import xarray as xr
    ds = xr.Dataset({"a": ("x", np.arange(3.0), {"units": "m", "long_name": "a"})},
                    coords={"x": ("x", np.arange(3), {"units": "1", "long_name": "x"})})

    def boom(self, *a, **k):
        raise KeyboardInterrupt
    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(KeyboardInterrupt):
        dio.write_netcdf(ds, tmp_path / "o.nc")
    assert list(tmp_path.iterdir()) == []


def test_python_api_config_errors():
    with pytest.raises(ConfigError, match="bonds.poisson"):
        resolve({"bonds": {"poisson": 0.5}})
    with pytest.raises(ConfigError, match=r"drive\[0\]\.select"):
        resolve({"drive": [{"select": {"lowest": 0}}]})


def test_homogenise_cli(tmp_path):
    cfg = _write(tmp_path, HEX)
    out = tmp_path / "moduli.nc"
    r = _cli("homogenise", str(cfg), "-o", str(out))
    assert r.returncode == 0, r.stderr
    ds = dio.read_netcdf(out)
    assert float(ds["M"]) > 0 and float(ds["c_static"]) > 0
    assert json.loads(ds.attrs["config_json"])["assembly"]["source"] == "hex"


def test_same_config_same_numbers_across_processes(tmp_path):
    """A random 90-disc packing (large enough for the Lanczos dt path) run twice in two
    processes gives identical files' numbers."""
    cfg = {"assembly": {"source": "random", "random": {"n": 90, "length": 1.2e-2}}, "seed": 3,
           "drive": [{"select": {"lowest": 6}}],
           "time": {"t_end": 2.0e-5}, "output": {"interval": 1.0e-6, "progress": False}}
    p = _write(tmp_path, cfg)
    outs = [tmp_path / "a.nc", tmp_path / "b.nc"]
    for o in outs:
        r = _cli("run", str(p), "-o", str(o))
        assert r.returncode == 0, r.stderr
    a, b = (dio.read_netcdf(o) for o in outs)
    assert a.attrs["dt"] == b.attrs["dt"]
    for v in ("vy", "energy_total", "final_x", "bond_kn"):
        np.testing.assert_array_equal(a[v].values, b[v].values)
