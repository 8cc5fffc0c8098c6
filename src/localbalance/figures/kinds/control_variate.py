"""Newton's weights with and without optimal MIS's control variate: per sample against
the converged ceiling of the best α and its own, timed, and the per-pixel variance ratio."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...files.outputs import RenderFolder
from ...files.tables import read_table
from ...learning.learners import CONTROL_VARIATE
from ...pipeline.names import with_learner
from ...vocabulary import PAPER_LEARNER, Row

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "Newton's weights with and without the control variate"
FILES = ("pdf", "png")


def plot(inputs, outputs, shown: Mapping[str, str], ceiling: Mapping[str, str]) -> None:
    """``ceiling``: the converged ceiling's render per scene (Newton's; the control
    variate's is the same configuration with its learner); the variance maps from the
    measured renders' first seed (``shown``)."""
    from .. import common

    rows = read_table(inputs["table"])
    common.save(figure(rows, lambda row: common.render(shown, row), ceiling), outputs["pdf"], outputs["png"])


def figure(rows: Sequence[dict], render_of: Callable[[dict], RenderFolder], ceilings: Mapping[str, str]) -> Figure:
    """Per scene, (a) ε_rel per sample of the final render alone (eq. 2's V, the learning
    samples left out) per K, Newton without (circles) and with the control variate
    (squares), solid at the largest M and dashed at the smallest, against the converged
    ceiling of each (the best α: a black line; with the control variate: a blue one);
    (b) timed ε_rel of both at the largest M; (c) the per-pixel ratio of eq. 2's V (the
    run's, learning samples included) with the control variate to without, at the largest
    M and K, first seed. Bands and bars: ± one standard error over the seeds (and of the
    time ratio, timed)."""
    from matplotlib.colors import LogNorm

    from .. import common

    scenes = list(dict.fromkeys(r[Row.SCENE] for r in rows))
    fig, axes = common.plt.subplots(len(scenes), 3, figsize=(13, 3.4 * len(scenes)), squeeze=False,
                                    gridspec_kw={"width_ratios": [2, 1.2, 1]})
    styles = {PAPER_LEARNER: ("k", "o", "Newton (the paper's estimator)"),
              CONTROL_VARIATE: ("tab:blue", "s", "Newton + control variate")}
    for i, scene in enumerate(scenes):
        table = common.by_name(rows, scene)
        tops = {PAPER_LEARNER: ceilings[scene], CONTROL_VARIATE: with_learner(ceilings[scene], CONTROL_VARIATE)}
        missing = [name for name in tops.values() if name not in table]
        if missing:
            raise ValueError(f"control variate's figure: the table has no row of {scene}'s ceiling {missing[0]}")
        compared = [r for r in table.values() if not r[Row.REFERENCE] and r[Row.NAME] not in tops.values()]
        counts = sorted({r[Row.M] for r in compared})
        K_max = max(r[Row.K] for r in compared)

        # ------------------- (a) per sample, against both ceilings
        ax = axes[i, 0]
        for learner, (color, marker, label) in styles.items():
            for M, ls in zip(counts, ("--", "-")[-len(counts):]):
                pts = sorted((r for r in compared if r[Row.LEARNER] == learner and r[Row.M] == M),
                             key=lambda r: r[Row.K])
                k = np.array([r[Row.K] for r in pts])
                mean, se = (np.array(v) for v in zip(*(common.percent(r, Row.EPSILON_REL_WEIGHTS) for r in pts)))
                ax.plot(k, mean, ls=ls, marker=marker, ms=3, color=color, label=f"{label}, M = {M}")
                ax.fill_between(k, mean - se, mean + se, color=color, alpha=0.12, lw=0)
            common.ceiling_line(ax, table[tops[learner]], color, ls=":")
        common.per_iteration(ax, f"{scene}, {compared[0][Row.STRATEGIES]} strategies\nε_rel per sample, final render (%)")

        # ------------------- (b) timed, at the largest M
        ax = axes[i, 1]
        timed = {learner: sorted((r for r in compared if r[Row.LEARNER] == learner and r[Row.M] == counts[-1]
                                  and np.isfinite(r[Row.EPSILON_REL])), key=lambda r: r[Row.K])
                 for learner in styles}
        if all(timed.values()):
            x = np.arange(len(timed[PAPER_LEARNER]))
            for offset, (learner, (color, _, label)) in zip((-0.2, 0.2), styles.items()):
                mean, se = zip(*(common.percent(r, Row.EPSILON_REL) for r in timed[learner]))
                ax.bar(x + offset, mean, 0.4, yerr=se, capsize=2, color=color, label=label)
            ax.axhline(100, color="0.5", lw=0.8, ls="--")
            ax.set_xticks(x, [f"K = {r[Row.K]}" for r in timed[PAPER_LEARNER]])
            ax.set_ylabel("timed ε_rel = ε_rel per sample / (T/T_ref) (%)")
            ax.set_title(f"M = {counts[-1]}", fontsize=9)

        # ------------------- (c) the per-pixel variance ratio
        ax = axes[i, 2]
        final = {learner: next(r for r in compared if r[Row.LEARNER] == learner and r[Row.M] == counts[-1]
                               and r[Row.K] == K_max) for learner in styles}
        without, with_cv = (render_of(final[learner]) for learner in styles)
        ratio = np.divide(with_cv.variance, without.variance, out=np.full(without.variance.shape, np.nan),
                          where=without.variance > 0)
        shown = ratio[np.isfinite(ratio) & (ratio > 0)]
        common.imshow(ax, np.where(np.isfinite(ratio) & (ratio > 0), ratio, np.nan), cmap="RdBu_r",
                      norm=LogNorm(vmin=0.1, vmax=10.0))
        fig.colorbar(ax.images[-1], ax=ax, fraction=0.046, pad=0.04)
        ax.set_title(f"V with / without, M = {counts[-1]}, K = {K_max}", fontsize=9)
        ax.set_xlabel(f"median {np.median(shown):.3g}" if shown.size else "no pixel with a variance",
                      fontsize=8)
        note = common.sources(with_cv, final[CONTROL_VARIATE], spp=False)
        if i == 0:
            axes[i, 0].legend(fontsize=7, ncol=2)
            axes[i, 1].legend(fontsize=7)
            axes[i, 0].set_title("(a) the same weights, with and without the control variate", fontsize=9)
    fig.suptitle(f"(c) the variance ratio: {note}", fontsize=10)
    fig.tight_layout()
    return fig
