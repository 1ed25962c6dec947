# `snakemake --lint` findings that stay, each with its reason (checked by tools/lint_check.py and
# tests/test_infra_lint.py: a finding not covered here fails, and so does an entry covering none).
# `for`: items as the lint names them, "rule NAME" or "snakefile PATH"; shell-style wildcards.
- lint: Specify a conda environment or container for each rule
  for: ["rule *"]
  reason: >-
    Every rule runs in the one pip environment that `make venv` builds from pyproject.toml
    (.venv, the project installed in it); the rules' scripts import the project's own packages,
    which a per-rule conda env or container would have to install the same way. On a cluster
    the nodes see the same .venv on the shared filesystem (README, Running on a cluster).
- lint: Mixed rules and functions in same snakefile
  for: ["snakefile workflow/rules/paper.smk", "snakefile workflow/rules/continuum.smk"]
  reason: >-
    paper_outputs() / continuum_outputs() are the target lists of the rules in the same file
    (used by `rule all` and `rule report`); they sit next to the rules they list so that adding
    a rule and its target is one edit. Pending the rule rewrite of issue 8.
- lint: Param folder is a prefix of input or output file but hardcoded
  for: ["rule calibrate", "rule sensitivity"]
  reason: >-
    `folder` is the repository folder of the paper's run configs, which the scripts read
    through study.figure_config(); the workflow needs a shared filesystem anyway (the
    project's code and .venv). Pending the rule rewrite of issue 8.
