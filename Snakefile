# bondwave: Trent (1989) reproduced, then linked to the continuum.
# Data flow: assembly -> calibration -> DEM run -> wave speed -> collected dataset ->
#            tables, figures and report; DEM -> effective moduli -> FEM run -> comparison.
from snakemake.utils import min_version, validate

from common.config import with_includes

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
validate(config, "workflow/schemas/config.schema.yaml")

include: "workflow/rules/common.smk"
include: "workflow/rules/assembly.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/continuum.smk"
include: "workflow/rules/paper.smk"


rule all:
    input:
        paper_outputs(),
        continuum_outputs(),
        f"{RES}/report.md",
    default_target: True
