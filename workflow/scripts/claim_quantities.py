"""The claims' own quantities from the render folders and ground truths (localbalance.measure.masks)."""

import sys

from localbalance.measure.masks import quantity_rows
from localbalance.pipeline.claims import QUANTITY_CAPTION, QUANTITY_COLUMNS
from localbalance.files.tables import write_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows = quantity_rows(snakemake.params.plan, snakemake.params.scenes)
write_table(rows, QUANTITY_COLUMNS, snakemake.output.csv[: -len(".csv")], QUANTITY_CAPTION)
print(f"{len(rows)} rows")
