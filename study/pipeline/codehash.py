"""Content hashes of the code of one layer that ignore docstrings, comments and formatting.

The workflow passes them to rules as ``params`` (Snakemake reruns a job whose params changed),
instead of listing the package files as inputs (whose modification time changes with any edit):
editing the FEM then reruns only the FEM rules, and a docstring edit in an estimator reruns
nothing.
"""
from __future__ import annotations

import ast
import hashlib
import json
from pathlib import Path


def _strip_docstrings(tree):
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
                    and isinstance(body[0].value.value, str):
                node.body = body[1:] or [ast.Pass()]
    return tree


def file_digest(path) -> str:
    """sha256 of a file's meaning: the AST without docstrings (Python), the parsed data (JSON/YAML)."""
    path = Path(path)
    text = path.read_text()
    if path.suffix == ".py":
        canon = ast.dump(_strip_docstrings(ast.parse(text)), annotate_fields=False)
    elif path.suffix == ".json":
        canon = json.dumps(json.loads(text), sort_keys=True)
    elif path.suffix in (".yaml", ".yml"):
        import yaml
        canon = json.dumps(yaml.safe_load(text), sort_keys=True, default=str)
    else:
        canon = text
    return hashlib.sha256(canon.encode()).hexdigest()


def layer_hash(root, patterns, exclude=()) -> str:
    """One short hash of every file matching ``patterns`` (globs relative to ``root``), except
    the relative paths in ``exclude``."""
    root = Path(root)
    files = sorted({p for pat in patterns for p in root.glob(pat)
                    if p.is_file() and str(p.relative_to(root)) not in exclude})
    h = hashlib.sha256()
    for p in files:
        h.update(str(p.relative_to(root)).encode())
        h.update(file_digest(p).encode())
    return h.hexdigest()[:16]
