"""The progress bar says "compiling" while the kernels compile (only when numba compiles, not
when it loads them from the cache), and its remaining time comes from the steady rate after
the first (compiling) chunk, not from the elapsed time."""
import gc
import os
import subprocess
import sys
import types
from pathlib import Path

import numba

from dem import assembly, simulate

ROOT = Path(__file__).resolve().parent.parent


def test_compiling_then_an_eta_from_the_steady_rate(monkeypatch, capsys):
    clock = types.SimpleNamespace(t=0.0)
    monkeypatch.setattr(simulate._time, "perf_counter", lambda: clock.t)
    bar = simulate._Progress(total=1000, enabled=True)
    bar.compiling()
    assert "compiling" in capsys.readouterr().err
    clock.t = 100.0                  # the first chunk (1 step) took 100 s: compilation
    bar(1)
    clock.t = 101.0                  # then 100 steps in 1 s
    bar(101)
    err = capsys.readouterr().err
    assert "~  9.0 s left" in err    # 899 steps at 100 steps/s, not 899 / (101 / 101 s)
    bar.close()


def test_compiling_is_said_when_numba_compiles_and_only_then(capsys):
    """The bar listens for numba's "numba:compile" event (a cache miss) from start to close."""
    model, _ = simulate.build({"bonds": {"cutoff_gap": 2e-4}, "drive": [], "time": {"t_end": 1e-7},
                               "output": {"progress": True}},
                              assembly.hex_lattice(4, 4, 1e-3, 1e-4))
    capsys.readouterr()

    def fresh():                     # a function numba has never compiled (no cache)
        return numba.njit(lambda x: x + 1.0)

    bar = simulate.start_progress(model, 10)
    assert "compiling" not in capsys.readouterr().err        # nothing compiled yet
    assert fresh()(1.0) == 2.0
    assert capsys.readouterr().err == \
        "\rcompiling the engine kernels (first run; cached afterwards) ..."
    fresh()(1.0)
    assert capsys.readouterr().err == ""                      # said once
    bar.close()
    fresh()(1.0)
    assert "compiling" not in capsys.readouterr().err        # not after close
    quiet = simulate._Progress(10, enabled=False)
    quiet.listen()
    fresh()(1.0)
    assert capsys.readouterr().err == ""
    quiet.close()


def test_a_bar_dropped_without_close_stops_listening(capsys):
    bar = simulate._Progress(10, enabled=True)
    bar.listen()
    del bar
    gc.collect()
    numba.njit(lambda x: x - 1.0)(1.0)
    assert capsys.readouterr().err == ""
    nxt = simulate._Progress(10, enabled=True)
    nxt.listen()                                              # unregistered by the next bar
    assert [x.progress() for x in simulate._compile_listeners] == [nxt]
    nxt.close()
    assert simulate._compile_listeners == []


RUN = """
import sys
from dem import assembly, integrate, simulate
model, state = simulate.build({"bonds": {"cutoff_gap": 2e-4}, "drive": [], "time": {"t_end": 1e-6},
                               "output": {"progress": True}},
                              assembly.hex_lattice(4, 4, 1e-3, 1e-4))
simulate.run(model, state)
print("hits", sum(integrate.run_steps._cache_hits.values()),
      "misses", sum(integrate.run_steps._cache_misses.values()))
"""


def test_a_cached_run_in_a_new_process_says_nothing_of_compiling():
    """Before, every process said "compiling" (run_steps had no signature in it yet)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT), PYTHONWARNINGS="ignore")
    runs = [subprocess.run([sys.executable, "-c", RUN], cwd=ROOT, env=env, capture_output=True,
                           text=True, timeout=900) for _ in range(2)]
    for r in runs:
        assert r.returncode == 0, r.stderr[-3000:]
    first, second = runs
    if "misses 1" in first.stdout:                           # a cold cache: compiled, and said so
        assert "compiling the engine kernels" in first.stderr
    assert "hits 1 misses 0" in second.stdout                # loaded from the cache ...
    assert "compiling" not in second.stderr, second.stderr   # ... and nothing said of compiling
