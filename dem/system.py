"""Assembling the arrays a run needs: bond table, parallel chunks, linear stiffness, dt.

Everything here runs once per run (or per homogenisation), in numpy/scipy.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit
from scipy.sparse.linalg import eigsh

from . import bonds as _bonds
from . import geometry as _geo
from . import kernels as _k


@dataclass
class BondTable:
    """Bonds between discs i < j (int32 (nb,) from make_bonds) with their parameter table ``bp``
    (nb, NCOL), or NCOL_ROT with bonding rotations (see dem.kernels), and ``active`` (nb,) int8."""
    i: np.ndarray
    j: np.ndarray
    bp: np.ndarray
    active: np.ndarray

    @property
    def n(self):
        return self.i.size

    @property
    def kn(self):
        return self.bp[:, _k.KN]

    @property
    def kr(self):
        return self.bp[:, _k.KR]

    @property
    def ks(self):
        b = self.bp
        return _bonds.shear_stiffness(b[:, _k.A11], b[:, _k.A12], b[:, _k.A22], b[:, _k.L0])

    def gap(self, radius):
        """(nb,) initial surface gaps (m) from the discs' ``radius`` (kernels.bond_gap)."""
        return _k.bond_gap(self.bp[:, _k.L0], radius[self.i], radius[self.j])

    def copy(self):
        return BondTable(self.i.copy(), self.j.copy(), self.bp.copy(), self.active.copy())


def span(y, radius) -> float:
    """Sample length along y: the lowest disc's bottom to the highest disc's top (m)."""
    y = np.asarray(y)
    return float((y + radius).max() - (y - radius).min())


branch = _geo.branch     # minimum-image branch vectors x_j - x_i, (nb, 2)


# bonds per block of the table's build: its temporaries stay small next to the table
BUILD_BLOCK = 1 << 16


def make_bonds(pos, radius, width, i, j, alpha, beta, E, nu, theta=None) -> BondTable:
    """Stress-free bonds in the current configuration (reference = now).

    ``theta``: the discs' rotations now (rad; None = 0). The table stores them (NCOL_ROT
    columns) only if some is non-zero: a run bonds unrotated discs (NCOL columns). Built in
    blocks of BUILD_BLOCK bonds, so the build's temporaries do not scale with the table. The
    table holds no radii, gaps or crack-tip geometry (dem.kernels): consumers take them from
    ``radius`` and ``kernels.bond_gap``."""
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    nb = i.size
    radius = np.asarray(radius, dtype=float)
    theta = None if theta is None else np.asarray(theta, float)
    if theta is not None and not theta.any():
        theta = None                          # all zero: the table without rotation columns
    alpha = np.broadcast_to(np.asarray(alpha, float), (nb,))
    beta = np.broadcast_to(np.asarray(beta, float), (nb,))
    if nb and (np.any(alpha <= 0) or np.any(alpha > 1)):
        raise ValueError(f"bonds.alpha = {alpha.min()}..{alpha.max()}: must lie in (0, 1]")
    if nb and (np.any(beta < 0) or np.any(beta >= alpha)):
        raise ValueError("bonds: beta must satisfy 0 <= beta < alpha (intact_fraction in (0, 1])")
    bp = np.empty((nb, _k.NCOL if theta is None else _k.NCOL_ROT))
    for lo in range(0, nb, BUILD_BLOCK):
        s = slice(lo, min(nb, lo + BUILD_BLOCK))
        ii, jj = i[s], j[s]
        d = branch(pos, width, ii, jj)
        L = _geo.branch_lengths(d)  # the kernels' length: at rest a bond's stretch is 0.0 exactly
        r1, r2 = radius[ii], radius[jj]
        gap = _k.bond_gap(L, r1, r2)
        if np.any(gap <= 0):
            b = int(np.argmin(gap))
            raise ValueError(f"bond {lo + b} ({ii[b]}, {jj[b]}): discs touch or overlap (gap = "
                             f"{gap[b]:.3g} m); Trent's bonds join discs that do not touch")
        blk = bp[s]
        blk[:, _k.L0] = L
        blk[:, _k.DX0] = d[:, 0]
        blk[:, _k.DY0] = d[:, 1]
        if theta is not None:
            blk[:, _k.THI0] = theta[ii]
            blk[:, _k.THJ0] = theta[jj]
        blk[:, _k.ALPHA] = alpha[s]
        _k.set_geometry_all(blk, r1, r2, np.ascontiguousarray(beta[s]), float(E), float(nu),
                            _bonds._GL_X, _bonds._GL_W)
    if len(radius) >= 2 ** 31:
        raise ValueError(f"make_bonds: {len(radius)} discs; disc indices are int32 (< 2^31)")
    # int32 disc indices: half the bytes of int64 (10^6 discs: 24 B a disc)
    return BondTable(i.astype(np.int32), j.astype(np.int32), bp, np.ones(nb, dtype=np.int8))


def adjacency(n, i, j):
    """CSR lists of the bonds at each particle: (ptr, bond, role), role 1 = disc j.

    Bond indices are int32 (half the memory of int64; 2^31 bonds is beyond any run)."""
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    owner = np.concatenate([i, j])
    bond = np.concatenate([np.arange(i.size), np.arange(j.size)])
    role = np.concatenate([np.zeros(i.size, np.int8), np.ones(j.size, np.int8)])
    order = np.lexsort((bond, owner))   # by particle, then by bond index: fixed order
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(ptr, owner + 1, 1)
    return np.cumsum(ptr), bond[order].astype(np.int32), role[order]    # int32: half the bytes


def partition(y, i, j, n_chunks):
    """Chunks of the parallel bond loop: (ptr (C + 1,) int64, run (R, 2) int32, role (R,) int8).

    The discs are cut by height into ``n_chunks`` bands holding about equal numbers of bond
    ends (a column's bonds then cross a cut only along its width). Chunk c's bonds are every
    bond with a disc in the chunk, in increasing index, each with the role kernels.ROLE_I /
    ROLE_J / ROLE_BOTH for which of its discs the chunk owns. They are stored as runs of
    consecutive indices with one role: runs ptr[c]:ptr[c + 1], run r the bonds
    run[r, 0] <= b < run[r, 1], role[r]. (The loop then reads b from its counter, not from a
    list: a list of bond indices and roles cost the parallel loop 7 % per bond. Where the
    numbering follows height, as in the hex lattice, a chunk is a few long runs and short ones
    along the cut.) The cut changes only which thread does the work, never a sum (dem.kernels)."""
    y = np.asarray(y, dtype=float)
    i = np.asarray(i, dtype=np.int64)
    j = np.asarray(j, dtype=np.int64)
    n, nb = y.size, i.size
    deg = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    order = np.argsort(y, kind="stable")
    ends = np.cumsum(deg[order])
    cuts = np.searchsorted(ends, nb * 2 * np.arange(1, n_chunks) / n_chunks, side="right")
    chunk = np.empty(n, np.int64)
    chunk[order] = np.searchsorted(cuts, np.arange(n), side="right")
    ci, cj = chunk[i], chunk[j]
    b = np.arange(nb)
    cross = ci != cj
    part = np.concatenate([ci, cj[cross]])
    bond = np.concatenate([b, b[cross]])
    role = np.concatenate([np.where(cross, _k.ROLE_I, _k.ROLE_BOTH),
                           np.full(int(cross.sum()), _k.ROLE_J)]).astype(np.int8)
    srt = np.lexsort((bond, part))          # by chunk, then by bond index: the serial order
    part, bond, role = part[srt], bond[srt], role[srt]
    start = np.ones(bond.size, bool)        # a run starts at a new chunk, a gap or a new role
    start[1:] = (part[1:] != part[:-1]) | (bond[1:] != bond[:-1] + 1) | (role[1:] != role[:-1])
    first = np.flatnonzero(start)
    last = np.append(first[1:], bond.size)[:first.size] - 1      # no bonds: no runs
    ptr = np.zeros(n_chunks + 1, np.int64)
    ptr[1:] = np.cumsum(np.bincount(part[first], minlength=n_chunks))
    run = np.stack([bond[first], bond[last] + 1], axis=1).astype(np.int32).reshape(-1, 2)
    return ptr, run, role[first]


def bond_matrices(pos, width, table: BondTable, active_only=True):
    """Per-bond kinematic and constitutive matrices at the reference state.

    Returns ``(i, j, d, B, D)`` for the active bonds (all bonds if not
    ``active_only``): disc indices, minimum-image branch vectors d (nb, 2), B (nb, 4, 6)
    mapping the dofs (x, y, theta of disc i, then of disc j) to the generalised strains
    (stretch n.(u_j - u_i), roll theta_i - theta_j, psi_i, psi_j with
    psi = theta - t.(u_j - u_i)/L), and D (nb, 4, 4) the bond stiffness in those strains.
    """
    mask = table.active.astype(bool) if active_only else np.ones(table.n, bool)
    i, j, bp = table.i[mask], table.j[mask], table.bp[mask]
    nb = i.size
    d = branch(pos, width, i, j)
    L = np.hypot(d[:, 0], d[:, 1])
    nvec = d / L[:, None]
    tvec = np.column_stack([-nvec[:, 1], nvec[:, 0]])
    B = np.zeros((nb, 4, 6))
    B[:, 0, 0:2] = -nvec
    B[:, 0, 3:5] = nvec
    B[:, 1, 2] = 1.0
    B[:, 1, 5] = -1.0
    for r, own in ((2, 2), (3, 5)):
        B[:, r, 0:2] = tvec / L[:, None]
        B[:, r, 3:5] = -tvec / L[:, None]
        B[:, r, own] = 1.0
    D = _k.law_matrices(bp)       # the bond law itself, applied to unit displacements
    return i, j, d, B, D


def bond_dofs(i, j):
    """(nb, 6) global dof numbers (x, y, theta of disc i, then of disc j) per bond."""
    return np.column_stack([3 * i, 3 * i + 1, 3 * i + 2, 3 * j, 3 * j + 1, 3 * j + 2])


def assemble_stiffness(n, i, j, B, D):
    """Sum of the bond stiffnesses B^T D B into a (3n x 3n) CSR matrix."""
    Ke = np.einsum("bki,bkl,blj->bij", B, D, B)
    dofs = bond_dofs(i, j)
    rows = np.repeat(dofs, 6, axis=1).ravel()
    cols = np.tile(dofs, (1, 6)).ravel()
    return sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(3 * n, 3 * n)).tocsr()


def linear_stiffness(pos, width, table: BondTable, active_only=True):
    """Tangent stiffness (3N x 3N, dofs x, y, theta per disc) of the bond network.

    Linearised about the reference configuration (bonds unstressed, so there is no
    geometric stiffness). Generalised strains per bond: stretch n.(u_j - u_i), roll
    theta_i - theta_j, and psi = theta - t.(u_j - u_i)/L for each disc (see
    :func:`bond_matrices`).
    """
    i, j, _, B, D = bond_matrices(pos, width, table, active_only)
    return assemble_stiffness(pos.shape[0], i, j, B, D)


def max_eigenvalue(K, mass, inertia):
    """Largest eigenvalue of M^-1 K (rad^2/s^2) for diagonal M = (m, m, I) per disc."""
    minv = 1.0 / np.sqrt(np.column_stack([mass, mass, inertia]).ravel())
    S = sp.diags(minv) @ K @ sp.diags(minv)
    if S.nnz == 0:
        return 0.0
    if S.shape[0] <= 200:
        return float(np.linalg.eigvalsh(S.toarray())[-1])
    # a fixed start vector: Lanczos then gives the same dt in every process (reproducibility)
    v0 = np.ones(S.shape[0])
    return float(eigsh(S, k=1, which="LA", return_eigenvectors=False, tol=1e-8, v0=v0)[0])


def contact_eigen_bound(mass, kn, ks, z_max=6):
    """Upper bound on the contacts' share of lambda_max of M^-1 K (Gershgorin).

    A disc of mass m with z contacts has row sums at most 2 z (k_n + k_s) / m in
    translation and 2 z k_s R^2 / I = 4 z k_s / m in rotation (I = m R^2 / 2).
    """
    if kn <= 0 and ks <= 0:
        return 0.0
    return float(2.0 * z_max * (kn + 3.0 * ks) / np.min(mass))


def critical_dt(lam_max, beta_k=0.0):
    """Central-difference stability limit, reduced for stiffness-proportional damping.

    dt_c = (2 / w_max) (sqrt(1 + xi^2) - xi), xi = beta_k w_max / 2 (Belytschko et al.).
    """
    if lam_max <= 0:
        return np.inf
    w = np.sqrt(lam_max)
    xi = 0.5 * beta_k * w
    return float(2.0 / w * (np.sqrt(1.0 + xi * xi) - xi))


@njit(cache=True)
def _gershgorin_rows(pos, width, bi, bj, bp, active, minv, rows):
    """rows[a] += sum_c |S_ac| over each bond's 6x6 block of S = M^-1/2 K M^-1/2."""
    B = np.zeros((4, 6))
    D = np.zeros((4, 4))
    dofs = np.zeros(6, np.int64)
    for b in range(bi.size):
        if not active[b]:
            continue
        i = bi[b]
        j = bj[b]
        _, _, L, nx, ny = _geo.pair_frame(pos, i, j, width)
        tx = -ny / L
        ty = nx / L
        B[:] = 0.0
        B[0, 0] = -nx
        B[0, 1] = -ny
        B[0, 3] = nx
        B[0, 4] = ny
        B[1, 2] = 1.0
        B[1, 5] = -1.0
        for r in range(2, 4):
            B[r, 0] = tx
            B[r, 1] = ty
            B[r, 3] = -tx
            B[r, 4] = -ty
        B[2, 2] = 1.0
        B[3, 5] = 1.0
        for k in range(4):
            D[:, k] = _k.bond_law(bp, b, 1.0, 1.0 if k == 0 else 0.0, 1.0 if k == 1 else 0.0,
                                  1.0 if k == 2 else 0.0, 1.0 if k == 3 else 0.0)
        Ke = B.T @ (D @ B)
        for c in range(3):
            dofs[c] = 3 * i + c
            dofs[3 + c] = 3 * j + c
        for a in range(6):
            s = 0.0
            for c in range(6):
                s += abs(Ke[a, c]) * minv[dofs[c]]
            rows[dofs[a]] += s * minv[dofs[a]]
    return rows


def eigen_bound(pos, width, table: BondTable, mass, inertia) -> float:
    """Gershgorin upper bound on lambda_max of M^-1 K (rad^2/s^2): O(bonds), no matrix.

    lambda_max(S) <= max_a sum_c |S_ac| for S = M^-1/2 K M^-1/2, and each row sum is at
    most the sum over the disc's bonds of their blocks' row sums. Never below the exact
    value, so a step from it is never above the critical step.
    """
    n = len(mass)
    if table.n == 0:
        return 0.0
    minv = 1.0 / np.sqrt(np.column_stack([mass, mass, inertia]).ravel())
    rows = _gershgorin_rows(np.ascontiguousarray(pos, dtype=float), float(width), table.i, table.j,
                            table.bp, table.active, minv, np.zeros(3 * n))
    return float(rows.max())


# above this many discs the critical step comes from eigen_bound instead of Lanczos
EXACT_EIGEN_MAX_DISCS = 20000


def critical_eigenvalue(pos, width, table: BondTable, mass, inertia):
    """(lambda, method): exact lambda_max of M^-1 K for up to EXACT_EIGEN_MAX_DISCS discs, else its bound."""
    if len(mass) <= EXACT_EIGEN_MAX_DISCS:
        return max_eigenvalue(linear_stiffness(pos, width, table), mass, inertia), "exact"
    return eigen_bound(pos, width, table, mass, inertia), "gershgorin"
