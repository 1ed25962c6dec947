"""Command line: ``python -m continuum run CONFIG.yaml -o FEM.nc [--force]``.

Exit codes: 0 success; 2 bad command line, bad config or an existing output
without ``--force`` (no output file is written); 1 an unexpected failure.
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from dem.io import OutputExistsError

from .errors import ConfigError


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m continuum",
        description="Continuum twin of the bonded-DEM column: plane-strain P1 FEM with lumped "
                    "mass and central differences (SI units).")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    r = sub.add_parser("run", help="run one case from a YAML config and write one netCDF",
                       description="Run one case; the netCDF appears only when complete. Snapshot "
                                   "fields (if snapshots.times is set) go to <OUT stem>_fields/.")
    r.add_argument("config", metavar="CONFIG.yaml", help="run configuration (see continuum/schemas/run.json)")
    r.add_argument("-o", "--output", required=True, metavar="FEM.nc", help="output netCDF file")
    r.add_argument("--force", action="store_true", help="overwrite an existing output")
    r.add_argument("-q", "--quiet", action="store_true", help="no progress lines")
    v = sub.add_parser("validate", help="validate a config and print it with defaults filled")
    v.add_argument("config", metavar="CONFIG.yaml")
    sub.add_parser("schema", help="print the JSON schema of the config")
    return p


class _Progress:
    """A short progress line on stderr at most every ``every`` s of wall time."""

    def __init__(self, every: float = 2.0):
        self.every = every
        self.t0 = time.perf_counter()
        self.last = self.t0

    def __call__(self, n: int, n_steps: int):
        now = time.perf_counter()
        if now - self.last >= self.every and n < n_steps:
            self.last = now
            print(f"continuum: step {n}/{n_steps} ({100 * n / max(n_steps, 1):.0f} %), "
                  f"{now - self.t0:.1f} s", file=sys.stderr, flush=True)


def main(argv=None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    from . import config as cfgmod

    if args.command == "schema":
        print(json.dumps(cfgmod.schema(), indent=2))
        return 0
    try:
        cfg = cfgmod.load(args.config)
        if args.command == "validate":
            print(json.dumps(cfgmod.resolve(cfg), indent=2, sort_keys=True))
            return 0
        from .run import run
        t0 = time.perf_counter()
        ds = run(cfg, out=args.output, overwrite=args.force,
                 progress=None if args.quiet else _Progress())
    except (ConfigError, OutputExistsError, FileNotFoundError) as exc:
        print(f"{parser.prog}: error: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        a = ds.attrs
        print(f"continuum: wrote {args.output} ({a['numerics.n_dofs']} DOFs, {a['numerics.n_steps']} "
              f"steps of {a['numerics.dt']:.4g} s, {time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    return 0
