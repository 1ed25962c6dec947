"""benchmarks.scaling_pool: pooled --scaling rounds split by the one-thread rate (statistics of
recorded timings; the timings themselves are benchmarks, not tests)."""
import json

import numpy as np
import pytest

from benchmarks import scaling_pool as sp

N = 1000


def _session(path, rate_1, rate_n, ceiling, n=N):
    one = [n / (r * 1e6) for r in rate_1]
    many = [n / (r * 1e6) for r in rate_n]
    path.write_text(json.dumps({"scaling": {"n_discs": n, "s_per_step_1": one,
                                            "s_per_step_n": many, "ceiling_per_round": ceiling}}))
    return path


def test_rounds_are_pooled_and_split_by_the_one_thread_rate(tmp_path):
    # a slow one-thread mode (7e6, speed-up 12/7) and a fast one (10e6, speed-up 1.3), the
    # two-thread rate about the same in both
    a = _session(tmp_path / "dem-20261221T100000Z.json", [7, 7, 10], [12, 12, 13], [1.9, 1.9, 1.6])
    b = _session(tmp_path / "dem-20261221T110000Z.json", [7, 10, 10], [12, 13, 13], [1.9, 1.6, 1.6])
    (tmp_path / "dem-20261221T120000Z.json").write_text(json.dumps({"cases": []}))   # no scaling
    one, many, ceiling, n, used = sp.load_rounds(sorted(tmp_path.glob("*.json")))
    assert n == N and one.size == 6 and used == [a, b]
    r = sp.pool(one, many, ceiling, n, cuts=(8.5, 12.0))
    low, high = r["cuts"][0]["below"], r["cuts"][0]["above"]
    assert low["rounds"] == 3 and high["rounds"] == 3
    assert low["rate_1_1e6"] == pytest.approx(7) and high["rate_1_1e6"] == pytest.approx(10)
    assert low["speedup"] == pytest.approx(12 / 7) and high["speedup"] == pytest.approx(1.3)
    assert low["ceiling"] == pytest.approx(1.9) and high["ceiling"] == pytest.approx(1.6)
    assert r["cuts"][1]["above"] == {"rounds": 0}
    assert r["speedup_median"] == pytest.approx(np.median([12 / 7] * 3 + [1.3] * 3))
    assert r["corr_rate_1_speedup"] < -0.99
    # --after keeps the later session only
    one, _, _, _, used = sp.load_rounds(sorted(tmp_path.glob("*.json")), after="20261221T103000Z")
    assert used == [b] and one.size == 3


def test_the_most_common_disc_count_is_pooled_unless_named(tmp_path):
    _session(tmp_path / "dem-1.json", [7], [12], [1.9])
    _session(tmp_path / "dem-2.json", [7], [12], [1.9])
    _session(tmp_path / "dem-3.json", [5], [9], [1.9], n=50)
    assert sp.load_rounds(sorted(tmp_path.glob("*.json")))[3] == N
    assert sp.load_rounds(sorted(tmp_path.glob("*.json")), n=50)[0].size == 1


@pytest.mark.parametrize("make, argv, message", [
    (lambda d: (d / "bad.json").write_text("{not json"), ["bad.json"], "bad.json: not a readable"),
    (lambda d: (d / "x.json").write_text("{}"), ["x.json"], "no --scaling session"),
    (lambda d: _session(d / "s.json", [7], [12], [1.9]), ["s.json", "--n", "5"],
     "--n 5: no session of that disc count (found [1000])"),
    (lambda d: _session(d / "s.json", [7], [12], [1.9]), ["s.json", "--cuts", "8,x"],
     "--cuts '8,x': comma-separated positive rates"),
    (lambda d: _session(d / "s.json", [7], [12], [1.9]), ["s.json", "--cuts", "-1"],
     "--cuts '-1'"),
    (lambda d: _session(d / "s.json", [7], [12], [1.9]), ["s.json", "--json", "s.json"],
     "exists; give a new file"),
])
def test_bad_input_is_named(tmp_path, monkeypatch, capsys, make, argv, message):
    make(tmp_path)
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as e:
        sp.main(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_the_json_is_written_new(tmp_path, capsys):
    s = _session(tmp_path / "dem-20261221T100000Z.json", [7, 10], [12, 13], [1.9, 1.6])
    out = tmp_path / "pool.json"
    assert sp.main([str(s), "--json", str(out), "--cuts", "8.5"]) == 0
    r = json.loads(out.read_text())
    assert r["rounds"] == 2 and r["cuts"][0]["below"]["rounds"] == 1 and r["files"] == [str(s)]
    assert "split at 1t = 8.5e6: below 1 rounds" in capsys.readouterr().out
