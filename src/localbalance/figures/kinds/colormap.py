"""The colour map of the weights, of three (the triangle) and of two (the bar α),
the clamped region hatched."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..colormap import CLAMP, alpha_to_rgb, simplex, weights_to_rgb

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "the colour map of the weights"
FILES = ("pdf", "png")


def plot(inputs, outputs) -> None:
    """The colour map; it reads no input."""
    from .. import common

    common.save(figure(), outputs["pdf"], outputs["png"])


def figure(n: int = 301) -> Figure:
    """The triangle of three weights and the bar of two, each ``n`` samples wide."""
    from matplotlib.patches import Polygon, Rectangle

    from .. import common

    fig, (tri, bar) = common.plt.subplots(1, 2, figsize=(9, 4), gridspec_kw={"width_ratios": [3, 2]})
    w, inside = simplex(n)
    rgba = np.concatenate([weights_to_rgb(w), inside[..., None].astype(float)], axis=-1)
    h = np.sqrt(3) / 2
    tri.imshow(rgba, origin="lower", extent=(0, 1, 0, h), interpolation="bilinear")
    corners = np.array([[0, 0], [1, 0], [0.5, h]])
    for i in range(3):  # the strip where weight i < CLAMP: between corner edge and a parallel
        others = [corners[j] for j in range(3) if j != i]
        inner = [o + CLAMP * (corners[i] - o) for o in others]
        tri.add_patch(Polygon([*others, *inner[::-1]], fill=False, hatch="///", lw=0,
                              color="0.3"))
    tri.add_patch(Polygon(corners, fill=False, lw=1, color="k"))
    for (x, y), text, va in zip(corners, ("light", "BRDF", "uniform"), ("top", "top", "bottom")):
        tri.text(x, y + (0.03 if va == "bottom" else -0.03), text, ha="center", va=va)
    tri.set_title("three strategies")
    tri.set_xlim(-0.1, 1.1)
    tri.set_ylim(-0.1, h + 0.1)
    tri.set_aspect("equal")
    tri.axis("off")

    alpha = np.linspace(0, 1, n)
    bar.imshow(alpha_to_rgb(alpha)[None], extent=(0, 1, 0, 0.15), aspect="auto")
    for x0 in (0.0, 1.0 - CLAMP):
        bar.add_patch(Rectangle((x0, 0), CLAMP, 0.15, fill=False, hatch="///", lw=0, color="0.3"))
    bar.set_xlim(0, 1)
    bar.set_ylim(0, 0.15)
    bar.set_yticks([])
    bar.set_xticks([0, CLAMP, 0.5, 1 - CLAMP, 1])
    bar.set_xlabel("α (BRDF weight): light ← → BRDF")
    bar.set_title("two strategies (the light–BRDF edge)")
    bar.set_box_aspect(0.25)
    fig.tight_layout()
    return fig
