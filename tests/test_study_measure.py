"""One measure() for DEM and FEM runs: the shared run schema, and the same speed from both
engines on a column whose speed is known exactly (a triangular lattice and its continuum)."""
import math

import numpy as np
import pytest

from continuum.run import run as fem_run
from dem import assembly
from dem.simulate import build, run
from study.measure import measure
from study.runschema import RUN_VARIABLES, check_run, drive_height, sample_length

NX, NY, R, GAP = 4, 30, 1e-3, 1e-4


@pytest.fixture(scope="module")
def twins():
    a = assembly.hex_lattice(NX, NY, R, GAP)
    cfg = {"bonds": {"cutoff_gap": 2e-4}, "contacts": {"enabled": False},
           "drive": [{"select": {"lowest": NX},
                      "history": {"shape": "half_sine", "velocity": [0.0, -1.0], "duration": 1.5e-6}}],
           "time": {"t_end": 4e-4}, "output": {"interval": 1e-7, "progress": False}}
    model, state = build(cfg, a)
    spacing = (2 * R + GAP) * math.sqrt(3) / 2
    length = (NY - 0.5) * spacing           # fixed-free chain of NY - 1 free rows
    kn, ks = model.bonds.kn[0], model.bonds.ks[0]
    c = math.sqrt(3 / 8 * (3 * kn + ks) * (2 * R + GAP) ** 2 / model.mass[0])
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
