"""Numbers that do not drift silently: the current code against the stored reference results.

tests/reference/ holds one DEM run's region histories (Fig. 8 cut to 300 us), its wave-speed
table (study.tools.measure.measure) and the relaxed moduli of its packing
(dem.homogenise.effective_moduli), each with its round-off floor and how it was measured
(tests/reference/cases.py). Every quantity must agree within 10 x its round-off floor, so a
change of physics fails here with its size, as a multiple of the floor. An intended change
updates the references in the same commit, with the reason in the commit message:

    python -m tests.reference.regenerate --reason "..."
"""
import copy
import json

import numpy as np
import pytest

from tests import roundoff
from tests.reference import cases

pytestmark = pytest.mark.roundoff


@pytest.fixture(scope="module")
def stored():
    return cases.load()


@pytest.fixture(scope="module")
def current(stored):
    return cases.compute(stored["config"])


def _verdicts(current, stored, prefix):
    return [v for v in cases.compare(current, stored) if v.name.startswith(prefix)]


def test_the_reference_files_are_small_and_say_how_they_were_made(stored):
    for f in (cases.HISTORY_FILE, cases.TABLE_FILE):
        assert f.stat().st_size < 100_000, f
    assert "one ulp" in stored["attrs"]["floor_method"] and "one ulp" in stored["table"]["floor_method"]
    assert stored["attrs"]["reason"] and stored["table"]["reason"]
    assert "regenerate" in stored["attrs"]["regenerate"]
    cfg = stored["config"]
    assert cfg["name"] == "fig08" and cfg["time"]["t_end"] == cases.T_END
    assert cfg["time"]["dt"] == stored["dt"]            # the stored case fixes its step
    # the floors are measured (not zero where the run moves) and small against the signal
    peak = float(np.abs(stored["vy"]).max())
    assert peak > 1.0 and 0 < stored["floor_vy"].max() < 1e-9 * peak
    assert 0 < stored["floor_moduli"]["C"] < 1e-12 * float(np.abs(stored["moduli"]["C"]).max())


def test_the_region_histories_are_the_references(current, stored):
    roundoff.assert_within_floor(_verdicts(current, stored, "v") +
                                 _verdicts(current, stored, "n_steps") +
                                 _verdicts(current, stored, "dt"), "the Fig. 8 run")


def test_the_wave_speed_table_is_the_reference(current, stored):
    speeds = _verdicts(current, stored, "speeds.")
    assert len(speeds) == 2 * 5                       # value and uncertainty of 5 estimators
    assert sum(np.isfinite(v) for v in stored["speeds"].values()) >= 8
    roundoff.assert_within_floor(speeds, "the wave-speed table")


def test_the_relaxed_moduli_are_the_references(current, stored):
    moduli = _verdicts(current, stored, "moduli.")
    assert {v.name for v in moduli} == {f"moduli.{k}" for k in cases.MODULI}
    roundoff.assert_within_floor(moduli, "the relaxed moduli")


def test_a_change_of_physics_fails_with_its_size(stored):
    """A bond modulus 1e-9 higher (a wave speed 5e-10 faster) is far beyond the floor: the
    comparison names the histories, the speeds and the moduli, each with its multiple."""
    cfg = copy.deepcopy(stored["config"])
    cfg["bonds"]["modulus"] *= 1 + 1e-9
    changed = cases.compute(cfg, floors=False)
    bad = {v.name: v for v in cases.compare(changed, stored) if not v.passed}
    assert {"vy", "vx", "moduli.C", "moduli.M"} <= set(bad)
    assert any(k.startswith("speeds.") for k in bad)
    assert bad["vy"].ratio > 100 and bad["moduli.M"].rel == pytest.approx(1e-9, rel=0.01)
    with pytest.raises(AssertionError, match=r"vy: max \|difference\| [0-9.]+e-08 of its scale .* FAIL"):
        roundoff.assert_within_floor(list(bad.values()))


def test_regenerate_check_reports_no_change(capsys):
    from tests.reference import regenerate
    assert regenerate.main(["--check"]) == 0
    out = capsys.readouterr().out
    assert "the references hold" in out and "moduli.C" in out
    # --check writes nothing; the stored table is still valid JSON with its reason
    assert json.loads(cases.TABLE_FILE.read_text())["reason"]
