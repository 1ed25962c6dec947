"""DEM engine benchmark suite: fixed steps on hex-lattice and random-generator packings.

    python -m benchmarks.dem                       # 272, 1e4, 1e5 hex and random; JSON + BENCHMARKS.md
    python -m benchmarks.dem --sizes 1e6 --steps 1000 --packing hex
    python -m benchmarks.dem --threads 2 --no-markdown
    python -m benchmarks.dem --full-run 1e6:1000      # one complete streamed run: build, steps, file
    python -m benchmarks.dem --full-run 1e6:1000 --warm-kernels   # its peak above imports + kernels
    python -m benchmarks.dem --stream-memory          # peak memory vs history samples, streamed or not
    python -m benchmarks.dem --scaling 1e5 --threads 2   # 1 vs 2 threads, interleaved, each
                                                         # paired with a pure-compute ceiling
    python -m benchmarks.dem --bond-loop 1e4,1e5,2e5 --threads 2   # the bond loop alone, so
    python -m benchmarks.dem --bond-loop 1e5 --threads 2 --after 1000   # ... after 1000 pulse
                                                         # steps (loaded bonds), not at rest

Each case runs in its own process (clean peak memory): build (assembly, bond table,
critical step), one short run that compiles the kernels or loads them from the cache
(timed: "first call"), then ``--steps`` steps timed after compilation. Figures: particle-
and bond-steps per second, s/step, peak RSS, bytes per disc above the imports, threads,
CPU, date, load average (the machine is shared: figures under load are marked so).
A stream-triad bandwidth test gives each figure's distance from the memory-bandwidth
limit, from an estimate of the bytes each bond-step and particle-step moves.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

from benchmarks._cli import check_json, new_json_path, timed, write_json

ROOT = Path(__file__).resolve().parents[1]
# bytes moved per bond-step and per particle-step (reads + writes of the arrays each kernel
# streams: bond table row 80 B (10 columns), pairs and state 17, peak ratio 8 (the loads go
# straight to the discs: no per-bond loads or gather); particle state r/w 96, masses/driven
# 24, summed loads 48; contacts: the rebuild check reads positions and reference positions,
# 32, and a pass that is not skipped ~3 candidates per disc x 90)
BYTES_PER_BOND = 80 + 17 + 8
BYTES_PER_DISC = 96 + 24 + 48
BYTES_PER_DISC_CONTACT_CHECK = 32
BYTES_PER_DISC_CONTACTS = 3 * 90


def _rss_mib():
    """Peak resident memory of this process so far, MiB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _rss_now_mib():
    """Current resident memory, MiB (Linux /proc; peak elsewhere)."""
    try:
        for line in open("/proc/self/status"):
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return _rss_mib()


def _cpu():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def stream_triad(n=40_000_000, repeats=5):
    """Sustained memory bandwidth (GB/s) of a = b + s c, 24 bytes per element."""
    import numpy as np
    b = np.ones(n)
    c = np.ones(n)
    a = np.empty(n)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        np.multiply(c, 3.0, out=a)
        np.add(a, b, out=a)
        best = min(best, time.perf_counter() - t0)
    # multiply: read c, write a; add: read a, b, write a -> 40 bytes per element
    return 40 * n / best / 1e9


def _assembly(packing, n, seed=0):
    """"hex": a near-square lattice; "random" / "random-bands": one deposit of the random
    generator, numbered as it landed / in rows (random_assembly's ``order``)."""
    import math
    from dem import assembly as A
    if packing == "hex":
        nx = int(round(math.sqrt(n)))
        ny = int(round(n / nx))
        return A.hex_lattice(nx, ny, 1e-3, 1e-4)
    # the paper's sample scaled in both directions (270 discs in 32 mm x 47 mm), as one deposit:
    # the height fit would redraw whole deposits until the top lands within R/2 of the length
    # (at 1e6 discs some 45 of them, 195 s), a cost of preparing a sample, not of the generator
    length = 32e-3 * math.sqrt(n / 270)
    return A.random_assembly(n=n, radius=1e-3, length=None, seed=seed,
                             width=A.default_width(n, 1e-3, length),
                             order="bands" if packing == "random-bands" else "deposition")


def _cutoff(packing):
    """The bond gap cutoff of the suite's packings, m: the lattice's gap 1e-4 is bonded at 1.5e-4;
    a random packing at R/4, as the paper's Fig. 2."""
    return 1.5e-4 if packing == "hex" else 2.5e-4


def _cfg(asm, threads, contacts=True, cutoff=1.5e-4, pulse=1.0, **output):
    """The suite's run config: undamped, the bottom layer pulled down at ``pulse`` m/s (1) for
    10 us."""
    return {"threads": threads, "bonds": {"cutoff_gap": cutoff}, "contacts": {"enabled": contacts},
            "damping": {"type": "none"},
            "drive": [{"name": "bottom", "select": {"y_below": float(asm.pos[:, 1].min()) + 1e-4},
                       "components": ["vx", "vy", "omega"],
                       "history": {"shape": "square", "velocity": [0.0, -pulse], "duration": 1e-5}}],
            "time": {"t_end": 1.0}, "output": {"progress": False, **output}}


def run_case(packing, n, steps, contacts, threads):
    """One case in this process; returns a dict of figures."""
    import numpy as np
    base_rss = _rss_mib()
    from dem import integrate, model as M, simulate
    t0 = time.perf_counter()
    asm = _assembly(packing, n)
    t_asm = time.perf_counter() - t0
    cfg = _cfg(asm, threads, contacts, _cutoff(packing))
    import_rss = _rss_now_mib()
    t0 = time.perf_counter()
    mdl, state = simulate.build(cfg, asm)
    t_build = time.perf_counter() - t0
    nd = mdl.radius.size
    rec = M.recorder([], [], np.zeros((0, nd), bool), nd, integrate.N_ENERGY)
    parallel = simulate._threads(mdl, state)
    compiled_before = bool(integrate.run_steps.signatures)
    t0 = time.perf_counter()
    simulate._steps(mdl, state, 2, rec, parallel)
    t_first = time.perf_counter() - t0
    skipped0 = int(state.contacts.flags[3])
    t0 = time.perf_counter()
    simulate._steps(mdl, state, steps, rec, parallel)
    wall = time.perf_counter() - t0
    skipped = int(state.contacts.flags[3]) - skipped0     # contact passes skipped (none touch)
    import numba
    nb = mdl.bonds.n
    peak = _rss_mib()
    now = _rss_now_mib()
    per_step = wall / steps
    contact_bytes = (BYTES_PER_DISC_CONTACT_CHECK + BYTES_PER_DISC_CONTACTS * (1 - skipped / steps)
                     if contacts else 0.0)
    moved = BYTES_PER_BOND * nb + (BYTES_PER_DISC + contact_bytes) * nd
    return {"packing": packing, "n_discs": nd, "n_bonds": nb, "contacts": contacts, "steps": steps,
            "threads": numba.get_num_threads(), "parallel_kernels": parallel,
            "particle_steps_per_s": nd / per_step, "bond_steps_per_s": nb / per_step,
            "s_per_step": per_step, "assembly_s": t_asm, "build_s": t_build,
            "dt_method": mdl.dt_method, "first_call_s": t_first,
            "first_call_compiled": not compiled_before, "peak_rss_mib": peak,
            "bytes_per_disc": (peak - base_rss) * 2 ** 20 / nd,
            "bytes_per_disc_above_imports": (now - import_rss) * 2 ** 20 / nd,
            "rss_after_run_mib": now,
            "bytes_moved_per_step": moved, "achieved_gb_s": moved / per_step / 1e9,
            "load_average": os.getloadavg(), "contact_rebuilds": int(state.contacts.flags[1]),
            "contact_passes_skipped": skipped}


def paper_case(repeats=3):
    """The paper's Fig. 8 run (270 discs, 600 us, output every step): best wall time of ``run``."""
    from dem.simulate import build, run
    try:
        from common.config import load
    except ImportError:                      # pragma: no cover - before the common/ package
        from dem.config import load
    cfg = load(ROOT / "config" / "paper" / "fig08.yaml")
    cfg["output"]["progress"] = False
    cfg["threads"] = 1
    run(*build(cfg))                         # compile or load the cache
    best = float("inf")
    for _ in range(repeats):
        model, state = build(cfg)
        t0 = time.perf_counter()
        ds = run(model, state)
        best = min(best, time.perf_counter() - t0)
    return {"n_discs": int(model.radius.size), "n_bonds": int(model.bonds.n), "steps": int(state.step),
            "history_samples": int(ds.time.size), "wall_s": best, "load_average": os.getloadavg()}


def full_run(n, steps, threads=1, warm=False):
    """One complete run of an n-disc hex lattice (contacts on) for ``steps`` steps through
    ``dem.stream.run_to_file`` (streamed: history every 10 steps, 3 snapshots), into a
    temporary folder; wall times of the build, the run with its writing, and peak memory
    above the imports (``warm``: above the imports and the compiled kernels, loaded first
    by the same run on 400 discs)."""
    import tempfile
    start_rss = _rss_mib()
    from dem import simulate, stream
    if warm:
        full_run(400, 5, threads)
    import_rss = _rss_mib()      # the peak counted from here: the imports are not the run's
    from dem import memory
    if n >= memory.LARGE_RUN_DISCS:  # as simulate.build does before making a config's assembly
        memory.large_arrays_to_os()
    t0 = time.perf_counter()
    asm = _assembly("hex", n)
    cfg = _cfg(asm, threads, stream=True)
    model, state = simulate.build(cfg, asm)
    del asm                  # as in `python -m dem run`, where the build drops the assembly
    t_build = time.perf_counter() - t0
    # the schedule from the step found by the build: t_end = (steps - 1.5) dt -> `steps` steps
    dt = model.dt
    t_end = (steps - 1.5) * dt
    model.cfg["time"]["t_end"] = t_end
    model.cfg["output"].update(interval=10 * dt, snapshots=[0.0, 0.5 * t_end, t_end])
    with tempfile.TemporaryDirectory(dir=ROOT / "results" if (ROOT / "results").is_dir() else None) as d:
        out = Path(d) / "run.nc"
        t0 = time.perf_counter()
        attrs = stream.run_to_file(model, state, out)
        t_run = time.perf_counter() - t0
        size = out.stat().st_size
    peak = _rss_mib()
    import numba
    nd = model.radius.size
    return {"n_discs": int(nd), "n_bonds": int(model.bonds.n), "steps": int(attrs["n_steps"]),
            "threads": numba.get_num_threads(), "build_s": t_build, "run_and_write_s": t_run,
            "s_per_step": t_run / int(attrs["n_steps"]), "file_mb": size / 1e6,
            "peak_rss_mib": peak, "import_rss_mib": import_rss, "kernels_loaded_first": warm,
            "bytes_per_disc_peak": (peak - import_rss) * 2 ** 20 / nd,
            "bytes_per_disc_peak_with_imports": (peak - start_rss) * 2 ** 20 / nd,
            "steady_arrays_bytes_per_disc": array_bytes(model, state),
            "load_average": os.getloadavg()}


def array_bytes(model, state):
    """Bytes per disc of the arrays a model and its state hold after a run, by group (each
    array counted once, at its allocated size; the recorder's buffers are not included)."""
    import numpy as np
    nd = model.radius.size
    seen, groups = set(), {}

    def add(group, a):
        if isinstance(a, np.ndarray) and a.size:
            base = a if a.base is None else a.base
            if id(base) not in seen:
                seen.add(id(base))
                groups[group] = groups.get(group, 0.0) + base.nbytes / nd

    b = model.bonds
    add("bond table", b.bp)
    for a in (b.i, b.j, b.active):
        add("bond i, j, active", a)
    for f in state.bonds._fields:
        add("bond table" if f == "bp" else "parallel bond chunks" if f.startswith("part")
            else "peak ratio" if f == "peak" else "bond i, j, active", getattr(state.bonds, f))
    for f in ("radius", "mass", "inertia", "driven", "members", "pos0"):
        add("particles and model", getattr(model, f))
    for f in state.particles._fields:
        add("particles and model", getattr(state.particles, f))
    for f in state.contacts._fields:
        add("contacts", getattr(state.contacts, f))
    for f in state.work._fields:
        add("per-bond loads" if f in ("f_el", "m_el", "f_db", "m_db", "q") else "work",
            getattr(state.work, f))
    for f in state.acc._fields:
        add("work", getattr(state.acc, f))
    groups["total"] = sum(groups.values())
    return {k: round(v, 1) for k, v in groups.items()}


def _ceiling_kernel():
    """The pure-compute loop of ``scaling_case`` (compiled on demand: the parent process of the
    suite does not import numba)."""
    from numba import njit, prange

    @njit(parallel=True, cache=True)
    def ceiling(n, out):
        """A loop with no memory traffic and no sharing: what the machine's threads can give."""
        for c in prange(out.size):
            s = 0.0
            for k in range(n):
                s += math.sin(k * 1e-3 + c)
            out[c] = s
    return ceiling


def _paired_rounds(run, rounds, threads, share, reset=lambda par: None):
    """``rounds`` rounds of: run(False) on 1 thread, the ceiling on 1, run(True) on ``threads``,
    the ceiling on ``threads``. The ceiling is sized to ``share`` of a 1-thread run, so each of
    its timings sits next to the engine's. ``reset(par)`` runs before every engine timing, untimed.
    Returns the four (rounds,) arrays of seconds and the ceiling's iterations."""
    import numpy as np
    ceiling = _ceiling_kernel()
    work = np.zeros(threads)
    ceiling(10, work)
    probe = 200_000
    t_probe = min(timed(1, lambda: ceiling(probe, work)) for _ in range(3))
    reset(False)
    per = max(probe // 4, int(probe * share * timed(1, lambda: run(False)) / t_probe))
    t = np.zeros((4, rounds))
    for r in range(rounds):
        reset(False)
        t[0, r] = timed(1, lambda: run(False))
        t[1, r] = timed(1, lambda: ceiling(per, work))
        reset(True)
        t[2, r] = timed(threads, lambda: run(True))
        t[3, r] = timed(threads, lambda: ceiling(per, work))
    return t[0], t[2], t[1], t[3], per


def scaling_case(n, steps, rounds, threads, packing="hex"):
    """1 thread against ``threads`` on one n-disc model (contacts on; ``packing`` as in
    ``_assembly``), interleaved in one process, round by round, each engine timing paired with
    a pure-compute ceiling.

    The state runs on from rest through every timing (at 10^5 hex discs the lattice is fully
    loaded after about 600 steps).

    A shared virtual machine's second core comes and goes: a speed-up taken from two runs
    minutes apart mixes that in. Here each round times ``steps`` steps on 1 thread (serial
    kernels), the ceiling loop on 1 thread, the same steps on ``threads`` (parallel kernels),
    and the ceiling on ``threads``. The ceiling does the same work per thread with no memory
    traffic and no sharing, so its ratio (ideal: ``threads``) is what the machine's cores give
    in those seconds; it is sized to about a quarter of a 1-thread engine round, so each of
    its timings sits next to the engine's. Adjacent timings are correlated (0.3-0.9 on this
    VM), so the per-round efficiency, speed-up / ceiling, cancels much of the machine's
    drift. Figures: medians of the per-round ratios; the efficiency's quartiles; and
    ``threads`` x efficiency, the speed-up the engine would give where the cores give their
    ideal (an inference, not a measurement). (Best-of-rounds ratios were tried and dropped:
    the ceiling's read 1.34-1.96 between sessions, no steadier than its medians.)"""
    import numba
    import numpy as np
    from dem import integrate, model as M, simulate
    mdl, state, moving, _ = _pulsed_model(n, threads, 0, packing)
    nd = mdl.radius.size
    rec = M.recorder([], [], np.zeros((0, nd), bool), nd, integrate.N_ENERGY)
    for par in (False, True):                   # load the kernels of both variants
        numba.set_num_threads(threads if par else 1)
        simulate._steps(mdl, state, 2, rec, par)
    one, many, c_one, c_many, per = _paired_rounds(
        lambda par: simulate._steps(mdl, state, steps, rec, par), rounds, threads, 0.25)
    one, many = one / steps, many / steps
    speedup, ceil = one / many, c_one / c_many
    eff = speedup / ceil
    return {"packing": packing, "n_discs": int(nd), "n_bonds": int(mdl.bonds.n), "threads": threads,
            "steps": steps, "rounds": rounds,
            "moving_disc_fraction": moving,
            "ceiling_iterations": per, "s_per_step_1": one.tolist(),
            "s_per_step_n": many.tolist(), "speedup_per_round": speedup.tolist(),
            "ceiling_per_round": ceil.tolist(), "ceiling_s_1": c_one.tolist(),
            "ceiling_s_n": c_many.tolist(),
            "speedup_median": float(np.median(speedup)), "ceiling_median": float(np.median(ceil)),
            "efficiency_vs_ceiling_median": float(np.median(eff)),
            "efficiency_vs_ceiling_quartiles": [float(x) for x in np.percentile(eff, [25, 75])],
            "implied_speedup_at_ideal_ceiling": float(threads * np.median(eff)),
            # the machine's pace: on one thread the ceiling runs ``threads`` x ``per`` iterations
            "ceiling_ns_per_iteration_1_median": float(np.median(c_one) / (threads * per) * 1e9),
            "corr_engine_ceiling_1": float(np.corrcoef(one, c_one)[0, 1]),
            "corr_engine_ceiling_n": float(np.corrcoef(many, c_many)[0, 1]),
            "particle_steps_per_s_1_median": float(nd / np.median(one)),
            "particle_steps_per_s_n_median": float(nd / np.median(many)),
            "load_average": os.getloadavg()}


def stream_memory_case(samples, streamed):
    """Peak memory of a 272-disc run writing ``samples`` history samples (one per step)."""
    import tempfile
    from dem import simulate, stream
    from dem import assembly as A
    cfg = {"threads": 1, "bonds": {"cutoff_gap": 1.5e-4}, "contacts": {"enabled": True},
           "drive": [{"select": {"lowest": 16}, "components": ["vx", "vy", "omega"],
                      "history": {"shape": "square", "velocity": [0.0, -1.0], "duration": 1e-5}}],
           "time": {"t_end": 1.0}, "output": {"progress": False}}
    lattice = lambda: A.hex_lattice(16, 17, 1e-3, 1e-4)

    def model_of(k):
        model, state = simulate.build(cfg, lattice())
        model.cfg["time"]["t_end"] = (k - 1.5) * model.dt      # k - 1 steps: k samples
        model.cfg["output"]["interval"] = model.dt
        return model, state

    with tempfile.TemporaryDirectory() as d:
        # a short run first: compilation (or the cache) and the writer's imports
        stream.run_to_file(*model_of(100), Path(d) / "s.nc", stream=bool(streamed), buffer=1 << 20)
        before = _rss_mib()
        attrs = stream.run_to_file(*model_of(samples), Path(d) / "t.nc", stream=bool(streamed),
                                   buffer=1 << 20)          # 1 MiB of history between writes
        size = (Path(d) / "t.nc").stat().st_size
    return {"samples": samples, "streamed": bool(streamed), "steps": int(attrs["n_steps"]),
            "peak_rss_mib": _rss_mib(), "peak_before_second_run_mib": before, "file_mb": size / 1e6,
            "load_average": os.getloadavg()}


def _bond_loop(mdl, state, parallel):
    """One call of the step's bond loop as ``dem.integrate.run_steps`` makes it on a step that
    records nothing (the serial kernel on one chunk, or the parallel one on the threads' chunks),
    through the loop's wrapper ``kernels.bond_pass``."""
    from dem import kernels as K
    B, mat = state.bonds, mdl.material
    mode = K.LOADS_SCATTER | (K.LOADS_TRACK if B.i.size > 0 and not mat.grow and mat.track else 0)
    K.bond_pass(state.particles, B, mat, mdl.damping.beta_k, mdl.width, state.work, mode, parallel)


def _pulsed_model(n, threads, after, packing="hex"):
    """An n-disc model of the suite's case (``packing`` as in ``_assembly``) after ``after``
    serial steps of its pulse from rest, ready for the parallel kernels on ``threads``:
    (model, state, moving-disc fraction, assembly)."""
    import numba
    import numpy as np
    from dem import integrate, model as M, simulate
    asm = _assembly(packing, n)
    mdl, state = simulate.build(_cfg(asm, threads, cutoff=_cutoff(packing)), asm)
    if after:
        nd = mdl.radius.size
        numba.set_num_threads(1)
        simulate._steps(mdl, state, after, M.recorder([], [], np.zeros((0, nd), bool), nd,
                                                      integrate.N_ENERGY), False)
    moving = float(np.mean(np.abs(state.particles.vel).max(axis=1) > 0))
    numba.set_num_threads(threads)
    simulate.parallel_arrays(mdl, state)
    return mdl, state, moving, asm


def bond_loop_case(n, rounds, threads, after=0, packing="hex"):
    """The bond loop alone on an n-disc model (``packing``, as in ``_assembly``), 1 thread (serial kernel) against ``threads``
    (parallel kernel), round by round, each timing paired with the pure-compute ceiling as in
    ``scaling_case``: how the loop's speed-up follows the machine, without the rest of the step.
    Each timing repeats the loop to about 3e5 bond evaluations, on the state ``after`` steps of
    the suite's pulse (serial) from rest: at rest (0) every bond is undeformed and the fracture-
    off peak tracking skips it; behind the front it runs."""
    import numpy as np
    mdl, state, moving, _ = _pulsed_model(n, threads, after, packing)
    nb = int(mdl.bonds.n)
    reps = max(1, 300_000 // max(nb, 1))
    def loops(par):
        for _ in range(reps):
            _bond_loop(mdl, state, par)

    for par in (False, True):                   # load the kernels of both variants
        timed(threads if par else 1, lambda: loops(par))
    one, many, c_one, c_many, _ = _paired_rounds(loops, rounds, threads, 0.5)
    one, many = one / (reps * nb), many / (reps * nb)
    speedup, ceil = one / many, c_one / c_many
    return {"packing": packing, "n_discs": int(mdl.radius.size), "n_bonds": nb, "threads": threads,
            "rounds": rounds, "loops_per_timing": reps, "after_steps": after,
            "moving_disc_fraction": moving,
            "ns_per_bond_1_median": float(np.median(one) * 1e9),
            "ns_per_bond_n_median": float(np.median(many) * 1e9),
            "speedup_median": float(np.median(speedup)),
            "speedup_quartiles": [float(x) for x in np.percentile(speedup, [25, 75])],
            "ceiling_median": float(np.median(ceil)),
            "efficiency_vs_ceiling_median": float(np.median(speedup / ceil)),
            "load_average": os.getloadavg()}


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m benchmarks.dem", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sizes", default="272,1e4,1e5", help="comma-separated disc counts (default %(default)s)")
    p.add_argument("--random-sizes", default="272,1e4,1e5",
                   help="sizes for the random generator's packings (default %(default)s; '' for none)")
    p.add_argument("--packing", choices=("hex", "random", "both"), default="both",
                   help="the suite's packings (default %(default)s); --scaling, --bond-loop: "
                        "the hex lattice unless 'random' (numbered by --random-order)")
    p.add_argument("--random-order", choices=("deposition", "bands", "both"), default="deposition",
                   help="numbering of the random packings (random_assembly's order; default "
                        "%(default)s, the generator's)")
    p.add_argument("--steps", type=int, default=400, help="timed steps per case (default %(default)s)")
    p.add_argument("--threads", type=int, default=1, help="numba threads (default %(default)s)")
    p.add_argument("--contacts", choices=("on", "off", "both"), default="both")
    p.add_argument("--json", type=Path,
                   help="write the figures here (a new file; default: a new "
                        "results/bench/dem-<UTC time>.json, so no earlier run is overwritten)")
    p.add_argument("--no-markdown", action="store_true", help="do not update BENCHMARKS.md")
    p.add_argument("--no-lammps", action="store_true", help="skip the LAMMPS BPM comparison")
    p.add_argument("--no-compile", action="store_true",
                   help="skip the cold-cache compilation timing")
    p.add_argument("--full-run", metavar="N:STEPS",
                   help="only one complete streamed run (python API run_to_file) of N discs, STEPS steps")
    p.add_argument("--warm-kernels", action="store_true",
                   help="--full-run: load the compiled kernels first (a 400-disc run), so the peak "
                        "counts only what scales with the discs")
    p.add_argument("--stream-memory", action="store_true",
                   help="only the peak memory of runs of 1e4..1e6 history samples, streamed and in memory")
    p.add_argument("--scaling", metavar="N",
                   help="only the thread scaling on an N-disc hex lattice (or random packing, with "
                        "--packing random), with --threads >= 2: 1 vs --threads interleaved round "
                        "by round, each timing paired with a pure-compute ceiling")
    p.add_argument("--bond-loop", metavar="SIZES",
                   help="only the bond loop's thread scaling, on hex lattices (or random packings) "
                        "of these comma-separated disc counts (with --threads >= 2), paired with "
                        "the ceiling as --scaling")
    p.add_argument("--after", type=int, default=None, metavar="STEPS",
                   help="--bond-loop: time on the state after STEPS steps of the pulse "
                        "(default 0: at rest, where the peak tracking skips every bond)")
    p.add_argument("--rounds", type=int, default=10,
                   help="rounds of --scaling or --bond-loop (default 10)")
    p.add_argument("--case", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    env = dict(os.environ, NUMBA_NUM_THREADS=str(max(args.threads, 1)))
    if args.case and args.case.startswith("full:"):
        _, n, steps, threads, warm = args.case.split(":")
        print(json.dumps(full_run(int(float(n)), int(steps), int(threads), warm == "1")))
        return 0
    if args.case and args.case.startswith("mem:"):
        _, samples, streamed = args.case.split(":")
        print(json.dumps(stream_memory_case(int(float(samples)), int(streamed))))
        return 0
    if args.case and args.case.startswith("scaling:"):
        _, n, steps, rounds, threads, packing = args.case.split(":")
        print(json.dumps(scaling_case(int(float(n)), int(steps), int(rounds), int(threads),
                                      packing)))
        return 0
    if args.case and args.case.startswith("bondloop:"):
        _, n, rounds, threads, after, packing = args.case.split(":")
        print(json.dumps(bond_loop_case(int(float(n)), int(rounds), int(threads), int(after),
                                        packing)))
        return 0
    check_json(p, args.json)
    for flag, value in (("--scaling", args.scaling), ("--bond-loop", args.bond_loop)):
        if value and args.threads < 2:
            p.error(f"{flag} needs --threads >= 2 (got --threads {args.threads})")
    if args.rounds < 1:
        p.error(f"--rounds {args.rounds}: at least 1")
    if args.after is not None and args.after < 0:
        p.error(f"--after {args.after}: at least 0 steps")
    if args.after is not None and not args.bond_loop:
        p.error(f"--after {args.after}: only with --bond-loop")
    if args.scaling:
        _check_disc_count(p, "--scaling", args.scaling, 2)
    if ((args.scaling or args.bond_loop) and args.packing == "random"
            and args.random_order == "both"):
        p.error("--random-order both: only for the suite; --scaling and --bond-loop take one "
                "numbering (deposition or bands)")
    if args.bond_loop:
        try:
            loop_sizes = [int(float(x)) for x in args.bond_loop.split(",")]
        except ValueError:
            loop_sizes = []
        if not loop_sizes or min(loop_sizes) < 2:
            p.error(f"--bond-loop {args.bond_loop!r}: comma-separated disc counts, each at least 2")
    if not args.case and args.json is None:
        args.json = new_json_path(ROOT / "results" / "bench", "dem")
    if args.full_run or args.stream_memory or args.scaling or args.bond_loop:
        return _special(args, env)
    if args.case == "paper":
        print(json.dumps(paper_case()))
        return 0
    if args.case:                      # child process: one case, JSON on stdout
        packing, n, steps, contacts, threads = args.case.split(":")
        print(json.dumps(run_case(packing, int(float(n)), int(steps), contacts == "on", int(threads))))
        return 0
    sizes = [int(float(s)) for s in args.sizes.split(",") if s]
    rsizes = [int(float(s)) for s in args.random_sizes.split(",") if s]
    cases = []
    orders = ("deposition", "bands") if args.random_order == "both" else (args.random_order,)
    kinds = [("hex", "hex", sizes)] + [("random", "random" if o == "deposition" else "random-bands",
                                        rsizes) for o in orders]
    for family, packing, ns in kinds:
        if args.packing not in (family, "both"):
            continue
        for n in ns:
            for c in (("on", "off") if args.contacts == "both" else (args.contacts,)):
                cases.append((packing, n, c))
    rows = []
    for packing, n, c in cases:
        cmd = [sys.executable, "-m", "benchmarks.dem", "--case", f"{packing}:{n}:{args.steps}:{c}:{args.threads}"]
        out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
        if out.returncode:
            print(f"{packing} {n} contacts {c}: failed\n{out.stderr[-2000:]}", file=sys.stderr)
            continue
        row = json.loads(out.stdout.strip().splitlines()[-1])
        rows.append(row)
        print(f"{packing:12s} N={row['n_discs']:>8d} bonds={row['n_bonds']:>8d} contacts {c:3s}: "
              f"{row['particle_steps_per_s']:.3g} particle-steps/s, {row['bond_steps_per_s']:.3g} bond-steps/s, "
              f"{row['s_per_step'] * 1e3:.3g} ms/step, build {row['build_s']:.2f} s, "
              f"first call {row['first_call_s']:.2f} s, peak {row['peak_rss_mib']:.0f} MiB "
              f"({row['bytes_per_disc_above_imports']:.0f} B/disc), load {row['load_average'][0]:.2f}",
              flush=True)
    compile_s = None
    if not args.no_compile:
        import tempfile
        with tempfile.TemporaryDirectory() as cache:
            cmd = [sys.executable, "-m", "benchmarks.dem", "--case", "hex:272:10:on:1"]
            out = subprocess.run(cmd, cwd=ROOT, env=dict(env, NUMBA_CACHE_DIR=cache),
                                 capture_output=True, text=True)
            if out.returncode == 0:
                compile_s = json.loads(out.stdout.strip().splitlines()[-1])["first_call_s"]
                print(f"first-run compilation (empty cache): {compile_s:.1f} s", flush=True)
    lammps = _lammps(rows, args.steps, env) if not args.no_lammps else []
    paper = json.loads(subprocess.run([sys.executable, "-m", "benchmarks.dem", "--case", "paper"],
                                      cwd=ROOT, env=dict(env, NUMBA_NUM_THREADS="1"),
                                      capture_output=True, text=True).stdout.strip().splitlines()[-1])
    print(f"paper Fig. 8 case: {paper['n_discs']} discs, {paper['steps']} steps, "
          f"{paper['history_samples']} samples: {paper['wall_s']:.3f} s after compilation", flush=True)
    bw = stream_triad()
    report = {"date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
              "cpu": _cpu(), "cores": os.cpu_count(), "python": platform.python_version(),
              "stream_triad_gb_s": bw, "uptime": subprocess.run(["uptime"], capture_output=True,
                                                              text=True).stdout.strip(),
              "command": "python -m benchmarks.dem " + " ".join(argv if argv is not None else sys.argv[1:]),
              "compile_s": compile_s, "lammps": lammps, "paper_case": paper, "cases": rows}
    for r in rows:
        r["fraction_of_bandwidth"] = r["achieved_gb_s"] / bw
    write_json(report, args.json)
    print(f"stream triad {bw:.1f} GB/s; JSON -> {args.json}")
    if not args.no_markdown:
        _markdown(report)
    return 0


def _check_disc_count(parser, flag, value, least):
    """Refuse (exit 2, naming the flag and value) a disc count that is not a number >= least."""
    try:
        n = int(float(value))
    except ValueError:
        n = least - 1
    if n < least:
        parser.error(f"{flag} {value!r}: a disc count, at least {least}")


def _model_packing(args):
    """The packing of --scaling, --bond-loop: the hex lattice, unless --packing random
    (numbered by --random-order: deposition or bands)."""
    if args.packing != "random":
        return "hex"
    return "random-bands" if args.random_order == "bands" else "random"


def _child(case, env):
    out = subprocess.run([sys.executable, "-m", "benchmarks.dem", "--case", case], cwd=ROOT, env=env,
                         capture_output=True, text=True)
    if out.returncode:
        raise SystemExit(f"{case}: failed\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def _special(args, env):
    """--full-run / --stream-memory / --scaling / --bond-loop: each case in its own process; JSON
    to --json."""
    report = {"date": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"), "cpu": _cpu(),
              "uptime_before": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()}
    if args.full_run:
        n, steps = args.full_run.split(":")
        r = _child(f"full:{int(float(n))}:{int(steps)}:{args.threads}:{int(args.warm_kernels)}", env)
        report["full_run"] = r
        print(f"complete run: {r['n_discs']} discs, {r['n_bonds']} bonds, {r['steps']} steps, "
              f"{r['threads']} thread(s): build {r['build_s']:.1f} s, run + streamed output "
              f"{r['run_and_write_s']:.1f} s ({r['s_per_step']:.3f} s/step), file {r['file_mb']:.0f} MB, "
              f"peak {r['peak_rss_mib']:.0f} MiB ({r['bytes_per_disc_peak']:.0f} B/disc above the imports"
              f"{' and the loaded kernels' if r['kernels_loaded_first'] else ''}, "
              f"{r['bytes_per_disc_peak_with_imports']:.0f} with them; arrays "
              f"{r['steady_arrays_bytes_per_disc']}), "
              f"load {r['load_average'][0]:.2f}", flush=True)
    if args.scaling:
        steps = max(10, int(1e7 // float(args.scaling)))        # about 1e7 particle-steps a round
        r = _child(f"scaling:{int(float(args.scaling))}:{steps}:{args.rounds}:{args.threads}:"
                   f"{_model_packing(args)}", env)
        report["scaling"] = r
        print(f"thread scaling, {r['n_discs']} {r['packing']} discs, contacts on, {r['rounds']} rounds of "
              f"{r['steps']} steps, the state running on from rest: 1 thread {r['particle_steps_per_s_1_median']:.3g}, "
              f"{r['threads']} threads {r['particle_steps_per_s_n_median']:.3g} particle-steps/s "
              f"(medians); speed-up median {r['speedup_median']:.2f} (rounds "
              f"{' '.join(f'{x:.2f}' for x in r['speedup_per_round'])}); the machine's "
              f"ceiling, paired {r['ceiling_median']:.2f} (rounds "
              f"{' '.join(f'{x:.2f}' for x in r['ceiling_per_round'])}); speed-up / ceiling "
              f"median {r['efficiency_vs_ceiling_median']:.3f} (quartiles "
              f"{r['efficiency_vs_ceiling_quartiles'][0]:.3f}-"
              f"{r['efficiency_vs_ceiling_quartiles'][1]:.3f}; correlation of paired timings "
              f"{r['corr_engine_ceiling_1']:.2f} / {r['corr_engine_ceiling_n']:.2f}), so "
              f"{r['implied_speedup_at_ideal_ceiling']:.2f} x where the cores give "
              f"{r['threads']} x (inferred); the ceiling loop at "
              f"{r['ceiling_ns_per_iteration_1_median']:.1f} ns an iteration on one thread (the "
              f"machine's pace: compare sessions by it); load {r['load_average'][0]:.2f}", flush=True)
    if args.bond_loop:
        rows = []
        for n in (int(float(x)) for x in args.bond_loop.split(",")):
            r = _child(f"bondloop:{n}:{args.rounds}:{args.threads}:{args.after or 0}:"
                       f"{_model_packing(args)}", env)
            rows.append(r)
            print(f"bond loop, {r['n_discs']:>7d} {r['packing']} discs, {r['n_bonds']:>7d} bonds, after "
                  f"{r['after_steps']} steps ({100 * r['moving_disc_fraction']:.0f} % of discs "
                  f"moving), {r['rounds']} rounds: 1 thread {r['ns_per_bond_1_median']:.1f} "
                  f"ns/bond, {r['threads']} threads "
                  f"{r['ns_per_bond_n_median']:.1f}; speed-up median {r['speedup_median']:.2f} "
                  f"(quartiles {r['speedup_quartiles'][0]:.2f}-{r['speedup_quartiles'][1]:.2f}), "
                  f"ceiling {r['ceiling_median']:.2f}; load {r['load_average'][0]:.2f}", flush=True)
        report["bond_loop"] = rows
    if args.stream_memory:
        rows = []
        for samples in (1e4, 1e5, 1e6):
            for streamed in (1, 0):
                r = _child(f"mem:{int(samples)}:{streamed}", env)
                rows.append(r)
                print(f"{int(samples):>8d} samples, {'streamed ' if streamed else 'in memory'}: peak "
                      f"{r['peak_rss_mib']:.0f} MiB, file {r['file_mb']:.1f} MB, load "
                      f"{r['load_average'][0]:.2f}", flush=True)
        report["stream_memory"] = rows
    report["uptime_after"] = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    write_json(report, args.json)
    print(f"JSON -> {args.json}")
    return 0


def _lammps(rows, steps, env):
    """The hex cases again in LAMMPS BPM (benchmarks.lammps_bpm); ratio engine / LAMMPS, or the error."""
    env = dict(env, LD_LIBRARY_PATH=os.pathsep.join(
        [str(Path(sys.prefix) / "lib"), env.get("LD_LIBRARY_PATH", "")]).rstrip(os.pathsep))
    out_rows = []
    for r in rows:
        if r["packing"] != "hex" or r["n_discs"] > 200_000:
            continue
        cmd = [sys.executable, "-m", "benchmarks.lammps_bpm", "--n", str(r["n_discs"]), "--steps",
               str(steps)] + (["--contacts"] if r["contacts"] else [])
        out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
        if out.returncode:
            err = (out.stderr.strip().splitlines() or ["unknown error"])[-1]
            print(f"LAMMPS not run: {err}", flush=True)
            return [{"error": err}]
        lr = json.loads(out.stdout.strip().splitlines()[-1])
        lr["ratio_engine_over_lammps"] = r["particle_steps_per_s"] / lr["particle_steps_per_s"]
        lr["load_average"] = os.getloadavg()
        out_rows.append(lr)
        print(f"LAMMPS BPM N={lr['n_discs']} contacts {'on' if lr['contacts'] else 'off'}: "
              f"{lr['particle_steps_per_s']:.3g} particle-steps/s; engine / LAMMPS = "
              f"{lr['ratio_engine_over_lammps']:.2f}", flush=True)
    return out_rows


def other_load(cases):
    """The largest one-minute load average of ``cases`` beyond each case's own threads (a
    timed process counts in the load it reads: one thread at full speed reads about 1)."""
    return max((r["load_average"][0] - r["threads"] for r in cases), default=0.0)


def _markdown(report):
    """Replace the generated table in BENCHMARKS.md (between the markers) with this session's."""
    path = ROOT / "BENCHMARKS.md"
    start, end = "<!-- bench-dem:start -->", "<!-- bench-dem:end -->"
    loaded = other_load(report["cases"])
    lines = [start, "", f"`{report['command']}` — {report['date']}, {report['cpu']} ({report['cores']} cores), "
             f"Python {report['python']}; stream triad {report['stream_triad_gb_s']:.1f} GB/s; "
             f"`uptime`: {report['uptime']}.",
             "" if loaded < 0.5 else f"**Taken under load** (load average up to {loaded:.2f} above the "
             f"benchmark's own threads, on {report['cores']} cores, shared with other jobs): figures "
             "are lower bounds.", "",
             "| packing | N | bonds | contacts | threads | particle-steps/s | bond-steps/s | s/step | build s "
             "| first call s (cache load + 2 steps) | peak RSS MiB | B/disc above imports | GB/s moved (of triad) | load |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in report["cases"]:
        lines.append(f"| {r['packing']} | {r['n_discs']} | {r['n_bonds']} | {'on' if r['contacts'] else 'off'} "
                     f"| {r['threads']} | {r['particle_steps_per_s']:.3g} | {r['bond_steps_per_s']:.3g} "
                     f"| {r['s_per_step']:.3g} | {r['build_s']:.2f} ({r['dt_method']}) | {r['first_call_s']:.2f} "
                     f"| {r['peak_rss_mib']:.0f} "
                     f"| {r['bytes_per_disc_above_imports']:.0f} | {r['achieved_gb_s']:.2f} "
                     f"({100 * r['fraction_of_bandwidth']:.0f} %) | {r['load_average'][0]:.2f} |")
    pc = report.get("paper_case")
    if pc:
        lines += ["", f"Paper case (config/paper/fig08.yaml: {pc['n_discs']} discs, {pc['n_bonds']} bonds, "
                      f"{pc['steps']} steps, output every step = {pc['history_samples']} samples, one thread): "
                      f"**{pc['wall_s']:.3f} s** after compilation (load {pc['load_average'][0]:.2f})."]
    if report.get("compile_s") is not None:
        lines += ["", f"First-run compilation (empty numba cache, 272 discs, contacts on): "
                      f"{report['compile_s']:.1f} s; later runs load the cache."]
    lam = report.get("lammps") or []
    if lam and "error" in lam[0]:
        lines += ["", f"LAMMPS BPM comparison not run: `{lam[0]['error']}`"]
    elif lam:
        lines += ["", "LAMMPS 22Jul2025 BPM (`pip install -e '.[bench]'`, serial, `bond_style bpm/rotational`, "
                      "same lattice and steps, fully periodic box):", "",
                  "| N | bonds | contacts | LAMMPS particle-steps/s | engine / LAMMPS | load |", "|---|---|---|---|---|---|"]
        for r in lam:
            lines.append(f"| {r['n_discs']} | {r['n_bonds']} | {'on' if r['contacts'] else 'off'} "
                         f"| {r['particle_steps_per_s']:.3g} | {r['ratio_engine_over_lammps']:.2f} "
                         f"| {r['load_average'][0]:.2f} |")
    lines += ["", end]
    text = path.read_text() if path.exists() else "# Benchmarks\n"
    block = "\n".join(lines)
    if start in text and end in text:
        text = text[:text.index(start)] + block + text[text.index(end) + len(end):]
    else:
        text = text.rstrip() + "\n\n## DEM engine suite (generated by `python -m benchmarks.dem`)\n\n" + block + "\n"
    path.write_text(text)
    print(f"updated {path}")


if __name__ == "__main__":
    sys.exit(main())
