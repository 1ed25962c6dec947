"""The dispersion dataset: shape, metadata, and the k -> 0 oracle on the triangular lattice."""
import math

import numpy as np
import pytest

from dem import bloch
from study.paper import dispersion

R, GAP = 1e-3, 1e-4


def test_dispersion_dataset_on_the_lattice_meets_both_oracles():
    cell = bloch.lattice_cell(6, 6, R, GAP)
    info = {"seam_crossings": 12, "median_crossings": 12.0}
    cfg = {"material": {"density": 2400.0}, "assembly": {"random": {"length": 32e-3, "radius": R}},
           "bonds": {"cutoff_gap": 1.5 * GAP, "alpha": 0.9, "intact_fraction": 0.95,
                     "modulus": 2e10, "poisson": 0.18}}
    k = dispersion.wavenumbers(n=4)
    ds = dispersion.dispersion_dataset({8: cfg}, [0], k=k, cells={0: (cell, info)}, log=lambda m: None)
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    assert ds.omega.dims == ("figure", "seed", "direction", "branch", "k")
    np.testing.assert_allclose(ds.speed_k0, ds.speed_christoffel, rtol=1e-6)
    # the lattice is isotropic: P and S speeds the same along x and y
    np.testing.assert_allclose(ds.speed_k0.sel(direction="x"), ds.speed_k0.sel(direction="y"), rtol=1e-6)
    # long waves travel at the k -> 0 speed, shorter ones slower (the lattice softens)
    c = ds.phase_velocity.sel(figure=8, seed=0, direction="y", branch="P").values
    assert c[0] == pytest.approx(float(ds.speed_k0.sel(figure=8, seed=0, direction="y", branch="P")),
                                 rel=1e-4)
    assert np.all(np.diff(c) <= 1e-9 * c[0])
    assert ds.plane_wave_weight.min() > 0.99        # one pure mode per k on a Bravais lattice
    assert ds.attrs["fundamental_k"] == pytest.approx(2 * math.pi / (4 * 32e-3))


@pytest.fixture(scope="module")
def deposit_parts():
    """Two seeds of a small deposit cell (24 x 16 mm), Fig. 11-like bonds, as per-seed datasets
    (what the workflow's dispersion_seed jobs write)."""
    cfg = {"material": {"density": 8000.0}, "assembly": {"random": {"length": 32e-3, "radius": R}},
           "bonds": {"cutoff_gap": R / 2, "alpha": 0.43, "intact_fraction": 0.95,
                     "modulus": 1e10, "poisson": 0.18}}
    k = dispersion.wavenumbers(n=2)
    parts = []
    for seed in (3, 4):
        cells = {seed: bloch.deposit_cell(height=16e-3, width=24e-3, seed=seed)}
        parts.append(dispersion.dispersion_dataset({11: cfg}, [seed], k=k, cells=cells, log=lambda m: None))
    return parts


def test_the_k0_oracle_is_recorded_in_the_output_and_holds_on_deposit_cells(deposit_parts):
    ds = dispersion.combine(deposit_parts)
    assert list(ds.seed.values) == [3, 4]
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    rel = ds.oracle_rel_error.values
    np.testing.assert_allclose(rel, ds.speed_k0.values / ds.speed_christoffel.values - 1, rtol=1e-12)
    assert np.isfinite(rel).all()
    assert np.abs(rel).max() <= dispersion.ORACLE_TOL
    assert float(ds.oracle_max_abs_rel_error.sel(figure=11)) == pytest.approx(np.abs(rel).max())
    assert int(ds.oracle_pass.sel(figure=11)) == 1
    # the combined per-seed files hold exactly the per-seed numbers
    for p in deposit_parts:
        s = int(p.seed.values[0])
        np.testing.assert_array_equal(ds.omega.sel(seed=s).values, p.omega.sel(seed=s).values)


def test_a_failed_oracle_is_flagged_not_hidden(deposit_parts):
    bad = [p.copy(deep=True) for p in deposit_parts]
    bad[1]["oracle_rel_error"][...] = 2 * dispersion.ORACLE_TOL     # as if speed_k0 were 1 % off
    ds = dispersion.combine(bad)
    assert int(ds.oracle_pass.sel(figure=11)) == 0
    assert float(ds.oracle_max_abs_rel_error.sel(figure=11)) == pytest.approx(2 * dispersion.ORACLE_TOL)


def test_dispersion_figure_has_both_branches_and_the_fundamental(deposit_parts):
    from study.pipeline.figures import dispersion as draw
    ds = dispersion.combine(deposit_parts)
    fig = draw(ds, 11)
    ax = fig.axes[0]
    labels = [l.get_label() for l in fig.axes[3].get_lines()]
    assert any("column fundamental" in s for s in labels)
    assert any(s.startswith("P: continuum") for s in labels) and any(s.startswith("S: continuum") for s in labels)
    # the fundamental is drawn at 2 pi / 4L
    vlines = [l for l in ax.get_lines() if l.get_label().startswith("column fundamental")]
    assert vlines[0].get_xdata()[0] == pytest.approx(2 * math.pi / (4 * 32e-3))


def test_wavenumbers_hold_the_fundamental_once():
    k = dispersion.wavenumbers(32e-3, 6)
    k0 = dispersion.fundamental_k(32e-3)
    assert np.count_nonzero(np.isclose(k, k0, rtol=1e-6)) == 1
    assert np.count_nonzero(np.isclose(k, 3 * k0, rtol=1e-6)) == 1
    assert np.all(np.diff(k) > 0)


def test_cell_file_round_trip():
    cell = bloch.lattice_cell(4, 4, R, GAP)
    info = {"seam_crossings": 8, "median_crossings": 8.0}
    back, info2 = dispersion.cell_from_dataset(dispersion.cell_dataset(cell, info, 0, {"seed": 0}))
    np.testing.assert_array_equal(back.pos, cell.pos)
    np.testing.assert_array_equal(back.radius, cell.radius)
    assert back.size == cell.size and info2 == info
