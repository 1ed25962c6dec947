"""The Griffith ratio's cheaper forms give criterion's very numbers: one division for the tip stress
(max(u, w) / h for max(u / h, w / h)), and the peak tracking's test that skips the ratio's
divisions where it cannot pass the peak. Both are checked against Eq. 2 as first written."""
import math

import numpy as np
from numba import njit

from dem import bonds, kernels as K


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


def test_the_peak_test_never_hides_a_rise_and_a_rise_is_criterions_number():
    rng = np.random.default_rng(4)
    r1, r2, gap, bp, q = _bonds(4000, rng)
    E, nu, T = 1e9, 0.2, 0.05
    rises = skips = 0
    for b in range(bp.shape[0]):
        ratio = K.criterion(bp, b, r1[b], r2[b], *q[b], E, nu, T)[0]
        # peaks at, just below and just above the ratio, far from it, and 0
        peaks = [0.0, ratio, np.nextafter(ratio, 0.0), np.nextafter(ratio, np.inf),
                 ratio * (1 - 1e-9), ratio * (1 + 1e-9), 0.5 * ratio, 2.0 * ratio + 1e-3]
        for pk in peaks:
            got = K.ratio_if_above(bp, b, r1[b], r2[b], *q[b], E, nu, T, pk)
            assert (got > pk) == (ratio > pk), (b, pk)
            if got > pk:
                assert got == ratio
                rises += 1
            elif got == 0.0 and ratio > 0.0:
                skips += 1
    assert rises > 4000 and skips > 4000          # both branches were taken
