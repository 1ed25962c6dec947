# bondwave: Trent (1989) reproduced, then linked to the continuum, plus config-declared sweeps.
# Data flow: assembly -> calibration -> DEM run -> wave speed -> collected dataset ->
#            tables, figures and report; DEM -> effective moduli -> FEM run -> comparison;
#            sweep file -> batches of points -> sweep.nc -> tables, figures.
import os

import yaml
from snakemake.utils import min_version, validate

from common.config import with_includes
from study.sweeps import coerce_cli

min_version("8.0")

# The workflow's own folder (this file's, also when used as a `module` from another workflow):
# the default config, run configs and code are found relative to it, never to the working
# directory, which only holds the results.
BASEDIR = str(workflow.current_basedir)

configfile: f"{BASEDIR}/config/config.yaml"
# include: in a workflow config (common.config: the same rule as the DEM and FEM configs)
_cfg = with_includes(config, workflow.configfiles)
config.clear()
config.update(_cfg)
_SCHEMA = os.path.join(BASEDIR, "workflow", "schemas", "config.schema.yaml")
with open(_SCHEMA) as _fh:
    coerce_cli(config, yaml.safe_load(_fh))      # --config seeds=[0,1,2] gives strings
validate(config, _SCHEMA)

report: "workflow/report/workflow.rst"

include: "workflow/rules/common.smk"
include: "workflow/rules/assembly.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/continuum.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/dispersion.smk"
include: "workflow/rules/effective_medium.smk"


rule all:
    input:
        paper_outputs(),
        continuum_outputs(),
        sweep_outputs(),
        dispersion_outputs(),
        effective_medium_outputs(),
        f"{RES}/report.md",
        f"{RES}/config_used.yaml",
    default_target: True
