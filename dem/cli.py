"""Command line: ``python -m dem run CONFIG.yaml -o RUN.nc [--set a.b=v ...]
[--calibration calibration.json [--route R]]`` (and ``homogenise``, ``validate``, ``schema``).
Exit codes and error policy: ``common.cli``; every command and option: docs/cli.md.

A value that its config file lists under ``placeholders:`` (config/paper/base.yaml: alpha and
rho) is a stand-in: while one is in force (not replaced by ``--calibration`` or ``--set``) the
command prints a warning, which the output also records (attribute ``warnings``).
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import math
import sys
from pathlib import Path

from common import config as _c
from common import provenance, warn
from common.cli import EXIT_INT, Interrupted, guard
from common.errors import ConfigError
from common.io import check_target, write_netcdf

from .config import check_extent, defaults, resolve, schema

# The calibration route applied by default: the study's headline (study.paper.CALIBRATIONS[0];
# the engine does not import the study layer; tests/test_cli_config.py checks that they agree).
HEADLINE_ROUTE = "admissible"


def _assembly(cfg):
    """The config's assembly; a generator's refusal (ValueError) is the config's fault."""
    from .simulate import make_assembly
    try:
        asm = make_assembly(cfg)
    except ConfigError:
        raise
    except ValueError as exc:
        src = cfg["assembly"]["source"]
        raise ConfigError(f"assembly.{src} = {cfg['assembly'].get(src)!r}: {exc}") from None
    from .assembly import min_gap
    check_extent(cfg, asm.pos, asm.radius, asm.width, min_gap(asm))
    return asm


def _inputs(args, cfg) -> list:
    """The files a run reads, which its output may never replace: the config, the CSV."""
    csv = (cfg["assembly"].get("csv") or {}).get("path") if cfg["assembly"]["source"] == "csv" else None
    return [args.config, csv]


def read_calibration(path, route: str | None = None) -> dict:
    """The (alpha, rho) of one route of a calibration.json (``study.paper.calibration.calibrate``:
    routes ``admissible`` (the headline, the default), ``one_parameter``, ``two_parameter``),
    as ``{"route", "alpha", "density", "file", "sha256", "estimator"}``; a ConfigError naming
    the file, the route or the field otherwise."""
    path = Path(path)
    route = HEADLINE_ROUTE if route is None else route
    if not path.is_file():
        raise ConfigError(f"--calibration {path}: " + ("is a directory; give the calibration.json file"
                          if path.is_dir() else "does not exist (make run writes "
                          "results/paper/calibration.json)"))
    try:
        data = path.read_bytes()
        cal = json.loads(data.decode("utf-8-sig"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise ConfigError(f"--calibration {path}: not a JSON file ({exc}); give the "
                          "calibration.json that the workflow writes") from None
    except OSError as exc:
        raise ConfigError(f"--calibration {path}: cannot be read ({exc.strerror})") from None
    routes = [k for k, v in cal.items() if isinstance(v, dict) and "alpha" in v and "density" in v] \
        if isinstance(cal, dict) else []
    if not routes:
        raise ConfigError(f"--calibration {path}: no calibration route in it (a route is a mapping "
                          "with alpha and density, e.g. admissible); give the calibration.json that "
                          "the workflow writes")
    if route not in routes:
        hint = _c.did_you_mean(route, routes)
        raise ConfigError("--route", route, f"a route of {path}: one of {routes}"
                          + (f"; {hint}" if hint else ""))
    entry = cal[route]
    out = {"route": route, "file": str(path.resolve()), "sha256": hashlib.sha256(data).hexdigest(),
           "estimator": str(cal.get("estimator", ""))}
    for key in ("alpha", "density"):
        v = entry[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ConfigError(f"--calibration {path}: {route}.{key}", v, "a positive finite number")
        out[key] = float(v)
    return out


def _set_paths(overrides) -> set:
    """The dotted paths that ``--set`` items assign (spelled as field_path does)."""
    return {_c.normalise_path(_c.parse_override(o)[0]) for o in overrides}


def _config(args, extra=()) -> tuple:
    """(resolved config, calibration or None, placeholders in force): the file, then the
    calibration's alpha and rho, then ``--set`` (which wins)."""
    sch = schema()
    found: list = []
    raw = _c.load_file(args.config, sch, placeholders=found)
    cal = None
    if getattr(args, "calibration", None) is not None:
        cal = read_calibration(args.calibration, args.route)
        raw = _c.merge(raw, {"bonds": {"alpha": cal["alpha"]}, "material": {"density": cal["density"]}})
    elif getattr(args, "route", None) is not None:
        raise ConfigError("--route", args.route, "given with --calibration FILE (it picks a route "
                          "of that file)")
    overrides = list(args.set) + list(extra)
    raw = _c.apply_overrides(raw, overrides, sch)
    replaced = _set_paths(overrides) | ({"bonds.alpha", "material.density"} if cal else set())
    held = [p for p in found if p[0] not in replaced]
    return resolve(raw), cal, held


def _placeholder_warning(held):
    """Warn (printed, and recorded in the output) about the placeholder values in force."""
    if not held:
        return
    files = sorted({src for _, _, src in held})
    vals = " and ".join(f"{path} = {val!r}" for path, val, _ in held)
    sets = " ".join(f"--set {path}=..." for path, _, _ in held)
    warn.warn(f"{vals} {'is a placeholder' if len(held) == 1 else 'are placeholders'} (listed "
              f"under placeholders: in {', '.join(files)}), not the study's calibrated values; apply the "
              "calibration with --calibration results/paper/calibration.json (written by make run; "
              f"--route picks a route) or give the values ({sets})")


def _recorded(cal):
    """The calibration's record on the outputs (attributes ``calibration``, ...)."""
    if cal is None:
        return contextlib.nullcontext()
    return provenance.recorded(calibration=cal["route"], calibration_file=cal["file"],
                               calibration_sha256=cal["sha256"], calibration_alpha=cal["alpha"],
                               calibration_density=cal["density"],
                               calibration_estimator=cal["estimator"])


def _run(args) -> int:
    from .simulate import build, n_steps
    from .stream import run_to_file
    # --threads is the config field `threads` (the schema and check_threads validate it)
    extra = [] if args.threads is None else [f"threads={args.threads}"]
    cfg, cal, held = _config(args, extra)
    if args.quiet:
        cfg["output"]["progress"] = False
    check_target(args.output, args.force, _inputs(args, cfg))    # fail before the (long) run
    model, state = build(cfg, _assembly(cfg))
    _placeholder_warning(held)         # after build (its resolve clears the run's warning log)
    if cal is not None:
        print(f"calibration {cal['route']} of {args.calibration}: bonds.alpha = {cal['alpha']:.6g}, "
              f"material.density = {cal['density']:.6g} kg/m^3", file=sys.stderr)
    try:
        with _recorded(cal):
            attrs = run_to_file(model, state, args.output, overwrite=args.force)
    except (KeyboardInterrupt, Interrupted) as exc:
        if model.cfg["output"]["progress"]:
            sys.stderr.write("\n")                   # end the progress bar's line
        t = state.step * model.dt
        t_end = model.cfg["time"]["t_end"]
        raise Interrupted(f"at step {state.step} of {n_steps(t_end, model.dt)} (t = {t:.4g} s of "
                          f"time.t_end = {t_end:.4g} s)",
                          getattr(exc, "status", EXIT_INT)) from None
    print(f"wrote {args.output}: {attrs['n_particles']} discs, {attrs['n_bonds']} bonds, "
          f"{attrs['n_steps']} steps of {attrs['dt']:.4g} s")
    return 0


def _homogenise(args) -> int:
    from .homogenise import effective_moduli, to_dataset
    from .simulate import build
    cfg, cal, held = _config(args)
    check_target(args.output, args.force, _inputs(args, cfg))
    model, state = build(cfg, _assembly(cfg))
    _placeholder_warning(held)
    res = effective_moduli(state.pos, model.radius, model.width, model.bonds, model.mass)
    with _recorded(cal):
        ds = to_dataset(res, model.cfg)
    write_netcdf(ds, args.output, overwrite=args.force)
    print(f"wrote {args.output}: M = {float(ds['M']):.4g} Pa, "
          f"c_static = {float(ds['c_static']):.4g} m/s")
    return 0


def _validate(args) -> int:
    cfg, cal, held = _config(args)
    if args.json:
        print(json.dumps(cfg, indent=2, sort_keys=True))
    else:
        notes = {path: "placeholder (not calibrated)" for path, _, _ in held}
        if cal is not None:
            notes.update({k: f"calibration {cal['route']}" for k in ("bonds.alpha", "material.density")
                          if k not in _set_paths(args.set)})
        print(f"# {args.config}, resolved: every value, those that differ from the defaults marked "
              "'# default: ...'" if not args.changed else
              f"# {args.config}, resolved: the values that differ from the defaults")
        print(_c.annotated_yaml(cfg, defaults(), notes, changed_only=args.changed), end="")
    _placeholder_warning(held)
    return 0


def _schema(args) -> int:
    from common.config import markdown_table
    print(markdown_table(schema()) if args.markdown else json.dumps(schema(), indent=1), end="")
    return 0


def _common(p):
    p.add_argument("config", type=Path, help="YAML run config (see config/ and dem/schemas/run.json)")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="override one config field, e.g. --set bonds.alpha=0.5 (value read as YAML; "
                        "repeatable; wins over --calibration)")
    p.add_argument("--calibration", type=Path, default=None, metavar="calibration.json",
                   help="apply the calibrated bonds.alpha and material.density of the study "
                        "(results/paper/calibration.json, written by make run); recorded in the "
                        "output's attributes calibration, calibration_file, ...")
    p.add_argument("--route", default=None, metavar="ROUTE",
                   help=f"the calibration route: {HEADLINE_ROUTE} (the headline, default), "
                        "one_parameter or two_parameter (docs/calibration.md)")


def parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m dem",
                                     description="bondwave bonded-DEM engine (SI units)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run one simulation from a YAML config")
    _common(p)
    p.add_argument("-o", "--output", type=Path, required=True, help="netCDF file to write")
    p.add_argument("--force", action="store_true", help="replace an existing output file")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.add_argument("--threads", metavar="N", default=None,
                   help="numba threads of the engine (config field `threads`; 1 .. NUMBA_NUM_THREADS; "
                        "results do not depend on it); recorded as the output attribute `threads`")
    p.set_defaults(func=_run)
    h = sub.add_parser("homogenise", help="quasi-static effective moduli of an assembly")
    _common(h)
    h.add_argument("-o", "--output", type=Path, required=True, help="netCDF file to write")
    h.add_argument("--force", action="store_true", help="replace an existing output file")
    h.set_defaults(func=_homogenise)
    v = sub.add_parser("validate", help="print the resolved config as YAML (defaults filled; the "
                                        "values that differ from the defaults marked)")
    _common(v)
    v.add_argument("--changed", action="store_true", help="only the values that differ from the defaults")
    v.add_argument("--json", action="store_true", help="the resolved config as JSON (every value, no marks)")
    v.set_defaults(func=_validate)
    s = sub.add_parser("schema", help="print the config schema")
    s.add_argument("--markdown", action="store_true", help="as the docs/dem.md parameter table")
    s.set_defaults(func=_schema)
    return parser


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    return guard(lambda: args.func(args), "python -m dem", failures=_failures())


def _failures():
    from .simulate import SimulationError
    return (SimulationError,)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
