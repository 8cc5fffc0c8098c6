"""One function per kind of figure (localbalance.catalogue): from a figure's table and the
render folders it shows to its files. Tables say which row is the reference; folders
come by ``scene/name`` (the ``shown`` mapping), never by row order."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from ..files.outputs import Render
from ..pipeline.tables import read_table
from . import draw


def _table(inputs) -> tuple[list[dict], dict]:
    rows = read_table(inputs["table"])
    return rows, next(r for r in rows if r["reference"])


def _render(shown: Mapping[str, str], row: dict) -> Render:
    return Render(shown[f"{row['scene']}/{row['name']}"])


def scenes(inputs, outputs, scenes: Sequence[str], exposure: Mapping[str, float],
           groundtruths: Mapping[str, Mapping[str, str]], material_ids: Mapping[str, str], **_) -> None:
    """Fig. 1: material maps, direct and global illumination of every scene
    (``groundtruths[scene][kind]`` folders, ``material_ids[scene]`` maps)."""
    ids = [np.load(material_ids[s]) for s in scenes]
    direct = [Render(groundtruths[s]["direct"]) for s in scenes]
    full = [Render(groundtruths[s]["global"]) for s in scenes]
    draw.save(draw.scenes_figure(scenes, ids, direct, full, exposure), outputs["pdf"], outputs["png"])


def colormap(inputs, outputs, **_) -> None:
    """Fig. 5: the colour map of the weights."""
    draw.save(draw.colormap_figure(), outputs["pdf"], outputs["png"])


def curves(inputs, outputs, **_) -> None:
    """Figs. 2-4 (and the bathroom's): relative efficiency per iteration over the seeds."""
    rows, reference = _table(inputs)
    draw.save(draw.curves_figure(rows, reference["scene"]), outputs["pdf"], outputs["png"])


def comparison(inputs, outputs, shown: Mapping[str, str], exposure: Mapping[str, float], **_) -> None:
    """Figs. 6-10: the reference and the learned renders of one scene, with weight maps."""
    rows, reference = _table(inputs)
    scene = reference["scene"]
    renders = {r["name"]: _render(shown, r) for r in rows}
    M = max(r["learn_spp"] for r in rows)
    title = f"{scene}, {reference['strategies']} strategies, M = {M}, N = {reference['spp']}"
    fig = draw.comparison_figure(rows, renders, reference["name"], exposure[scene], title)
    draw.save(fig, outputs["pdf"], outputs["png"])


def convergence(inputs, outputs, shown: Mapping[str, str], **_) -> None:
    """Fig. 11: convergence of global learning from every α₀, plot and animated GIF."""
    rows, reference = _table(inputs)
    longest = {}  # α₀ -> the row with the most iterations: its history has them all
    for r in rows:
        if not r["reference"] and r["iterations"] > longest.get(r["alpha0"], {"iterations": -1})["iterations"]:
            longest[r["alpha0"]] = r
    histories = {a0: _render(shown, r).history for a0, r in longest.items()}
    mask = _render(shown, reference).variance_image > 0  # pixels that see the scene
    draw.save(draw.convergence_figure(rows, histories, mask), outputs["pdf"], outputs["png"])
    draw.convergence_gif(histories, outputs["gif"])


def maps(inputs, outputs, shown: Mapping[str, str], **_) -> None:
    """Fig. 12: per-pixel relative efficiency maps of every scene."""
    rows = read_table(inputs["table"])
    renders = {(r["scene"], r["name"]): _render(shown, r) for r in rows}
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    references = {r["scene"]: r["name"] for r in rows if r["reference"]}
    fig = draw.maps_figure(scenes, [r for r in rows if not r["reference"]], renders, references)
    draw.save(fig, outputs["pdf"], outputs["png"])


def decomposition(inputs, outputs, shown: Mapping[str, str], **_) -> None:
    """Fig. 14: eq. 2's variance against the jittered image's, and what it does to ε_rel."""
    rows = read_table(inputs["table"])
    references = {r["scene"]: _render(shown, r) for r in rows if r["reference"]}
    draw.save(draw.decomposition_figure(rows, references), outputs["pdf"], outputs["png"])


def learners(inputs, outputs, shown: Mapping[str, str], **_) -> None:
    """Fig. 15: the learners against Newton and the converged ceiling, the efficiency
    objective, and the weight maps of Newton and of the best learner."""
    rows = read_table(inputs["table"])
    renders = {(r["scene"], r["name"]): _render(shown, r) for r in rows}
    draw.save(draw.learners_figure(rows, renders), outputs["pdf"], outputs["png"])


PLOTS = {f.__name__: f for f in (scenes, colormap, curves, comparison, convergence, maps, decomposition,
                                 learners)}
