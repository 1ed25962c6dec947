"""Quasi-static homogenisation against the exact triangular-lattice result, and invariants."""
import math

import numpy as np
import pytest

from dem import homogenise, system
from tests.helpers import R, brute_pairs

E, NU, GAP = 2.0e10, 0.18, 1e-4
L = 2 * R + GAP
S = L * math.sqrt(3) / 2          # row spacing


def _lattice(nx=10, ny=14, jitter=0.0, seed=0):
    pos = np.array([[(x + 0.5 * (y % 2)) * L, y * S] for y in range(ny) for x in range(nx)])
    pos += [0.25 * L, R]
    if jitter:
        pos += jitter * np.random.default_rng(seed).uniform(-1, 1, pos.shape)
    W = nx * L
    pr = np.array(brute_pairs(pos, R, W, 2.0e-4 + 2 * jitter))
    radius = np.full(len(pos), R)
    tb = system.make_bonds(pos, radius, W, pr[:, 0], pr[:, 1], 0.9, 0.045, E, NU)
    return pos, radius, W, tb


def test_triangular_lattice_exact_moduli():
    """Derivation: affine strain, bond energy 1/2 L^2 [k_n (n.e.n)^2 + k_s (t.e.n)^2], cell
    area sqrt(3)/2 L^2 and the lattice sums over the three bond directions
    sum n n n n = 3/8 (dd + dd + dd) give lambda = sqrt(3)/4 (k_n - k_s),
    mu = sqrt(3)/4 (k_n + k_s), M = lambda + 2 mu = sqrt(3)/4 (3 k_n + k_s)."""
    pos, radius, W, tb = _lattice()
    kn, ks = tb.kn[0], tb.ks[0]
    ys = R + np.arange(14) * S
    window = (ys[3] - S / 4, ys[10] - S / 4)          # whole rows of bonds
    C, _ = homogenise.stiffness_matrix(pos, radius, W, tb, window=window)
    lam, mu = math.sqrt(3) / 4 * (kn - ks), math.sqrt(3) / 4 * (kn + ks)
    assert C[0, 0] == pytest.approx(lam + 2 * mu, rel=1e-9)
    assert C[1, 1] == pytest.approx(lam + 2 * mu, rel=1e-9)
    assert C[0, 1] == pytest.approx(lam, rel=1e-9)
    assert C[2, 2] == pytest.approx(mu, rel=1e-9)
    assert abs(C[0, 2]) < 1e-12 * C[0, 0]
    fit = homogenise.isotropic_fit(C)
    assert fit[0] == pytest.approx(lam, rel=1e-9) and fit[1] == pytest.approx(mu, rel=1e-9)
    assert fit[2] < 1e-9


def test_rigid_rotation_gives_zero_stress():
    pos, radius, W, tb = _lattice(jitter=2e-5)
    w = 1e-6
    s, u, th = homogenise.solve_strain(pos, radius, W, tb, [[0, -w], [w, 0]])
    scale = tb.kn.max() * w
    assert np.abs(s).max() < 1e-9 * scale
    np.testing.assert_allclose(th, w, rtol=1e-6)


def test_pure_shear_gives_symmetric_stress_on_a_disordered_network():
    """With every disc in moment equilibrium, sum_b d_b x f_b = -sum_p M_p = 0, so the
    Love-Weber stress over all bonds is symmetric; a wrong moment or force law breaks it."""
    pos, radius, W, tb = _lattice(jitter=4e-5, seed=3)
    s, u, th = homogenise.solve_strain(pos, radius, W, tb, [[0, 5e-7], [5e-7, 0]],
                                       window="all", hold_rotation=False)
    assert abs(s[0, 1] - s[1, 0]) < 1e-9 * abs(s[0, 1])
    assert np.abs(u).max() > 0     # the network really relaxed non-affinely


def test_nonaffine_relaxation_softens_a_disordered_network():
    """Relaxation can only lower the energy: relaxed moduli <= affine (Voigt) moduli."""
    pos, radius, W, tb = _lattice(jitter=4e-5, seed=5)
    C, _ = homogenise.stiffness_matrix(pos, radius, W, tb)
    every = np.ones(len(pos), bool)
    C_aff, _ = homogenise.stiffness_matrix(pos, radius, W, tb, boundary=every)
    assert C[1, 1] < C_aff[1, 1]
    assert C[2, 2] < C_aff[2, 2]


def test_effective_moduli_record():
    pos, radius, W, tb = _lattice()
    mass = np.full(len(pos), 2400 * math.pi * R * R)
    res = homogenise.effective_moduli(pos, radius, W, tb, mass)
    assert res["c_static"] == pytest.approx(math.sqrt(res["M"] / res["rho_eff"]))
    # plane strain: E, nu from (lambda, mu) recover lambda + 2 mu through Eq. 3's combination
    Ey, nu = res["E"], res["nu"]
    assert Ey * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) == pytest.approx(res["M_iso"], rel=1e-12)
    ds = homogenise.to_dataset(res, {"name": "lattice"})
    for v in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[v].attrs and "long_name" in ds[v].attrs
