"""Continuum outputs: the ParaView VTU series of the snapshots.

The netCDF itself is written with :func:`common.io.write_netcdf` (atomic, no-clobber),
the code version comes from :func:`common.provenance.code_version`.
"""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from common.errors import OutputExistsError

__all__ = ["OutputExistsError", "fields_dir_for", "write_vtu_series"]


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
