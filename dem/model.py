"""The typed model the compiled engine runs on: numba-compatible namedtuples of arrays.

Built once from the resolved config by ``dem.simulate.build``; the config dict itself
never reaches a kernel. Arrays are updated in place by the kernels (state, bond
table under crack growth, accumulators, workspace). Shapes: N discs, nb bonds,
S driven sets of at most K breakpoints, cap contact candidates, R regions, H history
samples, P snapshots. SI units, per unit depth (2D discs).
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit

Particles = namedtuple("Particles", [
    "pos",       # (N, 2) m: centres at the current integer step (x wrapped into [0, width))
    "vel",       # (N, 2) m/s: velocities at the last half step
    "theta",     # (N,) rad: rotations at the current integer step (unwrapped)
    "omega",     # (N,) rad/s: angular velocities at the last half step
    "mass",      # (N,) kg/m
    "inertia",   # (N,) kg m: polar moment per unit depth, m R^2 / 2
    "radius",    # (N,) m
    "driven",    # (N,) int32: driven set of the disc, -1 if free
])

Bonds = namedtuple("Bonds", [
    "i", "j",     # (nb,) int32: the bond's discs, i < j
    "bp",         # (nb, NCOL or NCOL_ROT) float64: bond parameter table, columns in dem.kernels
    "active",     # (nb,) int8: 1 while intact
    "peak",       # (nb,) float64: largest Griffith ratio (Eq. 2 LHS/RHS) seen, 1, under fracture
                  # "grow"; under "off" the largest kernels.griffith_measure, m^2 (the ratio:
                  # dem.output.peak_ratios); (0,) when it cannot leave 0 (BondMaterial.track false)
    # the chunks of the parallel bond loop (dem.system.partition, one per thread); 0 rows
    # (one chunk of every bond) until a parallel run needs them (dem.simulate.parallel_arrays)
    "part_ptr",   # (C + 1,) int64: chunk c's runs at part_ptr[c]:part_ptr[c + 1]
    "part_run",   # (R, 2) int32: run r's bonds part_run[r, 0] <= b < part_run[r, 1] (consecutive
                  # bonds touching the chunk's discs, one role; increasing within a chunk)
    "part_role",  # (R,) int8: kernels.ROLE_I / ROLE_J / ROLE_BOTH, the chunk's discs of run r
])

BondMaterial = namedtuple("BondMaterial", [
    "E",       # Pa: bond Young's modulus
    "nu",      # 1: bond Poisson's ratio
    "T",       # J/m^2: Griffith surface energy
    "grow",    # bool: fracture "grow" (crack growth and breaks) instead of "off" (peak ratio only)
    "dbeta",   # 1: crack growth step as a fraction of alpha
    "track",   # bool: peak ratios can leave 0 (some bond has beta > 0 and T is finite); if not,
               # fracture "off" skips the ratio and Bonds.peak has 0 rows (it would stay 0)
    "gl_x",    # (Q,) Gauss-Legendre nodes for unequal-radius stiffness
    "gl_w",    # (Q,) Gauss-Legendre weights
])

ContactLaw = namedtuple("ContactLaw", [
    "on",     # bool: contacts enabled
    "kn",     # N/m per m: normal stiffness
    "ks",     # N/m per m: shear stiffness
    "mu",     # 1: Coulomb friction coefficient
    "skin",   # m: Verlet skin of the candidate list
])

Drive = namedtuple("Drive", [
    "t",        # (S, K) s: breakpoint times of each set's history
    "v",        # (S, K, 3): vx, vy (m/s), omega (rad/s) at the breakpoints
    "n",        # (S,) int64: breakpoints used per set
    "mask",     # (S, 3) bool: which of vx, vy, omega each set prescribes
    "gravity",  # (2,) m/s^2
])

Damping = namedtuple("Damping", [
    "alpha_m",  # 1/s: mass-proportional Rayleigh coefficient
    "beta_k",   # s: stiffness-proportional Rayleigh coefficient
    "local_c",  # 1: Cundall's local (non-viscous) damping coefficient
])

Accumulators = namedtuple("Accumulators", [
    "work",      # (4,) J/m: boundary work, body-force work, damping dissipation; [3] energy scale of the blow-up guard
    "contact",   # (2,) J/m: stored contact energy (last recorded step), friction dissipation
    "fracture",  # (1,) J/m: strain energy released by crack growth
    "events",    # (E, 7): time, bond, x, y, mode, beta, broke per fracture event
    "n_events",  # (1,) int64: events logged
])

Workspace = namedtuple("Workspace", [
    # per-bond loads (kernels.bond_forces, for analysis and tests): 0 rows in a run, whose
    # bond loop adds the loads to the discs
    "f_el", "m_el",  # (nb, 2): elastic force on disc j (N/m) and moments on i, j (N) per bond
    "f_db", "m_db",  # (nb, 2) with stiffness damping, else (0, 2): the same for the damping law
    "q",             # (nb, 4) or (0, 4): generalised displacements dl (m), roll, psi_i, psi_j (rad);
                     # only for crack growth and parallel energy sums (dem.simulate allocates it then)
    "e_bond",        # (3,) J/m: strain energy in tension, rolling, shearing
    "e_block",       # (Bb, 3) J/m: its partial sums per block of BLOCK bonds, summed in order
    "force", "moment",    # (N, 2) N/m, (N,) N: summed loads per disc
    "fdamp", "mdamp",     # (N, 2), (N,) with stiffness damping, else 0 rows: its summed loads per disc
    "set_vals",      # (S, 3): driven values of each set at the half step
    "block",         # (B, 8): per-block partial sums of the power and kinetic-energy terms
    "out_v", "out_w",  # (N, 2) m/s, (N,) rad/s: integer-step velocities at the last recorded step
    "out_e",         # (N_ENERGY,) J/m: energies at the last recorded step
])

Recorder = namedtuple("Recorder", [
    "hist_steps",  # (H,) int64: steps of the history samples, increasing
    "snap_steps",  # (P,) int64: steps of the snapshots, non-decreasing
    "cursor",      # (2,) int64: next history sample, next snapshot
    "reg_ptr",     # (R + 1,) int64: CSR of the regions' discs
    "reg_idx",     # (sum of counts,) int64
    "reg_count",   # (R,) float64: discs per region
    "hist_v",      # (H, R, 2) m/s: region-averaged velocities
    "energy",      # (H, N_ENERGY) J/m
    "snaps",       # (P, 5, N): x, y (m), vx, vy (m/s), omega (rad/s); each field contiguous
                   # (written to a file without a copy: 8 B/disc less at the peak)
])

# discs (or bonds) per block of the deterministic reductions: sums are taken block by block
# in a fixed order, so they do not depend on the number of threads
BLOCK = 4096


@njit(cache=True)
def n_blocks(n):
    """Blocks of BLOCK items covering n items (at least one); from Python or compiled code."""
    return max(1, -(-n // BLOCK))


def workspace(n, nb, n_sets, stiffness_damping, n_energy, keep_q=True, per_bond=True) -> Workspace:
    """Work arrays, allocated once per model (q with 0 rows unless ``keep_q``, the per-bond
    loads unless ``per_bond``, the damping arrays unless ``stiffness_damping``)."""
    nl = nb if per_bond else 0
    nd = nl if stiffness_damping else 0
    ns = n if stiffness_damping else 0
    return Workspace(np.zeros((nl, 2)), np.zeros((nl, 2)), np.zeros((nd, 2)), np.zeros((nd, 2)),
                     np.zeros((nb if keep_q else 0, 4)), np.zeros(3), np.zeros((n_blocks(nb), 3)),
                     np.zeros((n, 2)), np.zeros(n), np.zeros((ns, 2)), np.zeros(ns),
                     np.zeros((n_sets, 3)), np.zeros((n_blocks(n), 8)), np.zeros((n, 2)),
                     np.zeros(n), np.zeros(n_energy))


def recorder(hist_steps, snap_steps, members, n, n_energy) -> Recorder:
    """Output buffers for a schedule; ``members`` is the (R, N) region mask."""
    members = np.asarray(members, dtype=bool)
    counts = members.sum(axis=1)
    ptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    idx = np.concatenate([np.flatnonzero(m) for m in members] or [np.zeros(0)]).astype(np.int64)
    return Recorder(np.asarray(hist_steps, np.int64), np.asarray(snap_steps, np.int64),
                    np.zeros(2, np.int64), ptr, idx, counts.astype(float),
                    np.full((len(hist_steps), members.shape[0], 2), np.nan),
                    np.zeros((len(hist_steps), n_energy)), np.zeros((len(snap_steps), 5, n)))
