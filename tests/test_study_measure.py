"""One measure() for DEM and FEM runs: the shared run schema, and the same speed from both
engines on a column whose speed is known exactly (a triangular lattice and its continuum)."""

import numpy as np
import pytest

from continuum.run import run as fem_run
from dem.simulate import run
from study.tools.measure import measure
from study.tools.runschema import RUN_VARIABLES, check_run, drive_height, sample_length
from tests.helpers import lattice_column

NX, NY, R, GAP = 4, 30, 1e-3, 1e-4


@pytest.fixture(scope="module")
def twins():
    model, state, c, length = lattice_column(NX, NY, GAP, t_end=4e-4)
    dem = run(model, state)
    rho = 2400.0
    y_d = drive_height(dem)
    bands = np.clip(np.column_stack([dem["region_y_lo"].values, dem["region_y_hi"].values]) - y_d,
                    0.0, length)
    fem = fem_run({"geometry": {"W": float(dem.attrs["width"]), "L": length},
                   "material": {"rho": rho, "M": rho * c * c, "nu": 0.25},
                   "boundary": {"lateral": "rollers"}, "mesh": {"h": 5e-4},
                   "drive": {"shape": "half_sine", "velocity": [0.0, -1.0], "duration": 1.5e-6},
                   "time": {"t_end": 4e-4}, "output": {"interval": 1e-7},
                   "regions": {"bands": bands.tolist()}})
    return dem, fem, c, length


def test_both_runs_follow_the_shared_schema(twins):
    dem, fem, _, _ = twins
    for ds in (dem, fem):
        check_run(ds)
    for name in RUN_VARIABLES:
        assert dem[name].dims == fem[name].dims
        assert dem[name].attrs["units"] == fem[name].attrs["units"], name
    assert list(dem["region"].values) == list(fem["region"].values) == list(range(1, 7))
    # the DEM's total strain energy is its bonds' three modes plus the contacts, as the FEM's
    # is the whole 1/2 u.K u; the wave loads both
    parts = sum(dem[f"energy_strain_{m}"] for m in ("tension", "rolling", "shearing", "contact"))
    np.testing.assert_array_equal(dem["energy_strain"].values, parts.values)
    assert float(dem["energy_strain"].max()) > 0 and float(fem["energy_strain"].max()) > 0


def test_schema_check_names_the_missing_variable(twins):
    _, fem, _, _ = twins
    with pytest.raises(ValueError, match="'vy' missing"):
        check_run(fem.drop_vars("vy"))


def test_measure_gives_the_exact_speed_on_both_engines(twins):
    dem, fem, c, length = twins
    est_d, est_f = measure(dem), measure(fem)
    assert set(est_d) == set(est_f)
    # resonance: c = 4 L f, so rescale the DEM's paper-convention length to the chain's
    assert est_d["resonance"].value * length / sample_length(dem) == pytest.approx(c, rel=0.01)
    assert est_f["resonance"].value == pytest.approx(c, rel=0.01)
    for name in ("tof_threshold", "tof_xcorr"):
        assert est_d[name].value == pytest.approx(c, rel=0.03), name
        assert est_f[name].value == pytest.approx(c, rel=0.03), name
