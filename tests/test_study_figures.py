"""Sweep figures: every series is told apart, the intervals are visible, the y-range fits the data."""
import math

import numpy as np
from matplotlib.colors import to_rgba

from study import figures


def _rows():
    rows = []
    for E in (1e10, 2e10):
        for frac in (1.0, 0.8):
            for z, c in ((3.1, 1200.0), (3.6, 1500.0), (4.2, 1700.0)):
                c = c * math.sqrt(E / 1e10) * frac
                rows.append({"modulus": E, "intact_fraction": frac, "mechanical_coordination": z,
                             "c_mean_m_s": c, "c_ci_low_m_s": c - 80.0, "c_ci_high_m_s": c + 80.0})
    # a two-seed point: Student's t gives an interval far below zero
    rows[0].update(c_ci_low_m_s=-3000.0, c_ci_high_m_s=4000.0)
    rows.append({"modulus": 1e10, "intact_fraction": 0.6, "mechanical_coordination": 3.5,
                 "c_mean_m_s": math.nan, "c_ci_low_m_s": math.nan, "c_ci_high_m_s": math.nan})
    return rows


def test_speed_vs_coordination_series_have_distinct_colours_and_a_legend():
    fig = figures.speed_vs_coordination(_rows())
    ax = fig.axes[0]
    bars = ax.containers                          # one ErrorbarContainer per series
    assert len(bars) == 4                         # 2 E x 2 intact fractions with data
    lines = [b.lines[0] for b in bars]
    colours = {to_rgba(l.get_color()) for l in lines}
    assert len(colours) == 4
    assert len({l.get_marker() for l in lines}) == 2          # one marker per E
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "E 10 GPa, intact 1" in texts and "E 20 GPa, intact 0.8" in texts
    # the intervals are drawn as error bars (caps), not only as a faint band
    for b in bars:
        caps, segments = b.lines[1], b.lines[2]
        assert len(caps) == 2 and segments[0].get_linewidth()[0] > 0.5
        assert to_rgba(segments[0].get_color()[0]) == to_rgba(b.lines[0].get_color())


def test_speed_vs_coordination_y_range_brackets_the_data_tightly():
    rows = _rows()
    fig = figures.speed_vs_coordination(rows)
    lo, hi = fig.axes[0].get_ylim()
    ok = [r for r in rows if math.isfinite(r["c_mean_m_s"])]
    data_lo = min(max(0.0, r["c_ci_low_m_s"]) for r in ok)
    data_hi = max(r["c_ci_high_m_s"] for r in ok)
    assert lo >= 0.0                              # the negative Student-t bound is clipped
    assert lo <= data_lo and hi >= data_hi
    assert (hi - lo) <= 1.12 * (data_hi - data_lo)
    assert np.isfinite([lo, hi]).all()
