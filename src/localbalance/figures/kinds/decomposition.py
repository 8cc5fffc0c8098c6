"""Per scene, eq. 2's variance against the jittered image's and what the
definition of V does to ε_rel; for the film study's scenes, ε_rel against the film."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...files.outputs import RenderFolder
from ...files.tables import read_table
from ...vocabulary import LEARNED_MODES as MODES
from ...vocabulary import Row

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

DRAWS = "eq. 2's variance against the image's, and epsilon_rel against the film resolution"
FILES = ("pdf", "png")


def plot(inputs, outputs, shown: Mapping[str, str], films: Mapping[str, list[str]]) -> None:
    """From each scene's first reference render (the budget's own N and film) and the
    table; ``films``: the film study's renders per scene."""
    from .. import common

    rows = read_table(inputs["table"])
    references = {}
    for r in rows:   # each scene's first reference: the budget's own N and film
        if r[Row.REFERENCE] and r[Row.SCENE] not in references:
            references[r[Row.SCENE]] = common.render(shown, r)
    common.save(figure(rows, references, films), outputs["pdf"], outputs["png"])


def figure(rows: Sequence[dict], references: Mapping[str, RenderFolder],
           films: Mapping[str, Sequence[str]]) -> Figure:
    """Per scene, where the jittered image's variance exceeds eq. 2's (the share of
    the footprint term in the reference's image variance), both variances of the reference,
    ε_rel per sample of both learning modes under both definitions of V (the renders of the
    N and film of ``references``, the first reference row of each scene); and for the
    scenes of ``films`` (render names per scene),
    ε_rel per sample of both modes against the film resolution, every film rendered on the
    same lattice, each against the reference of its own film."""
    from .. import common

    scenes = list(references)
    studied = any(films.get(s) for s in scenes)
    fig, axes = common.plt.subplots(len(scenes), 3 + studied, figsize=(12 + 4 * studied, 3.2 * len(scenes)),
                                    squeeze=False, gridspec_kw={"width_ratios": [1, 1, 2] + [1.5] * studied})
    for i, scene in enumerate(scenes):
        ref = references[scene]
        with np.errstate(divide="ignore", invalid="ignore"):
            share = 1.0 - ref.variance / ref.variance_image
        im = axes[i, 0].imshow(np.where(ref.variance_image > 0, share, np.nan), cmap="magma",
                               vmin=0, vmax=1, interpolation="nearest")
        axes[i, 0].set_xticks([])
        axes[i, 0].set_yticks([])
        axes[i, 0].set_ylabel(scene)
        fig.colorbar(im, ax=axes[i, 0], shrink=0.8, label="footprint share")
        axes[i, 0].set_xlabel(common.lattice(ref), fontsize=8)

        table = common.by_name(rows, scene)
        row = next(r for r in rows if r[Row.SCENE] == scene and r[Row.REFERENCE])  # the first: the budget's
        bars = axes[i, 1].bar(["eq. 2\n(fixed x)", "image\n(jittered)"], [row[Row.V], row[Row.V_IMAGE]],
                              color=["tab:blue", "tab:orange"])
        axes[i, 1].bar_label(bars, fmt="%.3g", fontsize=8)
        axes[i, 1].set_ylabel("V of the reference (α = 0.5)")

        ax = axes[i, 2]
        learned = sorted((r for r in rows if r[Row.SCENE] == scene and not r[Row.REFERENCE]
                          and (r[Row.N], r[Row.FILM]) == (row[Row.N], row[Row.FILM])),
                         key=lambda r: (r[Row.LEARNING], r[Row.K]))
        labels = [f"{r[Row.LEARNING][0]}{r[Row.K]}" for r in learned]
        x = np.arange(len(learned))
        for offset, key, name in ((-0.2, Row.EPSILON_REL_PER_SAMPLE, "eq. 2's V"),
                                  (0.2, Row.EPSILON_REL_IMAGE_PER_SAMPLE, "image V")):
            mean, se = zip(*(common.percent(r, key) for r in learned))
            ax.bar(x + offset, mean, 0.4, yerr=se, label=name, capsize=2)
        ax.axhline(100, color="0.5", lw=0.8, ls="--")
        ax.set_xticks(x, labels)
        ax.set_ylabel("ε_rel per sample (%)")
        ax.set_xlabel("learning (d: direct, g: global) and iterations K")
        if studied:
            _films_panel(axes[i, 3], [table[n] for n in films.get(scene, ())])
        if i == 0:
            ax.legend(fontsize=8)
            axes[i, 0].set_title("1 − V_eq.2 / V_image, per pixel", fontsize=9)
            axes[i, 2].set_title("what the definition of V does to ε_rel", fontsize=9)
            if studied:
                axes[i, 3].set_title("ε_rel per sample against the film, on one lattice", fontsize=9)
    fig.tight_layout()
    return fig


def _films_panel(ax: Axes, rows: Sequence[dict]) -> None:
    """ε_rel per sample (eq. 2's V) of both learning modes against the film's width."""
    from .. import common

    if not rows:
        ax.axis("off")
        return
    for mode in MODES:
        pts = sorted((r for r in rows if r[Row.LEARNING] == mode), key=lambda r: r[Row.FILM])
        film = np.array([r[Row.FILM] for r in pts])
        mean, se = (np.array(v) for v in zip(*(common.percent(r, Row.EPSILON_REL_PER_SAMPLE) for r in pts)))
        ax.errorbar(film, mean, yerr=se, marker="o", capsize=2, label=common.MODE_TITLES[mode])
    r = rows[0]
    ax.axhline(100, color="0.5", lw=0.8, ls="--")
    ax.set_xscale("log", base=2)
    ax.set_xticks(sorted({r[Row.FILM] for r in rows}), [f"{f}²" for f in sorted({r[Row.FILM] for r in rows})])
    ax.minorticks_off()
    lattice = r[Row.FILM] // r[Row.STRIDE]
    ax.set_xlabel(f"film, rendered on a {lattice}² lattice (M = {r[Row.M]}, K = {r[Row.K]}, N = {r[Row.N]})")
    ax.set_ylabel("ε_rel per sample (%)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
