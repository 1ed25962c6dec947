"""The rounds of many ``benchmarks.dem --scaling`` sessions, pooled and split by the one-thread rate.

    python -m benchmarks.scaling_pool results/bench/dem-*.json
    python -m benchmarks.scaling_pool results/bench/dem-2026122[12]*.json --after 20261221T181157Z
    python -m benchmarks.scaling_pool results/bench/dem-*.json --cuts 7.5,8,8.5,9 --json pool.json

On a shared VM a session's medians mix the machine's states. Pooled over sessions, every
round's one- and two-thread rates (particle-steps/s) show how they move: here the one-thread
rate has two modes and the two-thread rate one, so the speed-up is set largely by the mode
the one-thread timing fell in. This prints the pooled percentiles of both rates, then for
each cut c (1e6 particle-steps/s) the rounds whose one-thread rate is below c and those at or
above it: the median rates, speed-up and paired ceiling of each. The cut is a free setting,
so several are given; a conclusion must hold for all of them. Only sessions of the most
common disc count are pooled (``--n`` for another); ``--after`` keeps the sessions whose
JSON file stamp (dem-<UTC time>.json) is at or after the given one (an engine version's
start). Statistics of recorded timings: nothing is timed here.
"""
from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from benchmarks._cli import check_json, write_json

DEFAULT_CUTS = (8.0, 8.5, 9.0, 9.5)


def load_rounds(paths, n=None, after=None):
    """Pooled per-round arrays of the scaling sessions among ``paths`` (JSON files of
    benchmarks.dem): one, many (s/step on 1 and on n threads), ceiling (the paired ceiling's
    ratio), the disc count and the files used. Files without a ``scaling`` record are
    skipped; an unreadable file is an error naming it."""
    sessions = []
    for p in map(Path, paths):
        if after is not None and _stamp(p) < after:
            continue
        try:
            rec = json.loads(p.read_text())
        except (OSError, ValueError) as e:
            raise ValueError(f"{p}: not a readable benchmarks.dem JSON file ({e})") from None
        s = rec.get("scaling") if isinstance(rec, dict) else None
        if s:
            sessions.append((p, s))
    if not sessions:
        raise ValueError("no --scaling session among the files given"
                         + (f" at or after {after}" if after else ""))
    if n is None:
        n = Counter(s["n_discs"] for _, s in sessions).most_common(1)[0][0]
    used = [(p, s) for p, s in sessions if s["n_discs"] == n]
    if not used:
        raise ValueError(f"--n {n}: no session of that disc count (found "
                         f"{sorted({s['n_discs'] for _, s in sessions})})")
    cat = lambda key: np.concatenate([np.asarray(s[key], float) for _, s in used])
    return cat("s_per_step_1"), cat("s_per_step_n"), cat("ceiling_per_round"), n, [p for p, _ in used]


def _stamp(path: Path) -> str:
    """The UTC stamp of a benchmarks.dem JSON name, dem-20261221T195528Z.json -> 20261221T195528Z."""
    return path.stem.split("-", 1)[1] if "-" in path.stem else path.stem


def pool(one, many, ceiling, n, cuts=DEFAULT_CUTS):
    """Percentiles of the pooled rates and, per cut, the medians below and at or above it."""
    r1, rn = n / one / 1e6, n / many / 1e6
    speedup = one / many
    q = (10, 25, 50, 75, 90)
    out = {"rounds": int(one.size), "n_discs": int(n), "percentiles": list(q),
           "rate_1_percentiles_1e6": np.percentile(r1, q).tolist(),
           "rate_n_percentiles_1e6": np.percentile(rn, q).tolist(),
           "speedup_median": float(np.median(speedup)),
           "ceiling_median": float(np.median(ceiling)),
           "corr_rate_1_speedup": float(np.corrcoef(r1, speedup)[0, 1]),
           "corr_rate_n_speedup": float(np.corrcoef(rn, speedup)[0, 1]), "cuts": []}
    for c in cuts:
        row = {"cut_1e6": float(c)}
        for side, m in (("below", r1 < c), ("above", r1 >= c)):
            row[side] = ({"rounds": int(m.sum()), "rate_1_1e6": float(np.median(r1[m])),
                          "rate_n_1e6": float(np.median(rn[m])),
                          "speedup": float(np.median(speedup[m])),
                          "ceiling": float(np.median(ceiling[m]))} if m.any()
                         else {"rounds": 0})
        out["cuts"].append(row)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks.scaling_pool", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", help="benchmarks.dem JSON files (others are skipped)")
    p.add_argument("--n", type=int, help="disc count of the sessions to pool (default: the most common)")
    p.add_argument("--after", metavar="STAMP",
                   help="only files stamped at or after STAMP (UTC, as in dem-20261221T181157Z.json)")
    p.add_argument("--cuts", default=",".join(f"{c:g}" for c in DEFAULT_CUTS),
                   help="comma-separated one-thread rates (1e6 particle-steps/s) to split at "
                        "(default %(default)s)")
    p.add_argument("--json", type=Path, help="also write the figures to this new JSON file")
    args = p.parse_args(argv)
    check_json(p, args.json)
    try:
        cuts = [float(x) for x in args.cuts.split(",")]
    except ValueError:
        cuts = []
    if not cuts or min(cuts) <= 0:
        p.error(f"--cuts {args.cuts!r}: comma-separated positive rates in 1e6 particle-steps/s")
    if args.n is not None and args.n < 1:
        p.error(f"--n {args.n}: a disc count, at least 1")
    try:
        one, many, ceiling, n, used = load_rounds(args.files, args.n, args.after)
    except ValueError as e:
        p.error(str(e))
    r = pool(one, many, ceiling, n, cuts)
    r["files"] = [str(x) for x in used]
    pc = "/".join(str(x) for x in r["percentiles"])
    print(f"{len(used)} --scaling sessions, {r['rounds']} rounds, {n} discs: speed-up median "
          f"{r['speedup_median']:.2f}, paired ceiling {r['ceiling_median']:.2f}")
    print(f"  1 thread, 1e6 particle-steps/s, percentiles {pc}: "
          + " ".join(f"{x:.2f}" for x in r["rate_1_percentiles_1e6"]))
    print(f"  2+ threads, percentiles {pc}: " + " ".join(f"{x:.2f}" for x in r["rate_n_percentiles_1e6"]))
    print(f"  correlation of the speed-up with the 1-thread rate {r['corr_rate_1_speedup']:.2f}, "
          f"with the 2-thread rate {r['corr_rate_n_speedup']:.2f}")
    for row in r["cuts"]:
        parts = []
        for side in ("below", "above"):
            s = row[side]
            parts.append(f"{side} {s['rounds']} rounds" + (
                f": 1t {s['rate_1_1e6']:.2f}, 2t {s['rate_n_1e6']:.2f}, speed-up {s['speedup']:.2f}, "
                f"ceiling {s['ceiling']:.2f}" if s["rounds"] else ""))
        print(f"  split at 1t = {row['cut_1e6']:g}e6: " + "; ".join(parts))
    if args.json:
        write_json(r, args.json)
        print(f"JSON -> {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
