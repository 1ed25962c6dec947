"""The dispersion dataset: shape, metadata, and the k -> 0 oracle on the triangular lattice."""
import math

import numpy as np
import pytest

from dem import bloch
from study import dispersion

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
