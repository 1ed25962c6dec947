"""benchmarks.verify_engine compare: the relative difference it reports and its 1e-12 verdict."""
import numpy as np
import pytest
import xarray as xr

from benchmarks import verify_engine as V


def _write(folder, values, dt=1e-7, name="case"):
    folder.mkdir(exist_ok=True)
    ds = xr.Dataset({"v": ("t", np.asarray(values, float)), "w": ("t", np.array([0.0, 1.0, -4.0]))},
                    attrs={"dt": dt, "dt_critical": 2e-7, "n_steps": 3})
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
