"""Command line: ``python -m dem run CONFIG.yaml -o RUN.nc`` (and ``homogenise``)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .config import ConfigError, load
from .io import OutputExistsError, check_target, write_netcdf


def _run(args) -> int:
    from .simulate import simulate
    cfg = load(args.config)
    if args.quiet:
        cfg["output"]["progress"] = False
    check_target(args.output, args.force)          # fail before the (long) run
    ds = simulate(cfg)
    write_netcdf(ds, args.output, overwrite=args.force)
    print(f"wrote {args.output}: {ds.attrs['n_particles']} discs, {ds.attrs['n_bonds']} bonds, "
          f"{ds.attrs['n_steps']} steps of {ds.attrs['dt']:.4g} s")
    return 0


def _homogenise(args) -> int:
    from .homogenise import homogenise_config
    cfg = load(args.config)
    check_target(args.output, args.force)
    ds = homogenise_config(cfg)
    write_netcdf(ds, args.output, overwrite=args.force)
    print(f"wrote {args.output}: M = {float(ds['M']):.4g} Pa, "
          f"c_static = {float(ds['c_static']):.4g} m/s")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m dem",
                                     description="bondwave bonded-DEM engine (SI units)")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run one simulation from a YAML config")
    p.add_argument("config", type=Path, help="YAML run config (see config/ and dem/schemas/run.json)")
    p.add_argument("-o", "--output", type=Path, required=True, help="netCDF file to write")
    p.add_argument("--force", action="store_true", help="replace an existing output file")
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run)
    h = sub.add_parser("homogenise", help="quasi-static effective moduli of an assembly")
    h.add_argument("config", type=Path, help="YAML run config (assembly, bonds, material)")
    h.add_argument("-o", "--output", type=Path, required=True, help="netCDF file to write")
    h.add_argument("--force", action="store_true", help="replace an existing output file")
    h.set_defaults(func=_homogenise)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ConfigError, OutputExistsError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # noqa: BLE001 - a run error must not leave a traceback-only exit
        from .simulate import SimulationError
        if isinstance(exc, SimulationError):
            print(f"error: {exc}", file=sys.stderr)
            return 1
        raise
