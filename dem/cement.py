"""Where the cement of neighbouring bonds on one disc would overlap (SI units).

A bond of half-width alpha covers, on disc a, the arc |w| <= asin(alpha R_min / R_a) about
its line of centres (Fig. 1; R_min the smaller radius of the pair, see dem.bonds). Two bonds
of disc a whose lines of centres are an angle dphi apart claim the same cement when their
arcs overlap:

    asin(alpha R_min1 / R_a) + asin(alpha R_min2 / R_a) > dphi.

Trent's fibre model integrates each bond's lens on its own, so an overlap counts the same
cement twice. :func:`alpha_max` is the largest alpha for which no two bonds of any disc
overlap; :func:`overlap_fraction` the share of angularly adjacent bond pairs that overlap at a
given alpha.
"""
from __future__ import annotations

import math

import numpy as np


def _adjacent_pairs(n, i, j, d, radius):
    """Per disc, its bonds sorted by direction and each angularly adjacent pair:
    (disc, angle between them, R_min of the first bond, R_min of the second)."""
    i = np.asarray(i, np.int64)
    j = np.asarray(j, np.int64)
    d = np.asarray(d, float)
    owner = np.concatenate([i, j])
    ang = np.concatenate([np.arctan2(d[:, 1], d[:, 0]), np.arctan2(-d[:, 1], -d[:, 0])])
    rmin = np.tile(np.minimum(radius[i], radius[j]), 2)
    order = np.lexsort((ang, owner))
    owner, ang, rmin = owner[order], ang[order], rmin[order]
    disc, dphi, r1, r2 = [], [], [], []
    starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
    ends = np.r_[starts[1:], owner.size]
    for s, e in zip(starts, ends):
        if e - s < 2:
            continue
        a = ang[s:e]
        gaps = np.diff(np.r_[a, a[0] + 2 * math.pi])        # includes the wrap-around pair
        if e - s == 2:
            gaps = gaps[:1]                                  # two bonds: one pair, the smaller angle
            gaps = np.minimum(gaps, 2 * math.pi - gaps)
        nxt = np.r_[np.arange(s + 1, e), s][: gaps.size]
        disc.append(np.full(gaps.size, owner[s]))
        dphi.append(gaps)
        r1.append(rmin[s:e][: gaps.size])
        r2.append(rmin[nxt])
    if not disc:
        z = np.zeros(0)
        return z.astype(np.int64), z, z, z
    return (np.concatenate(disc), np.concatenate(dphi), np.concatenate(r1), np.concatenate(r2))


def _claimed(alpha, r1, r2, ra):
    return (np.arcsin(np.minimum(1.0, alpha * r1 / ra)) + np.arcsin(np.minimum(1.0, alpha * r2 / ra)))


def overlap_fraction(i, j, d, radius, alpha) -> float:
    """Share of angularly adjacent bond pairs (over all discs) whose cement overlaps at alpha.

    i, j: bonded disc indices; d: (nb, 2) branch vectors x_j - x_i (minimum image);
    radius: (N,) radii, m. NaN when no disc has two bonds.
    """
    radius = np.asarray(radius, float)
    disc, dphi, r1, r2 = _adjacent_pairs(radius.size, i, j, d, radius)
    if disc.size == 0:
        return math.nan
    return float(np.mean(_claimed(alpha, r1, r2, radius[disc]) > dphi))


def alpha_max(i, j, d, radius) -> float:
    """Largest bond half-width alpha (<= 1) at which no two bonds of a disc share cement.

    Solved per adjacent pair by bisection of the monotone claimed angle; 1.0 when no pair
    limits it (every disc has at most one bond, or its bonds are far apart).
    """
    radius = np.asarray(radius, float)
    disc, dphi, r1, r2 = _adjacent_pairs(radius.size, i, j, d, radius)
    if disc.size == 0:
        return 1.0
    ra = radius[disc]
    lo = np.zeros(disc.size)
    hi = np.ones(disc.size)
    ok1 = _claimed(1.0, r1, r2, ra) <= dphi
    for _ in range(60):                                      # 2^-60: far below any use
        mid = 0.5 * (lo + hi)
        fits = _claimed(mid, r1, r2, ra) <= dphi
        lo = np.where(fits, mid, lo)
        hi = np.where(fits, hi, mid)
    return float(np.min(np.where(ok1, 1.0, lo)))


def network_alpha_max(pos, width, i, j, radius) -> float:
    """:func:`alpha_max` of a built bond network (positions, periodic width; 0: not periodic)."""
    from .geometry import branch
    return alpha_max(i, j, branch(np.asarray(pos, float), float(width), np.asarray(i), np.asarray(j)), radius)


def network_overlap_fraction(pos, width, i, j, radius, alpha) -> float:
    """:func:`overlap_fraction` of a built bond network at half-width ``alpha``."""
    from .geometry import branch
    d = branch(np.asarray(pos, float), float(width), np.asarray(i), np.asarray(j))
    return overlap_fraction(i, j, d, radius, alpha)
