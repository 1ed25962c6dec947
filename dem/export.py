"""ParaView export of assemblies and bond networks (VTK XML .vtu via meshio, .pvd series).

Layout of a VTU written here:

* points: the disc centres (x, y, 0) in m, in assembly order, so point k is disc k;
* cells: one ``vertex`` cell per disc, then one ``line`` cell per drawn bond;
* point data: ``radius`` (m), ``velocity`` (m/s, 3 components, z = 0), ``omega``
  (rad/s), ``disc`` (index), plus any arrays passed in ``point_data``;
* cell data: ``bond`` (index into the (i, j) arrays given; -1 on vertex cells) and
  ``gap`` (surface gap of the bond in m; 0 on vertex cells).

Bonds across the periodic x boundary would draw as lines spanning the whole sample,
so by default (``periodic="skip"``) they are left out (``dem.assembly.crosses_boundary``
tells which; the ``bond`` cell data of the lines left maps back to the full list).
``periodic="split"`` instead draws each as two
half-bonds ending at a ghost point beyond each side (x < 0 or x > width); ghost
points follow the discs in the point list, with ``disc = -1`` and ``radius = 0``.
In ParaView, glyph the points by ``radius`` (Glyph filter, sphere, scale array
radius, scale factor 2) to see the discs, and ``Threshold`` on ``disc >= 0`` to drop
ghost points.
"""
from __future__ import annotations

import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from .assembly import Assembly, branch_vector, crosses_boundary


def _mesh(assembly: Assembly, i, j, pos=None, vel=None, omega=None, point_data=None,
          periodic="skip") -> meshio.Mesh:
    if periodic not in ("skip", "split"):
        raise ValueError(f"export: periodic = {periodic!r}: use 'skip' or 'split'")
    n = assembly.n
    i = np.asarray(i, dtype=np.int64).ravel()
    j = np.asarray(j, dtype=np.int64).ravel()
    if i.shape != j.shape:
        raise ValueError(f"export: i has {i.size} entries and j {j.size}")
    if i.size and (min(i.min(), j.min()) < 0 or max(i.max(), j.max()) >= n):
        raise ValueError(f"export: bond index outside 0..{n - 1}")
    pos = assembly.pos if pos is None else np.asarray(pos, dtype=float).reshape(n, 2)
    vel = assembly.vel if vel is None else np.asarray(vel, dtype=float).reshape(n, 2)
    omega = assembly.omega if omega is None else np.asarray(omega, dtype=float).reshape(n)
    moved = assembly if pos is assembly.pos else Assembly(pos, assembly.radius, assembly.width)
    b = branch_vector(moved, i, j) if i.size else np.zeros((0, 2))
    gap = np.hypot(b[:, 0], b[:, 1]) - assembly.radius[i] - assembly.radius[j]
    cross = crosses_boundary(moved, i, j) if i.size else np.zeros(0, bool)
    keep = np.flatnonzero(~cross)
    lines = [np.column_stack([i[keep], j[keep]])]
    bond_id = [keep]
    pts = [pos]
    n_ghost = 0
    if periodic == "split" and cross.any():
        c = np.flatnonzero(cross)
        ghost_j = pos[i[c]] + b[c]          # image of j next to i (outside the frame)
        ghost_i = pos[j[c]] - b[c]          # image of i next to j
        gi = n + np.arange(c.size)
        gj = n + c.size + np.arange(c.size)
        pts += [ghost_j, ghost_i]
        lines += [np.column_stack([i[c], gi]), np.column_stack([gj, j[c]])]
        bond_id += [c, c]
        n_ghost = 2 * c.size
    pts = np.vstack(pts)
    npts = pts.shape[0]
    points = np.column_stack([pts, np.zeros(npts)])
    line_cells = np.vstack(lines).astype(np.int64) if lines else np.zeros((0, 2), np.int64)
    bond_id = np.concatenate(bond_id).astype(np.int64)

    def pad(a, fill=0.0):
        a = np.asarray(a, dtype=float)
        extra = np.full((n_ghost,) + a.shape[1:], fill)
        return np.concatenate([a, extra]) if n_ghost else a

    pdata = {
        "disc": np.concatenate([np.arange(n), np.full(n_ghost, -1)]).astype(np.int64),
        "radius": pad(assembly.radius),
        "velocity": pad(np.column_stack([vel, np.zeros(n)])),
        "omega": pad(omega),
    }
    for name, arr in (point_data or {}).items():
        arr = np.asarray(arr)
        if arr.shape[0] != n:
            raise ValueError(f"export: point_data[{name!r}] has {arr.shape[0]} values, need N = {n}")
        pdata[name] = pad(arr.astype(float), np.nan)
    cells = [("vertex", np.arange(n, dtype=np.int64).reshape(-1, 1))]
    cdata = {"bond": [np.full(n, -1, np.int64)], "gap": [np.zeros(n)]}
    if line_cells.shape[0]:
        cells.append(("line", line_cells))
        cdata["bond"].append(bond_id)
        cdata["gap"].append(gap[bond_id])
    return meshio.Mesh(points, cells, point_data=pdata, cell_data=cdata)


def assembly_vtu(path, assembly: Assembly, i, j, point_data=None, periodic: str = "skip",
                 pos=None, vel=None, omega=None) -> Path:
    """Write discs as points (vertex cells) and bonds (i, j) as line cells to ``path`` (.vtu).

    ``pos``, ``vel``, ``omega`` override the assembly's arrays (a later state of the same
    discs); ``point_data`` adds named (N,) or (N, k) arrays. See the module docstring for
    the layout and the periodic-boundary options. Returns the path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mesh = _mesh(assembly, i, j, pos, vel, omega, point_data, periodic)
    meshio.write(path, mesh, file_format="vtu")
    return path


def write_pvd(path, files, times) -> Path:
    """A ParaView collection listing ``files`` (paths) at ``times`` (s), relative to the pvd."""
    path = Path(path)
    times = np.asarray(times, dtype=float).ravel()
    if len(files) != times.size:
        raise ValueError(f"write_pvd: {len(files)} files but {times.size} times")
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">',
             "  <Collection>"]
    for f, t in zip(files, times):
        rel = os.path.relpath(Path(f).resolve(), path.resolve().parent)
        lines.append(f'    <DataSet timestep="{float(t)!r}" group="" part="0" file={quoteattr(rel)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines))
    return path


def snapshot_series(stem, assembly: Assembly, i, j, times, velocities, positions=None,
                    omegas=None, point_data=None, periodic: str = "skip") -> Path:
    """One VTU per time, ``<stem>_0000.vtu`` ..., and ``<stem>.pvd`` listing them with times.

    times      (T,) s
    velocities (T, N, 2) m/s
    positions  optional (T, N, 2) m (default: the assembly's positions throughout)
    omegas     optional (T, N) rad/s
    point_data optional {name: (T, N) array}
    Returns the .pvd path.
    """
    stem = Path(stem)
    times = np.asarray(times, dtype=float).ravel()
    n = assembly.n
    velocities = np.asarray(velocities, dtype=float)
    if velocities.shape != (times.size, n, 2):
        raise ValueError(f"snapshot_series: velocities shape {velocities.shape}, need "
                         f"({times.size}, {n}, 2)")
    if positions is not None:
        positions = np.asarray(positions, dtype=float)
        if positions.shape != (times.size, n, 2):
            raise ValueError(f"snapshot_series: positions shape {positions.shape}, need "
                             f"({times.size}, {n}, 2)")
    if omegas is not None:
        omegas = np.asarray(omegas, dtype=float)
        if omegas.shape != (times.size, n):
            raise ValueError(f"snapshot_series: omegas shape {omegas.shape}, need ({times.size}, {n})")
    files = []
    digits = max(4, len(str(max(times.size - 1, 0))))
    for k in range(times.size):
        f = stem.parent / f"{stem.name}_{k:0{digits}d}.vtu"
        pdata = {name: np.asarray(arr)[k] for name, arr in (point_data or {}).items()}
        assembly_vtu(f, assembly, i, j, pdata, periodic,
                     pos=None if positions is None else positions[k], vel=velocities[k],
                     omega=None if omegas is None else omegas[k])
        files.append(f)
    return write_pvd(stem.parent / (stem.name + ".pvd"), files, times)


def run_snapshots(stem, ds) -> Path:
    """VTU series (+ .pvd) of a run Dataset's snapshots: positions and velocities per disc."""
    from .plots import run_assembly
    a = run_assembly(ds)
    vel = np.stack([ds["snapshot_vx"].values, ds["snapshot_vy"].values], axis=-1)
    pos = np.stack([ds["snapshot_x"].values, ds["snapshot_y"].values], axis=-1)
    return snapshot_series(stem, a, ds["bond_i"].values, ds["bond_j"].values,
                           ds["snapshot_time"].values, vel, positions=pos,
                           omegas=ds["snapshot_omega"].values)
