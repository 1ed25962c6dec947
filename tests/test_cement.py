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


def test_network_bound_uses_the_periodic_image_of_each_bond():
    # a 6-wide periodic lattice: the discs at the seam have neighbours through the boundary;
    # with raw (non-minimum-image) branch vectors their bond directions would be wrong
    asm = hex_lattice(6, 4, 1e-3, 1e-4)
    i, j, _ = find_pairs(asm, 1.5e-4)
    assert cement.network_alpha_max(asm.pos, asm.width, i, j, asm.radius) == pytest.approx(0.5, rel=1e-9)
    shifted = asm.pos.copy()
    shifted[:, 0] = (shifted[:, 0] + 0.37 * asm.width) % asm.width     # move the seam
    assert cement.network_alpha_max(shifted, asm.width, i, j, asm.radius) == pytest.approx(0.5, rel=1e-9)
    assert cement.network_overlap_fraction(shifted, asm.width, i, j, asm.radius, 0.49) == 0.0
    bad = asm.pos[j] - asm.pos[i]                                        # no minimum image
    assert cement.alpha_max(i, j, bad, asm.radius) < 0.5


def test_the_paper_networks_are_admissible_only_below_one_half():
    """The random paper packing (seed 0): R/2 bonds limit alpha more than R/4 bonds, and the
    overlap share grows from 0 at the bound to most pairs near alpha = 1 (docs/calibration.md)."""
    from study.paper import facts as paper
    from study.paper.calibration import admissibility
    r4 = admissibility(paper.figure_config(8), [0], alpha=0.98)[0]
    r2 = admissibility(paper.figure_config(11), [0], alpha=0.98)[0]
    assert 0.3 < r2["alpha_max"] < r4["alpha_max"] < 0.5
    assert r4["overlap_fraction"] > 0.5 and r2["overlap_fraction"] > 0.5
    at_bound = admissibility(paper.figure_config(11), [0], alpha=r2["alpha_max"] * (1 - 1e-9))[0]
    assert at_bound["overlap_fraction"] == 0.0
