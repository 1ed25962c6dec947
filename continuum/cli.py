"""Command line: ``python -m continuum run CONFIG.yaml -o FEM.nc [--force] [--set a.b=v]`` (and
``validate [--changed|--json]``, ``schema``); every command and option: docs/cli.md.

Exit codes and the error policy are those of every bondwave CLI (``common.cli``): 0
success; 2 bad command line, config or output target (nothing is written); 130
interrupted; 3 an unexpected error (a bug, with its traceback).
"""
from __future__ import annotations

import argparse
import errno
import json
import sys
import time

from common.cli import EXIT_INT, Interrupted, guard
from common.errors import OutputError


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
    v = sub.add_parser("validate", help="validate a config and print it as YAML with defaults filled "
                                        "(the values that differ from the defaults marked)")
    v.add_argument("config", metavar="CONFIG.yaml")
    v.add_argument("--changed", action="store_true", help="only the values that differ from the defaults")
    v.add_argument("--json", action="store_true", help="the resolved config as JSON (every value, no marks)")
    for q in (r, v):
        q.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                       help="override one config field, e.g. --set mesh.h=1e-3 (value read as "
                            "YAML; repeatable)")
    sub.add_parser("schema", help="print the JSON schema of the config")
    return p


class _Progress:
    """A short progress line on stderr at most every ``every`` s of wall time."""

    def __init__(self, every: float = 2.0, quiet: bool = False):
        self.every, self.quiet = every, quiet
        self.t0 = time.perf_counter()
        self.last = self.t0
        self.n = self.n_steps = 0

    def __call__(self, n: int, n_steps: int):
        self.n, self.n_steps = n, n_steps          # where an interrupt stopped the run
        now = time.perf_counter()
        if not self.quiet and now - self.last >= self.every and n < n_steps:
            self.last = now
            print(f"continuum: step {n}/{n_steps} ({100 * n / max(n_steps, 1):.0f} %), "
                  f"{now - self.t0:.1f} s", file=sys.stderr, flush=True)


def main(argv=None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    return guard(lambda: _main(args), parser.prog)


def _main(args) -> int:
    from . import config as cfgmod

    if args.command == "schema":
        print(json.dumps(cfgmod.schema(), indent=2))
        return 0
    cfg = cfgmod.load(args.config, args.set)
    if args.command == "validate":
        full = cfgmod.resolve(cfg)
        if args.json:
            print(json.dumps(full, indent=2, sort_keys=True))
            return 0
        from common.config import annotated_yaml
        derived = full.pop("material_derived")
        print(f"# {args.config}, resolved: " + ("the values that differ from the defaults" if args.changed
              else "every value, those that differ from the defaults marked '# default: ...'"))
        print(annotated_yaml(full, cfgmod.defaults(), changed_only=args.changed), end="")
        print("# derived from material (not a config field):\n# " + ", ".join(
            f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in derived.items()))
        return 0
    from common.io import check_target
    from .run import run
    cfgmod.resolve(cfg)                   # the config's errors first, then the target's
    check_target(args.output, args.force, [args.config])    # never write over the config
    t0 = time.perf_counter()
    progress = _Progress(quiet=args.quiet)
    try:
        ds = run(cfg, out=args.output, overwrite=args.force, progress=progress)
    except (KeyboardInterrupt, Interrupted) as exc:
        where = f"at step {progress.n} of {progress.n_steps}" if progress.n_steps else "before the run"
        raise Interrupted(where, getattr(exc, "status", EXIT_INT)) from None
    except OSError as exc:        # the VTU snapshot series (meshio) on a full disk
        if exc.errno in (errno.ENOSPC, errno.EFBIG, errno.EDQUOT):
            raise OutputError(f"output {args.output}: not enough space for the snapshot fields "
                              f"({exc.strerror}); nothing was written") from None
        raise
    if not args.quiet:
        a = ds.attrs
        print(f"continuum: wrote {args.output} ({a['numerics.n_dofs']} DOFs, {a['numerics.n_steps']} "
              f"steps of {a['numerics.dt']:.4g} s, {time.perf_counter() - t0:.1f} s)", file=sys.stderr)
    return 0
