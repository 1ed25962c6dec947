"""Run configuration: defaults, YAML loading and schema validation with named errors.

All values are SI. ``resolve(cfg)`` deep-merges a user mapping over DEFAULTS and
validates it against ``dem/schemas/run.json``; errors name the field, the value and
what is allowed.
"""
from __future__ import annotations

import copy
import json
import re
from importlib import resources
from pathlib import Path

import jsonschema
import yaml

DEFAULTS = {
    "name": "run",
    "seed": 0,
    "assembly": {"source": "random", "random": {}},
    "material": {"density": 2400.0},
    "bonds": {"cutoff_gap": 2.5e-4, "pairs": None, "alpha": 0.9, "intact_fraction": 0.95,
              "modulus": 2.0e10, "poisson": 0.18, "surface_energy": 1.0, "fracture": "off",
              "growth_increment": 0.02},
    "contacts": {"enabled": True, "normal_stiffness": None, "shear_stiffness": None,
                 "friction": 0.5, "capacity": 8},
    "damping": {"type": "none", "ratio": 0.05, "frequency": 2.0e4, "mode": "both",
                "local": 0.7},
    "drive": [{"name": "bottom", "select": {"lowest": 20}, "components": ["vx", "vy", "omega"],
               "history": {"shape": "square", "velocity": [0.0, -10.0], "duration": 1.0e-5}}],
    "gravity": [0.0, 0.0],
    "time": {"t_end": 2.0e-4, "dt": None, "safety": 0.5},
    "output": {"interval": 1.0e-7, "snapshots": [],
               "regions": {"n": 6, "thickness": 4.0e-3, "bands": None}, "progress": True},
}


class YamlLoader(yaml.SafeLoader):
    """SafeLoader that reads ``35e-3``, ``1e5`` and ``-.5`` as floats (YAML 1.2 style).

    PyYAML follows YAML 1.1, where a float needs a dot (``1e-5`` and ``5.5e10`` would
    be strings). Shared by the ``dem`` and ``continuum`` config readers.
    """


YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)
                 |[-+]?(?:[0-9][0-9_]*)\.[0-9_]*
                 |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


class ConfigError(ValueError):
    """A configuration value is missing, of the wrong type, or out of range."""


def _schema():
    return json.loads(resources.files("dem").joinpath("schemas/run.json").read_text())


def merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, val in (over or {}).items():
        if isinstance(val, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], val)
        else:
            out[key] = copy.deepcopy(val)
    return out


def _lists(obj):
    """Tuples (and numpy arrays) from the Python API become lists, as YAML gives them."""
    if isinstance(obj, dict):
        return {k: _lists(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_lists(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):
        return _lists(obj.tolist())
    return obj


def _normalise(cfg: dict) -> dict:
    cfg = _lists(cfg)
    # YAML 1.1 reads a bare `off` as False; the field means the string "off".
    bonds = cfg.get("bonds")
    if isinstance(bonds, dict) and bonds.get("fracture") is False:
        bonds["fracture"] = "off"
    return cfg


def _describe(err: jsonschema.ValidationError) -> str:
    field = ".".join(str(p) for p in err.absolute_path) or "<top level>"
    allowed = err.schema.get("description") if isinstance(err.schema, dict) else None
    if err.validator == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        known = ", ".join(sorted(err.schema.get("properties", {})))
        return f"config field {field}: unknown key(s) {extra}; allowed keys: {known}"
    if err.validator == "enum":
        return f"config field {field} = {err.instance!r}: allowed values are {err.validator_value}"
    msg = f"config field {field} = {err.instance!r}: {err.message}"
    return msg + (f" (expected: {allowed})" if allowed else "")


def validate(cfg: dict, schema: dict | None = None) -> dict:
    schema = schema or _schema()
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
    if errors:
        shown = "; ".join(_describe(e) for e in errors[:5])
        more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
        raise ConfigError(shown + more)
    return cfg


def resolve(cfg: dict | None = None) -> dict:
    """Defaults + user values, validated. The result is the full parameter record."""
    if cfg is not None and not isinstance(cfg, dict):
        raise ConfigError(f"config must be a mapping, got {type(cfg).__name__}")
    user = _normalise(copy.deepcopy(cfg or {}))
    validate(user)                    # catch unknown keys before merging hides them
    full = merge(DEFAULTS, user)
    if "drive" in user:
        full["drive"] = [merge(DEFAULTS["drive"][0], d) for d in user["drive"]]
    validate(full)
    return full


def load_raw(path, _seen=()) -> dict:
    """Read a YAML config; an ``include: other.yaml`` key (relative to this file) is read
    first and this file's values are merged over it."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"config file {path} does not exist")
    if path.resolve() in _seen:
        raise ConfigError(f"config file {path}: include loop")
    try:
        data = yaml.load(path.read_text(), Loader=YamlLoader) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"config file {path} is not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path}: top level must be a mapping")
    inc = data.pop("include", None)
    if inc is not None:
        if not isinstance(inc, str):
            raise ConfigError(f"config field include = {inc!r} in {path}: must be a file name")
        data = merge(load_raw(path.parent / inc, _seen + (path.resolve(),)), data)
    return data


def load(path) -> dict:
    """Read a YAML config file (following ``include``) and resolve it."""
    return resolve(load_raw(path))
