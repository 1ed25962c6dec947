"""Code version and parameter records attached to every output."""
from __future__ import annotations

import contextlib
import functools
import json
import os
import subprocess
from importlib import metadata
from pathlib import Path

from . import warn

_EXTRA: dict = {}


@contextlib.contextmanager
def recorded(**extra):
    """Attributes that every output made inside the block records beside its own (e.g. the
    calibration that ``python -m dem run --calibration`` applied)."""
    saved = dict(_EXTRA)
    _EXTRA.update(extra)
    try:
        yield
    finally:
        _EXTRA.clear()
        _EXTRA.update(saved)


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """Package version plus ``git describe --always --dirty`` when run from a checkout.

    Read-only (``GIT_OPTIONAL_LOCKS=0``: git does not refresh the index, so concurrent
    runs do not contend for its lock), with a timeout, and computed once per process.
    Used for the ``code_version`` attribute of both the DEM and the continuum outputs.
    """
    try:
        version = metadata.version("bondwave")
    except metadata.PackageNotFoundError:      # pragma: no cover - run from an unpacked tree
        version = "unknown"
    root = Path(__file__).resolve().parent.parent
    env = dict(os.environ, GIT_OPTIONAL_LOCKS="0")
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=root,
                             capture_output=True, text=True, timeout=5, env=env)
        rev = out.stdout.strip() if out.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        rev = ""
    return f"bondwave {version}" + (f" ({rev})" if rev else "")


def flatten(cfg: dict, prefix: str = "") -> dict:
    """Nested config -> flat {"a.b": scalar-or-json} suitable for netCDF attributes.

    Nested mappings become dotted names; numbers and strings are kept; ``None``,
    booleans and lists/tuples are stored as JSON text (``"null"``, ``"true"``,
    ``"[0.0, -10.0]"``). Used by both the DEM (as ``param.*``) and the continuum.
    """
    flat = {}
    for key, val in cfg.items():
        name = f"{prefix}{key}"
        if isinstance(val, dict):
            flat.update(flatten(val, name + "."))
        elif isinstance(val, (bool, type(None), list, tuple)):
            flat[name] = json.dumps(val)
        else:
            flat[name] = val
    return flat


def attrs(cfg: dict, **extra) -> dict:
    """Global attributes: the full config as JSON, flattened copies, the code version, those
    of an enclosing :func:`recorded` block and the input warnings of this run (``warnings``, a
    JSON list; absent when there are none)."""
    out = {"config_json": json.dumps(cfg, sort_keys=True), "code_version": code_version(),
           "units_convention": "SI; 2D quantities are per unit out-of-plane depth (1 m)"}
    out.update({f"param.{k}": v for k, v in flatten(cfg).items()})
    out.update(_EXTRA)
    out.update(extra)
    pending = warn.drain()
    if pending:
        out["warnings"] = json.dumps(pending)
    return out
