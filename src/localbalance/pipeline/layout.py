"""Where a run's files are, under its results folder ``root`` (results/{budget}): the
ground truths, the timing stage's JSONs, and what each table reads, so that the rules
name files and the package says which.

A table reads, per render and seed it measures, the fields of a
measure.analysis.MeasuredRender, given here as plain data (a rule's params): the render's
folder, its reference's, the equal weights pooled for its weights' ε_rel, its ground
truth, and its timing where the figure's timing times it. Renders are named by ``names``;
their folders are the plan's (``Plan.render_folder``, ``Plan.display_folder``).
"""

from __future__ import annotations

from .names import parse
from .plan import Plan


def groundtruth_folder(plan: Plan, root: str, scene: str, illumination: str = "global",
                       film: int | str | None = None, display: bool = False) -> str:
    """Folder of a scene's ground truth: illumination 'direct' (max_depth 2) or 'global',
    on the budget's lattice, on the display lattice (``display``; the budget's where it has
    none), or (``film``) on the film study's lattice of an F² film."""
    if film is not None:
        return f"{root}/groundtruth/{scene}/f{film}/{illumination}"
    if display and plan.display is not None:
        return f"{root}/groundtruth/{scene}/display/{illumination}"
    return f"{root}/groundtruth/{scene}/{illumination}"


def timing_file(root: str, scene: str, unit: str) -> str:
    """The timing stage's JSON (`localbalance time`) of one unit of a scene's timed renders."""
    return f"{root}/timing/{scene}/{unit}.json"


def measured(plan: Plan, root: str, fig: str | None) -> list[dict]:
    """The MeasuredRender fields of every render and seed of figure ``fig``'s table, timed
    where its timing times them; ``fig`` None: of every render and seed of the plan,
    untimed (the validation table)."""
    rows = []
    for scene, seed, name in _measured(plan, fig):
        timed = fig and plan.timing_of(scene, name, fig)
        rows.append({
            "scene": scene, "name": name, "seed": seed,
            "render": plan.render_folder(root, scene, seed, name),
            "reference": plan.render_folder(root, scene, seed, parse(name).reference),
            "equal_weights": [plan.render_folder(root, scene, seed, ref)
                              for ref in plan.equal_weights(scene, seed, name, fig)],
            "groundtruth": groundtruth_folder(plan, root, scene, film=parse(name).film),
            "timing": timed and timing_file(root, scene, timed),
            "timed_folder": timed and plan.render_folder(root, scene, plan.timing_seed, name)})
    return rows


def _measured(plan: Plan, fig: str | None) -> list[tuple[str, int, str]]:
    """(scene, seed, render) of every render and seed a table measures (``measured``)."""
    if fig is None:
        return plan.renders
    return [(scene, seed, name) for scene, name in plan.figures[fig].rows() for seed in plan.seeds(scene, name)]


def measured_display(plan: Plan, root: str) -> list[dict]:
    """The MeasuredRender fields of every render of the display lattice, against the
    display's reference and ground truth (the display's validation table)."""
    return [{"scene": scene, "name": name, "seed": plan.display_seed,
             "render": plan.display_folder(root, scene, name),
             "reference": plan.display_folder(root, scene, parse(name).reference),
             "equal_weights": [plan.display_folder(root, scene, parse(name).reference)],
             "groundtruth": groundtruth_folder(plan, root, scene, display=True),
             "timing": None, "timed_folder": None}
            for scene, name in plan.display_renders]


def measured_jobs(plan: Plan, root: str, fig: str | None) -> list[str]:
    """The job folders, ground truths and timings that ``measured(plan, root, fig)`` reads."""
    inputs: dict[str, None] = {}
    for scene, seed, name in _measured(plan, fig):
        for n in [name, parse(name).reference, *plan.equal_weights(scene, seed, name, fig)]:
            inputs.setdefault(plan.job_folder(root, scene, seed, n), None)
        inputs.setdefault(groundtruth_folder(plan, root, scene, film=parse(name).film), None)
        timed = fig and plan.timing_of(scene, name, fig)
        if timed:
            inputs.setdefault(timing_file(root, scene, timed), None)
    return list(inputs)


def measured_display_jobs(plan: Plan, root: str) -> list[str]:
    """The job folders and ground truths that ``measured_display`` reads."""
    inputs = {plan.display_job_folder(root, scene, n): None
              for scene, name in plan.display_renders for n in (name, parse(name).reference)}
    inputs.update(dict.fromkeys(groundtruth_folder(plan, root, s, display=True) for s in plan.settings.scenes))
    return list(inputs)
