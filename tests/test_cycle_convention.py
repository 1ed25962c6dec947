"""The cycle-convention study's readings of a record, and its decision rule."""
import numpy as np
import pytest
import xarray as xr

from study.paper import cycle_convention as cc


def _record(t, v):
    return xr.Dataset({"vy": (("time", "region"), np.column_stack([0 * v, v]))},
                      coords={"time": t, "region": [1, 6]})


def test_first_extremum_is_the_first_peak_not_the_largest():
    t = np.linspace(0, 200e-6, 2001)
    # a front at 22 us peaking at 26 us, then a larger peak later
    v = np.where(t > 22e-6, np.sin(np.pi * (t - 22e-6) / 8e-6), 0.0)
    v = np.where(t > 30e-6, 2 * np.sin(np.pi * (t - 30e-6) / 40e-6), v)
    assert cc.first_extremum(_record(t, v)) == pytest.approx(26e-6, abs=1e-7)
    # the sign does not matter (the top moves down first)
    assert cc.first_extremum(_record(t, -v)) == pytest.approx(26e-6, abs=1e-7)


def _rows(reading, times_us, share5, rho):
    return [{"reading": reading, "seed": k, "alpha": 0.41, "density_kg_m3": rho, "speed_4Lf_m_s": 1460.0,
             "pulse_s": 50e-6, "fig5c_faster_share": share5, "fig8_first_extremum_s": t * 1e-6}
            for k, t in enumerate(times_us)]


def test_the_decision_needs_the_time_and_the_reflection():
    rows = _rows("2L/c", [25.0, 27.0, 26.4], 0.7, 17500.0) + _rows("4L/c", [13.0, 14.0, 13.5], 0.9, 4380.0)
    s = {r["reading"]: r for r in cc.summary(rows)}
    assert s["2L/c"]["fits"] and not s["4L/c"]["fits"]
    assert s["4L/c"]["fig8_vs_paper_26us"] == pytest.approx(13.5 / 26 - 1)
    assert cc.verdict(cc.summary(rows)).startswith("The 2L/c reading fits")
    # the right time without the reflection of Fig. 5c is no fit
    rows = _rows("2L/c", [26.0], 0.3, 1.0) + _rows("4L/c", [13.0], 0.9, 1.0)
    assert cc.verdict(cc.summary(rows)).startswith("Neither reading fits")
    rows = _rows("2L/c", [26.0], 0.6, 1.0) + _rows("4L/c", [27.0], 0.9, 1.0)
    assert cc.verdict(cc.summary(rows)).startswith("Both readings fit")
