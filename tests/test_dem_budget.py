"""The step-count and memory budget (dem.config.budget) protects the Python API too."""
import pytest

from dem import assembly, simulate
from dem.config import ConfigError

BASE = {"bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 6}}],
        "output": {"progress": False}}


@pytest.mark.parametrize("time, interval, words", [
    (1.0, 1e-12, ["output.interval", "GB", "output.stream"]),     # 1e12 samples in memory
    (1.0e3, 1e-3, ["time.t_end", "steps"]),                        # ~1e10 steps
])
def test_simulate_refuses_an_absurd_run_before_stepping(time, interval, words):
    model, state = simulate.build({**BASE, "time": {"t_end": time}, "output": {"interval": interval,
                                                                              "progress": False}},
                                  assembly.hex_lattice(6, 8, 1e-3, 1e-4))
    with pytest.raises(ConfigError) as err:
        simulate.run(model, state)
    for w in words:
        assert w in str(err.value)
    assert state.step == 0
