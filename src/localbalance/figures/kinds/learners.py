"""The learners against Newton and the converged ceiling, the efficiency
objective against the variance objective, and the weight maps of Newton and of the best
learner."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...files.outputs import RenderFolder
from ...files.tables import read_table
from ...vocabulary import OBJECTIVES, PAPER_LEARNER, PAPER_OBJECTIVE, Row
from ..colormap import weights_to_rgb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "the learners against Newton and the converged ceiling"
FILES = ("pdf", "png")


def plot(inputs, outputs, pictures: Mapping[str, str], ceiling: Mapping[str, str]) -> None:
    """``ceiling``: the ceiling's render per scene; the weight maps from the display
    renders (``pictures``)."""
    from .. import common

    rows = read_table(inputs["table"])
    renders = {(r[Row.SCENE], r[Row.NAME]): common.render(pictures, r) for r in rows
               if f"{r[Row.SCENE]}/{r[Row.NAME]}" in pictures}
    common.save(figure(rows, renders, ceiling), outputs["pdf"], outputs["png"])


def figure(rows: Sequence[dict], renders: Mapping[tuple, RenderFolder], ceilings: Mapping[str, str]) -> Figure:
    """Per scene, (a) ε_rel per sample of each learner's weights alone (eq. 2's V,
    the learning samples left out) per K, solid at the largest M and dashed at the
    smallest, against the converged ceiling (the render ``ceilings[scene]`` names, a
    line); (b) timed ε_rel of one learner's efficiency objective against its variance
    objective; (c, d) the weight maps of Newton and of the best other learner at the
    largest M and K. Bands and bars: ± one standard error over the seeds (and of the time
    ratio, timed)."""
    from .. import common

    scenes = list(dict.fromkeys(r[Row.SCENE] for r in rows))
    fig, axes = common.plt.subplots(len(scenes), 4, figsize=(16, 3.4 * len(scenes)), squeeze=False,
                                    gridspec_kw={"width_ratios": [2, 1.2, 1, 1]})
    variance, efficiency = PAPER_OBJECTIVE, next(o for o in OBJECTIVES if o != PAPER_OBJECTIVE)
    for i, scene in enumerate(scenes):
        table = common.by_name(rows, scene)
        if ceilings[scene] not in table:
            raise ValueError(f"learners' figure: the table has no row of {scene}'s ceiling {ceilings[scene]}")
        ceiling = table[ceilings[scene]]
        compared = [r for r in table.values() if not r[Row.REFERENCE] and r is not ceiling]
        by_variance = [r for r in compared if r[Row.OBJECTIVE] == variance]
        counts = sorted({r[Row.M] for r in by_variance})
        K_max = max(r[Row.K] for r in by_variance)

        # ------------------- (a) every learner's weights against the ceiling
        ax = axes[i, 0]
        learners = list(dict.fromkeys(r[Row.LEARNER] for r in by_variance))
        colors = dict(zip(learners, common.plt.rcParams["axes.prop_cycle"].by_key()["color"]))
        for learner in learners:
            for M, ls in zip(counts, (":", "--", "-")[-len(counts):]):
                pts = sorted((r for r in by_variance if r[Row.LEARNER] == learner and r[Row.M] == M),
                             key=lambda r: r[Row.K])
                k = np.array([r[Row.K] for r in pts])
                mean, se = (np.array(v) for v in zip(*(common.percent(r, Row.EPSILON_REL_WEIGHTS) for r in pts)))
                ax.plot(k, mean, ls=ls, marker="o", ms=3, color=colors[learner],
                        label=f"{learner}, M = {M}")
                ax.fill_between(k, mean - se, mean + se, color=colors[learner], alpha=0.12, lw=0)
        common.ceiling_line(ax, ceiling, "k")
        common.per_iteration(ax, f"{scene}, {ceiling[Row.STRATEGIES]} strategies\nε_rel per sample, weights alone (%)")

        # ------------------- (b) the efficiency objective against the variance objective, timed
        ax = axes[i, 1]
        efficient = sorted((r for r in compared if r[Row.OBJECTIVE] == efficiency), key=lambda r: r[Row.K])
        if efficient:
            learner, M = efficient[0][Row.LEARNER], efficient[0][Row.M]
            x = np.arange(len(efficient))
            for offset, objective in ((-0.2, variance), (0.2, efficiency)):
                pts = [next(r for r in compared if r[Row.LEARNER] == learner and r[Row.M] == M and
                            r[Row.OBJECTIVE] == objective and r[Row.K] == e[Row.K]) for e in efficient]
                mean, se = zip(*(common.percent(r, Row.EPSILON_REL) for r in pts))
                ax.bar(x + offset, mean, 0.4, yerr=se, capsize=2, label=f"--objective {objective}")
            ax.axhline(100, color="0.5", lw=0.8, ls="--")
            ax.set_xticks(x, [f"K = {r[Row.K]}" for r in efficient])
            ax.set_ylabel("timed ε_rel = ε_rel per sample / (T/T_ref) (%)")
            ax.set_title(f"{learner}, M = {M}", fontsize=9)

        # ------------------- (c, d) Newton's weights and the best other learner's
        final = [r for r in by_variance if r[Row.M] == counts[-1] and r[Row.K] == K_max]
        newton = next(r for r in final if r[Row.LEARNER] == PAPER_LEARNER)
        best = max((r for r in final if r[Row.LEARNER] != PAPER_LEARNER), key=lambda r: r[Row.EPSILON_REL_WEIGHTS],
                   default=newton)
        for ax, row in zip(axes[i, 2:], (newton, best)):
            picture = renders[scene, row[Row.NAME]]
            common.imshow(ax, weights_to_rgb(picture.weights))
            ax.set_title(f"{row[Row.LEARNER]}, M = {row[Row.M]}, K = {K_max}", fontsize=9)
            ax.set_xlabel(f"ε_rel (weights) = {100 * row[Row.EPSILON_REL_WEIGHTS]:.1f} % (N = {row[Row.N]})",
                          fontsize=8)
            note = common.sources(picture, row, spp=False)
        if i == 0:
            axes[i, 0].legend(fontsize=7, ncol=2)
            axes[i, 1].legend(fontsize=7)
            axes[i, 0].set_title("(a) the learners, fed the same samples", fontsize=9)
    fig.suptitle(f"(c, d) the weight maps: {note}", fontsize=10)
    fig.tight_layout()
    return fig
