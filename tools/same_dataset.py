"""Are two collected datasets the same result? Exit 0 if so, 1 with the differences listed.

    python tools/same_dataset.py A.nc B.nc [--folders DIR_A DIR_B]

Same variables, coordinates, dimensions, values (bit for bit, NaN equal to NaN), variable
attributes and global attributes. Three things may differ between two runs of one workflow and are
not results: provenance time stamps / host names (attributes named like ``created``, ``date``,
``timestamp``, ``host``) and measured run times (variables named like ``wall_time``,
``elapsed``), which are ignored, and the run's own output folder, which appears in a recorded
config: ``--folders`` replaces DIR_A by DIR_B in A's text attributes before comparing.
"""
from __future__ import annotations

import argparse
import re
import sys

import numpy as np
import xarray as xr

# attribute names that record when/where a run happened, not what it computed
PROVENANCE = re.compile(r"(^|[._])(created|date|datetime|timestamp|time_stamp|history|host|hostname)"
                        r"($|[._])", re.IGNORECASE)
# variables that measure how long a run took, not what it computed
TIMING = re.compile(r"(^|_)(wall_time|wall_clock|elapsed|cpu_time|run_time|runtime)($|_)", re.IGNORECASE)


def _norm(value, folders):
    if isinstance(value, str) and folders:
        return value.replace(str(folders[0]), str(folders[1]))
    return value


def _same_attr(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=np.asarray(a).dtype.kind == "f")
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    return a == b


def _attrs(name, a: dict, b: dict, folders) -> list[str]:
    out = []
    for key in sorted(set(a) | set(b)):
        if PROVENANCE.search(key):
            continue
        if key not in a or key not in b:
            out.append(f"{name}: attribute {key!r} only in {'B' if key in b else 'A'}")
        elif not _same_attr(_norm(a[key], folders), b[key]):
            out.append(f"{name}: attribute {key!r} differs: {str(a[key])[:200]!r} vs {str(b[key])[:200]!r}")
    return out


def differences(a: xr.Dataset, b: xr.Dataset, folders=None) -> list[str]:
    """Human-readable list of every difference that is a result (empty = same)."""
    out = []
    if dict(a.sizes) != dict(b.sizes):
        out.append(f"dimensions differ: {dict(a.sizes)} vs {dict(b.sizes)}")
    names_a = set(a.variables)
    names_b = set(b.variables)
    for n in sorted(names_a ^ names_b):
        out.append(f"variable {n!r} only in {'A' if n in names_a else 'B'}")
    for n in sorted(names_a & names_b):
        if TIMING.search(n) and n not in a.dims:
            continue
        va, vb = a[n].variable, b[n].variable
        if va.dims != vb.dims:
            out.append(f"{n}: dims {va.dims} vs {vb.dims}")
            continue
        x, y = va.values, vb.values
        if x.dtype.kind in "fc" and y.dtype.kind in "fc":
            same = x.shape == y.shape and np.array_equal(x, y, equal_nan=True)
        else:
            same = x.shape == y.shape and np.array_equal(x, y)
        if not same:
            out.append(f"{n}: values differ (A={np.ravel(x)[:6]} B={np.ravel(y)[:6]})")
        out += _attrs(n, va.attrs, vb.attrs, folders)
    out += _attrs("global", a.attrs, b.attrs, folders)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--folders", nargs=2, metavar=("DIR_A", "DIR_B"),
                    help="A's output folder and B's: replaced in text attributes before comparing")
    args = ap.parse_args(argv)
    with xr.open_dataset(args.a) as a, xr.open_dataset(args.b) as b:
        diff = differences(a.load(), b.load(), args.folders)
    for line in diff:
        print(line)
    if not diff:
        print(f"same: {args.a} == {args.b}")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
