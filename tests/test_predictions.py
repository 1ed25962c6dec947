"""The paper study's checks: what counts as a prediction, and numbers printed for people."""
import math

import numpy as np
import pytest
import xarray as xr

from study.paper import predictions as pr
from study.tools.tables import human, percent

CAL, VAL = list(range(10)), list(range(10, 20))


def _speeds(c):
    roles = ["calibration"] * 10 + ["validation"] * 10
    return {f: xr.Dataset({"wave_speed": (("seed", "estimator"), v[:, None]),
                           "dspeed_dalpha": (("seed", "estimator"), 0 * v[:, None])},
                          coords={"seed": CAL + VAL, "estimator": ["modal"], "role": ("seed", roles)})
            for f, v in c.items()}


def _checks(c11_over_c8, c12_over_c11):
    rng = np.random.default_rng(0)
    c8 = 1460 * (1 + 0.05 * rng.standard_normal(20))
    c8 *= 1460 / c8[:10].mean()
    c11 = c11_over_c8 * c8
    cal = {"admissible": {"alpha": 0.41, "density": 17000.0, "fitted": ["density"]}}
    return pr.speed_checks(cal, _speeds({8: c8, 10: c8 / math.sqrt(2), 11: c11, 12: c12_over_c11 * c11}),
                           "admissible", "modal", 300, 0)


def test_fitted_and_identity_values_are_not_counted():
    rows = {r["check"]: r for r in _checks(1440 / 1460, 0.80)}
    assert rows["Fig. 8 speed, calibration seeds"]["could_fail"] == "no"
    ident = rows["c(Fig. 8) / c(Fig. 10) = sqrt(2), validation seeds"]
    assert ident["could_fail"] == "no" and ident["value"] == pytest.approx(math.sqrt(2))
    assert rows["Fig. 11 speed, validation seeds"]["independent"]
    assert not rows["crack sensitivity c12/c11, validation seeds"]["independent"]   # Figs. 11 and 12 again
    text = pr.count(list(rows.values()), ["density"])
    # Fig. 8 (fitted) + Figs. 11 and 12; Fig. 8 on new seeds is the same paper datum
    assert not rows["Fig. 8 speed, validation seeds"]["independent"]
    assert text.startswith("free parameters fitted: 1 (density) against 3 independent data")
    assert "Failed checks: none" in text


def test_a_crack_sensitivity_out_of_reach_is_a_failed_check():
    rows = {r["check"]: r for r in _checks(1440 / 1460, 0.92)}
    r = rows["crack sensitivity c12/c11, validation seeds"]
    assert r["could_fail"] == "yes" and not r["passed"]
    assert not rows["Fig. 12 speed, validation seeds"]["passed"]          # 0.92 x 1440 = 1325: +15 %
    assert r["ci_low"] <= r["value"] <= r["ci_high"]
    assert "Failed checks: Fig. 12 speed, validation seeds; crack sensitivity" in pr.count(list(rows.values()),
                                                                                            ["density"])


def test_numbers_for_people():
    assert human(-2.08e-14) == "0"          # a relative error that is zero to rounding
    assert human(0.00025) == "0.00025" and human(3e-6) == "3e-06" and human(27380.6) == "27381"
    assert human(0.8481) == "0.848" and human(math.nan) == ""
    assert percent(-2.08e-14) == "0.0 %" and percent(-0.00811) == "-0.8 %" and percent(0.292) == "+29.2 %"


def _damped_run(pulse, vy_at_pulse_end):
    """A stand-in DEM run: its recorded config's pulse and snapshots at 0, the pulse end and 200 us."""
    import json
    n = vy_at_pulse_end.size
    snaps = np.vstack([np.zeros(n), vy_at_pulse_end, -0.1 * np.ones(n)])
    cfg = {"drive": [{"history": {"shape": "square", "duration": pulse}}]}
    return xr.Dataset({"snapshot_vy": (("snapshot", "particle"), snaps)},
                      coords={"snapshot_time": ("snapshot", [0.0, pulse, 2e-4])},
                      attrs={"config_json": json.dumps(cfg)})


def test_damped_checks_read_each_run_at_the_end_of_its_own_pulse():
    # half of the Fig. 7c discs move at the end of a 23 us pulse, and most Fig. 5c discs
    # outrun the 10 m/s boundary: read at 23 us, not at a fixed 50 us
    vy6 = np.r_[-np.ones(10), np.zeros(10)]
    vy4 = np.r_[-12 * np.ones(15), -5 * np.ones(5)]
    rows = {r["check"]: r for r in pr.damped_checks([_damped_run(2.3e-5, vy4)] * 3,
                                                    [_damped_run(2.3e-5, vy6)] * 3, n_boot=50,
                                                    pulse_fit=(2.3e-5, 1.1e-6))}
    c7 = rows["Fig. 7c: half of the discs not yet moving at the end of the pulse"]
    assert c7["value"] == pytest.approx(0.5) and c7["passed"]
    # the pulse was fitted to Fig. 7c: not a check that could fail, not a datum of its own
    assert c7["could_fail"] == "no" and not c7["independent"] and "23 us pulse was fitted" in c7["why"]
    c5 = rows["Fig. 5c: most discs faster than the boundary at the end of the pulse"]
    assert c5["value"] == pytest.approx(0.75) and c5["passed"] and c5["independent"]
    with pytest.raises(ValueError, match="different pulses"):
        pr.damped_checks([_damped_run(2.3e-5, vy4)], [_damped_run(5e-5, vy6)], n_boot=50)
