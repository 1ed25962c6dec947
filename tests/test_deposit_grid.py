"""The rain-model deposition on its cell grid places every disc where the plain scan of every
deposited disc, with the randoms as one array, places it: the same bits, the same randoms
used, the same drops (tests/deposit_reference.py is the algorithm as first written)."""
import numpy as np
import pytest

from deposit_reference import deposit_reference
from dem import assembly as A, pcg64 as P

pytestmark = pytest.mark.roundoff     # bits of two compiled kernels: one build, one machine

R = 1e-3


def _both(n, w, g_min, g_max, p_stick, floor, entropy):
    state = np.array(P.initial_state(entropy), np.uint64)
    grid = A._deposit(n, w, R, np.inf, g_min, g_max, p_stick, floor, state, 10 ** 7, 64)
    u = np.random.default_rng(entropy).random(2 * (n * (n + 1) // 2 + 80 * n) + 1024)
    scan = deposit_reference(n, w, R, np.inf, g_min, g_max, p_stick, floor, u, 10 ** 7, 64)
    assert scan[4] == 0                       # the array of randoms was long enough
    return grid, scan


CASES = {  # n, width, g_min, g_max, p_stick, floor roughness
    "paper": (473, 47e-3, 0.005 * R, 0.267 * R, 0.35, 0.05 * R),
    # 3 (2 R + g_max): two grid columns, so every column is searched
    "narrowest width": (200, 3 * 2.267 * R, 0.005 * R, 0.267 * R, 0.35, 0.05 * R),
    "five columns": (300, 5.01 * 2.267 * R, 0.005 * R, 0.267 * R, 0.35, 0.05 * R),
    "wide, shallow": (400, 300e-3, 0.005 * R, 0.267 * R, 0.35, 0.05 * R),
    # a pile of some 190 rows: the grid grows past its first 64
    "tall pile": (600, 8e-3, 0.005 * R, 0.267 * R, 0.35, 0.05 * R),
    "never sticks": (300, 30e-3, 0.005 * R, 0.267 * R, 0.0, 0.05 * R),
    "always sticks": (300, 30e-3, 0.005 * R, 0.267 * R, 1.0, 0.05 * R),
    "flat floor, equal gaps": (300, 30e-3, 0.1 * R, 0.1 * R, 0.35, 0.0),
    "wide gaps": (300, 30e-3, 0.02 * R, 0.6 * R, 0.5, 0.2 * R),
}


@pytest.mark.parametrize("name", list(CASES))
def test_grid_deposit_is_the_scan_to_the_bit(name):
    (pos, m, used, drops, status), (pos0, m0, used0, drops0, status0) = _both(*CASES[name], [7, 1])
    assert (m, used, drops, status) == (m0, used0, drops0, status0)
    assert m == CASES[name][0] and status == 0
    assert np.array_equal(pos, pos0)
    if name == "tall pile":
        assert pos[:, 1].max() > 64 * 2.267 * R * 1.000001


def test_random_settings_give_the_scans_deposits():
    rng = np.random.default_rng(2026)
    for trial in range(12):
        g_max = float(rng.uniform(0.01, 0.5)) * R
        case = (int(rng.integers(20, 500)), float(rng.uniform(3 * (2 * R + g_max), 80e-3)),
                min(g_max, float(rng.uniform(0.001, 0.02)) * R), g_max,
                float(rng.uniform()), float(rng.choice([0.0, 0.05 * R])))
        grid, scan = _both(*case, [trial, 3])
        assert grid[1:] == scan[1:], case
        assert np.array_equal(grid[0], scan[0]), case
