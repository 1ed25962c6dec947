"""Building at scale: the compiled bond table and the cheap critical-step bound."""
import numpy as np
import pytest

from dem import assembly, bonds, kernels as K, simulate, system


def _cases():
    rnd = assembly.random_assembly(n=270, seed=0)
    hexa = assembly.hex_lattice(12, 10, 1e-3, 1e-4)
    rng = np.random.default_rng(5)
    mixed = assembly.hex_lattice(8, 8, 1e-3, 3e-4)
    mixed = assembly.Assembly(mixed.pos, mixed.radius * rng.uniform(0.85, 1.0, mixed.n), mixed.width)
    return {"random": rnd, "hex": hexa, "unequal": mixed}


def _table(a, cutoff=2.5e-4, E=2e10):
    i, j, _ = assembly.find_pairs(a, cutoff)
    return system.make_bonds(a.pos, a.radius, a.width, i, j, 0.9, 0.045, E, 0.18)


@pytest.mark.parametrize("name", ["random", "hex", "unequal"])
def test_gershgorin_bound_never_below_the_exact_eigenvalue(name):
    a = _cases()[name]
    tb = _table(a, cutoff=5e-4)
    mass = 2400 * np.pi * a.radius ** 2
    inertia = 0.5 * mass * a.radius ** 2
    Kmat = system.linear_stiffness(a.pos, a.width, tb).toarray()
    minv = 1 / np.sqrt(np.column_stack([mass, mass, inertia]).ravel())
    exact = np.linalg.eigvalsh(minv[:, None] * Kmat * minv[None, :])[-1]
    bound = system.eigen_bound(a.pos, a.width, tb, mass, inertia)
    assert bound >= exact * (1 - 1e-12)
    assert bound < 4 * exact             # tight enough to be useful (measured 1.75-1.9x)
    for beta_k in (0.0, 1e-7):
        assert system.critical_dt(bound, beta_k) <= system.critical_dt(exact, beta_k)


def test_build_above_the_exact_limit_uses_the_bound(monkeypatch):
    a = _cases()["hex"]
    cfg = {"bonds": {"cutoff_gap": 2.5e-4}, "drive": [], "time": {"t_end": 1e-6},
           "output": {"progress": False}}
    exact, _ = simulate.build(cfg, a)
    monkeypatch.setattr(system, "EXACT_EIGEN_MAX_DISCS", 10)
    bounded, _ = simulate.build(cfg, a)
    assert (exact.dt_method, bounded.dt_method) == ("exact", "gershgorin")
    assert bounded.dt_critical <= exact.dt_critical


def test_compiled_bond_table_equals_per_bond_geometry():
    a = _cases()["unequal"]
    tb = _table(a)
    bp = tb.bp.copy()
    for b in range(tb.n):
        K.set_geometry(bp[b], a.radius[tb.i[b]], a.radius[tb.j[b]], 0.045, 2e10, 0.18, bonds._GL_X,
                       bonds._GL_W)
    np.testing.assert_array_equal(bp, tb.bp)


def test_peak_ratio_skipped_only_where_it_stays_zero():
    """With beta = 0 on every bond (intact_fraction 1) Eq. 2's ratio is 0 for every bond, so the
    run skips it and keeps no peak array; forcing the tracking changes no number."""
    a = assembly.hex_lattice(6, 8, 1e-3, 1e-4)
    cfg = {"bonds": {"cutoff_gap": 1.5e-4, "intact_fraction": 1.0}, "time": {"t_end": 2e-5},
           "drive": [{"name": "bottom", "select": {"lowest": 6}, "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, -1.0], "duration": 5e-6}}],
           "output": {"progress": False, "interval": 1e-6}}
    model, state = simulate.build(cfg, a)
    assert not model.material.track and state.bonds.peak.size == 0
    skipped = simulate.run(model, state)
    model, state = simulate.build(cfg, a)
    model.material = model.material._replace(track=True)
    state = simulate.new_state(model, a)
    assert state.bonds.peak.size == model.bonds.n
    tracked = simulate.run(model, state)
    assert np.all(skipped.bond_peak_ratio.values == 0.0)
    for name in ("vx", "vy", "energy_strain_shearing", "final_x", "bond_peak_ratio"):
        np.testing.assert_array_equal(skipped[name].values, tracked[name].values)
    cfg["bonds"]["intact_fraction"] = 0.95
    assert simulate.build(cfg, a)[0].material.track
