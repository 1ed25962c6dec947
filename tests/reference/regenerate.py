"""Recompute the reference results of tests/test_reference.py and write them.

    python -m tests.reference.regenerate --reason "why the numbers moved"
    python -m tests.reference.regenerate --check      # only print the change, write nothing
    python -m tests.reference.regenerate --from-source --reason "..."   # re-derive the case

Run from the repository root. Each quantity is printed with its change against the stored
reference as a multiple of its round-off floor. Without ``--from-source`` the case is the
stored config (the code changed, the case did not); with it, config/paper/fig08.yaml cut
to 300 us, its time step fixed to the one the build chooses. An intended change of the
numbers updates the references in the same commit, and the commit message says why.
"""
from __future__ import annotations

import argparse
import sys
import time

from tests.reference import cases


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m tests.reference.regenerate", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--check", action="store_true", help="compare only; write nothing")
    p.add_argument("--from-source", action="store_true",
                   help=f"take the case from {cases.SOURCE.relative_to(cases.ROOT)} again")
    p.add_argument("--reason", default="", help="why the references change (stored with them)")
    args = p.parse_args(argv)
    stored = cases.load() if cases.HISTORY_FILE.exists() and cases.TABLE_FILE.exists() else None
    if stored is None and args.check:
        print(f"no stored references in {cases.HERE}")
        return 1
    cfg = (cases.fixed_dt_config(cases.source_config()) if args.from_source or stored is None
           else stored["config"])
    t0 = time.perf_counter()
    cur = cases.compute(cfg)
    print(f"computed in {time.perf_counter() - t0:.1f} s: {cur['n_steps']} steps, dt {cur['dt']!r}")
    moved = False
    if stored is not None:
        for v in cases.compare(cur, stored):
            print(("  " if v.passed else "! ") + str(v))
            moved |= not v.passed
        print("beyond the round-off floor: " + ("yes" if moved else "no, the references hold"))
    if args.check:
        return 1 if moved else 0
    if stored is not None and not args.reason:
        print("give --reason: it is stored with the references (and say it in the commit message)")
        return 2
    cases.save(cur, args.reason)
    for f in (cases.HISTORY_FILE, cases.TABLE_FILE):
        print(f"wrote {f.relative_to(cases.ROOT)} ({f.stat().st_size / 1024:.1f} kB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
