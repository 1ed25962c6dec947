"""Bad-input corpus: every refusal is a named error, and nothing is lost.

Each case runs a command line in process (``dem.cli.main`` / ``continuum.cli.main``) with
``-o`` pointing at an existing result and ``--force``, and asserts: the exit status; that
the message names the field or file; no traceback; no new file in the output folder; the
existing result unchanged. Workflow-config cases go through the same loader and schema
validation as ``snakemake`` (``common.config``). Signals and a full disk are in
tests/test_bad_input_signals.py.
"""
import copy
from pathlib import Path

import pytest
import yaml

from common import config as C
from common.errors import ConfigError

ROOT = Path(__file__).resolve().parent.parent
OLD = b"an earlier result that must survive\n"

HEX = {"assembly": {"source": "hex", "hex": {"nx": 6, "ny": 8, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 6}}],
       "time": {"t_end": 2.0e-6}, "output": {"interval": 1.0e-6, "progress": False}}
FEM = {"material": {"rho": 2400.0, "E": 20.0e9, "nu": 0.18}, "geometry": {"W": 4e-3, "L": 8e-3},
       "mesh": {"h": 1e-3}, "time": {"t_end": 2e-6}}
CSV_OK = "x,y,radius\n1e-3,1e-3,1e-3\n3.5e-3,1e-3,1e-3\n6e-3,1e-3,1e-3\n1e-3,3.5e-3,1e-3\n"


def _patch(base, patch):
    cfg = copy.deepcopy(base)
    for path, val in patch.items():
        node = cfg
        parts = path.split(".")
        for p in parts[:-1]:
            node = node.setdefault(p, {})
        if val is DELETE:
            node.pop(parts[-1], None)
        else:
            node[parts[-1]] = val
    return cfg


DELETE = object()
NAN, INF = float("nan"), float("inf")

# (id, patch of HEX, words that must appear in the message)
DEM_CASES = [
    ("alpha_above_1", {"bonds.alpha": 1.5}, ["bonds.alpha", "1.5", "<= 1"]),
    ("unknown_key", {"bonds.intact_fractoin": 0.9}, ["bonds.intact_fractoin", "allowed fields"]),
    ("unknown_section", {"bond": {"alpha": 0.5}}, ["bond", "allowed fields"]),
    ("damping_enum", {"damping.type": "viscous"}, ["damping.type", "rayleigh"]),
    ("t_end_negative", {"time.t_end": -1.0}, ["time.t_end", "-1.0"]),
    ("dt_above_critical", {"time.dt": 1.0}, ["time.dt", "critical"]),
    ("modulus_nan", {"bonds.modulus": NAN}, ["bonds.modulus", "nan", "finite"]),
    ("density_inf", {"material.density": INF}, ["material.density", "inf", "finite"]),
    ("gravity_nan", {"gravity": [0.0, NAN]}, ["gravity[1]", "finite"]),
    ("velocity_inf", {"drive": [{"select": {"lowest": 6}, "history": {"velocity": [0.0, -INF]}}]},
     ["drive[0].history.velocity[1]", "finite"]),
    ("integer_beyond_int64", {"assembly": {"source": "random", "random": {"floor_roughness": 2 ** 64}}},
     ["assembly.random.floor_roughness", "2**63"]),
    ("modulus_absurd", {"bonds.modulus": 1e300}, ["bonds.modulus", "1e+300", "<= 1e+13"]),
    ("steps_absurd", {"time.t_end": 1.0e3, "output.interval": 1.0e-3}, ["time.t_end", "steps"]),
    ("memory_absurd", {"time.t_end": 1.0, "output.interval": 1.0e-12}, ["output.interval", "GB"]),
    ("interval_above_t_end", {"output.interval": 7e-6, "time.t_end": 5e-6}, ["output.interval", "time.t_end"]),
    ("snapshot_after_t_end", {"output.snapshots": [1.0]}, ["output.snapshots[0]", "time.t_end"]),
    ("self_bond", {"bonds.pairs": [[0, 1], [3, 3]]}, ["bonds.pairs[1]", "[3, 3]", "itself"]),
    ("duplicate_bond", {"bonds.pairs": [[0, 1], [1, 0]]}, ["bonds.pairs[1]", "once"]),
    ("bond_index_too_big", {"bonds.pairs": [[0, 999]]}, ["bonds.pairs", "999"]),
    ("bond_negative_index", {"bonds.pairs": [[-1, 2]]}, ["bonds.pairs[0][0]", ">= 0"]),
    ("empty_bands", {"output.regions": {"bands": []}}, ["output.regions.bands", "at least 1"]),
    ("band_reversed", {"output.regions": {"bands": [[3e-3, 1e-3]]}}, ["output.regions.bands[0]", "y_lo <= y_hi"]),
    ("regions_n_zero", {"output.regions": {"n": 0}}, ["output.regions.n", ">= 1"]),
    ("select_none", {"drive": [{"select": {"y_below": -1.0}}]}, ["select.y_below", "-1.0", "at least one disc"]),
    ("select_all_lowest", {"drive": [{"select": {"lowest": 48}}]}, ["select.lowest", "free"]),
    ("select_all_y_below", {"drive": [{"select": {"y_below": 1.0}}]}, ["select.y_below", "free"]),
    ("select_more_than_n", {"drive": [{"select": {"lowest": 1000}}]}, ["select.lowest", "1000", "N = 48"]),
    ("select_two_rules", {"drive": [{"select": {"lowest": 3, "y_below": 1e-3}}]}, ["drive[0].select", "at most 1"]),
    ("select_empty", {"drive": [{"select": {}}]}, ["drive[0].select", "at least 1"]),
    ("select_missing", {"drive": [{"components": ["vy"]}]}, ["drive[0].select", "required"]),
    ("select_ids_out_of_range", {"drive": [{"select": {"ids": [999]}}]}, ["select.ids", "999"]),
    ("select_ids_repeated", {"drive": [{"select": {"ids": [3, 3]}}]}, ["select.ids", "[3, 3]", "repeated"]),
    ("table_rows_mismatch", {"drive": [{"select": {"lowest": 6}, "history": {
        "shape": "table", "t": [0.0, 1e-6], "values": [[0, -1, 0]]}}]}, ["drive[0].history.values", "per breakpoint"]),
    ("table_t_decreasing", {"drive": [{"select": {"lowest": 6}, "history": {
        "shape": "table", "t": [1e-6, 0.0], "values": [[0, -1, 0], [0, 0, 0]]}}]}, ["drive[0].history.t", "non-decreasing"]),
    ("table_without_t", {"drive": [{"select": {"lowest": 6}, "history": {"shape": "table"}}]},
     ["drive[0].history.t", "required"]),
    ("history_shape", {"drive": [{"select": {"lowest": 6}, "history": {"shape": "triangle"}}]},
     ["drive[0].history.shape", "triangle"]),
    ("components_enum", {"drive": [{"select": {"lowest": 6}, "components": ["vz"]}]},
     ["drive[0].components[0]", "vz"]),
    ("source_enum", {"assembly.source": "grid"}, ["assembly.source", "grid"]),
    ("hex_missing_nx", {"assembly.hex": {"ny": 3, "radius": 1e-3, "gap": 1e-4}}, ["assembly.hex.nx", "required"]),
    ("hex_nx_too_small", {"assembly.hex.nx": 2}, ["assembly.hex.nx", ">= 3"]),
    ("random_unknown_arg", {"assembly": {"source": "random", "random": {"discs": 30}}},
     ["assembly.random.discs", "allowed fields"]),
    ("random_n_zero", {"assembly": {"source": "random", "random": {"n": 0}}}, ["assembly.random.n", ">= 1"]),
    ("random_cannot_fit", {"assembly": {"source": "random", "random": {"n": 20, "radius": 1e-3, "length": 1e-3}}},
     ["assembly.random", "length"]),
    ("cutoff_round_the_period", {"bonds.cutoff_gap": 0.5}, ["bonds.cutoff_gap", "half the periodic width"]),
    ("discs_touch", {"assembly.hex.gap": 1e-40}, ["assembly.hex", "touch"]),
    ("sample_absurd", {"assembly.hex.gap": 10.0}, ["assembly.hex", "cells"]),
    ("gravity_one_component", {"gravity": [0.0]}, ["gravity", "at least 2"]),
    ("seed_negative", {"seed": -1}, ["seed", ">= 0"]),
    ("capacity_zero", {"contacts.capacity": 0}, ["contacts.capacity", ">= 1"]),
    ("safety_above_1", {"time.safety": 2.0}, ["time.safety", "<= 1"]),
    ("fracture_enum", {"bonds.fracture": "break"}, ["bonds.fracture", "grow"]),
    ("string_for_number", {"bonds.alpha": "0.5x"}, ["bonds.alpha", "'0.5x'", "number"]),
    ("poisson_half", {"bonds.poisson": 0.5}, ["bonds.poisson", "< 0.5"]),
    # an integral float where an integer is asked for: lowest: 6.0 used to crash in numpy
    ("lowest_float", {"drive": [{"select": {"lowest": 6.0}}]},
     ["drive[0].select.lowest = 6.0", "integer", "(6, not 6.0)"]),
    ("nx_float", {"assembly.hex.nx": 6.0}, ["assembly.hex.nx = 6.0", "integer"]),
    # unsorted snapshot times used to leave a snapshot of zeros
    ("snapshots_unsorted", {"output.snapshots": [2e-6, 1e-6]}, ["output.snapshots[1]", "increasing"]),
    # a table without shape: table used to be ignored for the default square pulse
    ("table_without_shape", {"drive": [{"select": {"lowest": 6}, "history": {
        "t": [0.0, 1e-6], "values": [[0, -1, 0], [0, 0, 0]]}}]}, ["drive[0].history.t", "shape: table"]),
    ("table_velocity_absurd", {"drive": [{"select": {"lowest": 6}, "history": {
        "shape": "table", "t": [0.0, 1e-6], "values": [[0, -1e5, 0], [0, 0, 0]]}}]},
     ["drive[0].history.values[0][1]", ">= -10000"]),
    ("table_omega_absurd", {"drive": [{"select": {"lowest": 6}, "history": {
        "shape": "table", "t": [0.0, 1e-6], "values": [[0, -1, 0], [0, 0, 1e9]]}}]},
     ["drive[0].history.values[1][2]", "<= 1e+08"]),
    ("drive_sets_overlap", {"drive": [{"select": {"lowest": 6}}, {"select": {"lowest": 3}}]},
     ["drive[set1].select = {'lowest': 3}", "discs 0, 1, 2", "already in drive[set0]"]),
    ("rayleigh_frequency_tiny", {"damping": {"type": "rayleigh", "frequency": 1e-30}},
     ["damping.frequency = 1e-30", "critical step"]),
    ("drive_names_repeated", {"drive": [{"name": "base", "select": {"lowest": 3}},
                                        {"name": "base", "select": {"ids": [40]}}]},
     ["drive[1].name = 'base'", "drive[0] is already called so"]),
    ("drive_name_repeats_a_default", {"drive": [{"select": {"lowest": 3}},
                                                {"name": "set0", "select": {"ids": [40]}}]},
     ["drive[1].name = 'set0'", "drive[0]"]),
]


def _files(folder):
    return sorted(p.name for p in Path(folder).iterdir())


def _check_refused(capsys, folder, out, before, status, code, words):
    err = capsys.readouterr().err
    assert status == code, err
    for w in words:
        assert w in err, (w, err)
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(err.strip().splitlines()) == 1, err               # one paragraph
    assert _files(folder) == before                               # nothing new, no temp file
    assert out.read_bytes() == OLD                                # the earlier result survived


@pytest.fixture
def workdir(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "run.nc").write_bytes(OLD)
    return tmp_path


def _dem(workdir, cfg_text, *extra, command="run"):
    from dem.cli import main
    p = workdir / "cfg.yaml"
    p.write_text(cfg_text)
    out = workdir / "out" / "run.nc"
    before = _files(out.parent)
    args = [command, str(p), *extra]
    if command in ("run", "homogenise"):
        args += ["-o", str(out), "--force"]
    return main(args), out, before


@pytest.mark.parametrize("patch, words", [c[1:] for c in DEM_CASES], ids=[c[0] for c in DEM_CASES])
def test_dem_config_refused(workdir, capsys, patch, words):
    status, out, before = _dem(workdir, yaml.safe_dump(_patch(HEX, patch)))
    _check_refused(capsys, out.parent, out, before, status, 2, words)


# --- config files and --set ----------------------------------------------------------------
FILE_CASES = [
    ("duplicate_key", "bonds:\n  alpha: 0.5\n  alpha: 0.7\n", [], ["cfg.yaml", "line 3", "duplicate key 'alpha'"]),
    ("empty_file", "", [], ["cfg.yaml", "is empty"]),
    ("comments_only", "# nothing here\n", [], ["cfg.yaml", "is empty"]),
    ("yaml_syntax", "bonds: {alpha: 0.5\n", [], ["cfg.yaml", "not valid YAML"]),
    ("top_level_list", "- 1\n- 2\n", [], ["cfg.yaml", "mapping", "list"]),
    ("unsafe_tag", "name: !!python/object/apply:os.system ['true']\n", [], ["cfg.yaml", "not valid YAML"]),
    ("include_missing", "include: nowhere.yaml\n", [], ["nowhere.yaml", "does not exist"]),
    ("include_not_a_name", "include: 3\n", [], ["include = 3", "file name"]),
    ("set_unknown_path", yaml.safe_dump(HEX), ["--set", "bonds.alhpa=0.5"], ["bonds.alhpa", "'alpha'"]),
    ("set_bad_value", yaml.safe_dump(HEX), ["--set", "bonds.alpha=abc"], ["bonds.alpha", "'abc'", "number"]),
    ("set_no_equals", yaml.safe_dump(HEX), ["--set", "bonds.alpha"], ["bonds.alpha", "dotted.path=value"]),
    ("set_index_out_of_range", yaml.safe_dump(HEX), ["--set", "drive.4.name=x"], ["drive.4.name", "index 4"]),
    ("set_nan", yaml.safe_dump(HEX), ["--set", "bonds.alpha=.nan"], ["bonds.alpha", "finite"]),
]


@pytest.mark.parametrize("text, extra, words", [c[1:] for c in FILE_CASES], ids=[c[0] for c in FILE_CASES])
def test_dem_config_file_refused(workdir, capsys, text, extra, words):
    status, out, before = _dem(workdir, text, *extra)
    _check_refused(capsys, out.parent, out, before, status, 2, words)


def test_missing_directory_and_binary_config(workdir, capsys):
    from dem.cli import main
    out = workdir / "out" / "run.nc"
    before = _files(out.parent)
    (workdir / "bin.yaml").write_bytes(b"\xff\xfe\x00bonds")
    for cfg, words in ((workdir / "nope.yaml", ["nope.yaml", "does not exist"]),
                       (workdir / "out", ["out", "is a directory"]),
                       (workdir / "bin.yaml", ["bin.yaml", "UTF-8"])):
        status = main(["run", str(cfg), "-o", str(out), "--force"])
        _check_refused(capsys, out.parent, out, before, status, 2, words)


def test_include_loop(workdir, capsys):
    (workdir / "a.yaml").write_text("include: cfg.yaml\n")
    status, out, before = _dem(workdir, "include: a.yaml\n")
    _check_refused(capsys, out.parent, out, before, status, 2, ["include loop", "a.yaml"])


# --- the assembly CSV --------------------------------------------------------------------------
CSV_CASES = [
    ("missing_file", None, ["assembly.csv.path", "a.csv", "no such file"]),
    ("directory", "DIR", ["assembly.csv.path", "is a directory"]),
    ("empty", "", ["assembly.csv.path", "no header row"]),
    ("header_only", "x,y,radius\n", ["assembly.csv.path", "no data rows"]),
    ("missing_column", "x,y\n0,0\n", ["assembly.csv.path", "missing column 'radius'"]),
    ("non_numeric", "x,y,radius\n0,abc,1e-3\n", ["line 2, column 'y'", "'abc' is not a number"]),
    ("nan_cell", "x,y,radius\n0,nan,1e-3\n", ["line 2, column 'y'", "not finite"]),
    ("inf_cell", "x,y,radius\n0,1e-3,inf\n", ["line 2, column 'radius'", "not finite"]),
    ("radius_zero", CSV_OK + "9e-3,1e-3,0\n", ["line 6, column 'radius'", "positive"]),
    ("radius_negative", CSV_OK + "9e-3,1e-3,-1e-3\n", ["line 6, column 'radius'", "positive"]),
    ("overlap", CSV_OK + "2e-3,1e-3,1e-3\n", ["overlapping discs on lines", "must not overlap"]),
    ("duplicate_disc", CSV_OK + "1e-3,1e-3,1e-3\n", ["duplicate discs on lines 2 and 6"]),
    ("truncated_row", CSV_OK + "9e-3,1e-3\n", ["line 6: 2 values", "3 columns"]),
    ("long_row", CSV_OK + "9e-3,1e-3,1e-3,5\n", ["line 6: 4 values"]),
    ("extra_column", "x,y,radius,colour\n0,0,1e-3,red\n", ["unknown column 'colour'", "allowed columns"]),
    ("duplicate_column", "x,y,radius,x\n0,0,1e-3,0\n", ["duplicate column", "'x'"]),
    ("semicolons", "x;y;radius\n0;0;1e-3\n", ["assembly.csv.path", "';'", "commas"]),
    ("vx_without_vy", "x,y,radius,vx\n0,0,1e-3,1\n", ["missing column 'vy'"]),
    ("bad_width_comment", "# width = wide\n" + CSV_OK, ["line 1", "width = 'wide'"]),
    ("width_too_small", "# width = 1e-3\n" + CSV_OK, ["width = 0.001", "four times"]),
    ("binary", b"\x89PNG\r\n\x1a\n\x00\x00", ["assembly.csv.path", "UTF-8"]),
]


@pytest.mark.parametrize("content, words", [c[1:] for c in CSV_CASES], ids=[c[0] for c in CSV_CASES])
def test_assembly_csv_refused(workdir, capsys, content, words):
    target = workdir / "a.csv"
    if content == "DIR":
        target.mkdir()
    elif isinstance(content, bytes):
        target.write_bytes(content)
    elif content is not None:
        target.write_text(content)
    cfg = _patch(HEX, {"assembly": {"source": "csv", "csv": {"path": "a.csv"}},
                       "drive": [{"select": {"lowest": 1}}]})
    status, out, before = _dem(workdir, yaml.safe_dump(cfg))
    _check_refused(capsys, out.parent, out, before, status, 2, words)


def test_csv_with_byte_order_mark_is_read(tmp_path):
    from dem.assembly import read_csv
    p = tmp_path / "bom.csv"
    p.write_bytes(b"\xef\xbb\xbf" + CSV_OK.encode())
    assert read_csv(p).n == 4


def test_homogenise_refuses_like_run(workdir, capsys):
    status, out, before = _dem(workdir, yaml.safe_dump(_patch(HEX, {"bonds.alpha": 0.0})),
                               command="homogenise")
    _check_refused(capsys, out.parent, out, before, status, 2, ["bonds.alpha", ">= 1e-06"])


# --- output targets ----------------------------------------------------------------------------
def test_existing_output_without_force(workdir, capsys):
    from dem.cli import main
    (workdir / "cfg.yaml").write_text(yaml.safe_dump(HEX))
    out = workdir / "out" / "run.nc"
    before = _files(out.parent)
    status = main(["run", str(workdir / "cfg.yaml"), "-o", str(out)])
    _check_refused(capsys, out.parent, out, before, status, 2, [str(out), "exists", "--force"])


@pytest.mark.parametrize("target, words", [
    ("out", ["is a directory", "run.nc"]),
    ("missing/run.nc", ["missing", "does not exist"]),
])
def test_output_target_refused_before_running(workdir, capsys, target, words):
    from dem.cli import main
    (workdir / "cfg.yaml").write_text(yaml.safe_dump(HEX))
    before = _files(workdir / "out")
    status = main(["run", str(workdir / "cfg.yaml"), "-o", str(workdir / target), "--force"])
    out = workdir / "out" / "run.nc"
    _check_refused(capsys, out.parent, out, before, status, 2, words)


# --- the FEM config ----------------------------------------------------------------------------
FEM_CASES = [
    ("h_negative", {"mesh.h": -1e-3}, [], ["mesh.h = -0.001"]),
    ("h_nan", {"mesh.h": NAN}, [], ["mesh.h", "finite"]),
    ("material_missing", {"material": DELETE}, [], ["material", "required"]),
    ("material_two_sets", {"material": {"rho": 2400.0, "E": 2e10, "nu": 0.2, "mu": 1e9}}, [], ["material", "exactly one of"]),
    ("E_inf", {"material": {"rho": 2400.0, "E": INF, "nu": 0.18}}, [], ["material.E", "finite"]),
    ("unknown_key", {"mesh.size": 1e-3}, [], ["mesh.size", "allowed fields"]),
    ("interval_above_t_end", {"output": {"interval": 1.0}}, [], ["output.interval", "time.t_end"]),
    ("empty_bands", {"regions": {"bands": []}}, [], ["regions.bands", "at least 1"]),
    ("band_without_node", {"regions": {"bands": [[5.1e-3, 5.2e-3]]}}, [], ["regions.bands[0]", "mesh node"]),
    ("rollers_with_vx", {"drive": {"velocity": [1.0, -10.0]}}, [], ["drive.velocity", "rollers"]),
    ("set_unknown", {}, ["--set", "mesh.size=1"], ["mesh.size", "allowed keys there are ['h']"]),
    ("dt_above_critical", {"time": {"t_end": 2e-6, "dt": 1e-3}}, [], ["time.dt = 0.001", "dt_crit"]),
    ("E_absurd", {"material": {"rho": 2400.0, "E": 1e300, "nu": 0.18}}, [], ["material.E", "<= 1e+13"]),
    ("steps_absurd", {"time": {"t_end": 1e5}}, [], ["time.t_end", "steps", "c_p"]),
    ("records_absurd", {"mesh.h": 1e-5, "snapshots": {"times": [k * 1e-10 for k in range(20000)]}}, [],
     ["snapshots.times", "20000 times", "GB"]),
    # a given time step counts in the step budget (1e-300 used to crash allocating the records)
    ("dt_absurd", {"time": {"t_end": 2e-6, "dt": 1e-300}}, [], ["time.dt = 1e-300", "steps"]),
    # velocities are bounded as in the DEM (1e300 used to overflow into a NaN result, exit 0)
    ("velocity_absurd", {"drive": {"velocity": [0.0, -1e300]}}, [], ["drive.velocity[1]", ">= -10000"]),
    ("table_velocity_absurd", {"drive": {"shape": "table", "t": [0.0, 1e-6],
                                         "values": [[0, -1e300, 0], [0, 0, 0]]}}, [],
     ["drive.values[0][1]", ">= -10000"]),
    ("table_without_shape", {"drive": {"t": [0.0, 1e-6], "values": [[0, -1, 0], [0, 0, 0]]}}, [],
     ["drive.t", "shape: table"]),
    ("regions_n_float", {"regions": {"n": 3.0}}, [], ["regions.n = 3.0", "integer"]),
]


@pytest.mark.parametrize("patch, extra, words", [c[1:] for c in FEM_CASES], ids=[c[0] for c in FEM_CASES])
def test_fem_config_refused(workdir, capsys, patch, extra, words):
    from continuum.cli import main
    p = workdir / "fem.yaml"
    p.write_text(yaml.safe_dump(_patch(FEM, patch)))
    out = workdir / "out" / "run.nc"
    before = _files(out.parent)
    status = main(["run", str(p), "-o", str(out), "--force", "-q", *extra])
    _check_refused(capsys, out.parent, out, before, status, 2, words)


@pytest.mark.parametrize("text, words", [
    ("material: {rho: 2400, E: 2e10, nu: 0.18}\nmesh: {h: 1e-3}\nmesh: {h: 2e-3}\n", ["fem.yaml", "duplicate key 'mesh'"]),
    ("", ["fem.yaml", "is empty"]),
], ids=["duplicate_key", "empty_file"])
def test_fem_config_file_refused(workdir, capsys, text, words):
    from continuum.cli import main
    p = workdir / "fem.yaml"
    p.write_text(text)
    out = workdir / "out" / "run.nc"
    before = _files(out.parent)
    status = main(["run", str(p), "-o", str(out), "--force", "-q"])
    _check_refused(capsys, out.parent, out, before, status, 2, words)


# --- the workflow config (the loader and schema that the Snakefile applies) --------------------
WF_SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
WF = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
WF_CASES = [
    ("no_seeds", {"seeds": []}, ["seeds", "at least 1"]),
    ("negative_seed", {"seeds": [-1]}, ["seeds[0]", ">= 0"]),
    ("repeated_seed", {"seeds": [1, 1]}, ["seeds", "repeated"]),
    ("estimator_enum", {"estimator": "fastest"}, ["estimator", "fastest"]),
    ("figure_enum", {"figures": [5]}, ["figures[0]", "5"]),
    ("unknown_key", {"seed": [0]}, ["seed", "allowed fields"]),
    ("results_missing", {"results": DELETE}, ["results", "required"]),
    ("mesh_size_nan", {"continuum": {"enabled": True, "mesh_size": NAN}}, ["continuum.mesh_size", "finite"]),
    ("alpha_bounds_short", {"calibration": {"alpha_bounds": [0.5]}}, ["calibration.alpha_bounds", "at least 2"]),
]


@pytest.mark.parametrize("patch, words", [c[1:] for c in WF_CASES], ids=[c[0] for c in WF_CASES])
def test_workflow_config_refused(tmp_path, patch, words):
    p = tmp_path / "study.yaml"
    p.write_text(yaml.safe_dump(_patch(WF, patch)))
    with pytest.raises(ConfigError) as exc:
        C.validate(C.with_includes(C.load_file(p), [p]), WF_SCHEMA)
    for w in words:
        assert w in str(exc.value), (w, str(exc.value))


def test_workflow_config_duplicate_key(tmp_path):
    p = tmp_path / "study.yaml"
    p.write_text((ROOT / "config" / "config.yaml").read_text() + "seeds: [9]\n")
    with pytest.raises(ConfigError, match=r"study.yaml, line \d+.*duplicate key 'seeds'"):
        C.load_file(p)


# --- warnings: accepted, printed and recorded -------------------------------------------------
def test_empty_probe_band_is_warned_and_recorded(workdir, capsys):
    import json
    from common.io import read_netcdf
    from dem.cli import main
    cfg = _patch(HEX, {"output.regions": {"bands": [[0.0, 2e-3], [0.5, 0.6]]}})
    (workdir / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    out = workdir / "new.nc"
    assert main(["run", str(workdir / "cfg.yaml"), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning: output.regions: probe region 2 = [0.5, 0.6] m holds no disc centre" in err
    assert "lies outside them" in err and "Traceback" not in err
    ds = read_netcdf(out)
    assert json.loads(ds.attrs["warnings"]) == [line.split("warning: ", 1)[1]
                                                for line in err.splitlines() if "warning:" in line]
    assert ds["vy"].isnull().all(dim="time").values.tolist() == [False, True]


@pytest.mark.parametrize("bonds, why", [
    ({"pairs": []}, "bonds.pairs is empty"),
    ({"cutoff_gap": 1e-6}, "no surface gap is below bonds.cutoff_gap = 1e-06 m; the smallest is 0.0001 m"),
])
def test_an_assembly_that_cannot_interact_is_warned_and_recorded(workdir, capsys, bonds, why):
    # no bonds and no contacts, with a given step (without one it is refused: nothing is
    # stiff): accepted (a free-flight check is a valid run), but said
    import json
    from common.io import read_netcdf
    from dem.cli import main
    cfg = _patch(HEX, {"bonds": {**HEX["bonds"], **bonds}, "contacts.enabled": False,
                       "time.dt": 1e-7})
    (workdir / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    out = workdir / "free.nc"
    assert main(["run", str(workdir / "cfg.yaml"), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning: bonds: the assembly of 48 discs has no bonds" in err and f"({why})" in err
    assert "discs do not interact" in err
    assert any("has no bonds" in w for w in json.loads(read_netcdf(out).attrs["warnings"]))
    # with contacts on (the default): an explicitly unbonded packing is a granular run (no
    # warning); a cutoff that bonds nothing is said, with the smallest gap
    cfg["contacts"] = {"enabled": True}
    (workdir / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    assert main(["run", str(workdir / "cfg.yaml"), "-o", str(workdir / "granular.nc")]) == 0
    err = capsys.readouterr().err
    if "pairs" in bonds:
        assert "has no bonds" not in err
    else:
        assert f"has no bonds ({why}): its discs interact only where they touch" in err
