"""Snakemake: the page the HTML report opens on (study.tools.htmltable.home): the headline tables and
figures, each with its caption."""
import sys

from study.tools.htmltable import home, write

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
write(home(snakemake.params.parts), snakemake.output[0])
