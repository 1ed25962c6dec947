"""Connectivity of the bond network: components, detached discs, coordination, the
cluster spanning the driven layer to the free surface and its load-bearing backbone.

Trent (1989) notes for his Fig. 2 assembly (397 bonds) one unattached particle and a
cluster of three detached from the rest; :func:`report` gives the same description
for any bond list. Rigidity itself (the rank of the stiffness) is judged by
``study.tools.validity``, which uses these graph tools.
"""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


def _check(n, i, j):
    n = int(n)
    if n < 0:
        raise ValueError(f"topology: n = {n} must be >= 0")
    i = np.asarray(i, dtype=np.int64).ravel()
    j = np.asarray(j, dtype=np.int64).ravel()
    if i.shape != j.shape:
        raise ValueError(f"topology: i has {i.size} entries and j {j.size}; need one pair per bond")
    if i.size:
        lo = min(i.min(), j.min())
        hi = max(i.max(), j.max())
        if lo < 0 or hi >= n:
            raise ValueError(f"topology: bond index {lo if lo < 0 else hi} outside 0..{n - 1}")
        if np.any(i == j):
            k = int(np.flatnonzero(i == j)[0])
            raise ValueError(f"topology: bond {k} joins disc {i[k]} to itself")
    return n, i, j


def components(n: int, i, j) -> np.ndarray:
    """Component label of each of the n discs under bonds (i, j).

    Labels are 0..k-1 ordered by component size, largest first (ties: the component
    holding the smaller disc index first); a detached disc is a component of its own.
    """
    n, i, j = _check(n, i, j)
    if n == 0:
        return np.zeros(0, np.int64)
    graph = coo_matrix((np.ones(i.size), (i, j)), shape=(n, n)).tocsr()
    _, lab = connected_components(graph, directed=False)
    sizes = np.bincount(lab)
    first = np.full(sizes.size, n, np.int64)
    np.minimum.at(first, lab, np.arange(n))
    order = np.lexsort((first, -sizes))         # new label -> old label
    new = np.empty_like(order)
    new[order] = np.arange(order.size)
    return new[lab].astype(np.int64)


def degree(n: int, i, j) -> np.ndarray:
    """Number of bonds at each disc (a pair listed twice counts twice)."""
    n, i, j = _check(n, i, j)
    return np.bincount(i, minlength=n) + np.bincount(j, minlength=n)


def report(n: int, i, j, driven=None) -> dict:
    """Summary of the bond network of n discs.

    Keys:
      n_particles, n_bonds
      n_components       connected components (detached discs count as components)
      largest            size of the largest component
      detached           indices of discs with no bond (degree 0)
      clusters           index lists of bonded components other than the largest
                         (size >= 2), largest first
      cluster_sizes      their sizes
      not_in_largest     number of discs outside the largest component
      coordination       2 n_bonds / n (mean degree over all discs)
      coordination_bonded  mean degree over discs with at least one bond
      degree_histogram   count of discs with degree 0, 1, 2, ...
    With ``driven`` (indices of driven discs) also:
      unreached          indices of discs in components holding no driven disc
                         (the bonds can never set them moving)
    """
    n, i, j = _check(n, i, j)
    lab = components(n, i, j)
    deg = degree(n, i, j)
    sizes = np.bincount(lab) if n else np.zeros(0, np.int64)
    detached = np.flatnonzero(deg == 0)
    clusters = [np.flatnonzero(lab == c).tolist() for c in range(1, sizes.size) if sizes[c] >= 2]
    out = {
        "n_particles": n,
        "n_bonds": int(i.size),
        "n_components": int(sizes.size),
        "largest": int(sizes[0]) if sizes.size else 0,
        "detached": detached.tolist(),
        "clusters": clusters,
        "cluster_sizes": [len(c) for c in clusters],
        "not_in_largest": int(n - sizes[0]) if sizes.size else 0,
        "coordination": 2.0 * i.size / n if n else 0.0,
        "coordination_bonded": float(deg[deg > 0].mean()) if np.any(deg > 0) else 0.0,
        "degree_histogram": np.bincount(deg).tolist() if n else [],
    }
    if driven is not None:
        driven = np.asarray(driven, dtype=np.int64).ravel()
        if driven.size and (driven.min() < 0 or driven.max() >= n):
            raise ValueError(f"topology.report: driven index outside 0..{n - 1}")
        reached = np.isin(lab, np.unique(lab[driven]))
        out["unreached"] = np.flatnonzero(~reached).tolist()
    return out


def summary(rep: dict) -> str:
    """One line in the paper's words, e.g. '270 discs, 397 bonds: 1 unattached, clusters [3]'."""
    s = (f"{rep['n_particles']} discs, {rep['n_bonds']} bonds, coordination "
         f"{rep['coordination']:.2f}: {len(rep['detached'])} unattached, "
         f"detached clusters of sizes {rep['cluster_sizes']}")
    if "unreached" in rep:
        s += f"; {len(rep['unreached'])} discs not connected to the driven set"
    return s


def n_clusters(n: int, i, j) -> int:
    """Number of bonded clusters: connected components of two or more discs."""
    lab = components(n, i, j)
    return int(np.count_nonzero(np.bincount(lab) >= 2)) if n else 0


def spanning(n: int, i, j, bottom, top) -> np.ndarray:
    """Boolean mask of the discs in components holding a disc of ``bottom`` and one of ``top``
    (index arrays, e.g. the driven layer and the free surface)."""
    lab = components(n, i, j)
    bottom = np.asarray(bottom, dtype=np.int64).ravel()
    top = np.asarray(top, dtype=np.int64).ravel()
    both = np.intersect1d(np.unique(lab[bottom]), np.unique(lab[top]))
    return np.isin(lab, both)


def backbone(n: int, i, j, mask, keep=None) -> np.ndarray:
    """Discs of ``mask`` left after pruning dead ends: discs with at most one bond inside the
    set are removed, repeatedly (a dangling branch carries no load between the ends).
    Discs in ``keep`` (indices, e.g. the driven layer) are never pruned."""
    n, i, j = _check(n, i, j)
    alive = np.asarray(mask, dtype=bool).copy()
    fixed = np.zeros(n, dtype=bool)
    if keep is not None:
        fixed[np.asarray(keep, dtype=np.int64)] = True
    while True:
        inside = alive[i] & alive[j]
        deg = np.bincount(i[inside], minlength=n) + np.bincount(j[inside], minlength=n)
        drop = alive & ~fixed & (deg <= 1)
        if not drop.any():
            return alive
        alive &= ~drop


def coordination_of(n: int, i, j, mask) -> float:
    """Mean number of bonds per disc among the discs of ``mask``, counting only bonds inside it."""
    n, i, j = _check(n, i, j)
    mask = np.asarray(mask, dtype=bool)
    k = int(mask.sum())
    return 2.0 * int(np.count_nonzero(mask[i] & mask[j])) / k if k else 0.0
