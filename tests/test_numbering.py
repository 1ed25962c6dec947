"""The physics does not depend on how the discs are numbered: the same packing numbered as it
was deposited and row by row (random_assembly's ``order``) gives the same run to round-off,
judged on the run's own round-off floor (tests/roundoff.py), not on a constant."""
import numpy as np
import pytest

from dem import simulate
from tests import roundoff


def _cfg(order, fracture):
    cfg = {"assembly": {"source": "random", "random": {"seed": 3, "order": order}},
           "contacts": {"enabled": True}, "time": {"t_end": 1.5e-4},
           "output": {"interval": 1e-6, "progress": False}}
    if fracture:   # a pulse that breaks bonds near the driven base
        cfg["bonds"] = {"fracture": "grow"}
        cfg["drive"] = [{"select": {"lowest": 20}, "history": {"shape": "square",
                                                             "velocity": [0.0, 60.0],
                                                             "duration": 2e-5}}]
    return cfg


def _run(order, fracture):
    return simulate.run(*simulate.build(_cfg(order, fracture)))


@pytest.mark.roundoff
@pytest.mark.parametrize("fracture", [False, True])
def test_deposition_and_band_numbering_give_the_same_run(fracture):
    """The two numberings sum the same loads in another order, so they differ by round-off
    alone: every region history and energy, at every output time, within FACTOR (10) x the
    round-off floor there (the deposition-numbered run with every initial position moved by
    one ulp, two seeds). Measured on an AMD EPYC, host and generic builds alike: elastic
    2.0 x the floor at most (4e-12 of the peak speed; the numberings round differently at
    every step, the floor once), with crack growth and contacts 0.5 x (1.6e-11 at 50 us,
    1.8e-6 at 150 us where the floor is 2e-5: the round-off grows ~10 x per 15 us, as in
    any run of a breaking, colliding packing; the fixed 1e-11 of the peak this test allowed
    before, set where the suite was written, failed there). With crack growth the same bonds
    crack and break at the same steps, exactly: this does not depend on round-off (the 1945
    events stay at their steps with every position moved by 1e5 ulp; 1e6 moves 3)."""
    dep, bands = _run("deposition", fracture), _run("bands", fracture)
    assert dep.attrs["n_bonds"] == bands.attrs["n_bonds"]
    assert dep.attrs["n_steps"] == bands.attrs["n_steps"]
    assert not np.array_equal(dep.x0.values, bands.x0.values)    # numbered otherwise
    scale = float(np.abs(dep.vy).max())
    assert scale > 0.1                                    # the pulse is in the sample
    floor = roundoff.perturbed(lambda: simulate.build(_cfg("deposition", fracture)),
                               simulate.run)
    # region averages (sums over the same discs in another order), judged on the peak speed
    verdicts = roundoff.judge_all(dep, bands, floor, ("vx", "vy"), scale=scale)
    energies = [v for v in dep.data_vars if v.startswith("energy_")]
    e_scale = max(float(np.abs(dep[v]).max()) for v in energies)
    verdicts += roundoff.judge_all(dep, bands, floor, energies, scale=e_scale)
    roundoff.assert_within_floor(verdicts, "the band-numbered run")
    assert dep.sizes["event"] == bands.sizes["event"]
    if fracture:
        assert dep.sizes["event"] > 100 and int(dep.event_broke.sum()) > 100
        assert roundoff.event_difference(dep, bands) == ""


@pytest.mark.roundoff
def test_the_floor_tells_round_off_from_a_change_of_physics():
    """The same comparison fails for a drive 1e-9 faster: the floor of a breaking, colliding
    run does not hide a change of the physics."""
    cfg = _cfg("bands", True)
    cfg["drive"][0]["history"]["velocity"][1] *= 1 + 1e-9
    dep, faster = _run("deposition", True), simulate.run(*simulate.build(cfg))
    floor = roundoff.perturbed(lambda: simulate.build(_cfg("deposition", True)), simulate.run)
    vy = roundoff.judge_all(dep, faster, floor, ("vy",), scale=float(np.abs(dep.vy).max()))[0]
    assert not vy.passed and vy.ratio > 100, str(vy)
