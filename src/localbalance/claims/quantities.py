"""What the claims read: the figure tables and committed studies' tables of their
quantities (``figure_tables``, ``study_tables``), and the claims' own quantities table,
of what no figure table has (``quantity_plan`` says which renders, ``quantity_rows``
measures them): a scene's pixels sorted by how light reaches them, and the learned
weights over them.

The masks come from the scene's two ground truths, D (direct illumination, Mitsuba's
``max_depth`` 2) and G (global), as luminance per pixel, over the pixels whose primary hit
is a surface of Table 1 (the material-id map: not the background, not an emitter) and
that receive light at all (G > 0):

- ``unlit``: D = 0, no light arrives directly (every one of the ground truth's samples
  found the emitters blocked; a pixel with any direct light has D > 0);
- ``indirect``: 0 < D ≤ G/2, lit mainly by indirect paths;
- ``direct``: D > G/2, lit mainly by direct paths.

A scene is lit mainly directly by either of two readings: the share of its light that
arrives directly (ΣD / ΣG over the lit pixels), or the share of its lit pixels in
``direct`` (the pixels being what the weights are learned for).

α is the BRDF sampling weight (vocabulary.STRATEGIES). A mean over a mask averages each
pixel's α over the seeds first; its standard error is the spread of those pixels over
√(pixels), which counts the real variation of α across the mask besides the learning's
noise (the conservative choice) and exists for a single seed too.

Numpy and the render folders for the measurements; the DAG uses only the plans.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..defaults import W_MIN
from ..files.outputs import RenderFolder
from ..measure.metrics import luminance, variance_of_mean
from ..pipeline.names import ALPHA_REF
from ..pipeline.plan import Plan
from ..vocabulary import STRATEGIES, Row
from .spec import FIGURE_TABLES, Claim, ClaimsSpec, Quantity, Study, figure_name, package_path

QUANTITIES_STEM, VALIDATION_STEM = "claim_quantities", "validation"   # tables of figures/{budget}/
MASKS = ("unlit", "indirect", "direct")
BRDF = STRATEGIES[2].index("brdf")


# ----------------------------------------------------------------------- the tables the claims read

def table_stem(catalogue: Mapping, table: str, scene: str) -> str:
    """The file stem (in figures/{budget}/) of a scene's table of a kind."""
    if table == "quantities":
        return QUANTITIES_STEM
    return catalogue[figure_name(catalogue, table, scene)].stem


def figure_tables(plan: Plan, claims: Sequence[Claim]) -> list[str]:
    """The stems of the figure tables the claims read, in catalogue order."""
    catalogue = plan.figures
    stems = {table_stem(catalogue, q.table, s) for c in claims
             for q in (c.quantity, c.than) if isinstance(q, Quantity) and q.table != "quantities"
             for s in q.scenes}
    return [f.stem for f in catalogue.values() if f.stem in stems]


def in_study(claim: Claim, study: Study) -> bool:
    """Whether a study measures the row: untimed (a study's clock is not the run's), on its
    tables and scenes."""
    qs = [q for q in (claim.quantity, claim.than) if isinstance(q, Quantity)]
    return claim.version != "timed" and claim.status is None and all(
        q.table in study.tables and set(q.scenes) <= set(study.scenes)
        and (study.names is None or q.name in study.names) for q in qs)


def study_tables(spec: ClaimsSpec, plan: Plan, claims: Sequence[Claim]) -> dict[str, str]:
    """{study: {stem: CSV path}} of the committed studies' tables (the package's data) that
    the claims of their configured scenes read (the same stems as the run's own tables),
    with the study's validation table where one of them takes a best of a figure table
    (chosen on the first seed's per-seed rows, reading.read)."""
    catalogue = plan.figures
    out = {}
    for name, study in spec.studies.items():
        read = [q for c in claims if in_study(c, study) for q in (c.quantity, c.than) if isinstance(q, Quantity)]
        stems = {table_stem(catalogue, q.table, s) for q in read for s in q.scenes}
        if any(q.best is not None and q.table != "quantities" for q in read):
            stems.add(VALIDATION_STEM)
        folder = package_path(study.folder)
        out[name] = {stem: os.path.join(folder, f"{stem}.csv") for stem in sorted(stems)}
    return out


# ----------------------------------------------------------------------- the quantities' renders

@dataclass(frozen=True)
class RenderConfiguration:
    """A render's configuration: the first columns of its row in the quantities table."""

    scene: str
    name: str
    strategies: int
    learning: str
    learn_spp: int
    iterations: int

    @classmethod
    def of(cls, plan: Plan, scene: str, name: str) -> RenderConfiguration:
        r = plan.render(name)
        return cls(scene, name, r.strategies, r.learning, r.M, r.K)

    def row(self) -> dict:
        return {Row.SCENE: self.scene, Row.NAME: self.name, Row.STRATEGIES: self.strategies,
                Row.LEARNING: self.learning, Row.M: self.learn_spp, Row.K: self.iterations}


@dataclass(frozen=True)
class QuantityRender:
    """A series' render at its largest K: its folder on every seed it has, and whether its
    α is averaged over the masks (an α map's: two strategies, the shown M, α₀ = 0.5)."""

    configuration: RenderConfiguration
    folders: tuple[str, ...]
    over_masks: bool


@dataclass(frozen=True)
class ConvergenceRenders:
    """The convergence figure's renders at its largest K: the configuration of its row (the
    render from α₀ = 0.5) and, per α₀, the folders on the seeds that every α₀ has."""

    configuration: RenderConfiguration
    folders: Mapping[float, tuple[str, ...]]


@dataclass(frozen=True)
class QuantityPlan:
    """What the claims' own quantities table reads (render folders of a root)."""

    renders: tuple[QuantityRender, ...]     # per series of the figures the claims read
    convergence: ConvergenceRenders
    jobs: tuple[str, ...]                   # the series folders (job outputs) of all of them


@dataclass(frozen=True)
class GroundTruths:
    """A scene's direct and global ground truths (render folders) and its material-id map (.npy)."""

    direct: str
    global_: str
    material_ids: str


def quantity_plan(plan: Plan, root: str) -> QuantityPlan:
    """What the claims' own quantities table reads (render folders under ``root``): per
    series of the figures the claims read (curves, renders, three strategies, convergence)
    its render at its largest K on every seed it has, and the convergence figure's renders
    at its largest K, by α₀."""
    budget = plan.budget
    figs = [f for f in plan.figures.values() if f.shows in FIGURE_TABLES + ("convergence",)]
    largest: dict[tuple[str, str], str] = {}
    for fig in figs:
        for scene, name in fig.rows():
            r = plan.render(name)
            if r.learning == "none":
                continue
            key = (scene, r.series)
            if key not in largest or plan.render(largest[key]).K < r.K:
                largest[key] = name
    renders, jobs = [], set()
    for (scene, _), name in largest.items():
        r = plan.render(name)
        seeds = plan.seeds(scene, name)
        renders.append(QuantityRender(
            RenderConfiguration.of(plan, scene, name),
            tuple(plan.render_folder(root, scene, s, name) for s in seeds),
            over_masks=(r.strategies == 2 and r.M == budget.shown_M(scene)
                        and r.alpha0 == ALPHA_REF and r.spp is None and r.film is None)))
        jobs |= {plan.job_folder(root, scene, s, name) for s in seeds}
    conv = next(f for f in figs if f.kind == "convergence")
    scene = conv.scenes[0]
    names = [n for s, n in conv.rows() if plan.render(n).learning != "none"]
    K = max(plan.render(n).K for n in names)
    at_K = {plan.render(n).alpha0: n for n in names if plan.render(n).K == K}
    common = sorted(set.intersection(*(set(plan.seeds(scene, n)) for n in at_K.values())))
    convergence = ConvergenceRenders(
        RenderConfiguration.of(plan, scene, at_K[ALPHA_REF]),
        {a0: tuple(plan.render_folder(root, scene, s, n) for s in common) for a0, n in sorted(at_K.items())})
    jobs |= {plan.job_folder(root, scene, s, n) for n in at_K.values() for s in common}
    return QuantityPlan(tuple(renders), convergence, tuple(sorted(jobs)))


# ----------------------------------------------------------------------- the masks and the weights over them

def masks(direct: RenderFolder, global_: RenderFolder, material_ids: np.ndarray) -> dict[str, np.ndarray]:
    """(H, W) boolean masks ``lit`` (a Table 1 surface with G > 0) and MASKS (see above)."""
    D, G = luminance(direct.image), luminance(global_.image)
    if D.shape != G.shape or D.shape != material_ids.shape:
        raise ValueError(f"masks: the ground truths ({D.shape}, {G.shape}) and the material ids "
                         f"({material_ids.shape}) differ in size")
    lit = (material_ids >= 0) & (G > 0)
    return {"lit": lit, "unlit": lit & (D == 0), "indirect": lit & (D > 0) & (D <= G / 2),
            "direct": lit & (D > G / 2)}


def _sum_and_error(render: RenderFolder, mask: np.ndarray) -> tuple[float, float]:
    """Σ over the mask of the pixels' mean luminance, and its standard error (pixels are
    independent; metrics.variance_of_mean gives each pixel mean's variance)."""
    variance = variance_of_mean(render.variance, render.variance_image)[mask] / render.spp
    return float(luminance(render.image)[mask].sum()), float(math.sqrt(variance.sum()))


def direct_share(direct: RenderFolder, global_: RenderFolder, lit: np.ndarray) -> tuple[float, float]:
    """ΣD / ΣG over the lit pixels and its standard error (first order, the two ground
    truths' errors taken as independent: they share a seed, so positively correlated
    errors make this an overestimate, never an underestimate)."""
    d, d_se = _sum_and_error(direct, lit)
    g, g_se = _sum_and_error(global_, lit)
    share = d / g
    return share, share * math.hypot(d_se / d if d else 0.0, g_se / g)


def pixel_share(mask: np.ndarray, lit: np.ndarray) -> tuple[float, float]:
    """The share of the lit pixels in ``mask`` and its binomial standard error (the pixels
    as a sample of the scene's surfaces)."""
    n = int(lit.sum())
    p = float((mask & lit).sum()) / n
    return p, math.sqrt(p * (1 - p) / n)


def mean_and_error(values: np.ndarray) -> tuple[float, float]:
    """Mean over pixels and its standard error (NaN without pixels; NaN error for one)."""
    n = values.size
    if n == 0:
        return math.nan, math.nan
    mean = float(values.mean())
    return mean, (float(values.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan)


def alpha(renders: Sequence[RenderFolder]) -> np.ndarray:
    """(H, W) α of two-strategy renders (one per seed), averaged over them."""
    weights = [r.weights for r in renders]
    if any(w is None or w.shape[-1] != 2 for w in weights):
        raise ValueError("alpha: every render must have learned weights of two strategies")
    return np.mean([w[..., BRDF] for w in weights], axis=0)


def clamp_distance(a: np.ndarray) -> np.ndarray:
    """Distance of α to the nearer end of the clamp [W_MIN, 1 − W_MIN]: 0 where one strategy
    has all the weight it may have."""
    return np.minimum(a - W_MIN, 1.0 - W_MIN - a)


def alpha_statistics(renders: Sequence[RenderFolder], scene_masks: Mapping[str, np.ndarray]) -> dict:
    """Mean α (and its standard error) over each of MASKS, the pixel counts, and the mean
    distance to the clamp over the directly lit pixels."""
    a = alpha(renders)
    row = {}
    for name in MASKS:
        row[f"alpha_{name}"], row[f"alpha_{name}_se"] = mean_and_error(a[scene_masks[name]])
    row["clamp_distance_direct"], row["clamp_distance_direct_se"] = mean_and_error(
        clamp_distance(a[scene_masks["direct"]]))
    return row


def alpha0_spread(runs: Mapping[float, Sequence[RenderFolder]], lit: np.ndarray) -> tuple[float, float]:
    """Mean over the lit pixels of the range of α over the starting α₀ (``runs``: α₀ -> the
    renders of each seed, the same seeds for every α₀), averaged over the seeds; 0 when
    every start ends at the same α."""
    seeds = {len(r) for r in runs.values()}
    if len(runs) < 2 or len(seeds) != 1:
        raise ValueError(f"alpha0_spread: needs two or more α₀ with the same seeds, got {sorted(runs)} "
                         f"with {sorted(seeds)} seeds")
    per_seed = [np.stack([alpha([r[i]]) for r in runs.values()]) for i in range(seeds.pop())]
    spread = np.mean([a.max(axis=0) - a.min(axis=0) for a in per_seed], axis=0)
    return mean_and_error(spread[lit])


def weight_min(renders: Sequence[RenderFolder]) -> float:
    """The smallest weight of any strategy, pixel and iteration (weights_history) of the renders."""
    mins = [float(r.history.min()) for r in renders if r.history is not None and r.history.size]
    if not mins:
        raise ValueError("weight_min: no render has learned weights")
    return min(mins)


def quantity_rows(plan: QuantityPlan, scenes: Mapping[str, GroundTruths]) -> list[dict]:
    """The rows of the claims' quantities table (``scenes``: per scene its ground truths):
    per scene its direct share and mask sizes (row ``groundtruth``: the direct share of
    the light and of the pixels), per render its smallest weight, and for the α maps'
    renders the means over the masks; the convergence's render has the spread over α₀."""
    scene_masks, rows = {}, {}
    for scene, truths in scenes.items():
        direct, global_ = RenderFolder(truths.direct), RenderFolder(truths.global_)
        m = masks(direct, global_, np.load(truths.material_ids))
        scene_masks[scene] = m
        light, light_se = direct_share(direct, global_, m["lit"])
        pixels, pixels_se = pixel_share(m["direct"], m["lit"])
        rows[scene, "groundtruth"] = {Row.SCENE: scene, Row.NAME: "groundtruth",
                                      "direct_light_share": light, "direct_light_share_se": light_se,
                                      "direct_pixel_share": pixels, "direct_pixel_share_se": pixels_se,
                                      **{f"pixels_{k}": int(v.sum()) for k, v in m.items()}}

    def render_row(configuration: RenderConfiguration, folders: Sequence[str]) -> dict:
        return rows.setdefault((configuration.scene, configuration.name),
                               {**configuration.row(), Row.SEEDS: len(folders)})

    for render in plan.renders:
        folders = [RenderFolder(f) for f in render.folders]
        row = render_row(render.configuration, render.folders)
        row["weight_min"] = weight_min(folders)
        if render.over_masks:
            row.update(alpha_statistics(folders, scene_masks[render.configuration.scene]))
    conv = plan.convergence
    runs = {float(a0): [RenderFolder(f) for f in folders] for a0, folders in conv.folders.items()}
    row = render_row(conv.configuration, next(iter(conv.folders.values())))
    row["alpha0_spread"], row["alpha0_spread_se"] = alpha0_spread(
        runs, scene_masks[conv.configuration.scene]["lit"])
    return list(rows.values())
