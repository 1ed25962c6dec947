"""Cement admissibility: hand-made discs with known largest half-width."""
import math

import numpy as np
import pytest

from dem import cement
from dem.assembly import branch_vector, find_pairs, hex_lattice


def _star(angles_deg, r_centre=1.0, r_out=1.0, gap=0.1):
    """Disc 0 at the origin bonded to discs at the given angles."""
    a = np.radians(angles_deg)
    D = r_centre + r_out + gap
    d = np.column_stack([D * np.cos(a), D * np.sin(a)])
    radius = np.r_[r_centre, np.full(a.size, r_out)]
    return np.zeros(a.size, int), np.arange(1, a.size + 1), d, radius


def test_equal_discs_limit_is_sine_of_half_the_smallest_angle():
    i, j, d, r = _star([0, 60, 180])
    assert cement.alpha_max(i, j, d, r) == pytest.approx(math.sin(math.radians(30)), rel=1e-12)
    # the wrap-around pair counts: 10 and 350 degrees are 20 degrees apart
    i, j, d, r = _star([10, 120, 350])
    assert cement.alpha_max(i, j, d, r) == pytest.approx(math.sin(math.radians(10)), rel=1e-12)


def test_unequal_discs_use_the_arc_on_the_big_disc():
    i, j, d, r = _star([0, 30], r_centre=2.0, r_out=1.0)
    # arc on the big disc: asin(alpha R_min / R_big) each; 2 asin(alpha / 2) = 30 degrees
    assert cement.alpha_max(i, j, d, r) == pytest.approx(2 * math.sin(math.radians(15)), rel=1e-12)
    i, j, d, r = _star([0, 90], r_centre=2.0, r_out=1.0)
    assert cement.alpha_max(i, j, d, r) == 1.0          # never overlaps for alpha <= 1


def test_triangular_lattice_overlaps_above_one_half():
    asm = hex_lattice(6, 6, 1e-3, 1e-4)
    i, j, _ = find_pairs(asm, 1.5e-4)
    d = branch_vector(asm, i, j)
    assert cement.alpha_max(i, j, d, asm.radius) == pytest.approx(0.5, rel=1e-9)
    assert cement.overlap_fraction(i, j, d, asm.radius, 0.49) == 0.0
    # every adjacent pair is 60 degrees apart, the edge rows' 180-degree pairs excepted
    frac = cement.overlap_fraction(i, j, d, asm.radius, 0.51)
    assert 0.5 < frac < 1.0
    assert cement.overlap_fraction(i, j, d, asm.radius, 0.99) == frac   # 180 degrees never overlaps


def test_a_disc_with_one_bond_sets_no_limit():
    i, j, d, r = _star([45])
    assert cement.alpha_max(i, j, d, r) == 1.0
    assert math.isnan(cement.overlap_fraction(i, j, d, r, 0.9))
