"""tests/roundoff.py: a difference is judged at each time on the floor seen up to then."""
import numpy as np
import pytest
import xarray as xr

from tests import roundoff


def _history(noise_at, size, n=50, seed=0):
    """A signal of peak 1 (time x 3 regions) plus noise of at most ``size`` from output ``noise_at``."""
    t = np.linspace(0, 1, n)
    x = np.sin(2 * np.pi * 3 * t)[:, None] * np.array([1.0, 0.5, -0.2])
    noise = np.random.default_rng(seed).uniform(-1, 1, x.shape) * size
    noise[:noise_at] = 0.0
    return x, x + noise


def test_the_floor_envelope_is_the_running_max_over_regions_and_seeds():
    ref = np.zeros((4, 2))
    p1, p2 = ref.copy(), ref.copy()
    p1[1, 0], p2[1, 1], p1[3, 1] = 3e-12, -5e-12, 1e-12
    env = roundoff.floor_envelope(ref, [p1, p2])
    assert env.tolist() == [0.0, 5e-12, 5e-12, 5e-12]
    assert roundoff.floor_envelope(np.float64(2.0), [2.0 + 1e-15], timed=False)[0] == pytest.approx(1e-15, rel=0.2)


@pytest.mark.parametrize("size, passes", [(0.0, True), (5e-12, True), (9e-12, True), (3e-11, False)])
def test_a_difference_passes_at_up_to_factor_times_the_floor(size, passes):
    """Floor 1e-12 from output 10: a difference of 9e-12 there is 9 x (passes), 3e-11 is 30 x."""
    ref, got = _history(10, size)
    env = np.where(np.arange(50) >= 10, 1e-12, 0.0)
    v = roundoff.judge("vy", ref, got, env)
    assert v.passed == passes, str(v)
    if size:
        assert v.ratio > 1 and v.at >= 10 and v.rel == pytest.approx(np.abs(got - ref).max(), rel=1e-6)


def test_a_difference_before_the_floor_rises_fails_even_if_small():
    """The same 1e-13 is round-off late (floor 1e-12) and a change early (floor 0 there)."""
    ref, got = _history(0, 1e-13)
    late = np.where(np.arange(50) >= 10, 1e-12, 0.0)
    assert not roundoff.judge("vy", ref, got, late).passed
    assert roundoff.judge("vy", ref, got, np.full(50, 1e-12)).passed
    # a few ulp of the scale are no difference, even where the floor is 0
    tiny = ref.copy()
    tiny[3, 0] = np.nextafter(tiny[3, 0], np.inf)
    assert roundoff.judge("vy", ref, tiny, np.zeros(50)).passed


def test_shape_nan_pattern_and_a_floor_that_is_not_round_off_are_refused():
    ref, _ = _history(0, 0.0)
    env = np.full(50, 1e-12)
    assert "shape" in str(roundoff.judge("vy", ref, ref[:-1], env))
    nan = ref.copy()
    nan[5, 1] = np.nan
    assert not roundoff.judge("vy", ref, nan, env).passed
    assert roundoff.judge("vy", nan, nan.copy(), env).passed
    big = roundoff.judge("vy", ref, ref, np.full(50, 1e-2))
    assert not big.passed and "too long or too chaotic" in str(big)


def test_judge_all_and_the_failure_message_give_the_size_of_the_change():
    ref, got = _history(20, 1e-9)
    mk = lambda v: xr.Dataset({"vy": (("time", "region"), v)})
    pert = [mk(ref + 1e-12), mk(ref - 2e-12)]
    vs = roundoff.judge_all(mk(ref), mk(got), pert, ["vy"])
    assert vs[0].floor == pytest.approx(2e-12) and vs[0].ratio > 100
    with pytest.raises(AssertionError, match=r"vy: max \|difference\| .* round-off floor there 2e-12 .* FAIL"):
        roundoff.assert_within_floor(vs)


def test_perturbed_moves_every_position_by_one_ulp_per_seed():
    from types import SimpleNamespace
    pos = np.random.default_rng(1).uniform(0, 0.03, (40, 2))
    build = lambda: (None, SimpleNamespace(pos=pos.copy()))
    out = roundoff.perturbed(build, lambda m, s: s.pos.copy())
    assert len(out) == len(roundoff.SEEDS) and not np.array_equal(out[0], out[1])
    for p in out:
        assert np.all((p == np.nextafter(pos, np.inf)) | (p == np.nextafter(pos, -np.inf)))


def _events_run(order, steps, bonds, bond_i=(0, 1), bond_j=(1, 2)):
    """A minimal run record: discs at four fixed places, numbered by ``order``."""
    xy = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])[order]
    dt = 1e-7
    return xr.Dataset({"x0": ("particle", xy[:, 0]), "y0": ("particle", xy[:, 1]),
                       "bond_i": ("bond", list(bond_i)), "bond_j": ("bond", list(bond_j)),
                       "event_time": ("event", np.asarray(steps) * dt * (1 + 1e-15)),
                       "event_bond": ("event", bonds), "event_mode": ("event", [1] * len(steps)),
                       "event_broke": ("event", [0] * len(steps))}, attrs={"dt": dt})


def test_events_compare_by_step_and_by_the_discs_of_the_bond():
    a = _events_run([0, 1, 2, 3], [5, 9], [0, 1])
    # discs 0 and 1 swapped: a's bonds (0, 1) and (1, 2) are b's (0, 1) and (0, 2)
    b = _events_run([1, 0, 2, 3], [5, 9], [0, 1], bond_i=(0, 0), bond_j=(1, 2))
    assert roundoff.event_difference(a, b) == ""
    swapped = _events_run([1, 0, 2, 3], [5, 9], [1, 0], bond_i=(0, 0), bond_j=(1, 2))
    assert "2 events of 2 not in the other run" in roundoff.event_difference(a, swapped)
    later = _events_run([0, 1, 2, 3], [5, 10], [0, 1])
    assert roundoff.event_difference(a, later).endswith("the first at step 9")


@pytest.mark.roundoff
def test_the_kernels_are_compiled_for_the_cpu_asked_for():
    """CI runs the roundoff tests again with NUMBA_CPU_NAME=generic: numba then compiles for
    the generic x86-64 (no features beyond the baseline) and keys its cache by that name, so
    the host's cached code is never taken for it. The engine's kernel, once run, is in the
    cache index under the CPU name in force."""
    import os

    from numba.core import config
    from numba.core.registry import cpu_target

    from dem import integrate, simulate
    magic = cpu_target.target_context.codegen().magic_tuple()
    asked = os.environ.get("NUMBA_CPU_NAME")
    assert config.CPU_NAME == asked
    if asked:
        assert magic[1] == asked
        if asked == "generic":
            assert magic[2] == ""                         # no host features
    cfg = {"assembly": {"source": "hex", "hex": {"nx": 4, "ny": 4, "radius": 1e-3, "gap": 1e-4}},
           "bonds": {"cutoff_gap": 2e-4}, "drive": [{"select": {"lowest": 4}}],
           "output": {"progress": False, "regions": {"n": 2}},
           "time": {"t_end": 1e-6}}
    simulate.simulate(cfg)
    index = integrate.run_steps._cache._cache_file._load_index()
    assert magic in {key[1] for key in index}, sorted(key[1][:2] for key in index)
