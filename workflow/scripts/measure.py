"""Measure renders against their reference and ground truth; write CSV, Markdown, LaTeX.

Used by the rules `measure` (one figure's renders) and `validate` (every render).
"""

import sys

from localbalance.analysis import Render, measure, z_threshold
from localbalance.tables import MEASURE_COLUMNS, write_table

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
    print(f"{row['scene']} {row['name']}: eps_rel {row['epsilon_rel']:.3f}, z {row['z']:+.2f}")
caption = (
    f"epsilon = 1/(V T); epsilon_rel over the reference; z: image mean luminance against "
    f"the ground truth in standard errors, agrees when |z| < {z_threshold(rate):.2f}."
)
write_table(rows, MEASURE_COLUMNS, snakemake.output.csv[: -len(".csv")], caption)
