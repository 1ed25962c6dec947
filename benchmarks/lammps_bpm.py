"""The same hexagonal bonded lattice in LAMMPS (BPM package), for a speed ratio.

    LD_LIBRARY_PATH=.venv/lib python -m benchmarks.lammps_bpm --n 10000 --steps 400 [--contacts]

Needs the optional extra: ``pip install -e '.[bench]'`` (lammps and mpich wheels; the
mpich wheel puts libmpi.so.12 in .venv/lib, hence LD_LIBRARY_PATH). Serial, one MPI rank.
Lattice: discs of radius 1 mm, surface gap 0.1 R, each bonded to its six neighbours by
``bond_style bpm/rotational`` (unbreakable thresholds), ``fix nve/bpm/sphere`` in 2D;
contacts: ``pair_style bpm/spring`` between unbonded neighbours, else no pair style.
Prints one JSON line: particle-steps/s and bond-steps/s after a warm-up run.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time


def run(n=10000, steps=400, contacts=False):
    from lammps import lammps
    radius, gap = 1e-3, 1e-4
    a = 2 * radius + gap
    nx = int(round(math.sqrt(n)))
    ny_cells = max(1, int(round(n / nx / 2)))
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    cmds = f"""
units si
dimension 2
boundary p p p
atom_style bpm/sphere
special_bonds lj 0.0 1.0 1.0 coul 0.0 1.0 1.0
newton on off
comm_modify vel yes cutoff {3 * a}
lattice hex {a}
region box block 0 {nx} 0 {ny_cells} -0.5 0.5
create_box 1 box bond/types 1 extra/bond/per/atom 8 extra/special/per/atom 40
create_atoms 1 box
set type 1 diameter {2 * radius}
set type 1 density 2400.0
"""
    if contacts:
        cmds += f"pair_style bpm/spring\npair_coeff 1 1 1.0e7 {2 * radius} 0.0\n"
    else:
        cmds += f"pair_style zero {2 * radius}\npair_coeff * *\n"
    cmds += f"""
bond_style bpm/rotational break no smooth no
bond_coeff 1 1.0e7 5.0e6 1.0 1.0 1.0e9 1.0e9 1.0e9 1.0e9 0.0 0.0 0.0 0.0
create_bonds many all all 1 0.0 {1.05 * a}
neighbor {0.1 * radius} bin
neigh_modify every 1 delay 0 check yes
fix 1 all nve/bpm/sphere disc
fix 2 all enforce2d
timestep 1.0e-8
region low block INF INF INF 1.0 INF INF
group low region low
velocity low set 0.0 1.0 0.0
thermo 0
run 20
"""
    for line in cmds.strip().splitlines():
        if line.strip():
            lmp.command(line)
    natoms = lmp.get_natoms()
    nbonds = int(lmp.get_thermo("bonds")) if False else int(lmp.extract_global("nbonds"))
    t0 = time.perf_counter()
    lmp.command(f"run {steps} pre no post no")
    wall = time.perf_counter() - t0
    lmp.close()
    return {"n_discs": natoms, "n_bonds": nbonds, "steps": steps, "contacts": contacts,
            "s_per_step": wall / steps, "particle_steps_per_s": natoms * steps / wall,
            "bond_steps_per_s": nbonds * steps / wall, "lammps": "bpm/rotational, serial"}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks.lammps_bpm", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--n", type=float, default=1e4)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--contacts", action="store_true")
    args = p.parse_args(argv)
    print(json.dumps(run(int(args.n), args.steps, args.contacts)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
