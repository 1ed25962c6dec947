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
    assert model.damping.beta_k == 0.0                   # no damping rows to give
    K.bond_pass(P, B, model.material, 0.0, model.width, W._replace(f_el=f_b, m_el=m_b), 0, False)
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
    (["--scaling", "1e5", "--threads", "2", "--after", "100"],
     "--after 100: only with --bond-loop"),
    (["--scaling", "1e5", "--threads", "2", "--rounds", "0"], "--rounds 0: at least 1"),
    (["--scaling", "many", "--threads", "2"], "--scaling 'many': a disc count, at least 2"),
    (["--scaling", "1e4", "--threads", "2", "--packing", "random", "--random-order", "both"],
     "--random-order both: only for the suite"),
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


def test_the_scaling_modes_time_a_random_packing_when_asked():
    """--packing random: the same 300-disc packing (so the same bonds) in either numbering."""
    k = bench.bond_loop_case(300, 1, 1, after=10, packing="random-bands")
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
