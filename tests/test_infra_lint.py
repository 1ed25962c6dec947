"""`snakemake --lint` is clean except for findings justified in tools/lint_allowlist.yaml."""
import importlib.util
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("lint_check", ROOT / "tools" / "lint_check.py")
lint_check = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(lint_check)

SAMPLE = f"""Using workflow specific profile profiles/default for setting default command line arguments.
Lints for snakefile {ROOT}/workflow/rules/paper.smk:
    * Mixed rules and functions in same snakefile.:
      Small one-liner functions used only once should be defined as lambda
      expressions.

Lints for rule calibrate (line 1, {ROOT}/workflow/rules/dem.smk):
    * Specify a conda environment or container for each rule.:
      This way, the used software for each specific step is documented.
    * Param folder is a prefix of input or output file but hardcoded:
      If this is meant to represent a file path prefix, it will fail when
"""


def test_lint_text_is_parsed_into_items_and_titles():
    assert lint_check.findings(SAMPLE) == [
        ("snakefile workflow/rules/paper.smk", "Mixed rules and functions in same snakefile"),
        ("rule calibrate", "Specify a conda environment or container for each rule"),
        ("rule calibrate", "Param folder is a prefix of input or output file but hardcoded"),
    ]


def test_unjustified_and_stale_entries_are_both_problems():
    found = lint_check.findings(SAMPLE)
    allow = [{"lint": "Specify a conda environment or container for each rule", "for": ["rule *"],
              "reason": "pip env"},
             {"lint": "Mixed rules and functions in same snakefile", "for": ["snakefile *"],
              "reason": "targets"},
             {"lint": "Some lint that is gone", "for": ["rule x"], "reason": "old"}]
    problems = lint_check.check(found, allow)
    assert any("unjustified" in p and "Param folder" in p for p in problems)
    assert any("matches no finding" in p and "Some lint that is gone" in p for p in problems)
    assert len(problems) == 2


def test_workflow_lint_has_only_justified_findings():
    rc, text = lint_check.run_lint(str(Path(sys.executable).parent / "snakemake"))
    found = lint_check.findings(text)
    assert found or rc == 0, text[-3000:]            # lint ran (no parse error)
    allow = yaml.safe_load(lint_check.ALLOWLIST.read_text())
    assert all(str(e["reason"]).strip() for e in allow)
    problems = lint_check.check(found, allow)
    assert not problems, "\n".join(problems)
