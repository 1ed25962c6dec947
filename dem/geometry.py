"""The periodic cell's geometry: the one minimum-image rule, and branch vectors built on it.

The cell is periodic in x with period ``width`` (m); ``width = 0`` means not periodic.
Everything that measures a separation (bonds, contacts, the assembly generator, the
stiffness matrix, homogenisation) goes through :func:`min_image`.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def min_image(dx, width):
    """Nearest periodic image of a separation dx along x (m); unchanged if width <= 0.

    |dx| < width / 4 (every bond and contact but those across the boundary) returns dx
    itself, which is what the formula gives there (the floor is 0), without its division."""
    if width > 0.0 and not abs(dx) < 0.25 * width:
        dx -= width * math.floor(dx / width + 0.5)
    return dx


@njit(cache=True)
def wrap_angle(x):
    """Map an angle to (-pi, pi].

    |x| <= 1 rad (a bond's rotations, but for a rest direction near +-pi) returns x itself,
    which is what the formula gives there (the floor is 0), without its division."""
    if -1.0 <= x <= 1.0:
        return x
    return x - 2.0 * math.pi * math.floor((x + math.pi) / (2.0 * math.pi))


@njit(cache=True)
def pair_branch(pos, i, j, width):
    """Minimum-image branch vector x_j - x_i as scalars (dx, dy)."""
    return min_image(pos[j, 0] - pos[i, 0], width), pos[j, 1] - pos[i, 1]


@njit(cache=True)
def pair_frame(pos, i, j, width):
    """(dx, dy, L, nx, ny): branch vector i -> j, its length and unit normal.

    The tangent is t = (-ny, nx). Scalars only (no allocation): for the hot loops.
    """
    dx, dy = pair_branch(pos, i, j, width)
    L = math.sqrt(dx * dx + dy * dy)
    return dx, dy, L, dx / L, dy / L


@njit(cache=True)
def _branches(pos, width, i, j, out):
    for b in range(i.size):
        dx, dy = pair_branch(pos, i[b], j[b], width)
        out[b, 0] = dx
        out[b, 1] = dy
    return out


def branch(pos, width, i, j) -> np.ndarray:
    """Minimum-image branch vectors x_j - x_i for index arrays i, j of any (equal) shape: (..., 2)."""
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    i, j = np.broadcast_arrays(np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64))
    shape = i.shape
    i = np.ascontiguousarray(i).ravel()
    j = np.ascontiguousarray(j).ravel()
    out = _branches(pos, float(width), i, j, np.empty((i.size, 2)))
    return out.reshape(shape + (2,))
