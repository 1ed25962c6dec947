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
def wrap_period(x, width):
    """x wrapped into the period [0, width) (m); unchanged if width <= 0.

    Inside [0, width) (every disc but one that has just crossed the side) it returns x itself,
    which is what the formula gives there (x / width rounds below 1, so the floor is 0),
    without its division."""
    if width > 0.0 and not (0.0 <= x < width):
        x -= width * math.floor(x / width)
    return x


@njit(cache=True)
def wrap_periods(x, width):
    """``wrap_period`` on every element of the array x, in place; returns x."""
    for k in range(x.size):
        x[k] = wrap_period(x[k], width)
    return x


@njit(cache=True)
def wrap_angle(x):
    """Map an angle to (-pi, pi].

    |x| <= 1 rad (a bond's rotations, but for a rest direction near +-pi) returns x itself,
    which is what the formula gives there (the floor is 0), without its division."""
    if -1.0 <= x <= 1.0:
        return x
    return x - 2.0 * math.pi * math.floor((x + math.pi) / (2.0 * math.pi))


# |cross| < CHORD_SERIES * dot: the chord turned by less than atan(1/8) = 7.1 deg, where the
# series of atan to z^19 is exact to round-off (the first term left out is z^21 / 21 < 4e-20 z).
# In the Fig. 8 run the median turn of a bond is 0.007 rad, and 99.5 % of its bond-steps turn
# by less than that bound.
CHORD_SERIES = 1.0 / 8.0
# 1, -1/3, 1/5, ..., -1/19: the series' coefficients (a polynomial in z^2)
_A3, _A5, _A7, _A9, _A11 = -1.0 / 3.0, 1.0 / 5.0, -1.0 / 7.0, 1.0 / 9.0, -1.0 / 11.0
_A13, _A15, _A17, _A19 = 1.0 / 13.0, -1.0 / 15.0, 1.0 / 17.0, -1.0 / 19.0


@njit(cache=True)
def chord_rotation(dx, dy, dx0, dy0):
    """Angle (rad, in (-pi, pi]) from the reference branch (dx0, dy0) to the branch (dx, dy).

    atan2(d0 x d, d0 . d): zero to the bit when d == d0 (the two products are the same), and
    as accurate as atan2(dy, dx) - atan2(dy0, dx0) (both err by about 1e-16 rad). For a chord
    turned by less than 7.1 deg (nearly every bond of a wave run) it is the series of atan(z),
    z = cross / dot, without the atan2 call, which took a quarter of the bond loop's time."""
    s = dx0 * dy - dy0 * dx
    c = dx0 * dx + dy0 * dy
    if abs(s) < CHORD_SERIES * c:
        z = s / c
        z2 = z * z
        z4 = z2 * z2
        z8 = z4 * z4
        # Estrin's scheme: the same polynomial in a shallower chain of operations than Horner's
        q0 = (1.0 + _A3 * z2) + z4 * (_A5 + _A7 * z2)
        q1 = (_A9 + _A11 * z2) + z4 * (_A13 + _A15 * z2)
        return z * (q0 + z8 * (q1 + z8 * (_A17 + _A19 * z2)))
    return math.atan2(s, c)


@njit(cache=True)
def pair_branch(pos, i, j, width):
    """Minimum-image branch vector x_j - x_i as scalars (dx, dy)."""
    return min_image(pos[j, 0] - pos[i, 0], width), pos[j, 1] - pos[i, 1]


@njit(cache=True)
def branch_length(dx, dy):
    """Length of a branch vector (m): the one formula, so that a bond built at a configuration
    measures its own length there to the bit (no stretch at rest)."""
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def pair_frame(pos, i, j, width):
    """(dx, dy, L, nx, ny): branch vector i -> j, its length and unit normal.

    The tangent is t = (-ny, nx). Scalars only (no allocation): for the hot loops.
    """
    dx, dy = pair_branch(pos, i, j, width)
    L = branch_length(dx, dy)
    return dx, dy, L, dx / L, dy / L


@njit(cache=True)
def branch_lengths(d):
    """branch_length of each row of d (n, 2): (n,)."""
    out = np.empty(d.shape[0])
    for b in range(d.shape[0]):
        out[b] = branch_length(d[b, 0], d[b, 1])
    return out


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
