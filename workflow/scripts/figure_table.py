"""Measure renders against the reference of their seed, their timing and the ground truth;
write CSV, Markdown, LaTeX: per render and seed (rule `validate`), or per render as mean ±
standard error over its seeds, timed by the timing stage (rule `figure_table`)."""

import sys

from localbalance.measure.analysis import MeasuredRender, table_rows, z_threshold
from localbalance.files.tables import write_table
from localbalance.measure.columns import SUMMARY_COLUMNS, VALIDATION_COLUMNS
from localbalance.vocabulary import Row

sys.stderr = sys.stdout = open(snakemake.log[0], "w")

rate, summarised = snakemake.params.false_alarm_rate, snakemake.params.summarise
rows = table_rows([MeasuredRender(**r) for r in snakemake.params.rows], rate, summarised)
for row in rows:
    print(f"{row[Row.SCENE]} {row[Row.NAME]}: eps_rel per sample {row[Row.EPSILON_REL_PER_SAMPLE]:.3f}, "
          + (f"z_max {row[Row.Z_MAX]:+.2f}" if summarised else f"seed {row[Row.SEED]}, z {row[Row.Z]:+.2f}"))
caption = (
    "epsilon_rel = epsilon / epsilon of the reference of the same seed, epsilon = 1/(V N) per "
    "sample, V the per-sample variance of eq. 2 (at a fixed primary hit) or of the jittered "
    "image where it says so"
    + ("; mean ± standard error over the seeds; timed: epsilon_rel per sample over T/T_ref, "
       "the time ratio measured side by side by the timing stage (its standard error combined), "
       "'not timed' where no timed figure shows the render" if summarised else "")
    + f"; z: image mean luminance against the ground truth in standard errors, agrees when "
    f"|z| < {z_threshold(rate):.2f}."
)
write_table(rows, SUMMARY_COLUMNS if summarised else VALIDATION_COLUMNS,
            snakemake.output.csv[: -len(".csv")], caption)
