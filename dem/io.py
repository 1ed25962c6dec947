"""Atomic netCDF output: write to a temporary file beside the target, then publish it.

A failed or interrupted run therefore never leaves a complete-looking file, and an
existing file is only replaced when the caller says so. Shared by ``dem`` and
``continuum``.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr


class OutputExistsError(FileExistsError):
    """The output exists and overwriting was not requested."""

    def __init__(self, path):
        super().__init__(f"output {path} exists; refusing to overwrite it "
                         "(pass --force / overwrite=True to replace it)")
        self.path = path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_target(path, overwrite=False) -> Path:
    """Fail early (before a run) if ``path`` exists and may not be replaced."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise OutputExistsError(path)
    if not path.parent.is_dir():
        raise FileNotFoundError(f"output directory {path.parent} does not exist")
    return path


def write_netcdf(ds: xr.Dataset, path, overwrite=False) -> Path:
    """Write ``ds`` to ``path`` atomically (h5netcdf engine); every variable needs units.

    Every data variable and coordinate must carry ``units`` and ``long_name``. The
    file is written to a temporary file in the same directory and appears under its
    final name only when complete: ``os.link`` for a no-clobber publish (atomic; fails
    if ``path`` appeared meanwhile), ``os.replace`` when overwriting. On any failure
    or interrupt the temporary file is removed.
    """
    path = check_target(path, overwrite)
    missing = [v for v in list(ds.data_vars) + list(ds.coords)
               if "units" not in ds[v].attrs or "long_name" not in ds[v].attrs]
    if missing:
        raise ValueError(f"variables without units/long_name: {missing}")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())     # mkstemp makes 0600; a result file is an ordinary file
    try:
        ds.to_netcdf(tmp, engine="h5netcdf", invalid_netcdf=False)
        if overwrite:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)
            except FileExistsError:
                raise OutputExistsError(path) from None
            except OSError:                 # pragma: no cover - filesystems without hard links
                if path.exists():
                    raise OutputExistsError(path) from None
                os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def read_netcdf(path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
