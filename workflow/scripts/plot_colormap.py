"""Fig. 5: the colour map of the weights."""

import sys

from localbalance.figures import colormap_figure, save

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

save(colormap_figure(), snakemake.output.pdf, snakemake.output.png)
