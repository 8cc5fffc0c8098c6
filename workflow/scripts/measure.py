"""Measure renders against the reference of their seed and the ground truth; write CSV,
Markdown, LaTeX: per render and seed (rule `validate`), or per render as mean ± standard
error over its seeds (rule `measure`, one figure's table)."""

import sys

from localbalance.measure.analysis import Render, measure, summarise, z_threshold
from localbalance.pipeline.tables import MEASURE_COLUMNS, SUMMARY_COLUMNS, write_table

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rate = snakemake.params.false_alarm_rate
rows = [
    {
        "scene": r["scene"],
        "name": r["name"],
        **measure(Render(r["render"]), Render(r["reference"]), Render(r["groundtruth"]), rate),
    }
    for r in snakemake.params.rows
]
for row in rows:
    print(f"{row['scene']} {row['name']} seed {row['seed']}: "
          f"eps_rel {row['epsilon_rel']:.3f}, z {row['z']:+.2f}")
caption = (
    "epsilon = 1/(V T), V the per-sample variance of eq. 2 (at a fixed primary hit), or of "
    "the jittered image where it says so; epsilon_rel over the reference of the same seed"
    + (", mean ± standard error over the seeds" if snakemake.params.summarise else "")
    + f"; z: image mean luminance against the ground truth in standard errors, agrees when "
    f"|z| < {z_threshold(rate):.2f}."
)
if snakemake.params.summarise:
    rows, columns = summarise(rows), SUMMARY_COLUMNS
else:
    columns = MEASURE_COLUMNS
write_table(rows, columns, snakemake.output.csv[: -len(".csv")], caption)
