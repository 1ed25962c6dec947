"""benchmarks.dem: the bond loop that ``--bond-loop`` times is the step's, and the CLI names bad
arguments (the timings themselves are benchmarks, not tests)."""
import numpy as np
import pytest

from benchmarks import dem as bench


def test_the_timed_bond_loop_gives_the_steps_loads_on_one_and_two_threads():
    import numba
    from dem import kernels as K, simulate, system
    asm = bench._assembly("hex", 400)
    model, state = simulate.build(bench._cfg(asm, 1), asm)
    simulate.advance(model, state, 40)                  # the pulse has deformed the bonds
    simulate.parallel_arrays(model, state)
    P, B, W = state.particles, state.bonds, state.work
    bench._bond_loop(model, state, False)
    serial = W.force.copy(), W.moment.copy()
    assert np.abs(serial[0]).max() > 0
    # the reference: per-bond loads gathered through the adjacency in bond order
    nb = B.i.size
    f_b, m_b = np.zeros((nb, 2)), np.zeros((nb, 2))
    K.bond_loads(P.pos, P.theta, P.vel, P.omega, P.radius, B.i, B.j, B.bp, B.active, model.width,
                 model.damping.beta_k, f_b, m_b, W.f_db[:0], W.m_db[:0], W.q, False, False,
                 model.material.E, model.material.nu, model.material.T, B.peak, False, W.e_bond,
                 W.e_block, False, W.force, W.moment, W.fdamp, W.mdamp, B.part_ptr[:0],
                 B.part_run[:0], B.part_role[:0])
    force, moment = np.zeros_like(serial[0]), np.zeros_like(serial[1])
    K.gather(*system.adjacency(P.pos.shape[0], B.i, B.j), f_b, m_b, force, moment)
    assert np.array_equal(force, serial[0]) and np.array_equal(moment, serial[1])
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        bench._bond_loop(model, state, True)
    finally:
        numba.set_num_threads(threads)
    assert np.array_equal(W.force, serial[0]) and np.array_equal(W.moment, serial[1])


@pytest.mark.parametrize("argv, message", [
    (["--bond-loop", "1e4"], "--bond-loop needs --threads >= 2 (got --threads 1)"),
    (["--bond-loop", "1e4,abc", "--threads", "2"], "--bond-loop '1e4,abc': comma-separated disc counts"),
    (["--bond-loop", "1", "--threads", "2"], "each at least 2"),
    (["--scaling", "1e5"], "--scaling needs --threads >= 2"),
    (["--bond-loop", "1e4", "--threads", "2", "--after", "-1"], "--after -1: at least 0 steps"),
    (["--numbering", "1e5", "--threads", "2", "--after", "100"],
     "--after 100: only with --bond-loop, --kernels or --scaling"),
    (["--kernels", "1e5"], "--kernels needs --threads >= 2 (got --threads 1)"),
    (["--kernels", "many", "--threads", "2"], "--kernels 'many': a disc count, at least 2"),
    (["--kernels", "1", "--threads", "2"], "--kernels '1': a disc count, at least 2"),
    (["--scaling", "1e5", "--threads", "2", "--rounds", "0"], "--rounds 0: at least 1"),
    (["--numbering", "ten"], "--numbering 'ten': a disc count, at least 50"),
    (["--scaling", "many", "--threads", "2"], "--scaling 'many': a disc count, at least 2"),
    (["--kernels", "1e4", "--threads", "2", "--packing", "random", "--random-order", "both"],
     "--random-order both: only for the suite"),
    (["--numbering", "20"], "--numbering '20': a disc count, at least 50"),
])
def test_bad_arguments_are_named(argv, message, capsys):
    with pytest.raises(SystemExit) as e:
        bench.main(argv)
    assert e.value.code == 2 and message in capsys.readouterr().err


def test_an_existing_json_is_refused_and_the_default_is_a_new_file(tmp_path, capsys):
    old = tmp_path / "old.json"
    old.write_text("{}")
    with pytest.raises(SystemExit) as e:
        bench.main(["--json", str(old)])
    assert e.value.code == 2 and "exists; give a new file" in capsys.readouterr().err
    assert old.read_text() == "{}"
    from benchmarks._cli import new_json_path
    first = new_json_path(tmp_path / "bench", "dem")
    first.write_text("{}")
    second = new_json_path(tmp_path / "bench", "dem")
    assert second != first and not second.exists() and second.parent == first.parent


def test_bond_loop_after_steps_times_a_deformed_state():
    """--after: the loop is timed behind the pulse's front, not at rest (where the peak
    tracking skips every bond)."""
    rest = bench.bond_loop_case(400, 1, 1)
    after = bench.bond_loop_case(400, 1, 1, after=40)
    assert rest["after_steps"] == 0 and rest["moving_disc_fraction"] == 0.0
    assert after["after_steps"] == 40 and after["moving_disc_fraction"] > 0.2


def test_suite_case_counts_skipped_contact_passes_in_the_bytes_it_moves():
    """The hex lattice never touches: every timed contact pass is skipped, and the bytes a step
    moves count the rebuild check only, not the candidates."""
    r = bench.run_case("hex", 400, 30, True, 1)
    off = bench.run_case("hex", 400, 30, False, 1)
    assert r["contact_passes_skipped"] == 30
    extra = (r["bytes_moved_per_step"] - off["bytes_moved_per_step"]) / r["n_discs"]
    assert extra == bench.BYTES_PER_DISC_CONTACT_CHECK


def test_the_timed_kernels_are_the_steps_and_leave_the_state_as_the_step_would():
    """--kernels: the contact step skips the law's pass on the untouched lattice and the forced
    variant runs it; the leapfrog update at dt = 1e-30 s leaves the positions; serial and
    parallel variants give the same loads; the whole steps advance the step count by 20."""
    import numba
    from dem import simulate
    asm = bench._assembly("hex", 400)
    model, state = simulate.build(bench._cfg(asm, 2), asm)
    simulate.advance(model, state, 40)
    simulate.parallel_arrays(model, state)
    k = bench._step_kernels(model, state)
    k["contact step"](False)        # the list's first pass after parallel_arrays' regrowth runs
    assert list(k) == ["bond loop", "contact step", "contact law, pass forced",
                       "leapfrog update", "20 whole steps"]
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        loads = []
        for par in (False, True):
            k["bond loop"](par)
            skipped = int(state.contacts.flags[3])
            k["contact step"](par)
            assert state.contacts.flags[3] == skipped + 1          # nothing can touch: skipped
            k["contact law, pass forced"](par)
            assert state.contacts.flags[3] == skipped + 1          # forced: the pass ran
            loads.append((state.work.force.copy(), state.work.moment.copy()))
        assert np.array_equal(loads[0][0], loads[1][0]) and np.array_equal(loads[0][1], loads[1][1])
        assert np.abs(loads[0][0]).max() > 0
        pos, step = state.particles.pos.copy(), state.step
        k["leapfrog update"](True)
        # the positions move by dt v ~ 1e-30 m (x re-wrapped: a disc at x = width goes to 0)
        w = model.width
        d = state.particles.pos - pos
        d[:, 0] = (d[:, 0] + w / 2) % w - w / 2
        vmax = np.abs(state.particles.vel).max()
        assert 0 < vmax < 10 and np.abs(d).max() <= 1.01e-30 * vmax
        k["20 whole steps"](True)
        assert state.step == step + 20
    finally:
        numba.set_num_threads(threads)


def test_kernels_case_reports_every_kernel():
    r = bench.kernels_case(400, 2, 1, after=20, target_s=1e-4)
    assert r["after_steps"] == 20 and r["moving_disc_fraction"] > 0.2
    rows = {x["kernel"]: x for x in r["kernels"]}
    assert set(rows) == {"bond loop", "contact step", "contact law, pass forced",
                         "leapfrog update", "20 whole steps"}
    for x in rows.values():
        assert x["ms_per_call_1_median"] > 0 and x["ms_per_call_n_median"] > 0
        assert x["calls_per_timing"] >= 1 and x["speedup_best_of_rounds"] > 0
    skipped = {k: x["contact_passes_skipped_per_call"] for k, x in rows.items()}
    assert skipped == {"bond loop": 0, "contact step": 1, "contact law, pass forced": 0,
                       "leapfrog update": 0, "20 whole steps": 20}


def test_scaling_case_reports_its_paired_timings_consistently():
    r = bench.scaling_case(400, 5, 3, 2)
    for key in ("s_per_step_1", "s_per_step_n", "ceiling_s_1", "ceiling_s_n"):
        assert len(r[key]) == 3 and min(r[key]) > 0
    one, many = np.array(r["s_per_step_1"]), np.array(r["s_per_step_n"])
    c1, cn = np.array(r["ceiling_s_1"]), np.array(r["ceiling_s_n"])
    assert np.allclose(r["speedup_per_round"], one / many, rtol=1e-12)
    assert np.allclose(r["ceiling_per_round"], c1 / cn, rtol=1e-12)
    assert r["speedup_median"] == np.median(one / many)
    assert r["particle_steps_per_s_1_median"] == r["n_discs"] / np.median(one)
    # the pace: one thread runs the ceiling's work of both threads, 2 x its iterations
    pace = np.median(c1) / (2 * r["ceiling_iterations"]) * 1e9
    assert r["ceiling_ns_per_iteration_1_median"] == pytest.approx(pace, rel=1e-12)


def test_numbering_case_times_the_same_packing_in_both_numberings():
    import numba
    import numpy as np
    dep, bands = bench._assembly("random", 300), bench._assembly("random-bands", 300)
    key = lambda p: p[np.lexsort((p[:, 1], p[:, 0]))]
    assert np.array_equal(key(dep.pos), key(bands.pos)) and not np.array_equal(dep.pos, bands.pos)
    threads = min(2, numba.config.NUMBA_NUM_THREADS)
    r = bench.numbering_case(300, 2, threads, after=20)
    assert r["same_discs"] and r["n_discs"] == 300 and r["n_bonds"] > 300
    assert [row["threads"] for row in r["rows"]] == sorted({1, threads})
    for row in r["rows"]:
        assert row["particle_steps_per_s_deposition_median"] > 0
        assert row["particle_steps_per_s_bands_median"] > 0
        lo, hi = row["time_ratio_quartiles"]
        assert 0 < lo <= row["time_ratio_deposition_over_bands_median"] <= hi


def test_the_scaling_modes_time_a_random_packing_when_asked():
    """--packing random: the same 300-disc packing (so the same bonds) in either numbering."""
    k = bench.kernels_case(300, 1, 1, after=10, target_s=1e-4, packing="random-bands")
    s = bench.scaling_case(300, 5, 2, 1, packing="random")
    b = bench.bond_loop_case(300, 1, 1, packing="random")
    hex_bonds = bench.bond_loop_case(300, 1, 1)["n_bonds"]
    assert [x["packing"] for x in (k, s, b)] == ["random-bands", "random", "random"]
    assert k["n_discs"] == s["n_discs"] == b["n_discs"] == 300
    assert k["n_bonds"] == s["n_bonds"] == b["n_bonds"] != hex_bonds


def test_the_load_flag_discounts_the_benchmarks_own_threads():
    from benchmarks.dem import other_load
    quiet = [{"load_average": (1.1, 1.0, 0.7), "threads": 1},
             {"load_average": (2.3, 1.9, 1.2), "threads": 2}]
    assert other_load(quiet) < 0.5          # its own threads only: not "under load"
    busy = quiet + [{"load_average": (2.7, 2.0, 1.5), "threads": 1}]
    assert abs(other_load(busy) - 1.7) < 1e-12
    assert other_load([]) == 0.0


def test_a_restored_state_gives_the_same_steps_again_bit_for_bit():
    # --scaling --after times every round from one saved state: restoring must give it back
    mdl, state, _, _ = bench._pulsed_model(400, 1, 30)
    from dem import integrate, model as M, simulate
    rec = M.recorder([], [], np.zeros((0, 400), bool), 400, integrate.N_ENERGY)
    restore = bench._restorer(state)
    before = state.pos.copy(), state.vel.copy(), state.bonds.peak.copy()
    simulate._steps(mdl, state, 7, rec, False)
    first = state.pos.copy(), state.vel.copy(), state.bonds.peak.copy(), state.step
    assert not np.array_equal(first[1], before[1])
    restore()
    assert state.step == first[3] - 7
    for a, b in zip((state.pos, state.vel, state.bonds.peak), before):
        assert np.array_equal(a, b)
    simulate._steps(mdl, state, 7, rec, False)
    for a, b in zip((state.pos, state.vel, state.bonds.peak, state.step), first):
        assert np.array_equal(a, b)


def test_scaling_from_a_restored_state_reports_it():
    r = bench.scaling_case(400, 5, 2, 2, after=30)
    assert r["state"] == "restored" and r["after_steps"] == 30
    assert 0.0 < r["moving_disc_fraction"] <= 1.0
    assert len(r["speedup_per_round"]) == 2
    e = bench.scaling_case(400, 5, 2, 2)
    assert e["state"] == "evolving" and e["after_steps"] is None
