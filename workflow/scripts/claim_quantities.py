"""The claims' own quantities from the render folders and ground truths (localbalance.claims.quantities)."""

import sys

from localbalance.claims.quantities import quantity_rows
from localbalance.claims.report import QUANTITY_CAPTION, QUANTITY_COLUMNS
from localbalance.files.tables import write_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

plan, = snakemake.params.plan
rows = quantity_rows(plan, snakemake.params.scenes)
write_table(rows, QUANTITY_COLUMNS, snakemake.output.csv[: -len(".csv")], QUANTITY_CAPTION)
print(f"{len(rows)} rows")
