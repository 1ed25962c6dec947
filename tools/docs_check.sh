#!/usr/bin/env bash
# CI: the result numbers of README.md and docs/*.md (and docs/results.md) are what the current
# code gives. Runs the default study (`make run`, about 5-15 min on 2 cores) into results/ unless
# DOCS_CHECK_SKIP_RUN=1 (results/ already written by this checkout), then regenerates every
# marked block in memory and fails with a diff where a committed page differs
# (python -m tools.docs_numbers --check). To update the pages: make run, then
# `python -m tools.docs_numbers`, and commit.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
if [[ ${DOCS_CHECK_SKIP_RUN:-0} != 1 ]]; then
    make run
fi
"$PY" -m tools.docs_numbers --check --results results
