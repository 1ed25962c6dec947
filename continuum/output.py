"""Writing results: one netCDF per run (atomic), a ParaView VTU series, code version."""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np


class OutputExistsError(FileExistsError):
    """The output exists and overwriting was not requested."""

    def __init__(self, path):
        super().__init__(f"output {str(path)!r} exists; pass overwrite=True (CLI: --force) to replace it")
        self.path = path


@lru_cache(maxsize=1)
def code_version() -> dict:
    """``{"dem_version", "git_describe", "code_version"}``; "unknown" where unavailable."""
    try:
        import dem
        dem_version = str(getattr(dem, "__version__", "unknown"))
    except Exception:  # pragma: no cover - dem is part of the project
        dem_version = "unknown"
    git = "unknown"
    try:
        env = dict(os.environ, GIT_OPTIONAL_LOCKS="0")  # read-only: do not refresh the index
        res = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=Path(__file__).parent,
                             capture_output=True, text=True, timeout=5, env=env)
        if res.returncode == 0 and res.stdout.strip():
            git = res.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        pass
    code = dem_version if git == "unknown" else f"{dem_version}+git.{git}"
    return {"dem_version": dem_version, "git_describe": git, "code_version": code}


def check_target(path, overwrite: bool) -> Path:
    """Fail early (before a run) if ``path`` exists and may not be replaced."""
    path = Path(path)
    if path.exists() and not overwrite:
        raise OutputExistsError(path)
    if not path.parent.is_dir():
        raise FileNotFoundError(f"output directory {str(path.parent)!r} does not exist")
    return path


def write_netcdf(ds, path, overwrite: bool = False) -> Path:
    """Write ``ds`` to ``path`` via a temporary file in the same directory.

    The file appears under its final name only when complete (``os.link`` for a
    no-clobber publish, ``os.replace`` when overwriting); on any failure or
    interrupt the temporary file is removed.
    """
    path = check_target(path, overwrite)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".tmp", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="h5netcdf")
        if overwrite:
            os.replace(tmp, path)
        else:
            try:
                os.link(tmp, path)          # atomic, fails if path appeared meanwhile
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


def fields_dir_for(path) -> Path:
    """``FEM.nc`` -> ``FEM_fields`` (a directory holding ``FEM.pvd`` and the VTU files)."""
    path = Path(path)
    return path.with_name(path.stem + "_fields")


def write_vtu_series(directory, stem: str, points: np.ndarray, triangles: np.ndarray,
                     times: np.ndarray, point_data: list[dict], overwrite: bool = False) -> Path:
    """A ParaView time series: ``directory/stem.pvd`` + ``directory/stem_NNNN.vtu``.

    ``points`` (N, 2) m; ``triangles`` (C, 3); ``point_data[k]`` maps names to
    (N, 2) vectors (padded to 3 components so ParaView can warp/glyph them).
    Built in a temporary sibling directory and renamed into place.
    """
    import meshio

    directory = Path(directory)
    if directory.exists() and not overwrite:
        raise OutputExistsError(directory)
    tmp = Path(tempfile.mkdtemp(prefix=directory.name + ".tmp", dir=directory.parent))
    try:
        pts = np.column_stack([points, np.zeros(len(points))])
        entries = []
        for k, (t, data) in enumerate(zip(times, point_data)):
            name = f"{stem}_{k:04d}.vtu"
            pdata = {key: np.column_stack([val, np.zeros(len(val))]) for key, val in data.items()}
            meshio.write(tmp / name, meshio.Mesh(pts, [("triangle", triangles)], point_data=pdata))
            entries.append(f'    <DataSet timestep="{float(t):.9e}" part="0" file="{name}"/>')
        (tmp / f"{stem}.pvd").write_text(
            '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
            + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
        old = None
        if directory.exists():
            old = Path(tempfile.mkdtemp(prefix=directory.name + ".old", dir=directory.parent))
            os.replace(directory, old / "d")
        os.replace(tmp, directory)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
    return directory / f"{stem}.pvd"
