"""Benchmark of the relaxed-moduli solvers (issue 26): SuperLU, CHOLMOD, CG + AMG on periodic
cells of the paper's packing, tiled to 1e4-1e5 discs. Run by hand, one core:

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 SOLVERS=superlu,cholmod,amg \
        python workflow/scripts/material_benchmark.py [size_m] [tiles...]

Prints one Markdown row per (discs, solver): wall times of assembly, factorisation/setup,
the three solves, total, and the largest relative difference of C from SuperLU's.
"""
import os
import sys
import time

import numpy as np

from dem import bloch, homogenise
from study import material as mt
from study.dispersion import cell_case

size = float(sys.argv[1]) if len(sys.argv) > 1 else 0.094
tiles = [int(t) for t in sys.argv[2:]] or [3, 6, 8]
bonds = mt.figure_bonds([8], 0.414)[8]
t0 = time.perf_counter()
cell, rec = mt.square_cell(size, 1000)
print(f"cell {1e3 * size:g} mm: {cell.n} discs, cut in {time.perf_counter() - t0:.1f} s", flush=True)
sub, sb, _ = cell_case(cell, bonds)
print("| discs | dofs | solver | assemble (s) | factor/setup (s) | 3 solves (s) | total wall (s) | total CPU (s) | max rel. diff. of C |")
print("|---|---|---|---|---|---|---|---|---|")
for t in tiles:
    big = homogenise.tile_cell(sub, t, t)
    bb = bloch.cell_bonds(big, bonds["cutoff_gap"], bonds["alpha"], bonds["intact_fraction"],
                          bonds["modulus"], bonds["poisson"])
    ref = None
    for solver in os.environ.get("SOLVERS", "superlu,cholmod,amg").split(","):
        tm = {}
        cpu = time.process_time()
        try:
            C = homogenise.relaxed_periodic_moduli(big, bb, solver=solver, timing=tm)
            cpu = time.process_time() - cpu
        except (ValueError, RuntimeError, MemoryError) as exc:
            print(f"| {big.n} | | {solver} | failed: {exc} |", flush=True)
            continue
        ref = C if ref is None else ref
        diff = float(np.abs(C - ref).max() / np.abs(ref).max())
        print(f"| {big.n} | {tm['dofs']} | {solver} | {tm['assemble_s']:.2f} | {tm['factor_s']:.2f} | "
              f"{tm['solve_s']:.2f} | {tm['total_s']:.2f} | {cpu:.2f} | {diff:.1e} |", flush=True)
