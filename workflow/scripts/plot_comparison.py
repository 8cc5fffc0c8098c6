"""Figs. 6-10: the reference and the learned renders of one scene, with weight maps."""

import sys

from localbalance.analysis import Render
from localbalance.figures import comparison_figure, save
from localbalance.tables import read_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows = read_table(snakemake.input.table)  # in the order of the folders, reference first
renders = {r["name"]: Render(f) for r, f in zip(rows, snakemake.input.folders)}
scene, reference = rows[0]["scene"], rows[0]["name"]
M = max(r["learn_spp"] for r in rows)
title = f"{scene}, {rows[0]['strategies']} strategies, M = {M}, N = {rows[0]['spp']}"
fig = comparison_figure(rows, renders, reference, snakemake.params.exposure[scene], title)
save(fig, snakemake.output.pdf, snakemake.output.png)
