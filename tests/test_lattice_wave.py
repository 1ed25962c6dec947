"""Wave-speed estimators on a regular triangular lattice whose speed is known exactly.

For a triangular lattice of spacing a with bond stiffnesses k_n, k_s (rotations stay zero
for a plane wave by symmetry), lambda + 2 mu = sqrt(3)/4 (3 k_n + k_s) per unit depth and
rho_eff = m / (sqrt(3)/2 a^2), so c_L^2 = (3/8)(3 k_n + k_s) a^2 / m
(derivation in tests/test_homogenise.py). A column of ny rows with the bottom row held
is a fixed-free column of acoustic length (ny - 1/2) * row spacing.
"""
import math

import pytest

from study.tools import estimators as wavespeed
from study.tools import modal
from study.tools.measure import measure
from dem.simulate import run
from tests.helpers import lattice_column

NX, NY, R, GAP = 4, 30, 1e-3, 1e-4


@pytest.fixture(scope="module")
def lattice_run():
    model, state, c, length = lattice_column(NX, NY, GAP, t_end=6e-4)
    spacing = (2 * R + GAP) * math.sqrt(3) / 2
    m = modal.column_speed(model, state, length)
    ds = run(model, state)
    return ds, c, length, spacing, m


def test_resonance_recovers_the_lattice_speed(lattice_run):
    ds, c, length, _, _ = lattice_run
    est = wavespeed.resonance(ds.time.values, ds.vy.values[:, -1], length)
    assert est.value == pytest.approx(c, rel=0.01)
    assert abs(est.value - c) < 3 * est.uncertainty + 0.005 * c


def test_modal_resonance_recovers_the_lattice_speed(lattice_run):
    ds, c, length, _, m = lattice_run
    # discrete fixed-free chain: f = (c / (2 pi d)) 2 sin(pi / (2 (2N + 1))) with N free rows
    n_free = NY - 1
    d = length / (n_free + 0.5)
    f_exact = c / (math.pi * d) * math.sin(math.pi / (2 * (2 * n_free + 1)))
    assert m["frequency_dominant"] == pytest.approx(f_exact, rel=1e-6)
    assert m["speed"] == pytest.approx(c, rel=5e-3)
    assert m["mass_fraction"] > 0.8      # the uniform column's fundamental: 8/pi^2 = 0.81


def test_time_of_flight_recovers_the_lattice_speed(lattice_run):
    ds, c, _, spacing, _ = lattice_run
    # the pulse (1.5 us, c tau / 2 = 7 mm) is short enough that only the free-surface band
    # sees its own reflection during the first arrival; that band is left out
    est = measure(ds, ("tof_threshold", "tof_xcorr"))
    for e in est.values():
        assert e.value == pytest.approx(c, rel=0.03), e
