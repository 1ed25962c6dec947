"""Every Python block of README.md and docs/*.md runs as written (scikit-fem style: examples are
tests). A block is a fence opened with ```python or ```py. The blocks of one page run in order in
one namespace, in a scratch folder that sees the repository's `config/` (and `results/`, when
`make run` has written it), so an example may write files. A block preceded by the line
`<!-- no-test: <reason> -->` is skipped (the reason must be given); one preceded by
`<!-- needs: <path> -->` runs only where that file exists (e.g. a results file of `make run`)."""
import os
import re
from pathlib import Path

import matplotlib
import pytest

ROOT = Path(__file__).resolve().parent.parent

# A fence line ```py or ```python (nothing else on it), its body, the closing fence; the optional
# no-test comment on the line before the opening fence.
BLOCK = re.compile(r"(?:^<!--\s*(?P<kind>no-test|needs):(?P<reason>[^\n]*?)-->\s*\n)?"
                   r"^```(?:py|python)[ \t]*\n(?P<code>.*?)^```", re.S | re.M)


def blocks(text, root=ROOT):
    """[(line, code, skip_reason or None)] of the Python blocks of a Markdown page."""
    out = []
    for m in BLOCK.finditer(text):
        kind, reason = m.group("kind"), (m.group("reason") or "").strip()
        line = text.count("\n", 0, m.start("code")) + 1
        if kind == "needs":
            reason = None if (root / reason).exists() else f"{reason} is missing (the workflow writes it)"
        elif kind is None:
            reason = None
        out.append((line, m.group("code"), reason))
    return out


def test_block_finder_takes_py_and_python_and_the_skip_markers(tmp_path):
    (tmp_path / "there.nc").write_text("")
    text = ("a\n```python\nx = 1\n```\n```py\ny = 2\n```\n```pycon\n>>> z\n```\n"
            "<!-- no-test: needs results/ -->\n```py\nraise SystemExit\n```\n```bash\nls\n```\n"
            "<!-- needs: there.nc -->\n```py\nw = 3\n```\n<!-- needs: absent.nc -->\n```py\nv = 4\n```\n")
    found = blocks(text, tmp_path)
    assert [c for _, c, _ in found] == ["x = 1\n", "y = 2\n", "raise SystemExit\n", "w = 3\n", "v = 4\n"]
    assert [r for _, _, r in found] == [None, None, "needs results/", None,
                                        "absent.nc is missing (the workflow writes it)"]
    assert found[0][0] == 3


# README.md always (it must show an example); a docs page when it has a Python block
PAGES = [ROOT / "README.md"] + [p for p in sorted((ROOT / "docs").glob("*.md")) if blocks(p.read_text())]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_python_blocks_run(page, tmp_path, monkeypatch):
    matplotlib.use("Agg")
    found = blocks(page.read_text())
    if page.name == "README.md":
        assert found, "README.md has no Python example"
    for name in ("config", "results"):
        if (ROOT / name).exists():
            os.symlink(ROOT / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(ROOT))
    ns = {"__name__": "__docs__"}
    ran = 0
    for line, code, reason in found:
        if reason is not None:
            assert reason, f"{page.name}:{line}: a no-test marker needs its reason"
            continue
        # pad with blank lines so that a traceback's line numbers are the page's
        exec(compile("\n" * (line - 1) + code, str(page), "exec"), ns)
        ran += 1
    if not ran:
        pytest.skip(f"{page.name}: every Python block is skipped ({'; '.join(r for *_, r in found)})")
    # what the README's example promises, where it is shown
    if "moduli" in ns:
        assert ns["moduli"]["M"] > 0
    if "fem" in ns and hasattr(ns["fem"], "vy"):
        assert float(abs(ns["fem"]["vy"]).max()) > 0
    if "speeds" in ns:
        assert set(ns["speeds"]) >= {"resonance", "cycle_count"}
