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


def test_skin_list_equals_a_search_every_step():
    """A list rebuilt every step (skin ~ 0) and the default skin give identical histories."""
    ref, st_ref = _run(skin=1e-15)
    ds, st = _run()
    assert float(ds.energy_strain_contact.max()) > 0          # discs do touch
    assert float(ds.energy_dissipated_friction[-1]) > 0       # and slide
    assert st.contacts.flags[1] < st_ref.contacts.flags[1] / 5  # far fewer rebuilds
    for name in ("final_x", "final_y", "final_theta", "energy_total", "energy_strain_contact",
                 "energy_dissipated_friction", "vy"):
        np.testing.assert_array_equal(ds[name].values, ref[name].values, err_msg=name)


def test_list_grows_on_demand_without_changing_results(monkeypatch):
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
