"""ε_rel per iteration K for each M, (a) direct and (b)
global learning, mean and band over the seeds."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...vocabulary import LEARNED_MODES as MODES
from ...vocabulary import Row

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "relative efficiency per iteration, mean and interval over the seeds"
FILES = ("pdf", "png")


def plot(inputs, outputs) -> None:
    """The curves of the scene of the table's reference."""
    from .. import common

    rows, reference = common.table(inputs)
    common.save(figure(rows, reference[Row.SCENE]), outputs["pdf"], outputs["png"])


def figure(rows: Sequence[dict], scene: str) -> Figure:
    """V is eq. 2's; the point at K = 0 is the reference (balance heuristic, ε_rel = 100 %).
    Solid: timed, ε = 1/(V·T), ε_rel per sample over the time ratio T/T_ref of the timing
    stage; dotted: per sample, 1/(V·N). Bands: ± one standard error (over the seeds, and
    of the time ratio), where there are several seeds.
    """
    from matplotlib.ticker import MaxNLocator

    from .. import common

    fig, axes = common.plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    learned = [r for r in rows if r[Row.LEARNING] in MODES]
    counts = sorted({r[Row.M] for r in learned})
    for ax, mode, tag in zip(axes, MODES, "ab"):
        for M in counts:
            pts = sorted((r for r in learned if r[Row.LEARNING] == mode and r[Row.M] == M),
                         key=lambda r: r[Row.K])
            k = np.array([0] + [r[Row.K] for r in pts])
            seeds = min(r[Row.SEEDS] for r in pts)
            color = None
            for key, ls in ((Row.EPSILON_REL, "-"), (Row.EPSILON_REL_PER_SAMPLE, ":")):
                mean, se = (np.array(v) for v in zip((100.0, 0.0), *(common.percent(r, key) for r in pts)))
                line, = ax.plot(k, mean, ls=ls, marker="o" if ls == "-" else None, color=color,
                                label=f"M = {M} ({seeds} seed{'s' if seeds > 1 else ''})"
                                if ls == "-" else None)
                color = line.get_color()
                ax.fill_between(k, mean - se, mean + se, color=color, alpha=0.15, lw=0)
        ax.axhline(100, color="0.5", lw=0.8, ls="--")
        ax.set_title(f"({tag}) {common.MODE_TITLES[mode]}")
        ax.set_xlabel("iterations K")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(f"{scene}: relative efficiency ε_rel (%), eq. 2's V")
    axes[1].legend(title="learning samples (solid: timed, dotted: per sample)", fontsize=8)
    fig.tight_layout()
    return fig
