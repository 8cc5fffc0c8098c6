"""Draw one figure with the plot of its kind (localbalance.figures.kinds, named by the rule)."""

import sys

from localbalance.figures.kinds import kind

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

kind(snakemake.rule.removeprefix("plot_")).plot(dict(snakemake.input), dict(snakemake.output),
                                                **dict(snakemake.params))
