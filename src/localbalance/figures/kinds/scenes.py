"""Per scene, its material map (labelled with Table 1's ids, in the scenes' own
palette), its direct and its global illumination."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ...files.materials import MATERIAL_IDS
from ...files.matid import colour_id_map
from ...files.outputs import RenderFolder
from ..tonemap import tonemap

if TYPE_CHECKING:
    from matplotlib.figure import Figure

DRAWS = "material maps, direct and global illumination"
FILES = ("pdf", "png")


def plot(inputs, outputs, scenes: Sequence[str], exposure: Mapping[str, float],
         groundtruths: Mapping[str, Mapping[str, str]], material_ids: Mapping[str, str]) -> None:
    """Every scene's material map and ground truths (``groundtruths[scene][kind]`` folders,
    ``material_ids[scene]`` maps)."""
    from .. import common

    for s in scenes:
        print(f"draws {s} from {material_ids[s]}, {groundtruths[s]['direct']}, {groundtruths[s]['global']}")
    ids = [np.load(material_ids[s]) for s in scenes]
    direct = [RenderFolder(groundtruths[s]["direct"]) for s in scenes]
    full = [RenderFolder(groundtruths[s]["global"]) for s in scenes]
    common.save(figure(scenes, ids, direct, full, exposure), outputs["pdf"], outputs["png"])


def figure(scenes: Sequence[str], material_ids: Sequence[np.ndarray], direct: Sequence[RenderFolder],
           full: Sequence[RenderFolder], exposure: Mapping[str, float]) -> Figure:
    """One column per scene: its material map, direct and global illumination."""
    from .. import common

    fig, axes = common.plt.subplots(3, len(scenes), figsize=(3 * len(scenes), 9), squeeze=False)
    for col, scene in enumerate(scenes):
        ids = material_ids[col]
        common.imshow(axes[0, col], colour_id_map(ids))
        for k in np.unique(ids[ids >= 0]):
            y, x = np.argwhere(ids == k).mean(axis=0)
            axes[0, col].text(x, y, MATERIAL_IDS[k], ha="center", va="center", fontsize=7,
                              bbox={"boxstyle": "round", "fc": "white", "alpha": 0.7, "lw": 0})
        common.imshow(axes[1, col], tonemap(direct[col].image, exposure[scene]))
        common.imshow(axes[2, col], tonemap(full[col].image, exposure[scene]))
        axes[0, col].set_title(scene)
        axes[2, col].set_xlabel(common.lattice(full[col]), fontsize=8)
    for row, title in enumerate(("materials (Table 1)", "direct illumination",
                                 "global illumination")):
        axes[row, 0].set_ylabel(title)
    fig.tight_layout()
    return fig
