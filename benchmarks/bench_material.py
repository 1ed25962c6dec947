"""Relaxed-moduli solvers of the material speed (issue 26): SuperLU, CHOLMOD, CG + AMG on a
periodic cell of the paper's packing (Fig. 8's bonds, α = 0.414), tiled t × t to 10⁴-10⁵ discs
(the tiling is the same periodic medium, so C must not change: the last column compares the
solvers with SuperLU). Targets (BENCHMARKS.md): relaxed moduli of a 10⁵-disc cell ≤ 30 s on one
core; 10⁶ discs ≤ 10 min within 2 kB/disc.

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 python -m benchmarks.bench_material \
        [--size 0.094] [--tiles 3,6,8] [--solvers superlu,cholmod,amg] [--no-markdown]

Rewrites its block `material-solvers` of BENCHMARKS.md (unless --no-markdown): per (discs,
solver) the CPU time of the whole solve (the one-core figure) and the wall times of assembly,
factorisation or setup, the three solves and the total. A solver that is not installed is a
row that says so.
"""
from __future__ import annotations

import argparse
import resource
import time

import numpy as np

ALPHA = 0.414            # the headline admissible route's α (docs/calibration.md)
FIGURE = 8


def measure(size: float, tiles, solvers, seed: int = 1000, amg_max: int = 20_000) -> tuple[list[dict], str]:
    from dem import bloch, homogenise
    from study.paper import material as mt                   # the study's cell and bonds, as the workflow cuts them
    from study.paper.dispersion import cell_case
    bonds = mt.figure_bonds([FIGURE], ALPHA)[FIGURE]
    t0 = time.perf_counter()
    cell, _ = mt.square_cell(size, seed)
    setup = f"a {1e3 * size:g} mm Fig. {FIGURE} cell (seed {seed}, {cell.n} discs, cut in {time.perf_counter() - t0:.1f} s)"
    print(setup, flush=True)
    sub, _, _ = cell_case(cell, bonds)
    rows = []
    for t in tiles:
        big = homogenise.tile_cell(sub, t, t)
        bb = bloch.cell_bonds(big, bonds["cutoff_gap"], bonds["alpha"], bonds["intact_fraction"],
                              bonds["modulus"], bonds["poisson"])
        ref = None
        for solver in solvers:
            if solver == "amg" and big.n > amg_max:
                rows.append({"discs": big.n, "solver": solver, "failed": f"skipped (more than {amg_max} discs: minutes)"})
                continue
            tm = {}
            cpu = time.process_time()
            try:
                C = homogenise.relaxed_periodic_moduli(big, bb, solver=solver, timing=tm)
            except (ValueError, RuntimeError, MemoryError, ImportError) as exc:
                rows.append({"discs": big.n, "solver": solver, "failed": str(exc)})
                print(f"{big.n} discs, {solver}: failed: {exc}", flush=True)
                continue
            cpu = time.process_time() - cpu
            ref = C if ref is None else ref
            row = {"discs": big.n, "tiles": t, "solver": solver, "dofs": tm["dofs"], "cpu_s": cpu,
                   "assemble_s": tm["assemble_s"], "factor_s": tm["factor_s"], "solve_s": tm["solve_s"],
                   "total_s": tm["total_s"], "diff": float(np.abs(C - ref).max() / np.abs(ref).max())}
            rows.append(row)
            print(f"{big.n} discs, {solver}: {cpu:.2f} s CPU, {tm['total_s']:.2f} s wall", flush=True)
    return rows, setup


NAMES = {"superlu": "SuperLU", "cholmod": "CHOLMOD", "amg": "CG + AMG"}
HEADER = ["| discs | dofs | solver | CPU total (s) | wall: assemble / factor or setup / 3 solves / total (s) "
          "| max rel. diff. of C from SuperLU |", "|---|---|---|---|---|---|"]


def _diff(d: float) -> str:
    return "0" if d == 0 else f"{d:.0e}"


def table_rows(rows) -> list[str]:
    out = []
    for r in rows:
        name = NAMES.get(r["solver"], r["solver"])
        if "failed" in r:
            out.append(f"| {r['discs']} | | {name} | failed: {r['failed']} | | |")
            continue
        out.append(f"| {r['discs']} | {r['dofs']} | {name} | {r['cpu_s']:.3g} | {r['assemble_s']:.2f} / "
                   f"{r['factor_s']:.2f} / {r['solve_s']:.2f} / {r['total_s']:.3g} | "
                   f"{_diff(r['diff'])} |")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m benchmarks.bench_material", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=float, default=0.094, help="side of the cell that is tiled (m)")
    ap.add_argument("--tiles", default="3,6,8", help="tilings t (t × t copies), comma-separated")
    ap.add_argument("--solvers", default="superlu,cholmod,amg")
    ap.add_argument("--amg-max-discs", type=int, default=20_000, help="skip CG + AMG above this many discs")
    ap.add_argument("--no-markdown", action="store_true", help="print only; leave BENCHMARKS.md alone")
    args = ap.parse_args(argv if argv is not None else [])
    from benchmarks import markdown_block
    p = markdown_block.pace()
    tiles = [int(t) for t in args.tiles.split(",") if t]
    rows, setup = measure(args.size, tiles, [s for s in args.solvers.split(",") if s], amg_max=args.amg_max_discs)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    command = (f"python -m benchmarks.bench_material --size {args.size:g} --tiles {args.tiles} "
               f"--solvers {args.solvers}")
    lines = [markdown_block.pace_line(p, command), "",
             f"{setup[0].upper() + setup[1:]}, tiled {', '.join(f'{t} × {t}' for t in tiles)}; "
             "CPU time of the process during the solve (the one-core figure).", "",
             *HEADER, *table_rows(rows), "",
             f"Peak RSS of the process, imports and all tilings included: {rss:.0f} MiB."]
    if not args.no_markdown:
        markdown_block.replace("material-solvers", lines)
    else:
        print("\n".join(lines))
    return rows


if __name__ == "__main__":
    import sys
    main(sys.argv[1:])
