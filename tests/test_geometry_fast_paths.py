"""dem.geometry's division-free fast paths return the very number of the full formula."""
import math

import numpy as np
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
