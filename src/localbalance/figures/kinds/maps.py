"""Per scene, the per-pixel ε_rel per sample of direct and global learning over
the reference (log scale), from the display renders."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from ...files.outputs import RenderFolder
from ...files.tables import read_table
from ...measure.analysis import efficiency_map
from ...vocabulary import LEARNED_MODES as MODES
from ...vocabulary import Row

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "per-pixel relative efficiency maps"
FILES = ("pdf", "png")


def plot(inputs, outputs, pictures: Mapping[str, str]) -> None:
    """The maps of every scene of the table (the display renders, ``pictures``)."""
    from .. import common

    rows = read_table(inputs["table"])
    renders = {(r[Row.SCENE], r[Row.NAME]): common.render(pictures, r) for r in rows}
    scenes = list(dict.fromkeys(r[Row.SCENE] for r in rows))
    references = {r[Row.SCENE]: r[Row.NAME] for r in rows if r[Row.REFERENCE]}
    fig = figure(scenes, [r for r in rows if not r[Row.REFERENCE]], renders, references)
    common.save(fig, outputs["pdf"], outputs["png"])


def figure(scenes: Sequence[str], rows: Sequence[dict], renders: Mapping[tuple, RenderFolder],
           references: Mapping[str, str]) -> Figure:
    """One row per scene, one column per learning mode (``rows``: the learned ones)."""
    from matplotlib.colors import LogNorm

    from .. import common

    fig, axes = common.plt.subplots(len(scenes), 2, figsize=(7, 3.2 * len(scenes)), squeeze=False)
    norm = LogNorm(0.25, 4.0)
    for i, scene in enumerate(scenes):
        reference = renders[scene, references[scene]]
        for j, mode in enumerate(MODES):
            row = next(r for r in rows if r[Row.SCENE] == scene and r[Row.LEARNING] == mode)
            eff = efficiency_map(renders[scene, row[Row.NAME]], reference)
            im = axes[i, j].imshow(eff, cmap="RdBu", norm=norm, interpolation="nearest")
            axes[i, j].set_xticks([])
            axes[i, j].set_yticks([])
            axes[i, j].set_xlabel(f"{row[Row.NAME]}:\nε_rel per sample = "
                                  f"{100 * row[Row.EPSILON_REL_PER_SAMPLE]:.1f} %", fontsize=8)
            if i == 0:
                axes[i, j].set_title(common.MODE_TITLES[mode], fontsize=9)
        axes[i, 0].set_ylabel(scene)
    fig.suptitle(f"each map: {common.sources(reference, rows[0])}".replace("; ", ";\n"), fontsize=9)
    bar = fig.colorbar(im, ax=axes, label="per-pixel ε_rel per sample over the reference (eq. 2's V)", shrink=0.6)
    bar.set_ticks([0.25, 0.5, 1, 2, 4], labels=["¼×", "½×", "1×", "2×", "4×"])
    bar.minorticks_off()
    return fig
