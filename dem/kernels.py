"""Numba kernels for bonded discs: per-bond forces, deterministic scatter, fracture.

No I/O and no configuration here. The bond loop adds each bond's loads to its discs at
once, and every disc gets them in increasing bond index, whatever the thread count. In
parallel the discs are split into chunks (``dem.system.partition``), one per thread; a
chunk loops, in increasing bond index, over the bonds touching its discs and adds loads
to its own discs only. A bond whose discs lie in two chunks is evaluated by both, each
adding its own disc's share, so no two threads write one disc and each disc's sum is
the serial one to the bit. ``gather`` (per-bond loads summed through the adjacency, in
the same order) is the reference the tests check the scatter against.

Bond parameter table ``bp`` (n_bonds, NCOL), float64, columns named below: reference
length L0 (m) and branch vector DX0, DY0 (m; x_j - x_i, minimum image), the bond and crack
half-widths ALPHA, BETA (1), the law's stiffnesses KN (N/m per m), KR, A11, A12, A22 (N per
rad), and only if some disc was rotated when bonded (NCOL_ROT columns) the discs' rotations
at bonding THI0, THJ0 (rad): a run counts rotations from the bonded state, so its table has
NCOL columns (48 B a disc less at 3 bonds a disc). The chord's turn since bonding is
``geometry.chord_rotation`` of the branch and DX0, DY0: a stored direction would cost an
atan2 per bond and step, and a 1-ulp turn at rest. Nothing that follows from other data is
stored: the radii are the discs' (``radius[i]``, ``radius[j]``), the surface gap is
``bond_gap`` (L0 - R1 - R2, the build's own formula) and the crack-tip geometry is
``bonds.tip_geometry`` of those, evaluated where it is needed (the Griffith ratio,
``set_geometry``). Generalised displacements per bond ``q`` (n_bonds, 4): stretch dL (m),
relative rotation roll = psi_i - psi_j (rad, unwrapped), and psi_i, psi_j (rad), each disc's
rotation relative to the line of centres.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import bonds as _bonds
from . import geometry as _geo
from .model import BLOCK, n_blocks
from .twin import parallel_pair

# bond parameter columns (DY0 after A22: the columns that were there keep their places)
L0, DX0, ALPHA, BETA, KN, KR, A11, A12, A22, DY0, THI0, THJ0 = range(12)
NCOL = 10         # a table whose discs were bonded unrotated
NCOL_ROT = 12     # with the bonding rotations THI0, THJ0
# generalised displacement columns
Q_DL, Q_ROLL, Q_PSI_I, Q_PSI_J = range(4)
# energy terms written by bond_forces
E_TENSION, E_ROLLING, E_SHEARING = range(3)
# fracture event modes
MODE_TENSION, MODE_SHEAR, MODE_MIXED = 0, 1, 2
# what the bond loop does besides evaluating the law (its ``mode``: the OR of these flags; one
# named value reads at a call site, where four positional booleans did not)
LOADS_SCATTER = 1   # add the loads to the discs' sums (else: per-bond rows f_el, m_el, f_d, m_d)
LOADS_KEEP_Q = 2    # write the generalised displacements to q
LOADS_TRACK = 4     # update the peak Griffith measure (fracture off)
LOADS_ENERGY = 8    # sum the strain energies on the way (one chunk only)


# the one minimum-image rule lives in dem.geometry; re-exported for the kernels' callers
wrap_angle = _geo.wrap_angle
min_image = _geo.min_image
pair_branch = _geo.pair_branch
pair_frame = _geo.pair_frame
chord_rotation = _geo.chord_rotation


# --- the bond law -----------------------------------------------------------------------
@njit(cache=True)
def bond_law(bp, b, scale, dl, roll, psi_i, psi_j):
    """Generalised forces of one bond from its generalised displacements (the one bond law).

    bp, b: the bond table and the bond's row (the row is indexed, not sliced: a slice
    costs reference counting in the hot loop). In: stretch dl (m), roll = psi_i - psi_j (rad), and the
    rotations psi_i, psi_j of each disc relative to the line of centres (rad). Out:
    (F_n tension force N/m, M_r rolling moment N, g_i, g_j shearing moments N), the
    derivatives of U = (k_n dl^2 + k_r roll^2 + [psi_i psi_j] A [psi_i psi_j]^T) / 2,
    times ``scale``: 1 for the elastic law; beta_k, with the rates of the displacements,
    for the stiffness-proportional damping.
    """
    return (scale * bp[b, KN] * dl, scale * bp[b, KR] * roll,
            scale * (bp[b, A11] * psi_i + bp[b, A12] * psi_j),
            scale * (bp[b, A12] * psi_i + bp[b, A22] * psi_j))


@njit(cache=True)
def bond_gap(L0, r1, r2):
    """Surface gap of a bond (m) from its reference length and radii: the build's formula, so
    every consumer gets the very same number."""
    return L0 - r1 - r2


@njit(cache=True)
def disc_loads(fn, mr, gi, gj, L, nx, ny):
    """(fx, fy, m_i, m_j): force on disc j (minus it on i) and moments from generalised forces."""
    ft = (gi + gj) / L
    return -fn * nx + ft * -ny, -fn * ny + ft * nx, -mr - gi, mr - gj


@njit(cache=True)
def bond_energy(bp, b, q):
    """Strain energy of bond b (J/m) from its generalised displacements q[b] (4,)."""
    fn, mr, gi, gj = bond_law(bp, b, 1.0, q[b, Q_DL], q[b, Q_ROLL], q[b, Q_PSI_I], q[b, Q_PSI_J])
    return 0.5 * (fn * q[b, Q_DL] + mr * q[b, Q_ROLL] + gi * q[b, Q_PSI_I] + gj * q[b, Q_PSI_J])


# roles of a bond in a chunk of the parallel partition: which of its discs the chunk owns
# (the chunk owning disc i also writes the bond's q and peak ratio)
ROLE_I, ROLE_J, ROLE_BOTH = 1, 2, 3


@njit(cache=True, inline="always")
def add_pair_loads(force, moment, i, j, fx, fy, mi, mj):
    """Add one pair's loads to its discs: (fx, fy) on j, minus it on i; moments mi on i, mj on j."""
    force[i, 0] -= fx
    force[i, 1] -= fy
    force[j, 0] += fx
    force[j, 1] += fy
    moment[i] += mi
    moment[j] += mj


def _bond_loads(pos, theta, vel, omega, radius, bi, bj, bp, active, width, beta_k, f_el, m_el, f_d,
                m_d, q, mode, E, nu, T, peak, energy, e_block, force, moment, fdamp, mdamp,
                part_ptr, part_run, part_role):
    """Loads of every bond: added to the discs (LOADS_SCATTER), or into row b of per-bond arrays.

    Called through ``bond_pass`` (a run's structs) or ``bond_forces`` (per-bond loads), never
    by hand. ``mode``: the OR of the LOADS_* flags (one value, not four positional booleans).
    Elastic: the bond law on the generalised displacements; if beta_k > 0 also the damping:
    the same law on their rates, times beta_k. The displacements go to ``q`` only with
    LOADS_KEEP_Q (crack growth, or energies summed by ``strain_energies``). With LOADS_TRACK
    (fracture off), the bond's peak Griffith measure (``griffith_measure``) is updated here
    too, while its row is in cache (``radius``: the discs' radii, read only then; E, nu, T
    are read only then). With LOADS_ENERGY (one chunk only: the sums run in bond order),
    ``energy`` gets the strain energies as ``strain_energies`` sums them: block by block of
    BLOCK bonds into ``e_block``, then the blocks in order.

    With LOADS_SCATTER the loads go straight into force, moment (and fdamp, mdamp), set to
    zero first; each disc receives its bonds' loads in increasing bond index, so the sums
    are ``gather``'s to the bit (an inactive bond adds its zeros as in the gather), without
    per-bond arrays (f_el, m_el, f_d, m_d may then have 0 rows). Chunks: part_ptr (C + 1,),
    part_run (R, 2), part_role (R,), runs of consecutive bonds with one role
    (dem.system.partition); with C = 0 rows (part_ptr of size < 2) the loop is one chunk, one
    run of every bond. Without LOADS_SCATTER (one chunk) each bond writes only
    its rows of f_el, m_el (and f_d, m_d).
    """
    keep_q = (mode & LOADS_KEEP_Q) != 0
    track = (mode & LOADS_TRACK) != 0
    sum_energy = (mode & LOADS_ENERGY) != 0
    scatter = (mode & LOADS_SCATTER) != 0
    kappa = griffith_kappa(nu)
    if sum_energy:
        e_block[:] = 0.0
    if scatter:
        for p in prange(force.shape[0]):
            force[p, 0] = 0.0
            force[p, 1] = 0.0
            moment[p] = 0.0
            if beta_k > 0.0:
                fdamp[p, 0] = 0.0
                fdamp[p, 1] = 0.0
                mdamp[p] = 0.0
    n_chunks = part_ptr.size - 1
    chunked = n_chunks > 0
    rotated = bp.shape[1] > THI0        # bonding rotations stored (kernels docstring)
    for c in prange(max(n_chunks, 1)):
        r0 = part_ptr[c] if chunked else 0
        r1 = part_ptr[c + 1] if chunked else 1
        for r in range(r0, r1):
            b0 = part_run[r, 0] if chunked else 0
            b1 = part_run[r, 1] if chunked else bi.size
            role = part_role[r] if chunked else ROLE_BOTH
            owner = role & ROLE_I          # one chunk per bond writes its q and peak ratio
            for b in range(b0, b1):
                fx = fy = mi = mj = 0.0
                dfx = dfy = dmi = dmj = 0.0
                dl = roll = psi_i = psi_j = 0.0
                i = bi[b]
                j = bj[b]
                act = active[b]
                if act:
                    dx, dy, L, nx, ny = pair_frame(pos, i, j, width)
                    dphi = chord_rotation(dx, dy, bp[b, DX0], bp[b, DY0])
                    dl = L - bp[b, L0]
                    # rotations of each disc relative to the line of centres (objective)
                    ti = theta[i]
                    tj = theta[j]
                    if rotated:
                        ti -= bp[b, THI0]
                        tj -= bp[b, THJ0]
                    psi_i = wrap_angle(ti - dphi)
                    psi_j = wrap_angle(tj - dphi)
                    roll = ti - tj
                    fn, mr, gi, gj = bond_law(bp, b, 1.0, dl, roll, psi_i, psi_j)
                    if sum_energy:
                        blk = b // BLOCK
                        e_block[blk, E_TENSION] += 0.5 * fn * dl
                        e_block[blk, E_ROLLING] += 0.5 * mr * roll
                        e_block[blk, E_SHEARING] += 0.5 * (gi * psi_i + gj * psi_j)
                    fx, fy, mi, mj = disc_loads(fn, mr, gi, gj, L, nx, ny)
                    if beta_k > 0.0:
                        dvx = vel[j, 0] - vel[i, 0]
                        dvy = vel[j, 1] - vel[i, 1]
                        rate_l = dvx * nx + dvy * ny
                        rate_phi = (dvx * -ny + dvy * nx) / L
                        fn, mr, gi, gj = bond_law(bp, b, beta_k, rate_l, omega[i] - omega[j],
                                                  omega[i] - rate_phi, omega[j] - rate_phi)
                        dfx, dfy, dmi, dmj = disc_loads(fn, mr, gi, gj, L, nx, ny)
                if keep_q and owner:
                    q[b, Q_DL] = dl
                    q[b, Q_ROLL] = roll
                    q[b, Q_PSI_I] = psi_i
                    q[b, Q_PSI_J] = psi_j
                if scatter:
                    # add_pair_loads on the chunk's own discs, written out: the same with branches
                    # in an inlined helper made the serial loop 25 % slower
                    if role & ROLE_I:
                        force[i, 0] -= fx
                        force[i, 1] -= fy
                        moment[i] += mi
                        if beta_k > 0.0:
                            fdamp[i, 0] -= dfx
                            fdamp[i, 1] -= dfy
                            mdamp[i] += dmi
                    if role & ROLE_J:
                        force[j, 0] += fx
                        force[j, 1] += fy
                        moment[j] += mj
                        if beta_k > 0.0:
                            fdamp[j, 0] += dfx
                            fdamp[j, 1] += dfy
                            mdamp[j] += dmj
                else:
                    f_el[b, 0] = fx
                    f_el[b, 1] = fy
                    m_el[b, 0] = mi
                    m_el[b, 1] = mj
                    if beta_k > 0.0:
                        f_d[b, 0] = dfx
                        f_d[b, 1] = dfy
                        m_d[b, 0] = dmi
                        m_d[b, 1] = dmj
                if track and owner and act and (dl != 0.0 or roll != 0.0 or psi_i != 0.0
                                                or psi_j != 0.0):
                    # Last in the body, where the loads are no longer live (2-3 % faster than in
                    # the active branch). A bond with no displacement (at rest, ahead of a wave
                    # front) has measure 0, which passes no peak (>= 0): it is skipped.
                    gq = griffith_measure(bp, b, radius[i], radius[j], dl, roll, psi_i, psi_j,
                                          kappa)
                    if gq > peak[b]:
                        peak[b] = gq
    if sum_energy:
        block_totals(e_block, energy)


bond_loads, bond_loads_par = parallel_pair(_bond_loads)


@njit(cache=True)
def bond_pass(P, B, mat, beta_k, width, W, mode, parallel):
    """The bond loop of a run on its structs (dem.model): Particles P, Bonds B, BondMaterial
    mat, the stiffness-damping coefficient beta_k (s), Workspace W; ``mode`` the LOADS_* flags.

    ``parallel``: the parallel twin on B's chunks (one per thread), else the serial loop on one
    chunk of every bond (B's chunk arrays cut to 0 rows)."""
    if parallel:
        bond_loads_par(P.pos, P.theta, P.vel, P.omega, P.radius, B.i, B.j, B.bp, B.active, width,
                       beta_k, W.f_el, W.m_el, W.f_db, W.m_db, W.q, mode, mat.E, mat.nu, mat.T,
                       B.peak, W.e_bond, W.e_block, W.force, W.moment, W.fdamp, W.mdamp,
                       B.part_ptr, B.part_run, B.part_role)
    else:
        bond_loads(P.pos, P.theta, P.vel, P.omega, P.radius, B.i, B.j, B.bp, B.active, width,
                   beta_k, W.f_el, W.m_el, W.f_db, W.m_db, W.q, mode, mat.E, mat.nu, mat.T,
                   B.peak, W.e_bond, W.e_block, W.force, W.moment, W.fdamp, W.mdamp,
                   B.part_ptr[:0], B.part_run[:0], B.part_role[:0])


@njit(cache=True)
def block_totals(e_block, energy):
    """energy[k] = the sum of e_block[:, k] in block order (the one order of every thread count)."""
    energy[:] = 0.0
    for blk in range(e_block.shape[0]):
        for k in range(energy.size):
            energy[k] += e_block[blk, k]


def _strain_energies(bp, active, q, energy, e_block):
    """energy[E_TENSION, E_ROLLING, E_SHEARING] = sums over intact bonds: in bond order within
    each block of BLOCK bonds (into e_block (Bb, 3)), then the blocks in order, so the numbers
    do not depend on the thread count (and equal the bond loop's with LOADS_ENERGY)."""
    nbk = e_block.shape[0]
    for blk in prange(nbk):
        et = er = es = 0.0
        for b in range(blk * BLOCK, min(q.shape[0], (blk + 1) * BLOCK)):
            if not active[b]:
                continue
            dl = q[b, Q_DL]
            roll = q[b, Q_ROLL]
            psi_i = q[b, Q_PSI_I]
            psi_j = q[b, Q_PSI_J]
            fn, mr, gi, gj = bond_law(bp, b, 1.0, dl, roll, psi_i, psi_j)
            et += 0.5 * fn * dl
            er += 0.5 * mr * roll
            es += 0.5 * (gi * psi_i + gj * psi_j)
        e_block[blk, E_TENSION] = et
        e_block[blk, E_ROLLING] = er
        e_block[blk, E_SHEARING] = es
    block_totals(e_block, energy)


strain_energies, strain_energies_par = parallel_pair(_strain_energies)


@njit(cache=True)
def strain_energy_pass(B, W, parallel):
    """W.e_bond = the strain energies of Bonds B from W.q (``strain_energies``, or its parallel
    twin): the same bits either way."""
    if parallel:
        strain_energies_par(B.bp, B.active, W.q, W.e_bond, W.e_block)
    else:
        strain_energies(B.bp, B.active, W.q, W.e_bond, W.e_block)


@njit(cache=True)
def bond_forces(pos, theta, vel, omega, bi, bj, bp, active, width, beta_k,
                f_el, m_el, f_d, m_d, q, energy):
    """Forces on disc j (the one on i is minus that) and moments on i and j per bond.

    f_el (nb, 2), m_el (nb, 2) elastic; f_d, m_d the stiffness-proportional damping
    part (beta_k times the same law applied to the rates). ``energy`` gets the
    strain energy in tension, rolling and shearing torsion.
    """
    if beta_k <= 0.0:
        f_d[:] = 0.0
        m_d[:] = 0.0
    # per-bond rows, q kept, no tracking: the radii, E, nu, T, the peak and the discs' sums
    # are not read (0-row arrays and placeholder scalars); one chunk
    none, none2 = np.zeros(0), np.zeros((0, 2))
    e_block = np.zeros((n_blocks(bi.size), 3))
    bond_loads(pos, theta, vel, omega, none, bi, bj, bp, active, width, beta_k, f_el, m_el, f_d,
               m_d, q, LOADS_KEEP_Q, 1.0, 0.0, 1.0, none, energy, e_block, none2, none, none2,
               none, np.zeros(0, np.int64), np.zeros((0, 2), np.int32), np.zeros(0, np.int8))
    strain_energies(bp, active, q, energy, e_block)


@njit(cache=True)
def generalised_forces(bp, q, out):
    """out (nb, 4) = the bond law applied row by row to q (nb, 4) (homogenisation, stiffness)."""
    for b in range(q.shape[0]):
        out[b, 0], out[b, 1], out[b, 2], out[b, 3] = bond_law(bp, b, 1.0, q[b, 0], q[b, 1], q[b, 2],
                                                              q[b, 3])
    return out


def law_matrices(bp):
    """(nb, 4, 4) bond stiffness in the generalised displacements: the law applied to unit vectors."""
    nb = bp.shape[0]
    D = np.empty((nb, 4, 4))
    for k in range(4):
        e = np.zeros((nb, 4))
        e[:, k] = 1.0
        D[:, :, k] = generalised_forces(np.ascontiguousarray(bp), e, np.empty((nb, 4)))
    return D


@njit(cache=True)
def gather(adj_ptr, adj_bond, adj_role, f_b, m_b, force, moment):
    """Per-particle sums of per-bond loads in adjacency order (dem.system.adjacency): the
    reference the scatter is checked against."""
    for p in range(adj_ptr.size - 1):
        fx = 0.0
        fy = 0.0
        mz = 0.0
        for k in range(adj_ptr[p], adj_ptr[p + 1]):
            b = adj_bond[k]
            if adj_role[k] == 1:   # p is disc j of bond b
                fx += f_b[b, 0]
                fy += f_b[b, 1]
                mz += m_b[b, 1]
            else:
                fx -= f_b[b, 0]
                fy -= f_b[b, 1]
                mz += m_b[b, 0]
        force[p, 0] = fx
        force[p, 1] = fy
        moment[p] = mz


@njit(cache=True, inline="always")
def griffith_terms(bp, b, r1, r2, dl, roll, psi_i, psi_j, E, nu, T):
    """Eq. 2 at the worse crack tip of bond b (beta > 0): (LHS, its tension part, RHS numerator,
    RHS denominator), RHS = numerator / denominator (Pa^2).

    r1, r2: the radii of the bond's discs (m); dl, roll, psi_i, psi_j: its generalised
    displacements. Normal stress counts in tension only (a closed crack does not open);
    sigma_s is the fibre shear stress at the tip. c = beta * R_min is the crack
    half-length. The tip geometry (bonds.tip_geometry) is evaluated here, not stored.
    """
    beta = bp[b, BETA]
    yt, ht, x1t, x2t = _bonds.tip_geometry(r1, r2, bond_gap(bp[b, L0], r1, r2), beta)
    G = E / (2.0 * (1.0 + nu))
    # the larger tip stress, in tension only: max(u / ht, w / ht) is max(u, w) / ht to the
    # bit (ht > 0 and rounding is monotonic), one division instead of two
    sn = max(E * (dl + yt * roll), E * (dl - yt * roll), 0.0) / ht
    ss = G * (psi_i * x1t + psi_j * x2t) / ht
    lhs_n = sn * sn
    lhs = lhs_n + ss * ss / (2.0 * (1.0 + nu))
    c = beta * min(r1, r2)
    return lhs, lhs_n, math.pi * T * E, 2.0 * (1.0 - nu * nu) * c


@njit(cache=True)
def criterion(bp, b, r1, r2, dl, roll, psi_i, psi_j, E, nu, T):
    """Eq. 2 ratio LHS/RHS at the worse crack tip of bond b, and the tension share of the LHS
    (griffith_terms; 0 and 1 for an uncracked bond, beta = 0)."""
    if bp[b, BETA] <= 0.0:
        return 0.0, 1.0
    lhs, lhs_n, num, den = griffith_terms(bp, b, r1, r2, dl, roll, psi_i, psi_j, E, nu, T)
    share = lhs_n / lhs if lhs > 0.0 else 1.0
    return lhs / (num / den), share


@njit(cache=True)
def griffith_kappa(nu):
    """kappa = 1 / (2 (1 + nu))^3 of ``griffith_measure``: the shear term's weight (1)."""
    h = 1.0 / (2.0 * (1.0 + nu))
    return h * h * h


@njit(cache=True)
def griffith_measure(bp, b, r1, r2, dl, roll, psi_i, psi_j, kappa):
    """Q = (h_t / E)^2 LHS of Eq. 2 at the worse crack tip of bond b (m^2; 0 if beta = 0):
    a^2 + kappa s^2, a = max(dl + y_t roll, dl - y_t roll, 0), s = psi_i x1 + psi_j x2, kappa
    from ``griffith_kappa``; griffith_terms' LHS with the factors a bond keeps while its crack
    is fixed taken out. For such a bond the ratio LHS/RHS is Q times a constant of the bond
    (``peak_ratios``), so the peak of Q (fracture off) gives the peak ratio, without the
    ratio's four divisions, and for equal radii without a square root (x1 = x2, and
    x1^2 = R^2 - y_t^2). At 10^5 loaded bonds, one thread, tracking the ratio took 9.1 of the
    bond loop's 28.9 ns/bond, this measure 4.4 of 23.3."""
    beta = bp[b, BETA]
    if beta <= 0.0:
        return 0.0
    y = beta * min(r1, r2)
    a = max(dl + y * roll, dl - y * roll, 0.0)
    if r1 == r2:
        s = psi_i + psi_j
        return a * a + kappa * ((r1 * r1 - y * y) * (s * s))
    s = psi_i * math.sqrt(r1 * r1 - y * y) + psi_j * math.sqrt(r2 * r2 - y * y)
    return a * a + kappa * (s * s)


@njit(cache=True)
def peak_ratios(bp, bi, bj, radius, measure, E, nu, T, out):
    """out[b] = the Griffith ratio LHS/RHS of bond b at measure[b] (``griffith_measure``):
    (E / h_t)^2 Q / RHS, criterion's ratio to rounding (0 if beta = 0)."""
    for b in range(bi.size):
        beta = bp[b, BETA]
        if beta <= 0.0 or measure[b] == 0.0:
            out[b] = 0.0
            continue
        r1 = radius[bi[b]]
        r2 = radius[bj[b]]
        yt, ht, x1t, x2t = _bonds.tip_geometry(r1, r2, bond_gap(bp[b, L0], r1, r2), beta)
        e_h = E / ht
        c = beta * min(r1, r2)
        out[b] = (e_h * e_h * measure[b]) / (math.pi * T * E / (2.0 * (1.0 - nu * nu) * c))
    return out


@njit(cache=True)
def set_geometry(p, r1, r2, beta, E, nu, gl_x, gl_w):
    """Update a bond's row p (NCOL,) for a new crack half-width beta, in place: its stiffnesses.

    r1, r2: the radii of its discs (m)."""
    kn, kr, a11, a12, a22 = _bonds.stiffness(r1, r2, bond_gap(p[L0], r1, r2), p[ALPHA], beta, E,
                                             nu, gl_x, gl_w)
    p[BETA] = beta
    p[KN] = kn
    p[KR] = kr
    p[A11] = a11
    p[A12] = a12
    p[A22] = a22


@njit(cache=True)
def fracture(t, pos, radius, bi, bj, bp, active, q, width, E, nu, T, grow, dbeta, gl_x, gl_w,
             peak, events, n_events, released):
    """Evaluate Eq. 2 on every intact bond; in ``grow`` mode extend cracks.

    A crack that meets the criterion grows in steps of ``dbeta`` (fraction of alpha)
    until the criterion no longer holds at the fixed deformation, or breaks the bond
    when beta reaches alpha. Each growth or break is logged in ``events``
    (time, bond, x, y, mode, new beta, broke); ``released`` accumulates the strain
    energy lost. Returns the number of events that did not fit in the buffer.
    """
    dropped = 0
    for b in range(bi.size):
        if not active[b]:
            continue
        p = bp[b]
        qb = q[b]
        r1 = radius[bi[b]]
        r2 = radius[bj[b]]
        ratio, share = criterion(bp, b, r1, r2, qb[Q_DL], qb[Q_ROLL], qb[Q_PSI_I], qb[Q_PSI_J], E,
                                 nu, T)
        if ratio > peak[b]:
            peak[b] = ratio
        if not grow or ratio < 1.0:
            continue
        mode = MODE_MIXED
        if share >= 0.9:
            mode = MODE_TENSION
        elif share <= 0.1:
            mode = MODE_SHEAR
        u_old = bond_energy(bp, b, q)
        beta = p[BETA]
        broke = False
        step = dbeta * p[ALPHA]
        while ratio >= 1.0:
            beta = beta + step
            if beta >= p[ALPHA] * (1.0 - 1e-12):
                broke = True
                break
            set_geometry(p, r1, r2, beta, E, nu, gl_x, gl_w)
            ratio, share = criterion(bp, b, r1, r2, qb[Q_DL], qb[Q_ROLL], qb[Q_PSI_I], qb[Q_PSI_J],
                                     E, nu, T)
        if broke:
            active[b] = 0
            p[BETA] = p[ALPHA]
            released[0] += u_old
        else:
            released[0] += u_old - bond_energy(bp, b, q)
        i = bi[b]
        j = bj[b]
        k = n_events[0]
        if k < events.shape[0]:
            dx = min_image(pos[j, 0] - pos[i, 0], width)
            events[k, 0] = t
            events[k, 1] = b
            events[k, 2] = pos[i, 0] + 0.5 * dx
            events[k, 3] = 0.5 * (pos[i, 1] + pos[j, 1])
            events[k, 4] = mode
            events[k, 5] = p[BETA]
            events[k, 6] = 1.0 if broke else 0.0
            n_events[0] = k + 1
        else:
            dropped += 1
    return dropped


@njit(cache=True)
def set_geometry_all(bp, r1, r2, beta, E, nu, gl_x, gl_w):
    """set_geometry on every row of bp with the discs' radii r1, r2 (the bond table's build)."""
    for b in range(bp.shape[0]):
        set_geometry(bp[b], r1[b], r2[b], beta[b], E, nu, gl_x, gl_w)
