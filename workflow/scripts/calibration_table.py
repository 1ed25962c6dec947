"""Snakemake: calibration.json as Markdown (study.paper.summary), for the report's calibration table."""
import json
import sys

from study.tools.htmltable import write
from study.paper.summary import calibration_markdown

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
write(calibration_markdown(json.load(open(snakemake.input[0]))), snakemake.output[0])
