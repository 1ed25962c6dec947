"""A/B timing of the DEM engine: the working tree against a committed revision, paired in time.

    python -m benchmarks.ab HEAD~1                   # 10^5 hex discs, 1 and 2 threads
    python -m benchmarks.ab c5e8b2e --size 1e4 --rounds 40 --json results/ab.json
    python -m benchmarks.ab HEAD --aa                # two copies of one revision: the resolution

On a shared virtual machine the speed of a core drifts by 10-30 % within minutes, so two
timings taken in separate processes minutes apart cannot show a 2 % change. Here both
engines are built on the same case (``benchmarks.dem``'s hex lattice, contacts on) in one
process and timed round by round, in alternating order: both on 1 thread, then both on
``--threads``, then the pure-compute ceiling on 1 and on ``--threads`` threads. Figures are
medians and quartiles of the per-round ratios a / b (a: the working tree, b: the revision),
which cancel most of the drift, and each engine's speed-up and efficiency against the ceiling.

Two copies of the same source differ by 3-5 % at 10^4 discs (less at 10^5): the engine whose
compiled kernels are loaded first runs faster, whichever it is (code placement). So the
comparison runs twice, in two processes, once with each engine loaded first, and reports the
geometric mean of the two a / b medians, in which that bias cancels. ``--aa`` compares the
revision with a second copy of itself: what the comparison can resolve on the day.

Both sides are copies treated alike, each its own package with its own numba cache in a
cache directory: the revision's ``dem/`` exported with ``git archive`` (``dem_<sha>_b``), the
working tree's (uncommitted edits included) under a hash of its sources. Their modules import
one another relatively, so each copy runs as its own package; ``common/`` is the working
tree's for both. Both engines run the same steps from the same state, so the report ends
with whether their trajectories (and their raw peak arrays) are bit-identical: a check of a
refactor meant to change no number.
"""
from __future__ import annotations

import argparse
import hashlib
import importlib
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

from benchmarks._cli import check_threads_and_output, spread, write_json

ROOT = Path(__file__).resolve().parents[1]
CACHE = Path(tempfile.gettempdir()) / "bondwave-ab"
_SELF_IMPORT = re.compile(r"^\s*(from\s+dem[\s.]|import\s+dem\b)", re.M)


def resolve(rev: str, root: Path = ROOT) -> str:
    """The full commit hash of ``rev``; ValueError naming it if git does not know it."""
    out = subprocess.run(["git", "-C", str(root), "rev-parse", "--verify", "--quiet",
                          f"{rev}^{{commit}}"], capture_output=True, text=True)
    if out.returncode != 0:
        raise ValueError(f"revision {rev!r}: not a commit of the repository at {root} "
                         "(give a hash, a branch or a name such as HEAD~1)")
    return out.stdout.strip()


def _install(files: dict, key: str, name: str, cache: Path) -> str:
    """Write ``files`` (relative path under dem/ -> bytes) as the package ``name`` in
    cache/key, unless there; put it on sys.path; return ``name``.

    The copy is written under a temporary name and renamed when complete, so an interrupted
    export never leaves a package that looks whole. Raises ValueError if a module imports
    ``dem`` by absolute name (the copy would then run the working tree's code)."""
    final = cache / key / name
    if not final.is_dir():
        for rel, text in files.items():
            if rel.endswith(".py") and _SELF_IMPORT.search(text.decode()):
                raise ValueError(f"dem/{rel} imports dem by absolute name, so its copy cannot "
                                 "run beside another")
        (cache / key).mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(dir=cache / key, prefix=".partial-"))
        for rel, text in files.items():
            (tmp / rel).parent.mkdir(parents=True, exist_ok=True)
            (tmp / rel).write_bytes(text)
        try:
            os.replace(tmp, final)
        except OSError:                 # another run installed the same copy meanwhile
            if not final.is_dir():
                raise
            shutil.rmtree(tmp)
    if str(final.parent) not in sys.path:
        sys.path.insert(0, str(final.parent))
    return name


def export(rev: str, root: Path = ROOT, cache: Path = CACHE, copy: str = "a") -> str:
    """Export ``rev``'s dem/ as the package ``dem_<sha12>_<copy>``; its module name.

    Two copies of one revision (``copy`` "a" and "b") are two packages of the same source:
    the A/A check of what the comparison can resolve. Raises ValueError naming ``rev`` if
    it is not a commit, has no dem/, or its modules import dem by absolute name."""
    sha = resolve(rev, root)
    out = subprocess.run(["git", "-C", str(root), "archive", "--format=tar", sha, "dem"],
                         capture_output=True)
    if out.returncode != 0:
        raise ValueError(f"revision {rev!r} ({sha[:12]}): no dem/ to export "
                         f"({out.stderr.decode().strip()})")
    files = {}
    with tarfile.open(fileobj=BytesIO(out.stdout)) as tar:
        for m in tar.getmembers():
            if m.isfile():
                files[m.name[len("dem/"):]] = tar.extractfile(m).read()
    try:
        return _install(files, sha, f"dem_{sha[:12]}_{copy}", cache)
    except ValueError as e:
        raise ValueError(f"revision {rev!r} ({sha[:12]}): {e}") from None


def snapshot(root: Path = ROOT, cache: Path = CACHE) -> str:
    """The working tree's dem/ (uncommitted edits included) as a package named by a hash of
    its sources, so that both sides of a comparison are copies treated alike."""
    files = {str(p.relative_to(root / "dem")): p.read_bytes()
             for p in sorted((root / "dem").rglob("*"))
             if p.is_file() and "__pycache__" not in p.parts and p.suffix in (".py", ".json",
                                                                              ".yaml", ".md")}
    blob = b"\0".join(k.encode() + b"\0" + v for k, v in files.items())
    digest = hashlib.sha1(blob).hexdigest()
    return _install(files, "tree-" + digest, f"dem_tree_{digest[:12]}", cache)


def _engine(package: str, asm, cfg):
    """(simulate module, model, state, recorder) of ``package`` (dem or an exported copy)."""
    import numpy as np
    simulate = importlib.import_module(package + ".simulate")
    integrate = importlib.import_module(package + ".integrate")
    model_mod = importlib.import_module(package + ".model")
    mdl, state = simulate.build(cfg, asm)
    nd = mdl.radius.size
    rec = model_mod.recorder([], [], np.zeros((0, nd), bool), nd, integrate.N_ENERGY)
    return simulate, mdl, state, rec


# --state thermal: every disc's velocity and spin drawn once (seed THERMAL_SEED) with these
# spreads, so every bond is loaded from the first step and stays loaded; the default
# state ("pulse") is the suite's, where a bond is exactly at rest until the explicit
# scheme's one-neighbour-per-step precursor reaches it (at 10^5 discs, 85 % of the discs
# have moved after 300 steps, all after 800)
THERMAL_SEED, THERMAL_V, THERMAL_W = 7, 0.05, 50.0      # -, m/s, rad/s


def thermalise(state, seed: int = THERMAL_SEED):
    """Add the --state thermal velocities to ``state`` in place (the same numbers for every
    engine built on one assembly)."""
    import numpy as np
    rng = np.random.default_rng(seed)
    P = state.particles
    P.vel[:] += rng.normal(0.0, THERMAL_V, P.vel.shape)
    P.omega[:] += rng.normal(0.0, THERMAL_W, P.omega.shape)


def compare(pkg_a: str, pkg_b: str, n: int, threads: int, rounds: int, steps: int,
            first: str = "a", pulse: float = 1.0, state: str = "pulse") -> dict:
    """Interleaved rounds of the engines of packages ``pkg_a`` and ``pkg_b`` (module docstring),
    the kernels of engine ``first`` ("a" or "b") loaded first, from ``state`` ("pulse" or
    "thermal", see THERMAL_SEED)."""
    import numba
    import numpy as np
    sys.path.insert(0, str(ROOT))
    from benchmarks.dem import _assembly, _cfg, _ceiling_kernel
    asm = _assembly("hex", n)
    cfg = _cfg(asm, threads, pulse=pulse)
    second = "b" if first == "a" else "a"
    pkgs = {"a": pkg_a, "b": pkg_b}
    built = {label: _engine(pkgs[label], asm, cfg) for label in (first, second)}
    engines = {"a": built["a"], "b": built["b"]}
    if state == "thermal":
        for label in engines:
            thermalise(engines[label][2])
    ceiling = _ceiling_kernel()
    work = np.zeros(threads)

    def run(label, k):
        simulate, mdl, state, rec = engines[label]
        numba.set_num_threads(k)
        t0 = time.perf_counter()
        simulate._steps(mdl, state, steps, rec, k > 1)
        return (time.perf_counter() - t0) / steps

    # the engine whose kernels load first runs 3-5 % faster at 10^4 discs (an A/A shows it;
    # code placement): main() runs both orders in two processes and combines them
    for label in (first, second):
        for k in (1, threads):
            run(label, k)
    probe = 200_000                             # the ceiling: about a quarter of a round
    numba.set_num_threads(1)
    t0 = time.perf_counter()
    ceiling(probe, work)
    t_probe = time.perf_counter() - t0
    t_round = min(run(label, 1) for label in engines) * steps    # both: the same steps each
    per = max(probe, int(probe * 0.25 * t_round / t_probe))
    t = {(label, k): [] for label in engines for k in (1, threads)}
    c = {1: [], threads: []}
    for r in range(rounds):
        for k in (1, threads):
            for label in (("a", "b") if r % 2 == 0 else ("b", "a")):
                t[(label, k)].append(run(label, k))
        for k in (1, threads):
            numba.set_num_threads(k)
            t0 = time.perf_counter()
            ceiling(per, work)
            c[k].append(time.perf_counter() - t0)
    t = {key: np.array(v) for key, v in t.items()}
    ceil = np.array(c[1]) / np.array(c[threads])

    nd = int(asm.pos.shape[0])
    out = {"a": pkg_a, "b": pkg_b, "loaded_first": first, "n_discs": nd, "threads": threads,
           "rounds": rounds, "steps": steps, "pulse_m_s": pulse, "state": state,
           "ceiling_speedup": spread(ceil),
           "load_average": os.getloadavg()}
    for k in (1, threads):
        out[f"a_over_b_speed_{k}"] = spread(t[("b", k)] / t[("a", k)])
    for label in engines:
        for k in (1, threads):
            out[f"{label}_particle_steps_per_s_{k}"] = spread(nd / t[(label, k)])
        s = t[(label, 1)] / t[(label, threads)]
        out[f"{label}_speedup"] = spread(s)
        out[f"{label}_efficiency_vs_ceiling"] = spread(s / ceil)
    (_, _, sa, _), (_, _, sb, _) = engines["a"], engines["b"]
    assert sa.step == sb.step, (sa.step, sb.step)
    out["same_trajectory"] = bool(all(np.array_equal(getattr(sa.particles, f),
                                                     getattr(sb.particles, f))
                                      for f in ("pos", "vel", "theta", "omega")))
    # the raw peak arrays: equal only where both engines track the same measure (the ratio
    # until the division-free kernels.griffith_measure replaced it)
    out["same_peaks"] = bool(np.array_equal(sa.bonds.peak, sb.bonds.peak))
    return out


def report(runs: list, name_a: str, name_b: str) -> str:
    """The two processes' figures (one per load order) and their combined a / b speed."""
    f = lambda s, scale=1.0: (f"{s['median'] * scale:.3f} "
                              f"[{s['quartiles'][0] * scale:.3f}, {s['quartiles'][1] * scale:.3f}]")
    r0 = runs[0]
    k = r0["threads"]
    lines = [f"{name_a} (a) against {name_b} (b): {r0['n_discs']} hex discs, contacts on, "
             f"{r0.get('pulse_m_s', 1.0):g} m/s pulse"
             f"{', thermal velocities' if r0.get('state') == 'thermal' else ''}, "
             f"{r0['rounds']} rounds of {r0['steps']} steps per process; median [quartiles]"]
    for res in runs:
        lines.append(f" process with {res['loaded_first']}'s kernels loaded first:")
        for t in (1, k):
            lines.append(f"  {t} thread{'s' if t > 1 else ''}: a "
                         f"{f(res[f'a_particle_steps_per_s_{t}'], 1e-6)}, b "
                         f"{f(res[f'b_particle_steps_per_s_{t}'], 1e-6)} 1e6 particle-steps/s; "
                         f"a / b speed {f(res[f'a_over_b_speed_{t}'])}")
        lines.append(f"  speed-up {k} / 1 threads: a {f(res['a_speedup'])}, b "
                     f"{f(res['b_speedup'])}, ceiling {f(res['ceiling_speedup'])}; efficiency "
                     f"against the ceiling: a {f(res['a_efficiency_vs_ceiling'])}, "
                     f"b {f(res['b_efficiency_vs_ceiling'])}")
    for t in (1, k):
        g = combined(runs, t)
        lines.append(f" a / b speed on {t} thread{'s' if t > 1 else ''}, both load orders: "
                     f"{g:.3f} (geometric mean of the two medians)")
    same = all(res["same_trajectory"] for res in runs)
    peaks = all(res["same_peaks"] for res in runs)
    lines.append(f" bit-identical trajectories: {'yes' if same else 'no'}; "
                 f"bit-identical peak arrays: {'yes' if peaks else 'no'}")
    return "\n".join(lines)


def combined(runs: list, threads: int) -> float:
    """a / b speed with the load-order bias cancelled: the geometric mean of the processes'
    medians (one process per order)."""
    import math
    meds = [res[f"a_over_b_speed_{threads}"]["median"] for res in runs]
    return math.exp(sum(math.log(m) for m in meds) / len(meds))


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.ab", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("revision", nargs="?", help="the commit to compare the working tree against")
    p.add_argument("--aa", action="store_true",
                   help="compare the revision with a second copy of itself instead: the "
                        "resolution of the comparison (ideal: a / b speed 1)")
    p.add_argument("--size", default="1e5", help="hex discs (default %(default)s)")
    p.add_argument("--threads", type=int, default=2, help="threads of the parallel rounds "
                   "(default %(default)s; 1 thread is always timed too)")
    p.add_argument("--rounds", type=int, default=30, help="default %(default)s")
    p.add_argument("--steps", type=int, default=20, help="steps per timing (default %(default)s)")
    p.add_argument("--pulse", type=float, default=1.0,
                   help="drive velocity, m/s (default %(default)s, the suite's; Trent's 10 m/s "
                        "strains the lattice by ~1e-2, where bonds turn by up to a few degrees)")
    p.add_argument("--state", choices=("pulse", "thermal"), default="pulse",
                   help="pulse (default): the suite's run from rest, where bonds ahead of the "
                        "numerical precursor are exactly at rest; thermal: random velocities "
                        "on every disc, every bond loaded (a wave run's bonds behind its front)")
    p.add_argument("--json", type=Path, help="also write the figures here (must not exist)")
    p.add_argument("--child", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.child:                     # one process of main(): JSON on stdout
        job = json.loads(args.child)
        sys.path[:0] = job.pop("paths")
        print(json.dumps(compare(**job)))
        return 0
    try:
        n = int(float(args.size))
    except ValueError:
        p.error(f"--size {args.size!r}: not a number of discs (e.g. 1e5)")
    if n < 100:
        p.error(f"--size {args.size}: at least 100 discs")
    if args.rounds < 2 or args.steps < 1:
        p.error(f"--rounds {args.rounds} --steps {args.steps}: need rounds >= 2 and steps >= 1")
    if not (args.pulse > 0 and args.pulse < 1e3):
        p.error(f"--pulse {args.pulse}: a drive velocity in m/s, in (0, 1000)")
    check_threads_and_output(p, args.threads, args.json)
    if not args.revision:
        p.error("give the revision to compare against (e.g. HEAD)")
    try:
        sha = resolve(args.revision)
        pkg_b = export(sha, copy="b")
        pkg_a = export(sha, copy="a") if args.aa else snapshot()
    except ValueError as e:
        p.error(str(e))
    name_a = f"{sha[:12]} (second copy)" if args.aa else "the working tree"
    runs = []
    for first in ("a", "b"):           # one process per load order (see compare)
        job = dict(paths=sys.path[:2], pkg_a=pkg_a, pkg_b=pkg_b, n=n, threads=args.threads,
                   rounds=args.rounds, steps=args.steps, first=first, pulse=args.pulse,
                   state=args.state)
        out = subprocess.run([sys.executable, "-m", "benchmarks.ab", "--child", json.dumps(job)],
                             cwd=ROOT, capture_output=True, text=True)
        if out.returncode != 0:
            sys.stderr.write(out.stderr)
            return out.returncode
        runs.append(json.loads(out.stdout.strip().splitlines()[-1]))
    res = {"revision": sha, "mode": "aa" if args.aa else "tree_vs_revision", "processes": runs,
           **{f"a_over_b_speed_{t}_combined": combined(runs, t) for t in (1, args.threads)}}
    print(report(runs, name_a, sha[:12]))
    if args.json is not None:
        write_json(res, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
