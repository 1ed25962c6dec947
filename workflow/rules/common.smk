# Shared names and helpers for the rules.
import os

RES = config["results"]
SEEDS = [int(s) for s in config["seeds"]]
FIGS = [f"{int(f):02d}" for f in config["figures"]]
CALS = list(config["calibrations"])
PAPER_CFG = os.path.join(BASEDIR, config["paper_configs"])   # relative: to the workflow folder
SNAP_SEED = int(config.get("snapshot_seed", SEEDS[0]))
if SNAP_SEED not in SEEDS:
    raise ValueError(f"config field snapshot_seed = {SNAP_SEED}: must be one of seeds {SEEDS}")
CONTINUUM = bool(config.get("continuum", {}).get("enabled", True))
DAMPED = [f for f in FIGS if f in ("04", "06")]
UNDAMPED = [f for f in FIGS if f not in ("04", "06")]

# The package code is an input of every rule that runs it, so a change to the engine
# reruns what depends on it (Snakemake itself only tracks the scripts).
PLOT_CODE = [f"{BASEDIR}/dem/plots.py", f"{BASEDIR}/dem/export.py"]
DEM_CODE = [f"{BASEDIR}/dem/{n}.py" for n in sorted(glob_wildcards(f"{BASEDIR}/dem/{{name}}.py").name)
            if f"{BASEDIR}/dem/{n}.py" not in PLOT_CODE] + [f"{BASEDIR}/dem/schemas/run.json"]
FEM_CODE = [f"{BASEDIR}/continuum/{n}.py"
            for n in sorted(glob_wildcards(f"{BASEDIR}/continuum/{{name}}.py").name)]

wildcard_constraints:
    fig=r"\d\d",
    seed=r"\d+",
    cal="two_parameter|one_parameter",


def runs(cal="{cal}", figs=None, seeds=None):
    """DEM run files, in calibration x figure x seed order."""
    return expand(f"{RES}/runs/{{cal}}/fig{{fig}}/seed{{seed}}.nc", cal=cal,
                  fig=figs or FIGS, seed=seeds or SEEDS)


def speeds(cals=None):
    """Per-figure wave-speed files, in calibration x figure order."""
    return expand(f"{RES}/speeds/{{cal}}/fig{{fig}}.nc", cal=cals or CALS, fig=FIGS)
