"""Sweeps declared in config files: a grid or an explicit list of points over run parameters
named by their dotted config path, times a list of seeds.

A sweep file (``config/sweeps/*.yaml``, schema ``workflow/schemas/sweep.schema.yaml``)::

    name: microstructure           # results/<name>/
    base: ../paper/fig08.yaml      # the run config every point starts from (relative to this file)
    grid:                          # or  points: [{bonds.modulus: 1.0e10, ...}, ...]
      bonds.cutoff_gap: [1.25e-4, 2.5e-4]
      bonds.modulus: [1.0e10, 2.0e10]
    seeds: [0, 1, 2, 3, 4]
    alpha_rho: {source: fixed, alpha: 0.98, density: 27400.0}   # or {source: calibration, route: two_parameter}

:func:`load` validates everything before any job starts: the file against its schema, every
path against the DEM run schema (a misspelled path is a :class:`SweepError` naming it and the
allowed names), and every point's full run config (an impossible value is the DEM's
``ConfigError`` naming the field, prefixed with the point). A point's config is
base <- alpha/rho (fixed or calibrated) <- swept values <- seed: a swept ``bonds.alpha`` or
``material.density`` wins over the calibration (the alpha scan sweeps alpha at the calibrated
density).
"""
from __future__ import annotations

import copy
import inspect
import itertools
import json
from functools import lru_cache
from importlib import resources
from pathlib import Path

import yaml

from common.config import set_dotted

SCHEMA = Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "sweep.schema.yaml"
# Paths that would change what a point *is* rather than a parameter of it.
FORBIDDEN = {"name", "include", "drive", "bonds.pairs", "assembly.source", "assembly.csv.path",
             "output.progress", "output.snapshots"}


class SweepError(ValueError):
    """A sweep file that cannot run: names the file, the field, the value and what is allowed."""


@lru_cache(maxsize=None)
def _run_schema() -> dict:
    return json.loads(resources.files("dem").joinpath("schemas/run.json").read_text())


@lru_cache(maxsize=None)
def _sweep_schema() -> dict:
    return yaml.safe_load(SCHEMA.read_text())


def _random_kwargs() -> set:
    from dem.assembly import random_assembly
    return {p for p in inspect.signature(random_assembly).parameters if p != "seed"}


def _deref(node):
    ref = node.get("$ref")
    if ref:
        node = {**_run_schema()["definitions"][ref.split("/")[-1]], **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def known_path(path: str) -> bool:
    """True if ``path`` names a scalar leaf of the DEM run schema (or a random-assembly
    argument); a numeric component indexes a list (``drive.0.history.duration``)."""
    node = _run_schema()
    keys = path.split(".")
    for depth, k in enumerate(keys):
        node = _deref(node)
        if k.isdigit() and node.get("type") == "array" and isinstance(node.get("items"), dict):
            node = node["items"]
            continue
        props = node.get("properties")
        if props is None or k not in props:
            return False
        node = props[k]
        if keys[:depth + 1] == ["assembly", "random"]:
            rest = keys[depth + 1:]
            return len(rest) == 1 and rest[0] in _random_kwargs()
    node = _deref(node)
    return "properties" not in node and not (node.get("type") == "array" and "properties" in node.get("items", {}))


def allowed_paths() -> list:
    out = []

    def walk(node, prefix):
        props = node.get("properties")
        if props is None:
            out.append(prefix)
            return
        for k, v in props.items():
            p = f"{prefix}.{k}" if prefix else k
            if p == "assembly.random":
                out.extend(f"{p}.{a}" for a in sorted(_random_kwargs()))
            elif p == "drive":
                walk(v["items"], "drive.0")
            else:
                walk(_deref(v), p)
    walk(_run_schema(), "")
    return sorted(p for p in out if p not in FORBIDDEN and p != "seed")


def _unknown_path(path: str) -> str:
    """Why ``path`` is no sweep path: the closest allowed paths (common.config.did_you_mean),
    then the allowed paths of its section (not all ~60 of them)."""
    from common.config import did_you_mean
    allowed = allowed_paths()
    if path in FORBIDDEN:
        why = "a setting that changes what a point is, not a parameter of it (it cannot be swept)"
    else:
        why = "not a run parameter of the DEM schema"
    hint = did_you_mean(path, allowed) if path not in FORBIDDEN else ""
    head = path.split(".")[0]
    near = [p for p in allowed if p.split(".")[0] == head]
    if near:
        listing = f"the paths under {head} are {', '.join(near)}"
    else:
        listing = (f"the sections are {', '.join(sorted({p.split('.')[0] for p in allowed}))}; "
                   "every path: python -m dem schema --markdown, or docs/dem.md")
    return f"{why}; " + (f"{hint} " if hint else "") + listing


def _error(where, field, value, allowed):
    return SweepError(f"sweep {where}: {field} = {value!r}: {allowed}")


def read(path) -> dict:
    """The sweep file as a dict, checked against its schema (no points resolved yet)."""
    path = Path(path)
    if not path.is_file():
        raise SweepError(f"sweep file {path}: not found")
    from common.config import read_text, load_yaml, validate  # YAML 1.2: 1e10 is a number
    from common.errors import ConfigError
    try:                                  # syntax, duplicate keys, not UTF-8: named, no traceback
        raw = load_yaml(read_text(path), str(path))
    except ConfigError as exc:
        raise SweepError(f"sweep {exc}") from None
    raw = {} if raw is None else raw
    try:                                  # the run configs' validator: 6.0 is not an integer
        validate(raw, _sweep_schema())
    except ConfigError as exc:
        raise SweepError(f"sweep {path}: {exc}") from None
    raw = _with_defaults(copy.deepcopy(raw), _sweep_schema())
    raw["_file"] = str(path.resolve())
    base = path.parent / raw["base"]
    if not base.is_file():
        raise _error(path, "base", raw["base"], f"a run config file, relative to the sweep file's "
                     f"folder ({base.resolve()} {'is a directory' if base.is_dir() else 'does not exist'})")
    raw["base"] = str(base.resolve())
    return raw


def _with_defaults(raw: dict, schema: dict) -> dict:
    """Fill the schema's defaults (the one home of every default) into ``raw``."""
    for key, sub in schema.get("properties", {}).items():
        if "default" in sub and key not in raw:
            raw[key] = copy.deepcopy(sub["default"])
        elif sub.get("type") == "object" and "properties" in sub:
            raw[key] = _with_defaults(raw.get(key, {}), sub)
    return raw


def parameters(sweep: dict) -> list:
    """The swept dotted paths, in declaration order."""
    if "grid" in sweep:
        return list(sweep["grid"])
    names = []
    for p in sweep["points"]:
        names += [k for k in p if k not in names]
    return names


def points(sweep: dict) -> list:
    """[{path: value}] of the sweep's points (without the seed), grid order = C order."""
    if "grid" in sweep:
        names = list(sweep["grid"])
        return [dict(zip(names, combo)) for combo in itertools.product(*sweep["grid"].values())]
    names = parameters(sweep)
    out = []
    for k, p in enumerate(sweep["points"]):
        missing = [n for n in names if n not in p]
        if missing:
            raise _error(sweep["_file"], f"points[{k}]", p, f"every point must set {names}; missing {missing}")
        out.append({n: p[n] for n in names})
    return out


def table(sweep: dict) -> list:
    """Every job of the sweep: [{"point": "p0000", "seed": s, path: value, ...}], seeds innermost."""
    rows = []
    for k, (p, s) in enumerate(itertools.product(points(sweep), sweep["seeds"])):
        rows.append({"point": f"p{k:04d}", "seed": int(s), **p})
    return rows


def alpha_rho(sweep: dict, calibration: dict | None = None) -> tuple:
    """(alpha, density) of the sweep: fixed, or a route of a calibration.json."""
    ar = sweep["alpha_rho"]
    if ar["source"] == "fixed":
        return float(ar["alpha"]), float(ar["density"])
    if calibration is None:
        raise SweepError(f"sweep {sweep['_file']}: alpha_rho.source = 'calibration' needs the "
                         "calibration file (results/paper/calibration.json)")
    c = calibration[ar["route"]]
    return float(c["alpha"]), float(c["density"])


class AlphaRhoMismatch(UserWarning):
    """A swept ``bonds.alpha`` meets a disc density calibrated (or fixed) for another alpha."""


def alpha_rho_warning(sweep: dict, alpha: float, rho: float) -> str:
    """The :class:`AlphaRhoMismatch` message of a sweep ('' if none): ``bonds.alpha`` is swept,
    ``material.density`` is not, and some swept alpha differs from the ``alpha`` the density
    ``rho`` belongs to (the calibration route's, or the fixed pair's)."""
    import math
    names = parameters(sweep)
    if "bonds.alpha" not in names or "material.density" in names:
        return ""
    values = sorted({float(p["bonds.alpha"]) for p in points(sweep)})
    other = [a for a in values if not math.isclose(a, float(alpha), rel_tol=1e-9)]
    if not other:
        return ""
    ar = sweep["alpha_rho"]
    how = (f"calibrated by route {ar['route']} (calibration.json)" if ar["source"] == "calibration"
           else "fixed by the sweep's alpha_rho")
    return (f"bonds.alpha is swept ({', '.join(f'{a:g}' for a in values)}) while the disc density stays "
            f"{float(rho):g} kg/m3, {how} for alpha = {float(alpha):g}: at alpha = "
            f"{', '.join(f'{a:g}' for a in other)} the density is not recalibrated, so a speed there "
            "holds a density chosen for another alpha (sweep material.density too, or calibrate per alpha)")


def point_config(sweep: dict, row: dict, alpha: float | None, rho: float | None) -> dict:
    """The raw (unresolved) run config of one job: base <- alpha/rho <- swept values <- seed."""
    from dem.config import load_raw
    raw = copy.deepcopy(load_raw(sweep["base"]))
    if alpha is not None:
        set_dotted(raw, "bonds.alpha", alpha)
    if rho is not None:
        set_dotted(raw, "material.density", rho)
    for name in parameters(sweep):
        set_dotted(raw, name, row[name])
    raw["seed"] = int(row["seed"])
    raw["name"] = f"{sweep['name']}_{row['point']}"
    return raw


def load(path) -> dict:
    """Read and fully validate a sweep file; returns it with ``rows`` (the job table)."""
    from common.errors import ConfigError
    from dem.config import resolve
    sweep = read(path)
    where = sweep["_file"]
    names = parameters(sweep)
    for n in names:
        if n == "seed":
            raise _error(where, "grid/points path", n, "the seeds are given by `seeds:`, not as a path")
        if n in FORBIDDEN or not known_path(n):
            raise _error(where, "grid/points path", n, _unknown_path(n))
    rows = table(sweep)
    fixed = sweep["alpha_rho"]["source"] == "fixed"
    alpha, rho = alpha_rho(sweep) if fixed else (None, None)
    for row in rows:
        try:
            raw = point_config(sweep, row, alpha, rho)
        except (IndexError, KeyError, TypeError, ValueError) as exc:
            raise _error(where, f"point {row['point']}", {n: row[n] for n in names},
                         f"cannot be set on the base config {sweep['base']} ({exc!r}); a list "
                         "index must name an element the base has") from None
        try:
            resolve(raw)
        except ConfigError as exc:
            vals = ", ".join(f"{n} = {row[n]!r}" for n in names)
            raise SweepError(f"sweep {where}: point {row['point']} ({vals}, seed {row['seed']}): "
                             f"{exc}") from None
        rand = raw.get("assembly", {}).get("random") or {}
        for k in ("n", "max_trials", "max_drops_per_disc"):
            v = rand.get(k)
            if v is not None and (not isinstance(v, int) or isinstance(v, bool) or v < 1):
                raise _error(where, f"point {row['point']}: assembly.random.{k}", v, "an integer >= 1")
        for k in ("radius", "length", "width"):
            v = rand.get(k)
            if v is not None and not (isinstance(v, (int, float)) and v > 0):
                raise _error(where, f"point {row['point']}: assembly.random.{k}", v, "a positive length in m")
    sweep["rows"] = rows
    return sweep


def batches(rows: list, size: int) -> list:
    """The job table cut into consecutive batches of ``size`` points: [[row, ...], ...]."""
    return [rows[k:k + size] for k in range(0, len(rows), size)]


def coerce_cli(config: dict, schema: dict) -> dict:
    """Turn ``--config seeds=[0,1,2]`` items (Snakemake passes them as strings) into the
    numbers the schema asks for; anything else is left for the schema to refuse."""
    for key, sub in (schema.get("properties") or {}).items():
        val = config.get(key)
        items = sub.get("items", {}) if isinstance(sub, dict) else {}
        numeric = items.get("type") in ("integer", "number") or (
            "enum" in items and all(isinstance(e, (int, float)) for e in items["enum"]))
        if isinstance(val, list) and numeric:
            out = []
            for v in val:
                if isinstance(v, str):
                    try:
                        v = yaml.safe_load(v)
                    except yaml.YAMLError:
                        pass
                out.append(v)
            config[key] = out
    return config
