"""Atomic netCDF output: never a half-written file, never a silent overwrite.

``write_netcdf`` serialises the dataset to memory first (so HDF5 never writes to a full
disk itself), checks the free space with ``os.statvfs``, writes the bytes to a temporary
file beside the target, checks the write, ``fsync``s it and only then publishes it under
its final name: ``os.link`` (atomic, refuses a file that appeared meanwhile) or
``os.replace`` when overwriting. On any failure or interrupt the temporary file is removed.
"""
from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path

import xarray as xr

from .errors import DiskFullError, OutputError, OutputExistsError

__all__ = ["OutputError", "OutputExistsError", "DiskFullError", "check_target",
           "write_netcdf", "write_bytes_atomic", "read_netcdf"]

_MARGIN = 64 * 1024          # bytes kept free beyond the file (filesystem metadata)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_target(path, overwrite=False) -> Path:
    """Fail early (before a run) if ``path`` may not or cannot be written: it exists (and
    ``overwrite`` is false), is a directory, or its folder is missing or not writable."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"output {path} is a directory; give a file name such as {path / 'run.nc'}")
    if path.exists() and not overwrite:
        raise OutputExistsError(path)
    folder = path.parent
    if not folder.is_dir():
        raise OutputError(f"output {path}: folder {folder} does not exist; create it first")
    try:                                 # the real test (root ignores permission bits; a
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=folder)
    except OSError as exc:               # read-only mount refuses even root)
        raise OutputError(f"output {path}: folder {folder} is not writable ({exc.strerror}); "
                          "choose another -o") from None
    os.close(fd)
    os.unlink(probe)
    return path


def free_bytes(folder) -> int | None:
    try:
        st = os.statvfs(folder)
    except OSError:                      # pragma: no cover - platforms without statvfs
        return None
    return st.f_bavail * st.f_frsize


def write_bytes_atomic(data: bytes, path, overwrite=False) -> Path:
    """Publish ``data`` as ``path``: space check, temporary sibling, write, fsync, rename."""
    path = check_target(path, overwrite)
    need = len(data)
    avail = free_bytes(path.parent)
    if avail is not None and need + _MARGIN > avail:
        raise DiskFullError(path, need, avail)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        try:
            view = memoryview(data)
            done = 0
            while done < need:
                done += os.write(fd, view[done:])
            os.fsync(fd)
        except OSError as exc:
            if exc.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT):
                raise DiskFullError(path, need, free_bytes(path.parent),
                                    f" ({exc.strerror} after {done} bytes)") from None
            raise OutputError(f"output {path}: writing failed ({exc.strerror}); nothing was written") from None
        finally:
            os.close(fd)
        if os.path.getsize(tmp) != need:
            raise OutputError(f"output {path}: wrote {os.path.getsize(tmp)} of {need} bytes; nothing was written")
        os.chmod(tmp, 0o666 & ~_umask())     # mkstemp makes 0600; a result is an ordinary file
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


def write_netcdf(ds: xr.Dataset, path, overwrite=False) -> Path:
    """Write ``ds`` to ``path`` atomically (h5netcdf); every variable and coordinate must
    carry ``units`` and ``long_name``. See the module docstring for the guarantees."""
    path = check_target(path, overwrite)
    missing = [v for v in list(ds.data_vars) + list(ds.coords)
               if "units" not in ds[v].attrs or "long_name" not in ds[v].attrs]
    if missing:
        raise ValueError(f"variables without units/long_name: {missing}")
    data = ds.to_netcdf(engine="h5netcdf", invalid_netcdf=False)
    return write_bytes_atomic(data, path, overwrite)


def read_netcdf(path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()
