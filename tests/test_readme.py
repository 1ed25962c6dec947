"""The README's Python example runs as written (scikit-fem style: examples are tests)."""
import re
from pathlib import Path

import matplotlib

ROOT = Path(__file__).resolve().parent.parent


def test_readme_python_blocks_run(monkeypatch):
    matplotlib.use("Agg")
    monkeypatch.chdir(ROOT)
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
    assert blocks
    for code in blocks:
        ns = {}
        exec(compile(code, "README.md", "exec"), ns)
    assert ns["moduli"]["M"] > 0
    assert float(ns["fem"]["vy"].max()) > 0 or float(ns["fem"]["vy"].min()) < 0
    assert set(ns["speeds"]) >= {"resonance", "cycle_count"}
