"""`snakemake --lint`, with every remaining finding either fixed or justified.

    python tools/lint_check.py            # exit 0: every finding is in tools/lint_allowlist.yaml

Snakemake's lint output is text (its `--lint json` is not wired to the CLI in Snakemake 9), so it
is parsed here into (item, lint title) pairs, item being ``rule NAME`` or ``snakefile PATH``
(relative to the repository). Each allow-list entry names a lint title, the items it covers
(``*`` = all rules) and the reason. A finding that no entry covers fails; so does an entry that
covers nothing any more, so the list cannot outlive the findings it excuses.
"""
from __future__ import annotations

import fnmatch
import re
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
ALLOWLIST = ROOT / "tools" / "lint_allowlist.yaml"
_ITEM = re.compile(r"^Lints for (rule (\S+) \(line \d+, .*\)|snakefile (.*)):$")
_LINT = re.compile(r"^    \* (.*?)\.?:$")


def findings(text: str, root: Path = ROOT) -> list[tuple[str, str]]:
    """(item, lint title) for every finding in `snakemake --lint` text output."""
    out, item = [], None
    for line in text.splitlines():
        m = _ITEM.match(line)
        if m:
            if m.group(2):
                item = f"rule {m.group(2)}"
            else:
                p = Path(m.group(3))
                item = f"snakefile {p.relative_to(root) if p.is_relative_to(root) else p}"
            continue
        m = _LINT.match(line)
        if m and item:
            out.append((item, m.group(1).rstrip(".")))
    return out


def run_lint(snakemake: str, cwd: Path = ROOT) -> tuple[int, str]:
    r = subprocess.run([snakemake, "--lint"], cwd=cwd, capture_output=True, text=True, timeout=300)
    return r.returncode, r.stdout + r.stderr


def check(found: list[tuple[str, str]], allow: list[dict]) -> list[str]:
    """Problems: findings no entry justifies, and entries that justify nothing."""
    problems, used = [], set()
    for item, title in found:
        hits = [i for i, e in enumerate(allow)
                if e["lint"].rstrip(".") == title and any(fnmatch.fnmatchcase(item, pat) for pat in e["for"])]
        if hits:
            used.update(hits)
        else:
            problems.append(f"unjustified lint: {item}: {title}")
    for i, e in enumerate(allow):
        if not str(e.get("reason", "")).strip():
            problems.append(f"allow-list entry {e['lint']!r} has no reason")
        if i not in used:
            problems.append(f"allow-list entry {e['lint']!r} for {e['for']} matches no finding: remove it")
    return problems


def main() -> int:
    snakemake = str(Path(sys.executable).parent / "snakemake")
    rc, text = run_lint(snakemake)
    found = findings(text)
    if rc != 0 and not found:                       # lint itself failed (a parse error, ...)
        print(text)
        return 2
    problems = check(found, yaml.safe_load(ALLOWLIST.read_text()) or [])
    for p in problems:
        print(p)
    print(f"{len(found)} lint findings, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
