"""Structured triangle mesh of the column [0, W] x [0, L] (m).

``MeshTri.init_tensor`` on uniform node lines: each rectangle of size
hx x hy is split into two P1 triangles along the same diagonal. The
element size actually used is ``hx = W / nx``, ``hy = L / ny`` with
``nx = ceil(W / h)``, ``ny = ceil(L / h)``, so ``hx, hy <= h`` and the mesh
fits the column exactly.
"""
from __future__ import annotations

import math

import numpy as np
from skfem import MeshTri

from common.errors import ConfigError

from .config import defaults as _defaults

DEFAULT_H = _defaults()["mesh"]["h"]   # m, the schema's mesh.h (continuum/schemas/run.json)
MAX_NODES = 4_000_000   # refuse meshes that would not fit a workstation's memory


def divisions(length: float, h: float) -> int:
    """Number of elements of size <= h along ``length`` (tolerant to round-off)."""
    return max(1, math.ceil(length / h * (1.0 - 1e-12)))


def validate_h(h, W: float, L: float) -> float:
    """Check the requested element size ``h`` (m) against the column; return it."""
    if isinstance(h, bool) or not isinstance(h, (int, float, np.floating)) or not math.isfinite(h):
        raise ConfigError("mesh.h", h, "a finite positive length in m")
    if not h > 0:
        raise ConfigError("mesh.h", h, "a positive length in m (element size)")
    if h > min(W, L):
        raise ConfigError("mesh.h", h, f"at most the column width W = {W!r} m and length "
                          f"L = {L!r} m (at least one element across)")
    n_nodes = (divisions(W, h) + 1) * (divisions(L, h) + 1)
    if n_nodes > MAX_NODES:
        raise ConfigError("mesh.h", h, f"coarse enough to give at most {MAX_NODES} nodes "
                          f"(this h gives {n_nodes:.4g}, for W = {W:.4g} m and L = {L:.4g} m)")
    return float(h)


def column(W: float, L: float, h: float = DEFAULT_H) -> MeshTri:
    """P1 triangle mesh of [0, W] x [0, L] with element size at most ``h`` (all m)."""
    for name, val in (("geometry.W", W), ("geometry.L", L)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating)) \
                or not (math.isfinite(val) and val > 0):
            raise ConfigError(name, val, "a finite positive length in m")
    h = validate_h(h, W, L)
    x = np.linspace(0.0, W, divisions(W, h) + 1)
    y = np.linspace(0.0, L, divisions(L, h) + 1)
    return MeshTri.init_tensor(x, y)


def spacing(mesh: MeshTri) -> tuple[float, float]:
    """(hx, hy) in m of a mesh made by :func:`column`."""
    xs = np.unique(mesh.p[0])
    ys = np.unique(mesh.p[1])
    return float(np.diff(xs).max()), float(np.diff(ys).max())
