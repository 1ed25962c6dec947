# bondwave: Trent (1989) reproduced, then linked to the continuum, plus config-declared sweeps.
# Data flow: assembly -> calibration -> DEM run -> wave speed -> collected dataset ->
#            tables, figures and report; DEM -> effective moduli -> FEM run -> comparison;
#            sweep file -> batches of points -> sweep.nc -> tables, figures.
import os
import sys

import yaml
from snakemake.utils import min_version, validate

from common.config import ConfigError, resolve_paths, validate as validate_named, workflow_config
from study.pipeline.sweeps import coerce_cli

min_version("8.0")

# The workflow's own folder (this file's, also when used as a `module` from another workflow):
# the default config, run configs and code are found relative to it, never to the working
# directory, which only holds the results.
BASEDIR = str(workflow.current_basedir)

configfile: f"{BASEDIR}/config/config.yaml"
_SCHEMA = os.path.join(BASEDIR, "workflow", "schemas", "config.schema.yaml")
with open(_SCHEMA) as _fh:
    _SCHEMA_DICT = yaml.safe_load(_fh)
# A relative path in a workflow config (results, paper_configs, sweep lists: `format: path` in
# the schema) means relative to the folder of the config file that gave it, and `include:`
# works, as for the DEM, FEM and sweep configs (common.config). Snakemake merges the files
# itself without either, so the config is rebuilt from them: the Snakefile's configfile, then
# the --configfile files, then the --config values (relative to the working directory).
if workflow.modifier.skip_configfile:
    # used as a module with `config:` handed over by the host: its paths are the host's,
    # relative to the working directory
    _cfg = resolve_paths(dict(config), _SCHEMA_DICT, os.getcwd())
else:
    _cli_files = [str(f) for f in workflow.config_settings.configfiles]
    _files = [str(f) for f in workflow.configfiles if str(f) not in _cli_files] + _cli_files
    _cfg = workflow_config(_files, workflow.config_settings.config, _SCHEMA_DICT, os.getcwd())
config.clear()
config.update(_cfg)
coerce_cli(config, _SCHEMA_DICT)      # --config seeds=[0,1,2] gives strings
try:                                  # one named error (field = value: must be ...), not a schema
    validate_named(config, _SCHEMA_DICT)   # dump, and not inside a traceback (exit 1)
except ConfigError as _exc:
    sys.exit(f"error: config: {_exc}")
validate(config, _SCHEMA)             # and Snakemake's, which fills the defaults

report: "workflow/report/workflow.rst"

include: "workflow/rules/common.smk"
include: "workflow/rules/assembly.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/continuum.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/paper.smk"
include: "workflow/rules/dispersion.smk"
include: "workflow/rules/effective_medium.smk"
include: "workflow/rules/size.smk"
include: "workflow/rules/material.smk"
include: "workflow/rules/report.smk"          # last: the report's pages follow what the others make


rule all:
    input:
        paper_outputs(),
        continuum_outputs(),
        sweep_outputs(),
        dispersion_outputs(),
        effective_medium_outputs(),
        material_outputs(),
        list(_SMALL.values()) if SIZE else [],
        f"{RES}/report.md",
        report_outputs(),
        f"{RES}/config_used.yaml",
    default_target: True
