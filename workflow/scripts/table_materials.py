"""Table 1: the materials of the package's data/materials.yaml, as CSV, Markdown and LaTeX."""

import sys

from localbalance.files.materials import load_materials
from localbalance.files.materials import material_rows
from localbalance.files.tables import write_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows, columns = material_rows(load_materials(snakemake.input.materials))
write_table(rows, columns, snakemake.output.csv[: -len(".csv")], "Table 1: the materials.")
