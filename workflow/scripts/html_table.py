"""Snakemake: one table (Markdown or CSV) as a self-contained HTML page, with its caption, for
the report (study.tools.htmltable)."""
import sys

from study.tools.htmltable import table_page, write

sys.stdout = sys.stderr = open(snakemake.log[0], "w")
write(table_page(snakemake.input[0], snakemake.params.caption, snakemake.params.title), snakemake.output[0])
