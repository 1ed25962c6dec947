"""The physics does not depend on how the discs are numbered: the same packing numbered as it
was deposited and row by row (random_assembly's ``order``) gives the same run to round-off."""
import numpy as np
import pytest

from dem import simulate


def _run(order, fracture):
    cfg = {"assembly": {"source": "random", "random": {"seed": 3, "order": order}},
           "contacts": {"enabled": True}, "time": {"t_end": 1.5e-4},
           "output": {"interval": 1e-6, "progress": False}}
    if fracture:   # a pulse that breaks bonds near the driven base
        cfg["bonds"] = {"fracture": "grow"}
        cfg["drive"] = [{"select": {"lowest": 20}, "history": {"shape": "square",
                                                             "velocity": [0.0, 60.0],
                                                             "duration": 2e-5}}]
    return simulate.run(*simulate.build(cfg))


@pytest.mark.parametrize("fracture", [False, True])
def test_deposition_and_band_numbering_give_the_same_run(fracture):
    """Elastic: the whole run agrees to round-off. With crack growth and contacts the same
    bonds break at the same steps, and the histories agree to round-off while the cracks
    spread (the first 50 us); later the round-off grows, by about 10 x per 15 us (6e-8 of
    the peak speed at 150 us), as in any run of a breaking, colliding packing."""
    dep, bands = _run("deposition", fracture), _run("bands", fracture)
    assert dep.attrs["n_bonds"] == bands.attrs["n_bonds"]
    assert not np.array_equal(dep.x0.values, bands.x0.values)    # numbered otherwise
    scale = float(np.abs(dep.vy).max())
    assert scale > 0.1                                    # the pulse is in the sample
    upto = dep.time.values <= (5e-5 if fracture else np.inf)
    # region averages: sums over the same discs in another order
    for v in ("vx", "vy"):
        assert np.allclose(dep[v].values[upto], bands[v].values[upto], rtol=0,
                           atol=1e-11 * scale), v
    energies = [v for v in dep.data_vars if v.startswith("energy_")]
    e_scale = max(float(np.abs(dep[v]).max()) for v in energies)
    for v in energies:
        assert np.allclose(dep[v].values[upto], bands[v].values[upto], rtol=0,
                           atol=1e-11 * e_scale), v
    assert dep.sizes["event"] == bands.sizes["event"]
    if fracture:
        assert dep.sizes["event"] > 100
        assert np.array_equal(np.sort(dep.event_time.values), np.sort(bands.event_time.values))
