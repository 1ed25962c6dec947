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


@pytest.mark.roundoff
def test_peak_ratio_skipped_only_where_it_stays_zero():
    """With beta = 0 on every bond (intact_fraction 1) Eq. 2's ratio is 0 for every bond, so the
    run skips it and keeps no peak array; forcing the tracking changes no number (bit for bit:
    a statement about one build on one machine, checked under the host and generic targets)."""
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


@pytest.mark.roundoff
def test_bonding_rotations_are_stored_only_when_some_disc_was_rotated():
    """A run bonds unrotated discs: its table has NCOL columns. Discs bonded at rotations
    theta0 get NCOL_ROT, and the law then sees only the rotation since bonding: the loads at
    theta0 + d equal those of the unrotated table at d."""
    a = _cases()["random"]
    i, j, _ = assembly.find_pairs(a, 2.5e-4)
    plain = system.make_bonds(a.pos, a.radius, a.width, i, j, 0.9, 0.045, 2e10, 0.18)
    zeros = system.make_bonds(a.pos, a.radius, a.width, i, j, 0.9, 0.045, 2e10, 0.18,
                              theta=np.zeros(a.n))
    theta0 = np.random.default_rng(2).uniform(-3, 3, a.n)
    rot = system.make_bonds(a.pos, a.radius, a.width, i, j, 0.9, 0.045, 2e10, 0.18, theta=theta0)
    assert plain.bp.shape[1] == zeros.bp.shape[1] == K.NCOL and rot.bp.shape[1] == K.NCOL_ROT
    assert np.array_equal(rot.bp[:, :K.NCOL], plain.bp)
    assert np.array_equal(rot.bp[:, K.THI0], theta0[i])
    assert np.array_equal(rot.bp[:, K.THJ0], theta0[j])
    rng = np.random.default_rng(3)
    pos = a.pos + 1e-6 * rng.standard_normal(a.pos.shape)
    d = 1e-3 * rng.standard_normal(a.n)

    def loads(tb, theta):
        f, m, q, e = np.zeros((tb.n, 2)), np.zeros((tb.n, 2)), np.zeros((tb.n, 4)), np.zeros(3)
        z = np.zeros((tb.n, 2))
        K.bond_forces(pos, theta, np.zeros_like(pos), np.zeros(a.n), tb.i, tb.j, tb.bp, tb.active,
                      a.width, 0.0, f, m, z, z.copy(), q, e)
        return f, m, e

    f0, m0, e0 = loads(plain, d)
    f1, m1, e1 = loads(rot, theta0 + d)
    assert np.abs(m0).max() > 0 and e0.sum() > 0
    np.testing.assert_allclose(f1, f0, rtol=1e-9, atol=1e-9 * np.abs(f0).max())
    np.testing.assert_allclose(m1, m0, rtol=1e-9, atol=1e-9 * np.abs(m0).max())
    np.testing.assert_allclose(e1, e0, rtol=1e-9)
