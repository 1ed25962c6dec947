"""numba's cache cannot run stale code: it lives in a folder keyed by every dem/ source file.

numba checks a cached kernel against its own file only, while the kernel's compiled code holds
the helpers it calls from other files. The end-to-end test edits ``geometry.min_image`` in a
copy of the package and shows that the next process runs the new code, where numba's own
(unkeyed) cache, used on the same copy, still runs the old one.
"""
import ast
import importlib
import inspect
import json
import os
import pkgutil
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

import dem
from dem import _cache

ROOT = Path(__file__).resolve().parent.parent

# The smallest kernel that compiles in a helper from another file: contacts._top_two calls
# geometry.min_image (and inlines contacts._push). One disc 0.9 m from its reference in a
# 1 m period: min_image(0.9, 1) = -0.1, so d1 = 0.01; after the edit below it is 1.21.
PROBE = r"""
import json, sys, types
if sys.argv[1] == "unkeyed":       # numba's cache as it was: dem/__pycache__, unkeyed
    sys.modules["dem._cache"] = types.SimpleNamespace(configure=lambda: None)
import numpy as np
import dem
from dem import contacts
d1, _ = contacts._top_two(np.array([[0.9, 0.0]]), np.zeros((1, 2)), 1.0, 0, 1)
print(json.dumps({"d1": d1, "hits": sum(contacts._top_two._cache_hits.values()),
                  "file": dem.__file__, "cache": str(getattr(dem, "CACHE_DIR", ""))}))
"""
EDIT = ("        dx -= width * math.floor(dx / width + 0.5)",
        "        dx -= 2.0 * width * math.floor(dx / width + 0.5)")
OLD, NEW = 0.01, 1.21


def _probe(copy: Path, mode: str, cache: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PYTHONPATH"] = str(copy)
    if mode == "keyed":
        env["NUMBA_CACHE_DIR"] = str(cache)
    out = subprocess.run([sys.executable, "-c", PROBE, mode], cwd=copy, env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert Path(res["file"]).resolve() == (copy / "dem" / "__init__.py").resolve()
    return res


def test_an_edited_helper_in_another_file_is_compiled_afresh(tmp_path):
    copy = tmp_path / "pkg"
    for pkg in ("dem", "common"):
        shutil.copytree(ROOT / pkg, copy / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "nc"
    t0 = time.perf_counter()

    assert _probe(copy, "unkeyed", cache)["d1"] == pytest.approx(OLD)   # compiled, cached in-tree
    first = _probe(copy, "keyed", cache)
    assert first["d1"] == pytest.approx(OLD) and first["hits"] == 0
    again = _probe(copy, "keyed", cache)
    assert again["d1"] == pytest.approx(OLD) and again["hits"] == 1     # the cache is in use
    assert Path(again["cache"]).parent == cache                         # under the user's dir

    geo = copy / "dem" / "geometry.py"
    text = geo.read_text()
    assert text.count(EDIT[0]) == 1
    geo.write_text(text.replace(*EDIT))                                 # only geometry.py

    # the control: numba's own cache serves the old min_image inlined in the cached _top_two
    stale = _probe(copy, "unkeyed", cache)
    assert stale["hits"] == 1 and stale["d1"] == pytest.approx(OLD), (
        f"numba's unkeyed cache no longer serves stale code ({stale}): this test's control "
        "is gone, see docs/dem.md on the compile cache")
    fresh = _probe(copy, "keyed", cache)
    assert fresh["d1"] == pytest.approx(NEW) and fresh["hits"] == 0     # the new code ran
    assert fresh["cache"] != first["cache"]
    assert sorted(p.name for p in cache.iterdir()) == sorted(
        Path(r["cache"]).name for r in (first, fresh))
    print(f"5 probe processes in {time.perf_counter() - t0:.1f} s")


def test_the_key_follows_every_source_byte_and_nothing_else(tmp_path):
    pkg = tmp_path / "dem"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "sub" / "b.py").write_text("y = 2\n")
    (pkg / "notes.txt").write_text("not code")
    k0 = _cache.key(pkg)
    assert _cache.NAME.match("dem-" + k0)
    assert _cache.key(pkg) == k0
    (pkg / "notes.txt").write_text("changed")
    assert _cache.key(pkg) == k0
    (pkg / "sub" / "b.py").write_text("y = 3\n")                       # a nested file counts
    k1 = _cache.key(pkg)
    assert k1 != k0
    (pkg / "c.py").write_text("")                                       # so does a new one
    assert _cache.key(pkg) not in (k0, k1)
    assert [p.name for p in _cache.sources(pkg)] == ["a.py", "c.py", "b.py"]


def test_the_cache_folder_honours_numba_cache_dir_and_its_own_children(tmp_path):
    user = tmp_path / "mine"
    assert _cache.bases(environ={"NUMBA_CACHE_DIR": str(user)})[0] == user
    keyed = user / ("dem-" + "0" * 16)
    assert _cache.bases(environ={"NUMBA_CACHE_DIR": str(keyed)})[0] == user   # a child's
    default = _cache.bases(environ={})
    if os.access(ROOT, os.W_OK):                        # a writable checkout: in the tree
        assert default[0] == ROOT / ".numba_cache"
        default = default[1:]
    assert default[0] == Path.home() / ".cache" / "bondwave" / "numba"
    xdg = _cache.bases(environ={"XDG_CACHE_HOME": str(tmp_path)})
    assert xdg[-2] == tmp_path / "bondwave" / "numba"
    env = {"NUMBA_CACHE_DIR": str(user)}
    folder = _cache.configure(environ=env)
    assert folder.parent == user and folder.is_dir() and env["NUMBA_CACHE_DIR"] == str(folder)
    assert _cache.configure(environ=env) == folder      # inherited by a child: the same folder
    import numba
    assert numba.config.CACHE_DIR == str(dem.CACHE_DIR)  # this process's config untouched


def test_nowhere_writable_is_said(monkeypatch):
    monkeypatch.setattr(_cache, "_writable", lambda d: False)
    with pytest.warns(RuntimeWarning, match="no writable folder for numba's cache"):
        _cache.configure(environ={"NUMBA_CACHE_DIR": "/nonexistent/x"})


def test_this_process_caches_in_the_keyed_folder():
    import numba
    from dem import integrate
    assert dem.CACHE_DIR.name == "dem-" + _cache.key()
    assert numba.config.CACHE_DIR == str(dem.CACHE_DIR) == os.environ["NUMBA_CACHE_DIR"]
    path = Path(integrate.run_steps._cache._cache_path)
    assert dem.CACHE_DIR in path.parents


def test_numba_imported_first_takes_the_folder_and_keeps_its_settings(tmp_path):
    code = ("import numba, os\n"
            "numba.config.FULL_TRACEBACKS = 1\n"
            "import dem\n"
            "assert numba.config.CACHE_DIR == str(dem.CACHE_DIR) == os.environ['NUMBA_CACHE_DIR']\n"
            "assert numba.njit(lambda x: x + 1)(1) == 2\n"       # a compile reloads the config
            "assert numba.config.CACHE_DIR == str(dem.CACHE_DIR)\n"
            "assert numba.config.FULL_TRACEBACKS == 1\n"
            "print(dem.CACHE_DIR)\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT), NUMBA_CACHE_DIR=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert Path(out.stdout.strip()).parent == tmp_path


def test_prune_keeps_the_recent_and_the_recently_used(tmp_path):
    now = time.time()
    ages_h = [0.1, 5, 30, 48, 72, 100]
    names = [f"dem-{i:016x}" for i in range(len(ages_h))]
    for name, age in zip(names, ages_h):
        (tmp_path / name).mkdir()
        (tmp_path / name / "x.nbi").write_text("")
        os.utime(tmp_path / name, (now - age * 3600, now - age * 3600))
    (tmp_path / "other").mkdir()
    os.utime(tmp_path / "other", (now - 1e6, now - 1e6))
    current = tmp_path / ("dem-" + "f" * 16)
    current.mkdir()
    gone = _cache.prune(tmp_path, current, keep=3, stale_s=24 * 3600)
    # kept: the current one, the 2 most recent others (0.1 h, 5 h), and none older than 24 h
    assert sorted(p.name for p in gone) == names[2:]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names[:2] + ["other", current.name])
    gone = _cache.prune(tmp_path, current, keep=1, stale_s=3600)        # 5 h old: stale now
    assert [p.name for p in gone] == [names[1]]


def _names_in(fn):
    """Every name a function's code (nested code included) loads: globals and attributes."""
    names = set()
    stack = [fn.__code__]
    while stack:
        code = stack.pop()
        names.update(code.co_names)
        stack.extend(c for c in code.co_consts if inspect.iscode(c))
    return names


LIBRARIES = {"numpy", "math", "cmath", "numba"}   # compiled in by numba, versions in the key


def _imported_from_outside(path: Path) -> dict:
    """Names a module imports by ``from X import name`` with X outside dem/ and LIBRARIES."""
    out = {}
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            root = node.module.split(".")[0]
            if root not in LIBRARIES | {"dem", "__future__"}:
                out.update({a.asname or a.name: node.module for a in node.names})
    return out


def test_the_kernels_use_no_code_or_constant_from_outside_dem():
    """The key hashes dem/ only. numba compiles into a kernel every njit function it calls and
    freezes every global constant it reads, so each must come from dem/ (or numpy, math)."""
    from numba.core.registry import CPUDispatcher
    dem_dir = Path(dem.__file__).resolve().parent
    outside = []
    n = 0
    for info in pkgutil.iter_modules([str(dem_dir)]):
        path = dem_dir / f"{info.name}.py"
        if "njit" not in path.read_text():
            continue
        mod = importlib.import_module(f"dem.{info.name}")
        foreign = _imported_from_outside(path)
        for disp in [v for v in vars(mod).values() if isinstance(v, CPUDispatcher)]:
            n += 1
            g = disp.py_func.__globals__
            names = _names_in(disp.py_func)
            where = disp.py_func.__qualname__
            for name in names & g.keys():
                obj = g[name]
                if name in foreign:
                    outside.append(f"{where} uses {name} from {foreign[name]}")
                if inspect.ismodule(obj):
                    top = obj.__name__.split(".")[0]
                    if top not in LIBRARIES | {"dem"}:
                        outside.append(f"{where} uses the module {obj.__name__}")
                    cands = [getattr(obj, a, None) for a in names]
                else:
                    cands = [obj]
                for c in cands:
                    if isinstance(c, CPUDispatcher):
                        f = Path(inspect.getfile(c.py_func)).resolve()
                        if dem_dir not in f.parents:
                            outside.append(f"{where} calls {f}")
    assert n > 50
    assert not outside, outside
