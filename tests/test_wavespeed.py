"""Wave-speed estimators (study/tools/estimators) against the exact fixed-free column solution."""
import functools
import math

import numpy as np
import pytest
from scipy import stats

from common.exact import dalembert_fixed_free
from study.tools import estimators as ws

L = 32e-3            # column length, m (Trent 1989)
DT = 0.1e-6          # sampling step, s
TAU = 10e-6          # pulse duration, s
V0 = -10.0           # pulse velocity, m/s (downward)
T = np.arange(4000) * DT                        # 400 us record
DEM_HEIGHTS = np.array([2.0, 7.6, 13.2, 18.8, 24.4, 30.0]) * 1e-3   # default band centres
HEIGHTS = np.linspace(2e-3, 24e-3, 6)          # clear of the free-surface overlap zone


def square(tau=TAU, a=V0):
    return lambda s: np.where((s >= 0) & (s < tau), a, 0.0)


def half_sine(tau=TAU, a=V0):
    return lambda s: np.where((s >= 0) & (s < tau), a * np.sin(np.pi * np.clip(s, 0, tau) / tau), 0.0)


def free_surface(c, g=None, t=T):
    return dalembert_fixed_free(t, L, c, L, g or square())[:, 0]


def noisy(v, level, seed):
    return v + level * np.max(np.abs(v)) * np.random.default_rng(seed).standard_normal(v.shape)


def assert_recovers(est, c, rel, n_sigma=3.0):
    assert est.ok, est.info
    assert abs(est.value / c - 1) < rel, (est.value, c)
    assert est.uncertainty > 0
    assert abs(est.value - c) <= n_sigma * est.uncertainty, (est.value, c, est.uncertainty)
    assert est.uncertainty < 0.02 * c, "uncertainty too large to be informative"


# ----------------------------------------------------------------------------- exact solution

@pytest.mark.parametrize("c", [1460.0, 1050.0])
def test_dalembert_boundaries_and_first_arrival(c):
    y = np.array([0.0, 0.3 * L, L])
    v = dalembert_fixed_free(T, y, c, L, square())
    g = square()(T)
    # driven end: exactly the prescribed velocity, zero (fixed) after the pulse
    np.testing.assert_array_equal(v[:, 0], g)
    # interior, before the free-end reflection returns: the incident pulse g(t - y/c)
    early = T < (2 * L - y[1]) / c
    np.testing.assert_allclose(v[early, 1], square()(T[early] - y[1] / c))
    # free end, before the fixed-end reflection returns: velocity doubling 2 g(t - L/c)
    early = T < 3 * L / c
    np.testing.assert_allclose(v[early, 2], 2 * square()(T[early] - L / c))
    assert v[:, 2].min() == pytest.approx(2 * V0)


def test_dalembert_free_end_zero_gradient_and_modal_antiperiodicity():
    c = 1460.0
    g = half_sine()
    dy = 1e-7
    v = dalembert_fixed_free(T, [L - dy, L], c, L, g)
    assert np.max(np.abs(v[:, 1] - v[:, 0])) < 1e-6 * np.max(np.abs(v))   # dv/dy = 0: free
    # after the drive stops, all modes are odd multiples of c/(4L): v(t + 2L/c) = -v(t)
    y = np.array([0.1, 0.5, 0.9]) * L
    t = TAU + np.arange(500) * DT
    a = dalembert_fixed_free(t, y, c, L, g)
    b = dalembert_fixed_free(t + 2 * L / c, y, c, L, g)
    np.testing.assert_allclose(b, -a, atol=1e-9)


def test_dalembert_accepts_drive_history():
    from common.history import pulse
    a = dalembert_fixed_free(T, DEM_HEIGHTS, 1460.0, L, pulse((0.0, V0), TAU))
    b = dalembert_fixed_free(T, DEM_HEIGHTS, 1460.0, L, square())
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


# ----------------------------------------------------------------------------- resonance, cycle count

@pytest.mark.parametrize("noise", [0.0, 0.05])
@pytest.mark.parametrize("c", [1460.0, 1050.0])
def test_resonance_recovers_speed(c, noise):
    v = noisy(free_surface(c), noise, seed=1) if noise else free_surface(c)
    est = ws.resonance(T, v, L)
    assert_recovers(est, c, 0.01)
    assert est.method == "resonance"
    assert est.info["f"] == pytest.approx(c / (4 * L), rel=0.01)


@pytest.mark.parametrize("noise", [0.0, 0.05])
@pytest.mark.parametrize("c", [1460.0, 1050.0])
def test_cycle_count_recovers_speed(c, noise):
    v = noisy(free_surface(c), noise, seed=2) if noise else free_surface(c)
    est = ws.cycle_count(T, v, L)
    assert_recovers(est, c, 0.01)
    # every complete lobe of the 400 us record, picked at the centre of the square pulses
    # (sampling puts the jumps on the grid: half a step; noise moves picks by a few steps)
    k = np.arange(est.info["n_cycles"] + 1)
    assert (2 * k[-1] + 1) * L / c + TAU <= T[-1] < (2 * k[-1] + 3) * L / c + TAU
    expected = (2 * k + 1) * L / c + TAU / 2
    np.testing.assert_allclose(est.info["extremum_times"], expected, atol=(5 if noise else 0.51) * DT)
    assert np.all(np.diff(np.sign(est.info["extremum_values"])) != 0)


def test_cycle_count_paper_style_subset():
    c = 1460.0
    v = free_surface(c, half_sine())
    est = ws.cycle_count(T, v, L, n_cycles=3, t_start=30e-6)
    assert est.info["n_cycles"] == 3
    t0, t3 = est.info["extremum_times"][0], est.info["extremum_times"][-1]
    assert t0 == pytest.approx(3 * L / c + TAU / 2, abs=1e-8)          # first extremum skipped
    assert est.value == pytest.approx(2 * L * 3 / (t3 - t0))
    assert_recovers(est, c, 0.001)
    assert ws.cycle_count(T, v, L, pick="peak").value == pytest.approx(c, rel=1e-3)
    one = ws.cycle_count(T, v, L, n_cycles=1)        # no scatter: only the sampling term
    span = one.info["extremum_times"][1] - one.info["extremum_times"][0]
    assert one.uncertainty == pytest.approx(one.value * math.sqrt(2) * DT / span)
    assert_recovers(one, c, 0.001)


def test_cycle_count_ignores_small_wiggles():
    c = 1460.0
    v = free_surface(c)
    wiggle = 0.1 * 2 * abs(V0) * np.sin(2 * np.pi * 400e3 * T)     # 10 %, crosses zero between lobes
    a, b = ws.cycle_count(T, v, L), ws.cycle_count(T, v + wiggle, L)
    assert b.info["n_cycles"] == a.info["n_cycles"] == 8
    assert b.value == pytest.approx(c, rel=0.01)


@pytest.mark.parametrize("phase", [0.0, 0.7, 1.9])
def test_resonance_pure_sinusoid_within_its_uncertainty(phase):
    f0 = 11.7e3
    est = ws.resonance(T, np.sin(2 * np.pi * f0 * T + phase), L)
    assert abs(est.value - 4 * L * f0) <= est.uncertainty
    assert est.uncertainty > 0
    short = ws.resonance(T[:2000], np.sin(2 * np.pi * f0 * T[:2000] + phase), L)
    # the uncertainty reflects the record length (Rayleigh resolution 1/T_record)
    assert 1.5 < short.uncertainty / est.uncertainty < 2.5
    assert abs(short.value - 4 * L * f0) <= short.uncertainty


def test_resonance_refuses_unresolved_fundamental():
    # 60 us holds 0.7 periods: the lowest visible peak is the 3rd harmonic -> refuse
    t = T[:600]
    with pytest.raises(ValueError, match="resonance"):
        ws.resonance(t, free_surface(1460.0, t=t), L)
    with pytest.raises(ValueError, match="too short"):
        ws.resonance(T[:1500], free_surface(1050.0, t=T[:1500]), L)


# ----------------------------------------------------------------------------- time of flight

def test_threshold_arrivals_and_xcorr_lags_are_exact_for_a_half_sine():
    c = 1460.0
    V = dalembert_fixed_free(T, HEIGHTS, c, L, half_sine())
    arr = ws.arrival_times_threshold(T, V, 0.5)
    # |v| = 10 sin(pi s / tau) reaches half its peak at s = tau/6
    np.testing.assert_allclose(arr, HEIGHTS / c + TAU / 6, atol=0.01 * DT)
    lags = ws.arrival_times_xcorr(T, V, reference=0)
    np.testing.assert_allclose(lags, (HEIGHTS - HEIGHTS[0]) / c, atol=0.01 * DT)


@pytest.mark.parametrize("c", [1460.0, 1050.0])
def test_tof_recovers_speed(c):
    V = dalembert_fixed_free(T, HEIGHTS, c, L, half_sine())
    for fn in (ws.tof_threshold, ws.tof_xcorr):
        est = fn(T, V, HEIGHTS)
        assert est.method == fn.__name__
        assert_recovers(est, c, 0.03)
        assert est.info["regions_used"] == list(range(6))


def test_tof_xcorr_with_noise():
    c = 1460.0
    V = noisy(dalembert_fixed_free(T, HEIGHTS, c, L, half_sine()), 0.05, seed=3)
    assert_recovers(ws.tof_xcorr(T, V, HEIGHTS), c, 0.03)


def test_time_of_flight_matches_linear_regression():
    y = np.linspace(0, 30e-3, 6)
    scatter = np.array([0.3, -0.2, 0.1, -0.4, 0.25, 0.0]) * 1e-7
    arr = 1e-6 + y / 1500.0 + scatter
    est = ws.time_of_flight(y, arr)
    ref = stats.linregress(y, arr)
    assert est.value == pytest.approx(1 / ref.slope)
    assert est.uncertainty == pytest.approx(ref.stderr / ref.slope ** 2)
    exact = ws.time_of_flight(y, 1e-6 + y / 1500.0, time_resolution=DT)
    assert exact.value == pytest.approx(1500.0)
    assert exact.uncertainty == pytest.approx(1500.0 ** 2 * DT / math.sqrt(12 * np.sum((y - y.mean()) ** 2)))
    with pytest.raises(ValueError, match="3 distinct heights"):
        ws.time_of_flight(y[:2], arr[:2])
    with pytest.raises(ValueError, match="do not increase"):
        ws.time_of_flight(y, arr[::-1])


# ----------------------------------------------------------------------------- all + failures

@pytest.mark.parametrize("c", [1460.0, 1050.0])
def test_all_estimates_dem_layout(c):
    V = dalembert_fixed_free(T, DEM_HEIGHTS, c, L, half_sine())
    V[:, -1] = dalembert_fixed_free(T, L, c, L, half_sine())[:, 0]   # top band at the free surface
    # the 400 us record holds 3-5 periods: far too short for the line estimator (it needs 20,
    # tests/test_line_record.py), which refuses it
    out = ws.all_estimates(T, V, DEM_HEIGHTS, L)
    assert tuple(out) == ws.RECORD_ESTIMATORS
    assert not out["line"].ok and "record too short" in out["line"].info["error"]
    for name, est in out.items():
        assert est.method == name
        if name == "line":
            continue
        assert_recovers(est, c, 0.03 if name.startswith("tof") else 0.01)
    assert out["tof_threshold"].info["regions_used"] == [0, 1, 2, 3, 4]


def test_flat_and_short_signals_raise_clearly():
    flat = np.zeros_like(T)
    for fn in (ws.resonance, ws.cycle_count):
        with pytest.raises(ValueError, match="flat"):
            fn(T, flat, L)
    with pytest.raises(ValueError, match="flat"):
        ws.tof_threshold(T, np.zeros((T.size, 6)), HEIGHTS)
    with pytest.raises(ValueError, match="too short"):
        ws.resonance(T[:5], np.arange(5.0), L)
    with pytest.raises(ValueError, match="too few alternating extrema"):
        ws.cycle_count(T[:600], free_surface(1460.0, t=T[:600]), L)      # one lobe only
    with pytest.raises(ValueError, match="non-finite"):
        ws.cycle_count(T, np.full_like(T, np.nan), L)
    out = ws.all_estimates(T, np.zeros((T.size, 6)), HEIGHTS, L)
    assert set(out) == set(ws.RECORD_ESTIMATORS)
    for name, est in out.items():
        assert math.isnan(est.value) and math.isnan(est.uncertainty)
        assert est.method == name and "flat" in est.info["error"]


def test_safe_wraps_value_errors_only():
    est = ws.safe(functools.partial(ws.resonance, length=L), T, np.zeros_like(T))
    assert est.method == "resonance" and not est.ok and "flat" in est.info["error"]
    with pytest.raises(TypeError):
        ws.safe(ws.resonance, T)


def test_region_selection_and_bad_indices():
    c = 1460.0
    V = dalembert_fixed_free(T, HEIGHTS, c, L, half_sine())
    est = ws.tof_xcorr(T, V, HEIGHTS, use=[1, 2, 4])
    assert est.info["regions_used"] == [1, 2, 4] and est.value == pytest.approx(c, rel=1e-3)
    with pytest.raises(ValueError, match="out of range"):
        ws.tof_threshold(T, V, HEIGHTS, use=[0, 1, 9])
    out = ws.all_estimates(T, V, HEIGHTS, L, free_surface_index=9)
    assert "free_surface_index" in out["resonance"].info["error"]
