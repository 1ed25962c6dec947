"""Interrupts and full disks, for real: a SIGINT/SIGTERM mid-run and a write that does not
fit leave no file behind, print one line and no traceback, and exit with their status."""
import errno
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from common import io as cio
from common.errors import DiskFullError
from helpers import default_sigint

ROOT = Path(__file__).resolve().parent.parent
OLD = b"an earlier result that must survive\n"
TINY = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
        "bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 6}}],
        "time": {"t_end": 2.0e-6}, "output": {"interval": 1.0e-6, "progress": False}}


def _env():
    return dict(os.environ, PYTHONDONTWRITEBYTECODE="1",
                PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))


def _start(module, cfg_path, out, log, extra=()):
    return subprocess.Popen([sys.executable, "-m", module, "run", str(cfg_path), "-o", str(out), *extra],
                            stdout=subprocess.DEVNULL, stderr=log, env=_env(), cwd=ROOT,
                            preexec_fn=default_sigint)


def _wait_for(path, marker, proc, timeout=120):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if marker in path.read_text(errors="replace"):
            return
        if proc.poll() is not None:
            raise AssertionError(f"finished before {marker!r}: {path.read_text()}")
        time.sleep(0.1)
    proc.kill()
    raise AssertionError(f"no {marker!r} within {timeout} s")


@pytest.mark.parametrize("sig, status, word", [(signal.SIGINT, 130, "interrupted (SIGINT) at step"),
                                               (signal.SIGTERM, 143, "terminated (SIGTERM) at step")],
                         ids=["sigint", "sigterm"])
def test_dem_signal_mid_run_leaves_nothing(tmp_path, sig, status, word):
    cfg = {**TINY, "time": {"t_end": 0.05}, "output": {"interval": 1.0e-6, "progress": True}}
    p = tmp_path / "long.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / "run.nc").write_bytes(OLD)
    log = tmp_path / "stderr.txt"
    with log.open("w") as fh:
        proc = _start("dem", p, out_dir / "run.nc", fh, ["--force"])
        _wait_for(log, "elapsed", proc)              # the progress bar: the loop is running
        proc.send_signal(sig)
        proc.wait(timeout=60)
    err = log.read_text()
    assert proc.returncode == status, err
    last = err.strip().splitlines()[-1].split("\r")[-1]
    assert word in last and "time.t_end = 0.05 s" in last and "no output was written" in last, err
    assert "Traceback" not in err
    assert sorted(q.name for q in out_dir.iterdir()) == ["run.nc"]
    assert (out_dir / "run.nc").read_bytes() == OLD


def test_fem_sigint_mid_run_leaves_nothing(tmp_path):
    cfg = {"material": {"rho": 2400.0, "E": 20.0e9, "nu": 0.18}, "geometry": {"W": 4e-3, "L": 0.1},
           "mesh": {"h": 2.5e-4}, "time": {"t_end": 1e-2, "dt_method": "gershgorin"},
           "snapshots": {"times": [1e-3]}}
    p = tmp_path / "fem.yaml"
    p.write_text(yaml.safe_dump(cfg))
    log = tmp_path / "stderr.txt"
    with log.open("w") as fh:
        proc = _start("continuum", p, tmp_path / "FEM.nc", fh)
        _wait_for(log, "continuum: step", proc)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)
    err = log.read_text()
    assert proc.returncode == 130, err
    assert "interrupted (SIGINT) at step" in err.strip().splitlines()[-1] and "Traceback" not in err
    assert sorted(q.name for q in tmp_path.iterdir()) == ["fem.yaml", "stderr.txt"]


def _tiny_cfg(tmp_path):
    p = tmp_path / "tiny.yaml"
    p.write_text(yaml.safe_dump(TINY))
    return p


def test_file_size_limit_is_a_named_error_and_leaves_nothing(tmp_path):
    """Under RLIMIT_FSIZE the write fails with EFBIG (SIGXFSZ is ignored, so no kill and
    no core dump): one named error with the bytes needed, exit 2, no temporary file."""
    p = _tiny_cfg(tmp_path)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    limit = 16 * 1024

    def cap():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    r = subprocess.run([sys.executable, "-m", "dem", "run", str(p), "-o", str(out_dir / "run.nc")],
                       capture_output=True, text=True, env=_env(), cwd=ROOT, preexec_fn=cap, timeout=300)
    assert r.returncode == 2, r.stderr
    assert "not enough space" in r.stderr and "needs" in r.stderr and "File too large" in r.stderr
    assert "Traceback" not in r.stderr and "HDF5" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert list(out_dir.iterdir()) == []


@pytest.fixture
def tiny_tmpfs(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mnt = tmp_path / "small"
    mnt.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)], capture_output=True)
    if r.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr!r}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", str(mnt)], check=True)


def test_full_disk_is_a_named_error_with_needed_and_available_bytes(tmp_path, tiny_tmpfs):
    p = _tiny_cfg(tmp_path)
    r = subprocess.run([sys.executable, "-m", "dem", "run", str(p), "-o", str(tiny_tmpfs / "run.nc")],
                       capture_output=True, text=True, env=_env(), cwd=ROOT, timeout=300)
    assert r.returncode == 2, r.stderr
    assert "not enough space" in r.stderr and "bytes available" in r.stderr
    assert "Traceback" not in r.stderr and "HDF5" not in r.stderr
    assert list(tiny_tmpfs.iterdir()) == []


def test_read_only_folder_is_refused_before_the_run(tmp_path, tiny_tmpfs):
    subprocess.run(["mount", "-o", "remount,ro", str(tiny_tmpfs)], check=True)
    p = _tiny_cfg(tmp_path)
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, "-m", "dem", "run", str(p), "-o", str(tiny_tmpfs / "run.nc")],
                       capture_output=True, text=True, env=_env(), cwd=ROOT, timeout=300)
    assert r.returncode == 2, r.stderr
    assert "is not writable" in r.stderr and "Read-only file system" in r.stderr
    assert "Traceback" not in r.stderr and time.monotonic() - t0 < 60


def _ds():
    return xr.Dataset({"a": ("x", np.arange(1000.0), {"units": "m", "long_name": "a"})},
                      coords={"x": ("x", np.arange(1000), {"units": "1", "long_name": "x"})})


def test_enospc_midway_removes_the_temporary_file(tmp_path, monkeypatch):
    real = os.write
    calls = []

    def short_then_full(fd, data):
        calls.append(len(data))
        if len(calls) == 1:
            return real(fd, bytes(data[:100]))
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "write", short_then_full)
    (tmp_path / "o.nc").write_bytes(OLD)
    with pytest.raises(DiskFullError, match=r"needs \d+ bytes.*No space left on device after 100 bytes"):
        cio.write_netcdf(_ds(), tmp_path / "o.nc", overwrite=True)
    assert sorted(q.name for q in tmp_path.iterdir()) == ["o.nc"]
    assert (tmp_path / "o.nc").read_bytes() == OLD


def test_space_check_before_writing(tmp_path, monkeypatch):
    monkeypatch.setattr(cio, "free_bytes", lambda folder: 1000)
    with pytest.raises(DiskFullError, match=r"needs \d+ bytes, 1000 bytes available"):
        cio.write_netcdf(_ds(), tmp_path / "o.nc")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.undo()
    cio.write_netcdf(_ds(), tmp_path / "o.nc")
    assert cio.read_netcdf(tmp_path / "o.nc")["a"].values.sum() == np.arange(1000.0).sum()
