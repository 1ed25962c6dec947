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
D_damping is constant to round-off (see tests/test_energy.py).

The driving loop is ``advance``: it runs ``n_steps`` steps in compiled code and
returns the output quantities at the last step, so Python only touches output steps.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from common import history as _drive

from . import contacts as _contacts
from . import kernels as _k

# output energy slots (J per m depth)
(KE_TRANS, KE_ROT, U_TENSION, U_ROLLING, U_SHEARING, U_CONTACT, W_BOUNDARY, W_BODY,
 D_DAMPING, D_FRICTION, D_FRACTURE) = range(11)
N_ENERGY = 11
ENERGY_NAMES = ("kinetic_translational", "kinetic_rotational", "strain_tension",
                "strain_rolling", "strain_shearing", "strain_contact", "work_boundary",
                "work_body", "dissipated_damping", "dissipated_friction",
                "released_fracture")
# cumulative accumulators
A_BOUNDARY, A_BODY, A_DAMPING = range(3)

# status codes
OK, NONFINITE, CONTACT_OVERFLOW = 0, 1, 2


@njit(cache=True)
def advance(n_steps, step0, dt,
            pos, vel, theta, omega, mass, inertia, radius, width, gravity,
            driven, hist_t, hist_v, hist_n, hist_mask,
            bi, bj, bp, active, adj_ptr, adj_bond, adj_role,
            alpha_m, beta_k, local_c,
            contact_on, kn_c, ks_c, mu_c, c_i, c_j, c_fs, n_c,
            grow, E, nu, T, dbeta, gl_x, gl_w, peak, events, n_events,
            acc, c_acc, frac_acc, out_v, out_w, out_e):
    """Advance the state by n_steps; write velocities and energies at the last step.

    State arrays (pos, vel, theta, omega, bp, active, contact list, accumulators) are
    updated in place. out_v (N, 2) and out_w (N,) get the integer-step velocities
    (v_{n-1/2} + v_{n+1/2}) / 2 at the last step n; out_e the energies at step n.
    Returns (status, dropped_events).
    """
    n = pos.shape[0]
    nb = bi.size
    f_el = np.zeros((nb, 2))
    m_el = np.zeros((nb, 2))
    f_db = np.zeros((nb, 2))
    m_db = np.zeros((nb, 2))
    q = np.zeros((nb, 4))
    e_bond = np.zeros(3)
    force = np.zeros((n, 2))
    moment = np.zeros(n)
    fdamp = np.zeros((n, 2))
    mdamp = np.zeros(n)
    set_vals = np.zeros((hist_n.size, 3))
    dropped = 0
    status = OK
    for s in range(n_steps):
        step = step0 + s
        t = step * dt
        last = s == n_steps - 1
        # --- forces at x_n (damping from v_{n-1/2}) ---
        _k.bond_forces(pos, theta, vel, omega, bi, bj, bp, active, width, beta_k,
                       f_el, m_el, f_db, m_db, q, e_bond)
        _k.gather(adj_ptr, adj_bond, adj_role, f_el, m_el, force, moment)
        if beta_k > 0.0:      # fdamp, mdamp stay zero otherwise (allocated so)
            _k.gather(adj_ptr, adj_bond, adj_role, f_db, m_db, fdamp, mdamp)
        if contact_on:
            if _contacts.update(pos, vel, omega, radius, width, dt, kn_c, ks_c, mu_c,
                                c_i, c_j, c_fs, n_c, force, moment, c_acc) < 0:
                return CONTACT_OVERFLOW, dropped
        if nb > 0:
            dropped += _k.fracture(t, pos, bi, bj, bp, active, q, width, E, nu, T, grow,
                                   dbeta, gl_x, gl_w, peak, events, n_events, frac_acc)
        if last:
            out_e[:] = 0.0
            out_e[U_TENSION] = e_bond[_k.E_TENSION]
            out_e[U_ROLLING] = e_bond[_k.E_ROLLING]
            out_e[U_SHEARING] = e_bond[_k.E_SHEARING]
            out_e[U_CONTACT] = c_acc[_contacts.C_ENERGY] if contact_on else 0.0
            out_e[D_FRICTION] = c_acc[_contacts.C_SLIP]
            out_e[D_FRACTURE] = frac_acc[0]
        p_bound = 0.0
        p_body = 0.0
        p_damp = 0.0
        p_bound_old = 0.0
        p_body_old = 0.0
        p_damp_old = 0.0
        th = t + 0.5 * dt
        for k in range(hist_n.size):
            nk = hist_n[k]
            set_vals[k] = _drive.evaluate(hist_t[k, :nk], hist_v[k, :nk], th)
        for p in range(n):
            m = mass[p]
            I = inertia[p]
            fbx = m * gravity[0]
            fby = m * gravity[1]
            # damping force on translation and rotation
            fdx = fdamp[p, 0] - alpha_m * m * vel[p, 0]
            fdy = fdamp[p, 1] - alpha_m * m * vel[p, 1]
            mdz = mdamp[p] - alpha_m * I * omega[p]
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
            rx = ry = rz = 0.0
            k = driven[p]
            if k >= 0:
                val = set_vals[k]
                if hist_mask[k, 0]:
                    vx = val[0]
                    rx = m * (vx - vel[p, 0]) / dt - ftx
                if hist_mask[k, 1]:
                    vy = val[1]
                    ry = m * (vy - vel[p, 1]) / dt - fty
                if hist_mask[k, 2]:
                    wz = val[2]
                    rz = I * (wz - omega[p]) / dt - mtz
            # discrete work terms dt/2 f . v_old and dt/2 f . v_new
            p_bound_old += 0.5 * dt * (rx * vel[p, 0] + ry * vel[p, 1] + rz * omega[p])
            p_bound += 0.5 * dt * (rx * vx + ry * vy + rz * wz)
            p_body_old += 0.5 * dt * (fbx * vel[p, 0] + fby * vel[p, 1])
            p_body += 0.5 * dt * (fbx * vx + fby * vy)
            p_damp_old -= 0.5 * dt * (fdx * vel[p, 0] + fdy * vel[p, 1] + mdz * omega[p])
            p_damp -= 0.5 * dt * (fdx * vx + fdy * vy + mdz * wz)
            if last:
                out_e[KE_TRANS] += 0.5 * m * (vel[p, 0] * vx + vel[p, 1] * vy)
                out_e[KE_ROT] += 0.5 * I * omega[p] * wz
                out_v[p, 0] = 0.5 * (vel[p, 0] + vx)
                out_v[p, 1] = 0.5 * (vel[p, 1] + vy)
                out_w[p] = 0.5 * (omega[p] + wz)
            vel[p, 0] = vx
            vel[p, 1] = vy
            omega[p] = wz
            pos[p, 0] += dt * vx
            pos[p, 1] += dt * vy
            theta[p] += dt * wz
            if width > 0.0:
                pos[p, 0] -= width * math.floor(pos[p, 0] / width)
        if last:
            out_e[W_BOUNDARY] = acc[A_BOUNDARY] + p_bound_old
            out_e[W_BODY] = acc[A_BODY] + p_body_old
            out_e[D_DAMPING] = acc[A_DAMPING] + p_damp_old
        acc[A_BOUNDARY] += p_bound_old + p_bound
        acc[A_BODY] += p_body_old + p_body
        acc[A_DAMPING] += p_damp_old + p_damp
    for p in range(n):
        if not (math.isfinite(vel[p, 0]) and math.isfinite(vel[p, 1])
                and math.isfinite(omega[p]) and math.isfinite(pos[p, 1])):
            status = NONFINITE
            break
    return status, dropped


def total_energy(e):
    """KE + U - (work put in) + (energy dissipated): constant for a correct run."""
    e = np.asarray(e)
    return (e[..., KE_TRANS] + e[..., KE_ROT] + e[..., U_TENSION] + e[..., U_ROLLING]
            + e[..., U_SHEARING] + e[..., U_CONTACT] - e[..., W_BOUNDARY] - e[..., W_BODY]
            + e[..., D_DAMPING] + e[..., D_FRICTION] + e[..., D_FRACTURE])
