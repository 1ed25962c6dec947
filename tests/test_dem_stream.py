"""Streamed output (dem.stream): the same file as the in-memory path, nothing left when
interrupted, and output.stream / stream_threshold decide when it is used."""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from common import io as cio
from dem import assembly, simulate, stream
from dem.config import ConfigError, output_bytes, resolve
from helpers import default_sigint

ROOT = Path(__file__).resolve().parent.parent
NX, NY = 10, 12
# crack growth (events: a dimension known only at the end), contacts, repeated snapshots
CFG = {"bonds": {"cutoff_gap": 2.5e-4, "fracture": "grow", "surface_energy": 0.05},
       "contacts": {"enabled": True},
       "drive": [{"select": {"lowest": NX}, "components": ["vx", "vy", "omega"],
                  "history": {"shape": "square", "velocity": [5.0, 40.0], "duration": 3e-6}}],
       "time": {"t_end": 2e-5},
       "output": {"interval": 2e-7, "snapshots": [0.0, 3e-6, 3e-6, 1e-5, 2e-5], "progress": False}}


def _model():
    return simulate.build(CFG, assembly.hex_lattice(NX, NY, 1e-3, 1e-4))


def _bytes_per_sample():
    return 8 * (2 * 6 + 11)


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    folder = tmp_path_factory.mktemp("stream")
    mem = stream.run_to_file(*_model(), folder / "memory.nc", stream=False)
    # buffers of 7 history samples: many segments, boundaries everywhere; snapshots are
    # written field by field around their steps (two of them at one step)
    st = stream.run_to_file(*_model(), folder / "streamed.nc", stream=True,
                            buffer=7 * _bytes_per_sample())
    return folder, mem, st


def test_streamed_file_is_identical_to_the_in_memory_one(pair):
    folder, mem_attrs, st_attrs = pair
    a = cio.read_netcdf(folder / "memory.nc")
    b = cio.read_netcdf(folder / "streamed.nc")
    assert a.sizes["time"] > 100 and a.sizes["snapshot"] == 5 and a.sizes["event"] > 0
    assert dict(a.sizes) == dict(b.sizes)
    assert float(np.abs(a.vy).max()) > 1.0 and not np.isnan(a.vy.values).any()
    assert a.identical(b)                 # every value, name, dimension and attribute
    assert set(a.coords) == set(b.coords) == {"time", "region", "snapshot_time"}
    assert mem_attrs == st_attrs == a.attrs
    # the streamed file is chunked and grows along time, snapshot (and event)
    assert set(b.encoding["unlimited_dims"]) == {"time", "snapshot", "event"}
    assert b.snapshot_x.encoding["chunksizes"] == (1, NX * NY)


def test_streamed_run_is_the_same_run(pair):
    """The run itself does not depend on the segmenting: final state and energy balance."""
    folder = pair[0]
    b = cio.read_netcdf(folder / "streamed.nc")
    ref = simulate.simulate(CFG, assembly.hex_lattice(NX, NY, 1e-3, 1e-4))
    for name in ("final_x", "final_y", "vy", "energy_total", "event_time", "snapshot_vy"):
        assert np.array_equal(ref[name].values, b[name].values), name


def test_fracture_off_streamed_in_row_blocks_is_the_in_memory_file(tmp_path, monkeypatch):
    """Fracture off: the bond loop tracks the Griffith measure, converted to the peak ratio on
    output; the final variables (strided views of the state) are written in blocks of 7 rows."""
    import copy
    cfg = copy.deepcopy(CFG)
    cfg["bonds"].update(fracture="off", intact_fraction=0.6)
    cfg["output"]["snapshots"] = [1e-5]
    monkeypatch.setattr(stream, "ROW_CHUNK", 7)
    lattice = lambda: assembly.hex_lattice(NX, NY, 1e-3, 1e-4)
    stream.run_to_file(*simulate.build(cfg, lattice()), tmp_path / "memory.nc", stream=False)
    stream.run_to_file(*simulate.build(cfg, lattice()), tmp_path / "streamed.nc", stream=True)
    a = cio.read_netcdf(tmp_path / "memory.nc")
    b = cio.read_netcdf(tmp_path / "streamed.nc")
    assert a.identical(b) and a.sizes["bond"] > 7 * 10 and a.sizes["particle"] > 7 * 10
    assert b.bond_peak_ratio.max() > 0 and b.bond_peak_ratio.attrs["units"] == "1"


def test_interrupted_streamed_run_leaves_no_file(tmp_path, monkeypatch):
    old = b"an earlier result\n"
    target = tmp_path / "run.nc"
    target.write_bytes(old)
    calls = []
    real = simulate.advance_to

    def interrupted(*args, **kw):
        calls.append(1)
        if len(calls) == 3:
            assert len(list(tmp_path.glob(".run.nc.*.tmp"))) == 1   # the file was being written
            raise KeyboardInterrupt
        return real(*args, **kw)

    monkeypatch.setattr(simulate, "advance_to", interrupted)
    with pytest.raises(KeyboardInterrupt):
        stream.run_to_file(*_model(), target, overwrite=True, stream=True,
                           buffer=7 * _bytes_per_sample())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.nc"]
    assert target.read_bytes() == old


def test_sigint_mid_streamed_cli_run_leaves_nothing(tmp_path):
    cfg = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
           "bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 6}}],
           "time": {"t_end": 0.05}, "output": {"interval": 1.0e-6, "progress": True, "stream": True}}
    p = tmp_path / "long.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out = tmp_path / "out"
    out.mkdir()
    log = tmp_path / "stderr.txt"
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    with log.open("w") as fh:
        proc = subprocess.Popen([sys.executable, "-m", "dem", "run", str(p), "-o", str(out / "run.nc")],
                                stdout=subprocess.DEVNULL, stderr=fh, env=env, cwd=ROOT,
                                preexec_fn=default_sigint)
        t0 = time.monotonic()
        while "elapsed" not in log.read_text(errors="replace"):
            assert proc.poll() is None and time.monotonic() - t0 < 120, log.read_text()
            time.sleep(0.1)
        assert len(list(out.iterdir())) == 1          # the temporary file, being written
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    err = log.read_text()
    assert proc.returncode == 130, err
    assert "no output was written" in err and "Traceback" not in err
    assert list(out.iterdir()) == []


def test_cli_streams_by_the_config(tmp_path):
    cfg = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
           "bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 6}}],
           "time": {"t_end": 2e-5}, "output": {"interval": 1.0e-7, "stream": True}}
    p = tmp_path / "s.yaml"
    p.write_text(yaml.safe_dump(cfg))
    r = subprocess.run([sys.executable, "-m", "dem", "run", str(p), "-o", str(tmp_path / "s.nc"), "-q"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    ds = cio.read_netcdf(tmp_path / "s.nc")
    assert set(ds.encoding["unlimited_dims"]) == {"time", "snapshot", "event"}
    assert ds.sizes["time"] > 100 and ds.attrs["param.output.stream"] == "true"


def test_auto_streams_above_the_threshold():
    n, nb = 120, 340
    cfg = resolve({"time": {"t_end": 2e-5}, "output": {"interval": 2e-7}})
    size = output_bytes(cfg, n, nb)
    assert size == 8 * (101 * (2 * 6 + 16))
    below = resolve({**cfg, "output": {**cfg["output"], "stream_threshold": size}})
    above = resolve({**cfg, "output": {**cfg["output"], "stream_threshold": size - 1}})
    assert not stream.streams(below, n, nb) and stream.streams(above, n, nb)
    assert stream.streams(resolve({**cfg, "output": {**cfg["output"], "stream": True}}), n, nb)
    assert not stream.streams(resolve({**cfg, "output": {**cfg["output"], "stream": False,
                                                         "stream_threshold": 1}}), n, nb)
    assert resolve({})["output"]["stream"] == "auto"          # the schema's default
    with pytest.raises(ConfigError, match="output.stream = 'yes'"):
        resolve({"output": {"stream": "yes"}})
    with pytest.raises(ConfigError, match="output.stream_threshold"):
        resolve({"output": {"stream_threshold": 0}})
