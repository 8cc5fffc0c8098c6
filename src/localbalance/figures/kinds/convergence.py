"""Convergence of global learning from every α₀: the mean BRDF weight per
iteration and ε_rel per sample per K, and the weight maps as an animated GIF."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...files.atomic import atomic_path
from ...measure.analysis import mean_weights
from ...vocabulary import Row
from ..colormap import weights_to_rgb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "convergence from every alpha0, and its animation"
FILES = ("pdf", "png", "gif")


def plot(inputs, outputs, shown: Mapping[str, str]) -> None:
    """The plot and the GIF, from the weight history of each α₀'s longest series."""
    from .. import common

    rows, reference = common.table(inputs)
    longest = {}  # α₀ -> the row with the most iterations: its history has them all
    for r in rows:
        if not r[Row.REFERENCE] and r[Row.K] > longest.get(r[Row.ALPHA0], {Row.K: -1})[Row.K]:
            longest[r[Row.ALPHA0]] = r
    histories = {a0: common.render(shown, r).history for a0, r in longest.items()}
    mask = common.render(shown, reference).variance_image > 0  # pixels that see the scene
    common.save(figure(rows, histories, mask), outputs["pdf"], outputs["png"])
    gif(histories, outputs["gif"])


def figure(rows: Sequence[dict], histories: Mapping[float, np.ndarray], mask: np.ndarray | None) -> Figure:
    """From each α₀, the mean BRDF weight (over ``mask``) per iteration and ε_rel per sample per K."""
    from matplotlib.ticker import MaxNLocator

    from .. import common

    fig, (wax, eax) = common.plt.subplots(1, 2, figsize=(10, 4))
    learned = [r for r in rows if r[Row.LEARNING] == "global"]
    for a0, history in sorted(histories.items()):
        line, = wax.plot(mean_weights(history, mask)[:, 1], marker=".", label=f"α₀ = {a0:g}")
        pts = sorted((r[Row.K], r[Row.EPSILON_REL_PER_SAMPLE]) for r in learned if r[Row.ALPHA0] == a0)
        k, e = zip(*pts)
        eax.plot(k, 100 * np.array(e), marker="o", color=line.get_color())
    wax.set_xlabel("iteration")
    wax.set_ylabel("mean α (BRDF weight)")
    wax.set_ylim(0, 1)
    eax.set_xlabel("iterations K")
    eax.set_ylabel("relative efficiency ε_rel per sample (%)")
    eax.axhline(100, color="0.5", lw=0.8, ls="--")
    for ax in (wax, eax):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    wax.legend()
    fig.tight_layout()
    return fig


def gif(histories: Mapping[float, np.ndarray], path: str | os.PathLike, scale: int = 4, frame_ms: int = 400) -> None:
    """The weight maps of every α₀ side by side, one frame per iteration (animated GIF)."""
    from PIL import Image

    steps = max(h.shape[0] for h in histories.values())
    frames = []
    for n in range(steps):
        tiles = [weights_to_rgb(h[min(n, h.shape[0] - 1)]) for _, h in sorted(histories.items())]
        gap = np.ones((tiles[0].shape[0], 2, 3))
        strip = np.concatenate([x for t in tiles for x in (t, gap)][:-1], axis=1)
        strip = np.repeat(np.repeat(strip, scale, axis=0), scale, axis=1)
        frames.append(Image.fromarray((255 * strip).astype(np.uint8)))
    with atomic_path(path) as tmp:
        frames[0].save(tmp, save_all=True, append_images=frames[1:], duration=frame_ms, loop=0)
