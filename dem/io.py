"""Atomic netCDF output: write to a temporary file beside the target, then rename.

A failed or interrupted run therefore never leaves a complete-looking file, and an
existing file is only replaced when the caller says so.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import xarray as xr


class OutputExistsError(FileExistsError):
    pass


def check_target(path, overwrite=False) -> Path:
    path = Path(path)
    if path.exists() and not overwrite:
        raise OutputExistsError(f"output {path} exists; refusing to overwrite it "
                                "(pass --force / overwrite=True to replace it)")
    if not path.parent.exists():
        raise FileNotFoundError(f"output directory {path.parent} does not exist")
    return path


def write_netcdf(ds: xr.Dataset, path, overwrite=False) -> Path:
    """Write ``ds`` to ``path`` atomically (h5netcdf engine); every variable needs units."""
    path = check_target(path, overwrite)
    missing = [v for v in list(ds.data_vars) + list(ds.coords)
               if "units" not in ds[v].attrs or "long_name" not in ds[v].attrs]
    if missing:
        raise ValueError(f"variables without units/long_name: {missing}")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="h5netcdf", invalid_netcdf=False)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def read_netcdf(path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
