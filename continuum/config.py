"""Run configuration: JSON-schema validation, defaults, YAML loading.

The schema (``continuum/schemas/run.json``) is the single source of the
defaults. :func:`resolve` validates a user mapping, fills the defaults and adds
the derived material constants; every failure is a :class:`common.errors.ConfigError`
whose message names the field path (``mesh.h``), the value and what is allowed. The
YAML reading, validation and defaults machinery is shared with the DEM (``common.config``).
"""
from __future__ import annotations

import copy

import numpy as np

from common import config as _c
from common.errors import ConfigError

from . import elastic

__all__ = ["ConfigError", "schema", "defaults", "resolve", "load", "load_yaml"]

PARAMETRISATIONS = (("lam", "mu"), ("E", "nu"), ("M", "nu"))
MAX_STEPS = 2_000_000_000       # ~ days of wall time even on a coarse mesh


def schema() -> dict:
    """The run schema as a fresh dict."""
    return _c.package_schema("continuum")


def defaults() -> dict:
    """All defaulted fields (``material`` has no default and must be given)."""
    return _c.defaults(schema())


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


def _budget(cfg: dict, mat: dict):
    """Refuse an absurd step count (estimated from the CFL limit h / c_p, which bounds the
    critical step from above, or t_end / time.dt for a given step) or output size, with the
    figures."""
    import math
    import os
    from .mesh import divisions
    W, L, h = cfg["geometry"]["W"], cfg["geometry"]["L"], cfg["mesh"]["h"]
    c = math.sqrt(mat["M"] / mat["rho"])
    t_end = cfg["time"]["t_end"]
    steps = t_end * c / h
    if not steps <= MAX_STEPS:
        raise ConfigError("time.t_end", t_end, f"reachable in at most {MAX_STEPS:.3g} steps; with "
                          f"c_p = {c:.4g} m/s and mesh.h = {h:.4g} m it needs at least {steps:.4g} "
                          "(check material and time.t_end)")
    dt = cfg["time"]["dt"]
    if dt is not None:               # a given step: exactly t_end / dt steps (at least the CFL's)
        if not t_end / dt <= MAX_STEPS:
            raise ConfigError("time.dt", dt, f"large enough to reach time.t_end = {t_end!r} s in at "
                              f"most {MAX_STEPS:.3g} steps (it needs {t_end / dt:.4g}); or null for "
                              "safety x dt_crit")
        steps = max(steps, t_end / dt)
    iv = cfg["output"]["interval"]
    n_out = steps if iv is None else t_end / iv
    n_reg = cfg["regions"]["n"] if cfg["regions"]["bands"] is None else len(cfg["regions"]["bands"])
    n_nodes = (divisions(W, h) + 1) * (divisions(L, h) + 1)
    hist = 8.0 * n_out * (2 * n_reg + 6)
    snaps = 8.0 * len(cfg["snapshots"]["times"]) * 4 * n_nodes
    need = hist + snaps
    try:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):     # pragma: no cover
        return
    if need > 0.5 * mem:
        if hist >= snaps:
            field, val = "output.interval", iv
            what = "long enough" if iv is not None else "a time in s (null samples every step), long enough"
        else:
            field, val = "snapshots.times", f"{len(cfg['snapshots']['times'])} times"
            what = "few enough"
        raise ConfigError(field, val, f"{what} for the records to fit in memory: {n_out:.4g} "
                          f"samples and {len(cfg['snapshots']['times'])} snapshots of {n_nodes:.4g} nodes "
                          f"need {need / 1e9:.3g} GB, more than half of the {mem / 1e9:.3g} GB of "
                          "this machine")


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
    cfg.pop("include", None)
    _c.validate(cfg, sch)
    cfg = _c.fill_defaults(cfg, sch)
    _c.validate(cfg, sch)
    W, L = cfg["geometry"]["W"], cfg["geometry"]["L"]
    from .mesh import validate_h
    validate_h(cfg["mesh"]["h"], W, L)
    derived = _material(cfg["material"])

    drv = cfg["drive"]
    _c.refuse_table_keys(drv, "drive")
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
    _budget(cfg, derived)
    cfg["material_derived"] = derived
    return cfg


# ------------------------------------------------------------------ YAML

def load_yaml(text: str) -> dict:
    """Parse config text (YAML 1.2 numbers, duplicate keys refused); not validated."""
    data = _c.load_yaml(text)
    return {} if data is None else data


def load(path, overrides=()) -> dict:
    """Read a YAML (or JSON) config file, following ``include`` (relative paths against the
    file's folder), then apply ``--set`` style ``overrides``; not yet validated (see
    :func:`resolve`)."""
    sch = schema()
    return _c.apply_overrides(_c.load_file(path, sch), overrides, sch)
