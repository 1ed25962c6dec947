"""The calibration's seed split and its joint bootstrap, on synthetic per-seed speeds whose
exact answers are known (c ~ rho^-1/2; c linear in alpha)."""
import math

import numpy as np
import pytest
import xarray as xr

from study.paper.calibration import SeedSplitError, check_seed_split
from study.paper.validation import bootstrap, interval

CAL, VAL = list(range(10)), list(range(10, 20))


def test_disjoint_seeds_are_required_and_named():
    assert check_seed_split(CAL, VAL, [0, 10]) == (CAL, VAL)
    with pytest.raises(SeedSplitError, match=r"calibration_seeds .* validation_seeds .* share seeds \[3\]"):
        check_seed_split([1, 2, 3], [3, 4])
    with pytest.raises(SeedSplitError, match=r"config field seeds .* \[7\] are neither"):
        check_seed_split([0, 1], [2, 3], [0, 7])
    with pytest.raises(SeedSplitError, match="validation_seeds = \\[\\]"):
        check_seed_split([0], [])


def _speeds(c_by_fig, dc_by_fig=None):
    roles = ["calibration"] * len(CAL) + ["validation"] * len(VAL)
    out = {}
    for f, c in c_by_fig.items():
        dc = np.zeros_like(c) if dc_by_fig is None else dc_by_fig[f]
        out[f] = xr.Dataset({"wave_speed": (("seed", "estimator"), c[:, None]),
                             "dspeed_dalpha": (("seed", "estimator"), dc[:, None])},
                            coords={"seed": CAL + VAL, "estimator": ["modal"], "role": ("seed", roles)})
    return out


def test_admissible_route_scales_rho_exactly_and_propagates_it():
    rng = np.random.default_rng(1)
    rho0 = 5000.0
    c8 = 1460.0 * (1 + 0.1 * rng.standard_normal(20))
    c8 *= 1460.0 / c8[:10].mean()                      # rho0 is the exact fit on the calibration seeds
    c11 = 1.3 * c8
    cal = {"admissible": {"alpha": 0.41, "density": rho0, "fitted": ["density"]}}
    b = bootstrap(cal, _speeds({8: c8, 11: c11, 12: 0.9 * c11}), "admissible", "modal", 500, 0)
    # identity draw = the point estimate
    assert b["density"][0] == pytest.approx(rho0, rel=1e-12)
    assert b["mean"][(8, "calibration")][0] == pytest.approx(1460.0, rel=1e-12)
    assert b["mean"][(11, "validation")][0] == pytest.approx(c11[10:].mean(), rel=1e-12)
    # every resample refits rho: its calibration-seed Fig. 8 mean is the target again
    assert np.allclose(b["mean"][(8, "calibration")], 1460.0, rtol=1e-12)
    # rho_b = rho0 (mean c8_b / 1460)^2, resample by resample
    scale = b["scale"]
    assert np.allclose(b["density"], rho0 / scale ** 2)
    # the validation prediction carries the density's spread: wider than the seed spread alone
    _, lo, hi = interval(b["mean"][(11, "validation")])
    own = c11[10:].std(ddof=1) / math.sqrt(10)
    assert hi - lo > 2 * 1.96 * own * 0.9
    # ratios are rho-free
    assert np.allclose(b["ratio"]["validation"], 0.9)


def test_one_parameter_alpha_is_recovered_on_a_linear_model():
    # c_s(alpha) = k_s + 1600 alpha: the Fig. 8 mean is 1460 at alpha* exactly
    rng = np.random.default_rng(2)
    k = 1300 * (1 + 0.05 * rng.standard_normal(20))
    a_star = (1460.0 - k[:10].mean()) / 1600
    a0 = a_star * 1.02                                 # a slightly wrong point estimate
    c = k + 1600 * a0
    dc = np.full(20, 1600.0)
    dc[3] = 1e6                                        # one seed's line jumps inside the step: ignored
    cal = {"one_parameter": {"alpha": a0, "density": 2400.0, "fitted": ["alpha"], "alpha_bounds": [0.02, 1.0]}}
    b = bootstrap(cal, _speeds({8: c, 11: c, 12: c}, {8: dc, 11: dc, 12: dc}), "one_parameter", "modal", 200, 0)
    assert b["alpha"][0] == pytest.approx(a_star, rel=1e-10)   # a Newton step is exact here
    assert np.all(b["density"] == 2400.0)
    boot_alpha = (1460.0 - np.array([k[:10][i].mean() for i in
                                     np.random.default_rng(0).integers(0, 10, (200, 10))])) / 1600
    assert np.allclose(np.sort(b["alpha"][1:]), np.sort(np.clip(boot_alpha, 0.02, 1.0)))
    assert np.allclose(b["mean"][(8, "calibration")], 1460.0)


def test_a_fit_that_hit_its_bound_stays_there():
    # c12/c11 = 1 - 0.1 alpha cannot reach 0.7986 for alpha <= 1: the fit stops at 1
    c11 = np.full(20, 1400.0)
    cal = {"two_parameter": {"alpha": 1.0, "density": 27000.0, "fitted": ["alpha", "density"],
                             "alpha_bounds": [0.02, 1.0], "matched": False}}
    b = bootstrap(cal, _speeds({8: c11, 11: c11, 12: 0.9 * c11}, {8: 0 * c11, 11: 0 * c11, 12: -0.1 * c11}),
                  "two_parameter", "modal", 100, 0)
    assert np.all(b["alpha"] == 1.0)
    assert np.allclose(b["ratio"]["validation"], 0.9)


def test_two_parameter_ratio_is_matched_on_every_resample():
    # c12 = c11 - 280 alpha on every seed (one slope); the mean ratio 1 - 280 alpha mean(1/c11)
    # reaches 0.7986 near alpha = 1.007, inside bounds that reach 1.1
    rng = np.random.default_rng(3)
    c11 = 1400 * (1 + 0.04 * rng.standard_normal(20))
    a0 = 0.9
    c12 = c11 - 280 * a0
    cal = {"two_parameter": {"alpha": a0, "density": 27000.0, "fitted": ["alpha", "density"],
                             "alpha_bounds": [0.02, 1.1]}}
    b = bootstrap(cal, _speeds({8: c11, 11: c11, 12: c12}, {8: 0 * c11, 11: 0 * c11, 12: np.full(20, -280.0)}),
                  "two_parameter", "modal", 100, 0)
    exact = (1 - 1150 / 1440) / 280 / np.mean(1 / c11[:10])
    assert b["alpha"][0] == pytest.approx(exact, rel=1e-3)     # first order: Jensen's gap only
    assert np.allclose(b["ratio"]["calibration"], 1150 / 1440, rtol=1e-3)
    assert b["alpha"][1:].std() > 0                            # the resamples move it
