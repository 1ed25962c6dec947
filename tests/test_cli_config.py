"""The command lines' config messages: did-you-mean for unknown keys (DEM, FEM, workflow and
sweep configs, --set paths; one home, common.config.suggest), the unknown key before the
missing one, validate's annotated YAML, placeholder values and --calibration."""
import json
from pathlib import Path

import pytest
import xarray as xr
import yaml

from common import config as C
from common.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent
WF_SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
HEX = {"assembly": {"source": "hex", "hex": {"nx": 4, "ny": 6, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4},
       "drive": [{"select": {"lowest": 4}}],
       "time": {"t_end": 5.0e-6}, "output": {"interval": 1.0e-6, "progress": False}}
CAL = {"estimator": "line_modes", "calibration_seeds": [0],
       "admissibility": {"alpha_bound": 0.414},
       "admissible": {"alpha": 0.414, "density": 18600.0, "fitted": ["density"]},
       "one_parameter": {"alpha": 0.11, "density": 2400.0, "fitted": ["alpha"]},
       "two_parameter": {"alpha": 0.9, "density": 30000.0, "fitted": ["alpha", "density"]}}


# --------------------------------------------------------------------------- did you mean
@pytest.mark.parametrize("name, choices, best", [
    ("seed", ["seeds", "results", "figures"], "seeds"),
    ("intact_fractoin", ["alpha", "intact_fraction", "modulus"], "intact_fraction"),
    ("bonds.poison", ["bonds.poisson", "bonds.modulus", "bonds.alpha", "time.t_end"], "bonds.poisson"),
    ("poisson", ["bonds.poisson", "time.t_end"], "bonds.poisson"),
    ("bond.poisson", ["bonds.poisson", "time.t_end"], "bonds.poisson"),
    ("time.tend", ["time.t_end", "time.dt"], "time.t_end"),
])
def test_suggest_finds_the_intended_name(name, choices, best):
    assert C.suggest(name, choices)[0] == best
    assert f"`{best}`" in C.did_you_mean(name, choices)


def test_suggest_stays_quiet_when_nothing_is_close():
    assert C.suggest("zzz", ["alpha", "modulus"]) == [] and C.did_you_mean("zzz", ["alpha"]) == ""
    # the same section first: bonds.poison is not "bonds.modulus or bonds.alpha"
    assert C.suggest("bonds.poison", ["bonds.poisson", "bonds.modulus", "bonds.alpha"]) == ["bonds.poisson"]


def test_workflow_typo_is_reported_before_the_missing_field():
    """`seed:` for `seeds:` made "seeds = None: must be given"; the typo is the cause."""
    cfg = {"results": "out", "seed": [0], "figures": [8], "calibrations": ["admissible"],
           "paper_configs": "paper", "estimator": "modal"}
    with pytest.raises(ConfigError) as exc:
        C.validate(cfg, WF_SCHEMA)
    msg = str(exc.value)
    assert msg.startswith("seed = [0]: must be absent: unknown field") and "did you mean `seeds`" in msg


def test_dem_and_fem_unknown_keys_suggest(tmp_path):
    from continuum.config import resolve as fem_resolve
    from dem.config import resolve
    with pytest.raises(ConfigError, match=r"bonds\.poison = 0\.2: .*did you mean `poisson`\?"):
        resolve({"bonds": {"poison": 0.2}})
    with pytest.raises(ConfigError, match=r"bond = .*did you mean `bonds`\?"):
        resolve({"bond": {"alpha": 0.5}})
    with pytest.raises(ConfigError, match=r"mesh\.hh = .*did you mean `h`\?"):
        fem_resolve({"material": {"rho": 2400.0, "E": 2e10, "nu": 0.2}, "mesh": {"hh": 1e-3}})
    with pytest.raises(ConfigError, match=r"override bonds\.alhpa: .*did you mean `alpha`\?"):
        C.apply_overrides({}, ["bonds.alhpa=0.5"], C.package_schema("dem"))


def test_sweep_path_typo_suggests_without_the_whole_list(tmp_path):
    from study.pipeline import sweeps
    raw = yaml.safe_load((ROOT / "tests" / "data" / "tiny" / "sweeps" / "tiny.yaml").read_text())
    raw["base"] = str(ROOT / "tests" / "data" / "tiny" / "sweeps" / "base.yaml")
    raw["grid"] = {"bonds.poison": [0.2, 0.25]}
    p = tmp_path / "sweep.yaml"
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(sweeps.SweepError) as exc:
        sweeps.load(p)
    msg = str(exc.value)
    assert "'bonds.poison'" in msg and "did you mean `bonds.poisson`?" in msg
    assert "time.t_end" not in msg and "drive.0" not in msg       # the bonds section only
    raw["grid"] = {"poisson": [0.2]}
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(sweeps.SweepError, match="did you mean `bonds.poisson`"):
        sweeps.load(p)
    raw["grid"] = {"bonds.poisson": [0.2], "sweeps": [1]}
    raw.pop("grid")
    raw["gird"] = {"bonds.poisson": [0.2]}
    p.write_text(yaml.safe_dump(raw))
    with pytest.raises(sweeps.SweepError, match="gird.*did you mean `grid`"):
        sweeps.read(p)


# --------------------------------------------------------------------------- validate
def test_dem_validate_prints_yaml_with_the_defaults_marked(tmp_path, capsys):
    from dem.cli import main
    from dem.config import load
    p = tmp_path / "run.yaml"
    p.write_text(yaml.safe_dump(HEX))
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    assert C.load_yaml(out) == load(p)                       # YAML that reads back as the config
    assert "cutoff_gap: 0.0002  # default: " in out
    assert "alpha: 0.9\n" in out                             # a default value carries no mark
    assert main(["validate", str(p), "--changed"]) == 0
    changed = capsys.readouterr().out
    assert "alpha" not in changed and "cutoff_gap: 0.0002  # default:" in changed
    assert C.load_yaml(changed) == C.changed_from(load(p), C.defaults(C.package_schema("dem")))
    assert main(["validate", "--json", str(p)]) == 0
    assert json.loads(capsys.readouterr().out) == load(p)


def test_continuum_validate_prints_yaml(tmp_path, capsys):
    from continuum.cli import main
    from continuum.config import load, resolve
    p = tmp_path / "fem.yaml"
    p.write_text("material: {rho: 2400, E: 20e9, nu: 0.18}\nmesh: {h: 1.0e-3}\n")
    assert main(["validate", str(p)]) == 0
    out = capsys.readouterr().out
    full = resolve(load(p))
    full.pop("material_derived")
    assert C.load_yaml(out) == full
    assert "h: 0.001  # default: " in out and "derived from material" in out
    assert main(["validate", str(p), "--changed"]) == 0
    assert "safety" not in capsys.readouterr().out


def test_annotated_yaml_round_trips_awkward_values():
    cfg = {"a": 1.0, "b": 1e-5, "c": 2e10, "d": "off", "e": None, "f": [0.0, -10.0], "g": True,
           "h": [{"x": 1, "y": {"z": "yes"}}], "i": 0.1 + 0.2, "j": {}}
    assert C.load_yaml(C.annotated_yaml(cfg, {})) == cfg


# --------------------------------------------------------------------------- placeholders
def test_paper_placeholders_are_marked_and_found():
    found = []
    raw = C.load_file(ROOT / "config" / "paper" / "fig08.yaml", C.package_schema("dem"), placeholders=found)
    paths = {p for p, _, _ in found}
    assert paths == {"bonds.alpha", "material.density"}
    assert type(raw["bonds"]["alpha"]) is float and type(raw["material"]["density"]) is float


def test_a_placeholder_replaced_by_the_including_file_is_not_reported(tmp_path):
    (tmp_path / "base.yaml").write_text("placeholders: [bonds.alpha]\nbonds: {alpha: 0.42, poisson: 0.2}\n")
    (tmp_path / "top.yaml").write_text("include: base.yaml\nbonds: {alpha: 0.5}\n")
    found = []
    assert C.load_file(tmp_path / "top.yaml", placeholders=found)["bonds"] == {"alpha": 0.5, "poisson": 0.2}
    assert found == []
    found = []
    assert C.load_file(tmp_path / "base.yaml", placeholders=found)["bonds"] == {"alpha": 0.42, "poisson": 0.2}
    assert found == [("bonds.alpha", 0.42, str(tmp_path / "base.yaml"))]
    for marks in ("[bonds.modulus]", "[bonds]", "bonds.alpha"):
        (tmp_path / "bad.yaml").write_text(f"placeholders: {marks}\nbonds: {{alpha: 0.42}}\n")
        with pytest.raises(ConfigError, match="bad.yaml: placeholders"):
            C.load_file(tmp_path / "bad.yaml")


def test_validate_warns_about_the_paper_placeholders(capsys):
    from dem.cli import main
    fig08 = str(ROOT / "config" / "paper" / "fig08.yaml")
    assert main(["validate", fig08, "--changed"]) == 0
    cap = capsys.readouterr()
    assert "density: 27400.0  # default: 2400.0; placeholder (not calibrated)" in cap.out
    assert "warning: material.density = 27400.0 and bonds.alpha = 0.42 are placeholders" in cap.err
    assert "--calibration results/paper/calibration.json" in cap.err
    assert main(["validate", fig08, "--set", "bonds.alpha=0.5", "--set", "material.density=2400"]) == 0
    assert "placeholder" not in capsys.readouterr().err


def _placeholder_config(tmp_path):
    cfg = json.loads(json.dumps(HEX))
    cfg["bonds"]["alpha"] = 0.42
    cfg["material"] = {"density": 27400.0}
    cfg["placeholders"] = ["bonds.alpha", "material.density"]
    p = tmp_path / "run.yaml"
    p.write_text(yaml.safe_dump(cfg))
    (tmp_path / "calibration.json").write_text(json.dumps(CAL))
    return p, tmp_path / "calibration.json"


def test_run_warns_without_calibration_and_records_it(tmp_path, capsys):
    from dem.cli import main
    p, _ = _placeholder_config(tmp_path)
    out = tmp_path / "run.nc"
    assert main(["run", str(p), "-o", str(out), "-q"]) == 0
    assert "are placeholders" in capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        assert "are placeholders" in json.loads(ds.attrs["warnings"])[0]
        assert "calibration" not in ds.attrs


@pytest.mark.parametrize("route, alpha, rho", [(None, 0.414, 18600.0), ("one_parameter", 0.11, 2400.0),
                                               ("two_parameter", 0.9, 30000.0)])
def test_run_with_calibration_applies_and_records_the_route(tmp_path, capsys, route, alpha, rho):
    from dem.cli import main
    p, cal = _placeholder_config(tmp_path)
    out = tmp_path / "run.nc"
    argv = ["run", str(p), "-o", str(out), "-q", "--calibration", str(cal)] + (["--route", route] if route else [])
    assert main(argv) == 0
    assert "placeholder" not in capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        a = ds.attrs
        assert a["param.bonds.alpha"] == alpha and a["param.material.density"] == rho
        assert a["calibration"] == (route or "admissible") and a["calibration_file"] == str(cal.resolve())
        assert a["calibration_alpha"] == alpha and a["calibration_density"] == rho
        assert len(a["calibration_sha256"]) == 64 and "warnings" not in a


def test_set_wins_over_the_calibration(tmp_path, capsys):
    from dem.cli import main
    p, cal = _placeholder_config(tmp_path)
    assert main(["validate", "--json", str(p), "--calibration", str(cal), "--set", "bonds.alpha=0.3"]) == 0
    cfg = json.loads(capsys.readouterr().out)
    assert cfg["bonds"]["alpha"] == 0.3 and cfg["material"]["density"] == 18600.0


def test_calibration_errors_are_named(tmp_path, capsys):
    from dem.cli import main
    p, cal = _placeholder_config(tmp_path)
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    empty = tmp_path / "empty.json"
    empty.write_text(json.dumps({"estimator": "modal"}))
    neg = tmp_path / "neg.json"
    neg.write_text(json.dumps({"admissible": {"alpha": -1.0, "density": 2400.0}}))
    cases = [(["--calibration", str(tmp_path / "nope.json")], "does not exist"),
             (["--calibration", str(bad)], "not a JSON file"),
             (["--calibration", str(empty)], "no calibration route"),
             (["--calibration", str(neg)], "admissible.alpha = -1.0: must be a positive"),
             (["--calibration", str(cal), "--route", "two_paramter"], "did you mean `two_parameter`"),
             (["--route", "one_parameter"], "given with --calibration FILE")]
    for extra, words in cases:
        out = tmp_path / "run.nc"
        assert main(["run", str(p), "-o", str(out), "-q", *extra]) == 2, extra
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err, err
        assert not out.exists()


def test_the_default_route_is_the_study_headline():
    from dem.cli import HEADLINE_ROUTE
    from study.paper.calibration import HEADLINE_ROUTE as STUDY_HEADLINE
    assert HEADLINE_ROUTE == STUDY_HEADLINE


# --------------------------------------------------------------------------- stop
def test_stop_with_nothing_running_is_a_named_error(tmp_path, capsys):
    from study.cli import main
    assert main(["stop", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no snakemake process runs in" in err and str(tmp_path) in err


def test_homogenise_records_the_calibration(tmp_path, capsys):
    from dem.cli import main
    p, cal = _placeholder_config(tmp_path)
    out = tmp_path / "moduli.nc"
    assert main(["homogenise", str(p), "-o", str(out), "--calibration", str(cal)]) == 0
    with xr.open_dataset(out) as ds:
        assert ds.attrs["calibration"] == "admissible" and ds.attrs["calibration_density"] == 18600.0
