"""tools.verify_engine compare: the relative difference it reports and its 1e-12 verdict."""
import numpy as np
import pytest
import xarray as xr

from tools import verify_engine as V


def _write(folder, values, dt=1e-7, name="case", floor=False):
    folder.mkdir(exist_ok=True)
    ds = xr.Dataset({"v": ("t", np.asarray(values, float)), "w": ("t", np.array([0.0, 1.0, -4.0]))},
                    attrs={"dt": dt, "dt_critical": 2e-7, "n_steps": 3,
                           "verify_perturb_ulp": int(floor)})
    ds.to_netcdf(folder / f"{name}.nc")


@pytest.mark.parametrize("delta, passes", [(0.0, True), (4e-14, True), (4e-11, False)])
def test_compare_reports_the_difference_relative_to_the_largest_value(tmp_path, delta, passes, capsys):
    _write(tmp_path / "a", [1.0, -2.0, 4.0])
    _write(tmp_path / "b", [1.0, -2.0 + delta, 4.0])
    worst = V.compare(tmp_path / "a", tmp_path / "b")
    assert worst == pytest.approx(delta / 4.0, rel=1e-3, abs=0)     # |diff| / max |v| = delta / 4
    out = capsys.readouterr().out
    assert ("bit-identical" in out) == (delta == 0)
    if delta:
        assert "case.v" in out and ("PASS" if passes else "FAIL") in out
    assert V.main(["compare", str(tmp_path / "a"), str(tmp_path / "b")]) == (0 if passes else 1)


def test_compare_fails_on_nan_pattern_attribute_or_missing_case(tmp_path):
    _write(tmp_path / "a", [1.0, 2.0, 3.0])
    _write(tmp_path / "nan", [1.0, np.nan, 3.0])
    _write(tmp_path / "dt", [1.0, 2.0, 3.0], dt=2e-7)
    (tmp_path / "none").mkdir()
    for other in ("nan", "dt", "none"):
        assert V.compare(tmp_path / "a", tmp_path / other) == np.inf
        assert V.main(["compare", str(tmp_path / "a"), str(tmp_path / other)]) == 1


@pytest.mark.parametrize("delta, passes", [(4e-14, True), (2e-9, True), (8e-9, False)])
def test_compare_with_a_floor_judges_each_difference_on_its_round_off_floor(tmp_path, delta, passes,
                                                                             capsys):
    """The floor's difference is 4e-10 / 4 = 1e-10 of v: a change passes up to 10 x that (or
    below 1e-12, where a variable the perturbation did not move still passes)."""
    _write(tmp_path / "a", [1.0, -2.0, 4.0])
    _write(tmp_path / "floor", [1.0, -2.0 + 4e-10, 4.0], floor=True)
    _write(tmp_path / "b", [1.0, -2.0 + delta, 4.0])
    verdict = V.compare(tmp_path / "a", tmp_path / "b", tmp_path / "floor")
    assert (verdict == 0) == passes
    out = capsys.readouterr().out
    assert ("round-off floor" in out) and ("PASS" if passes else "FAIL") in out.splitlines()[-1]
    if delta > 1e-12:
        assert f"({delta / 4e-10:.2f} x)" in out
    args = ["compare", str(tmp_path / "a"), str(tmp_path / "b"), "--floor", str(tmp_path / "floor")]
    assert V.main(args) == (0 if passes else 1)
    # the fixed bound alone fails every one of them above 1e-12
    assert V.main(args[:3]) == (0 if delta < 1e-12 else 1)


def test_compare_with_a_floor_allows_dt_to_round_off_only(tmp_path):
    _write(tmp_path / "a", [1.0, -2.0, 4.0])
    _write(tmp_path / "floor", [1.0, -2.0 + 4e-10, 4.0], floor=True)
    _write(tmp_path / "ulp", [1.0, -2.0, 4.0], dt=np.nextafter(1e-7, 1.0))
    _write(tmp_path / "far", [1.0, -2.0, 4.0], dt=1e-7 * (1 + 1e-12))
    assert V.compare(tmp_path / "a", tmp_path / "ulp", tmp_path / "floor") == 0
    assert V.compare(tmp_path / "a", tmp_path / "far", tmp_path / "floor") == np.inf
    assert V.compare(tmp_path / "a", tmp_path / "ulp") == np.inf     # without a floor: exact dt


def test_perturb_ulp_moves_every_coordinate_by_one_ulp_reproducibly():
    pos = np.random.default_rng(5).uniform(-1e-2, 3e-2, (500, 2))
    p1, p2 = pos.copy(), pos.copy()
    V.perturb_ulp(p1)
    V.perturb_ulp(p2)
    assert np.array_equal(p1, p2)
    up, down = np.nextafter(pos, np.inf), np.nextafter(pos, -np.inf)
    assert np.all((p1 == up) | (p1 == down))
    assert 0.4 < np.mean(p1 == up) < 0.6


def test_a_floor_must_be_a_perturbed_recording(tmp_path, capsys):
    """B passed as its own floor would make every change pass: a folder not recorded with
    --perturb-ulp is refused."""
    _write(tmp_path / "a", [1.0, -2.0, 4.0])
    _write(tmp_path / "b", [1.0, -2.0 + 8e-9, 4.0])
    assert V.compare(tmp_path / "a", tmp_path / "b", tmp_path / "b") == np.inf
    assert "not recorded with --perturb-ulp" in capsys.readouterr().out
