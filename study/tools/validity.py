"""Validity of one sweep point: is the bond network a rigid solid from the driven layer to the
free surface, so that a wave speed is a property of it?

* discs with no bond, number of bonded clusters (``dem.topology``);
* whether a cluster connects the driven layer to the free surface (the top discs, within two
  radii of the highest disc top);
* floppy modes: zero eigenvalues of the linearised stiffness (3 dofs per disc: translations and
  rotation, Trent's bonds carry normal, shear and bending stiffness) restricted to the spanning
  cluster with the driven discs held. Holding the driven layer removes the rigid-body modes, so
  every zero eigenvalue left is a mechanism. (A pebble game would be needed for central-force
  networks; with bending bonds the rank of K answers the question directly.)
* the mechanical coordination: bonds per disc on the load-bearing backbone, the spanning
  cluster pruned of dead ends;
* the share of all discs on the rigid spanning cluster: if less than ``min_rigid_fraction``,
  the sample has fallen apart and its "speed" would be that of a fragment.

A point that fails any test gets NaN speeds and the reason (``reason``), never a number.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from dem import system as _sys
from dem import topology

ZERO_TOL = 1e-10  # omega^2 / largest omega^2 below this is a zero mode


def free_surface(pos, radius) -> np.ndarray:
    """Indices of the discs whose top lies within two (largest) radii of the highest top."""
    top = pos[:, 1] + radius
    return np.flatnonzero(top >= top.max() - 2.0 * radius.max())


def floppy_modes(model, state, mask, held) -> int:
    """Zero modes of the stiffness of a built column (``dem.simulate.build``) at ``state``,
    restricted to the discs of ``mask`` with ``held`` held (boolean masks over the discs).

    K is mass-normalised (M^-1/2 K M^-1/2, eigenvalues omega^2) so that translations (N/m)
    and rotations (N m/rad) are compared on one scale."""
    mass, inertia = model.mass, model.inertia
    K = _sys.linear_stiffness(state.pos, model.width, model.bonds).tocsr()
    free = np.asarray(mask, bool) & ~np.asarray(held, bool)
    dofs = np.flatnonzero(np.repeat(free, 3))
    if dofs.size == 0:
        return 0
    s = 1.0 / np.sqrt(np.column_stack([mass, mass, inertia]).ravel()[dofs])
    A = sp.diags(s) @ K[dofs][:, dofs] @ sp.diags(s)
    scale = float(abs(A).sum(axis=1).max())            # >= the largest omega^2 (Gershgorin)
    if dofs.size >= 50:
        # shift-invert Lanczos finds the smallest eigenvalue; if it is clearly positive the
        # cluster is rigid. (Krylov methods see a degenerate eigenvalue once, so a count of
        # zero modes needs the dense spectrum below.) Fixed start vector: reproducible.
        v0 = np.random.default_rng(0).standard_normal(dofs.size)
        low = spla.eigsh(A.tocsc(), k=1, sigma=-1e-6 * scale, which="LM",
                         return_eigenvectors=False, v0=v0)
        if low.min() >= ZERO_TOL * scale:
            return 0
    w = np.linalg.eigvalsh(A.toarray())
    return int(np.count_nonzero(w < ZERO_TOL * scale))


def assess(model, state, min_rigid_fraction=0.9) -> dict:
    """The rigidity record of the bond network of a built column (``dem.simulate.build``) at
    ``state`` (its disc positions), the driven layer being the model's driven discs."""
    pos, radius, table = state.pos, model.radius, model.bonds
    n = radius.size
    i, j = np.asarray(table.i), np.asarray(table.j)
    active = np.asarray(table.active, bool) if hasattr(table, "active") else np.ones(i.size, bool)
    i, j = i[active], j[active]
    driven = np.asarray(model.driven) >= 0
    deg = topology.degree(n, i, j)
    span = topology.spanning(n, i, j, np.flatnonzero(driven), free_surface(pos, radius))
    rec = {"n_particles": int(n), "n_bonds": int(i.size), "coordination": 2.0 * i.size / n if n else 0.0,
           "detached": int(np.count_nonzero(deg == 0)), "clusters": topology.n_clusters(n, i, j),
           "spanning": bool(span.any()), "rigid_fraction": float(span.mean()) if n else 0.0,
           "floppy_modes": 0, "backbone_discs": 0, "mechanical_coordination": float("nan")}
    if not span.any():
        rec.update(valid=False, reason="no bonded path from the driven layer to the free surface")
        return rec
    rec["floppy_modes"] = floppy_modes(model, state, span, driven)
    bb = topology.backbone(n, i, j, span, keep=np.flatnonzero(driven & span))
    rec["backbone_discs"] = int(bb.sum())
    rec["mechanical_coordination"] = topology.coordination_of(n, i, j, bb)
    if rec["floppy_modes"]:
        rec.update(valid=False, reason=f"{rec['floppy_modes']} floppy modes in the spanning cluster "
                                       "with the driven layer held (not rigid)")
    elif rec["rigid_fraction"] < min_rigid_fraction:
        rec.update(valid=False, reason=(
            f"fallen apart: only {100 * rec['rigid_fraction']:.1f} % of the discs on the rigid cluster "
            f"spanning driven layer to free surface (< {100 * min_rigid_fraction:.0f} %); "
            f"{rec['detached']} discs without a bond, {rec['clusters']} bonded clusters"))
    else:
        rec.update(valid=True, reason="")
    return rec
