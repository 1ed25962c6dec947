"""DEM run configuration: the schema's defaults, YAML loading and validation.

All values are SI. ``dem/schemas/run.json`` is the single source of every default and
its meaning; ``resolve(cfg)`` validates a user mapping, fills the defaults from the
schema and checks what a schema cannot say (self-bonds, the output interval against
``t_end``). Every refusal is a :class:`common.errors.ConfigError` naming the field, the
value and what is allowed. ``load(path, overrides)`` reads a YAML file (``include:``,
relative paths against the file's folder, ``--set`` overrides) and resolves it.
"""
from __future__ import annotations

import copy

from common import config as _c
from common import warn
from common.errors import ConfigError

__all__ = ["ConfigError", "schema", "defaults", "resolve", "load_raw", "load", "budget",
           "check_extent", "check_threads", "output_bytes"]

MAX_STEPS = 2_000_000_000       # ~ days of wall time even for a few discs
MAX_BYTES_FRACTION = 0.5        # of the physical memory, for the recorded histories and snapshots
MAX_CELLS = 50_000_000          # contact cell list (8 bytes a cell): the sample in disc diameters


def schema() -> dict:
    """The run schema as a fresh dict."""
    return _c.package_schema("dem")


def defaults() -> dict:
    """The complete default config (what an empty mapping resolves to)."""
    return resolve({})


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


def set_name(drive: dict, k: int) -> str:
    """Name of drive set k: its ``name``, or set<k> (the schema's stated default)."""
    return drive.get("name", f"set{k}")


def _check(full: dict):
    pairs = full["bonds"]["pairs"]
    if pairs is not None:
        seen = {}
        for k, (i, j) in enumerate(pairs):
            if i == j:
                raise ConfigError(f"bonds.pairs[{k}]", [i, j], "a pair of two different discs "
                                  "(a disc cannot be bonded to itself)")
            key = (min(i, j), max(i, j))
            if key in seen:
                raise ConfigError(f"bonds.pairs[{k}]", [i, j], f"a pair listed once (also "
                                  f"bonds.pairs[{seen[key]}])")
            seen[key] = k
    t_end = full["time"]["t_end"]
    iv = full["output"]["interval"]
    if iv > t_end:
        raise ConfigError("output.interval", iv, f"at most time.t_end = {t_end!r} s (otherwise "
                          "the histories hold the initial state only)")
    snaps = full["output"]["snapshots"]
    for k, ts in enumerate(snaps):
        if ts > t_end * (1 + 1e-12):
            raise ConfigError(f"output.snapshots[{k}]", ts, f"a time in [0, time.t_end = {t_end!r}] s")
        if k and ts < snaps[k - 1]:
            raise ConfigError(f"output.snapshots[{k}]", ts, f"a time at or after output.snapshots[{k - 1}] "
                              f"= {snaps[k - 1]!r} s (the snapshot times in increasing order)")
    bands = full["output"]["regions"]["bands"]
    for k, (lo, hi) in enumerate(bands or ()):
        if lo > hi:
            raise ConfigError(f"output.regions.bands[{k}]", [lo, hi], "[y_lo, y_hi] with y_lo <= y_hi in m")
    seen = {}
    for k, d in enumerate(full["drive"]):
        name = set_name(d, k)
        if name in seen:
            raise ConfigError(f"drive[{k}].name", name, f"a name no other set has (drive[{seen[name]}] "
                              "is already called so; the output lists the sets by name)")
        seen[name] = k
        h = d["history"]
        _c.refuse_table_keys(h, f"drive[{k}].history")
        if h["shape"] == "table":
            if len(h["values"]) != len(h["t"]):
                raise ConfigError(f"drive[{k}].history.values", h["values"],
                                  f"one [vx, vy, omega] row per breakpoint ({len(h['t'])} in t)")
            if any(b < a for a, b in zip(h["t"], h["t"][1:])):
                raise ConfigError(f"drive[{k}].history.t", h["t"], "a non-decreasing list of times in s")


def resolve(cfg: dict | None = None) -> dict:
    """Defaults + user values, validated. The result is the full parameter record."""
    if cfg is not None and not isinstance(cfg, dict):
        raise ConfigError("<config>", type(cfg).__name__, "a mapping of sections (dem/schemas/run.json)")
    warn.reset()                      # a run records only the warnings of its own set-up
    sch = schema()
    user = _normalise(copy.deepcopy(cfg or {}))
    user.pop("include", None)
    _c.validate(user, sch)            # unknown keys and bad values, as the user wrote them
    full = _c.fill_defaults(user, sch)
    _c.validate(full, sch)
    _check(full)
    return full


def load_raw(path, overrides=()) -> dict:
    """Read a YAML config (following ``include``; relative paths against the folder of the
    file that holds them) and apply ``--set`` style ``overrides``; not yet resolved."""
    sch = schema()
    return _c.apply_overrides(_c.load_file(path, sch), overrides, sch)


def load(path, overrides=()) -> dict:
    """Read a YAML config file (following ``include``, then ``overrides``) and resolve it."""
    return resolve(load_raw(path, overrides))


def check_threads(k):
    """``threads`` (already a positive integer or None by the schema) against numba's pool.

    The pool size (NUMBA_NUM_THREADS, default: the cores) is fixed when numba starts, so
    the upper bound is this process's, not the schema's. Returns ``k``."""
    if k is None:
        return None
    import numba
    top = int(numba.config.NUMBA_NUM_THREADS)
    if isinstance(k, bool) or not isinstance(k, int) or not 1 <= k <= top:
        raise ConfigError("threads", k, f"an integer in [1, {top}]: numba's thread pool has "
                          f"NUMBA_NUM_THREADS = {top} threads in this process (set that environment "
                          "variable before starting Python to allow more; null = all of them)")
    return k


def _physical_memory() -> int | None:
    import os
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):     # pragma: no cover
        return None


def output_bytes(cfg: dict, n_particles: int, n_bonds: int) -> int:
    """Bytes of the recorded output: history samples (region velocities and energies),
    snapshots and, under crack growth, the event log (as dem.simulate.new_state sizes it)."""
    n_out = cfg["time"]["t_end"] / cfg["output"]["interval"] + 1
    n_reg = cfg["output"]["regions"]["n"] if cfg["output"]["regions"]["bands"] is None \
        else len(cfg["output"]["regions"]["bands"])
    events = 64 * 7 * n_bonds if cfg["bonds"]["fracture"] == "grow" else 0
    return int(8.0 * (n_out * (2 * n_reg + 16) + len(cfg["output"]["snapshots"]) * 5 * n_particles
                      + events))


def budget(cfg: dict, dt: float, n_particles: int, n_bonds: int, streamed: bool = False) -> dict:
    """Refuse a run whose step count or recorded output would be absurd, with the figures.

    Returns {"n_steps", "bytes"}: the steps of ``time.t_end`` at ``dt`` and the bytes of
    the recorded output (``output_bytes``). Held in memory (``streamed`` false), those
    may take at most MAX_BYTES_FRACTION of the machine's memory; streamed to a file, only
    its buffers are in memory (the free disk space is checked by the writer).
    """
    import math
    t_end = cfg["time"]["t_end"]
    if not (math.isfinite(dt) and dt > 0):
        raise ConfigError("time.dt", dt, "a positive finite step; the critical step of this assembly "
                          "is not (check bonds.modulus, material.density and the stiffnesses)")
    steps = t_end / dt
    if steps > MAX_STEPS:
        raise ConfigError("time.t_end", t_end, f"reachable in at most {MAX_STEPS:.3g} steps; at "
                          f"dt = {dt:.4g} s it needs {steps:.4g} steps (check bonds.modulus, "
                          "material.density, damping, time.dt and time.t_end)")
    n_out = t_end / cfg["output"]["interval"] + 1
    need = output_bytes(cfg, n_particles, n_bonds)
    mem = _physical_memory()
    if not streamed and mem is not None and need > MAX_BYTES_FRACTION * mem:
        raise ConfigError("output.interval", cfg["output"]["interval"],
                          f"coarse enough for the outputs to fit in memory: {n_out:.4g} samples and "
                          f"{len(cfg['output']['snapshots'])} snapshots need {need / 1e9:.3g} GB, "
                          f"more than half of the {mem / 1e9:.3g} GB of this machine (or set "
                          "output.stream: true to write them to the file as the run goes)")
    return {"n_steps": int(math.ceil(steps - 1e-9)), "bytes": int(need)}


def check_extent(cfg: dict, pos, radius, width: float, gap: float | None = None):
    """Refuse an assembly whose discs touch (``gap``: the smallest surface gap, m) while
    bonds are to be made, a bond cut-off that reaches round the periodic width, or whose extent in disc diameters is absurd (the contact cell
    list would need more than MAX_CELLS cells), with the figures."""
    import numpy as np
    if gap is not None and gap <= 0 and cfg["bonds"]["pairs"] != []:
        src = cfg["assembly"]["source"]
        raise ConfigError(f"assembly.{src}: two discs touch or overlap (smallest surface gap "
                          f"{gap:.3g} m); Trent's bonds join discs that do not touch, so every gap "
                          "must be positive (for a hex lattice: a gap well above round-off)")
    cut = cfg["bonds"]["cutoff_gap"]
    reach = 2.0 * float(np.max(radius)) + cut
    if cfg["bonds"]["pairs"] is None and width > 0 and reach >= 0.5 * width:
        raise ConfigError("bonds.cutoff_gap", cut, f"small enough that 2 R_max + cutoff_gap "
                          f"({reach:.4g} m) stays below half the periodic width ({0.5 * width:.4g} m), "
                          "so that each pair is bonded once")
    if not cfg["contacts"]["enabled"] or len(radius) < 32:
        return
    d = 2.0 * float(np.max(radius))
    y = np.asarray(pos)[:, 1]
    nx = width / d if width > 0 else 1.0
    ny = (float(y.max()) - float(y.min())) / d + 1.0
    if nx * ny > MAX_CELLS:
        src = cfg["assembly"]["source"]
        raise ConfigError(f"assembly.{src}: the sample is {width:.4g} m wide and "
                          f"{ny * d:.4g} m tall, {nx:.3g} x {ny:.3g} disc diameters; the contact "
                          f"search would need {nx * ny:.3g} cells (at most {MAX_CELLS:.3g}); make the "
                          "gaps or the sample smaller, or set contacts.enabled: false")
