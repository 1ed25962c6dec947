"""Configs: YAML reading, schema defaults and validation, dotted overrides.

One philosophy for the DEM, FEM and workflow configs:

* the JSON schema is the single source of every default (``default``) and of every
  field's meaning (``description``); :func:`fill_defaults` builds the resolved config
  from it and :func:`markdown_table` documents it;
* :func:`load_file` reads YAML 1.2-style numbers (``1e-5`` is a float), refuses duplicate
  mapping keys, follows ``include: other.yaml`` (this file's values win) and resolves a
  relative path in a field marked ``"format": "path"`` against the folder of the file
  that holds it;
* :func:`validate` refuses NaN/inf and anything the schema forbids with one
  :class:`~common.errors.ConfigError` naming the field, the value and what is allowed (an
  ``integer`` field takes an int: not a bool, and not 6.0, which JSON Schema would accept);
* :func:`parse_override` / :func:`set_dotted` apply ``--set bonds.alpha=0.5`` (the value
  read as YAML) after checking the dotted path against the schema.
"""
from __future__ import annotations

import copy
import difflib
import json
import math
import re
from functools import lru_cache
from importlib import resources
from pathlib import Path

import jsonschema
import yaml

from .errors import ConfigError


@lru_cache(maxsize=None)
def _package_schema_text(package: str) -> str:
    return resources.files(package).joinpath("schemas/run.json").read_text()


def package_schema(package: str) -> dict:
    """A package's run schema (``<package>/schemas/run.json``) as a fresh dict."""
    return json.loads(_package_schema_text(package))

__all__ = ["ConfigError", "YamlLoader", "load_yaml", "load_file", "merge", "fill_defaults",
           "defaults", "validate", "check_finite", "field_path", "sub_schema", "parse_override",
           "set_dotted", "apply_overrides", "markdown_table", "resolve_paths", "workflow_config",
           "suggest", "did_you_mean", "unknown_key", "Placeholder", "find_placeholders", "strip_placeholders",
           "changed_from", "annotated_yaml"]


# --------------------------------------------------------------------------- names
def suggest(name, choices, n: int = 3) -> list:
    """The names in ``choices`` closest to a misspelled ``name`` (``difflib``), best first.

    A dotted name (``bonds.poison``) is compared by its last component with the choices of the
    same section first, then whole (``bond.poisson``), then by its last component with every
    choice's (``poisson`` -> ``bonds.poisson``); finally case and underscores are ignored."""
    name = str(name)
    choices = [str(c) for c in choices]
    parent, _, last = name.rpartition(".")

    def tails(pool):
        groups: dict = {}
        for c in pool:
            groups.setdefault(c.rpartition(".")[2], []).append(c)
        out = []
        for t in difflib.get_close_matches(last, list(groups), n=n, cutoff=0.6):
            out += groups[t]
        return out

    if parent:
        out = tails([c for c in choices if c.rpartition(".")[0] == parent])
        if out:
            return out[:n]
    out = difflib.get_close_matches(name, choices, n=n, cutoff=0.75 if parent else 0.6)
    if not out:
        out = tails(choices)
    if not out:                     # a case slip or a missing separator: Seeds, intactfraction
        low = {c.lower().replace("_", ""): c for c in choices}
        key = name.lower().replace("_", "")
        out = [low[key]] if key in low else []
    return out[:n]


def did_you_mean(name, choices) -> str:
    """``"did you mean `seeds`?"`` (or two or three names), or ``""`` when none is close."""
    close = suggest(name, choices)
    if not close:
        return ""
    names = [f"`{c}`" for c in close]
    return "did you mean " + (names[0] if len(names) == 1 else
                              ", ".join(names[:-1]) + " or " + names[-1]) + "?"


def unknown_key(field: str, value, key, allowed, where: str = "here") -> ConfigError:
    """The one message of an unknown key: the key (as ``field = value``), the closest allowed
    names, then every allowed name at that level. Used for the DEM, FEM and workflow configs,
    ``--set`` paths and sweep paths."""
    hint = did_you_mean(key, allowed)
    allowed = sorted(allowed, key=str)
    return ConfigError(field, value, f"absent: unknown field; allowed fields {where} are {allowed}"
                       + (f"; {hint}" if hint else ""))


# --------------------------------------------------------------------------- YAML
class _DuplicateKey(yaml.MarkedYAMLError):
    pass


class YamlLoader(yaml.SafeLoader):
    """SafeLoader with YAML-1.2 floats (``35e-3``, ``1e5``, ``-.5``) and no duplicate keys.

    PyYAML follows YAML 1.1, where a float needs a dot (``1e-5`` would be a string), and
    lets the last of two equal keys win silently; here a repeated key is an error.
    """

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                continue            # SafeLoader reports unhashable keys itself
            if key in seen:
                raise _DuplicateKey("while reading a mapping", node.start_mark,
                                    f"duplicate key {key!r} (first on line {seen[key] + 1})",
                                    key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


YamlLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)
                 |[-+]?(?:[0-9][0-9_]*)\.[0-9_]*
                 |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                 |[-+]?\.(?:inf|Inf|INF)
                 |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."))


class Placeholder:
    """A config value that its file declares a stand-in (``placeholders: [material.density]``
    beside the value; config/paper/base.yaml: alpha and rho until the calibration sets them).
    :func:`load_file` returns the plain value and, on request, where such values stand; a
    command line warns while one is in use (docs/cli.md)."""

    __slots__ = ("value", "source")

    def __init__(self, value, source: str = ""):
        self.value, self.source = value, source

    def __eq__(self, other):
        return isinstance(other, Placeholder) and (self.value, self.source) == (other.value, other.source)

    def __repr__(self):
        return f"Placeholder({self.value!r})"


def _mark_placeholders(data: dict, marks, path: Path):
    """Wrap the values that the file's ``placeholders:`` list names (dotted paths of values
    set in that same file) in :class:`Placeholder`, in place."""
    if not (isinstance(marks, list) and all(isinstance(m, str) for m in marks)):
        raise ConfigError(f"config file {path}: placeholders = {marks!r}: must be a list of dotted "
                          "paths of values set in this file, e.g. [material.density, bonds.alpha]")
    for k, mark in enumerate(marks):
        node, parts = data, _split(mark)
        for part in parts[:-1]:
            node = node.get(part) if isinstance(node, dict) else None
        last = parts[-1]
        if not isinstance(node, dict) or last not in node or isinstance(node[last], (dict, list)):
            raise ConfigError(f"config file {path}: placeholders[{k}] = {mark!r}: must name a value "
                              "set in this file (a number or a string, not a section)")
        node[last] = Placeholder(node[last], str(path))


def find_placeholders(node, parts=()) -> list:
    """``[(dotted path, value, file)]`` of the :class:`Placeholder` values in ``node``."""
    out = []
    if isinstance(node, Placeholder):
        out.append((field_path(parts), node.value, node.source))
    elif isinstance(node, dict):
        for k, v in node.items():
            out += find_placeholders(v, parts + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += find_placeholders(v, parts + (i,))
    return out


def strip_placeholders(node):
    """``node`` with every :class:`Placeholder` replaced by its plain value (a new tree)."""
    if isinstance(node, Placeholder):
        return node.value
    if isinstance(node, dict):
        return {k: strip_placeholders(v) for k, v in node.items()}
    if isinstance(node, list):
        return [strip_placeholders(v) for v in node]
    return node


def load_yaml(text: str, source: str = "<config>"):
    """Parse YAML text with :class:`YamlLoader`; a syntax error or duplicate key is a
    ConfigError naming ``source`` and the line."""
    try:
        return yaml.load(text, Loader=YamlLoader)
    except yaml.YAMLError as exc:
        where = ""
        mark = getattr(exc, "problem_mark", None)
        if mark is not None:
            where = f", line {mark.line + 1} column {mark.column + 1}"
        what = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"config file {source}{where}: not valid YAML ({what}); "
                          "fix the file (keys must be unique, brackets closed)") from None


def merge(base: dict, over: dict) -> dict:
    """Deep merge: mappings merge key by key, anything else in ``over`` replaces."""
    out = copy.deepcopy(base)
    for key, val in (over or {}).items():
        if isinstance(val, dict) and isinstance(out.get(key), dict):
            out[key] = merge(out[key], val)
        else:
            out[key] = copy.deepcopy(val)
    return out


def read_text(path: Path) -> str:
    """A config file's text (UTF-8, a BOM allowed); a ConfigError naming the file if it is
    missing, a directory, unreadable or not UTF-8 (every YAML the project reads comes here)."""
    if not path.exists():
        raise ConfigError(f"config file {path} does not exist")
    if path.is_dir():
        raise ConfigError(f"config file {path} is a directory; give a YAML file")
    try:
        return path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config file {path}: byte {exc.start} is not UTF-8 text; "
                          "a config must be a UTF-8 YAML file") from None
    except OSError as exc:
        raise ConfigError(f"config file {path}: cannot be read ({exc.strerror})") from None


def _resolve_paths(node, sch: dict, root: dict, folder: Path):
    """Make relative strings of ``"format": "path"`` fields relative to ``folder``."""
    sch = _deref(sch, root)
    if isinstance(node, dict):
        props = sch.get("properties", {})
        for key, val in node.items():
            sub = _deref(props.get(key, {}), root)
            if isinstance(val, str) and sub.get("format") == "path":
                p = Path(val).expanduser()
                node[key] = str(p if p.is_absolute() else (folder / p))
            elif isinstance(val, (dict, list)):
                _resolve_paths(val, sub, root, folder)
    elif isinstance(node, list) and isinstance(sch.get("items"), dict):
        items = _deref(sch["items"], root)
        for k, item in enumerate(node):
            if isinstance(item, str) and items.get("format") == "path":
                p = Path(item).expanduser()
                node[k] = str(p if p.is_absolute() else (folder / p))
            else:
                _resolve_paths(item, items, root, folder)


def resolve_paths(cfg: dict, schema: dict, folder) -> dict:
    """``cfg`` (in place) with the relative strings of its ``"format": "path"`` fields made
    relative to ``folder``; returns ``cfg``."""
    _resolve_paths(cfg, schema, schema, Path(folder))
    return cfg


def load_file(path, schema: dict | None = None, _seen=(), placeholders: list | None = None) -> dict:
    """Read a YAML config file: a mapping, following ``include`` (string or list, relative
    to this file; the including file's values win) and, given the ``schema``, making the
    relative paths of ``format: path`` fields relative to the file's folder. Not validated.

    An empty file is refused (it would silently mean "all defaults"; write ``{}`` for that).
    A file's ``placeholders:`` list (dotted paths of values it sets) marks those values as
    stand-ins: they come back plain, and a given list ``placeholders`` receives ``(dotted
    path, value, file)`` of each one still in force (not replaced by an including file).
    """
    data = _load_file(path, schema, _seen)
    if placeholders is not None:
        placeholders.extend(find_placeholders(data))
    return strip_placeholders(data)


def _load_file(path, schema: dict | None = None, _seen=()) -> dict:
    path = Path(path)
    key = path.resolve()
    if key in _seen:
        chain = " -> ".join(str(p) for p in _seen + (key,))
        raise ConfigError(f"config file {path}: include loop ({chain})")
    data = load_yaml(read_text(path), str(path))
    if data is None:
        raise ConfigError(f"config file {path} is empty; write the settings to change "
                          "(or {} to accept every default)")
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path}: the top level must be a mapping of sections, "
                          f"not a {type(data).__name__}")
    if schema is not None:
        _resolve_paths(data, schema, schema, path.parent)
    marks = data.pop("placeholders", None)
    if marks is not None:
        _mark_placeholders(data, marks, path)
    inc = data.pop("include", None)
    if inc is None:
        return data
    names = [inc] if isinstance(inc, str) else inc
    if not (isinstance(names, list) and names and all(isinstance(n, str) for n in names)):
        raise ConfigError(f"config file {path}: include = {inc!r}: must be a file name or a list "
                          "of file names (relative to this file)")
    base: dict = {}
    for name in names:
        base = merge(base, _load_file(path.parent / name, schema, _seen + (key,)))
    return merge(base, data)


# --------------------------------------------------------------------------- schema
def _deref(sch, root: dict) -> dict:
    """Follow a local ``$ref`` (``#/definitions/x`` or ``#/$defs/x``); siblings win."""
    if not isinstance(sch, dict):
        return {}
    while "$ref" in sch:
        ref = sch["$ref"]
        if not ref.startswith("#/"):
            break
        target = root
        for part in ref[2:].split("/"):
            target = target[part]
        sch = {**target, **{k: v for k, v in sch.items() if k != "$ref"}}
    return sch


def field_path(parts) -> str:
    """``["drive", 0, "select"]`` -> ``drive[0].select``."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "<config>"


def sub_schema(sch: dict, parts, root: dict | None = None) -> dict:
    """The schema of the field at ``parts`` (``{}`` where the schema says nothing)."""
    root = sch if root is None else root
    sch = _deref(sch, root)
    for p in parts:
        if isinstance(p, int):
            sch = _deref(sch.get("items", {}), root)
        else:
            sch = _deref(sch.get("properties", {}).get(p, {}), root)
    return sch


def fill_defaults(node, sch: dict, root: dict | None = None):
    """Fill every absent field that has a schema ``default`` (in place), recursing into
    mappings and the items of lists. Returns ``node``."""
    root = sch if root is None else root
    sch = _deref(sch, root)
    if isinstance(node, dict):
        for key, sub in sch.get("properties", {}).items():
            sub = _deref(sub, root)
            if key not in node and "default" in sub:
                node[key] = copy.deepcopy(sub["default"])
            if isinstance(node.get(key), (dict, list)):
                fill_defaults(node[key], sub, root)
    elif isinstance(node, list) and isinstance(sch.get("items"), dict):
        for item in node:
            if isinstance(item, (dict, list)):
                fill_defaults(item, sch["items"], root)
    return node


def defaults(sch: dict) -> dict:
    """Every defaulted field of a schema."""
    return fill_defaults({}, sch)


def check_finite(node, parts=()):
    """NaN and inf pass every schema bound (comparisons are false), so refuse them first;
    likewise integers too large for the 64-bit record."""
    if isinstance(node, dict):
        for k, v in node.items():
            check_finite(v, parts + (k,))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            check_finite(v, parts + (i,))
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(field_path(parts), node, "a finite number (NaN and inf are not values)")
    elif isinstance(node, int) and not isinstance(node, bool) and abs(node) >= 2 ** 63:
        raise ConfigError(field_path(parts), node, "an integer of magnitude below 2**63 (it is "
                          "recorded as a 64-bit number)")


def _num(v):
    """1e13 rather than 10000000000000.0 (when that is exact)."""
    if isinstance(v, float) and float(f"{v:g}") == v:
        return f"{v:g}"
    return v


def refuse_table_keys(history: dict, prefix: str):
    """A velocity history's ``t`` and ``values`` belong to ``shape: table``; with another
    shape they would be ignored, so they are refused by name (``prefix``: the history's
    dotted path, e.g. drive[0].history)."""
    for key in ("t", "values"):
        if history["shape"] != "table" and key in history:
            raise ConfigError(f"{prefix}.{key}", history[key], f"absent when {prefix}.shape is "
                              f"{history['shape']!r} (a table is used only with shape: table)")


def _whole(types, value) -> str:
    """The hint for 6.0 where an integer is asked for (``type`` errors only)."""
    types = [types] if isinstance(types, str) else list(types)
    if "integer" in types and isinstance(value, float) and value.is_integer():
        return f", written without a decimal point ({int(value)}, not {value!r})"
    return ""


def _describe(err: jsonschema.ValidationError, root: dict) -> ConfigError:
    parts = list(err.absolute_path)
    v, val = err.validator, err.validator_value
    if v == "additionalProperties":
        allowed = sorted(err.schema.get("properties", {}))
        extra = sorted(set(err.instance) - set(allowed), key=str)
        return unknown_key(field_path(parts + [extra[0]]), err.instance[extra[0]], extra[0], allowed)
    if v == "required":
        missing = [k for k in val if k not in err.instance][0]
        desc = sub_schema(root, parts + [missing]).get("description", "given")
        return ConfigError(field_path(parts + [missing]), None, f"given (required): {desc}")
    desc = err.schema.get("description") if isinstance(err.schema, dict) else None
    desc = desc or sub_schema(root, parts).get("description")
    num = _num(val)
    why = {
        "type": f"of JSON type {val}",
        "exclusiveMinimum": f"> {num}",
        "minimum": f">= {num}",
        "exclusiveMaximum": f"< {num}",
        "maximum": f"<= {num}",
        "enum": f"one of {val}",
        "const": f"{val!r}",
        "minItems": f"a list of at least {val} items",
        "maxItems": f"a list of at most {val} items",
        "minProperties": f"a mapping of at least {val} keys",
        "maxProperties": f"a mapping of at most {val} keys",
        "uniqueItems": "a list without repeated items",
    }.get(v, err.message)
    if v == "type":
        why += _whole(val, err.instance)
    return ConfigError(field_path(parts), err.instance, why + (f" ({desc})" if desc else ""))


# JSON Schema counts 6.0 as an integer; the engine does not (a count or an index used as a
# float fails deep in numpy, e.g. drive[].select.lowest: 6.0 slicing the discs), so an
# "integer" field takes Python ints only (not bools, not floats).
_Validator = jsonschema.validators.extend(
    jsonschema.Draft202012Validator,
    type_checker=jsonschema.Draft202012Validator.TYPE_CHECKER.redefine(
        "integer", lambda checker, x: isinstance(x, int) and not isinstance(x, bool)))


def validate(cfg, sch: dict):
    """Refuse non-finite numbers, then anything ``sch`` forbids: an unknown key first (a typo
    such as ``seed:`` for ``seeds:`` also makes the intended field "missing"; the typo is the
    cause), otherwise the deepest error, which is the most specific one. Returns ``cfg``."""
    if not isinstance(cfg, dict):
        raise ConfigError("<config>", type(cfg).__name__,
                          f"a mapping of sections ({sch.get('title', 'see the schema')})")
    check_finite(cfg)
    errors = list(_Validator(sch).iter_errors(cfg))
    if errors:
        unknown = [e for e in errors if e.validator == "additionalProperties"]
        if unknown:
            best = min(unknown, key=lambda e: len(e.absolute_path))
        else:
            best = max(errors, key=lambda e: len(e.absolute_path))
        raise _describe(best, sch) from None
    return cfg


# --------------------------------------------------------------------------- overrides
def _split(path: str) -> list:
    """``drive[0].select.y_below`` or ``drive.0.select.y_below`` -> ['drive', 0, 'select', 'y_below']."""
    parts = []
    for tok in re.split(r"\.|(?=\[)", path):
        if not tok:
            raise ConfigError(f"override path {path!r}: empty component; write e.g. bonds.alpha")
        m = re.fullmatch(r"\[(\d+)\]", tok)
        parts.append(int(m.group(1)) if m else (int(tok) if tok.isdigit() else tok))
    return parts


def normalise_path(path: str) -> str:
    """A dotted path as :func:`field_path` spells it (``drive.0.name`` -> ``drive[0].name``)."""
    return field_path(_split(path))


def parse_override(text: str):
    """``"bonds.alpha=0.5"`` -> ``("bonds.alpha", 0.5)``; the value is read as YAML, so
    ``seeds=[0, 1, 2]`` gives a list of integers and ``dt=null`` gives None."""
    if not isinstance(text, str) or "=" not in text:
        raise ConfigError(f"override {text!r}: must be dotted.path=value, e.g. bonds.alpha=0.5")
    path, _, raw = text.partition("=")
    path = path.strip()
    if not path:
        raise ConfigError(f"override {text!r}: the dotted path before '=' is empty")
    return path, load_yaml(raw, f"override {path}")


def set_dotted(cfg: dict, path: str, value, sch: dict | None = None) -> dict:
    """Set ``cfg[a][b]... = value`` for ``path = "a.b..."`` (in place; returns ``cfg``).

    With ``sch`` each component must be a field the schema defines (an unknown one is a
    ConfigError listing the allowed keys); list items are addressed by index
    (``drive.0.select.y_below``). Missing mappings on the way are created.
    """
    parts = _split(path)
    node = cfg
    here = sch
    for depth, key in enumerate(parts):
        if sch is not None:
            s = _deref(here, sch)
            if isinstance(key, int):
                if "items" not in s:
                    raise ConfigError(f"override {path}: {field_path(parts[:depth]) or '<config>'} "
                                      "is not a list; no index allowed there")
                here = s["items"]
            else:
                props = s.get("properties")
                if props is None or key not in props:
                    allowed = sorted(props or {})
                    hint = did_you_mean(key, allowed)
                    raise ConfigError(f"override {path}: unknown field {key!r} in "
                                      f"{field_path(parts[:depth]) or 'the top level'}; allowed "
                                      f"keys there are {allowed}" + (f"; {hint}" if hint else ""))
                here = props[key]
        last = depth == len(parts) - 1
        if isinstance(key, int):
            if not isinstance(node, list) or key >= len(node):
                n = len(node) if isinstance(node, list) else 0
                raise ConfigError(f"override {path}: index {key} but {field_path(parts[:depth])} "
                                  f"has {n} item(s) in this config")
        elif not isinstance(node, dict):
            raise ConfigError(f"override {path}: {field_path(parts[:depth])} is not a mapping")
        if last:
            node[key] = value
        else:
            if not isinstance(key, int) and not isinstance(node.get(key), (dict, list)):
                node[key] = {}
            node = node[key]
    return cfg


def apply_overrides(cfg: dict, overrides, sch: dict | None = None) -> dict:
    """Apply ``["a.b=1", ...]`` (CLI ``--set``) to a copy of ``cfg``."""
    cfg = copy.deepcopy(cfg)
    for text in overrides or ():
        path, value = parse_override(text)
        set_dotted(cfg, path, value, sch)
    return cfg


# --------------------------------------------------------------------------- documentation
def _allowed(s: dict) -> str:
    if "enum" in s:
        # YAML spelling (true/false/null), as a user writes it in a config file
        return " \\| ".join(f"`{e if isinstance(e, str) else json.dumps(e)}`" for e in s["enum"])
    t = s.get("type", "")
    t = "/".join(t) if isinstance(t, list) else t
    bounds = []
    for k, sym in (("exclusiveMinimum", ">"), ("minimum", "≥"), ("exclusiveMaximum", "<"),
                   ("maximum", "≤")):
        if k in s:
            bounds.append(f"{sym} {s[k]:g}" if isinstance(s[k], (int, float)) else f"{sym} {s[k]}")
    return (t + (" " + ", ".join(bounds) if bounds else "")).strip()


def _fmt_default(s: dict) -> str:
    if "default" not in s:
        return "—"
    d = s["default"]
    if isinstance(d, (dict, list)) and d and any(isinstance(x, dict) for x in (d if isinstance(d, list) else [d])):
        return "see below" if isinstance(d, dict) else "see description"
    if isinstance(d, float):
        return f"`{d:g}`"
    if isinstance(d, list) and all(isinstance(x, float) for x in d):
        return "`[" + ", ".join(f"{x:g}" for x in d) + "]`"
    return f"`{yaml.safe_dump(d, default_flow_style=True, width=1000).strip().removesuffix('...').strip()}`"


def markdown_table(sch: dict) -> str:
    """A ``| key | allowed | default | meaning |`` table of every leaf field of ``sch``."""
    rows = ["| key | allowed | default | meaning |", "|---|---|---|---|"]

    def walk(s, prefix):
        s = _deref(s, sch)
        props = s.get("properties")
        if props and s.get("type", "object") == "object":
            for key, sub in props.items():
                walk(sub, f"{prefix}.{key}" if prefix else key)
            return
        items = _deref(s.get("items", {}), sch)
        if s.get("type") == "array" and items.get("properties"):
            rows.append(f"| `{prefix}` | list | {_fmt_default(s)} | {s.get('description', '')} |")
            for key, sub in items["properties"].items():
                walk(sub, f"{prefix}[].{key}")
            return
        rows.append(f"| `{prefix}` | {_allowed(s)} | {_fmt_default(s)} | {s.get('description', '')} |")

    walk(sch, "")
    return "\n".join(rows) + "\n"


# --------------------------------------------------------------------------- workflow
def workflow_config(configfiles, overrides: dict | None, schema: dict, cwd) -> dict:
    """The workflow config rebuilt with every relative path resolved where it was written.

    ``configfiles`` in precedence order (lowest first): each is read with its ``include:``
    (:func:`load_file`), its ``"format": "path"`` fields made relative to its own folder;
    ``overrides`` (Snakemake's ``--config`` values) win over them and their relative paths
    are taken from the working directory ``cwd``. So ``--configfile some/dir/cfg.yaml`` with
    ``results: out`` means some/dir/out, as for the DEM, FEM and sweep configs.
    """
    out: dict = {}
    for f in configfiles:
        out = merge(out, load_file(Path(f), schema))
    over = copy.deepcopy(dict(overrides or {}))
    over.pop("include", None)
    return merge(out, resolve_paths(over, schema, cwd))


def with_includes(config: dict, configfiles, schema: dict | None = None) -> dict:
    """A Snakemake ``config`` with the ``include:`` of its config files applied.

    Snakemake reads the config files itself and ignores ``include``; this merges, under
    ``config`` (which already holds the files' own values and any ``--config``), what each
    file includes, relative to that file. Returns a new mapping without ``include``.
    """
    base: dict = {}
    for f in configfiles or ():
        p = Path(f)
        raw = load_yaml(read_text(p), str(p))
        if isinstance(raw, dict) and "include" in raw:
            base = merge(base, load_file(p, schema))
    out = merge(base, {k: v for k, v in config.items() if k != "include"})
    return out


# --------------------------------------------------------------------------- annotated YAML
_MISSING = object()


def _scalar(v) -> str:
    """One YAML 1.2 scalar as :class:`YamlLoader` reads it back (1e-05 stays a float)."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        text = f"{v:g}"
        if float(text) != v:
            text = repr(v)
        if not any(c in text for c in ".en"):
            text += ".0"
        return text
    if isinstance(v, int):
        return str(v)
    return yaml.safe_dump(v, default_flow_style=True, width=10 ** 6).strip().removesuffix("...").strip()


def _flow(v) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_flow(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_scalar(k)}: {_flow(x)}" for k, x in v.items()) + "}"
    return _scalar(v)


def changed_from(cfg, base):
    """The part of ``cfg`` that differs from ``base`` (nested mappings compared key by key;
    a list or a scalar whole), or ``None`` when nothing differs."""
    if isinstance(cfg, dict) and isinstance(base, dict):
        out = {}
        for k, v in cfg.items():
            d = changed_from(v, base.get(k, _MISSING))
            if d is not None:
                out[k] = d
        return out or None
    return None if cfg == base else cfg


def annotated_yaml(cfg: dict, base: dict, notes: dict | None = None, changed_only: bool = False) -> str:
    """``cfg`` as block YAML, each value that differs from ``base`` (the defaults) marked with a
    trailing ``# default: ...`` comment (``# no default`` where the schema has none); ``notes``
    adds a comment to a dotted path (e.g. ``placeholder``). ``changed_only``: only the values
    that differ. The text reads back (:func:`load_yaml`) as ``cfg`` (or its changed part)."""
    notes = notes or {}
    lines = []

    def comment(path, val, ref):
        bits = []
        if ref is _MISSING:
            bits.append("no default")
        elif val != ref:
            bits.append(f"default: {_flow(ref)}")
        if path in notes:
            bits.append(notes[path])
        return ("  # " + "; ".join(bits)) if bits else ""

    def walk(node, ref, indent, prefix, changed_only=changed_only):
        pad = "  " * indent
        order = [k for k in ref if k in node] if isinstance(ref, dict) else []
        for key in order + [k for k in node if k not in order]:
            val = node[key]
            path = f"{prefix}.{key}" if prefix else str(key)
            sub = ref.get(key, _MISSING) if isinstance(ref, dict) else _MISSING
            if changed_only and sub is not _MISSING and changed_from(val, sub) is None \
                    and not any(n == path or n.startswith(path + ".") for n in notes):
                continue
            if isinstance(val, dict) and val:
                lines.append(f"{pad}{_scalar(key)}:")
                walk(val, sub, indent + 1, path, changed_only)
            elif isinstance(val, list) and val and all(isinstance(x, dict) and x for x in val):
                extra = "" if isinstance(sub, list) and len(sub) == len(val) else comment(path, val, sub)
                lines.append(f"{pad}{_scalar(key)}:" + extra)
                for i, item in enumerate(val):
                    ref_item = sub[i] if isinstance(sub, list) and i < len(sub) else _MISSING
                    start = len(lines)
                    # a list is replaced whole (common.config.merge): shown whole
                    walk(item, ref_item if isinstance(ref_item, dict) else {}, indent + 2, f"{path}[{i}]",
                         changed_only=False)
                    first = lines[start]
                    lines[start] = f"{pad}  - " + first[len(pad) + 4:]
            else:
                lines.append(f"{pad}{_scalar(key)}: {_flow(val)}" + comment(path, val, sub))

    walk(cfg, base, 0, "")
    return "\n".join(lines) + "\n" if lines else "{}\n"
