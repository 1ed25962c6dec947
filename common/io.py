"""Atomic netCDF output: never a half-written file, never a silent overwrite.

``write_netcdf`` serialises the dataset to memory first (so HDF5 never writes to a full
disk itself), checks the free space with ``os.statvfs``, writes the bytes to a temporary
file beside the target, checks the write, ``fsync``s it and only then publishes it under
its final name: ``os.link`` (atomic, refuses a file that appeared meanwhile) or
``os.replace`` when overwriting. On any failure or interrupt the temporary file is removed.

``StreamedNetCDF`` gives the same guarantees to a file written while a run goes: its
skeleton (every variable, the growing dimensions at length 0, chunked) is written under
a temporary name beside the target, the series are appended chunk by chunk, and only
``finish`` (which writes the final values and attributes, checks the lengths and
``fsync``s) publishes it under its final name. An exception or interrupt before then
removes the temporary file; a killed process (SIGKILL, a lost node) leaves only a hidden
``.NAME.<pid>@<host>.*.tmp``, never a file under the final name, and the next write of the same
target on that host removes it once its process is gone (``_clear_stale``).

``read_netcdf`` is the one reader of intermediate files: a truncated or corrupt file, or one
without a variable the caller needs, raises :class:`InputFileError` naming the file and what is
wrong with it (the workflow's job entry, ``common.job``, adds the command that remakes it).
"""
from __future__ import annotations

import errno
import os
import socket
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from .errors import DiskFullError, NamedError, OutputError, OutputExistsError

__all__ = ["OutputError", "OutputExistsError", "DiskFullError", "InputFileError", "check_target",
           "write_netcdf", "write_bytes_atomic", "read_netcdf", "read_parts", "StreamedNetCDF"]


class InputFileError(NamedError, OSError):
    """An input file is unreadable (truncated, corrupt, not netCDF) or lacks a variable."""

    def __init__(self, path, problem: str):
        super().__init__(f"input {path} {problem}; it was not used and nothing was written")
        self.path, self.problem = str(path), problem

_MARGIN = 64 * 1024          # bytes kept free beyond the file (filesystem metadata)
_KEPT = f" (and {_MARGIN} bytes more are kept free for the filesystem's own use)"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_target(path, overwrite=False, inputs=()) -> Path:
    """Fail early (before a run) if ``path`` may not or cannot be written: it exists (and
    ``overwrite`` is false), is a directory, is one of the run's ``inputs`` (its config
    file, an assembly file: never replaced, even with ``overwrite``), or its folder is
    missing or not writable."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"output {path} is a directory; give a file name such as {path / 'run.nc'}")
    for src in inputs:
        if src is not None and path.exists() and Path(src).exists() and os.path.samefile(path, src):
            raise OutputError(f"output {path} is the input file {src} of this run; refusing to "
                              "write over it (also with --force); choose another -o")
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


def _tmp_prefix(path: Path) -> str:
    """``.NAME.<pid>@<host>.``: whose temporary file it is, so that a stale one can be told."""
    return f".{path.name}.{os.getpid()}@{socket.gethostname()}."


def _clear_stale(path: Path):
    """Remove ``path``'s temporary siblings left by a killed writer: those of this host whose
    process is gone. A live writer's (this host) and other hosts' (a shared folder) are kept."""
    host = socket.gethostname()
    try:
        names = os.listdir(path.parent)
    except OSError:
        return
    for name in names:
        if not (name.startswith(f".{path.name}.") and name.endswith(".tmp")):
            continue
        owner = name[len(path.name) + 2:-len(".tmp")].rsplit(".", 1)[0]   # drop mkstemp's part
        pid, _, where = owner.partition("@")
        if where != host or not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
            continue                     # alive: another writer of the same target
        except ProcessLookupError:
            pass
        except PermissionError:          # alive, another user's
            continue
        try:
            os.unlink(path.parent / name)
        except OSError:
            pass


def free_bytes(folder) -> int | None:
    try:
        st = os.statvfs(folder)
    except OSError:                      # pragma: no cover - platforms without statvfs
        return None
    return st.f_bavail * st.f_frsize


def write_bytes_atomic(data: bytes, path, overwrite=False) -> Path:
    """Publish ``data`` as ``path``: space check, temporary sibling, write, fsync, rename."""
    path = check_target(path, overwrite)
    _clear_stale(path)
    need = len(data)
    avail = free_bytes(path.parent)
    if avail is not None and need + _MARGIN > avail:
        raise DiskFullError(path, need, avail, _KEPT if need <= avail else "")
    fd, tmp = tempfile.mkstemp(prefix=_tmp_prefix(path), suffix=".tmp", dir=path.parent)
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
        _publish(tmp, path, overwrite)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _check_units(ds: xr.Dataset):
    missing = [v for v in list(ds.data_vars) + list(ds.coords)
               if "units" not in ds[v].attrs or "long_name" not in ds[v].attrs]
    if missing:
        raise ValueError(f"variables without units/long_name: {missing}")


def _publish(tmp: str, path: Path, overwrite: bool):
    """Give the finished temporary file ``tmp`` its final name (atomic; no silent overwrite)."""
    os.chmod(tmp, 0o666 & ~_umask())     # mkstemp makes 0600; a result is an ordinary file
    if overwrite:
        os.replace(tmp, path)
        return
    try:
        os.link(tmp, path)
    except FileExistsError:
        raise OutputExistsError(path) from None
    except OSError:                 # pragma: no cover - filesystems without hard links
        if path.exists():
            raise OutputExistsError(path) from None
        os.replace(tmp, path)


def write_netcdf(ds: xr.Dataset, path, overwrite=False) -> Path:
    """Write ``ds`` to ``path`` atomically (h5netcdf); every variable and coordinate must
    carry ``units`` and ``long_name``. See the module docstring for the guarantees."""
    path = check_target(path, overwrite)
    _check_units(ds)
    data = ds.to_netcdf(engine="h5netcdf", invalid_netcdf=False)
    return write_bytes_atomic(data, path, overwrite)


def read_netcdf(path, needs=()) -> xr.Dataset:
    """The netCDF file ``path``, loaded. A missing, truncated or corrupt file, or one without
    one of the variables ``needs``, raises :class:`InputFileError` naming it (no h5py traceback)."""
    path = Path(path)
    if not path.is_file():
        raise InputFileError(path, "does not exist" if not path.exists() else "is not a file")
    size = path.stat().st_size
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except (OSError, ValueError, KeyError, RuntimeError) as exc:
        why = " ".join(str(exc).split()) or type(exc).__name__
        raise InputFileError(path, f"({size} bytes) is not a readable netCDF file: it is truncated "
                             f"or corrupt ({why[:300]})") from None
    missing = [v for v in needs if v not in ds.variables]
    if missing:
        raise InputFileError(path, f"lacks the variable{'s' if len(missing) > 1 else ''} "
                             f"{', '.join(missing)} (it has {', '.join(sorted(map(str, ds.data_vars)))})")
    return ds


def read_parts(paths, needs=()) -> list:
    """Files that are parts of one dataset (a sweep's batches): each read with
    :func:`read_netcdf`, and each must hold every variable any of them holds (and ``needs``),
    so that a part written by other code or damaged is named, not silently filled with NaN."""
    parts = [read_netcdf(p, needs) for p in paths]
    every = set().union(*(set(map(str, d.variables)) for d in parts)) if parts else set()
    for p, d in zip(paths, parts):
        missing = sorted(every - set(map(str, d.variables)))
        if missing:
            raise InputFileError(p, f"lacks the variable{'s' if len(missing) > 1 else ''} "
                                 f"{', '.join(missing)} that the other parts have")
    return parts


class StreamedNetCDF:
    """A netCDF file written as a run goes, published atomically by ``finish``.

    ``skeleton``: the Dataset with every variable, the ``grow`` dimensions at length 0;
    ``grow`` maps each dimension appended to during the run (``append``) to its chunk
    length, ``late`` each dimension whose length is known only at ``finish`` (the other
    dimensions of such variables are chunked at most ``row_chunk`` long).
    ``need``: the expected size in bytes (checked against the free space). Use as a
    context manager: leaving it without ``finish`` (an exception, an interrupt) removes
    the temporary file.
    """

    def __init__(self, path, skeleton: xr.Dataset, grow: dict, late: dict | None = None,
                 overwrite=False, need=0, row_chunk=1 << 17):
        import h5netcdf
        self.path, self.overwrite = check_target(path, overwrite), overwrite
        _check_units(skeleton)
        _clear_stale(self.path)
        avail = free_bytes(self.path.parent)
        if avail is not None and need + _MARGIN > avail:
            raise DiskFullError(self.path, int(need), avail, _KEPT if need <= avail else "")
        self.grow, self.row_chunk = dict(grow), row_chunk
        chunk = {**(late or {}), **self.grow}
        enc = {}
        for name, v in skeleton.variables.items():
            if any(d in chunk for d in v.dims):
                enc[name] = {"chunksizes": tuple(chunk[d] if d in chunk else
                                                 max(1, min(v.sizes[d], row_chunk)) for d in v.dims)}
        fd, self.tmp = tempfile.mkstemp(prefix=_tmp_prefix(self.path), suffix=".tmp",
                                        dir=self.path.parent)
        os.close(fd)
        self._f = None
        try:
            skeleton.to_netcdf(self.tmp, engine="h5netcdf", unlimited_dims=list(chunk),
                               encoding=enc)
            self._f = h5netcdf.File(self.tmp, "a")
        except BaseException:
            self._discard()
            raise

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if self._f is not None or os.path.exists(self.tmp):
            self._discard()
        return False

    def _discard(self):
        if self._f is not None:
            try:
                self._f.close()
            except Exception:           # pragma: no cover - the file is removed anyway
                pass
            self._f = None
        if os.path.exists(self.tmp):
            os.unlink(self.tmp)

    def _write(self, name, start, values):
        v = self._f.variables[name]
        values = np.asarray(values)
        dim = v.dimensions[0]
        end = start + values.shape[0]
        if dim in self.grow and self._f.dimensions[dim].size < end:
            self._f.resize_dimension(dim, end)
        try:
            v[start:end] = values
        except OSError as exc:
            if getattr(exc, "errno", None) in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT):
                raise DiskFullError(self.path, 0, free_bytes(self.path.parent),
                                    f" ({exc.strerror})") from None
            raise

    def append(self, start: dict, data: dict):
        """Write ``data`` {name: array} at ``start[dim]`` along each variable's first
        (growing) dimension."""
        for name, values in data.items():
            self._write(name, start[self._f.variables[name].dimensions[0]], values)

    def finish(self, final: xr.Dataset, sizes: dict) -> Path:
        """Write ``final``'s variables that do not grow and its attributes, check that each
        growing dimension reached ``sizes[dim]``, fsync and publish. Returns the path."""
        _check_units(final)
        f = self._f
        for dim, n in sizes.items():
            if f.dimensions[dim].size != n:
                raise OutputError(f"output {self.path}: {dim} has {f.dimensions[dim].size} of "
                                  f"{n} entries; nothing was written")
        for name, v in final.variables.items():
            if any(d in self.grow for d in v.dims):
                continue
            for d in v.dims:               # e.g. fracture events: known only at the end
                if f.dimensions[d].size != v.sizes[d]:
                    if f.dimensions[d].isunlimited():
                        f.resize_dimension(d, v.sizes[d])
                    else:
                        raise OutputError(f"output {self.path}: {name} changed its shape; nothing "
                                          "was written")
            vals = v.values
            if vals.ndim and vals.shape[0] > self.row_chunk:
                # in blocks of rows: a strided view (final_x, a bond-table column) is copied by
                # h5py, and whole it would be a bond-sized copy at the run's memory peak
                for a in range(0, vals.shape[0], self.row_chunk):
                    f.variables[name][a:a + self.row_chunk] = vals[a:a + self.row_chunk]
            else:
                f.variables[name][...] = vals
        for key in list(f.attrs):
            if key not in final.attrs and not key.startswith("_"):
                del f.attrs[key]
        for key, val in final.attrs.items():
            f.attrs[key] = val
        f.close()
        self._f = None
        fd = os.open(self.tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        _publish(self.tmp, self.path, self.overwrite)
        if os.path.exists(self.tmp):
            os.unlink(self.tmp)
        return self.path
