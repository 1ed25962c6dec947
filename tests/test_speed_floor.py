"""The speed floor (dem.integrate.FLUSH): no subnormal number in a wave's precursor, and only
speeds below the floor are changed."""
import numpy as np

from dem import assembly, integrate, model as M, simulate

TINY = np.finfo(float).tiny      # the smallest normal double


def _subnormal(a):
    a = np.abs(np.asarray(a, float))
    return int(((a > 0) & (a < TINY)).sum())


def test_wave_precursor_holds_no_subnormal_numbers():
    """A pulse up a 16 x 300 hex column. Without the floor its precursor runs into subnormal
    numbers from about step 150 (144-618 of them in the state at steps 150-400, measured
    with the floor removed); with it, none at any of the eight checks, while the front moves
    and the discs far ahead stay exactly at rest."""
    asm = assembly.hex_lattice(16, 300, 1e-3, 1e-4)
    y = asm.pos[:, 1]
    cfg = {"bonds": {"cutoff_gap": 1.5e-4}, "damping": {"type": "none"},
           "drive": [{"name": "bottom", "select": {"y_below": float(y.min()) + 1e-4},
                      "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, -1.0], "duration": 1e-5}}],
           "time": {"t_end": 1.0}, "output": {"progress": False}}
    model, state = simulate.build(cfg, asm)
    for _ in range(8):
        simulate.advance(model, state, 50)
        P, W = state.particles, state.work
        for name, a in (("vel", P.vel), ("omega", P.omega), ("theta", P.theta),
                        ("force", W.force), ("moment", W.moment), ("peak", state.bonds.peak)):
            assert _subnormal(a) == 0, (state.step, name)
    speed = np.abs(state.particles.vel).max(axis=1)
    assert speed.max() > 0.1                              # the pulse is in the column
    top = y > y.max() - 5e-3
    assert np.all(speed[top] == 0.0) and np.all(state.particles.omega[top] == 0.0)


def _move(v0, w0, force, moment, driven=-1, set_vals=(0.0, 0.0, 0.0)):
    """One leapfrog update of one free (or driven) disc of unit mass and inertia, dt = 1."""
    pos = np.zeros((1, 2))
    vel = np.array([v0], float)
    omega = np.array([w0], float)
    theta = np.zeros(1)
    mask = np.ones((1, 3), bool)
    block = np.zeros((1, 8))
    P = M.Particles(pos, vel, theta, omega, np.ones(1), np.ones(1), np.ones(1),
                    np.array([driven], np.int32))
    drv = M.Drive(np.zeros((1, 1)), np.zeros((1, 1, 3)), np.zeros(1, np.int64), mask, np.zeros(2))
    W = M.workspace(1, 0, 1, False, integrate.N_ENERGY, keep_q=False, per_bond=False)
    W = W._replace(force=np.array([force], float), moment=np.array([moment], float),
                   set_vals=np.array([set_vals], float), block=block)
    integrate.move_pass(1.0, 0.0, P, drv, M.Damping(0.0, 0.0, 0.0), W, False, False)
    return vel[0], omega[0], pos[0], theta[0]


def test_floor_sets_to_zero_only_speeds_below_it():
    f = integrate.FLUSH
    # below the floor (either sign), after the update: zero, and the disc does not move
    vel, omega, pos, theta = _move([0.0, 0.0], 0.0, [0.5 * f, -0.9 * f], -0.3 * f)
    assert np.all(vel == 0.0) and omega == 0.0 and np.all(pos == 0.0) and theta == 0.0
    # at or above it: the leapfrog update exactly
    vel, omega, pos, theta = _move([0.0, 0.0], 0.0, [f, -2.5 * f], 1.5 * f)
    assert np.array_equal(vel, [f, -2.5 * f]) and omega == 1.5 * f
    assert np.array_equal(pos, [f, -2.5 * f]) and theta == 1.5 * f
    # ordinary speeds are untouched, also when a tiny load changes them by less than an ulp
    vel, omega, _, _ = _move([1e-3, -2e-3], 5.0, [0.25 * f, 0.0], 0.0)
    assert np.array_equal(vel, [1e-3, -2e-3]) and omega == 5.0
    # a speed that falls to below the floor is zeroed too
    vel, omega, _, _ = _move([3.0 * f, 0.0], 2.0 * f, [-2.5 * f, 0.0], -1.5 * f)
    assert vel[0] == 0.0 and omega == 0.0
    # a prescribed speed is the drive's, even below the floor
    vel, omega, _, _ = _move([0.0, 0.0], 0.0, [0.0, 0.0], 0.0, driven=0,
                             set_vals=(0.5 * f, 0.0, 0.25 * f))
    assert vel[0] == 0.5 * f and omega == 0.25 * f
