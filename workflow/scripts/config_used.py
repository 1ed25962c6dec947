"""Snakemake: the study config as used (with --config overrides), written atomically."""
import os
import sys

import yaml

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
tmp = snakemake.output[0] + ".tmp"
with open(tmp, "w") as fh:
    yaml.safe_dump(dict(snakemake.params.config), fh, sort_keys=False)
os.replace(tmp, snakemake.output[0])
