"""Sweep figures follow the sweep's own dimensions: every swept parameter is named on every
figure (axes, legend, panel or figure titles), one colour per level in every panel, intervals
as error bars only, the estimator and the runs not drawn named; tested on synthetic sweeps
(tests/sweep_fixtures.py) over parameters the shipped sweeps do not vary."""
import logging
import math
import warnings

import numpy as np
import pytest
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.text import Text

from study.pipeline import figures
from sweep_fixtures import microstructure, poisson_alpha, sweep_dataset


def _texts(fig) -> str:
    """Every text of a figure except tick labels: titles, axis labels, legends, notes."""
    ticks = {id(t) for ax in fig.axes for t in ax.get_xticklabels() + ax.get_yticklabels()}
    return "\n".join(t.get_text() for t in fig.findobj(Text) if id(t) not in ticks)


def _legend(fig):
    return [t.get_text() for lg in fig.legends for t in lg.get_texts()]


def _draw_all(ds, caplog):
    """Every sweep figure of ``ds``; fails on a Matplotlib warning (e.g. 'No artists with labels')."""
    v = figures.view(ds)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with caplog.at_level(logging.WARNING, logger="matplotlib"):
            figs = {k: f(v) for k, f in figures.FIGURES.items()}
            for fig in figs.values():
                fig.canvas.draw()            # the layout runs here: legends, constrained layout
    assert not [r for r in caplog.records if r.name.startswith("matplotlib")], caplog.text
    return v, figs


@pytest.mark.parametrize("make", [poisson_alpha, lambda: sweep_dataset(
    {"poisson": ("bonds.poisson", [0.1, 0.3], "1"), "alpha": ("bonds.alpha", [0.5, 0.9], "1"),
     "ratio": ("damping.ratio", [0.0, 0.05, 0.1], "1"), "thickness": ("output.regions.thickness", [1e-3], "m")})],
    ids=["poisson_x_alpha", "poisson_x_alpha_x_damping_x_fixed"])
def test_every_swept_dimension_is_named_on_every_figure(make, caplog):
    ds = make()
    v, figs = _draw_all(ds, caplog)
    assert v.x.path == "bonds.poisson" and not v.x_is_zmech and v.colour.path == "bonds.alpha"
    for name, fig in figs.items():
        text = _texts(fig)
        for d in ds.coords:
            path = ds[d].attrs.get("config_path")
            if path:
                assert path in text, (name, path)
        # x: the swept parameter on the axis; colour: one legend entry per level
        assert any("bonds.poisson" in ax.get_xlabel() for ax in fig.axes), name
        legend = _legend(fig)
        assert "bonds.alpha 0.5" in legend and "bonds.alpha 0.9" in legend, (name, legend)
        if "ratio" in ds.coords:      # the third dimension: one panel (row) per level
            titles = [ax.get_title() for ax in fig.axes]
            for lev in (0, 0.05, 0.1):
                assert any(f"damping.ratio {lev:g}" in t for t in titles), (name, titles)
            assert "output.regions.thickness 0.001 m" in text     # swept with one value: named as fixed


def test_one_colour_per_level_in_every_panel_and_bars_not_bands(caplog):
    _, figs = _draw_all(microstructure(), caplog)
    fig = figs["speed_vs_coordination"]
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == ["E 10 GPa", "E 20 GPa"]         # E: the panels
    leg = {t.get_text(): to_rgba(h.get_color()) for lg in fig.legends
           for t, h in zip(lg.get_texts(), lg.legend_handles) if t.get_text().startswith("intact")}
    assert set(leg) == {"intact fraction 0.8", "intact fraction 1"} and len(set(leg.values())) == 2
    for ax in axes:
        drawn = {to_rgba(b.lines[0].get_color()) for b in ax.containers}
        assert drawn == set(leg.values())          # the same two colours in both panels
        assert len(ax.containers) == 2             # one error-bar series per intact fraction
        for name, f in figs.items():
            for a in f.axes:
                assert not [c for c in a.collections if isinstance(c, PolyCollection)], name   # no bands
        assert ax.get_legend() is None             # the legend sits outside the data


def test_figures_name_the_estimator_the_statistic_and_the_runs_not_drawn(caplog):
    ds = microstructure()
    _, figs = _draw_all(ds, caplog)
    for name, fig in figs.items():
        text = _texts(fig)
        assert "line_modes" in text and "geometric mean" in text and "95 %" in text, name
        assert "not drawn, network not rigid (fallen apart): cut-off 0.125 mm: 12 of 12 runs" in text, name
        assert "mechanical coordination z_mech" in text, name
    assert "z_mech" in figs["modulus_vs_coordination"]._suptitle.get_text()


def test_collapse_says_it_is_exact_and_draws_the_modulus_levels_once(caplog):
    _, figs = _draw_all(microstructure(), caplog)
    fig = figs["collapse"]
    text = _texts(fig)
    assert "collapse exactly" in text and "linear in E" in text and "E [bonds.modulus] = 10, 20 GPa" in text
    assert len([ax for ax in fig.axes if ax.get_visible()]) == 1       # not one panel per E
    fig = figs["modulus_vs_coordination"]               # C22 / E: the same at every E, drawn once
    assert "collapse exactly" in _texts(fig) and len([ax for ax in fig.axes if ax.get_visible()]) == 1
    assert len(figs["speed_vs_coordination"].axes) == 2   # the speed itself: one panel per E


def test_an_E_dependence_is_not_merged_away(caplog):
    ds = microstructure()
    ds["wave_speed"].values[:, :, 1] *= 1.05             # E 20 GPa: not linear in E any more
    _, figs = _draw_all(ds, caplog)
    text = _texts(figs["collapse"])
    assert "collapse exactly" not in text and "differs by up to 4.9 % between the E levels" in text
    assert len([ax for ax in figs["collapse"].axes if ax.get_visible()]) == 2


def test_dem_fem_figure_shows_the_misfit_and_keeps_the_continuum_speeds_apart(caplog):
    ds = microstructure()
    _, figs = _draw_all(ds, caplog)
    fig = figs["dem_fem_eq3"]
    ok = ds["misfit"].values[ds["valid"].values == 1]
    med = float(np.median(ok))
    assert f"median misfit {med:.2f} over {ok.size} valid runs" in _texts(fig)
    titles = [ax.get_title() for ax in fig.axes]
    for q in ("FEM twin / DEM", "Eq. 3 fitted / DEM", "quasi-static / DEM", "DEM-FEM misfit"):
        assert sum(t.startswith(q) for t in titles) == 2, (q, titles)          # one per E panel row
    for ax in fig.axes:
        for b in ax.containers:                    # seed intervals drawn as error bars
            assert b.has_yerr


def test_fewer_than_three_seeds_is_a_hollow_marker_without_a_bar(caplog):
    _, figs = _draw_all(microstructure(seeds=(0, 1)), caplog)
    ax = figs["speed_vs_coordination"].axes[0]
    assert not ax.containers                       # no interval from two seeds
    hollow = [l for l in ax.lines if l.get_marker() not in ("None", "", None) and l.get_markerfacecolor() == "white"]
    assert len(hollow) == 2
    lo, hi = ax.get_ylim()
    assert lo >= 0 and math.isfinite(hi)


def test_a_sweep_of_one_parameter_has_no_empty_legend(caplog):
    ds = sweep_dataset({"poisson": ("bonds.poisson", [0.1, 0.2], "1")})
    v, figs = _draw_all(ds, caplog)
    assert v.colour is None
    for fig in figs.values():
        assert "bonds.poisson" in fig.axes[0].get_xlabel()


def test_a_swept_text_value_is_named_along_x_and_in_the_table(caplog, tmp_path):
    from study.pipeline import sweep_table
    ds = sweep_dataset({"type": ("damping.type", ["none", "rayleigh"], "1"),
                        "poisson": ("bonds.poisson", [0.1, 0.3], "1")},
                       speed=lambda p, s: 1000.0 + 50.0 * (p["type"] == "rayleigh") + 200 * p["poisson"] + 5 * s)
    v, figs = _draw_all(ds, caplog)
    assert v.x.cats == ["none", "rayleigh"]
    ticks = [t.get_text() for t in figs["speed_vs_coordination"].axes[0].get_xticklabels()]
    assert ticks == ["none", "rayleigh"]
    assert "bonds.poisson 0.3" in _legend(figs["speed_vs_coordination"])
    sweep_table.write_sweep_table(ds, tmp_path / "t.csv", tmp_path / "t.md")
    assert "| rayleigh |" in (tmp_path / "t.md").read_text()
