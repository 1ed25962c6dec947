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


def test_sweep_rows_default_to_the_headline_estimator_with_modal_beside():
    """sweep_rows / sweep_frame use the sweep schema's default estimator unless told, and keep
    the modal band mean beside the headline."""
    import xarray as xr
    from study import tables
    est = ["line_modes", "modal", "resonance"]
    cut = [2.5e-4, 5e-4]
    speed = np.array([[[1000.0, 1010.0], [1500.0, 1490.0], [1100.0, 1120.0]],    # cutoff x estimator x seed
                      [[1300.0, 1320.0], [1800.0, 1820.0], [1400.0, 1390.0]]])
    shape = (2, 2)
    var = lambda x: (("cutoff_gap", "seed"), np.asarray(x, float), {"units": "1", "long_name": "x"})
    ds = xr.Dataset({"wave_speed": (("cutoff_gap", "estimator", "seed"), speed),
                     "valid": var(np.ones(shape)), "bond_modulus": var(np.full(shape, 1e10)),
                     "density": var(np.full(shape, 2400.0)), "eq3_speed_bond": var(np.full(shape, 2000.0)),
                     "bond_count": var(np.full(shape, 400.0)), "coordination": var(np.full(shape, 3.0)),
                     "mechanical_coordination": var([[3.0, 3.1], [3.6, 3.7]]), "fem_speed": var(np.full(shape, 1.0)),
                     "misfit": var(np.zeros(shape))},
                    coords={"cutoff_gap": ("cutoff_gap", cut, {"config_path": "bonds.cutoff_gap"}),
                            "estimator": est, "seed": [0, 1]})
    rows = tables.sweep_rows(ds)
    head = tables.headline(ds)
    assert rows[0]["estimator"] == head
    j = est.index(head)
    assert rows[0]["c_mean_m_s"] == float(np.mean(speed[0, j]))
    assert head == "line_modes"                   # the sweep schema's default: the headline
    assert rows[0]["c_modal_m_s"] == float(np.mean(speed[0, 1]))
    ds.attrs["headline_estimator"] = "resonance"
    rows = tables.sweep_rows(ds)
    assert rows[1]["estimator"] == "resonance" and rows[1]["c_mean_m_s"] == float(np.mean(speed[1, 2]))
    assert rows[1]["c_modal_m_s"] == float(np.mean(speed[1, 1]))
    md = tables.sweep_markdown(rows, ["cutoff_gap"])
    assert "c modal band mean (m/s)" in md[0] and md[0]["estimator"] == "resonance"
    assert set(tables.sweep_frame(ds)["estimator"]) == {"resonance"}
