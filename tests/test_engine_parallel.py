"""Deterministic parallel kernels: 1 and 2 threads give bit-identical histories.

Bit-identity is a statement about one build on one machine (both sides run code compiled
by the same numba for the same CPU; CI checks it under the host and the generic target,
pytest -m roundoff): the parallel kernels sum every disc's loads in bond order, as the
serial ones do, so no rounding differs.
"""
import math

import numba
import numpy as np
import pytest

from dem import assembly, simulate

pytestmark = pytest.mark.roundoff


def _run(threads, nx=80, ny=60):
    """A hex lattice of > 4096 discs (two reduction blocks), contacts, Rayleigh damping, a pulse."""
    cfg = {"threads": threads, "bonds": {"cutoff_gap": 2.5e-4},
           "damping": {"type": "rayleigh", "mode": "both", "ratio": 0.05, "frequency": 2e4},
           "contacts": {"enabled": True},
           "drive": [{"name": "bottom", "select": {"lowest": nx}, "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, 20.0], "duration": 2e-6}}],
           "gravity": [0.0, -9.81], "time": {"t_end": 6e-6},
           "output": {"interval": 1e-6, "snapshots": [3e-6], "progress": False}}
    model, state = simulate.build(cfg, assembly.hex_lattice(nx, ny, 1e-3, 1e-4))
    model.parallel_min = 0           # use the parallel kernels whenever threads > 1
    ds = simulate.run(model, state)
    return ds, numba.get_num_threads()


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_one_and_two_threads_give_identical_histories():
    one, t1 = _run(1)
    two, t2 = _run(2)
    assert (t1, t2) == (1, 2)
    assert one.attrs["n_particles"] > 4096
    moving = float(np.abs(one.vy).max())
    assert moving > 1.0                       # the pulse is in the sample
    for name in one.data_vars:
        a, b = one[name].values, two[name].values
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name


def test_threads_beyond_numba_pool_is_a_named_error():
    from dem.config import ConfigError
    cfg = {"threads": numba.config.NUMBA_NUM_THREADS + 1, "bonds": {"cutoff_gap": 2.5e-4},
           "drive": [], "time": {"t_end": 1e-7}, "output": {"progress": False}}
    with pytest.raises(ConfigError, match="threads"):
        simulate.simulate(cfg, assembly.hex_lattice(4, 4, 1e-3, 1e-4))


def _scrambled_lattice(seed=4):
    """A hex lattice whose disc numbering is shuffled, so a height cut crosses most bonds."""
    asm = assembly.hex_lattice(20, 16, 1e-3, 1e-4)
    perm = np.random.default_rng(seed).permutation(asm.pos.shape[0])
    return asm.pos[perm], asm.radius[perm]


@pytest.mark.parametrize("chunks", [1, 2, 3, 7])
def test_chunked_scatter_equals_serial_loop_bit_for_bit(chunks):
    """The parallel bond loop's per-chunk scatter gives every disc's sum in bond order: the
    serial loop's bits, for any cut, damping, tracking and q, on a shuffled numbering. The
    loads start from last step's (here NaN): every disc's must be zeroed, also those of the
    discs that keep no bond."""
    from dem import kernels as K, system
    pos0, radius = _scrambled_lattice()
    i, j = _pairs(pos0, radius)
    alone = (i != 5) & (j != 5) & (i != 77) & (j != 77)     # discs 5 and 77 keep no bond
    i, j = i[alone], j[alone]
    tb = system.make_bonds(pos0, radius, 0.0, i, j, 0.9, 0.3, 1e9, 0.2)
    rng = np.random.default_rng(1)
    n = pos0.shape[0]
    pos = pos0 + 1e-6 * rng.standard_normal(pos0.shape)
    theta = 1e-3 * rng.standard_normal(n)
    vel = rng.standard_normal((n, 2))
    omega = 1e2 * rng.standard_normal(n)
    active = tb.active.copy()
    active[::9] = 0                                   # some broken bonds add zeros
    part = system.partition(pos0[:, 1], tb.i, tb.j, chunks)
    ptr, run, role = part
    assert ptr.size == chunks + 1 and run.shape == (role.size, 2) and np.all(run[:, 1] > run[:, 0])
    bonds = [np.concatenate([np.arange(lo, hi) for lo, hi in run[ptr[c]:ptr[c + 1]]])
             for c in range(chunks)]
    counts = np.bincount(np.concatenate(bonds), minlength=tb.n)
    assert counts.min() == 1 and (chunks == 1 or counts.max() == 2)
    assert all(np.all(np.diff(b) > 0) for b in bonds)      # increasing within each chunk

    def loop(kernel, p):
        stale = lambda *shape: np.full(shape, np.nan)   # last step's loads: never read
        out = dict(force=stale(n, 2), moment=stale(n), fdamp=stale(n, 2),
                   mdamp=stale(n), q=np.zeros((tb.n, 4)), peak=np.zeros(tb.n))
        z2 = np.zeros((0, 2))
        kernel(pos, theta, vel, omega, radius, tb.i, tb.j, tb.bp, active, 0.0, 1e-6, z2, z2, z2,
               z2, out["q"], True, True, 1e9, 0.2, 0.05, out["peak"], False, np.zeros(3),
               np.zeros((1, 3)), True, out["force"], out["moment"], out["fdamp"], out["mdamp"], *p)
        return out

    none = (np.zeros(0, np.int64), np.zeros((0, 2), np.int32), np.zeros(0, np.int8))
    ref = loop(K.bond_loads, none)
    got = loop(K.bond_loads_par, part)
    assert np.abs(ref["force"]).max() > 0 and ref["peak"].max() > 0
    assert np.all(ref["force"][[5, 77]] == 0.0) and np.all(np.isfinite(ref["mdamp"]))
    for name in ref:
        assert np.array_equal(ref[name], got[name]), name


def _pairs(pos, radius, gap=2.5e-4):
    d = np.linalg.norm(pos[:, None] - pos[None], axis=-1) - radius[:, None] - radius[None]
    i, j = np.nonzero(np.triu(d < gap, 1))
    return i, j


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_crack_growth_on_two_threads_gives_the_serial_events():
    """Crack growth reads q written by the chunk owning each bond: the events, the released
    energy and the histories of 1 and 2 threads agree bit for bit."""
    def run(threads):
        nx, ny = 70, 60
        cfg = {"threads": threads, "bonds": {"cutoff_gap": 2.5e-4, "fracture": "grow",
                                             "surface_energy": 0.02},
               "drive": [{"name": "bottom", "select": {"lowest": nx},
                          "components": ["vx", "vy", "omega"],
                          "history": {"shape": "square", "velocity": [0.0, 20.0],
                                      "duration": 2e-6}}],
               "time": {"t_end": 6e-6}, "output": {"interval": 1e-6, "progress": False}}
        model, state = simulate.build(cfg, assembly.hex_lattice(nx, ny, 1e-3, 1e-4))
        model.parallel_min = 0
        return simulate.run(model, state)
    one, two = run(1), run(2)
    assert one.sizes["event"] > 100                 # cracks grow and bonds break
    for name in one.data_vars:
        a, b = one[name].values, two[name].values
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name


def test_blocked_rebuild_check_agrees_with_the_serial_scan():
    """The parallel rebuild check merges each block's two largest displacements: the same
    answer as the serial scan, whether the two largest lie in one block or in two."""
    from dem.contacts import moved_too_far, moved_too_far_par
    from dem.model import BLOCK
    n = 3 * BLOCK + 17
    skin = 1e-4
    rng = np.random.default_rng(0)
    top2 = np.zeros((-(-n // BLOCK), 2))
    answers = set()
    for trial in range(40):
        ref = rng.uniform(0, 0.01, (n, 2))
        x = ref + 1e-3 * skin * rng.standard_normal((n, 2))
        a, b = rng.choice(n, 2, replace=False) if trial % 2 else (5, 9)  # apart, or one block
        x[a, 0] += rng.uniform(0.3, 0.7) * skin
        x[b, 1] += rng.uniform(0.3, 0.7) * skin
        serial = moved_too_far(x, ref, 0.0, skin)
        assert moved_too_far_par(x, ref, 0.0, skin, top2) == serial
        answers.add(bool(serial))
    assert answers == {True, False}                  # both outcomes were exercised


def test_strain_energy_sums_are_blocked_alike_serial_parallel_and_in_the_loop():
    """The strain energies are summed in bond order within blocks of BLOCK bonds, then the
    blocks in order: the serial bond loop's running sums, strain_energies and its parallel
    twin give the same bits; the blocked sum is the exact sum to rounding; and with a
    single block (every paper-sized table) it is the plain running sum in bond order."""
    from dem import kernels as K, system
    from dem.model import BLOCK
    asm = assembly.hex_lattice(60, 50, 1e-3, 1e-4)
    i, j = _pairs(asm.pos, asm.radius)
    tb = system.make_bonds(asm.pos, asm.radius, 0.0, i, j, 0.9, 0.3, 1e9, 0.2)
    assert tb.n > 2 * BLOCK                               # three blocks
    rng = np.random.default_rng(3)
    n = asm.pos.shape[0]
    pos = asm.pos + 2e-6 * rng.standard_normal(asm.pos.shape)
    theta = 1e-3 * rng.standard_normal(n)
    active = tb.active.copy()
    active[::7] = 0
    nbk = -(-tb.n // BLOCK)
    z2, z1 = np.zeros((0, 2)), np.zeros(0)
    none = (np.zeros(0, np.int64), np.zeros((0, 2), np.int32), np.zeros(0, np.int8))

    def in_loop(bi, bj, bp, act, blocks):
        q, e = np.zeros((bi.size, 4)), np.zeros(3)
        K.bond_loads(pos, theta, np.zeros((n, 2)), np.zeros(n), asm.radius, bi, bj, bp, act, 0.0,
                     0.0, z2, z2, z2, z2, q, True, False, 1e9, 0.2, 0.05, z1, True, e,
                     np.full((blocks, 3), 7.0), True, np.zeros((n, 2)), np.zeros(n), z2, z1,
                     *none)
        return q, e

    q, e_loop = in_loop(tb.i, tb.j, tb.bp, active, nbk)
    e_ser, e_par = np.zeros(3), np.zeros(3)
    K.strain_energies(tb.bp, active, q, e_ser, np.zeros((nbk, 3)))
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    K.strain_energies_par(tb.bp, active, q, e_par, np.zeros((nbk, 3)))
    assert np.array_equal(e_loop, e_ser) and np.array_equal(e_loop, e_par)
    # the exact sum: math.fsum of the per-bond energies
    terms = np.array([[0.5 * tb.bp[b, K.KN] * q[b, 0] ** 2, 0.5 * tb.bp[b, K.KR] * q[b, 1] ** 2,
                       0.5 * (tb.bp[b, K.A11] * q[b, 2] ** 2 + 2 * tb.bp[b, K.A12] * q[b, 2]
                              * q[b, 3] + tb.bp[b, K.A22] * q[b, 3] ** 2)]
                      for b in range(tb.n) if active[b]])
    exact = np.array([math.fsum(terms[:, k]) for k in range(3)])
    # recursive summation of n nonnegative terms errs by at most (n - 1) u of the sum
    # (u = eps / 2), and each term is formed in another order (a few ulp): n eps covers both
    bound = (terms.shape[0] + 4) * np.finfo(float).eps
    assert np.all(exact > 0) and np.allclose(e_loop, exact, rtol=bound, atol=0)
    # one block: the plain running sum in bond order
    m = BLOCK - 5
    q1, e1 = in_loop(tb.i[:m], tb.j[:m], tb.bp[:m], active[:m], 1)
    run = np.zeros(3)
    for b in range(m):
        if active[b]:
            fn, mr, gi, gj = K.bond_law(tb.bp, b, 1.0, *q1[b])
            run[0] += 0.5 * fn * q1[b, 0]
            run[1] += 0.5 * mr * q1[b, 1]
            run[2] += 0.5 * (gi * q1[b, 2] + gj * q1[b, 3])
    assert np.array_equal(e1, run)


def test_partition_of_no_bonds_and_of_a_two_bond_chain():
    """Runs: none without bonds; a chain 0-1-2 cut between discs 0 and 1 gives chunk 0 bond 0
    (its disc i only) and chunk 1 bond 0 (disc j) then bond 1 (both discs)."""
    from dem import kernels as K, system
    y = np.array([0.0, 1.0, 2.0])
    ptr, run, role = system.partition(y, np.zeros(0, np.int64), np.zeros(0, np.int64), 2)
    assert ptr.tolist() == [0, 0, 0] and run.shape == (0, 2) and role.size == 0
    ptr, run, role = system.partition(y, np.array([0, 1]), np.array([1, 2]), 2)
    assert ptr.tolist() == [0, 1, 3]
    assert run.tolist() == [[0, 1], [0, 1], [1, 2]]
    assert role.tolist() == [K.ROLE_I, K.ROLE_J, K.ROLE_BOTH]


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs 2 numba threads")
def test_a_bondless_packing_runs_on_two_threads_as_on_one():
    """No bonds (a granular gas, contacts only): the parallel path's empty partition."""
    asm = assembly.hex_lattice(12, 10, 1e-3, 1e-4)
    def run(threads):
        cfg = {"threads": threads, "bonds": {"cutoff_gap": 1e-6}, "contacts": {"enabled": True},
               "drive": [{"select": {"lowest": 12}, "components": ["vx", "vy"],
                          "history": {"shape": "square", "velocity": [0.0, 20.0],
                                      "duration": 1e-3}}],
               "time": {"t_end": 1e-3}, "output": {"progress": False}}
        with pytest.warns(Warning, match="has no bonds"):
            model, state = simulate.build(cfg, asm)
        assert model.bonds.n == 0
        model.parallel_min = 0                          # the parallel path at 120 discs
        simulate.advance(model, state, 300)
        assert model.parallel_used == (threads > 1)
        assert state.contacts.flags[3] < 300           # discs touched: the law's pass ran
        return state.particles.pos.copy(), state.particles.vel.copy()
    one, two = run(1), run(2)
    assert np.abs(one[1][12:]).max() > 0               # undriven discs were hit
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
