"""Fig. 12: per-pixel relative efficiency maps of every scene."""

import sys

from localbalance.analysis import Render
from localbalance.figures import maps_figure, save
from localbalance.tables import read_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows = read_table(snakemake.input.table)  # in the order of the folders
renders = {(r["scene"], r["name"]): Render(f) for r, f in zip(rows, snakemake.input.folders)}
scenes = list(dict.fromkeys(r["scene"] for r in rows))
references = {s: next(r["name"] for r in rows if r["scene"] == s) for s in scenes}
fig = maps_figure(scenes, [r for r in rows if r["learning"] != "none"], renders, references)
save(fig, snakemake.output.pdf, snakemake.output.png)
