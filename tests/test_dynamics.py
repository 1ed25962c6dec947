"""Time integration against analytic solutions: two-disc modes, chain wave speed,
Rayleigh damping, energy balance, critical time step."""
import dataclasses
import math

import numpy as np
import pytest

from dem import integrate, simulate
from common.errors import ConfigError
from tests.helpers import (R, RHO, asm, brute_pairs, free_config, period_from_zero_crossings,
                           trajectory)

GAP = 1e-4
L = 2 * R + GAP
M = RHO * math.pi * R ** 2
I = 0.5 * M * R ** 2


def _pair(vel=None, omega=None):
    return asm([[0, 0], [L, 0]], vel=vel, omega=omega)


def _discrete(w, dt):
    """Leapfrog's frequency for a mode of exact angular frequency w."""
    return 2 / dt * math.asin(w * dt / 2)


def _mode_test(vel, omega, signal, w_exact, safety=0.05, periods=6):
    model, _, _ = trajectory(free_config([(0, 1)], safety=safety), _pair(vel, omega), 1)
    dt = model.dt
    n = int(periods * 2 * math.pi / w_exact / dt)
    model, state, tr = trajectory(free_config([(0, 1)], safety=safety), _pair(vel, omega), n)
    period, crossings = period_from_zero_crossings(tr.t, signal(tr))
    assert crossings >= periods - 1
    w_meas = 2 * math.pi / period
    assert w_meas == pytest.approx(_discrete(w_exact, dt), rel=2e-3)
    assert w_meas == pytest.approx(w_exact, rel=5e-3)
    return model


def test_two_disc_tension_mode():
    model, state = simulate.build(free_config([(0, 1)]), _pair())
    kn = model.bonds.kn[0]
    v0 = 1e-3
    _mode_test([[-v0, 0], [v0, 0]], None, lambda tr: tr.vel[:, 1, 0], math.sqrt(2 * kn / M))


def test_two_disc_rolling_mode():
    model, state = simulate.build(free_config([(0, 1)]), _pair())
    kr = model.bonds.kr[0]
    w0 = 1.0
    _mode_test(None, [w0, -w0], lambda tr: tr.omega[:, 0], math.sqrt(2 * kr / I))


def test_two_disc_shearing_mode():
    """Same-sense rotation couples to relative tangential translation; with zero
    angular momentum the only motion is the shear mode,
    w^2 = 4 k_sh (2/(m L^2) + 1/(m R^2))."""
    model, state = simulate.build(free_config([(0, 1)]), _pair())
    ksh = model.bonds.bp[0, 6]
    w0 = 1.0
    mu = M / 2
    udot = -2 * I * w0 / (mu * L)           # zero total angular momentum
    vel = [[0, -udot / 2], [0, udot / 2]]
    w_exact = math.sqrt(4 * ksh * (2 / (M * L * L) + 1 / (M * R * R)))
    _mode_test(vel, [w0, w0], lambda tr: tr.omega[:, 0], w_exact)


def test_chain_longitudinal_wave_speed():
    """A straight bonded chain carries long waves at d sqrt(k_n / m)."""
    n = 200
    pos = np.column_stack([np.zeros(n), np.arange(n) * L])
    drive = [{"name": "base", "select": {"ids": [0]},
              "history": {"shape": "half_sine", "velocity": [0, -1e-3], "duration": 8e-6}}]
    cfg = free_config([(k, k + 1) for k in range(n - 1)], drive=drive)
    model, _ = simulate.build(cfg, asm(pos))
    c = L * math.sqrt(model.bonds.kn[0] / M)
    t_end = 180 * L / c          # the pulse has passed disc 120; its echo has not returned
    model, state, tr = trajectory(cfg, asm(pos), int(t_end / model.dt), every=2)
    vy = -tr.vel[:, :, 1]

    def arrival(k):   # centroid in time of the first pulse at disc k
        s = np.clip(vy[:, k], 0, None)
        return np.sum(tr.t * s) / np.sum(s)

    k1, k2 = 40, 120
    c_meas = (k2 - k1) * L / (arrival(k2) - arrival(k1))
    assert c_meas == pytest.approx(c, rel=2e-3)


@pytest.mark.parametrize("mode", ["mass", "stiffness"])
def test_rayleigh_damping_rate(mode):
    """The tension mode's amplitude decays as exp(-xi w t) with xi the target ratio at w."""
    model, _ = simulate.build(free_config([(0, 1)]), _pair())
    w = math.sqrt(2 * model.bonds.kn[0] / M)
    xi = 0.02
    damping = {"type": "rayleigh", "ratio": xi, "frequency": w / (2 * math.pi), "mode": mode}
    cfg = free_config([(0, 1)], safety=0.05, damping=damping)
    v0 = 1e-3
    model, _ = simulate.build(cfg, _pair([[-v0, 0], [v0, 0]]))
    n = int(10 * 2 * math.pi / w / model.dt)
    model, state, tr = trajectory(cfg, _pair([[-v0, 0], [v0, 0]]), n)
    x = tr.pos[:, 1, 0] - tr.pos[:, 0, 0] - L
    peaks = [k for k in range(1, len(x) - 1) if x[k] > x[k - 1] and x[k] >= x[k + 1] and x[k] > 0]
    tp, xp = tr.t[peaks], x[peaks]
    rate = -np.polyfit(tp, np.log(xp), 1)[0]
    assert rate == pytest.approx(xi * w, rel=0.02)
    # the damping energy is the energy that went missing
    e = tr.energy[-1]
    total = integrate.total_energy(tr.energy)
    assert e[integrate.D_DAMPING] > 0.5 * 0.5 * M * (2 * v0) ** 2 * 0.5
    assert np.abs(total - total[0]).max() < 1e-3 * (M * v0 ** 2)


def test_energy_balance_undamped_long_run():
    """>= 1e4 undamped steps of a driven bonded lattice: KE + U - W_boundary is constant to
    1e-6 of the input energy, the driven boundary's work included."""
    nx, ny = 8, 10
    s = L
    pos = np.array([[(x + 0.5 * (y % 2)) * s, y * s * math.sqrt(3) / 2]
                    for y in range(ny) for x in range(nx)]) + [0.5 * s, R]
    W = nx * s
    cfg = {"bonds": {"pairs": brute_pairs(pos, R, W, 2.0e-4)}, "contacts": {"enabled": False},
           "drive": [{"select": {"lowest": nx},
                      "history": {"shape": "square", "velocity": [0, -1e-3], "duration": 2e-6}}],
           "time": {"t_end": 1.0, "safety": 0.5}, "output": {"interval": 1e-6, "progress": False}}
    model, state = simulate.build(cfg, asm(pos, width=W))
    assert model.bonds.n == 3 * nx * ny - 2 * nx      # full triangular lattice, periodic in x
    n_steps = 12000
    e_hist = []
    pulse_steps = int(2e-6 / model.dt) + 2
    v, w, e = simulate.advance(model, state, pulse_steps)
    for _ in range(60):
        v, w, e = simulate.advance(model, state, (n_steps - pulse_steps) // 60)
        e_hist.append(e.copy())
    assert state.step >= 10000
    e_hist = np.array(e_hist)
    total = integrate.total_energy(e_hist)
    w_in = e_hist[-1, integrate.W_BOUNDARY]
    assert w_in > 0
    assert np.abs(total).max() < 1e-6 * w_in
    # energy really moved between kinetic and strain energy (the test is not vacuous)
    ke = e_hist[:, integrate.KE_TRANS]
    assert ke.max() - ke.min() > 0.2 * w_in


def test_user_dt_above_critical_is_refused():
    model, _ = simulate.build(free_config([(0, 1)]), _pair())
    with pytest.raises(ConfigError, match=r"time\.dt .* exceeds the critical time step"):
        simulate.build(free_config([(0, 1)], dt=1.01 * model.dt_critical), _pair())
    simulate.build(free_config([(0, 1)], dt=0.99 * model.dt_critical), _pair())


def test_dt_critical_is_the_real_stability_limit():
    """Just below dt_crit the undamped pair stays bounded; just above it, it blows up."""
    model, _ = simulate.build(free_config([(0, 1)]), _pair())
    dtc = model.dt_critical
    v0 = 1e-3
    cfg = free_config([(0, 1)], dt=0.999 * dtc, t_end=1.0)
    # a little of every mode, so the fastest (shear) one is excited too
    model, state = simulate.build(cfg, _pair([[-v0, 1e-2 * v0], [v0, 0]], [1e-3, 0]))
    simulate.advance(model, state, 3000)
    assert np.abs(state.vel).max() < 50 * v0
    model = dataclasses.replace(model, dt=1.02 * dtc)   # bypass the config guard to show why it exists
    with pytest.raises(simulate.SimulationError, match="blew up"):
        for _ in range(200):
            simulate.advance(model, state, 100)


def test_stiffness_damping_reduces_critical_step():
    base, _ = simulate.build(free_config([(0, 1)]), _pair())
    damping = {"type": "rayleigh", "ratio": 0.5, "frequency": 1e5, "mode": "stiffness"}
    damped, _ = simulate.build(free_config([(0, 1)], damping=damping), _pair())
    w = 2 / base.dt_critical
    xi = 0.5 * damped.damping.beta_k * w
    assert damped.dt_critical == pytest.approx(2 / w * (math.sqrt(1 + xi * xi) - xi), rel=1e-9)
    assert damped.dt_critical < base.dt_critical


def test_same_config_same_numbers():
    cfg = free_config([(0, 1)], t_end=2e-5)
    cfg["drive"] = [{"select": {"ids": [0]}, "history": {"velocity": [0.0, -1.0], "duration": 1e-6}}]
    a = simulate.simulate(cfg, _pair())
    b = simulate.simulate(cfg, _pair())
    np.testing.assert_array_equal(a.energy_total.values, b.energy_total.values)
    np.testing.assert_array_equal(a.final_x.values, b.final_x.values)


def test_local_damping_settles_to_static_equilibrium():
    """Cundall's local damping: a bonded pair under a constant pull (gravity on the free
    disc, the other held) comes to rest at the static stretch m g / k_n."""
    g = -1.0e6      # m/s^2, large enough for a measurable stretch
    cfg = free_config([(0, 1)], t_end=1.0, gravity=[0.0, g],
                      damping={"type": "local", "local": 0.7},
                      drive=[{"select": {"ids": [0]},
                              "history": {"shape": "table", "t": [0.0], "values": [[0, 0, 0]]}}])
    pair = asm([[0, L], [0, 0]])              # disc 1 hangs below the held disc 0
    model, state = simulate.build(cfg, pair)
    kn = model.bonds.kn[0]
    for _ in range(40):
        v, w, e = simulate.advance(model, state, 500)
    extension = (state.pos[0, 1] - state.pos[1, 1]) - L
    assert extension == pytest.approx(M * abs(g) / kn, rel=1e-6)
    assert np.abs(v).max() < 1e-9 * abs(g) * model.dt * 1e3
    # the work gravity did went into strain energy and local-damping dissipation
    assert e[integrate.D_DAMPING] > 0
    total = e[integrate.U_TENSION] + e[integrate.D_DAMPING] - e[integrate.W_BODY]
    assert abs(total) < 1e-6 * abs(e[integrate.W_BODY])


def test_snapshots_are_taken_at_their_own_step():
    """A snapshot at t = 0 shows the initial positions (not those one step later), and its
    velocities are the integer-step ones (half the first half-step velocity of a jump)."""
    cfg = free_config([(0, 1)], t_end=1e-5)
    cfg["drive"] = [{"select": {"ids": [0]}, "history": {"velocity": [0.0, -1.0], "duration": 1e-6}}]
    cfg["output"]["snapshots"] = [0.0]
    ds = simulate.simulate(cfg, _pair())
    np.testing.assert_allclose(ds.snapshot_x[0], ds.x0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(ds.snapshot_y[0], ds.y0, rtol=0, atol=1e-15)
    assert float(ds.snapshot_vy[0, 0]) == pytest.approx(-0.5)
