"""Code version and parameter records attached to every output."""
from __future__ import annotations

import functools
import json
import subprocess
from pathlib import Path

from . import __version__


@functools.lru_cache(maxsize=1)
def code_version() -> str:
    """Package version plus ``git describe --always --dirty`` when run from a checkout."""
    root = Path(__file__).resolve().parent.parent
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty", "--tags"], cwd=root,
                             capture_output=True, text=True, timeout=5)
        rev = out.stdout.strip() if out.returncode == 0 else ""
    except (OSError, subprocess.SubprocessError):
        rev = ""
    return f"bondwave {__version__}" + (f" ({rev})" if rev else "")


def flatten(cfg: dict, prefix: str = "") -> dict:
    """Nested config -> flat {"a.b": scalar-or-json} suitable for netCDF attributes."""
    flat = {}
    for key, val in cfg.items():
        name = f"{prefix}{key}"
        if isinstance(val, dict):
            flat.update(flatten(val, name + "."))
        elif isinstance(val, (bool, type(None))) or isinstance(val, (list, tuple)):
            flat[name] = json.dumps(val)
        else:
            flat[name] = val
    return flat


def attrs(cfg: dict, **extra) -> dict:
    """Global attributes: the full config as JSON, flattened copies and the code version."""
    out = {"config_json": json.dumps(cfg, sort_keys=True), "code_version": code_version(),
           "units_convention": "SI; 2D quantities are per unit out-of-plane depth (1 m)"}
    out.update({f"param.{k}": v for k, v in flatten(cfg).items()})
    out.update(extra)
    return out
