"""Sweep files: validated before any job starts, with errors that name the field."""
from pathlib import Path

import pytest
import yaml

from study.pipeline import sweeps

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "data" / "tiny" / "sweeps"


def _write(tmp_path, **changes):
    raw = yaml.safe_load((TINY / "tiny.yaml").read_text())
    raw["base"] = str(TINY / "base.yaml")
    raw.update(changes)
    for k, v in list(raw.items()):
        if v is None:
            del raw[k]
    p = tmp_path / "sweep.yaml"
    p.write_text(yaml.safe_dump(raw))
    return p


def test_shipped_microstructure_sweep_is_valid_and_as_specified():
    s = sweeps.load(ROOT / "config" / "sweeps" / "microstructure.yaml")
    g = s["grid"]
    R = 1e-3
    assert g["bonds.cutoff_gap"] == pytest.approx([R / 8, R / 4, 3 * R / 8, R / 2, 3 * R / 4])
    assert g["bonds.intact_fraction"] == [1.0, 0.95, 0.8, 0.6]
    assert g["bonds.modulus"] == [1e10, 2e10]
    assert len(s["seeds"]) >= 5
    assert s["alpha_rho"] == {"source": "calibration", "route": "admissible"}   # the headline calibration
    assert len(s["rows"]) == 5 * 4 * 2 * len(s["seeds"]) >= 200
    assert len({r["point"] for r in s["rows"]}) == len(s["rows"])


def test_defaults_come_from_the_schema(tmp_path):
    s = sweeps.load(_write(tmp_path, fem=None, validity=None, batch=None))
    assert s["fem"] == {"enabled": True, "mesh_size": 1e-3}
    assert s["validity"]["min_rigid_fraction"] == 0.9
    assert s["batch"] == 10 and s["estimator"] == "line_modes"    # the headline (docs/wavespeed.md)


def test_misspelled_path_is_named_with_the_allowed_ones(tmp_path):
    p = _write(tmp_path, grid={"bonds.cutof_gap": [1e-4]})
    with pytest.raises(sweeps.SweepError, match=r"bonds\.cutof_gap.*did you mean `bonds\.cutoff_gap`\?"):
        sweeps.load(p)


def test_impossible_value_names_the_point_and_field(tmp_path):
    p = _write(tmp_path, grid={"bonds.intact_fraction": [0.9, 1.5]})
    with pytest.raises(sweeps.SweepError, match=r"point p0002 .*bonds\.intact_fraction = 1\.5"):
        sweeps.load(p)


def test_assembly_size_and_other_paths_are_sweepable(tmp_path):
    s = sweeps.load(_write(tmp_path, grid=None, points=[
        {"assembly.random.n": 30, "damping.ratio": 0.05, "bonds.poisson": 0.2, "material.density": 2400.0},
        {"assembly.random.n": 40, "damping.ratio": 0.1, "bonds.poisson": 0.25, "material.density": 2400.0}]))
    assert [r["assembly.random.n"] for r in s["rows"]] == [30, 30, 40, 40]
    with pytest.raises(sweeps.SweepError, match="assembly.random.n"):
        sweeps.load(_write(tmp_path, grid={"assembly.random.n": [0]}))


def test_explicit_points_must_all_set_the_same_paths(tmp_path):
    p = _write(tmp_path, grid=None, points=[{"bonds.modulus": 1e10}, {"bonds.alpha": 0.5}])
    with pytest.raises(sweeps.SweepError, match=r"points\[0\].*missing \['bonds.alpha'\]"):
        sweeps.load(p)


def test_swept_alpha_wins_over_the_calibration(tmp_path):
    s = sweeps.load(_write(tmp_path, grid={"bonds.alpha": [0.5, 0.9]},
                           alpha_rho={"source": "calibration", "route": "two_parameter"}))
    alpha, rho = sweeps.alpha_rho(s, {"two_parameter": {"alpha": 0.98, "density": 27400.0}})
    raw = sweeps.point_config(s, s["rows"][2], alpha, rho)
    assert raw["material"]["density"] == 27400.0 and raw["bonds"]["alpha"] == 0.9


def test_list_elements_are_sweepable_by_index(tmp_path):
    s = sweeps.load(_write(tmp_path, grid={"drive.0.history.duration": [1e-5, 2e-5]}))
    raw = sweeps.point_config(s, s["rows"][2], None, None)
    assert raw["drive"][0]["history"]["duration"] == 2e-5
    with pytest.raises(sweeps.SweepError, match="list index"):
        sweeps.load(_write(tmp_path, grid={"drive.3.history.duration": [1e-5]}))


def test_schema_errors_name_the_field(tmp_path):
    with pytest.raises(sweeps.SweepError, match="alpha_rho"):
        sweeps.load(_write(tmp_path, alpha_rho={"source": "fixed", "alpha": 0.9}))
    with pytest.raises(sweeps.SweepError, match="seeds"):
        sweeps.load(_write(tmp_path, seeds=[]))
    with pytest.raises(sweeps.SweepError, match="seed"):
        sweeps.load(_write(tmp_path, grid={"seed": [0, 1]}))


@pytest.mark.parametrize("changes, words", [
    ({"batch": 6.0}, ["batch = 6.0", "integer", "without a decimal point (6, not 6.0)"]),
    ({"seeds": [0, 1.0]}, ["seeds[1] = 1.0", "integer"]),
    ({"batch": True}, ["batch = True", "integer"]),
    ({"seeds": [0, float("nan")]}, ["seeds", "nan"]),
], ids=["float_batch", "float_seed", "bool_batch", "nan_seed"])
def test_sweep_integers_are_checked_as_in_run_configs(tmp_path, changes, words):
    """Plain JSON Schema takes 6.0 (and True) as an integer; the run configs' validator does not,
    and the sweep file is read with it (batches(rows, 6.0) failed deep in a slice)."""
    with pytest.raises(sweeps.SweepError) as exc:
        sweeps.read(_write(tmp_path, **changes))
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_point_config_order_base_alpha_rho_swept_seed(tmp_path):
    s = sweeps.load(_write(tmp_path, grid={"bonds.alpha": [0.5]}))
    raw = sweeps.point_config(s, s["rows"][1], None, 2400.0)
    assert raw["bonds"]["alpha"] == 0.5 and raw["material"]["density"] == 2400.0
    assert raw["seed"] == 1 and raw["name"] == "tiny_sweep_p0001"


def test_cli_lists_arrive_as_numbers():
    schema = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    cfg = sweeps.coerce_cli({"seeds": ["0", "1", "2"], "figures": ["8"], "results": "r"}, schema)
    assert cfg["seeds"] == [0, 1, 2] and cfg["figures"] == [8] and cfg["results"] == "r"


def test_batches_cover_every_point_once():
    rows = [{"point": f"p{k:04d}"} for k in range(23)]
    b = sweeps.batches(rows, 10)
    assert [len(x) for x in b] == [10, 10, 3]
    assert [r for x in b for r in x] == rows


@pytest.mark.parametrize("text, words", [
    ("name: s\nbase: base.yaml\ngrid: {bonds.alpha: [0.5\n", ["sweep.yaml, line", "not valid YAML"]),
    ("name: s\nname: t\n", ["sweep.yaml, line 2", "duplicate key 'name'"]),
    (b"\xff\xfe\x00name", ["sweep.yaml", "not UTF-8"]),
], ids=["syntax", "duplicate_key", "binary"])
def test_unreadable_sweep_file_is_a_sweep_error(tmp_path, text, words):
    """YAML errors used to escape as ParserError / UnicodeDecodeError with a traceback."""
    p = tmp_path / "sweep.yaml"
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    with pytest.raises(sweeps.SweepError) as exc:
        sweeps.read(p)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_missing_base_is_named(tmp_path):
    p = _write(tmp_path)
    raw = yaml.safe_load(p.read_text())
    raw["base"] = "nowhere.yaml"
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(sweeps.SweepError, match=r"base = 'nowhere.yaml': .*nowhere.yaml does not exist"):
        sweeps.read(p)


def test_repeated_explicit_point_is_refused(tmp_path):
    p = _write(tmp_path, grid=None, points=[{"bonds.modulus": 1e10}, {"bonds.modulus": 1e10}])
    with pytest.raises(sweeps.SweepError, match=r"points = .*: must be a list without repeated items"):
        sweeps.read(p)
