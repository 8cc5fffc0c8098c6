"""Fig. 11: convergence of global learning from every alpha0, plot and animated GIF."""

import sys

from localbalance.analysis import Render
from localbalance.figures import convergence_figure, convergence_gif, save
from localbalance.tables import read_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rows = read_table(snakemake.input.table)  # in the order of the folders, reference first
folders = dict(zip((r["name"] for r in rows), snakemake.input.folders))
longest = {}  # alpha0 -> the row with the most iterations: its history has them all
for r in rows[1:]:
    if r["iterations"] > longest.get(r["alpha0"], {"iterations": -1})["iterations"]:
        longest[r["alpha0"]] = r
histories = {a0: Render(folders[r["name"]]).history for a0, r in longest.items()}
mask = Render(folders[rows[0]["name"]]).variance > 0  # pixels that see the scene
save(convergence_figure(rows, histories, mask), snakemake.output.pdf, snakemake.output.png)
convergence_gif(histories, snakemake.output.gif)
