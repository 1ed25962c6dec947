"""The progress bar says "compiling" while the kernels compile, and its remaining time
comes from the steady rate after the first (compiling) chunk, not from the elapsed time."""
import types

from dem import assembly, simulate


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


def test_compiling_is_said_only_before_the_first_compilation(monkeypatch, capsys):
    model, _ = simulate.build({"bonds": {"cutoff_gap": 2e-4}, "drive": [], "time": {"t_end": 1e-7},
                               "output": {"progress": True}},
                              assembly.hex_lattice(4, 4, 1e-3, 1e-4))
    fake = types.SimpleNamespace(run_steps=types.SimpleNamespace(signatures=[]))
    monkeypatch.setattr(simulate, "_int", fake)
    simulate.start_progress(model, 10)
    assert "compiling the engine kernels" in capsys.readouterr().err
    fake.run_steps.signatures = ["compiled"]
    simulate.start_progress(model, 10)
    assert "compiling" not in capsys.readouterr().err
