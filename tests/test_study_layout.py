"""The study layer's layout: one list of estimators, which the config schemas' lists repeat."""
from pathlib import Path

import yaml

from study.paper.size.dataset import COLUMN_ESTIMATORS
from study.tools.estimators import ESTIMATORS, MODE_ESTIMATORS, RECORD_ESTIMATORS, REGISTRY

ROOT = Path(__file__).resolve().parent.parent
SCHEMAS = ROOT / "workflow" / "schemas"


def test_the_registry_is_the_one_list_and_the_schemas_name_the_same_estimators():
    assert ESTIMATORS == tuple(REGISTRY) == MODE_ESTIMATORS + RECORD_ESTIMATORS
    assert set(REGISTRY.values()) == {"modes", "record"}
    sweep = yaml.safe_load((SCHEMAS / "sweep.schema.yaml").read_text())
    assert sweep["properties"]["estimator"]["enum"] == list(ESTIMATORS)
    cfg = yaml.safe_load((SCHEMAS / "config.schema.yaml").read_text())
    # the calibration's headline is computed from the modes, without time integration
    assert cfg["properties"]["estimator"]["enum"] == list(MODE_ESTIMATORS)
    stop_on = cfg["properties"]["size_convergence"]["properties"]["stop_on"]["items"]["enum"]
    assert stop_on == list(COLUMN_ESTIMATORS) and set(COLUMN_ESTIMATORS) <= set(ESTIMATORS)


STUDY = ROOT / "study"
RANK = {"tools": 0, "paper": 1, "pipeline": 2}


def _study_imports(path):
    """The study modules a file imports (absolute dotted names), also inside functions."""
    import ast
    pkg = ".".join(path.relative_to(ROOT).with_suffix("").parts[:-1]) if path.name != "__init__.py" \
        else ".".join(path.parent.relative_to(ROOT).parts)
    for n in ast.walk(ast.parse(path.read_text())):
        if isinstance(n, ast.ImportFrom):
            mod = n.module or ""
            if n.level:
                base = pkg.split(".")[: len(pkg.split(".")) - (n.level - 1)]
                mod = ".".join(base + ([mod] if mod else []))
            if mod.startswith("study"):
                yield mod
        elif isinstance(n, ast.Import):
            yield from (a.name for a in n.names if a.name.startswith("study"))


def test_tools_import_neither_paper_nor_pipeline_and_paper_does_not_import_pipeline():
    wrong = []
    for f in STUDY.rglob("*.py"):
        kind = f.relative_to(STUDY).parts[0]
        if kind not in RANK:
            continue
        for mod in _study_imports(f):
            p = mod.split(".")
            if len(p) > 1 and p[1] in RANK and RANK[p[1]] > RANK[kind]:
                wrong.append(f"{f.relative_to(ROOT)} imports {mod}")
    assert not wrong, wrong


def test_every_study_module_is_in_the_module_map():
    doc = __import__("study").__doc__
    missing = [str(f.relative_to(ROOT)) for f in STUDY.rglob("*.py")
               if f.name not in ("__init__.py", "__main__.py") and f"``{f.stem}``" not in doc
               and f"``{f.parent.name}/``" not in doc]
    assert not missing, missing
