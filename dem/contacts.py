"""Particle-particle contacts as in TRUBAL (Cundall 1987): linear springs + Coulomb.

Normal force F_n = k_n * overlap (repulsive only); shear force updated incrementally
from the relative tangential velocity of the contact points, F_s <- F_s - k_s v_t dt,
capped at mu F_n (sliding). All per unit depth (k in N/m per m). Contacts are found
with a cell list (periodic in x) every step; a contact's shear force is carried over
while the pair stays in contact, matched by the sorted pair key.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kernels import pair_branch, pair_frame

# contact energy / dissipation slots
C_ENERGY, C_SLIP = 0, 1


@njit(cache=True, inline="always")
def _add_if_touching(pos, radius, width, i, j, out_i, out_j, count):
    """Append (i, j) to out_i/out_j if the discs overlap; the new count, -1 on overflow."""
    dx, dy = pair_branch(pos, i, j, width)
    rs = radius[i] + radius[j]
    if dx * dx + dy * dy < rs * rs:
        if count >= out_i.size:
            return -1
        out_i[count] = i
        out_j[count] = j
        return count + 1
    return count


@njit(cache=True)
def _touching_pairs(pos, radius, width, out_i, out_j):
    """Fill out_i/out_j with touching pairs (i < j); returns the count (-1 on overflow)."""
    n = pos.shape[0]
    rmax = 0.0
    ymin = np.inf
    ymax = -np.inf
    for p in range(n):
        rmax = max(rmax, radius[p])
        ymin = min(ymin, pos[p, 1])
        ymax = max(ymax, pos[p, 1])
    cs = 2.0 * rmax
    nyc = int((ymax - ymin) / cs) + 1
    nxc = int(width / cs) if width > 0.0 else 1
    count = 0
    if nxc < 3 or n < 32:
        for i in range(n):
            for j in range(i + 1, n):
                count = _add_if_touching(pos, radius, width, i, j, out_i, out_j, count)
                if count < 0:
                    return -1
        return count
    csx = width / nxc
    head = -np.ones(nxc * nyc, dtype=np.int64)
    nxt = -np.ones(n, dtype=np.int64)
    cx = np.empty(n, dtype=np.int64)
    cy = np.empty(n, dtype=np.int64)
    for p in range(n):
        x = pos[p, 0] - width * math.floor(pos[p, 0] / width)
        cx[p] = min(int(x / csx), nxc - 1)
        cy[p] = min(int((pos[p, 1] - ymin) / cs), nyc - 1)
        c = cy[p] * nxc + cx[p]
        nxt[p] = head[c]
        head[c] = p
    for i in range(n):
        for ddy in range(-1, 2):
            yy = cy[i] + ddy
            if yy < 0 or yy >= nyc:
                continue
            for ddx in range(-1, 2):
                xx = (cx[i] + ddx) % nxc
                j = head[yy * nxc + xx]
                while j >= 0:
                    if j > i:
                        count = _add_if_touching(pos, radius, width, i, j, out_i, out_j, count)
                        if count < 0:
                            return -1
                    j = nxt[j]
    return count


@njit(cache=True)
def update(pos, vel, omega, radius, width, dt, kn, ks, mu, c_i, c_j, c_fs, n_c, force,
           moment, acc):
    """Find contacts, carry over shear forces, add contact forces to force/moment.

    c_i, c_j, c_fs, n_c[0]: the contact list (sorted by pair key), updated in place.
    acc[C_ENERGY] is set to the stored contact energy; acc[C_SLIP] accumulates the
    work dissipated by sliding. Returns -1 if the contact buffer overflowed.
    """
    n = pos.shape[0]
    cap = c_i.size
    new_i = np.empty(cap, dtype=np.int64)
    new_j = np.empty(cap, dtype=np.int64)
    m = _touching_pairs(pos, radius, width, new_i, new_j)
    if m < 0:
        return -1
    keys = new_i[:m] * n + new_j[:m]
    order = np.argsort(keys)
    old_n = n_c[0]
    old_keys = c_i[:old_n] * n + c_j[:old_n]
    old_fs = c_fs[:old_n].copy()
    acc[C_ENERGY] = 0.0
    k_old = 0
    for k in range(m):
        idx = order[k]
        key = keys[idx]
        while k_old < old_n and old_keys[k_old] < key:
            k_old += 1
        fs = old_fs[k_old] if (k_old < old_n and old_keys[k_old] == key) else 0.0
        i = new_i[idx]
        j = new_j[idx]
        _, _, L, nx, ny = pair_frame(pos, i, j, width)
        tx = -ny
        ty = nx
        overlap = radius[i] + radius[j] - L
        fn = kn * overlap
        vt = ((vel[j, 0] - vel[i, 0]) * tx + (vel[j, 1] - vel[i, 1]) * ty
              - (omega[i] * radius[i] + omega[j] * radius[j]))
        fs = fs - ks * vt * dt if ks > 0.0 else 0.0
        cap_f = mu * fn
        if abs(fs) > cap_f:
            trial = abs(fs)
            fs = math.copysign(cap_f, fs)
            acc[C_SLIP] += cap_f * (trial - cap_f) / ks
        fx = fn * nx + fs * tx
        fy = fn * ny + fs * ty
        force[j, 0] += fx
        force[j, 1] += fy
        force[i, 0] -= fx
        force[i, 1] -= fy
        moment[i] -= radius[i] * fs
        moment[j] -= radius[j] * fs
        acc[C_ENERGY] += 0.5 * fn * overlap + (0.5 * fs * fs / ks if ks > 0.0 else 0.0)
        c_i[k] = i
        c_j[k] = j
        c_fs[k] = fs
    n_c[0] = m
    return 0
