"""Bit-identity check of the DEM engine across refactors (not a test: it needs a recorded baseline).

    python -m benchmarks.verify_engine record DIR     # run the cases, write DIR/<case>.nc
    python -m benchmarks.verify_engine compare A B    # max relative difference per variable
    python -m benchmarks.verify_engine record F --perturb-ulp   # A's engine, positions +-1 ulp
    python -m benchmarks.verify_engine compare A B --floor F    # B judged against that floor

Cases: the paper study's Fig. 8 and Fig. 11 runs (seed 0, one thread) plus variants that
exercise Rayleigh and local damping, crack growth, snapshots, a coarse output interval and
contacts.
The relative difference of a variable is max |a - b| / max |a| over the whole array, so a
quantity that is ~0 at some times (a region before the wave arrives) is judged on its scale.

A change that is not bit-identical (other rounding, same arithmetic to round-off) is judged
against the round-off floor of each case: the same engine as A with every initial position
moved by one ulp (``--perturb-ulp``, after the bonds are made). The paper runs amplify such
a perturbation to 1e-12-4e-12 of their velocities over their 2000-3000 steps, and a run with
local damping (sign of the velocity) to 1e-2, so no rounding change meets a fixed 1e-12 there.
With ``--floor F`` a variable passes if its difference is below TOLERANCE or at most
FLOOR_FACTOR times the floor's; n_steps must match and dt, dt_critical agree to DT_RTOL.
The test suite judges its own round-off the same way, with this perturbation and this factor
(tests/roundoff.py; the floor there is measured per output time, over two seeds).
"""
from __future__ import annotations

import argparse
import copy
import sys
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]


def _load(path):
    try:
        from common.config import load
    except ImportError:
        from dem.config import load
    return load(path)


def cases():
    fig08 = _load(ROOT / "config/paper/fig08.yaml")
    fig11 = _load(ROOT / "config/paper/fig11.yaml")
    fig06 = _load(ROOT / "config/paper/fig06.yaml")
    out = {"fig08": fig08, "fig11": fig11, "fig06_rayleigh": fig06}
    local = copy.deepcopy(fig08)
    local["damping"] = {**local["damping"], "type": "local", "local": 0.3}
    local["time"]["t_end"] = 2e-4
    out["fig08_local"] = local
    grow = copy.deepcopy(fig08)
    grow["bonds"].update(fracture="grow", surface_energy=0.02)
    grow["time"]["t_end"] = 1.5e-4
    grow["output"].update(interval=1e-6, snapshots=[2e-5, 1e-4])
    out["fig08_grow"] = grow
    # contacts on (the paper's runs have none): the 10 m/s drive presses discs together
    touch = copy.deepcopy(fig08)
    touch["contacts"] = {**touch.get("contacts", {}), "enabled": True}
    touch["time"]["t_end"] = 2e-4
    out["fig08_contacts"] = touch
    for cfg in out.values():
        cfg["output"]["progress"] = False
    return out


def perturb_ulp(pos, seed=0):
    """Move every coordinate by one ulp, up or down at random (seeded), in place."""
    up = np.random.default_rng(seed).random(pos.shape) < 0.5
    pos[:] = np.nextafter(pos, np.where(up, np.inf, -np.inf))


def record(folder: Path, perturb: bool = False):
    from dem import simulate
    folder.mkdir(parents=True, exist_ok=True)
    for name, cfg in cases().items():
        target = folder / f"{name}.nc"
        if target.exists():
            sys.exit(f"{target} exists; give an empty folder")
        model, state = simulate.build(cfg)
        if perturb:
            perturb_ulp(state.pos)
        ds = simulate.run(model, state)
        ds.attrs["verify_perturb_ulp"] = int(perturb)
        ds.to_netcdf(target)
        print(f"{name}: {ds.attrs['n_steps']} steps, {int(ds.event_time.size)} events -> {target}")


# the bound on a change of the paper study's numbers (relative, per variable)
TOLERANCE = 1e-12
FLOOR_FACTOR = 10.0   # a change passes at up to this multiple of a 1-ulp perturbation's effect
DT_RTOL = 1e-14       # dt and dt_critical may move by a few ulp (the stiffnesses' round-off)


def _rel(x, y):
    """max |x - y| / max |x| (inf if the shapes or NaN patterns differ)."""
    if x.shape != y.shape:
        return np.inf
    if not np.array_equal(np.isnan(x), np.isnan(y)):
        return np.inf
    scale = np.nanmax(np.abs(x)) if x.size and np.isfinite(x).any() else 0.0
    diff = np.nanmax(np.abs(x - y)) if x.size else 0.0
    return diff / scale if scale > 0 else diff


def compare(a: Path, b: Path, floor: Path | None = None) -> float:
    """Largest relative difference over every case file in ``a`` and its namesake in ``b``
    (inf for a missing file, a shape, NaN-pattern or dt / n_steps mismatch); prints each
    variable that differs and a PASS / FAIL line against TOLERANCE. With ``floor`` (the
    cases recorded with --perturb-ulp by A's engine) each difference above TOLERANCE is
    also printed as a multiple of the floor's, and the figure returned is the largest
    rel / (FLOOR_FACTOR * floor's rel) above 1 (inf for a mismatch of files, shapes, NaNs,
    n_steps, or a floor not recorded with --perturb-ulp): 0 for PASS, a change at the
    round-off floor, and positive for FAIL."""
    worst, where = 0.0, ""
    verdict_floor = 0.0
    files = sorted(a.glob("*.nc"))
    if not files:
        print(f"no case files in {a}")
        return np.inf
    for fa in files:
        fb = b / fa.name
        ff = floor / fa.name if floor is not None else None
        missing = [f for f in (fb, ff) if f is not None and not f.exists()]
        if missing:
            print(f"{fa.stem}: missing in {missing[0].parent}")
            worst, where, verdict_floor = np.inf, fa.stem, np.inf
            continue
        with xr.open_dataset(fa) as da, xr.open_dataset(fb) as db:
            dfl = xr.open_dataset(ff) if ff is not None else None
            try:
                if dfl is not None and dfl.attrs.get("verify_perturb_ulp") != 1:
                    print(f"{ff}: not recorded with --perturb-ulp, so not a round-off floor")
                    verdict_floor = np.inf
                for name in da.data_vars:
                    others = [d for d in (db, dfl) if d is not None and name not in d.data_vars]
                    if others:
                        print(f"{fa.stem}.{name}: missing in {b if others[0] is db else floor}")
                        worst, where, verdict_floor = np.inf, f"{fa.stem}.{name}", np.inf
                        continue
                    x = np.asarray(da[name].values, dtype=float)
                    y = np.asarray(db[name].values, dtype=float)
                    rel = _rel(x, y)
                    if x.shape != y.shape:
                        print(f"{fa.stem}.{name}: shape {x.shape} vs {y.shape}")
                    if rel > worst:
                        worst, where = rel, f"{fa.stem}.{name}"
                    if rel > 0 and dfl is None:
                        print(f"{fa.stem}.{name}: max rel diff {rel:.3g}")
                    elif rel > TOLERANCE:
                        fl = _rel(x, np.asarray(dfl[name].values, dtype=float))
                        excess = rel / (FLOOR_FACTOR * fl) if fl > 0 else np.inf
                        print(f"{fa.stem}.{name}: max rel diff {rel:.3g}, floor {fl:.3g} "
                              f"({rel / fl if fl > 0 else np.inf:.2f} x)")
                        verdict_floor = max(verdict_floor, excess if excess > 1 else 0.0)
                for key in ("dt", "dt_critical", "n_steps"):
                    va, vb = da.attrs.get(key), db.attrs.get(key)
                    if va == vb:
                        continue
                    near = (dfl is not None and key != "n_steps" and va is not None and vb is not None
                            and abs(vb - va) <= DT_RTOL * abs(va))
                    print(f"{fa.stem}: attribute {key} {va} vs {vb}"
                          + (f" (within {DT_RTOL:g} relative)" if near else ""))
                    if not near:
                        worst, where, verdict_floor = np.inf, f"{fa.stem}.{key}", np.inf
            finally:
                if dfl is not None:
                    dfl.close()
    if worst == 0:
        print("bit-identical")
        return 0.0
    verdict = "PASS" if worst < TOLERANCE else "FAIL"
    print(f"largest relative difference {worst:.3g} ({where}): {verdict} (bound {TOLERANCE:g})")
    if floor is None:
        return worst
    print(f"against the round-off floor ({floor}): {'PASS' if verdict_floor == 0 else 'FAIL'} "
          f"(every difference below {TOLERANCE:g} or within {FLOOR_FACTOR:g} x the floor's)")
    return verdict_floor


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks.verify_engine", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("folder", type=Path)
    r.add_argument("--perturb-ulp", action="store_true",
                   help="move every initial position by one ulp: the cases' round-off floor")
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    c.add_argument("--floor", type=Path, default=None,
                   help="cases recorded by A's engine with --perturb-ulp: judge B against them")
    args = p.parse_args(argv)
    if args.cmd == "record":
        record(args.folder, args.perturb_ulp)
    elif args.floor is not None:
        return 0 if compare(args.a, args.b, args.floor) == 0 else 1
    else:
        return 0 if compare(args.a, args.b) < TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
