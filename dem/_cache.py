"""numba's compile cache, in a folder keyed by every source file the kernels can compile in.

numba checks a cached kernel against its own file only (its source stamp and the hash of its
bytecode), but a kernel's compiled code also holds every njit function it calls, inlined or
linked, from other files: ``integrate.run_steps`` holds ``geometry.min_image``,
``twin.block_of`` (``inline="always"``), the bond laws and the contact passes. An edit to
``dem/geometry.py`` alone therefore left the cached ``run_steps`` running the old helper.

Here the cache lives in ``<base>/dem-<key>/``, where ``key`` hashes the bytes of every
``dem/**/*.py`` (numba compiles in every njit function a kernel calls and freezes every global
constant it reads; the kernels take neither from outside ``dem/``, numpy and math, as
tests/test_compile_cache.py checks), the installed numba, llvmlite and numpy versions and
the Python version. Any edit to any of those files, or an upgrade, selects a fresh folder, so
no cached code compiled from other sources can be loaded. numba's own index still keys each
entry by signature and by CPU (name and features, ``NUMBA_CPU_NAME`` included), so one folder
serves several CPUs and compile targets.

``<base>`` is the user's ``NUMBA_CACHE_DIR`` if set (and writable); otherwise
``.numba_cache/`` beside ``dem/`` (the repository root) when that is writable and not an
installed ``site-packages``; otherwise ``$XDG_CACHE_HOME/bondwave/numba`` (``~/.cache/...``);
last, the temporary directory. The keyed folder is exported as ``NUMBA_CACHE_DIR``, so child
processes use it too (a child recognises a ``dem-<key>`` folder as this module's and keys
under its parent).

Pruning: when a new keyed folder is made, sibling ``dem-*`` folders unused for more than
``STALE_S`` are deleted, but the ``KEEP`` most recently used (the new one among them) are
kept. "Used" is the folder's mtime, refreshed at every import of ``dem``.

This module must run before any ``@njit(cache=True)`` decorator of ``dem`` (numba picks a
function's cache folder when it is decorated): ``dem/__init__.py`` calls :func:`configure`.
It imports nothing heavy (not numba, unless numba is already loaded).
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent
NAME = re.compile(r"^dem-[0-9a-f]{16}$")
KEEP = 4                 # keyed folders never pruned: the most recently used ones
STALE_S = 3600.0         # a folder unused for longer than this (s) may be pruned

_VERSION_FILES = {"numba": "_version.py", "llvmlite": "_version.py", "numpy": "version.py"}


def sources(package: Path = PACKAGE) -> list[Path]:
    """Every Python file of the package (the ones its kernels can compile in), sorted."""
    return sorted(p for p in package.rglob("*.py") if "__pycache__" not in p.parts)


def _versions() -> bytes:
    """The Python version and the installed numba, llvmlite and numpy version files' bytes,
    read without importing those packages."""
    out = [sys.version.encode(), sys.implementation.cache_tag.encode()]
    for name, fname in _VERSION_FILES.items():
        spec = importlib.util.find_spec(name)
        origin = spec.origin if spec is not None and spec.origin else ""
        out.append(f"{name}:{origin}".encode())
        f = Path(origin).parent / fname if origin else None
        if f is not None and f.is_file():
            out.append(f.read_bytes())
    return b"\0".join(out)


def key(package: Path = PACKAGE) -> str:
    """16 hex digits of the SHA-256 of the package's sources (names and bytes) and versions."""
    h = hashlib.sha256(_versions())
    for p in sources(package):
        h.update(b"\0" + p.relative_to(package).as_posix().encode() + b"\0")
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def _writable(d: Path) -> bool:
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(d, os.W_OK | os.X_OK)


def bases(package: Path = PACKAGE, environ=os.environ) -> list[Path]:
    """Candidate parents of the keyed folder, in order of preference (the first writable one
    is used: were none, numba would fall back to the unkeyed ``__pycache__``)."""
    out = []
    user = environ.get("NUMBA_CACHE_DIR", "")
    if user:
        p = Path(user).expanduser()
        if NAME.match(p.name):          # a keyed folder set by this module (in a parent process)
            p = p.parent
        out.append(p)
    else:
        root = package.parent
        installed = any(part in ("site-packages", "dist-packages") for part in root.parts)
        if not installed and os.access(root, os.W_OK):
            out.append(root / ".numba_cache")
    xdg = environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    out.append(Path(xdg) / "bondwave" / "numba")
    uid = os.getuid() if hasattr(os, "getuid") else "user"
    out.append(Path(tempfile.gettempdir()) / f"bondwave-numba-{uid}")
    return out


def prune(base: Path, current: Path, keep: int = KEEP, stale_s: float = STALE_S) -> list[Path]:
    """Delete base's dem-* folders but ``current``, the ``keep`` most recently used and any
    used within ``stale_s``; return the deleted ones. Errors are ignored (another process may
    be pruning too)."""
    try:
        found = [p for p in base.iterdir() if NAME.match(p.name) and p != current and p.is_dir()]
        used = sorted(((p.stat().st_mtime, p) for p in found), reverse=True)
    except OSError:
        return []
    now = time.time()
    gone = []
    for t, p in used[max(keep - 1, 0):]:
        if now - t <= stale_s:
            continue
        doomed = p.with_name(f".{p.name}.deleting-{os.getpid()}")
        try:
            p.rename(doomed)         # atomically out of use, then removed
        except OSError:
            continue
        shutil.rmtree(doomed, ignore_errors=True)
        gone.append(p)
    return gone


def configure(package: Path = PACKAGE, environ=os.environ) -> Path:
    """Point numba's cache at the keyed folder (made if needed): ``environ``'s NUMBA_CACHE_DIR,
    and numba's config if numba is loaded and ``environ`` is the process's; return it."""
    k = "dem-" + key(package)
    folder = None
    for base in bases(package, environ):
        cand = base / k
        new = not cand.exists()
        if _writable(cand):
            folder = cand
            break
    if folder is None:               # not even the temporary directory is writable
        import warnings
        tried = ", ".join(map(str, bases(package, environ)))
        warnings.warn(f"no writable folder for numba's cache (tried {tried}): "
                      "numba falls back to its own, unkeyed cache, which can run stale code "
                      "after an edit of dem/; set NUMBA_CACHE_DIR to a writable folder",
                      RuntimeWarning, stacklevel=2)
        folder = cand
        new = False
    try:
        os.utime(folder)             # "used now", for pruning
    except OSError:
        pass
    environ["NUMBA_CACHE_DIR"] = str(folder)
    if environ is os.environ and "numba" in sys.modules:   # numba read its config at import
        from numba.core import config
        config.CACHE_DIR = str(folder)
        seen = getattr(getattr(config, "_env_reloader", None), "old_environ", None)
        if isinstance(seen, dict):   # so that the next compile's reload_config() does not take
            seen["NUMBA_CACHE_DIR"] = str(folder)   # this change for a reason to re-read all
        else:                        # (and undo settings made in numba.config directly)
            config.reload_config()
    if new:
        prune(folder.parent, folder)
    return folder
