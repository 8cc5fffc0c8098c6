"""Fig. 1: material maps, direct and global illumination of every scene."""

import sys

import numpy as np

from localbalance.analysis import Render
from localbalance.figures import save, scenes_figure

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

fig = scenes_figure(
    snakemake.params.scenes,
    [np.load(p) for p in snakemake.input.ids],
    [Render(p) for p in snakemake.input.direct],
    [Render(p) for p in snakemake.input.full],
    snakemake.params.exposure,
)
save(fig, snakemake.output.pdf, snakemake.output.png)
