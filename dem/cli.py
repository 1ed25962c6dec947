"""Command line: ``python -m dem run CONFIG.yaml -o RUN.nc [--set a.b=v ...]`` (and
``homogenise``, ``validate``, ``schema``). Exit codes and error policy: ``common.cli``."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from common.cli import EXIT_INT, Interrupted, guard
from common.errors import ConfigError
from common.io import check_target, write_netcdf

from .config import check_extent, load, schema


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


def _run(args) -> int:
    from .simulate import build, n_steps
    from .stream import run_to_file
    # --threads is the config field `threads` (the schema and check_threads validate it)
    extra = [] if args.threads is None else [f"threads={args.threads}"]
    cfg = load(args.config, list(args.set) + extra)
    if args.quiet:
        cfg["output"]["progress"] = False
    check_target(args.output, args.force, _inputs(args, cfg))    # fail before the (long) run
    model, state = build(cfg, _assembly(cfg))
    try:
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
    cfg = load(args.config, args.set)
    check_target(args.output, args.force, _inputs(args, cfg))
    model, state = build(cfg, _assembly(cfg))
    res = effective_moduli(state.pos, model.radius, model.width, model.bonds, model.mass)
    ds = to_dataset(res, model.cfg)
    write_netcdf(ds, args.output, overwrite=args.force)
    print(f"wrote {args.output}: M = {float(ds['M']):.4g} Pa, "
          f"c_static = {float(ds['c_static']):.4g} m/s")
    return 0


def _validate(args) -> int:
    print(json.dumps(load(args.config, args.set), indent=2, sort_keys=True))
    return 0


def _schema(args) -> int:
    from common.config import markdown_table
    print(markdown_table(schema()) if args.markdown else json.dumps(schema(), indent=1), end="")
    return 0


def _common(p):
    p.add_argument("config", type=Path, help="YAML run config (see config/ and dem/schemas/run.json)")
    p.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                   help="override one config field, e.g. --set bonds.alpha=0.5 (value read as YAML; "
                        "repeatable)")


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
    v = sub.add_parser("validate", help="print the resolved config (defaults filled)")
    _common(v)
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
