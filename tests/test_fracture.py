"""Generalised Griffith criterion (Eq. 2): onset, growth, break and the 'off' mode."""
import math

import numpy as np
import pytest

from dem import bonds, kernels as K, simulate
from tests.helpers import R, asm

E, NU, T = 2.0e10, 0.18, 1.0
GAP, ALPHA, INTACT = 1e-4, 0.9, 0.95
V = 0.01   # m/s pulling speed


def _pull(mode, t_end, components=("vx", "vy", "omega")):
    a = asm([[0, 0], [2 * R + GAP, 0]])
    still = {"shape": "table", "t": [0.0], "values": [[0.0, 0.0, 0.0]]}
    pull = {"shape": "table", "t": [0.0], "values": [[V, 0.0, 0.0]]}
    cfg = {"bonds": {"pairs": [[0, 1]], "alpha": ALPHA, "intact_fraction": INTACT, "modulus": E,
                     "poisson": NU, "surface_energy": T, "fracture": mode},
           "contacts": {"enabled": False},
           "drive": [{"name": "fixed", "select": {"ids": [0]}, "history": still},
                     {"name": "pull", "select": {"ids": [1]}, "history": pull,
                      "components": list(components)}],
           "time": {"t_end": t_end}, "output": {"interval": 1e-7, "progress": False}}
    return simulate.simulate(cfg, a)


def _onset_stretch():
    beta = ALPHA * (1 - INTACT)
    yt, ht, _, _ = bonds.tip_geometry(R, R, GAP, beta)
    sigma = math.sqrt(math.pi * T * E / (2 * (1 - NU ** 2) * beta * R))
    return ht * sigma / E


def test_crack_onset_growth_and_break_in_tension():
    dl_star = _onset_stretch()
    t_star = dl_star / V
    ds = _pull("grow", 3 * t_star)
    assert ds.sizes["event"] >= 1
    t0 = float(ds.event_time[0])
    assert t0 == pytest.approx(t_star, abs=1.5 * ds.attrs["dt"])
    assert int(ds.event_mode[0]) == K.MODE_TENSION
    # beta only grows, and the bond ends broken with beta = alpha
    beta = ds.event_beta.values
    assert np.all(np.diff(beta) >= 0) and beta[0] > ALPHA * (1 - INTACT)
    assert int(ds.event_broke[-1]) == 1 and int(ds.bond_intact[0]) == 0
    assert float(ds.bond_beta_final[0]) == pytest.approx(ALPHA)
    # a broken bond carries nothing: the strain energy is gone, and was booked as released
    assert float(ds.energy_strain_tension[-1]) == 0.0
    assert float(ds.energy_released_fracture[-1]) > 0.0


def test_off_mode_records_the_peak_ratio_without_damage():
    dl_star = _onset_stretch()
    t_end = 2 * dl_star / V
    ds = _pull("off", t_end)
    assert ds.sizes["event"] == 0
    assert float(ds.bond_beta_final[0]) == float(ds.bond_beta[0])
    # ratio ~ stretch^2: the peak at the last step is (dL / dL*)^2
    n = ds.attrs["n_steps"]
    dl_last = V * (n - 1) * ds.attrs["dt"]
    assert float(ds.bond_peak_ratio[0]) == pytest.approx((dl_last / dl_star) ** 2, rel=1e-3)


def test_shear_loading_is_classified_as_shear():
    """Pulling disc j sideways (rotations held) loads the bond in shear."""
    a = asm([[0, 0], [2 * R + GAP, 0]])
    still = {"shape": "table", "t": [0.0], "values": [[0.0, 0.0, 0.0]]}
    slide = {"shape": "table", "t": [0.0], "values": [[0.0, V, 0.0]]}
    cfg = {"bonds": {"pairs": [[0, 1]], "alpha": ALPHA, "intact_fraction": INTACT,
                     "surface_energy": 0.05, "fracture": "grow"},
           "contacts": {"enabled": False},
           "drive": [{"select": {"ids": [0]}, "history": still},
                     {"select": {"ids": [1]}, "history": slide}],
           "time": {"t_end": 2e-4}, "output": {"interval": 1e-6, "progress": False}}
    ds = simulate.simulate(cfg, a)
    assert ds.sizes["event"] >= 1
    assert int(ds.event_mode[0]) == K.MODE_SHEAR
