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
  for: ["snakefile workflow/rules/*.smk"]
  reason: >-
    Each rules file keeps the few helpers that compute its own rules' inputs and targets
    (runs()/speeds()/code() in common.smk, paper_outputs(), continuum_outputs(),
    sweep_batches()/sweep_outputs() in sweep.smk); they use names defined in that file, and moving
    them elsewhere would split each layer of the workflow over two files. The lint is advice
    on readability, not on correctness.
- lint: Param folder is a prefix of input or output file but hardcoded
  for: ["rule calibrate", "rule sensitivity"]
  reason: >-
    `folder` is the repository folder of the paper's run configs (the `paper_configs` field),
    from which the scripts read figNN.yaml by figure number: an input folder, not an output
    prefix. The workflow needs a shared filesystem anyway (every job imports the project's
    code and .venv from it).
