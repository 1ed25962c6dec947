"""A FEM run with VTU fields can be redone in place with overwrite (the workflow reruns
fem_run when its code changes), and is refused without it."""
import pytest

from continuum.run import run
from common.errors import OutputExistsError

CFG = {"geometry": {"W": 4e-3, "L": 8e-3}, "material": {"rho": 2400.0, "E": 20e9, "nu": 0.2},
       "mesh": {"h": 1e-3}, "drive": {"shape": "square", "velocity": [0.0, -1.0], "duration": 2e-6},
       "time": {"t_end": 5e-6}, "snapshots": {"times": [0.0, 5e-6]}}


def test_rerun_with_fields_overwrites_and_without_refuses(tmp_path):
    out = tmp_path / "fem.nc"
    run(CFG, out=out)
    fields = tmp_path / "fem_fields" / "fem.pvd"
    assert fields.exists()
    first = fields.read_text()
    run(CFG, out=out, overwrite=True)
    assert fields.read_text() == first
    (tmp_path / "fem.nc").unlink()
    with pytest.raises(OutputExistsError):
        run(CFG, out=out)
