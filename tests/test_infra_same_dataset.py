"""tools/same_dataset.py, which the SLURM and resume checks use to say "same result": it must
see any change of a number, name or unit, and nothing else."""
import importlib.util
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("same_dataset", ROOT / "tools" / "same_dataset.py")
same_dataset = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(same_dataset)
diff = same_dataset.differences


def _ds(folder="/runs/a"):
    speed = np.array([[1460.0, np.nan], [1032.0, 1428.0]])
    return xr.Dataset(
        {"wave_speed": (("figure", "seed"), speed, {"units": "m s-1", "long_name": "wave speed"})},
        coords={"figure": ("figure", [8, 10], {"units": "1", "long_name": "paper figure"}),
                "seed": ("seed", [0, 1], {"units": "1", "long_name": "seed"})},
        attrs={"code_version": "bondwave 0.1.0", "created": "2026-12-16T10:00:00",
               "config_json": f'{{"results": "{folder}/results"}}'})


def test_identical_runs_are_the_same_with_nan_equal_to_nan():
    assert diff(_ds(), _ds()) == []


def test_a_changed_number_is_a_difference():
    b = _ds()
    b["wave_speed"].values[1, 1] = np.nextafter(1428.0, 2000.0)   # one ulp
    assert any("wave_speed: values differ" in d for d in diff(_ds(), b))


def test_a_nan_that_became_a_number_is_a_difference():
    b = _ds()
    b["wave_speed"].values[0, 1] = 0.0
    assert diff(_ds(), b)


def test_units_coordinates_and_variables_are_compared():
    b = _ds()
    b["wave_speed"].attrs["units"] = "km s-1"
    assert any("'units'" in d for d in diff(_ds(), b))
    assert diff(_ds(), _ds().assign_coords(seed=[0, 2]))
    assert any("only in B" in d for d in diff(_ds(), _ds().assign(extra=1.0)))


def test_time_stamps_are_ignored_and_the_run_folder_is_mapped():
    b = _ds("/runs/b")
    b.attrs["created"] = "2026-12-17T09:00:00"
    assert any("config_json" in d for d in diff(_ds(), b))        # folders differ as text
    assert diff(_ds(), b, folders=("/runs/a", "/runs/b")) == []
    b.attrs["code_version"] = "bondwave 0.2.0"
    assert any("code_version" in d for d in diff(_ds(), b, folders=("/runs/a", "/runs/b")))


def test_measured_run_times_are_not_results():
    a, b = _ds().assign(wall_time=("seed", [0.7, 1.1])), _ds().assign(wall_time=("seed", [0.9, 1.0]))
    assert diff(a, b) == []
    assert diff(a, b.drop_vars("wall_time"))          # but a missing variable still counts
