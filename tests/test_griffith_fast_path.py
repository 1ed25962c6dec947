"""The Griffith ratio's cheaper forms against Eq. 2 as first written: criterion's one division
for the tip stress (max(u, w) / h for max(u / h, w / h)) gives its very numbers; the peak
tracking's division-free measure (kernels.griffith_measure) is the ratio times a constant of
the bond, so its peak converted (kernels.peak_ratios) is the peak ratio to rounding."""
import math

import numpy as np
import pytest
from numba import njit

from dem import bonds, kernels as K

pytestmark = pytest.mark.roundoff     # bits of two compiled forms of one formula


@njit
def _eq2_as_written(r1, r2, gap, beta, dl, roll, psi_i, psi_j, E, nu, T):
    """Eq. 2's LHS/RHS at the worse tip with two tip stresses, compiled as the kernels are."""
    if beta <= 0.0:
        return 0.0
    yt, ht, x1t, x2t = bonds.tip_geometry(r1, r2, gap, beta)
    G = E / (2.0 * (1.0 + nu))
    s_up = E * (dl + yt * roll) / ht
    s_dn = E * (dl - yt * roll) / ht
    sn = max(s_up, s_dn, 0.0)
    ss = G * (psi_i * x1t + psi_j * x2t) / ht
    lhs = sn * sn + ss * ss / (2.0 * (1.0 + nu))
    c = beta * min(r1, r2)
    rhs = math.pi * T * E / (2.0 * (1.0 - nu * nu) * c)
    return lhs / rhs


def _bonds(n, rng):
    """A bond table of n bonds with unequal radii, gaps, crack widths (some 0) and its q."""
    r1 = rng.uniform(0.6e-3, 1.2e-3, n)
    r2 = rng.uniform(0.6e-3, 1.2e-3, n)
    gap = rng.uniform(1e-5, 2.5e-4, n)
    bp = np.zeros((n, K.NCOL))
    bp[:, K.L0] = r1 + r2 + gap
    bp[:, K.ALPHA] = 0.9
    bp[:, K.BETA] = np.where(rng.random(n) < 0.1, 0.0, rng.uniform(1e-3, 0.85, n))
    q = rng.standard_normal((n, 4)) * np.array([1e-6, 1e-3, 1e-3, 1e-3])
    q[::7, 0] = -np.abs(q[::7, 0])          # compressed: no tension at either tip
    q[::7, 1] = 0.0
    return r1, r2, gap, bp, q


def test_criterion_equals_eq2_as_written_bit_for_bit():
    rng = np.random.default_rng(3)
    r1, r2, gap, bp, q = _bonds(20000, rng)
    E, nu, T = 1e9, 0.2, 0.05
    for b in range(bp.shape[0]):
        gap_b = bp[b, K.L0] - r1[b] - r2[b]             # the kernels' gap (kernels.bond_gap)
        want = _eq2_as_written(r1[b], r2[b], gap_b, bp[b, K.BETA], *q[b], E, nu, T)
        got, share = K.criterion(bp, b, r1[b], r2[b], *q[b], E, nu, T)
        assert got == want and 0.0 <= share <= 1.0, b


def _measure_and_ratio(bp, r1, r2, q, E, nu, T):
    kappa = K.griffith_kappa(nu)
    n = bp.shape[0]
    Q = np.array([K.griffith_measure(bp, b, r1[b], r2[b], *q[b], kappa) for b in range(n)])
    radius = np.concatenate([r1, r2])
    conv = K.peak_ratios(bp, np.arange(n), np.arange(n, 2 * n), radius, Q, E, nu, T, np.empty(n))
    want = np.array([_eq2_as_written(r1[b], r2[b], bp[b, K.L0] - r1[b] - r2[b], bp[b, K.BETA],
                                     *q[b], E, nu, T) for b in range(n)])
    return Q, conv, want


def test_the_measure_converted_is_eq2s_ratio_for_equal_and_unequal_radii():
    """Stretch, roll and turns together, each alone (the tension and the shear terms, so a wrong
    kappa or tip factor fails), compressed, and uncracked bonds."""
    rng = np.random.default_rng(4)
    r1, r2, gap, bp, q = _bonds(6000, rng)
    r2[::2] = r1[::2]                                   # equal radii: the square-root-free form
    bp[:, K.L0] = r1 + r2 + gap
    q[1::5, 1:] = 0.0                                   # stretch only
    q[2::5, 0] = 0.0                                    # no stretch: roll and turns
    q[2::5, 1] = 0.0
    q[3::5, :2] = 0.0                                   # turns only, one disc
    q[3::5, 3] = 0.0
    E, nu, T = 1e9, 0.2, 0.05
    Q, conv, want = _measure_and_ratio(bp, r1, r2, q, E, nu, T)
    cracked = bp[:, K.BETA] > 0
    assert np.all(Q[~cracked] == 0.0) and np.all(conv[~cracked] == 0.0)
    # zero exactly where Eq. 2's LHS is (a compressed bond, stretch only), positive elsewhere
    assert np.array_equal(Q == 0.0, want == 0.0) and np.sum(want[cracked] > 0) > 4000
    np.testing.assert_allclose(conv, want, rtol=1e-13, atol=0.0)


def test_the_measures_order_is_the_ratios_order_on_one_bond():
    """The peak of the measure is the peak of the ratio: along a history of one bond's
    displacements, the step of the largest measure is the step of the largest ratio."""
    rng = np.random.default_rng(7)
    E, nu, T = 1e9, 0.2, 0.05
    for trial in range(200):
        r1, r2, gap, bp, q = _bonds(1, rng)
        if trial % 2:
            r2[:] = r1
            bp[:, K.L0] = r1 + r2 + gap
        bp[:, K.BETA] = rng.uniform(1e-3, 0.85)
        hist = rng.standard_normal((300, 4)) * np.array([1e-6, 1e-3, 1e-3, 1e-3])
        n = hist.shape[0]
        Q, conv, want = _measure_and_ratio(np.repeat(bp, n, 0), np.repeat(r1, n), np.repeat(r2, n),
                                           hist, E, nu, T)
        assert np.argmax(Q) == np.argmax(want) and conv.max() == pytest.approx(want.max(), rel=1e-13)


def test_the_bond_loop_tracks_each_bonds_ratio_and_skips_only_bonds_at_rest():
    """Peaks written by the bond loop (fracture off) are max(old peak, griffith_measure) of each
    bond's own displacements, and converted they are criterion's ratios. Bonds at their bonded
    state (all four displacements 0) are skipped; a bond displaced in one coordinate only (a
    stretch, a roll, a turn of one disc) must not be."""
    from dem import simulate
    from benchmarks import dem as bench
    asm = bench._assembly("hex", 400)
    cfg = bench._cfg(asm, 1)
    cfg["bonds"]["intact_fraction"] = 0.6                   # every bond cracked: beta > 0
    model, state = simulate.build(cfg, asm)
    P, B, W, mat = state.particles, state.bonds, state.work, model.material
    assert mat.track and B.peak.size == B.i.size and np.all(B.bp[:, K.BETA] > 0)
    rng = np.random.default_rng(5)
    n = P.pos.shape[0]
    # discs 0..n/4 translated, the next quarter turned, one disc of the next pair moved in
    # x only; the rest (and so many bonds) exactly at rest
    P.pos[: n // 4] += rng.normal(0.0, 1e-8, (n // 4, 2))
    P.theta[n // 4: n // 2] += rng.normal(0.0, 1e-4, n // 2 - n // 4)
    P.pos[n // 2, 0] += 3e-9
    old = np.where(rng.random(B.i.size) < 0.5, 0.0, rng.uniform(0.0, 1e-18, B.i.size))
    B.peak[:] = old
    nb = B.i.size
    f_b, m_b, q = np.zeros((nb, 2)), np.zeros((nb, 2)), np.zeros((nb, 4))
    K.bond_loads(P.pos, P.theta, P.vel, P.omega, P.radius, B.i, B.j, B.bp, B.active, model.width,
                 0.0, f_b, m_b, W.f_db[:0], W.m_db[:0], q, True, True, mat.E, mat.nu, mat.T,
                 B.peak, False, W.e_bond, W.e_block, False, W.force, W.moment, W.fdamp, W.mdamp,
                 B.part_ptr[:0], B.part_run[:0], B.part_role[:0])
    r = P.radius
    kappa = K.griffith_kappa(mat.nu)
    want = np.array([max(old[b], K.griffith_measure(B.bp, b, r[B.i[b]], r[B.j[b]], *q[b], kappa))
                     for b in range(nb)])
    assert np.array_equal(B.peak, want)
    rose = B.peak > old
    ratio = K.peak_ratios(B.bp, B.i, B.j, r, B.peak, mat.E, mat.nu, mat.T, np.empty(nb))
    crit = np.array([K.criterion(B.bp, b, r[B.i[b]], r[B.j[b]], *q[b], mat.E, mat.nu, mat.T)[0]
                     for b in range(nb)])
    np.testing.assert_allclose(ratio[rose], crit[rose], rtol=1e-13, atol=0.0)
    at_rest = np.all(q == 0.0, axis=1)
    moved = ~at_rest
    assert 0 < at_rest.sum() < nb and np.all(B.peak[at_rest] == old[at_rest])
    # the ratio rose above the old peak on loaded bonds (the test is not vacuous), including
    # bonds displaced in a single coordinate
    assert np.sum(B.peak[moved] > old[moved]) > nb // 10
    single = moved & (np.sum(q != 0.0, axis=1) < 4)
    assert single.any() and np.any(B.peak[single] > old[single])


def test_tip_geometry_of_equal_and_unequal_radii_is_the_formula():
    """x_k = sqrt(R_k^2 - y^2) at y = beta R_min, h = R1 + R2 + gap - x1 - x2 (equal radii share
    one square root: the same number)."""
    rng = np.random.default_rng(6)
    for _ in range(2000):
        r1 = rng.uniform(0.5e-3, 1.5e-3)
        r2 = r1 if rng.random() < 0.5 else rng.uniform(0.5e-3, 1.5e-3)
        gap, beta = rng.uniform(1e-5, 3e-4), rng.uniform(0.0, 0.95)
        y = beta * min(r1, r2)
        x1, x2 = math.sqrt(r1 * r1 - y * y), math.sqrt(r2 * r2 - y * y)
        assert bonds.tip_geometry(r1, r2, gap, beta) == (y, r1 + r2 + gap - x1 - x2, x1, x2)
