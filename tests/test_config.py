"""One config philosophy: schema defaults, include, relative paths, --set overrides, docs."""
import json
import os
from pathlib import Path

import numpy as np
import pytest
import yaml

from common import config as C
from common.errors import ConfigError
from dem import config as dcfg
from dem.simulate import build

ROOT = Path(__file__).resolve().parent.parent
HEX = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4}, "time": {"t_end": 2.0e-5},
       "output": {"interval": 1.0e-6, "progress": False}}


def _leaves(sch, root, prefix=""):
    s = C._deref(sch, root)
    props = s.get("properties")
    if props:
        for k, sub in props.items():
            yield from _leaves(sub, root, f"{prefix}.{k}" if prefix else k)
        return
    items = C._deref(s.get("items", {}), root)
    if items.get("properties"):
        yield from _leaves(items, root, prefix + "[]")
    yield prefix, s


# --- the schema is the one home of the defaults ------------------------------------------------
def test_dem_defaults_come_from_the_schema_only():
    assert not hasattr(dcfg, "DEFAULTS")
    sch = dcfg.schema()
    full = dcfg.resolve({})
    for path, s in _leaves(sch, sch):
        if "default" in s and "[]" not in path:
            node = full
            for part in path.split("."):
                node = node[part]
            assert node == s["default"], path
    assert full["bonds"]["modulus"] == 2.0e10 and full["material"]["density"] == 2400.0
    assert dcfg.resolve(full) == full                           # resolving is idempotent


@pytest.mark.parametrize("which", ["dem", "continuum"])
def test_every_field_is_described(which):
    sch = dcfg.schema() if which == "dem" else __import__("continuum.config").config.schema()
    missing = [p for p, s in _leaves(sch, sch) if p and not s.get("description")
               and p not in ("drive[].history",)]
    assert missing == []


def test_docs_parameter_table_is_the_schema():
    text = (ROOT / "docs" / "dem.md").read_text()
    table = text.split("<!-- schema-table:begin -->\n")[1].split("<!-- schema-table:end -->")[0]
    assert table == C.markdown_table(dcfg.schema())
    assert "| `bonds.modulus` | number > 0, ≤ 1e+13 | `2e+10` |" in table


def test_one_config_error_class():
    import continuum
    import continuum.config
    assert continuum.ConfigError is ConfigError is continuum.config.ConfigError
    assert issubclass(ConfigError, ValueError)


# --- the y_below bug -------------------------------------------------------------------------
def test_drive_y_below_selects_by_height_not_the_default_lowest_20():
    """A drive with y_below must drive the discs below that height; the default drive's
    `lowest: 20` used to be merged into it and won."""
    y_cut = 2.5e-3
    cfg = {**HEX, "drive": [{"select": {"y_below": y_cut}}]}
    assert dcfg.resolve(cfg)["drive"][0]["select"] == {"y_below": y_cut}
    model, state = build(cfg)
    want = np.flatnonzero(state.pos[:, 1] < y_cut)
    assert 0 < want.size != 20
    np.testing.assert_array_equal(np.flatnonzero(model.driven >= 0), want)


def test_drive_entries_get_item_defaults_not_the_default_drive():
    d = dcfg.resolve({"drive": [{"select": {"ids": [0, 1]}}]})["drive"][0]
    assert d["select"] == {"ids": [0, 1]}
    assert d["components"] == ["vx", "vy", "omega"]
    assert d["history"]["shape"] == "square" and d["history"]["velocity"] == [0.0, -10.0]
    assert "name" not in d


# --- YAML -------------------------------------------------------------------------------------
def test_yaml_floats_duplicates_and_empty(tmp_path):
    assert C.load_yaml("a: 1e-5\nb: -.5\nc: 3\n") == {"a": 1e-5, "b": -0.5, "c": 3}
    with pytest.raises(ConfigError, match=r"line 3.*duplicate key 'alpha' \(first on line 2\)"):
        C.load_yaml("bonds:\n  alpha: 0.5\n  alpha: 0.7\n", "x.yaml")
    p = tmp_path / "empty.yaml"
    p.write_text("# nothing\n")
    with pytest.raises(ConfigError, match="empty.yaml is empty"):
        dcfg.load(p)
    (tmp_path / "braces.yaml").write_text("{}\n")
    assert dcfg.load(tmp_path / "braces.yaml") == dcfg.resolve({})


# --- include and relative paths ---------------------------------------------------------------
def test_dem_include_list_loop_and_relative_csv_path(tmp_path, monkeypatch):
    from dem.assembly import hex_lattice, write_csv
    sub = tmp_path / "cfgs"
    (sub / "data").mkdir(parents=True)
    write_csv(hex_lattice(6, 4, 1e-3, 1e-4), sub / "data" / "a.csv")
    (sub / "asm.yaml").write_text("assembly: {source: csv, csv: {path: data/a.csv}}\n")
    (sub / "bonds.yaml").write_text("bonds: {modulus: 5.5e10, alpha: 0.5}\n")
    (sub / "top.yaml").write_text("include: [asm.yaml, bonds.yaml]\nbonds: {alpha: 0.7}\n")
    monkeypatch.chdir(tmp_path.parent)                 # not the config's folder
    cfg = dcfg.load(sub / "top.yaml")
    assert cfg["bonds"]["modulus"] == 5.5e10 and cfg["bonds"]["alpha"] == 0.7
    assert Path(cfg["assembly"]["csv"]["path"]) == sub / "data" / "a.csv"
    model, _ = build({**cfg, "drive": [{"select": {"lowest": 3}}], "output": {"progress": False}})
    assert model.radius.size == 24
    (sub / "loop.yaml").write_text("include: loop2.yaml\n")
    (sub / "loop2.yaml").write_text("include: loop.yaml\n")
    with pytest.raises(ConfigError, match="include loop"):
        dcfg.load(sub / "loop.yaml")


def test_continuum_include(tmp_path):
    from continuum import config as fcfg
    (tmp_path / "mat.yaml").write_text("material: {rho: 2400, E: 20e9, nu: 0.18}\n")
    (tmp_path / "run.yaml").write_text("include: mat.yaml\nmesh: {h: 1e-3}\n")
    cfg = fcfg.resolve(fcfg.load(tmp_path / "run.yaml"))
    assert cfg["material"]["E"] == 20e9 and cfg["mesh"]["h"] == 1e-3


def test_workflow_config_include(tmp_path):
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base))
    top = tmp_path / "top.yaml"
    top.write_text("include: base.yaml\nseeds: [7]\n")
    snake_config = {"include": "base.yaml", "seeds": [7], "figures": [8]}   # as Snakemake has it (+ --config)
    out = C.with_includes(snake_config, [str(top)])
    assert out["seeds"] == [7] and out["figures"] == [8] and out["estimator"] == base["estimator"]
    assert "include" not in out
    sch = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
    C.validate(out, sch)


# --- --set overrides --------------------------------------------------------------------------
def test_parse_override_reads_yaml_values():
    assert C.parse_override("bonds.alpha=0.5") == ("bonds.alpha", 0.5)
    assert C.parse_override("seeds=[0, 1, 2]") == ("seeds", [0, 1, 2])
    assert C.parse_override("time.dt=null") == ("time.dt", None)
    assert C.parse_override("bonds.modulus=2e10") == ("bonds.modulus", 2e10)
    with pytest.raises(ConfigError, match="dotted.path=value"):
        C.parse_override("bonds.alpha")


def test_set_dotted_validates_the_path_against_the_schema():
    sch = dcfg.schema()
    cfg = C.set_dotted({}, "bonds.alpha", 0.5, sch)
    assert cfg == {"bonds": {"alpha": 0.5}}
    with pytest.raises(ConfigError, match=r"unknown field 'alpah' in bonds; allowed keys there are "
                                          r"\['alpha', 'cutoff_gap'"):
        C.set_dotted({}, "bonds.alpah", 0.5, sch)
    with pytest.raises(ConfigError, match=r"allowed keys there are \['assembly', 'bonds'"):
        C.set_dotted({}, "bond.alpha", 0.5, sch)
    full = dcfg.resolve({})
    C.set_dotted(full, "drive.0.select", {"y_below": 1e-3}, sch)
    C.set_dotted(full, "drive[0].history.duration", 5e-5, sch)
    assert full["drive"][0]["select"] == {"y_below": 1e-3}
    assert full["drive"][0]["history"]["duration"] == 5e-5
    with pytest.raises(ConfigError, match="index 3 but drive has 1 item"):
        C.set_dotted(full, "drive.3.name", "x", sch)


def test_dem_cli_set_overrides_and_records_them(tmp_path, capsys):
    from dem.cli import main
    p = tmp_path / "run.yaml"
    p.write_text(yaml.safe_dump(HEX))
    assert main(["validate", "--json", str(p), "--set", "bonds.alpha=0.5", "--set", "seed=3"]) == 0
    cfg = json.loads(capsys.readouterr().out)
    assert cfg["bonds"]["alpha"] == 0.5 and cfg["seed"] == 3
    assert main(["validate", str(p), "--set", "bonds.alhpa=0.5"]) == 2
    err = capsys.readouterr().err
    assert "bonds.alhpa" in err and "'alpha'" in err and "Traceback" not in err
    assert main(["validate", str(p), "--set", "bonds.alpha=2"]) == 2
    assert "bonds.alpha = 2: must be <= 1" in capsys.readouterr().err


def test_continuum_cli_set(tmp_path, capsys):
    from continuum.cli import main
    p = tmp_path / "fem.yaml"
    p.write_text("material: {rho: 2400, E: 20e9, nu: 0.18}\n")
    assert main(["validate", "--json", str(p), "--set", "mesh.h=1e-3"]) == 0
    assert json.loads(capsys.readouterr().out)["mesh"]["h"] == 1e-3
    assert main(["validate", str(p), "--set", "mesh.size=1e-3"]) == 2
    assert "allowed keys there are ['h']" in capsys.readouterr().err


def test_relative_path_kept_for_python_dicts(tmp_path, monkeypatch):
    """A path in a Python mapping (not a file) stays relative to the working directory."""
    monkeypatch.chdir(tmp_path)
    cfg = dcfg.resolve({"assembly": {"source": "csv", "csv": {"path": "a.csv"}}})
    assert cfg["assembly"]["csv"]["path"] == "a.csv"
    assert os.getcwd() == str(tmp_path)


# --- the package layers ------------------------------------------------------------------------
@pytest.mark.parametrize("package, forbidden", [
    ("common", {"dem", "continuum", "study"}),
    ("dem", {"continuum", "study"}),
    ("continuum", {"dem", "study"}),
])
def test_package_layers(package, forbidden):
    """common is the base; dem and continuum import neither each other nor the study layer."""
    import ast
    bad = []
    for f in sorted((ROOT / package).rglob("*.py")):
        for node in ast.walk(ast.parse(f.read_text())):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            bad += [f"{f.relative_to(ROOT)}: {n}" for n in names if n.split(".")[0] in forbidden]
    assert bad == []
