"""A scene's pixels sorted by how light reaches them, and the learned weights over them:
the quantities of the supplemental's claims that no figure table has (pipeline.claims).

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
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ..defaults import W_MIN
from ..files.outputs import RenderFolder
from ..vocabulary import STRATEGIES, Row
from .metrics import luminance, variance_of_mean

MASKS = ("unlit", "indirect", "direct")
# the configuration of a render's row (pipeline.claims.quantity_plan's entries have it)
RENDER_CONFIGURATION = (Row.STRATEGIES, Row.LEARNING, Row.M, Row.K)
BRDF = STRATEGIES[2].index("brdf")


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


def quantity_rows(plan: Mapping, scenes: Mapping[str, Mapping[str, str]]) -> list[dict]:
    """The rows of the claims' quantities table (pipeline.claims.quantity_plan says which
    renders; ``scenes``: per scene the folders of its ``direct`` and ``global`` ground truths
    and its ``material_ids`` map): per scene its direct share and mask sizes (row
    ``groundtruth``: the direct share of the light and of the pixels), per render its smallest weight, and for the α maps' renders the
    means over the masks; the convergence's render has the spread over α₀."""
    scene_masks, rows = {}, {}
    for scene, paths in scenes.items():
        direct, global_ = RenderFolder(paths["direct"]), RenderFolder(paths["global"])
        m = masks(direct, global_, np.load(paths["material_ids"]))
        scene_masks[scene] = m
        light, light_se = direct_share(direct, global_, m["lit"])
        pixels, pixels_se = pixel_share(m["direct"], m["lit"])
        rows[scene, "groundtruth"] = {Row.SCENE: scene, Row.NAME: "groundtruth",
                                      "direct_light_share": light, "direct_light_share_se": light_se,
                                      "direct_pixel_share": pixels, "direct_pixel_share_se": pixels_se,
                                      **{f"pixels_{k}": int(v.sum()) for k, v in m.items()}}

    def render_row(entry, folders):
        return rows.setdefault((entry[Row.SCENE], entry[Row.NAME]), {
            **{k: entry[k] for k in (Row.SCENE, Row.NAME, *RENDER_CONFIGURATION)}, Row.SEEDS: len(folders)})

    for entry in plan["renders"]:
        renders = [RenderFolder(f) for f in entry["folders"]]
        row = render_row(entry, entry["folders"])
        row["weight_min"] = weight_min(renders)
        if entry["masks"]:
            row.update(alpha_statistics(renders, scene_masks[entry[Row.SCENE]]))
    conv = plan["convergence"]
    runs = {float(a0): [RenderFolder(f) for f in folders] for a0, folders in conv["folders"].items()}
    row = render_row(conv, next(iter(conv["folders"].values())))
    row["alpha0_spread"], row["alpha0_spread_se"] = alpha0_spread(runs, scene_masks[conv[Row.SCENE]]["lit"])
    return list(rows.values())
