"""The record-based dominant line (study.tools.estimators.dominant_line, name ``line``).

Oracles: the exact d'Alembert record of a fixed-free column (lines at odd multiples of
c / 4L with known amplitudes), and, on contact-free paper columns, the lines that
study.tools.modal.line_speed computes from the modes without any time integration.
"""
import math

import numpy as np
import pytest

from common import history
from common.config import merge
from common.exact import dalembert_fixed_free
from dem import system as _sys
from dem.simulate import build, run
from study.tools import estimators, modal
from study.paper.cases import case_config
from study.tools.estimators import dominant_line
from study.paper.facts import figure_config

C, L = 1437.0, 0.0316


def _exact(shape, t_end=3e-3, dt=2e-7, tau=5e-5):
    h = history.pulse((0.0, -10.0), tau, shape)
    t = np.arange(0.0, t_end, dt)
    return t, dalembert_fixed_free(t, np.array([L]), C, L, h)[:, 0], h


def test_exact_record_smooth_pulse_within_the_stated_bound():
    t, v, h = _exact("half_sine")
    e = dominant_line(t, v, L, t_start=L / C + 5e-5)   # a stationary record: after the first transit
    f = C / (4 * L)
    assert abs(e.info["f"] - f) <= e.info["u_f"]
    assert e.info["u_f"] < 1e-5 * e.info["resolution"]
    # 1-D fixed-free line amplitude: 4 / ((2n - 1) pi) |P(w_n)|, P the drive's acceleration spectrum
    a = 4 / math.pi * abs(modal.drive_spectrum(h.t, h.values[:, 1], [2 * math.pi * f])[0])
    assert e.info["amplitude"] == pytest.approx(a, rel=1e-3)
    assert e.info["runner_up_frequency"] == pytest.approx(3 * f, rel=1e-6)
    assert e.info["width_ratio"] == pytest.approx(1.0, abs=0.01)       # one line, not merged ones


def test_exact_record_square_pulse_within_resolution():
    # the sampled jumps alias lines of the square wave back into the spectrum, some closer to f
    # than the main lobe: those are not in the bound, but they move f by far less than 1/T
    t, v, _ = _exact("square")
    e = dominant_line(t, v, L)
    f = C / (4 * L)
    assert abs(e.info["f"] - f) < 1e-3 * e.info["resolution"]
    assert e.value == pytest.approx(4 * L * f, rel=1e-5)
    assert e.info["n_periods"] >= estimators.MIN_PERIODS


def test_short_record_is_refused_with_the_needed_length():
    t, v, _ = _exact("square", t_end=1e-3)
    with pytest.raises(ValueError, match=r"record too short.*need >= 20 periods.*record of >= 0.00175"):
        dominant_line(t, v, L)
    e = dominant_line(t, v, L, min_periods=8)           # explicit: the resolution is stated
    assert e.info["resolution"] == pytest.approx(1 / 1e-3, rel=1e-3)


def test_bad_settings_are_named():
    t, v, _ = _exact("square", t_end=2e-3)
    with pytest.raises(ValueError, match="window = 'nosuch'"):
        dominant_line(t, v, L, window="nosuch")
    with pytest.raises(ValueError, match="empty frequency band"):
        dominant_line(t, v, L, f_min=1e7)
    with pytest.raises(ValueError, match="length"):
        dominant_line(t, v, -1.0)
    with pytest.raises(ValueError, match="flat"):
        dominant_line(t, np.zeros_like(t), L)


def test_line_is_registered_and_measured():
    assert "line" in estimators.ESTIMATORS
    t, v, _ = _exact("square")
    out = estimators.all_estimates(t, np.column_stack([v, v, v]), [0.01, 0.02, 0.03], L)
    assert out["line"].value == pytest.approx(C, rel=1e-5)


# --- simulated paper columns, contacts off: the record shows the line the modes predict ----

@pytest.fixture(scope="module")
def paper_records():
    out = {}
    for fig, seed, vel in ((8, 0, 10.0), (8, 0, 1.0)):   # Fig. 11 seed 1: test_estimator_robustness
        raw = merge(figure_config(fig), {
            "contacts": {"enabled": False}, "output": {"snapshots": []},
            # 50 us = 400 whole steps: the engine's pulse then lasts exactly the modes' pulse
            "time": {"t_end": 4e-3, "dt": 1.25e-7},
            "drive": [{"name": "bottom", "select": {"lowest": 20}, "components": ["vx", "vy", "omega"],
                       "history": {"shape": "square", "velocity": [0.0, -vel], "duration": 5e-5}}]})
        cfg = case_config(raw, 0.45, 10000.0, seed)
        cfg["output"]["progress"] = False
        model, state = build(cfg)
        length = _sys.span(state.pos[:, 1], model.radius)
        m = modal.line_speed(model, state)
        ds = run(model, state)
        t = ds["time"].values
        synth = dominant_line(t, modal.line_record(model, t), length)   # the modes' own record
        out[(fig, seed, vel)] = (m, dominant_line(t, ds["vy"].values[:, -1], length), synth)
    return out


def test_record_line_is_the_mode_line(paper_records):
    for key, (m, e, _) in paper_records.items():
        # the same line: equal within a small fraction of the record's resolution 1/T
        assert abs(e.info["f"] - m["frequency"]) < 0.05 * e.info["resolution"], key
        assert abs(e.info["runner_up_frequency"] - m["runner_up_frequency"]) < e.info["resolution"], key


def test_mode_line_amplitude_is_the_record_amplitude_in_the_linear_regime(paper_records):
    # read by the same estimator on the same time grid, the modes' record and the engine's agree
    # (measured at 1 m/s, 4 ms: the engine's dominant line is 0.9 % stronger; reported in
    # docs/wavespeed.md, not explained yet -- it does not move the line's frequency)
    m, e, synth = paper_records[(8, 0, 1.0)]
    assert synth.info["amplitude"] == pytest.approx(m["amplitude"], rel=2e-3)
    assert e.info["amplitude"] == pytest.approx(synth.info["amplitude"], rel=0.015)
    assert e.info["f"] == pytest.approx(synth.info["f"], abs=0.01 * e.info["resolution"])
    # at the paper's 10 m/s the bonds' large-rotation kinematics changes line amplitudes by a
    # few per cent (frequencies stay): measured, not asserted away
    m10, e10, s10 = paper_records[(8, 0, 10.0)]
    assert abs(e10.info["amplitude"] / s10.info["amplitude"] - 1) < 0.05


def test_run_case_and_speed_dataset_carry_the_line():
    from study.paper.cases import run_case
    from study.tools.measure import speed_dataset
    raw = merge(figure_config(8), {"contacts": {"enabled": False}, "time": {"t_end": 2e-5},
                                   "output": {"snapshots": []}})
    cfg = case_config(raw, 0.45, 10000.0, 0)
    cfg["output"]["progress"] = False
    ds = run_case(cfg)
    m = modal.line_speed(*build(cfg))
    for var in ("line_speed", "line_speed_uncertainty", "line_frequency", "line_runner_up_ratio"):
        assert {"units", "long_name"} <= set(ds[var].attrs), var
    assert float(ds["line_speed"]) == pytest.approx(m["speed"], rel=1e-12)
    assert float(ds["line_runner_up_ratio"]) == pytest.approx(m["runner_up_ratio"], rel=1e-12)
    sp = speed_dataset(ds)
    assert float(sp["wave_speed"].sel(estimator="line_modes")) == pytest.approx(m["speed"], rel=1e-12)
    # the 20 us record is far too short for the record-based line: NaN with the reason
    assert np.isnan(float(sp["wave_speed"].sel(estimator="line")))
    assert "line: dominant_line: record too short" in sp.attrs["estimator_errors"]
