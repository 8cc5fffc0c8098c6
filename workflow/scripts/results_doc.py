"""Copy the run's claims, quantities, tables and record into docs/results/ and write
docs/results.md and docs/summary.md from those copies (localbalance.claims.results_doc)."""

import os
import sys

from localbalance.claims.results_doc import publish

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

inputs = [snakemake.input.claims, snakemake.input.quantities, snakemake.input.run, *snakemake.input.tables]
publish(inputs, os.path.dirname(snakemake.output.copies[0]), snakemake.output.doc, snakemake.output.summary)
