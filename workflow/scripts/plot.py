"""Draw one figure with the plot of its kind (localbalance.figures.plots, named by the rule)."""

import sys

from localbalance.figures.plots import PLOTS

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

PLOTS[snakemake.rule.removeprefix("plot_")](dict(snakemake.input), dict(snakemake.output),
                                            **dict(snakemake.params))
