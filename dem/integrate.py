"""Explicit central-difference (leapfrog) time integration, translation and rotation.

Positions and rotations live at integer steps t_n = n dt, velocities at half steps
t_{n+1/2}. One step:

    F_n = F_bond(x_n) + F_contact(x_n, v_{n-1/2}) + m g + F_damp(v_{n-1/2})
    v_{n+1/2} = v_{n-1/2} + dt F_n / m        (driven components: prescribed)
    x_{n+1}   = x_n + dt v_{n+1/2}

Energy bookkeeping is exact in the discrete sense for a linear undamped system:
with KE_n = 1/2 m v_{n-1/2} . v_{n+1/2} and any non-conservative force f (driven
reaction, damping, gravity), E_{n+1} - E_n = dt/2 v_{n+1/2} . (f_n + f_{n+1}), so we
accumulate W += dt f_n . (v_{n-1/2} + v_{n+1/2}) / 2 and report W at step n as the
sum through n-1 plus dt/2 f_n . v_{n-1/2}. Then KE + U - W_boundary - W_body +
D_damping is constant to round-off (tests/test_dynamics.py:
test_energy_balance_undamped_long_run, and test_rayleigh_damping_rate with damping).

The driving loop is ``run_steps``: it runs ``n_steps`` steps in compiled code on the
typed model (dem.model) and records the output schedule (region averages, energies,
snapshots) into preallocated buffers, so a run of any output interval is one call. It calls
each kernel through its wrapper on the structs (``kernels.bond_pass``,
``kernels.strain_energy_pass``, ``contacts.update``, ``fracture_pass``, ``move_pass``),
which picks the serial or the parallel twin and hands the compiled loop its arrays.
Reductions over particles are taken block by block (dem.model.BLOCK) and over bonds
and contacts through fixed-order gathers, so the serial and the parallel variants of
each kernel give the same numbers for any thread count.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from . import contacts as _contacts
from . import drive as _drive
from . import kernels as _k
from .geometry import wrap_period
from .model import BLOCK
from .twin import block_of, parallel_pair

# output energy slots (J per m depth)
(KE_TRANS, KE_ROT, U_TENSION, U_ROLLING, U_SHEARING, U_CONTACT, W_BOUNDARY, W_BODY,
 D_DAMPING, D_FRICTION, D_FRACTURE) = range(11)
N_ENERGY = 11
ENERGY_NAMES = ("kinetic_translational", "kinetic_rotational", "strain_tension",
                "strain_rolling", "strain_shearing", "strain_contact", "work_boundary",
                "work_body", "dissipated_damping", "dissipated_friction",
                "released_fracture")
# cumulative accumulators (Accumulators.work)
A_BOUNDARY, A_BODY, A_DAMPING = range(3)

# status codes
OK, NONFINITE, CONTACT_OVERFLOW, BLOWUP = 0, 1, 2, 3
A_SCALE = 3   # slot of the blow-up guard's energy scale in Accumulators.work

# Speeds below FLUSH (m/s, rad/s) are set to 0 at each step. Ahead of a wave front the discrete
# precursor decays factorially from disc to disc; without the floor its leading edge runs down
# into subnormal numbers (below 2.2e-308), on which x86 arithmetic takes a slow path: the height
# chunk holding that band took 1.53 x the other's time (docs/dem.md). With speeds >= 1e-100 the
# displacements, loads and products of two of them stay normal. 1e-100 is some 80 orders below
# anything physical or printable (round-off is 1e-16 of the signal).
FLUSH = 1e-100


def _move(dt, width, pos, vel, theta, omega, mass, inertia, driven, gravity, mask, set_vals,
          alpha_m, local_c, stiff, force, moment, fdamp, mdamp, block, out_v, out_w, record):
    """Leapfrog update of every disc, block by block; each block's power/KE partial sums into block.

    fdamp, mdamp (the summed stiffness-damping loads) are read only if ``stiff``.

    Plain arrays, not the structs: writes through namedtuple fields inside prange were lost.
    """
    n = pos.shape[0]
    nbk = block.shape[0]
    for it in prange(nbk):
        blk = block_of(it, nbk)
        lo = blk * BLOCK
        hi = min(n, lo + BLOCK)
        p_bound = p_body = p_damp = 0.0
        p_bound_old = p_body_old = p_damp_old = 0.0
        ke_t = ke_r = 0.0
        for p in range(lo, hi):
            m = mass[p]
            I = inertia[p]
            fbx = m * gravity[0]
            fby = m * gravity[1]
            # damping force on translation and rotation
            sdx = sdy = sdz = 0.0
            if stiff:
                sdx = fdamp[p, 0]
                sdy = fdamp[p, 1]
                sdz = mdamp[p]
            fdx = sdx - alpha_m * m * vel[p, 0]
            fdy = sdy - alpha_m * m * vel[p, 1]
            mdz = sdz - alpha_m * I * omega[p]
            if local_c > 0.0:
                ux = force[p, 0] + fbx + fdx
                uy = force[p, 1] + fby + fdy
                uz = moment[p] + mdz
                fdx -= local_c * abs(ux) * np.sign(vel[p, 0])
                fdy -= local_c * abs(uy) * np.sign(vel[p, 1])
                mdz -= local_c * abs(uz) * np.sign(omega[p])
            ftx = force[p, 0] + fbx + fdx
            fty = force[p, 1] + fby + fdy
            mtz = moment[p] + mdz
            vx = vel[p, 0] + dt * ftx / m
            vy = vel[p, 1] + dt * fty / m
            wz = omega[p] + dt * mtz / I
            # a speed below FLUSH is set to 0 (see FLUSH)
            if abs(vx) < FLUSH:
                vx = 0.0
            if abs(vy) < FLUSH:
                vy = 0.0
            if abs(wz) < FLUSH:
                wz = 0.0
            rx = ry = rz = 0.0
            k = driven[p]
            if k >= 0:
                val = set_vals[k]
                if mask[k, 0]:
                    vx = val[0]
                    rx = m * (vx - vel[p, 0]) / dt - ftx
                if mask[k, 1]:
                    vy = val[1]
                    ry = m * (vy - vel[p, 1]) / dt - fty
                if mask[k, 2]:
                    wz = val[2]
                    rz = I * (wz - omega[p]) / dt - mtz
            # discrete work terms dt/2 f . v_old and dt/2 f . v_new
            p_bound_old += 0.5 * dt * (rx * vel[p, 0] + ry * vel[p, 1] + rz * omega[p])
            p_bound += 0.5 * dt * (rx * vx + ry * vy + rz * wz)
            p_body_old += 0.5 * dt * (fbx * vel[p, 0] + fby * vel[p, 1])
            p_body += 0.5 * dt * (fbx * vx + fby * vy)
            p_damp_old -= 0.5 * dt * (fdx * vel[p, 0] + fdy * vel[p, 1] + mdz * omega[p])
            p_damp -= 0.5 * dt * (fdx * vx + fdy * vy + mdz * wz)
            if record:
                ke_t += 0.5 * m * (vel[p, 0] * vx + vel[p, 1] * vy)
                ke_r += 0.5 * I * omega[p] * wz
                out_v[p, 0] = 0.5 * (vel[p, 0] + vx)
                out_v[p, 1] = 0.5 * (vel[p, 1] + vy)
                out_w[p] = 0.5 * (omega[p] + wz)
            vel[p, 0] = vx
            vel[p, 1] = vy
            omega[p] = wz
            pos[p, 0] += dt * vx
            pos[p, 1] += dt * vy
            theta[p] += dt * wz
            pos[p, 0] = wrap_period(pos[p, 0], width)
        b = block[blk]
        b[0] = p_bound_old
        b[1] = p_bound
        b[2] = p_body_old
        b[3] = p_body
        b[4] = p_damp_old
        b[5] = p_damp
        b[6] = ke_t
        b[7] = ke_r


move, move_par = parallel_pair(_move)


@njit(cache=True)
def move_pass(dt, width, P, drv, damp, W, record, parallel):
    """The leapfrog update of a run on its structs (dem.model): Particles P, Drive drv, Damping
    damp, Workspace W (summed loads in, partial sums out); ``parallel``: the parallel twin."""
    stiff = damp.beta_k > 0.0
    if parallel:
        move_par(dt, width, P.pos, P.vel, P.theta, P.omega, P.mass, P.inertia, P.driven,
                 drv.gravity, drv.mask, W.set_vals, damp.alpha_m, damp.local_c, stiff, W.force,
                 W.moment, W.fdamp, W.mdamp, W.block, W.out_v, W.out_w, record)
    else:
        move(dt, width, P.pos, P.vel, P.theta, P.omega, P.mass, P.inertia, P.driven,
             drv.gravity, drv.mask, W.set_vals, damp.alpha_m, damp.local_c, stiff, W.force,
             W.moment, W.fdamp, W.mdamp, W.block, W.out_v, W.out_w, record)


@njit(cache=True)
def fracture_pass(t, width, P, B, mat, W, A):
    """The fracture pass of a run (crack growth) on its structs: Eq. 2 on every intact bond of B
    from W.q, cracks grown, events into A (kernels.fracture); returns the events dropped."""
    return _k.fracture(t, P.pos, P.radius, B.i, B.j, B.bp, B.active, W.q, width, mat.E, mat.nu,
                       mat.T, mat.grow, mat.dbeta, mat.gl_x, mat.gl_w, B.peak, A.events,
                       A.n_events, A.fracture)


@njit(cache=True)
def _snapshot_positions(step, width, pos, rec):
    """Positions x (wrapped into [0, width)), y into every snapshot due at ``step`` (before
    the move: positions live at integer steps)."""
    ks = rec.cursor[1]
    while ks < rec.snap_steps.size and rec.snap_steps[ks] == step:
        sn = rec.snaps[ks]
        for p in range(pos.shape[0]):
            sn[0, p] = wrap_period(pos[p, 0], width)
            sn[1, p] = pos[p, 1]
        ks += 1


@njit(cache=True)
def _record(step, dt, width, W, rec):
    """Write the region averages, energies and snapshot velocities due at ``step`` (the
    snapshots' positions were written by _snapshot_positions)."""
    k = rec.cursor[0]
    if k < rec.hist_steps.size and rec.hist_steps[k] == step:
        for r in range(rec.reg_count.size):
            sx = 0.0
            sy = 0.0
            for a in range(rec.reg_ptr[r], rec.reg_ptr[r + 1]):
                sx += W.out_v[rec.reg_idx[a], 0]
                sy += W.out_v[rec.reg_idx[a], 1]
            c = rec.reg_count[r]
            rec.hist_v[k, r, 0] = sx / c if c > 0 else np.nan
            rec.hist_v[k, r, 1] = sy / c if c > 0 else np.nan
        rec.energy[k, :] = W.out_e
        rec.cursor[0] = k + 1
    while rec.cursor[1] < rec.snap_steps.size and rec.snap_steps[rec.cursor[1]] == step:
        sn = rec.snaps[rec.cursor[1]]
        for p in range(W.out_v.shape[0]):
            sn[2, p] = W.out_v[p, 0]
            sn[3, p] = W.out_v[p, 1]
            sn[4, p] = W.out_w[p]
        rec.cursor[1] += 1


@njit(cache=True)
def run_steps(n_steps, step0, dt, width, parallel, P, B, mat, law, cl, drv, damp, A, W, rec):
    """Advance the model by n_steps from step0, recording the schedule in ``rec``.

    Every array argument is updated in place. W.out_v / out_w / out_e hold the
    integer-step velocities (v_{n-1/2} + v_{n+1/2}) / 2 and energies at the
    last recorded step (a history or snapshot step, or the last step of the call).
    Returns (status, dropped fracture events, step at which the run stopped).
    """
    n = P.pos.shape[0]
    nb = B.i.size
    dropped = 0
    e = W.out_e
    for s in range(n_steps):
        step = step0 + s
        t = step * dt
        kh = rec.cursor[0]
        ks = rec.cursor[1]
        record = (s == n_steps - 1 or (kh < rec.hist_steps.size and rec.hist_steps[kh] == step)
                  or (ks < rec.snap_steps.size and rec.snap_steps[ks] == step))
        # --- forces at x_n (damping from v_{n-1/2}) ---
        # fracture off: peak ratios tracked in the bond loop, if they can leave 0 at all
        track = nb > 0 and not mat.grow and mat.track
        # q feeds the fracture pass and, in parallel, the energies (serial: summed in the bond loop)
        keep_q = mat.grow or (record and parallel)
        mode = _k.LOADS_SCATTER
        if keep_q:
            mode |= _k.LOADS_KEEP_Q
        if track:
            mode |= _k.LOADS_TRACK
        if record and not parallel:
            mode |= _k.LOADS_ENERGY   # serial: the energies summed on the way, block by block
        # parallel: one chunk of discs per thread; each disc's loads summed in bond order (kernels)
        _k.bond_pass(P, B, mat, damp.beta_k, width, W, mode, parallel)
        if record and parallel:
            _k.strain_energy_pass(B, W, True)
        if law.on:
            if _contacts.update(P, law, cl, W, A, width, dt, record, parallel) < 0:
                return CONTACT_OVERFLOW, dropped, step
        if nb > 0 and mat.grow:           # the fracture pass runs only when cracks may grow
            dropped += fracture_pass(t, width, P, B, mat, W, A)
        if record:
            e[:] = 0.0
            e[U_TENSION] = W.e_bond[_k.E_TENSION]
            e[U_ROLLING] = W.e_bond[_k.E_ROLLING]
            e[U_SHEARING] = W.e_bond[_k.E_SHEARING]
            e[U_CONTACT] = A.contact[_contacts.C_ENERGY] if law.on else 0.0
            e[D_FRICTION] = A.contact[_contacts.C_SLIP]
            e[D_FRACTURE] = A.fracture[0]
        th = t + 0.5 * dt
        for k in range(drv.n.size):
            nk = drv.n[k]
            _drive.evaluate_into(drv.t[k, :nk], drv.v[k, :nk], th, W.set_vals[k])
        if record:
            _snapshot_positions(step, width, P.pos, rec)
        move_pass(dt, width, P, drv, damp, W, record, parallel)
        # fixed-order sums of the blocks' partial sums
        p_bound_old = p_bound = p_body_old = p_body = p_damp_old = p_damp = 0.0
        ke_t = ke_r = 0.0
        for blk in range(W.block.shape[0]):
            bl = W.block[blk]
            p_bound_old += bl[0]
            p_bound += bl[1]
            p_body_old += bl[2]
            p_body += bl[3]
            p_damp_old += bl[4]
            p_damp += bl[5]
            ke_t += bl[6]
            ke_r += bl[7]
        work = A.work
        if record:
            e[KE_TRANS] = ke_t
            e[KE_ROT] = ke_r
            e[W_BOUNDARY] = work[A_BOUNDARY] + p_bound_old
            e[W_BODY] = work[A_BODY] + p_body_old
            e[D_DAMPING] = work[A_DAMPING] + p_damp_old
        work[A_BOUNDARY] += p_bound_old + p_bound
        work[A_BODY] += p_body_old + p_body
        work[A_DAMPING] += p_damp_old + p_damp
        if record:
            _record(step, dt, width, W, rec)
            # an instability shows up as kinetic energy far above all the energy put in
            kin = e[KE_TRANS] + e[KE_ROT]
            if work[A_SCALE] == 0.0:
                work[A_SCALE] = kin + (e[U_TENSION] + e[U_ROLLING] + e[U_SHEARING] + e[U_CONTACT])
            work[A_SCALE] = max(work[A_SCALE], abs(e[W_BOUNDARY]) + abs(e[W_BODY]))
            if work[A_SCALE] > 0 and kin > 1e3 * work[A_SCALE]:
                return BLOWUP, dropped, step
    for p in range(n):
        if not (math.isfinite(P.vel[p, 0]) and math.isfinite(P.vel[p, 1])
                and math.isfinite(P.omega[p]) and math.isfinite(P.pos[p, 1])):
            return NONFINITE, dropped, step0 + n_steps - 1
    return OK, dropped, step0 + n_steps - 1


def strain_energy(e):
    """U: the strain energy of the bonds' three modes and of the contacts."""
    e = np.asarray(e)
    return e[..., U_TENSION] + e[..., U_ROLLING] + e[..., U_SHEARING] + e[..., U_CONTACT]


def total_energy(e):
    """KE + U - (work put in) + (energy dissipated): constant for a correct run."""
    e = np.asarray(e)
    return (e[..., KE_TRANS] + e[..., KE_ROT] + e[..., U_TENSION] + e[..., U_ROLLING]
            + e[..., U_SHEARING] + e[..., U_CONTACT] - e[..., W_BOUNDARY] - e[..., W_BODY]
            + e[..., D_DAMPING] + e[..., D_FRICTION] + e[..., D_FRACTURE])
