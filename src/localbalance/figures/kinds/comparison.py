"""The reference and the learned renders of one scene, one column per shown K
and one row per learning mode, each with its weight-map inset and its numbers."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from ...files.outputs import RenderFolder
from ...vocabulary import LEARNED_MODES as MODES
from ...vocabulary import Row
from ..colormap import weights_to_rgb
from ..tonemap import tonemap

if TYPE_CHECKING:
    import numpy as np
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

DRAWS = "images, weight maps, epsilon_rel and the time ratio"
FILES = ("pdf", "png")


def plot(inputs, outputs, pictures: Mapping[str, str], exposure: Mapping[str, float]) -> None:
    """Images: the display renders (``pictures``); numbers: the table's."""
    from .. import common

    rows, reference = common.table(inputs)
    scene = reference[Row.SCENE]
    renders = {r[Row.NAME]: common.render(pictures, r) for r in rows}
    M = max(r[Row.M] for r in rows)
    title = (f"{scene}, {reference[Row.STRATEGIES]} strategies, M = {M}\n"
             f"{common.sources(renders[reference[Row.NAME]], reference)}")
    fig = figure(rows, renders, reference[Row.NAME], exposure[scene], title)
    common.save(fig, outputs["pdf"], outputs["png"])


def caption(row: dict, reference: bool) -> str:
    """What an image's label says: ε_rel (timed and per sample, ± where the row has a
    standard error), V and time ratio; of the reference, V and its job's own clock."""
    from .. import common

    if reference:
        return f"V: {row[Row.V]:.3g}\nT_job: {row[Row.T_JOB_CLOCK]:.2f} s"
    mean, se = common.percent(row, Row.EPSILON_REL)
    per_sample, ps_se = common.percent(row, Row.EPSILON_REL_PER_SAMPLE)
    return (f"ε_rel = {mean:.1f}{common.pm(se)} % (timed)\n"
            f"{per_sample:.1f}{common.pm(ps_se)} % per sample\n"
            f"V: {row[Row.V]:.3g}, T/T_ref: {row[Row.TIME_RATIO]:.3f}")


def _weights_inset(ax: Axes, weights: np.ndarray) -> None:
    from .. import common

    inset = ax.inset_axes((0.62, 0.0, 0.38, 0.38))
    common.imshow(inset, weights_to_rgb(weights))
    for side in inset.spines.values():
        side.set_edgecolor("white")


def figure(rows: Sequence[dict], renders: Mapping[str, RenderFolder], reference: str,
           exposure: float, title: str) -> Figure:
    """The reference (``renders[reference]``), then the learned renders by mode and K."""
    from .. import common

    table = common.by_name(rows)
    learned = [r for r in rows if r[Row.LEARNING] in MODES]
    modes = [m for m in MODES if any(r[Row.LEARNING] == m for r in learned)]
    ks = sorted({r[Row.K] for r in learned})
    fig, axes = common.plt.subplots(len(modes), len(ks) + 1, figsize=(2.6 * (len(ks) + 1),
                                    3.3 * len(modes)), squeeze=False)
    ref = table[reference]
    common.imshow(axes[0, 0], tonemap(renders[reference].image, exposure))
    axes[0, 0].set_title("reference (equal weights)", fontsize=9)
    axes[0, 0].set_xlabel(caption(ref, reference=True), fontsize=8)
    for ax in axes[1:, 0]:
        ax.axis("off")
    for i, mode in enumerate(modes):
        for j, k in enumerate(ks, start=1):
            row = next(r for r in learned if r[Row.LEARNING] == mode and r[Row.K] == k)
            render = renders[row[Row.NAME]]
            common.imshow(axes[i, j], tonemap(render.image, exposure))
            if render.weights is not None:
                _weights_inset(axes[i, j], render.weights)
            axes[i, j].set_xlabel(caption(row, reference=False), fontsize=8)
            if i == 0:
                axes[i, j].set_title(f"{k} iteration{'s' if k > 1 else ''}", fontsize=9)
        axes[i, 1].set_ylabel(common.MODE_TITLES[mode], fontsize=9)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
