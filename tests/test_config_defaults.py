"""Defaults only in schemas: the rules read the validated, filled config and hold no literal
fallback of their own; the FEM reads its defaults from its schema."""
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
WF_SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"

# `.get("key", <literal>)`: a number, string, list, mapping, True/False/None as the fallback
_LITERAL_GET = re.compile(r"""\.get\(\s*["'][^"']*["']\s*,\s*(?:[-+.\d\[{"']|True\b|False\b|None\b)""")

# the fields whose fallbacks were typed into the rules, with the schema's default
FORMER_LITERALS = {
    ("calibration", "alpha_bounds"): [0.02, 1.0],
    ("calibration", "bootstrap"): 2000,
    ("calibration", "bootstrap_seed"): 0,
    ("continuum", "enabled"): True,
    ("continuum", "mesh_size"): 5e-4,
    ("snapshot_seed",): None,                 # null: the first of seeds (common.smk)
    ("size_convergence", "full"): "config/size_full.yaml",
    ("paper_sweeps",): [],
    ("sweeps",): [],
}
# a user config with the required fields only
REQUIRED = {"results": "res", "seeds": [0, 1], "calibration_seeds": [0, 1], "validation_seeds": [2, 3],
            "estimator": "modal", "figures": [8, 11, 12], "calibrations": ["admissible"],
            "paper_configs": str(ROOT / "config" / "paper")}


def _workflow_files():
    return sorted((ROOT / "workflow" / "rules").glob("*.smk")) + [ROOT / "Snakefile"]


def test_no_literal_fallback_in_the_rules():
    found = [f"{p.relative_to(ROOT)}:{n}: {line.strip()}"
             for p in _workflow_files()
             for n, line in enumerate(p.read_text().splitlines(), 1) if _LITERAL_GET.search(line)]
    assert not found, "defaults belong in workflow/schemas/config.schema.yaml:\n" + "\n".join(found)


def test_the_pattern_catches_literal_fallbacks():
    for text in ('config.get("mesh_size", 5e-4)', "BOOT.get('bootstrap', 2000)", 'x.get("a", [0.02, 1.0])',
                 'c.get("continuum", {})', 'c.get("enabled", True)', 's.get("full", "config/x.yaml")'):
        assert _LITERAL_GET.search(text), text
    for text in ('config["calibration"]["bootstrap"]', 'spec.get("calibration") or CALS[0]',
                 'spec.get("alpha") is not None'):
        assert not _LITERAL_GET.search(text), text


def test_schema_fills_every_former_literal_from_an_empty_user_config():
    """Snakemake's validate (the Snakefile's, set_default=True) fills nested defaults only
    under a parent that exists: every parent of a defaulted field has ``default: {}``."""
    from snakemake.utils import validate
    cfg = json.loads(json.dumps(REQUIRED))
    validate(cfg, str(WF_SCHEMA))
    for path, want in FORMER_LITERALS.items():
        node = cfg
        for key in path:
            node = node[key]
        assert node == want, (path, node)
    sch = yaml.safe_load(WF_SCHEMA.read_text())
    for path in FORMER_LITERALS:
        sub = sch
        for key in path:
            sub = sub["properties"][key]
            assert "default" in sub, f"{'.'.join(path)}: {key} has no schema default"
            assert sub.get("description"), f"{key}: no description"


def test_the_rules_read_the_schema_defaults(tmp_path):
    """The workflow used as a module with the required fields only (no config/config.yaml):
    the rules' params come from the schema's defaults."""
    out = tmp_path / "params.json"
    (tmp_path / "Snakefile").write_text(f"""
import json
module bondwave:
    snakefile: {str(ROOT / "Snakefile")!r}
    config: {REQUIRED!r}

use rule * from bondwave as bw_*

json.dump({{"bounds": list(rules.bw_calibrate.params.bounds), "mesh_h": rules.bw_fem_run.params.mesh_h,
           "n_boot": [rules.bw_predictions.params.n_boot, rules.bw_table.params.n_boot],
           "boot_seed": [rules.bw_predictions.params.boot_seed, rules.bw_table.params.boot_seed],
           "snapshot": rules.bw_assembly_figures.input.csv,
           "size_full": dict(rules.bw_size_convergence_full.params.spec),
           "all": list(rules.bw_all.input)}}, open({str(out)!r}, "w"))
""")
    r = subprocess.run([str(SNAKEMAKE), "-n", "--quiet", "rules", "--cores", "1"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    p = json.loads(out.read_text())
    assert p["bounds"] == [0.02, 1.0] and p["mesh_h"] == 5e-4
    assert p["n_boot"] == [2000, 2000] and p["boot_seed"] == [0, 0]
    assert p["snapshot"].endswith("assemblies/seed0.csv")               # the first of seeds
    full = yaml.safe_load((ROOT / "config" / "size_full.yaml").read_text())["size_convergence"]
    assert p["size_full"]["lengths"] == full["lengths"]                 # size_convergence.full's file
    assert any(f.endswith("continuum/comparison.csv") for f in p["all"])   # continuum.enabled


@pytest.mark.parametrize("name, module, attr, path", [
    ("h", "continuum.mesh", "DEFAULT_H", ("mesh", "h")),
    ("safety", "continuum.solver", "DEFAULT_SAFETY", ("time", "safety")),
])
def test_fem_defaults_come_from_its_schema(name, module, attr, path):
    import importlib

    from continuum import config as fcfg
    node = fcfg.schema()
    for key in path:
        node = node["properties"][key]
    assert getattr(importlib.import_module(module), attr) == node["default"]
    src = (ROOT / (module.replace(".", "/") + ".py")).read_text()
    assert not re.search(rf"^{attr}\s*=\s*[-+.\d]", src, re.M), f"{attr} typed in {module}"


def test_every_object_with_defaulted_fields_has_a_default_itself():
    """Snakemake's validate (jsonschema) fills a nested default only when its parent exists, so
    in the study schema each object holding a defaulted field is defaulted too (``default: {}``).
    (The sweep schema is filled by study.pipeline.sweeps, which makes the missing objects itself.)"""
    def walk(node, path):
        for key, sub in (node.get("properties") or {}).items():
            if sub.get("type") == "object":
                inner = any("default" in s for s in (sub.get("properties") or {}).values())
                assert not inner or "default" in sub, f"{'.'.join(path + [key])}: no default {{}}"
                walk(sub, path + [key])
    walk(yaml.safe_load(WF_SCHEMA.read_text()), [])
