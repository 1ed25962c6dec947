"""benchmarks.ab: the exported copies it times, their isolation, its combination and its CLI errors
(the timings themselves are benchmarks, not tests)."""
import importlib
import math
import sys
from pathlib import Path

import pytest

from benchmarks import ab

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _own_sys_path(monkeypatch):
    monkeypatch.setattr(sys, "path", list(sys.path))


def test_a_revision_git_does_not_know_is_named():
    with pytest.raises(ValueError, match="'no-such-rev': not a commit"):
        ab.resolve("no-such-rev")


def test_an_exported_revision_is_its_own_package_and_is_reused(tmp_path):
    name = ab.export("HEAD", cache=tmp_path, copy="b")
    sha = ab.resolve("HEAD")
    assert name == f"dem_{sha[:12]}_b"
    model = importlib.import_module(name + ".model")
    from dem import model as tree_model
    assert Path(model.__file__).is_relative_to(tmp_path) and model is not tree_model
    assert model.BLOCK == tree_model.BLOCK
    # the same export again reuses the copy; nothing half-written is left beside it
    assert ab.export("HEAD", cache=tmp_path, copy="b") == name
    assert sorted(p.name for p in (tmp_path / sha).iterdir()) == [name]


def test_the_tree_snapshot_follows_its_sources(tmp_path):
    root = tmp_path / "repo"
    (root / "dem").mkdir(parents=True)
    (root / "dem" / "__init__.py").write_text("")
    (root / "dem" / "law.py").write_text("K = 1\n")
    first = ab.snapshot(root, cache=tmp_path / "cache")
    assert ab.snapshot(root, cache=tmp_path / "cache") == first
    (root / "dem" / "law.py").write_text("K = 2\n")            # an uncommitted edit
    second = ab.snapshot(root, cache=tmp_path / "cache")
    assert second != first
    assert importlib.import_module(second + ".law").K == 2


def test_a_copy_that_would_run_the_tree_code_is_refused(tmp_path):
    root = tmp_path / "repo"
    (root / "dem").mkdir(parents=True)
    (root / "dem" / "__init__.py").write_text("")
    (root / "dem" / "run.py").write_text("import numpy\nfrom dem.law import K\n")
    with pytest.raises(ValueError, match="dem/run.py imports dem by absolute name"):
        ab.snapshot(root, cache=tmp_path / "cache")
    assert not any((tmp_path / "cache").rglob("run.py"))


def test_the_two_load_orders_combine_by_geometric_mean():
    runs = [{"a_over_b_speed_2": {"median": 1.05}}, {"a_over_b_speed_2": {"median": 0.97}}]
    assert ab.combined(runs, 2) == pytest.approx(math.sqrt(1.05 * 0.97), rel=1e-12)


@pytest.mark.parametrize("argv, message", [
    (["HEAD", "--size", "abc"], "--size 'abc': not a number"),
    (["HEAD", "--size", "10"], "at least 100 discs"),
    (["HEAD", "--threads", "1"], "--threads 1: at least 2"),
    (["HEAD", "--rounds", "1"], "need rounds >= 2"),
    (["HEAD", "--pulse", "0"], "--pulse 0.0: a drive velocity in m/s, in (0, 1000)"),
    (["HEAD", "--pulse", "nan"], "--pulse nan: a drive velocity"),
    (["not-a-commit"], "'not-a-commit': not a commit"),
    ([], "give the revision"),
])
def test_bad_arguments_are_named(argv, message, capsys):
    with pytest.raises(SystemExit) as e:
        ab.main(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_an_existing_json_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "ab.json"
    out.write_text("{}")
    with pytest.raises(SystemExit):
        ab.main(["HEAD", "--json", str(out)])
    assert "exists" in capsys.readouterr().err and out.read_text() == "{}"


def test_the_thermal_state_loads_every_bond_and_is_the_same_for_both_engines():
    """--state thermal: after one step no bond with a free disc is at its bonded state (the
    pulse state leaves most of them there), and two engines built alike get the same velocities."""
    import numpy as np
    from benchmarks.dem import _assembly, _cfg
    from dem import geometry, simulate
    asm = _assembly("hex", 900)
    built = [simulate.build(_cfg(asm, 1), asm) for _ in range(3)]
    for _, state in built[:2]:
        ab.thermalise(state)
    assert np.array_equal(built[0][1].particles.vel, built[1][1].particles.vel)
    assert np.array_equal(built[0][1].particles.omega, built[1][1].particles.omega)

    def at_rest(model, state):
        simulate.advance(model, state, 1)
        P, B = state.particles, state.bonds
        d = np.array([geometry.pair_branch(P.pos, i, j, model.width) for i, j in zip(B.i, B.j)])
        stretch = np.hypot(d[:, 0], d[:, 1]) != B.bp[:, 0]
        turned = (P.theta[B.i] != 0.0) | (P.theta[B.j] != 0.0)
        free = (P.driven[B.i] < 0) | (P.driven[B.j] < 0)   # two driven discs move as one
        return float(np.mean(~(stretch | turned)[free]))
    assert at_rest(*built[0]) == 0.0
    assert at_rest(*built[2]) > 0.5
