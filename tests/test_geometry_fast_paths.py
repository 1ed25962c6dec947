"""dem.geometry's fast paths: min_image and wrap_angle return the very number of the full
formula; chord_rotation is atan2 of the turn to round-off, and exactly 0 at rest."""
import math

import numpy as np
import pytest
from numba import njit

from dem import geometry


@njit
def _min_image_formula(dx, width):      # the rule before its fast path, compiled the same way
    if width > 0.0:
        dx -= width * math.floor(dx / width + 0.5)
    return dx


@njit
def _wrap_formula(x):
    return x - 2.0 * math.pi * math.floor((x + math.pi) / (2.0 * math.pi))


@njit
def _period_formula(x, width):
    if width > 0.0:
        x -= width * math.floor(x / width)
    return x


def _same(a, b):
    a, b = float(a), float(b)
    return (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) == math.copysign(1, b))


def test_min_image_equals_the_formula_bit_for_bit():
    rng = np.random.default_rng(0)
    for width in (0.0, 0.66, 3e-2, 1.0):
        w = width or 1.0
        xs = np.concatenate([rng.uniform(-1.5 * w, 1.5 * w, 4000), rng.uniform(-1e-3, 1e-3, 1000),
                             [0.0, -0.0, 0.25 * w, -0.25 * w, np.nextafter(0.25 * w, 0), 0.5 * w,
                              -0.5 * w, np.nan, np.inf]])
        for x in xs:
            assert _same(geometry.min_image(float(x), width), _min_image_formula(float(x), width)), (x, width)


def test_wrap_angle_equals_the_formula_bit_for_bit():
    rng = np.random.default_rng(1)
    xs = np.concatenate([rng.uniform(-7.0, 7.0, 4000), rng.uniform(-1e-4, 1e-4, 1000),
                         [0.0, -0.0, 1.0, -1.0, np.nextafter(1.0, 2.0), math.pi, -math.pi, np.nan]])
    for x in xs:
        assert _same(geometry.wrap_angle(float(x)), _wrap_formula(float(x))), x


def _chord_reference(dx, dy, dx0, dy0):
    """The angle from d0 to d in extended precision (x87 long double on x86-64): the truth."""
    ld = np.longdouble
    s = ld(dx0) * ld(dy) - ld(dy0) * ld(dx)
    c = ld(dx0) * ld(dx) + ld(dy0) * ld(dy)
    return np.arctan2(s, c)


def test_chord_rotation_is_atan2_to_round_off_at_every_angle():
    """Series branch (turns below 7.1 deg) and atan2 branch alike: within a few ulp of the
    extended-precision angle, relative to the size of the products it is computed from."""
    if np.finfo(np.longdouble).eps >= 1e-18:
        pytest.skip("needs an extended-precision long double for the reference")
    rng = np.random.default_rng(2)
    n = 20000
    L0 = rng.uniform(1e-4, 1e-2, n)
    phi0 = rng.uniform(-math.pi, math.pi, n)
    # turns from 1e-12 rad to pi, half of them around the series' bound atan(CHORD_SERIES)
    turn = np.concatenate([np.exp(rng.uniform(math.log(1e-12), math.log(math.pi), n // 2)),
                           math.atan(geometry.CHORD_SERIES) * rng.uniform(0.98, 1.02, n // 2)])
    turn *= rng.choice([-1.0, 1.0], n)
    stretch = rng.uniform(0.9, 1.1, n)
    dx0, dy0 = L0 * np.cos(phi0), L0 * np.sin(phi0)
    dx, dy = stretch * L0 * np.cos(phi0 + turn), stretch * L0 * np.sin(phi0 + turn)
    eps = np.finfo(float).eps
    for k in range(n):
        got = geometry.chord_rotation(dx[k], dy[k], dx0[k], dy0[k])
        want = _chord_reference(dx[k], dy[k], dx0[k], dy0[k])
        # s and c carry about eps (|dx0 dy| + |dy0 dx|) of rounding; the angle then eps * that / |d0||d|
        size = (abs(dx0[k] * dy[k]) + abs(dy0[k] * dx[k]) + abs(dx0[k] * dx[k]) + abs(dy0[k] * dy[k]))
        bound = 4 * eps * (size / math.hypot(dx0[k], dy0[k]) / math.hypot(dx[k], dy[k]) + abs(float(want)))
        assert abs(got - float(want)) <= bound, (k, got, float(want), turn[k])
    # d0 along x: then s = dy and c = dx exactly, and only the series (or atan2) and its one
    # division round, so the angle must hold to a few ulp of itself (a series term left out
    # or a wrong coefficient shows here: z^15 / 15 is 1.5e-14 of the angle at the bound)
    for k in range(n):
        x, y = stretch[k] * math.cos(turn[k]), stretch[k] * math.sin(turn[k])
        got = geometry.chord_rotation(x, y, 1.0, 0.0)
        want = float(np.arctan2(np.longdouble(y), np.longdouble(x)))
        assert abs(got - want) <= 2 * eps * abs(want), (k, got, want)


def test_chord_rotation_is_zero_at_the_reference_and_odd():
    """d == d0 gives 0.0 exactly (a bond at rest feels no turn: the stored-direction form
    atan2(dy, dx) - atan2(dy0, dx0) gave up to 4e-16 rad there whenever numpy's and libm's
    atan2 differed by an ulp); swapping d and d0 flips the sign exactly."""
    rng = np.random.default_rng(3)
    d = rng.uniform(-3e-3, 3e-3, (5000, 2))
    e = d + rng.uniform(-1e-6, 1e-6, d.shape)
    for (x, y), (x1, y1) in zip(d, e):
        assert geometry.chord_rotation(x, y, x, y) == 0.0
        assert geometry.chord_rotation(x1, y1, x, y) == -geometry.chord_rotation(x, y, x1, y1)
    # half a turn: pi, as wrap_angle's (-pi, pi] has it
    assert geometry.chord_rotation(-1e-3, 0.0, 1e-3, 0.0) == math.pi


def test_wrap_period_equals_the_formula_bit_for_bit():
    """Including x one ulp below the width, where x / width must not round up to 1."""
    rng = np.random.default_rng(1)
    for width in (0.0, 0.66, 3e-2, 1.0, 0.1 * 3):
        w = width or 1.0
        xs = np.concatenate([rng.uniform(-1.5 * w, 2.5 * w, 4000), rng.uniform(0, w, 2000),
                             [0.0, -0.0, w, -w, np.nextafter(w, 0), np.nextafter(w, 2 * w),
                              np.nextafter(0.0, -1.0), np.nextafter(0.0, 1.0), 5e-324, 2 * w,
                              np.nan, np.inf, -np.inf]])
        xs = np.concatenate([xs, [np.nextafter(w, 0) * f for f in (1.0, 1 - 2 ** -52)]])
        for x in xs:
            assert _same(geometry.wrap_period(float(x), width), _period_formula(float(x), width)), (x, width)

    # the array form (dem.stream's snapshots) is the scalar one, element by element
    xs = np.concatenate([rng.uniform(-1.5, 2.5, 3000), [np.nextafter(0.66, 0), -0.0, 0.66]])
    for width in (0.0, 0.66):
        got = geometry.wrap_periods(xs.copy(), width)
        assert all(_same(g, geometry.wrap_period(float(x), width)) for g, x in zip(got, xs))
