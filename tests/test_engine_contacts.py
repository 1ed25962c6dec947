"""The Verlet-skin contact list: same contacts as a search every step, growth, overflow."""
import numpy as np
import pytest

from dem import assembly, simulate


def _gas(capacity=8):
    """Unbonded discs on a hex lattice with random velocities: many collisions."""
    a = assembly.hex_lattice(12, 10, 1e-3, 2e-4)
    rng = np.random.default_rng(2)
    a = assembly.Assembly(a.pos, a.radius, a.width, vel=rng.normal(0, 3.0, (a.n, 2)),
                          omega=rng.normal(0, 1e3, a.n))
    cfg = {"bonds": {"pairs": []}, "contacts": {"enabled": True, "capacity": capacity,
                                                 "friction": 0.3},
           "drive": [], "time": {"t_end": 2e-4},
           "output": {"interval": 1e-5, "progress": False}}
    return cfg, a


def _run(skin=None, capacity=8):
    cfg, a = _gas(capacity)
    model, state = simulate.build(cfg, a)
    if skin is not None:
        model.law = model.law._replace(skin=skin)
    ds = simulate.run(model, state)
    return ds, state


@pytest.mark.roundoff
def test_skin_list_equals_a_search_every_step():
    """A list rebuilt every step (skin ~ 0) and the default skin give identical histories:
    a statement about one build on one machine (both sides run code compiled by the same
    numba for the same CPU; CI checks it under the host and the generic target,
    pytest -m roundoff)."""
    ref, st_ref = _run(skin=1e-15)
    ds, st = _run()
    assert float(ds.energy_strain_contact.max()) > 0          # discs do touch
    assert float(ds.energy_dissipated_friction[-1]) > 0       # and slide
    assert st.contacts.flags[1] < st_ref.contacts.flags[1] / 5  # far fewer rebuilds
    for name in ("final_x", "final_y", "final_theta", "energy_total", "energy_strain_contact",
                 "energy_dissipated_friction", "vy"):
        np.testing.assert_array_equal(ds[name].values, ref[name].values, err_msg=name)


@pytest.mark.roundoff
def test_list_grows_on_demand_without_changing_results(monkeypatch):
    """Bit-identical: a statement about one build on one machine
    (both sides run code compiled by the same numba for the same CPU; CI checks it
    under the host and the generic target, pytest -m roundoff)."""
    ref, _ = _run()
    monkeypatch.setattr(simulate, "INITIAL_CANDIDATES_PER_DISC", 0)
    ds, state = _run()
    assert state.contacts.nb_i.size > 16                     # it started at 16 and grew
    np.testing.assert_array_equal(ds.final_x.values, ref.final_x.values)
    np.testing.assert_array_equal(ds.energy_total.values, ref.energy_total.values)


def test_overflow_beyond_capacity_is_a_named_error():
    with pytest.raises(simulate.SimulationError, match="contacts.capacity"):
        _run(capacity=1, skin=5e-3)     # a huge skin: every disc is everyone's candidate


def test_rebuild_rule_is_the_two_largest_displacements():
    """No pair outside the list can touch while d_1 + d_2 < skin (|u_i| + |u_j| bounds the
    change of any separation); one fast disc alone does not force a rebuild."""
    from dem.contacts import moved_too_far
    skin = 1e-4
    ref = np.zeros((5, 2))
    x = ref.copy()
    x[2, 0] = 0.9 * skin                     # one disc: 0.9 skin (the old rule rebuilt at 0.5)
    x[4, 1] = 0.09 * skin
    assert not moved_too_far(x, ref, 0.0, skin)
    x[4, 1] = 0.11 * skin                    # 0.9 + 0.11 > 1: two discs could now meet
    assert moved_too_far(x, ref, 0.0, skin)
    y = ref.copy()
    y[0] = [0.3 * skin, 0.4 * skin]          # 0.5 skin each: exactly the skin, no rebuild yet
    y[1] = [-0.4 * skin, 0.3 * skin]
    assert not moved_too_far(y, ref, 0.0, skin * (1 + 1e-9))
    assert moved_too_far(y, ref, 0.0, skin * (1 - 1e-9))
    # the periodic image counts: a wrap by the width is no displacement
    z = ref.copy()
    z[3, 0] = 0.01 - 0.2 * skin
    assert not moved_too_far(z, ref, 0.01, skin)


def _gas_pairs(v=1.0, gap=2e-4):
    """Unbonded discs, 2 R + gap apart, at random speeds ~ v: steps with and without a touch."""
    a = assembly.hex_lattice(8, 6, 1e-3, gap)
    rng = np.random.default_rng(3)
    a = assembly.Assembly(a.pos, a.radius, a.width, vel=rng.normal(0, v, (a.n, 2)),
                          omega=rng.normal(0, 1e2, a.n))
    cfg = {"bonds": {"pairs": []}, "contacts": {"enabled": True, "friction": 0.3},
           "drive": [], "time": {"t_end": 1.0}, "output": {"progress": False}}
    return simulate.build(cfg, a)


@pytest.mark.roundoff
def test_skipped_contact_pass_changes_no_number():
    """The pass is skipped only when it would add nothing: a run step by step, and the same run
    with the pass forced every step (the 'nothing touched' flag cleared), agree to the bit in
    every disc's state, the shear histories and the energies, over 600 steps in which discs
    touch in 279 and the pass is skipped in 22. Bit-identity is a statement about one build
    on one machine (both sides run code compiled by the same numba for the same CPU; CI
    checks it under the host and the generic target, pytest -m roundoff)."""
    runs = []
    for force_pass in (False, True):
        model, state = _gas_pairs(3.0)
        touched = 0
        energies = []
        for _ in range(600):
            if force_pass:
                state.contacts.flags[2] = 0
            _, _, e = simulate.advance(model, state, 1)
            energies.append(e.copy())
            touched += e[5] > 0                    # integrate.U_CONTACT
        runs.append((state, np.array(energies), touched))
    (a, ea, ta), (b, eb, tb) = runs
    assert b.contacts.flags[3] == 0                                  # forced: never skipped
    assert 100 < ta < 550 and a.contacts.flags[3] > 10           # touches come and go
    P, Q = a.particles, b.particles
    for name in ("pos", "vel", "theta", "omega"):
        assert np.array_equal(getattr(P, name), getattr(Q, name)), name
    m = int(a.contacts.n_nb[0])
    assert np.array_equal(a.contacts.nb_fs[:m], b.contacts.nb_fs[:m])
    assert np.array_equal(ea, eb)


def test_can_touch_bound():
    """No gap can close by more than d_1 + d_2: the pass may be skipped only below half the
    smallest gap (the rest is room for round-off), never with a pair touching at the rebuild."""
    from dem.contacts import can_touch
    g = 1e-4
    sq = lambda d: d * d
    assert not can_touch(sq(0.3 * g), sq(0.19 * g), g)           # 0.49 g < g / 2
    assert can_touch(sq(0.3 * g), sq(0.21 * g), g)               # 0.51 g
    assert not can_touch(0.0, 0.0, g)
    assert can_touch(0.0, 0.0, 0.0) and can_touch(0.0, 0.0, -1e-6)   # touching at the rebuild


def test_a_bonded_lattice_that_never_touches_skips_the_pass():
    """The suite's case (bonded hex lattice, gaps 0.1 R, a 1 m/s pulse): its discs never touch,
    and after the first pass every one is skipped."""
    a = assembly.hex_lattice(20, 20, 1e-3, 1e-4)
    y0 = float(a.pos[:, 1].min())
    cfg = {"bonds": {"cutoff_gap": 1.5e-4}, "contacts": {"enabled": True},
           "damping": {"type": "none"},
           "drive": [{"name": "bottom", "select": {"y_below": y0 + 1e-4},
                      "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, -1.0], "duration": 1e-5}}],
           "time": {"t_end": 1.0}, "output": {"progress": False}}
    model, state = simulate.build(cfg, a)
    simulate.advance(model, state, 200)
    assert state.contacts.n_nb[0] > 0 and state.contacts.gap_min[0] > 0
    assert state.contacts.flags[3] == 200 - 1
