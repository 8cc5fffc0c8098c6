"""One function per kind of figure (vocabulary.FIGURE_KINDS): from a figure's table and
the render folders it shows to its files. Tables say which row is the reference; folders
come by ``scene/name`` (the ``shown`` mapping), never by row order. Pure numpy and
matplotlib: a plot job loads neither Mitsuba nor Dr.Jit."""

from __future__ import annotations

import inspect
from collections.abc import Mapping, Sequence

import numpy as np

from ..files.outputs import RenderFolder
from ..files.tables import read_table
from ..vocabulary import Row
from . import draw


def _table(inputs) -> tuple[list[dict], dict]:
    rows = read_table(inputs["table"])
    return rows, next(r for r in rows if r[Row.REFERENCE])


def _render(shown: Mapping[str, str], row: dict) -> RenderFolder:
    """The folder of a table row's render; its log line names both (the pipeline's tests
    check that a picture and its numbers are one configuration)."""
    key = f"{row[Row.SCENE]}/{row[Row.NAME]}"
    print(f"draws {key} from {shown[key]}")
    return RenderFolder(shown[key])


def scenes(inputs, outputs, scenes: Sequence[str], exposure: Mapping[str, float],
           groundtruths: Mapping[str, Mapping[str, str]], material_ids: Mapping[str, str]) -> None:
    """Fig. 1: material maps, direct and global illumination of every scene
    (``groundtruths[scene][kind]`` folders, ``material_ids[scene]`` maps)."""
    for s in scenes:
        print(f"draws {s} from {material_ids[s]}, {groundtruths[s]['direct']}, {groundtruths[s]['global']}")
    ids = [np.load(material_ids[s]) for s in scenes]
    direct = [RenderFolder(groundtruths[s]["direct"]) for s in scenes]
    full = [RenderFolder(groundtruths[s]["global"]) for s in scenes]
    draw.save(draw.scenes_figure(scenes, ids, direct, full, exposure), outputs["pdf"], outputs["png"])


def colormap(inputs, outputs) -> None:
    """Fig. 5: the colour map of the weights."""
    draw.save(draw.colormap_figure(), outputs["pdf"], outputs["png"])


def curves(inputs, outputs) -> None:
    """Figs. 2-4 (and the bathroom's): relative efficiency per iteration over the seeds."""
    rows, reference = _table(inputs)
    draw.save(draw.curves_figure(rows, reference[Row.SCENE]), outputs["pdf"], outputs["png"])


def comparison(inputs, outputs, pictures: Mapping[str, str], exposure: Mapping[str, float]) -> None:
    """Figs. 6-10: the reference and the learned renders of one scene, with weight maps
    (images: the display renders, ``pictures``; numbers: the table's)."""
    rows, reference = _table(inputs)
    scene = reference[Row.SCENE]
    renders = {r[Row.NAME]: _render(pictures, r) for r in rows}
    M = max(r[Row.M] for r in rows)
    title = (f"{scene}, {reference[Row.STRATEGIES]} strategies, M = {M}\n"
             f"{draw.sources(renders[reference[Row.NAME]], reference)}")
    fig = draw.comparison_figure(rows, renders, reference[Row.NAME], exposure[scene], title)
    draw.save(fig, outputs["pdf"], outputs["png"])


def convergence(inputs, outputs, shown: Mapping[str, str]) -> None:
    """Fig. 11: convergence of global learning from every α₀, plot and animated GIF."""
    rows, reference = _table(inputs)
    longest = {}  # α₀ -> the row with the most iterations: its history has them all
    for r in rows:
        if not r[Row.REFERENCE] and r[Row.K] > longest.get(r[Row.ALPHA0], {Row.K: -1})[Row.K]:
            longest[r[Row.ALPHA0]] = r
    histories = {a0: _render(shown, r).history for a0, r in longest.items()}
    mask = _render(shown, reference).variance_image > 0  # pixels that see the scene
    draw.save(draw.convergence_figure(rows, histories, mask), outputs["pdf"], outputs["png"])
    draw.convergence_gif(histories, outputs["gif"])


def maps(inputs, outputs, pictures: Mapping[str, str]) -> None:
    """Fig. 12: per-pixel relative efficiency maps of every scene (the display renders)."""
    rows = read_table(inputs["table"])
    renders = {(r[Row.SCENE], r[Row.NAME]): _render(pictures, r) for r in rows}
    scenes = list(dict.fromkeys(r[Row.SCENE] for r in rows))
    references = {r[Row.SCENE]: r[Row.NAME] for r in rows if r[Row.REFERENCE]}
    fig = draw.maps_figure(scenes, [r for r in rows if not r[Row.REFERENCE]], renders, references)
    draw.save(fig, outputs["pdf"], outputs["png"])


def decomposition(inputs, outputs, shown: Mapping[str, str], films: Mapping[str, list[str]]) -> None:
    """Fig. 14: eq. 2's variance against the jittered image's, what it does to ε_rel, and
    ε_rel against the film resolution (``films``: the film study's renders per scene)."""
    rows = read_table(inputs["table"])
    references = {}
    for r in rows:   # each scene's first reference: the budget's own N and film
        if r[Row.REFERENCE] and r[Row.SCENE] not in references:
            references[r[Row.SCENE]] = _render(shown, r)
    draw.save(draw.decomposition_figure(rows, references, films), outputs["pdf"], outputs["png"])


def learners(inputs, outputs, pictures: Mapping[str, str], ceiling: Mapping[str, str]) -> None:
    """Fig. 15: the learners against Newton and the converged ceiling (``ceiling``: its render
    per scene), the efficiency objective, and the weight maps of Newton and of the best learner
    (the display renders, ``pictures``)."""
    rows = read_table(inputs["table"])
    renders = {(r[Row.SCENE], r[Row.NAME]): _render(pictures, r) for r in rows
               if f"{r[Row.SCENE]}/{r[Row.NAME]}" in pictures}
    draw.save(draw.learners_figure(rows, renders, ceiling), outputs["pdf"], outputs["png"])


PLOTS = {f.__name__: f for f in (scenes, colormap, curves, comparison, convergence, maps, decomposition,
                                 learners)}


def parameters(kind: str) -> tuple[str, ...]:
    """The parameters that the plot of ``kind`` takes besides its inputs and outputs: those
    its plotting rule passes (workflow/rules/figures.smk), so that a parameter the plot does
    not name, or one misspelt, fails the DAG build."""
    return tuple(inspect.signature(PLOTS[kind]).parameters)[2:]
