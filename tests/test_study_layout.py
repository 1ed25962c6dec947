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
