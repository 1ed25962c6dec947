"""Bloch (Floquet) analysis of a bonded network periodic in x and y (SI units, per unit depth).

A cell of size (Lx, Ly) repeats in both directions. Each bond joins disc i of the home cell
to disc j displaced by a lattice vector s (so that its branch vector is
d = x_j + s - x_i). For a Bloch wave, every disc of the image cell n moves as
U_p exp(i k . n), so the bond's 6 dofs are (U_i, U_j e^{i k.s}) and the dynamical
matrix is

    K(k) = sum_b P_b(k)^H  K_b  P_b(k),      K_b = B_b^T D_b B_b   (6 x 6)

with B_b, D_b the bond's linearised kinematics and stiffness about its unstressed
reference (``dem.system.bond_matrices``: stretch, roll and the two shear rotations).
The frequencies follow from K(k) U = w^2 M U, M = diag(m, m, I) per disc. At k = 0,
K(0) is the stiffness of the periodic network; its static response to a homogeneous
strain gives the relaxed (non-affine) moduli, :func:`periodic_moduli`, which the k -> 0
limit of the acoustic branches must reproduce (the same physics, reached two ways).

Only the cluster that wraps the cell carries waves; discs outside it (bondless discs,
detached clusters) are removed by :func:`backbone` before the analysis, and their mass
does not count in the wave's density (they do not move with it).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from . import system as _sys
from .assembly import random_assembly


@dataclass(frozen=True, eq=False)
class Cell:
    """Discs in a doubly periodic cell.

    pos    (N, 2) centres, m, wrapped into [0, Lx) x [0, Ly)
    radius (N,)   radii, m
    size   (Lx, Ly), m
    """
    pos: np.ndarray
    radius: np.ndarray
    size: tuple

    @property
    def n(self) -> int:
        return int(self.pos.shape[0])

    @property
    def area(self) -> float:
        return float(self.size[0] * self.size[1])


@dataclass(frozen=True, eq=False)
class CellBonds:
    """Bonds of a cell: disc pairs, lattice shift s of disc j (m) and the bond table.

    The bond table is built on an unfolded copy in which every bond's disc j sits at
    x_j + s, so that its reference geometry (L0, DX0, DY0) is the minimum-image one.
    """
    i: np.ndarray
    j: np.ndarray
    shift: np.ndarray
    table: _sys.BondTable


def minimum_image(d, size):
    """Shortest periodic images of the vectors d (..., 2) in a cell of size (Lx, Ly)."""
    L = np.asarray(size, float)
    return d - L * np.round(d / L)


def cell_pairs(cell: Cell, cutoff_gap: float):
    """Pairs (i < j) with surface gap < cutoff_gap, their lattice shifts s and gaps."""
    L = np.asarray(cell.size, float)
    reach = 2.0 * float(cell.radius.max()) + float(cutoff_gap)
    if reach >= 0.5 * L.min():
        raise ValueError(f"cell_pairs: search distance {reach:.4g} m is not below half the "
                         f"cell size {tuple(L)} m")
    tree = cKDTree(np.mod(cell.pos, L), boxsize=L)
    pairs = tree.query_pairs(reach * (1 + 1e-12), output_type="ndarray")
    i, j = np.sort(pairs, axis=1).T.astype(np.int64) if pairs.size else (np.zeros(0, np.int64),) * 2
    direct = cell.pos[j] - cell.pos[i]
    d = minimum_image(direct, L)
    gap = np.hypot(d[:, 0], d[:, 1]) - cell.radius[i] - cell.radius[j]
    keep = gap < cutoff_gap
    order = np.lexsort((j[keep], i[keep]))
    i, j, gap = i[keep][order], j[keep][order], gap[keep][order]
    shift = (d - direct)[keep][order]
    return i, j, shift, gap


def cell_bonds(cell: Cell, cutoff_gap, alpha, intact_fraction, modulus, poisson) -> CellBonds:
    """Stress-free Trent bonds for every pair closer than ``cutoff_gap`` (see dem.bonds)."""
    i, j, shift, _ = cell_pairs(cell, cutoff_gap)
    nb = i.size
    pos_u = np.vstack([cell.pos, cell.pos[j] + shift])      # disc j of bond b unfolded at N + b
    rad_u = np.concatenate([cell.radius, cell.radius[j]])
    beta = alpha * (1.0 - intact_fraction)
    table = _sys.make_bonds(pos_u, rad_u, 0.0, i, cell.n + np.arange(nb), alpha, beta,
                            modulus, poisson)
    return CellBonds(i, j, shift, table)


def _element_matrices(cell: Cell, bonds: CellBonds):
    """(nb, 6, 6) bond stiffnesses K_b and (nb, 2) branch vectors in the unfolded copy."""
    nb = bonds.i.size
    pos_u = np.vstack([cell.pos, cell.pos[bonds.j] + bonds.shift])
    t = bonds.table                  # disc j of bond b sits at N + b in the unfolded copy
    unfolded = _sys.BondTable(bonds.i, cell.n + np.arange(nb), t.bp, t.active)
    ii, jj, d, B, D = _sys.bond_matrices(pos_u, 0.0, unfolded)
    if ii.size != nb:
        raise ValueError("Bloch analysis needs every bond active")
    return np.einsum("bki,bkl,blj->bij", B, D, B), d, B, D


def mass_diagonal(cell: Cell, density: float):
    """(3N,) masses m, m, I = m R^2 / 2 per disc (discs of unit depth)."""
    m = density * math.pi * cell.radius ** 2
    return np.column_stack([m, m, 0.5 * m * cell.radius ** 2]).ravel()


def dynamical_matrix(cell: Cell, bonds: CellBonds, k, Ke=None, derivative=None):
    """Hermitian K(k) (3N x 3N, dofs x, y, theta per disc), k in rad/m.

    ``derivative``: a unit vector e; then dK/dk along e is returned as well (for the
    group velocity by the Hellmann-Feynman theorem).
    """
    if Ke is None:
        Ke = _element_matrices(cell, bonds)[0]
    n = cell.n
    k = np.asarray(k, float)
    phase = np.exp(1j * bonds.shift @ k)
    di = 3 * bonds.i[:, None] + np.arange(3)
    dj = 3 * bonds.j[:, None] + np.arange(3)

    def assemble(ph_ij, diag):
        K = np.zeros((3 * n, 3 * n), complex)
        rows = lambda a: np.repeat(a, 3, axis=1).ravel()
        cols = lambda a: np.tile(a, (1, 3)).ravel()
        if diag:
            np.add.at(K, (rows(di), cols(di)), Ke[:, :3, :3].ravel())
            np.add.at(K, (rows(dj), cols(dj)), Ke[:, 3:, 3:].ravel())
        np.add.at(K, (rows(di), cols(dj)), (Ke[:, :3, 3:] * ph_ij[:, None, None]).ravel())
        np.add.at(K, (rows(dj), cols(di)), (Ke[:, 3:, :3] * np.conj(ph_ij)[:, None, None]).ravel())
        return K

    K = assemble(phase, True)
    if derivative is None:
        return K
    e = np.asarray(derivative, float)
    return K, assemble(1j * (bonds.shift @ e) * phase, False)


def frequencies(cell, bonds, k, mass, n_modes=None, Ke=None):
    """Angular frequencies (rad/s), ascending, and mass-normalised eigenvectors at k."""
    s = 1.0 / np.sqrt(mass)
    K = dynamical_matrix(cell, bonds, k, Ke)
    S = s[:, None] * K * s[None, :]
    sub = None if n_modes is None else (0, min(n_modes, S.shape[0]) - 1)
    lam, V = sla.eigh(S, subset_by_index=sub)
    return np.sqrt(np.clip(lam, 0.0, None)), V


def backbone(cell: Cell, bonds: CellBonds):
    """Indices of the largest bonded cluster and whether it wraps the cell in x and in y.

    A cluster wraps in a direction when it contains a closed loop of bonds whose lattice
    shifts add up to a non-zero multiple of the period (found by unfolding a spanning tree).
    """
    n = cell.n
    g = coo_matrix((np.ones(bonds.i.size), (bonds.i, bonds.j)), shape=(n, n))
    _, label = connected_components(g, directed=False)
    sizes = np.bincount(label)
    big = int(np.argmax(sizes))
    keep = np.flatnonzero(label == big)
    # unfold: breadth-first positions; a bond that closes a loop with a shift mismatch wraps
    offset = np.full((n, 2), np.nan)
    offset[keep[0]] = 0.0
    nbr = [[] for _ in range(n)]
    for b, (a, c) in enumerate(zip(bonds.i, bonds.j)):
        nbr[a].append((c, bonds.shift[b]))
        nbr[c].append((a, -bonds.shift[b]))
    queue = [keep[0]]
    wraps = np.zeros(2, bool)
    L = np.asarray(cell.size, float)
    while queue:
        a = queue.pop()
        for c, s in nbr[a]:
            o = offset[a] + s
            if np.isnan(offset[c, 0]):
                offset[c] = o
                queue.append(c)
            else:
                wraps |= np.abs(o - offset[c]) > 0.5 * L
    return keep, bool(wraps[0]), bool(wraps[1])


def subcell(cell: Cell, bonds: CellBonds, keep):
    """The cell and bonds restricted to the discs ``keep`` (renumbered)."""
    new = -np.ones(cell.n, np.int64)
    new[keep] = np.arange(keep.size)
    mask = (new[bonds.i] >= 0) & (new[bonds.j] >= 0)
    t = bonds.table
    bi = new[bonds.i[mask]]
    table = _sys.BondTable(bi, keep.size + np.arange(bi.size),    # the unfolded numbering
                           t.bp[mask].copy(), t.active[mask].copy())
    return (Cell(cell.pos[keep], cell.radius[keep], cell.size),
            CellBonds(bi, new[bonds.j[mask]], bonds.shift[mask], table))


# --- quasi-static periodic homogenisation ----------------------------------------------------
def periodic_moduli(cell: Cell, bonds: CellBonds, eps=1e-6, relax=True):
    """Relaxed Voigt stiffness C (3 x 3, Pa) of the periodic network.

    A homogeneous strain E acts on every branch vector (affine part E . d_b); the
    fluctuations of all discs, rotations included, are periodic and relax to static
    equilibrium (one disc's translation is pinned against the rigid translation).
    ``relax=False``: no fluctuation (every disc follows the strain, no rotation), the
    affine (Voigt) bound of the same bonds; relaxing can only lower the energy, so
    relaxed <= affine in every quadratic form.
    Stress: Love-Weber sum of bond force (x) branch vector over the cell area.
    [sxx, syy, sxy] = C [exx, eyy, 2 exy].
    """
    Ke, d, B, D = _element_matrices(cell, bonds)
    n = cell.n
    dofs = np.column_stack([3 * bonds.i[:, None] + np.arange(3),
                            3 * bonds.j[:, None] + np.arange(3)])
    free = np.ones(3 * n, bool)
    free[:2] = False                                   # pin disc 0's translation
    if relax:   # K(0), sparse: every bond couples its two discs with phase 1
        rows = np.repeat(dofs, 6, axis=1).ravel()
        cols = np.tile(dofs, (1, 6)).ravel()
        K = coo_matrix((Ke.ravel(), (rows, cols)), shape=(3 * n, 3 * n)).tocsc()
        idx = np.flatnonzero(free)
        lu = splu(K[idx][:, idx])
    cases = {"exx": [[eps, 0], [0, 0]], "eyy": [[0, 0], [0, eps]],
             "exy": [[0, eps / 2], [eps / 2, 0]]}
    C = np.zeros((3, 3))
    L = np.hypot(d[:, 0], d[:, 1])
    nvec = d / L[:, None]
    tvec = np.column_stack([-nvec[:, 1], nvec[:, 0]])
    for col, strain in enumerate(cases.values()):
        strain = np.asarray(strain, float)
        ue_aff = np.zeros((d.shape[0], 6))
        ue_aff[:, 3:5] = d @ strain.T                   # affine: disc j moves by E d relative to i
        f = np.zeros(3 * n)
        np.add.at(f, dofs.ravel(), np.einsum("bij,bj->bi", Ke, ue_aff).ravel())
        u = np.zeros(3 * n)
        if relax:
            u[free] = lu.solve(-f[free])
        ue = u[dofs] + ue_aff
        g = np.einsum("bkl,bli,bi->bk", D, B, ue)       # (F_n, M_r, g_i, g_j)
        f_j = -g[:, 0:1] * nvec + ((g[:, 2] + g[:, 3]) / L)[:, None] * tvec
        stress = np.einsum("ka,kb->ab", -f_j, d) / cell.area
        C[:, col] = [stress[0, 0] / eps, stress[1, 1] / eps,
                     0.5 * (stress[0, 1] + stress[1, 0]) / eps]
    return C


def christoffel_speeds(C, rho, direction):
    """(c_qP, c_qS) of a 2D anisotropic medium with Voigt stiffness C along a unit vector."""
    nx, ny = np.asarray(direction, float) / np.linalg.norm(direction)
    # Gamma_ik = C_ijkl n_j n_l in Voigt form for 2D (1 = xx, 2 = yy, 3 = xy)
    g11 = C[0, 0] * nx * nx + 2 * C[0, 2] * nx * ny + C[2, 2] * ny * ny
    g22 = C[2, 2] * nx * nx + 2 * C[1, 2] * nx * ny + C[1, 1] * ny * ny
    g12 = C[0, 2] * nx * nx + (C[0, 1] + C[2, 2]) * nx * ny + C[1, 2] * ny * ny
    lam = np.linalg.eigvalsh(np.array([[g11, g12], [g12, g22]]) / rho)
    return float(np.sqrt(lam[1])), float(np.sqrt(max(lam[0], 0.0)))


# --- dispersion along a direction ----------------------------------------------------------
def dispersion(cell, bonds, density, direction, k_values, n_branches=6):
    """Branches along ``direction`` at wavenumbers ``k_values`` (rad/m).

    Returns a dict of arrays (n_k, n_branches): ``omega`` (rad/s, ascending), ``group``
    (group velocity d omega / d k along the direction, m/s, Hellmann-Feynman) and
    ``longitudinal`` (share of the mode's kinetic energy in translation along k, 0..1).
    """
    e = np.asarray(direction, float) / np.linalg.norm(direction)
    mass = mass_diagonal(cell, density)
    s = 1.0 / np.sqrt(mass)
    Ke = _element_matrices(cell, bonds)[0]
    nk = len(k_values)
    out = {name: np.full((nk, n_branches), np.nan) for name in ("omega", "group", "longitudinal")}
    for a, kk in enumerate(k_values):
        K, dK = dynamical_matrix(cell, bonds, kk * e, Ke, derivative=e)
        S = s[:, None] * K * s[None, :]
        lam, V = sla.eigh(S, subset_by_index=(0, n_branches - 1))
        w = np.sqrt(np.clip(lam, 0.0, None))
        dS = s[:, None] * dK * s[None, :]
        dlam = np.einsum("ib,ij,jb->b", V.conj(), dS, V).real
        U = (s[:, None] * V).reshape(cell.n, 3, -1)     # physical displacement amplitudes
        m = mass.reshape(cell.n, 3)
        kin = (m[:, :, None] * np.abs(U) ** 2).sum(axis=(0, 1))
        along = (m[:, 0, None] * np.abs(e[0] * U[:, 0] + e[1] * U[:, 1]) ** 2).sum(axis=0)
        out["omega"][a] = w
        out["group"][a] = np.where(w > 0, dlam / (2 * np.where(w > 0, w, 1.0)), np.nan)
        out["longitudinal"][a] = along / kin
    return out


def acoustic_speeds(cell, bonds, density, direction, k):
    """(c_P, c_S) phase speeds (m/s) of the two acoustic branches at small wavenumber k.

    The branch with the larger longitudinal share is P. Zero-frequency modes of discs
    outside the wrapping cluster must have been removed (:func:`backbone`).
    """
    res = dispersion(cell, bonds, density, direction, [k], n_branches=2)
    w, lon = res["omega"][0], res["longitudinal"][0]
    p = int(np.argmax(lon))
    return float(w[p] / k), float(w[1 - p] / k)


# --- cells -----------------------------------------------------------------------------------
def lattice_cell(nx, ny, radius, gap) -> Cell:
    """The triangular lattice of :func:`dem.assembly.hex_lattice` as a doubly periodic cell
    (ny even, so that the row stagger repeats)."""
    from .assembly import hex_lattice
    if ny % 2:
        raise ValueError(f"lattice_cell: ny = {ny} must be even for a periodic stagger")
    asm = hex_lattice(nx, ny, radius, gap)
    a = 2 * radius + gap
    return Cell(np.array(asm.pos), np.array(asm.radius), (nx * a, ny * a * math.sqrt(3) / 2))


def line_crossings(cell: Cell, cutoff_gap, n_lines=64):
    """Bonds crossing each of ``n_lines`` horizontal lines y = const of the cell (their
    lateral density); a cell that is homogeneous in y has no outlier, the seam included
    (line 0 lies on the seam)."""
    i, j, shift, _ = cell_pairs(cell, cutoff_gap)
    Ly = cell.size[1]
    y_i = cell.pos[i, 1]
    y_j = cell.pos[j, 1] + shift[:, 1]
    lo, hi = np.minimum(y_i, y_j), np.maximum(y_i, y_j)
    lines = np.arange(n_lines) * Ly / n_lines
    return np.array([sum(int(((lo < y) & (hi >= y)).sum()) for y in (yl - Ly, yl, yl + Ly))
                     for yl in lines])


class _Jammed(ValueError):
    pass


def _relax_seam(pos, rad, size, movable, g_min, g_max, rng, max_sweeps):
    """Resolve pairs closer than g_min by pairwise projections of the ``movable`` discs.

    Each offending pair gets a rest gap drawn from U(g_min, g_max), as the generator draws
    it for a disc that comes to rest on another; where the neighbourhood cannot make room
    the drawn gap gives way towards g_min (by 3 % a sweep after 50 sweeps). Returns the
    positions, the number of relaxed pairs and the sweeps used.
    """
    L = np.asarray(size, float)
    target = {}
    for sweep in range(max_sweeps):
        i, j, _, gap = cell_pairs(Cell(np.mod(pos, L), rad, size), g_max)
        if sweep == 0:
            for a, b, g in zip(i, j, gap):
                if g < g_min * (1 - 1e-9):        # (the generator's own pairs sit at g_min)
                    target[(a, b)] = g_min + (g_max - g_min) * rng.random()
        give = 0.97 ** max(0, sweep - 50)
        need = np.array([g_min + give * (target[(a, b)] - g_min) if (a, b) in target else g_min
                         for a, b in zip(i, j)])
        bad = gap < need * (1 - 1e-9)
        if not bad.any():
            return pos, len(target), sweep
        for a, b, t in zip(i[bad], j[bad], need[bad]):
            d = minimum_image(pos[b] - pos[a], L)        # current positions (Gauss-Seidel)
            dist = float(np.hypot(*d))
            g = dist - rad[a] - rad[b]
            if g >= t:
                continue
            share = movable[[a, b]].astype(float)
            if share.sum() == 0:
                raise ValueError("deposit_cell: discs outside the seam band overlap")  # pragma: no cover
            push = (t - g) + 1e-3 * g_min    # overshoot by 0.1 % of g_min: jammed groups settle
            share /= share.sum()
            pos[a] -= share[0] * push * d / dist
            pos[b] += share[1] * push * d / dist
    raise _Jammed(f"deposit_cell: the seam did not relax in {max_sweeps} sweeps")


def deposit_cell(height=32e-3, width=None, radius=1e-3, seed=0, margin=4.0, band=2.0,
                 n_windows=17, cutoff_gap=None, max_sweeps=400, **generator):
    """A doubly periodic cell cut from the bulk of a deposit made by the column generator.

    1. A column is rained with :func:`dem.assembly.random_assembly` (the paper's width and
       generator settings unless given), tall enough that windows of ``height`` starting
       ``margin`` radii above the floor stay ``margin`` radii below its top.
    2. The window [y0, y0 + height) is made periodic in y. Across the new seam some discs
       come closer to another's image than the generator's g_min, or overlap it. Those
       pairs are given rest gaps as the generator draws them, U(g_min, g_max), and the discs
       within ``band`` radii of the seam are moved apart (:func:`_relax_seam`). Removing the
       offenders instead leaves a crack: 1-3 bonds across the seam against about 20 across
       any other line.
    3. The seam of a cut is still rougher than the bulk. ``n_windows`` windows, y0 stepped
       by R/4, are made and the one whose seam is crossed by the most nearly the cell's
       median number of bonds (at ``cutoff_gap``, default R/4) is kept.

    Returns the cell and a record (window, relaxed pairs, seam and median crossings).
    """
    from .assembly import G_MAX_R, G_MIN_R, default_width
    width = default_width() if width is None else float(width)
    g_min = float(generator.get("g_min") or G_MIN_R * radius)
    g_max = float(generator.get("g_max") or G_MAX_R * radius)
    cutoff_gap = 0.25 * radius if cutoff_gap is None else float(cutoff_gap)
    per_height = 270 / 32e-3 * width / default_width()
    span = height + 2 * margin * radius + n_windows * 0.125 * radius + 2 * radius
    n_dep = int(math.ceil(per_height * span * 1.15)) + 20
    asm = random_assembly(n=n_dep, radius=radius, length=None, width=width, seed=seed, **generator)
    if asm.y_top - margin * radius < margin * radius + n_windows * 0.125 * radius + height:
        raise ValueError("deposit_cell: deposit too short for the windows")  # pragma: no cover
    best = None
    for w in range(n_windows):
        y0 = (margin + 0.125 * w) * radius
        pos = np.array(asm.pos)
        inside = (pos[:, 1] >= y0) & (pos[:, 1] < y0 + height)
        pos = pos[inside]
        pos[:, 1] -= y0
        rad = np.array(asm.radius)[inside]
        movable = (pos[:, 1] < band * radius) | (pos[:, 1] >= height - band * radius)
        try:
            pos, relaxed, sweeps = _relax_seam(pos, rad, (width, height), movable, g_min, g_max,
                                               np.random.default_rng([seed, w]), max_sweeps)
        except _Jammed:
            continue                    # this cut cannot be relaxed in the band; try the next
        cell = Cell(np.mod(pos, [width, height]), rad, (width, height))
        cross = line_crossings(cell, cutoff_gap)
        score = abs(int(cross[0]) - float(np.median(cross)))
        if best is None or score < best[0]:
            best = (score, cell, {"window_bottom_m": y0, "seam_pairs_relaxed": relaxed,
                                  "seam_crossings": int(cross[0]),
                                  "median_crossings": float(np.median(cross)),
                                  "deposit_discs": n_dep})
    if best is None:
        raise ValueError(f"deposit_cell: none of the {n_windows} cuts of seed {seed} could be "
                         f"relaxed within {band} radii of the seam; raise band or n_windows")
    return best[1], best[2]


def plane_wave_branch(cell, bonds, density, direction, k_values, polarisation="P",
                      max_speed=None):
    """The branch a plane wave excites, for wavenumbers beyond the cell's first zone too.

    A disordered cell has many folded bands; the wave of a continuum is the mode the plane
    wave U_p = e exp(i k x_p) (P: e along k; S: e across it) projects on most. Per k, with
    all modes n at Bloch vector k, the weight of mode n is w_n = |sum_p m_p e.U_pn* exp(i k x_p)|^2
    (mass-normalised modes; sum_n w_n = sum_p m_p). Returns arrays over k: ``omega``
    (rad/s) and ``group`` (m/s) of the dominant mode, ``weight`` (its share of the plane
    wave, 0..1: 1 for a pure mode, as at k -> 0) and ``omega_mean`` (weight-averaged
    frequency, rad/s). ``max_speed`` (m/s): only modes with omega <= max_speed k are
    computed (much faster; the weights are then shares of the computed part).
    """
    return plane_wave_branches(cell, bonds, density, direction, k_values, (polarisation,),
                               max_speed)[polarisation]


def plane_wave_branches(cell, bonds, density, direction, k_values, polarisations=("P", "S"),
                        max_speed=None, Ke=None):
    """:func:`plane_wave_branch` for several polarisations from one eigen-decomposition per k
    (P and S plane waves along the same direction see the same K(k)): {polarisation: dict}."""
    e = np.asarray(direction, float) / np.linalg.norm(direction)
    pols = {}
    for p in polarisations:
        if p not in ("P", "S"):
            raise ValueError(f"plane_wave_branch: polarisation {p!r}; allowed 'P' or 'S'")
        pols[p] = e if p == "P" else np.array([-e[1], e[0]])
    mass = mass_diagonal(cell, density)
    s = 1.0 / np.sqrt(mass)
    m = mass.reshape(cell.n, 3)[:, 0]
    Ke = _element_matrices(cell, bonds)[0] if Ke is None else Ke
    out = {p: {name: np.full(len(k_values), np.nan) for name in ("omega", "group", "weight", "omega_mean")}
           for p in pols}
    for a, kk in enumerate(k_values):
        K, dK = dynamical_matrix(cell, bonds, kk * e, Ke, derivative=e)
        S = s[:, None] * K * s[None, :]
        if max_speed is None:
            lam, V = sla.eigh(S)
        else:                   # only the modes a plane wave of speed <= max_speed can reach
            lam, V = sla.eigh(S, subset_by_value=(-np.inf, (max_speed * kk) ** 2))
            if lam.size == 0:
                continue
        w = np.sqrt(np.clip(lam, 0.0, None))
        U = (s[:, None] * V).reshape(cell.n, 3, -1)
        phase = np.exp(1j * kk * (cell.pos @ e))
        dS = s[:, None] * dK * s[None, :]
        for p, pol in pols.items():
            amp = np.einsum("p,p,pn->n", m, phase, pol[0] * U[:, 0].conj() + pol[1] * U[:, 1].conj())
            weight = np.abs(amp) ** 2 / m.sum()
            top = int(np.argmax(weight))
            v = V[:, top]
            dlam = float(np.real(v.conj() @ (dS @ v)))
            o = out[p]
            o["omega"][a] = w[top]
            o["group"][a] = dlam / (2 * w[top]) if w[top] > 0 else np.nan
            o["weight"][a] = weight[top] / weight.sum()
            o["omega_mean"][a] = float((weight * w).sum() / weight.sum())
    return out
