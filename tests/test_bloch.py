"""Bloch analysis of doubly periodic bonded networks: two oracles and invariants.

1. The triangular lattice's exact dispersion relation: a supercell of nx x ny primitive
   cells has, at wavevector k, exactly the primitive cell's frequencies at k + G for the
   nx * ny reciprocal vectors G of the supercell. The primitive 3 x 3 dynamical matrix is
   written here from the bond energy by hand, independently of dem.system's B matrices.
2. As k -> 0 the acoustic P and S speeds equal the Christoffel speeds of the relaxed
   (non-affine) periodic moduli: the same physics reached two ways.
"""
import math

import numpy as np
import pytest

from dem import bloch, system

R, GAP, E, NU, RHO = 1e-3, 1e-4, 2.0e10, 0.18, 2400.0
ALPHA, INTACT = 0.9, 0.95


def _primitive_D(k, kn, kr, A, a):
    """Bravais-lattice D(k): bonds to +d_m, m = 1..3; energy per bond
    1/2 k_n s^2 + 1/2 k_r r^2 + 1/2 A (psi_i + psi_j)^2 with s = n.(u_j - u_i),
    r = th_i - th_j, psi = th - t.(u_j - u_i)/L, u_j = U e^{i k.d}."""
    D = np.zeros((3, 3), complex)
    for ang in (0.0, math.pi / 3, 2 * math.pi / 3):
        n = np.array([math.cos(ang), math.sin(ang)])
        t = np.array([-n[1], n[0]])
        c = np.exp(1j * a * (k @ n)) - 1.0
        ws = np.array([n[0] * c, n[1] * c, 0.0])              # stretch = ws . X
        wr = np.array([0.0, 0.0, -c])                          # roll
        wp = np.array([-2 * c * t[0] / a, -2 * c * t[1] / a, 2.0 + c])   # psi_i + psi_j
        for kk, w in ((kn, ws), (kr, wr), (A, wp)):
            D += kk * np.outer(np.conj(w), w)
    return D


def _lattice(nx=4, ny=4):
    cell = bloch.lattice_cell(nx, ny, R, GAP)
    bonds = bloch.cell_bonds(cell, 1.5 * GAP, ALPHA, INTACT, E, NU)
    return cell, bonds


def test_cell_bonds_of_the_lattice_are_the_six_nearest_neighbours():
    cell, bonds = _lattice()
    assert bonds.i.size == 3 * cell.n
    np.testing.assert_allclose(bonds.table.bp[:, 0], 2 * R + GAP, rtol=1e-12)
    keep, wx, wy = bloch.backbone(cell, bonds)
    assert keep.size == cell.n and wx and wy


@pytest.mark.parametrize("kdir", [(0.0, 1.0), (1.0, 0.0), (0.6, 0.8)])
def test_supercell_spectrum_is_the_folded_exact_lattice_dispersion(kdir):
    nx, ny = 4, 4
    cell, bonds = _lattice(nx, ny)
    a = 2 * R + GAP
    kn, kr, A = (bonds.table.bp[0, c] for c in (4, 5, 6))
    assert bonds.table.bp[0, 7] == pytest.approx(A) and bonds.table.bp[0, 8] == pytest.approx(A)
    m = RHO * math.pi * R ** 2
    minv = np.diag(1 / np.sqrt([m, m, 0.5 * m * R ** 2]))
    Lx, Ly = cell.size
    k = 0.37 * 2 * math.pi / Lx * np.asarray(kdir)
    exact = []
    for p in range(nx):
        for q in range(ny):
            G = 2 * math.pi * np.array([p / Lx, q / Ly])
            exact.extend(np.linalg.eigvalsh(minv @ _primitive_D(k + G, kn, kr, A, a) @ minv))
    exact = np.sqrt(np.clip(np.sort(exact), 0, None))
    w, _ = bloch.frequencies(cell, bonds, k, bloch.mass_diagonal(cell, RHO))
    np.testing.assert_allclose(w, exact, rtol=1e-9, atol=1e-9 * exact.max())


def test_lattice_acoustic_limit_matches_exact_lattice_moduli():
    """k -> 0 of the lattice: c_P^2 = (3 k_n + k_s) sqrt(3)/4 / rho_2D (see test_homogenise)."""
    cell, bonds = _lattice(6, 6)
    C = bloch.periodic_moduli(cell, bonds)
    kn, ks = bonds.table.kn[0], bonds.table.ks[0]
    lam, mu = math.sqrt(3) / 4 * (kn - ks), math.sqrt(3) / 4 * (kn + ks)
    np.testing.assert_allclose(C, [[lam + 2 * mu, lam, 0], [lam, lam + 2 * mu, 0], [0, 0, mu]],
                               rtol=1e-8, atol=1e-9 * C[0, 0])
    rho = RHO * math.pi * R ** 2 * cell.n / cell.area
    k = 1e-3 * 2 * math.pi / cell.size[1]
    cp, cs = bloch.acoustic_speeds(cell, bonds, RHO, (0, 1), k)
    assert cp == pytest.approx(math.sqrt((lam + 2 * mu) / rho), rel=1e-6)
    assert cs == pytest.approx(math.sqrt(mu / rho), rel=1e-6)


@pytest.fixture(scope="module")
def random_cell():
    cell, info = bloch.deposit_cell(height=16e-3, width=24e-3, seed=3)
    bonds = bloch.cell_bonds(cell, R / 2, 0.5, INTACT, E, NU)
    keep, wx, wy = bloch.backbone(cell, bonds)
    assert wx and wy
    return bloch.subcell(cell, bonds, keep)


def test_deposit_cell_keeps_the_no_touch_guarantee(random_cell):
    cell, _ = random_cell
    _, _, _, gap = bloch.cell_pairs(cell, 0.01 * R)
    assert gap.size == 0 or gap.min() >= 0.005 * R * (1 - 1e-9)


@pytest.mark.parametrize("direction", [(0.0, 1.0), (1.0, 0.0)])
def test_acoustic_limit_equals_relaxed_periodic_moduli(random_cell, direction):
    cell, bonds = random_cell
    C = bloch.periodic_moduli(cell, bonds)
    rho = RHO * math.pi * (cell.radius ** 2).sum() / cell.area
    cp_c, cs_c = bloch.christoffel_speeds(C, rho, direction)
    k = 1e-4 * 2 * math.pi / min(cell.size)
    cp, cs = bloch.acoustic_speeds(cell, bonds, RHO, direction, k)
    assert cp == pytest.approx(cp_c, rel=1e-4)
    assert cs == pytest.approx(cs_c, rel=1e-4)


def test_group_velocity_is_the_slope_of_the_branch(random_cell):
    cell, bonds = random_cell
    k0 = 0.3 * 2 * math.pi / cell.size[1]
    h = 1e-4 * k0
    res = bloch.dispersion(cell, bonds, RHO, (0, 1), [k0 - h, k0, k0 + h], n_branches=2)
    fd = (res["omega"][2] - res["omega"][0]) / (2 * h)
    np.testing.assert_allclose(res["group"][1], fd, rtol=1e-5)


def test_a_cell_cut_across_y_does_not_wrap_in_y():
    cell, bonds = _lattice(4, 4)
    cut = bonds.shift[:, 1] == 0            # drop every bond across the y seam
    sub = bloch.CellBonds(bonds.i[cut], bonds.j[cut], bonds.shift[cut],
                          system.BondTable(bonds.table.i[cut], bonds.table.j[cut],
                                           bonds.table.bp[cut], bonds.table.active[cut]))
    keep, wx, wy = bloch.backbone(cell, sub)
    assert keep.size == cell.n and wx and not wy


def test_line_crossings_of_the_lattice_are_uniform():
    cell, _ = _lattice(4, 6)
    cross = bloch.line_crossings(cell, 1.5 * GAP, n_lines=24)
    # lines through a row of centres cut only the 2 slanted bonds per disc; lines between rows
    # cut the same 2 per disc: 2 nx everywhere (lines exactly on a row count bonds above it)
    assert np.all(cross == 2 * 4)


def test_deposit_cell_seam_is_no_weaker_than_the_bulk_lines(random_cell):
    cell, _ = random_cell
    cross = bloch.line_crossings(cell, R / 4)
    assert cross[1:].min() <= cross[0]
