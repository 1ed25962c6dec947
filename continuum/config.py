"""Run configuration: JSON-schema validation, defaults, YAML loading.

The schema (``continuum/schemas/run.json``) is the single source of the
defaults. :func:`resolve` validates a user mapping, fills the defaults and adds
the derived material constants; every failure is a :class:`ConfigError` whose
message names the field path (``mesh.h``), the value and what is allowed.
"""
from __future__ import annotations

import copy
import json
import math
from functools import lru_cache
from importlib import resources
from pathlib import Path

import jsonschema
import numpy as np
import yaml

from dem.config import YamlLoader
from dem.provenance import flatten  # noqa: F401  (re-exported: one flatten for dem and continuum)

from . import elastic
from .errors import ConfigError

__all__ = ["ConfigError", "schema", "defaults", "resolve", "load", "load_yaml", "flatten"]

PARAMETRISATIONS = (("lam", "mu"), ("E", "nu"), ("M", "nu"))


@lru_cache(maxsize=1)
def _schema_text() -> str:
    return resources.files("continuum").joinpath("schemas/run.json").read_text()


def schema() -> dict:
    """The run schema as a fresh dict."""
    return json.loads(_schema_text())


def _fill(node: dict, sch: dict) -> dict:
    for key, sub in sch.get("properties", {}).items():
        if key not in node and "default" in sub:
            node[key] = copy.deepcopy(sub["default"])
        if isinstance(node.get(key), dict) and sub.get("type") == "object":
            _fill(node[key], sub)
    return node


def defaults() -> dict:
    """All defaulted fields (``material`` has no default and must be given)."""
    return _fill({}, schema())


def _path(parts) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<config>"


def _sub_schema(sch: dict, parts) -> dict:
    for p in parts:
        if isinstance(p, int):
            sch = sch.get("items", {})
        else:
            sch = sch.get("properties", {}).get(p, {})
    return sch


def _describe(err: jsonschema.ValidationError, sch: dict) -> ConfigError:
    parts = list(err.absolute_path)
    v, val = err.validator, err.validator_value
    if v == "additionalProperties":
        extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
        allowed = sorted(err.schema.get("properties", {}))
        return ConfigError(_path(parts + [extra[0]]), err.instance[extra[0]],
                           f"absent: unknown field; allowed fields here are {allowed}")
    if v == "required":
        missing = [k for k in val if k not in err.instance][0]
        desc = _sub_schema(sch, parts + [missing]).get("description", "given")
        return ConfigError(_path(parts + [missing]), None, f"given (required): {desc}")
    desc = _sub_schema(sch, parts).get("description")
    why = {
        "type": f"of JSON type {val}",
        "exclusiveMinimum": f"> {val}",
        "minimum": f">= {val}",
        "exclusiveMaximum": f"< {val}",
        "maximum": f"<= {val}",
        "enum": f"one of {val}",
        "minItems": f"a list of at least {val} items",
        "maxItems": f"a list of at most {val} items",
    }.get(v, err.message)
    return ConfigError(_path(parts), err.instance, why + (f" ({desc})" if desc else ""))


def _check_finite(node, parts=()):
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, parts + (k,))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            _check_finite(v, parts + (i,))
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(_path(parts), node, "a finite number")


def _validate(cfg, sch):
    validator = jsonschema.Draft202012Validator(sch)
    errors = sorted(validator.iter_errors(cfg), key=lambda e: (len(e.absolute_path), list(map(str, e.absolute_path))))
    if errors:
        # the deepest error is the most specific one (an 'if/then' failure sits on its parent)
        best = max(errors, key=lambda e: len(e.absolute_path))
        raise _describe(best, sch) from None


def _material(mat: dict) -> dict:
    keys = set(mat) - {"rho"}
    match = [p for p in PARAMETRISATIONS if keys == set(p)]
    if not match:
        raise ConfigError("material", {k: mat[k] for k in sorted(keys)},
                          "rho plus exactly one of (lam, mu), (E, nu), (M, nu)")
    p = match[0]
    if p == ("lam", "mu"):
        lam, mu = float(mat["lam"]), float(mat["mu"])
    elif p == ("E", "nu"):
        lam, mu = elastic.lame_from_E_nu(mat["E"], mat["nu"])
    else:
        M, nu = float(mat["M"]), float(mat["nu"])
        mu = M * (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
        lam = M * nu / (1.0 - nu)
    if not lam + 2.0 * mu / 3.0 > 0:
        raise ConfigError("material.lam", mat.get("lam"), f"> -2 mu / 3 = {-2 * mu / 3:.6g} Pa "
                          "(positive bulk modulus, -1 < nu < 0.5)")
    E, nu = elastic.E_nu_from_lame(lam, mu)
    return {"rho": float(mat["rho"]), "lam": float(lam), "mu": float(mu), "E": float(E),
            "nu": float(nu), "M": float(elastic.p_wave_modulus(lam, mu)), "given": list(p)}


def resolve(cfg: dict | None) -> dict:
    """Validated config with defaults filled; adds ``material_derived``.

    Raises ConfigError naming the offending field.
    """
    if cfg is None:
        cfg = {}
    if not isinstance(cfg, dict):
        raise ConfigError("<config>", type(cfg).__name__, "a mapping of sections (see continuum/schemas/run.json)")
    sch = schema()
    cfg = copy.deepcopy(cfg)
    _check_finite(cfg)
    _validate(cfg, sch)
    cfg = _fill(cfg, sch)
    _validate(cfg, sch)
    W, L = cfg["geometry"]["W"], cfg["geometry"]["L"]
    from .mesh import validate_h
    validate_h(cfg["mesh"]["h"], W, L)
    derived = _material(cfg["material"])

    drv = cfg["drive"]
    if drv["shape"] == "table":
        t = np.asarray(drv["t"], float)
        if len(drv["values"]) != t.size:
            raise ConfigError("drive.values", drv["values"],
                              f"one [vx, vy, omega] row per breakpoint ({t.size} in drive.t)")
        if np.any(np.diff(t) < 0):
            raise ConfigError("drive.t", drv["t"], "a non-decreasing list of times in s")
        vx = np.asarray(drv["values"], float)[:, 0]
    else:
        vx = np.array([drv["velocity"][0]])
    if cfg["boundary"]["lateral"] == "rollers" and np.any(vx != 0):
        raise ConfigError("drive.velocity" if drv["shape"] != "table" else "drive.values",
                          drv["velocity"] if drv["shape"] != "table" else drv["values"],
                          "vx = 0 when boundary.lateral is 'rollers' (u_x = 0 on the sides); "
                          "use boundary.lateral: periodic for a horizontal drive")

    t_end = cfg["time"]["t_end"]
    iv = cfg["output"]["interval"]
    if iv is not None and iv > t_end:
        raise ConfigError("output.interval", iv, f"at most time.t_end = {t_end!r} s")
    for i, ts in enumerate(cfg["snapshots"]["times"]):
        if ts > t_end * (1 + 1e-12):
            raise ConfigError(f"snapshots.times[{i}]", ts, f"in [0, time.t_end = {t_end!r}] s")

    bands = cfg["regions"]["bands"]
    if bands is not None:
        for i, (lo, hi) in enumerate(bands):
            if not (0.0 <= lo <= hi <= L):
                raise ConfigError(f"regions.bands[{i}]", [lo, hi], f"[y_lo, y_hi] with 0 <= y_lo <= y_hi <= L = {L!r} m")
    cfg["material_derived"] = derived
    return cfg


# ------------------------------------------------------------------ YAML

def load_yaml(text: str) -> dict:
    try:
        data = yaml.load(text, Loader=YamlLoader)
    except yaml.YAMLError as exc:
        raise ConfigError("<config>", "unparsable YAML", f"valid YAML ({exc})") from None
    return {} if data is None else data


def load(path) -> dict:
    """Read a YAML (or JSON) config file; not yet validated (see :func:`resolve`)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as exc:
        raise ConfigError("<config file>", str(path), f"a readable file ({exc.strerror})") from None
    return load_yaml(text)
