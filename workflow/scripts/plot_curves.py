"""Figs. 2-4 (and the bathroom's curves): relative efficiency per iteration."""

import sys

from localbalance.figures import curves_figure, save
from localbalance.tables import read_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows = read_table(snakemake.input.table)
save(curves_figure(rows, rows[0]["scene"]), snakemake.output.pdf, snakemake.output.png)
