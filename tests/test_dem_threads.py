"""`python -m dem run --threads N`: validated, recorded, and without effect on the numbers."""
import subprocess
import sys

import numba
import numpy as np
import pytest
import yaml

from common import io as dio

# > 4096 discs (dem.simulate.Model.parallel_min), so two threads run the parallel kernels
NX, NY = 70, 60
CASE = {"assembly": {"source": "hex", "hex": {"nx": NX, "ny": NY, "radius": 1.0e-3, "gap": 1.0e-4}},
        "bonds": {"cutoff_gap": 2.5e-4},
        "damping": {"type": "rayleigh", "mode": "both", "ratio": 0.05, "frequency": 2e4},
        "contacts": {"enabled": True},
        "drive": [{"select": {"lowest": NX}, "components": ["vx", "vy", "omega"],
                   "history": {"shape": "square", "velocity": [3.0, 20.0], "duration": 2e-6}}],
        "time": {"t_end": 4e-6}, "output": {"interval": 5e-7, "snapshots": [2e-6]}}


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "dem", *args], capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    p = tmp_path_factory.mktemp("threads") / "case.yaml"
    p.write_text(yaml.safe_dump(CASE))
    return p


@pytest.mark.parametrize("bad", ["0", "-2", "two", "1.5", str(numba.config.NUMBA_NUM_THREADS + 1)])
def test_bad_thread_counts_are_refused_before_the_run(case, tmp_path, bad):
    out = tmp_path / "run.nc"
    r = _cli("run", str(case), "-o", str(out), "-q", "--threads", bad)
    assert r.returncode == 2, r.stderr
    assert "threads" in r.stderr and bad.lstrip("-") in r.stderr
    assert not out.exists() and not list(tmp_path.iterdir())


def test_bad_thread_count_names_the_allowed_range():
    from dem.config import ConfigError, check_threads
    top = numba.config.NUMBA_NUM_THREADS
    with pytest.raises(ConfigError, match=rf"threads = {top + 1}: must be an integer in \[1, {top}\]"):
        check_threads(top + 1)
    assert check_threads(None) is None and check_threads(1) == 1


@pytest.mark.roundoff
@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_one_and_two_threads_write_identical_outputs(case, tmp_path):
    """Every number of the two files is the same: a statement about one build on one machine
    (both sides run code compiled by the same numba for the same CPU; CI checks it
    under the host and the generic target, pytest -m roundoff)."""
    runs = {}
    for k in (1, 2):
        out = tmp_path / f"t{k}.nc"
        r = _cli("run", str(case), "-o", str(out), "-q", "--threads", str(k))
        assert r.returncode == 0, r.stderr
        runs[k] = dio.read_netcdf(out)
    one, two = runs[1], runs[2]
    # provenance: the count used, whether the parallel kernels ran, the config field
    assert (one.attrs["threads"], one.attrs["parallel_kernels"]) == (1, 0)
    assert (two.attrs["threads"], two.attrs["parallel_kernels"]) == (2, 1)
    assert (one.attrs["param.threads"], two.attrs["param.threads"]) == (1, 2)
    assert float(np.abs(one.vy).max()) > 1.0          # the pulse is in the sample
    assert set(one.data_vars) == set(two.data_vars)
    for name in list(one.data_vars) + list(one.coords):
        a, b = one[name].values, two[name].values
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
