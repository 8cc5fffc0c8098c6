"""Decide the supplemental's claims on the run's tables (localbalance.claims.report)."""

import os
import sys

from localbalance.claims.report import write_claims

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

tables = {os.path.basename(p)[: -len(".csv")]: p
          for p in [*snakemake.input.tables, snakemake.input.quantities, snakemake.input.validation]}
plan, = snakemake.params.plan
rows = write_claims(plan, tables, snakemake.output.csv[: -len(".csv")],
                    snakemake.input.claims, snakemake.params.studies)
for row in rows:
    print(f"{row['verdict']:>14}: {row['claim']}")
