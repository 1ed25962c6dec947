"""Deterministic parallel kernels: 1 and 2 threads give bit-identical histories."""
import numba
import numpy as np
import pytest

from dem import assembly, simulate


def _run(threads, nx=80, ny=60):
    """A hex lattice of > 4096 discs (two reduction blocks), contacts, Rayleigh damping, a pulse."""
    cfg = {"threads": threads, "bonds": {"cutoff_gap": 2.5e-4},
           "damping": {"type": "rayleigh", "mode": "both", "ratio": 0.05, "frequency": 2e4},
           "contacts": {"enabled": True},
           "drive": [{"name": "bottom", "select": {"lowest": nx}, "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, 20.0], "duration": 2e-6}}],
           "gravity": [0.0, -9.81], "time": {"t_end": 6e-6},
           "output": {"interval": 1e-6, "snapshots": [3e-6], "progress": False}}
    model, state = simulate.build(cfg, assembly.hex_lattice(nx, ny, 1e-3, 1e-4))
    model.parallel_min = 0           # use the parallel kernels whenever threads > 1
    ds = simulate.run(model, state)
    return ds, numba.get_num_threads()


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_one_and_two_threads_give_identical_histories():
    one, t1 = _run(1)
    two, t2 = _run(2)
    assert (t1, t2) == (1, 2)
    assert one.attrs["n_particles"] > 4096
    moving = float(np.abs(one.vy).max())
    assert moving > 1.0                       # the pulse is in the sample
    for name in one.data_vars:
        a, b = one[name].values, two[name].values
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name


def test_threads_beyond_numba_pool_is_a_named_error():
    from dem.config import ConfigError
    cfg = {"threads": numba.config.NUMBA_NUM_THREADS + 1, "bonds": {"cutoff_gap": 2.5e-4},
           "drive": [], "time": {"t_end": 1e-7}, "output": {"progress": False}}
    with pytest.raises(ConfigError, match="threads"):
        simulate.simulate(cfg, assembly.hex_lattice(4, 4, 1e-3, 1e-4))
