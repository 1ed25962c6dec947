"""Round-off tolerances measured on the run itself, never a constant tuned on one host.

Two runs that should agree "to round-off" (another disc numbering, another build of the
engine, the stored reference results of tests/reference/) are judged against the round-off
floor of the case: the same case with every initial position moved by one ulp, up or down at
random (``benchmarks.verify_engine.perturb_ulp``, after the bonds are made), for each seed of
SEEDS. The floor is how much the run amplifies a round-off error of its inputs; a breaking,
colliding packing amplifies it ~10x per 15 us, an elastic column hardly at all, and the
amplification is the same on every x86-64 host while the round-off of one build need not be.

A quantity passes if its difference is at most FACTOR (``verify_engine.FLOOR_FACTOR``, 10)
times the floor, where the floor of a history at output time t is the largest floor seen up
to t (the running maximum over time, over the non-time axes and over the seeds). Differences
below ULPS units in the last place of the quantity's scale (its largest magnitude) count as
none: that is rounding of the scale itself, not an amplified error. A floor that is not small
against the signal (above FLOOR_MAX of the scale) is refused: there the "round-off" would be a
different realisation and no comparison to round-off means anything.

What does not depend on round-off is compared exactly: which bonds crack and break, and at
which step (``events``).

This module is the one home of that machinery; ``benchmarks.verify_engine`` keeps the
perturbation itself and the factor.
"""
from __future__ import annotations

import collections
from dataclasses import dataclass

import numpy as np

from benchmarks.verify_engine import FLOOR_FACTOR, perturb_ulp

SEEDS = (0, 1)          # the floor is the larger effect of two independent 1-ulp perturbations
FACTOR = FLOOR_FACTOR   # a difference passes at up to FACTOR x the floor
ULPS = 4                # differences below 4 ulp of a quantity's scale are no difference
FLOOR_MAX = 1e-3        # a floor above this fraction of the scale is no longer round-off


def perturbed(build, compute, seeds=SEEDS):
    """[compute(model, state) for each seed], the state's positions moved by one ulp first.

    ``build()`` returns a fresh (model, state) of the case (``dem.simulate.build``)."""
    out = []
    for seed in seeds:
        model, state = build()
        perturb_ulp(state.pos, seed)
        out.append(compute(model, state))
    return out


def _values(x):
    return np.asarray(getattr(x, "values", x), dtype=float)


def _per_time(diff, timed):
    """max |diff| over every axis but the first (time) if ``timed``, else over all (a 1-array)."""
    diff = np.where(np.isnan(diff), 0.0, np.abs(diff))
    if not timed:
        return np.array([diff.max() if diff.size else 0.0])
    return diff.reshape(diff.shape[0], -1).max(axis=1) if diff.size else np.zeros(diff.shape[0])


def floor_envelope(ref, perturbed_values, timed=True):
    """The floor of ``ref`` (array, time first if ``timed``): at each time the largest |ref - p|
    over the perturbed values p and the non-time axes, then its running maximum over time."""
    ref = _values(ref)
    env = np.zeros(ref.shape[0] if timed else 1)
    for p in perturbed_values:
        env = np.maximum(env, _per_time(ref - _values(p), timed))
    return np.maximum.accumulate(env)


@dataclass
class Verdict:
    """One quantity judged on its floor: ``ratio`` = worst |difference| / floor (at the same
    time), ``rel`` and ``floor`` relative to the scale, ``at`` the time index of the worst."""
    name: str
    rel: float
    floor: float
    ratio: float
    at: int
    passed: bool
    reason: str = ""
    basis: str = "round-off floor"     # what ``floor`` is; ``allowed``: the multiple that passes
    allowed: float = FACTOR

    def __str__(self):
        if self.reason:
            return f"{self.name}: {self.reason}"
        where = f" at output {self.at}" if self.at >= 0 else ""
        return (f"{self.name}: max |difference| {self.rel:.3g} of its scale{where}, "
                f"{self.basis} there {self.floor:.3g} ({self.ratio:.3g} x, allowed "
                f"{self.allowed:g} x) {'ok' if self.passed else 'FAIL'}")


def judge(name, ref, got, env, timed=True, scale=None, factor=FACTOR):
    """Verdict on ``got`` against ``ref`` with the floor envelope ``env`` (floor_envelope)."""
    ref, got = _values(ref), _values(got)
    if ref.shape != got.shape:
        return Verdict(name, np.inf, np.nan, np.inf, -1, False,
                       f"shape {got.shape}, reference {ref.shape}")
    if not np.array_equal(np.isnan(ref), np.isnan(got)):
        return Verdict(name, np.inf, np.nan, np.inf, -1, False, "NaN where the reference has a "
                       "number, or a number where it has NaN")
    finite = np.abs(ref[~np.isnan(ref)])
    scale = float(finite.max(initial=0.0)) if scale is None else float(scale)
    err = _per_time(got - ref, timed)
    env = np.asarray(env, dtype=float)
    if scale > 0 and env.max() > FLOOR_MAX * scale:
        return Verdict(name, float(err.max() / scale), float(env.max() / scale), np.nan, -1,
                       False, f"round-off floor {env.max() / scale:.3g} of the scale: above "
                       f"{FLOOR_MAX:g}, so the case is too long or too chaotic to compare")
    least = ULPS * np.spacing(scale) if scale > 0 else ULPS * np.finfo(float).tiny
    allowed = factor * np.maximum(env, least)
    ratio = np.where(err > least, err / np.maximum(env, least), 0.0)
    k = int(np.argmax(ratio)) if ratio.max() > 0 else len(ratio) - 1   # none: the largest floor
    norm = scale if scale > 0 else 1.0
    return Verdict(name, float(err.max() / norm), float(env[k] / norm), float(ratio[k]),
                   k if timed else -1, bool(np.all((err <= allowed) | (err <= least))),
                   allowed=factor)


def judge_all(ref, got, perturbed_runs, names, timed=True, scale=None, factor=FACTOR):
    """[judge(...)] for each name of datasets (or dicts of arrays) ``ref`` and ``got`` with the
    floor of ``ref`` from ``perturbed_runs``; ``scale``: one scale for every name, or None
    for each its own."""
    out = []
    for name in names:
        env = floor_envelope(ref[name], [p[name] for p in perturbed_runs], timed)
        out.append(judge(name, ref[name], got[name], env, timed, scale, factor))
    return out


def assert_within_floor(verdicts, what="run"):
    bad = [v for v in verdicts if not v.passed]
    assert not bad, (f"{what} differs from its reference beyond round-off:\n  "
                     + "\n  ".join(str(v) for v in bad))


def events(ds):
    """The crack-growth and break events of a run as a Counter of (step, bond, mode, broke),
    the bond named by its discs' initial positions, so that two numberings of one packing
    compare; step = time / dt rounded (dt itself may differ by an ulp between numberings)."""
    dt = float(ds.attrs["dt"])
    x0, y0 = ds["x0"].values, ds["y0"].values
    disc = lambda k: (float(x0[k]), float(y0[k]))
    bond = [frozenset((disc(i), disc(j))) for i, j in zip(ds["bond_i"].values, ds["bond_j"].values)]
    step = np.rint(ds["event_time"].values / dt).astype(np.int64)
    return collections.Counter(zip(step.tolist(), [bond[b] for b in ds["event_bond"].values],
                                   ds["event_mode"].values.tolist(),
                                   ds["event_broke"].values.tolist()))


def event_difference(a, b):
    """'' if the runs have the same events (``events``), else a description of the first."""
    ea, eb = events(a), events(b)
    if ea == eb:
        return ""
    only_a, only_b = ea - eb, eb - ea
    first = min(k[0] for k in list(only_a) + list(only_b))
    return (f"{sum(only_a.values())} events of {sum(ea.values())} not in the other run and "
            f"{sum(only_b.values())} extra, the first at step {first}")
