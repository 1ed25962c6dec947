"""Property-based tests (hypothesis): any mutation of a valid config or assembly file is
either accepted (and a tiny run works) or refused with a named error; never a traceback,
never a hang."""
import string

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from common import config as C
from common.errors import ConfigError
from dem import config as dcfg
from dem.assembly import read_csv

HEX = {"assembly": {"source": "hex", "hex": {"nx": 4, "ny": 3, "radius": 1.0e-3, "gap": 1.0e-4}},
       "bonds": {"cutoff_gap": 2.0e-4}, "drive": [{"select": {"lowest": 4}}],
       "time": {"t_end": 1.0e-6}, "output": {"interval": 5.0e-7, "progress": False}}
CSV = ("# width = 8e-3\nx,y,radius,vx,vy,omega\n1e-3,1e-3,1e-3,0,0,0\n3.2e-3,1e-3,1e-3,0,0,0\n"
       "5.4e-3,1e-3,1e-3,0,0,0\n2.1e-3,3e-3,1e-3,0,0,0\n")
FAST = settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck),
                derandomize=True)


def _leaf_paths(sch, root, prefix=""):
    s = C._deref(sch, root)
    if s.get("properties"):
        for k, sub in s["properties"].items():
            yield from _leaf_paths(sub, root, f"{prefix}.{k}" if prefix else k)
    else:
        yield prefix


PATHS = sorted(p for p in _leaf_paths(dcfg.schema(), dcfg.schema())
               if p not in ("include", "assembly.csv.path")) + [
    "drive.0.select.lowest", "drive.0.select.y_below", "drive.0.select.ids", "drive.0.components",
    "drive.0.history.shape", "drive.0.history.duration", "drive.0.history.velocity",
    "drive.0.history.t", "bonds.pairs", "bogus", "bonds.bogus"]

HOSTILE = st.one_of(
    st.none(), st.booleans(), st.integers(-10 ** 20, 10 ** 20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, 0.5, 1.0, 2.0, -1.0, 1e-6, 3e-3]),
    st.text(max_size=8),
    st.lists(st.one_of(st.integers(-3, 60), st.floats(-1e-2, 1e-2), st.text(max_size=2)), max_size=4),
    st.lists(st.lists(st.integers(-2, 14), min_size=0, max_size=3), max_size=3),
    st.dictionaries(st.sampled_from(["lowest", "ids", "y_below", "x", "n"]),
                    st.one_of(st.integers(-2, 20), st.floats(-1, 1)), max_size=2),
)


@pytest.fixture(scope="module")
def cap_steps():
    """A run of more than 20 000 steps counts as absurd here, so that an accepted mutation
    (say t_end = 1 s) is refused by name instead of running for minutes."""
    saved = dcfg.MAX_STEPS
    dcfg.MAX_STEPS = 20_000
    yield
    dcfg.MAX_STEPS = saved


@FAST
@given(mutations=st.lists(st.tuples(st.sampled_from(PATHS), HOSTILE), min_size=1, max_size=3))
def test_mutated_dem_config_runs_or_is_refused_by_name(tmp_path_factory, capsys, cap_steps, mutations):
    from dem.cli import main
    folder = tmp_path_factory.mktemp("mut")
    cfg = yaml.safe_load(yaml.safe_dump(HEX))
    for path, value in mutations:
        try:
            C.set_dotted(cfg, path, value)
        except ConfigError:
            pass                              # e.g. an index into a list that is now a scalar
    p = folder / "cfg.yaml"
    p.write_text(yaml.safe_dump(cfg))
    out = folder / "run.nc"
    status = main(["run", str(p), "-o", str(out), "-q"])
    err = capsys.readouterr().err
    assert status in (0, 1, 2), err
    assert "Traceback" not in err and "internal error" not in err, (cfg, err)
    lines = [x for x in err.strip().splitlines() if not x.startswith("python -m dem: warning: ")]
    if status:
        assert len(lines) == 1 and lines[0].startswith("python -m dem: error: "), err
        assert not out.exists() and [q.name for q in folder.iterdir()] == ["cfg.yaml"]
    else:
        assert out.exists()


@FAST
@given(data=st.data())
def test_mutated_yaml_text_loads_or_is_refused_by_name(tmp_path_factory, data):
    text = yaml.safe_dump(HEX)
    for _ in range(data.draw(st.integers(1, 4))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 6)))
        text = text[:i] + data.draw(st.text(alphabet=string.printable + "\u00e9\ufeff", max_size=5)) + text[j:]
    p = tmp_path_factory.mktemp("yaml") / "cfg.yaml"
    p.write_text(text)
    try:
        cfg = dcfg.load(p)
    except ConfigError as exc:
        assert str(exc)
    else:
        assert dcfg.resolve(cfg) == cfg


@settings(max_examples=300, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
@given(data=st.data())
def test_mutated_csv_reads_or_is_refused_by_name(tmp_path_factory, data):
    text = CSV
    for _ in range(data.draw(st.integers(1, 4))):
        i = data.draw(st.integers(0, len(text)))
        j = data.draw(st.integers(i, min(len(text), i + 8)))
        text = text[:i] + data.draw(st.text(alphabet="0123456789.,;-+e#\n xyradiusnaf\ufeff", max_size=6)) + text[j:]
    p = tmp_path_factory.mktemp("csv") / "a.csv"
    p.write_text(text)
    try:
        a = read_csv(p)
    except ConfigError as exc:
        assert str(exc).startswith(f"assembly.csv.path = {str(p)!r}: ")
    else:
        assert a.n >= 1 and (a.radius > 0).all()


FEM = {"material": {"rho": 2400.0, "E": 20.0e9, "nu": 0.18}, "geometry": {"W": 4e-3, "L": 8e-3},
       "mesh": {"h": 1e-3}, "time": {"t_end": 2e-6}}


@FAST
@given(mutations=st.lists(st.tuples(st.sampled_from(
    ["material.rho", "material.E", "material.nu", "material.mu", "geometry.W", "geometry.L",
     "mesh.h", "time.t_end", "time.dt", "time.safety", "output.interval", "regions.n",
     "regions.bands", "drive.shape", "drive.velocity", "drive.duration", "snapshots.times",
     "boundary.lateral", "bogus"]), HOSTILE), min_size=1, max_size=3))
def test_mutated_fem_config_resolves_or_is_refused_by_name(mutations):
    from continuum import config as fcfg
    cfg = yaml.safe_load(yaml.safe_dump(FEM))
    for path, value in mutations:
        try:
            C.set_dotted(cfg, path, value)
        except ConfigError:
            pass
    try:
        out = fcfg.resolve(cfg)
    except ConfigError as exc:
        assert str(exc)
    else:
        assert fcfg.resolve({k: v for k, v in out.items() if k != "material_derived"}) == out
