"""Bit-identity check of the DEM engine across refactors (not a test: it needs a recorded baseline).

    python -m benchmarks.verify_engine record DIR     # run the cases, write DIR/<case>.nc
    python -m benchmarks.verify_engine compare A B    # max relative difference per variable

Cases: the paper study's Fig. 8 and Fig. 11 runs (seed 0, one thread) plus variants that
exercise Rayleigh and local damping, crack growth, snapshots, a coarse output interval and
contacts.
The relative difference of a variable is max |a - b| / max |a| over the whole array, so a
quantity that is ~0 at some times (a region before the wave arrives) is judged on its scale.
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


def record(folder: Path):
    from dem.simulate import simulate
    folder.mkdir(parents=True, exist_ok=True)
    for name, cfg in cases().items():
        ds = simulate(cfg)
        target = folder / f"{name}.nc"
        if target.exists():
            sys.exit(f"{target} exists; give an empty folder")
        ds.to_netcdf(target)
        print(f"{name}: {ds.attrs['n_steps']} steps, {int(ds.event_time.size)} events -> {target}")


# the bound on a change of the paper study's numbers (relative, per variable)
TOLERANCE = 1e-12


def compare(a: Path, b: Path) -> float:
    """Largest relative difference over every case file in ``a`` and its namesake in ``b``
    (inf for a missing file, a shape, NaN-pattern or dt / n_steps mismatch); prints each
    variable that differs and a PASS / FAIL line against TOLERANCE."""
    worst, where = 0.0, ""
    files = sorted(a.glob("*.nc"))
    if not files:
        print(f"no case files in {a}")
        return np.inf
    for fa in sorted(a.glob("*.nc")):
        fb = b / fa.name
        if not fb.exists():
            print(f"{fa.stem}: missing in {b}")
            worst, where = np.inf, fa.stem
            continue
        with xr.open_dataset(fa) as da, xr.open_dataset(fb) as db:
            for name in da.data_vars:
                x = np.asarray(da[name].values, dtype=float)
                y = np.asarray(db[name].values, dtype=float)
                if x.shape != y.shape:
                    print(f"{fa.stem}.{name}: shape {x.shape} vs {y.shape}")
                    worst, where = np.inf, f"{fa.stem}.{name}"
                    continue
                scale = np.nanmax(np.abs(x)) if x.size and np.isfinite(x).any() else 0.0
                diff = np.nanmax(np.abs(x - y)) if x.size else 0.0
                same_nan = np.array_equal(np.isnan(x), np.isnan(y))
                rel = diff / scale if scale > 0 else diff
                if not same_nan:
                    rel = np.inf
                if rel > 0:
                    print(f"{fa.stem}.{name}: max rel diff {rel:.3g}")
                if rel > worst:
                    worst, where = rel, f"{fa.stem}.{name}"
            for key in ("dt", "dt_critical", "n_steps"):
                if da.attrs.get(key) != db.attrs.get(key):
                    print(f"{fa.stem}: attribute {key} {da.attrs.get(key)} vs {db.attrs.get(key)}")
                    worst, where = np.inf, f"{fa.stem}.{key}"
    if worst == 0:
        print("bit-identical")
    else:
        verdict = "PASS" if worst < TOLERANCE else "FAIL"
        print(f"largest relative difference {worst:.3g} ({where}): {verdict} (bound {TOLERANCE:g})")
    return worst


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks.verify_engine", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("record")
    r.add_argument("folder", type=Path)
    c = sub.add_parser("compare")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = p.parse_args(argv)
    if args.cmd == "record":
        record(args.folder)
    else:
        return 0 if compare(args.a, args.b) < TOLERANCE else 1


if __name__ == "__main__":
    sys.exit(main())
