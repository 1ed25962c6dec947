"""benchmarks.turns: the turn it measures, its shares and its CLI errors (the figures it prints
for the paper's runs are statistics of those runs, recorded in BENCHMARKS.md, not tested)."""
import json
import math

import numpy as np
import pytest

from benchmarks import turns
from dem import geometry, kernels


def _table(d0):
    bp = np.zeros((len(d0), kernels.NCOL))
    bp[:, kernels.DX0], bp[:, kernels.DY0] = d0[:, 0], d0[:, 1]
    return bp


def test_a_rigid_rotation_turns_every_bond_by_its_angle():
    rng = np.random.default_rng(3)
    pos0 = rng.uniform(-5e-3, 5e-3, (12, 2))
    bi, bj = np.arange(11), np.arange(1, 12)
    bp = _table(pos0[bj] - pos0[bi])
    for angle in (1e-9, 0.004, 0.3, -2.0, 3.1):
        c, s = math.cos(angle), math.sin(angle)
        pos = pos0 @ np.array([[c, s], [-s, c]]) + [1e-3, -2e-3]      # turned and moved
        cross, dot = turns.turn_terms(pos, 0.0, bi, bj, bp)
        assert np.allclose(np.arctan2(cross, dot), angle, rtol=1e-9, atol=1e-14)


def test_the_turn_uses_the_minimum_image_across_the_periodic_side():
    width = 10e-3
    pos = np.array([[0.2e-3, 0.0], [9.9e-3, 0.1e-3]])          # j is left of i, across x = 0
    bp = _table(np.array([[-0.3e-3, 0.0]]))
    cross, dot = turns.turn_terms(pos, width, np.array([0]), np.array([1]), bp)
    assert dot[0] > 0
    assert np.arctan2(cross, dot)[0] == pytest.approx(math.atan2(-0.1, 0.3), rel=1e-12)


def test_outside_the_series_is_the_kernels_test_negated():
    # the bound is on |tan|: just inside and just outside atan(k); a chord turned past 90 deg
    # (dot <= 0) is outside whatever its cross
    k = geometry.CHORD_SERIES
    a = math.atan(k)
    ang = np.array([0.0, a * (1 - 1e-9), -a * (1 - 1e-9), a * (1 + 1e-9), 2.0, -3.0, math.pi / 2])
    cross, dot = np.sin(ang), np.cos(ang)
    assert turns.outside_series(cross, dot, k).tolist() == [False, False, False, True, True, True, True]
    # the kernel's branch agrees: the series where it is inside, atan2 (to the bit) outside
    for x, y, out in zip(dot, cross, turns.outside_series(cross, dot, k)):
        if out:
            assert geometry.chord_rotation(x, y, 1.0, 0.0) == math.atan2(y, x)


def test_the_summary_counts_shares_and_quantiles():
    t = np.array([0.0, 1e-3, -2e-3, 0.01, 0.05, -0.2])
    res = turns.summary(t, {1 / 128: 4, 1 / 8: 1})
    assert res["bond_steps"] == 6
    assert res["share_outside_series"] == {"1/128": 4 / 6, "1/8": 1 / 6}
    assert res["turn_quantiles_rad"]["0.5"] == pytest.approx(0.5 * (2e-3 + 0.01))
    assert res["turn_quantiles_rad"]["1"] == 0.2
    with pytest.raises(ValueError, match="no intact bond-steps"):
        turns.summary([], {})


def test_a_short_paper_run_measures_growing_turns_and_shares_that_fall_with_the_bound(tmp_path, capsys):
    out = tmp_path / "turns.json"
    assert turns.main([str(turns.DEFAULT_CONFIG), "--steps", "300", "--json", str(out)]) == 0
    res = json.loads(out.read_text())
    assert res["steps"] == 300 and res["bond_steps"] == 300 * res["n_bonds"]    # none broke
    shares = list(res["share_outside_series"].values())
    assert all(a >= b for a, b in zip(shares, shares[1:]))
    q = res["turn_quantiles_rad"]
    assert 0 < q["0.5"] <= q["0.9"] <= q["0.99"] <= q["1"] < math.pi
    assert res["engine_bound"] == "1/8" and res["code_version"]
    assert "<- the engine's bound" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["--steps", "0"], "--steps 0: at least 1"),
    (["no/such.yaml"], "config no/such.yaml: no such file"),
])
def test_bad_arguments_are_named(argv, message, capsys):
    with pytest.raises(SystemExit):
        turns.main(argv)
    assert message in capsys.readouterr().err


def test_an_existing_json_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "turns.json"
    out.write_text("mine")
    with pytest.raises(SystemExit):
        turns.main(["--json", str(out)])
    assert "exists; give a new file" in capsys.readouterr().err
    assert out.read_text() == "mine"
