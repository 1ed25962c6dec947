"""The output schedule: a run lasts until time.t_end whatever the output interval."""
import numpy as np
import pytest

from dem import simulate
from helpers import asm, free_config


@pytest.mark.parametrize("interval", [7e-6, 1e-6, 3e-6])
def test_run_reaches_t_end_when_the_interval_does_not_divide_it(interval):
    """A free disc at constant velocity: its final position is x0 + v t with t >= t_end."""
    dt, t_end, v = 1e-8, 1e-5, 3.0
    cfg = free_config([], t_end=t_end, dt=dt, output={"interval": interval, "progress": False})
    ds = simulate.simulate(cfg, asm([[0.0, 0.0]], vel=[[v, 0.0]]))
    n = ds.attrs["n_steps"]
    assert n * dt >= t_end * (1 - 1e-12)
    assert float(ds.final_x[0]) == pytest.approx(v * n * dt, rel=1e-12)
    assert float(ds.time[-1]) <= t_end * (1 + 1e-12)
