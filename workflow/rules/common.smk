# Shared names and helpers for the rules.
import os

from study.pipeline.codehash import layer_hash

# BASEDIR (the workflow's folder, also in module use) comes from the Snakefile.
# Relative paths of the config were resolved against the folder of the file that gave them
# (Snakefile); the results folder is written relative to the working directory when it lies
# inside it, so that targets on the command line (results/...) name the rules' outputs.
RES = os.path.normpath(config["results"])
if os.path.isabs(RES) and not os.path.relpath(RES, os.getcwd()).startswith(".."):
    RES = os.path.relpath(RES, os.getcwd())
SEEDS = [int(s) for s in config["seeds"]]
FIGS = [f"{int(f):02d}" for f in config["figures"]]
CALS = list(config["calibrations"])
PAPER_CFG = os.path.normpath(config["paper_configs"])
SNAP_SEED = SEEDS[0] if config["snapshot_seed"] is None else int(config["snapshot_seed"])   # null: seeds[0]
if SNAP_SEED not in SEEDS:
    raise ValueError(f"config field snapshot_seed = {SNAP_SEED}: must be one of seeds {SEEDS}")
CONTINUUM = bool(config["continuum"]["enabled"])
DAMPED = [f for f in FIGS if f in ("04", "06")]
UNDAMPED = [f for f in FIGS if f not in ("04", "06")]

# Code inputs per layer: a content hash that ignores docstrings and comments, passed as a
# param (Snakemake reruns a job whose params changed). Editing the FEM reruns only the FEM
# rules; a docstring edit reruns nothing. Rule scripts are tracked by Snakemake itself.
_COMMON = ["common/**/*.py"]
_LAYERS = {
    "dem": (["dem/*.py", "dem/schemas/*.json"] + _COMMON, ("dem/plots.py", "dem/export.py")),
    "plots": (["dem/plots.py", "dem/export.py"], ()),
    "fem": (["continuum/*.py", "continuum/schemas/*.json"] + _COMMON, ()),
    "cases": (["study/paper/cases.py", "study/tools/modal.py", "study/paper/facts.py", "config/paper_results.csv"], ()),
    "estimators": (["study/tools/estimators/*.py", "study/tools/measure.py", "study/tools/runschema.py"], ()),
    "calibration": (["study/paper/calibration.py", "study/paper/validation.py", "study/paper/cycle_convention.py",
                     "study/paper/predictions.py", "dem/cement.py"], ()),
    "link": (["study/tools/link.py", "study/tools/runschema.py"], ()),
    "compare": (["study/tools/compare.py"], ()),
    "collect": (["study/pipeline/collect.py", "study/pipeline/sweeps.py", "workflow/schemas/sweep.schema.yaml"], ()),
    "tables": (["study/tools/tables.py", "study/paper/speed_table.py", "study/pipeline/sweep_table.py",
                "study/paper/legends.py"], ()),
    "figures": (["study/pipeline/figures.py", "study/tools/tables.py", "study/pipeline/sweep_table.py",
                 "study/paper/legends.py"], ()),
    "sensitivity": (["study/paper/sensitivity.py"], ()),
    "sweep_point": (["study/pipeline/point.py", "study/tools/validity.py", "study/tools/moduli.py",
                     "study/pipeline/sweeps.py"], ()),
    "dispersion": (["study/paper/dispersion.py"], ()),
    "emt": (["study/paper/emt.py"], ()),
}
_HASH = {k: layer_hash(BASEDIR, pats, excl) for k, (pats, excl) in _LAYERS.items()}


def code(*layers):
    """{layer: hash} of the code a rule runs."""
    return {k: _HASH[k] for k in layers}


CODE_HASH = {
    "point": code("dem", "fem", "cases", "estimators", "link", "compare", "sweep_point"),
    "collect": code("collect"),
    "tables": code("tables"),
    "figures": code("figures", "plots"),
}

PAPER_CATEGORY = "Paper"       # report categories: short names keep the report's sidebar narrow


rule config_used:
    """The study config as the workflow saw it (after --config overrides), for the report."""
    output:
        report(f"{RES}/config_used.yaml", category="Configuration", caption="../report/config_used.rst",
               labels={"result": "config used"}),
    params:
        config=lambda w: {k: v for k, v in config.items()},
    localrule: True
    log:
        f"{RES}/logs/config_used.log",
    script:
        "../scripts/config_used.py"


wildcard_constraints:
    fig=r"\d\d",
    seed=r"\d+",
    cal="admissible|one_parameter|two_parameter",
    sweep=r"[A-Za-z0-9_-]+",
    batch=r"\d+",


def runs(cal="{cal}", figs=None, seeds=None):
    """DEM run files, in calibration x figure x seed order."""
    return expand(f"{RES}/runs/{{cal}}/fig{{fig}}/seed{{seed}}.nc", cal=cal,
                  fig=figs or FIGS, seed=seeds or SEEDS)


def speeds(cals=None):
    """Per-figure wave-speed files, in calibration x figure order."""
    return expand(f"{RES}/speeds/{{cal}}/fig{{fig}}.nc", cal=cals or CALS, fig=FIGS)
