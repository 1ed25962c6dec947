"""Particle-particle contacts as in TRUBAL (Cundall 1987): linear springs + Coulomb.

Three parts, each its own function:

* neighbour search: a Verlet list of candidate pairs closer than R_i + R_j + skin, from
  a cell list (periodic in x); rebuilt only when the two largest displacements since
  the last build add up to more than the skin, so no touching pair is ever missed;
* shear-history carry-over: a candidate keeps its shear force while it stays in
  contact; on a rebuild the forces move to the new list by the sorted pair key;
* the Cundall-Strack law: F_n = k_n * overlap (repulsive only), F_s <- F_s - k_s v_t dt
  capped at mu F_n (sliding). The law's pass is skipped in a step where no candidate can
  touch: none touched in the last pass, and the two largest displacements since the rebuild
  add up to less than half the smallest surface gap among the candidates at the rebuild
  (``can_touch``). Skipping it changes no number: the pass would add no load.

All per unit depth (k in N/m per m). Per-candidate loads are gathered per disc through
a CSR list in pair-key order, so force sums do not depend on the thread count (and
equal the serial scatter in key order).
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, prange

from .geometry import min_image, pair_branch, pair_frame, wrap_period
from .kernels import add_pair_loads
from .model import BLOCK, n_blocks
from .twin import block_of, parallel_pair

# contact energy / dissipation slots
C_ENERGY, C_SLIP = 0, 1
# Verlet skin / largest radius. An algorithm setting, not physics: it changes the
# rebuild frequency and the list length, never a result.
SKIN_FRACTION = 0.1

ContactList = namedtuple("ContactList", [
    "nb_i", "nb_j",     # (cap,) int32: candidate pairs i < j, sorted by key i * N + j (int64)
    "nb_fs",            # (cap,) float64: shear force of each candidate, N/m (0 if not touching)
    "n_nb",             # (1,) int64: number of candidates
    "x_ref",            # (N, 2) float64: positions at the last rebuild, m
    # per-candidate loads and their per-disc CSR: read by the parallel variant only (0 rows
    # in a serial list: the serial law adds the loads to the discs in the same order)
    "ptr", "idx", "role",  # CSR per disc of its candidates (N+1,) int64, (2 cap,) int32, (2 cap,) int8 (1 = disc j)
    "load",             # (cap, 3) float64: fx, fy on disc j (N/m) and shear force fs this step
    "energy",           # (cap,) float64: stored energy of each candidate, J/m
    "slip",             # (cap,) float64: work dissipated by sliding this step, J/m
    "held",             # (cap,) int8: 1 if the candidate's load, energy, slip may be non-zero
    "flags",            # (4,) int64: [0] 1 = rebuild before the next step, [1] rebuilds so far,
                        # [2] 1 = no candidate touched in the last pass (every load and shear
                        # force zero), [3] passes skipped so far (see can_touch)
    "gap_min",          # (1,) float64: smallest surface gap among the candidates at the last
                        # rebuild, m (inf if none)
    "top2",             # (B, 2) float64: scratch of the parallel rebuild check, per block of discs
])


def make_list(n: int, capacity: int, per_pair: bool = True) -> ContactList:
    """An empty candidate list for n discs with room for ``capacity`` pairs (the per-candidate
    loads and CSR only if ``per_pair``: the parallel variant needs them)."""
    i64 = lambda k: np.zeros(k, np.int64)
    i32 = lambda k: np.zeros(k, np.int32)        # indices of discs and candidates: half the bytes
    cp = capacity if per_pair else 0
    return ContactList(i32(capacity), i32(capacity), np.zeros(capacity), i64(1), np.zeros((n, 2)),
                       i64(n + 1 if per_pair else 0), i32(2 * cp), np.zeros(2 * cp, np.int8),
                       np.zeros((cp, 3)), np.zeros(cp), np.zeros(cp), np.ones(cp, np.int8),
                       np.array([1, 0, 0, 0], np.int64), np.array([np.inf]),
                       np.zeros((n_blocks(n), 2)))


def has_loads(cl: ContactList) -> bool:
    """Whether the list holds the per-candidate loads (and CSR) the parallel variant reads."""
    return cl.load.shape[0] == cl.nb_i.size


def grow_list(cl: ContactList, capacity: int, per_pair: bool | None = None) -> ContactList:
    """A larger list holding the same candidates and shear history (the next step rebuilds it);
    ``per_pair``: with the per-candidate arrays (None: as ``cl``)."""
    per_pair = has_loads(cl) if per_pair is None else per_pair
    new = make_list(cl.x_ref.shape[0], capacity, per_pair)
    m = int(cl.n_nb[0])
    new.nb_i[:m] = cl.nb_i[:m]
    new.nb_j[:m] = cl.nb_j[:m]
    new.nb_fs[:m] = cl.nb_fs[:m]
    new.n_nb[0] = m
    new.x_ref[:] = cl.x_ref
    new.flags[1] = cl.flags[1]
    new.flags[3] = cl.flags[3]
    return new


# --- neighbour search -------------------------------------------------------------------
@njit(cache=True, inline="always")
def _add_if_near(pos, radius, width, skin, i, j, out_i, out_j, count):
    """Append (i, j) if their surfaces are closer than ``skin``; new count, -1 on overflow."""
    dx, dy = pair_branch(pos, i, j, width)
    rs = radius[i] + radius[j] + skin
    if dx * dx + dy * dy < rs * rs:
        if count >= out_i.size:
            return -1
        out_i[count] = i
        out_j[count] = j
        return count + 1
    return count


@njit(cache=True)
def search(pos, radius, width, skin, out_i, out_j):
    """Fill out_i/out_j with pairs (i < j) whose surfaces are within ``skin``; count (-1: overflow)."""
    n = pos.shape[0]
    rmax = 0.0
    xmin = ymin = np.inf
    xmax = ymax = -np.inf
    for p in range(n):
        rmax = max(rmax, radius[p])
        xmin = min(xmin, pos[p, 0])
        xmax = max(xmax, pos[p, 0])
        ymin = min(ymin, pos[p, 1])
        ymax = max(ymax, pos[p, 1])
    cs = 2.0 * rmax + skin
    periodic = width > 0.0
    nyc = int((ymax - ymin) / cs) + 1
    nxc = int(width / cs) if periodic else int((xmax - xmin) / cs) + 1
    count = 0
    if (periodic and nxc < 3) or n < 32:
        for i in range(n):
            for j in range(i + 1, n):
                count = _add_if_near(pos, radius, width, skin, i, j, out_i, out_j, count)
                if count < 0:
                    return -1
        return count
    csx = width / nxc if periodic else cs
    head = -np.ones(nxc * nyc, dtype=np.int32)     # int32: the rebuild's scratch at half the bytes
    nxt = -np.ones(n, dtype=np.int32)
    cx = np.empty(n, dtype=np.int32)
    cy = np.empty(n, dtype=np.int32)
    for p in range(n):
        x = wrap_period(pos[p, 0], width) if periodic else pos[p, 0] - xmin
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
                xx = cx[i] + ddx
                if periodic:
                    xx = xx % nxc
                elif xx < 0 or xx >= nxc:
                    continue
                j = head[yy * nxc + xx]
                while j >= 0:
                    if j > i:
                        count = _add_if_near(pos, radius, width, skin, i, j, out_i, out_j, count)
                        if count < 0:
                            return -1
                    j = nxt[j]
    return count


@njit(cache=True, inline="always")
def _push(d, d1, d2):
    """(d1, d2), the two largest of d1 >= d2 and d."""
    if d > d2:
        if d > d1:
            return d, d1
        return d1, d
    return d1, d2


@njit(cache=True)
def _top_two(pos, x_ref, width, lo, hi):
    """The two largest squared displacements since the last rebuild among discs lo..hi-1."""
    d1 = d2 = 0.0
    for p in range(lo, hi):
        dx = min_image(pos[p, 0] - x_ref[p, 0], width)
        dy = pos[p, 1] - x_ref[p, 1]
        d1, d2 = _push(dx * dx + dy * dy, d1, d2)
    return d1, d2


@njit(cache=True)
def _beyond_skin(d1, d2, skin):
    return d1 + d2 + 2.0 * math.sqrt(d1 * d2) > skin * skin    # (sqrt d1 + sqrt d2)^2 > skin^2


@njit(cache=True)
def top_two(pos, x_ref, width):
    """(d_1^2, d_2^2): the two largest squared displacements since the last rebuild."""
    return _top_two(pos, x_ref, width, 0, pos.shape[0])


@njit(cache=True, parallel=True)
def top_two_par(pos, x_ref, width, top2):
    """top_two, block by block on the threads: each block's two largest go to top2 (B, 2);
    the two largest of those are the very values of the serial scan."""
    n = pos.shape[0]
    nbk = top2.shape[0]
    for it in prange(nbk):
        blk = block_of(it, nbk)
        lo = blk * BLOCK
        top2[blk, 0], top2[blk, 1] = _top_two(pos, x_ref, width, lo, min(n, lo + BLOCK))
    d1 = d2 = 0.0
    for blk in range(top2.shape[0]):
        d1, d2 = _push(top2[blk, 0], d1, d2)
        d1, d2 = _push(top2[blk, 1], d1, d2)
    return d1, d2


@njit(cache=True)
def moved_too_far(pos, x_ref, width, skin):
    """True if the two largest displacements since the last rebuild add up to more than the skin.

    A pair's separation changes by at most |u_i| + |u_j| <= d_1 + d_2 (the two largest),
    so while d_1 + d_2 < skin no pair outside the list (surface gap >= skin at the
    rebuild) can touch. One fast disc (a rattler) alone no longer forces a rebuild, as
    the cruder "some disc moved more than skin / 2" did.
    """
    d1, d2 = top_two(pos, x_ref, width)
    return _beyond_skin(d1, d2, skin)


@njit(cache=True)
def moved_too_far_par(pos, x_ref, width, skin, top2):
    """moved_too_far with the scan on the threads (top_two_par): the same answer."""
    d1, d2 = top_two_par(pos, x_ref, width, top2)
    return _beyond_skin(d1, d2, skin)


@njit(cache=True)
def can_touch(d1, d2, gap_min):
    """False only if no candidate can touch now: d_1 + d_2 (from the squares d1, d2) below half
    the smallest surface gap among the candidates at the rebuild. As for the skin, no gap can
    have closed by more than d_1 + d_2; the factor 1/2 leaves room for the round-off of the
    gaps themselves (1e-16 of the radii against gaps of 1e-4 of them and more)."""
    half = 0.5 * gap_min
    return not (half > 0.0 and d1 + d2 + 2.0 * math.sqrt(d1 * d2) < half * half)


@njit(cache=True)
def rebuild(pos, radius, width, skin, cl):
    """New candidate list, shear forces carried over by pair key, per-disc CSR. -1 on overflow."""
    n = pos.shape[0]
    cap = cl.nb_i.size
    # scratch for the rebuild only (rebuilds are rare: allocated here, not kept)
    tmp_i = np.empty(cap, np.int32)
    tmp_j = np.empty(cap, np.int32)
    tmp_fs = np.empty(cap)
    m = search(pos, radius, width, skin, tmp_i, tmp_j)
    if m < 0:
        return -1
    keys = tmp_i[:m].astype(np.int64) * n + tmp_j[:m]
    order = np.argsort(keys)
    # shear-history carry-over: the old list is sorted by key too, so one merge pass
    old_n = cl.n_nb[0]
    k_old = 0
    for k in range(m):
        idx = order[k]
        key = keys[idx]
        while k_old < old_n and cl.nb_i[k_old] * n + cl.nb_j[k_old] < key:
            k_old += 1
        hit = k_old < old_n and cl.nb_i[k_old] * n + cl.nb_j[k_old] == key
        tmp_fs[k] = cl.nb_fs[k_old] if hit else 0.0
    for k in range(m):
        idx = order[k]
        cl.nb_i[k] = keys[idx] // n
        cl.nb_j[k] = keys[idx] % n
        cl.nb_fs[k] = tmp_fs[k]
    cl.n_nb[0] = m
    cl.x_ref[:] = pos
    cl.flags[0] = 0
    cl.flags[1] += 1
    g = np.inf
    for k in range(m):
        dx, dy = pair_branch(pos, cl.nb_i[k], cl.nb_j[k], width)
        g = min(g, math.sqrt(dx * dx + dy * dy) - radius[cl.nb_i[k]] - radius[cl.nb_j[k]])
    cl.gap_min[0] = g
    if cl.ptr.size != n + 1:       # a serial list: no CSR
        return m
    # CSR per disc, in key order
    cl.ptr[:] = 0
    for k in range(m):
        cl.ptr[cl.nb_i[k] + 1] += 1
        cl.ptr[cl.nb_j[k] + 1] += 1
    for p in range(n):
        cl.ptr[p + 1] += cl.ptr[p]
    fill = cl.ptr[:n].copy()
    for k in range(m):
        i = cl.nb_i[k]
        j = cl.nb_j[k]
        cl.idx[fill[i]] = k
        cl.role[fill[i]] = 0
        fill[i] += 1
        cl.idx[fill[j]] = k
        cl.role[fill[j]] = 1
        fill[j] += 1
    return m


# --- the Cundall-Strack law -------------------------------------------------------------
@njit(cache=True, inline="always")
def cundall_strack(fs, overlap, vt, dt, kn, ks, mu):
    """(F_n, F_s, slip work) of a touching pair: linear normal spring, incremental shear, Coulomb cap."""
    fn = kn * overlap
    fs = fs - ks * vt * dt if ks > 0.0 else 0.0
    cap_f = mu * fn
    slip = 0.0
    if abs(fs) > cap_f:
        trial = abs(fs)
        fs = math.copysign(cap_f, fs)
        slip = cap_f * (trial - cap_f) / ks
    return fn, fs, slip


def _loads(pos, vel, omega, radius, width, dt, kn, ks, mu, m, nb_i, nb_j, nb_fs, load, energy, slip,
           held, ptr, idx, role, force, moment, scatter, acc, want_energy):
    """The law on every candidate, then each disc's sums in key order (same numbers serial or parallel).

    Without ``scatter``: per-candidate loads, energies and slips into load, energy, slip,
    then the per-disc sums through the CSR (ptr, idx, role). With it (the serial variant
    only) each touching pair adds its loads to its discs right away and its slip to
    acc[C_SLIP], and (``want_energy``) its energy to a running sum written to
    acc[C_ENERGY]: the very sums, in the same key order, without the per-candidate arrays
    (they may then have 0 rows). Returns the number of touching pairs; with none, every
    load is zero and the per-disc sums are skipped (adding zeros would change no value)."""
    touching = 0
    e_sum = 0.0
    for k in prange(m):
        i = nb_i[k]
        j = nb_j[k]
        dx, dy = pair_branch(pos, i, j, width)
        rs = radius[i] + radius[j]
        if dx * dx + dy * dy < rs * rs:
            touching += 1
            _, _, L, nx, ny = pair_frame(pos, i, j, width)
            tx = -ny
            ty = nx
            overlap = rs - L
            vt = ((vel[j, 0] - vel[i, 0]) * tx + (vel[j, 1] - vel[i, 1]) * ty
                  - (omega[i] * radius[i] + omega[j] * radius[j]))
            fn, fs, sl = cundall_strack(nb_fs[k], overlap, vt, dt, kn, ks, mu)
            lx = fn * nx + fs * tx
            ly = fn * ny + fs * ty
            ek = 0.5 * fn * overlap + (0.5 * fs * fs / ks if ks > 0.0 else 0.0)
            nb_fs[k] = fs
            if scatter:
                add_pair_loads(force, moment, i, j, lx, ly, -radius[i] * fs, -radius[j] * fs)
                if sl != 0.0:
                    acc[C_SLIP] += sl
                if want_energy and ek != 0.0:
                    e_sum += ek
            else:
                load[k, 0] = lx
                load[k, 1] = ly
                load[k, 2] = fs
                energy[k] = ek
                slip[k] = sl
                held[k] = 1
        else:
            nb_fs[k] = 0.0          # separated: the shear history ends
            # the slot is zeroed only if it may hold a load (``held``: it touched last step,
            # or held another pair before a rebuild): five stores per candidate per step
            # were most of the parallel loop's cost
            if not scatter and held[k]:
                load[k, 0] = 0.0
                load[k, 1] = 0.0
                load[k, 2] = 0.0
                energy[k] = 0.0
                slip[k] = 0.0
                held[k] = 0
    if scatter and want_energy:
        acc[C_ENERGY] = e_sum
    if touching == 0 or scatter:
        return touching
    for p in prange(radius.size):
        fx = force[p, 0]
        fy = force[p, 1]
        mz = moment[p]
        for a in range(ptr[p], ptr[p + 1]):
            k = idx[a]
            if role[a] == 1:
                fx += load[k, 0]
                fy += load[k, 1]
            else:
                fx -= load[k, 0]
                fy -= load[k, 1]
            mz -= radius[p] * load[k, 2]
        force[p, 0] = fx
        force[p, 1] = fy
        moment[p] = mz
    return touching


# plain arrays, not the struct: writes through namedtuple fields inside prange were lost
_loads_serial, _loads_parallel = parallel_pair(_loads)


@njit(cache=True)
def update(P, law, cl, W, A, width, dt, energy, parallel):
    """One step of contacts on a run's structs: rebuild the list if needed, apply the law, add
    the loads to W.force, W.moment.

    P: Particles; law: ContactLaw; cl: the ContactList; W: Workspace; A: Accumulators
    (A.contact[C_SLIP] accumulates the sliding work; if ``energy``, A.contact[C_ENERGY] is
    set to the stored contact energy). Returns -1 if the candidate list overflowed.
    ``parallel`` needs a list with the per-candidate arrays (make_list(..., per_pair=True)).
    """
    pos, vel, omega, radius = P.pos, P.vel, P.omega, P.radius
    kn, ks, mu, skin = law.kn, law.ks, law.mu, law.skin
    force, moment, acc = W.force, W.moment, A.contact
    d1, d2 = (top_two_par(pos, cl.x_ref, width, cl.top2) if parallel
              else top_two(pos, cl.x_ref, width))
    if cl.flags[0] or _beyond_skin(d1, d2, skin):
        if rebuild(pos, radius, width, skin, cl) < 0:
            return -1
        d1 = d2 = 0.0              # the displacements count from the new list's positions
    m = cl.n_nb[0]
    if m == 0 or (cl.flags[2] and not can_touch(d1, d2, cl.gap_min[0])):
        # nothing near, or nothing touched last step and nothing can touch now: every load,
        # shear force, energy and slip of the pass would be zero
        if m > 0:
            cl.flags[3] += 1
        cl.flags[2] = 1
        if energy:
            acc[C_ENERGY] = 0.0
        return 0
    if parallel:
        touching = _loads_parallel(pos, vel, omega, radius, width, dt, kn, ks, mu, m, cl.nb_i,
                                   cl.nb_j, cl.nb_fs, cl.load, cl.energy, cl.slip, cl.held, cl.ptr,
                                   cl.idx, cl.role, force, moment, False, acc, energy)
    else:                          # serial: the loads go straight to the discs (see _loads)
        touching = _loads_serial(pos, vel, omega, radius, width, dt, kn, ks, mu, m, cl.nb_i,
                                 cl.nb_j, cl.nb_fs, cl.load, cl.energy, cl.slip, cl.held, cl.ptr,
                                 cl.idx, cl.role, force, moment, True, acc, energy)
    cl.flags[2] = 1 if touching == 0 else 0
    if not parallel:
        return 0
    if touching == 0:              # every energy and slip term is zero (see _loads)
        if energy:
            acc[C_ENERGY] = 0.0
        return 0
    for k in range(m):
        if cl.slip[k] != 0.0:
            acc[C_SLIP] += cl.slip[k]
    if energy:
        e = 0.0
        for k in range(m):
            if cl.energy[k] != 0.0:
                e += cl.energy[k]
        acc[C_ENERGY] = e
    return 0
