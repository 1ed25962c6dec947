"""TRUBAL contacts: elastic collision and Coulomb sliding against analytic results."""
import math

import numpy as np
import pytest

from dem import simulate
from tests.helpers import R, RHO, asm, trajectory

M = RHO * math.pi * R ** 2
G = 9.81
MU = 0.5
KN = 1.0e6          # N/m per m depth


def _contact_cfg(drive, t_end, dt=None, safety=0.1, **contacts):
    return {"bonds": {"pairs": []}, "gravity": [0.0, -G] if drive else [0.0, 0.0],
            "contacts": {"enabled": True, "normal_stiffness": KN, "friction": MU, **contacts},
            "drive": drive, "time": {"t_end": t_end, "dt": dt, "safety": safety},
            "output": {"interval": 1e-4, "progress": False}}


def test_head_on_collision_is_elastic_with_hertz_free_duration():
    """Linear spring contact: restitution 1 and contact time pi sqrt(m_eff / k_n)."""
    v0 = 0.1
    a = asm([[0, 0], [2 * R + 1e-5, 0]], vel=[[v0, 0], [-v0, 0]])
    cfg = _contact_cfg([], 1.0, safety=0.02)
    cfg["gravity"] = [0.0, 0.0]
    model, state = simulate.build(cfg, a)
    t_contact = math.pi * math.sqrt(0.5 * M / KN)
    n = int(3 * t_contact / model.dt)
    model, state, tr = trajectory(cfg, a, n)
    vx = tr.vel[:, 0, 0]
    assert vx[-1] == pytest.approx(-v0, rel=1e-3)
    touching = np.flatnonzero(np.abs(vx) < v0 * (1 - 1e-4))
    duration = tr.t[touching[-1]] - tr.t[touching[0]]
    assert duration == pytest.approx(t_contact, rel=0.02)


def _on_floor(v0, lock_rotation):
    """A disc sliding on a huge fixed disc (a flat floor to 1e-4) under gravity."""
    rf = 10.0
    overlap = M * G / KN
    pos = [[0.0, -rf], [0.0, R - overlap]]
    a = asm(pos, radius=[rf, R], vel=[[0, 0], [v0, 0]])
    drive = [{"name": "floor", "select": {"ids": [0]},
              "history": {"shape": "table", "t": [0.0], "values": [[0.0, 0.0, 0.0]]}}]
    if lock_rotation:
        drive.append({"name": "no_spin", "select": {"ids": [1]}, "components": ["omega"],
                      "history": {"shape": "table", "t": [0.0], "values": [[0.0, 0.0, 0.0]]}})
    return a, drive


def test_sliding_disc_stops_where_coulomb_predicts():
    """Rotation locked: constant deceleration mu g, stop after v0^2 / (2 mu g)."""
    v0 = 0.1
    a, drive = _on_floor(v0, True)
    t_stop = v0 / (MU * G)
    cfg = _contact_cfg(drive, 1.5 * t_stop, dt=2e-6)
    model, state, tr = trajectory(cfg, a, int(1.5 * t_stop / 2e-6), every=50)
    x = tr.pos[:, 1, 0]
    assert x[-1] == pytest.approx(v0 ** 2 / (2 * MU * G), rel=5e-3)
    # once stuck, only the shear spring's elastic ringing is left: amplitude mu m g / sqrt(k_s m)
    ring = MU * M * G / math.sqrt(model.law.ks * M)
    assert np.abs(tr.vel[-20:, 1, 0]).max() < 1.1 * ring
    # it stops when Coulomb's law says, not before
    moving = np.flatnonzero(np.abs(tr.vel[:, 1, 0]) > 0.01 * v0)
    assert tr.t[moving[-1]] == pytest.approx(0.99 * t_stop, rel=0.01)
    # the energy balance closes with friction dissipation
    e = tr.energy[-1]
    assert e[9] == pytest.approx(0.5 * M * v0 ** 2, rel=0.01)


def test_sliding_disc_starts_rolling_at_two_thirds_speed():
    """Rotation free: slip ends at t = v0/(3 mu g) with v = 2 v0 / 3 (solid disc)."""
    v0 = 0.1
    a, drive = _on_floor(v0, False)
    t_end = v0 / (MU * G)
    cfg = _contact_cfg(drive, t_end, dt=2e-6)
    model, state, tr = trajectory(cfg, a, int(t_end / 2e-6), every=50)
    v = tr.vel[:, 1, 0]
    w = tr.omega[:, 1]
    assert v[-1] == pytest.approx(2 * v0 / 3, rel=5e-3)
    assert -w[-1] * R == pytest.approx(2 * v0 / 3, rel=5e-3)     # rolling without slip
    # v falls at mu g until it reaches 2 v0 / 3, at t = v0 / (3 mu g)
    t_roll = tr.t[np.flatnonzero(v <= (2 / 3 + 0.005) * v0)[0]]
    assert t_roll == pytest.approx(v0 / (3 * MU * G), rel=0.02)
    early = tr.t < 0.8 * t_roll
    assert np.polyfit(tr.t[early], v[early], 1)[0] == pytest.approx(-MU * G, rel=0.01)
