"""Measurements of renders (docs/method.md §3): relative efficiency over the reference of the
same seed, per sample and timed, its mean over seeds with its standard error and degrees
of freedom (read pixel by pixel where it can be: replication.py), per-pixel
efficiency maps, and the check of each render against the ground truth.

Two definitions of V stand side by side: eq. 2's (``variance``, at a fixed primary
hit: the supplemental's) and the jittered image's (``variance_image``); see metrics.py.
Every stats.json key is read through vocabulary.Stat and every row key is a
vocabulary.Row; a missing key is an error (KeyError naming it), never a default.
"""

from __future__ import annotations

import json
import math
import os
import statistics
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .. import supplemental
from ..files.outputs import RenderFolder
from ..learning.learners import LEARNERS
from ..vocabulary import Row, Stat, Timed
from . import replication

# ε_rel columns per sample -> the stats key of their ε = 1/(V·N): eq. 2's V or the image's
PER_SAMPLE = {
    Row.EPSILON_REL_PER_SAMPLE: Stat.EFFICIENCY_PER_SAMPLE,
    Row.EPSILON_REL_IMAGE_PER_SAMPLE: Stat.EFFICIENCY_IMAGE_PER_SAMPLE,
}


def z_score(render: RenderFolder, groundtruth: RenderFolder) -> float:
    """(mean − ground-truth mean) in units of the combined standard error of both, from
    the image mean luminance and its standard error that each render measured (stats)."""
    mean, err = float(render.stats[Stat.MEAN_LUMINANCE]), float(render.stats[Stat.STANDARD_ERROR])
    gt_mean, gt_err = float(groundtruth.stats[Stat.MEAN_LUMINANCE]), float(groundtruth.stats[Stat.STANDARD_ERROR])
    combined = math.hypot(err, gt_err)
    if combined == 0.0:
        return 0.0 if mean == gt_mean else math.inf
    return (mean - gt_mean) / combined


def z_threshold(false_alarm_rate: float) -> float:
    """|z| bound of a two-sided test that fails a correct render with this probability."""
    return statistics.NormalDist().inv_cdf(1.0 - false_alarm_rate / 2.0)


def relative_efficiency(render: RenderFolder, reference: RenderFolder, key: str) -> float:
    """ε / ε_reference of one stats key of ε (per sample, 1/(V·N), or the job's own clock)."""
    return float(render.stats[key]) / float(reference.stats[key])


def efficiency_map(render: RenderFolder, reference: RenderFolder) -> np.ndarray:
    """Per-pixel ε_rel per sample, s²_ref / s² of eq. 2's V (both renders of the same N);
    NaN where either variance is 0 (no signal)."""
    num, den = reference.variance, render.variance
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = num / den
    ratio[(num <= 0) | (den <= 0) | ~np.isfinite(ratio)] = np.nan
    return ratio


def pooled_variance(references: Sequence[RenderFolder]) -> float:
    """Eq. 2's V of the equal weights from several renders of them (one scene, seed,
    strategy count and film; any N): the mean of their V weighted by their samples per
    pixel. Each is unbiased, and their noise falls about as 1/N."""
    if not references:
        raise ValueError("pooled_variance: no render of the equal weights")
    counts = [int(r.stats[Stat.N]) for r in references]
    return sum(n * float(r.stats[Stat.V]) for n, r in zip(counts, references)) / sum(counts)


def weights_efficiency(render: RenderFolder, V_equal: float) -> float:
    """ε_rel of the learned weights alone, per sample: ``V_equal`` (eq. 2's V of the equal
    weights, pooled_variance) / V of the final render (the learning samples left out);
    NaN where the render has no final phase (stats V_RENDER null)."""
    V = render.stats[Stat.V_RENDER]
    return V_equal / float(V) if V else math.nan


def variance_at(stats: dict, N: int) -> float:
    """Eq. 2's V that the render of ``stats`` would have with a total budget of ``N``
    samples per pixel (at least its K·M), from its own phases: the learning phases keep
    their samples, and the final render's V (``variance_render``) fills the rest. The pool
    is linear in the phases' counts (metrics.variances), so with the run's n samples,
    V(N) = (n·V + (N − n)·V_render) / N. Without learning V does not depend on N."""
    n, V = int(stats[Stat.N]), float(stats[Stat.V])
    if stats[Stat.LEARNING] == "none" or not stats[Stat.LEARNING_IN_IMAGE]:
        return V
    V_render = stats[Stat.V_RENDER]
    if V_render is None:
        return math.nan
    if N < int(stats[Stat.M]) * int(stats[Stat.K]):
        raise ValueError(f"variance_at: N = {N} is below the render's {stats[Stat.K]} x {stats[Stat.M]} learning samples")
    return (n * V + (N - n) * float(V_render)) / N


def mean_weights(history: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """(K+1, S) mean weight per iteration over the pixels of ``mask`` (all when None)."""
    if mask is None:
        return history.mean(axis=(1, 2))
    return history[:, mask].mean(axis=1)


def table_row(render: RenderFolder, reference: RenderFolder, groundtruth: RenderFolder, false_alarm_rate: float,
              V_equal: float) -> dict:
    """One table row of one seed: the configuration, both V, rays per sample, every
    per-sample ε_rel (against ``reference``, of the same N), the weights' alone (against
    ``V_equal``, the pooled V of every equal-weight render of the seed), ε_rel with rays
    as the cost and by the job's own clock, z against the ground truth and whether it
    agrees; and ε_rel per sample at the supplemental's N, from the render's own phases
    (``variance_at``)."""
    s = render.stats
    z = z_score(render, groundtruth)
    learned = s[Stat.LEARNING] != "none"
    return {
        Row.STRATEGIES: len(s[Stat.STRATEGIES]),
        Row.LEARNING: s[Stat.LEARNING],
        Row.M: int(s[Stat.M]),
        Row.K: int(s[Stat.K]),
        Row.ALPHA0: float(s[Stat.ALPHA0]),
        Row.LEARNER: s[Stat.LEARNER] if learned else "",
        Row.OBJECTIVE: s[Stat.OBJECTIVE] if learned else "",
        Row.SEED: int(s[Stat.SEED]),
        Row.N: int(s[Stat.N]),
        Row.FILM: int(s[Stat.FILM_RESOLUTION][0]),
        Row.STRIDE: int(s[Stat.STRIDE]),
        Row.V: float(s[Stat.V]),
        Row.V_IMAGE: float(s[Stat.V_IMAGE]),
        Row.T_JOB_CLOCK: float(s[Stat.JOB_CLOCK]),
        **{column: relative_efficiency(render, reference, key) for column, key in PER_SAMPLE.items()},
        Row.EPSILON_REL_WEIGHTS: weights_efficiency(render, V_equal),
        Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N: float(reference.stats[Stat.V]) / variance_at(s, supplemental.N),
        Row.RAYS: float(s[Stat.RAYS_PER_SAMPLE]),
        Row.EPSILON_REL_RAYS: relative_efficiency(render, reference, Stat.EFFICIENCY_PER_SAMPLE)
        * float(reference.stats[Stat.RAYS_PER_SAMPLE]) / float(s[Stat.RAYS_PER_SAMPLE]),
        Row.EPSILON_REL_JOB_CLOCK: relative_efficiency(render, reference, Stat.EFFICIENCY_JOB_CLOCK),
        Row.Z: z,
        Row.VALID: bool(abs(z) < z_threshold(false_alarm_rate)),
    }


# Row keys averaged over the seeds, each with its standard error and degrees of freedom
SUMMARISED = (Row.V, Row.V_IMAGE, Row.T_JOB_CLOCK, Row.RAYS, *PER_SAMPLE, Row.EPSILON_REL_WEIGHTS,
              Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N,
              Row.EPSILON_REL_RAYS, Row.EPSILON_REL_JOB_CLOCK)
_PER_SEED = (Row.SEED, Row.Z)
# The keys a best is read from: also reported over the seeds after the first (Row.HELD_OUT)
HELD_OUT = (Row.EPSILON_REL_PER_SAMPLE, Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N, Row.EPSILON_REL_RAYS)


@dataclass(frozen=True)
class Seed:
    """One seed of a render: its folder, its reference's of the same seed, and the
    equal weights' pooled for the weights' ε_rel."""

    render: RenderFolder
    reference: RenderFolder
    equal_weights: tuple[RenderFolder, ...]


def ratio_maps(key: str, seed: Seed) -> tuple[np.ndarray, np.ndarray] | None:
    """The per-pixel numerator and denominator whose image means' ratio is ``key``'s value
    of one seed (table_row's formula, pixel by pixel), for replication.ratio_over_seeds;
    None for the weights' ε_rel of a render without a final phase (its value is NaN).
    ValueError for a key of SEEDS_ONLY or none of SUMMARISED."""
    s, ref = seed.render.stats, seed.reference.stats
    N, N_ref = int(s[Stat.N]), int(ref[Stat.N])
    if key == Row.EPSILON_REL_PER_SAMPLE:
        return N_ref * seed.reference.variance, N * seed.render.variance
    if key == Row.EPSILON_REL_IMAGE_PER_SAMPLE:
        return N_ref * seed.reference.variance_image, N * seed.render.variance_image
    if key == Row.EPSILON_REL_RAYS:
        return (N_ref * float(ref[Stat.RAYS_PER_SAMPLE]) * seed.reference.variance,
                N * float(s[Stat.RAYS_PER_SAMPLE]) * seed.render.variance)
    if key == Row.EPSILON_REL_PER_SAMPLE_AT_STATED_N:
        return seed.reference.variance, _variance_map_at(seed.render, supplemental.N)
    if key == Row.EPSILON_REL_WEIGHTS:
        if s[Stat.V_RENDER] is None:
            return None
        counts = [int(r.stats[Stat.N]) for r in seed.equal_weights]
        pooled = sum(n * r.variance for n, r in zip(counts, seed.equal_weights)) / sum(counts)
        return pooled, seed.render.variance_render
    if key == Row.V:
        return seed.render.variance, np.ones_like(seed.render.variance)
    if key == Row.V_IMAGE:
        return seed.render.variance_image, np.ones_like(seed.render.variance_image)
    raise ValueError(f"ratio_maps: {key!r} has no per-pixel parts; allowed: "
                     f"{', '.join(k for k in SUMMARISED if k not in SEEDS_ONLY)}")


def _variance_map_at(render: RenderFolder, N: int) -> np.ndarray:
    """variance_at per pixel: eq. 2's V map the render would have at N samples."""
    s = render.stats
    if s[Stat.LEARNING] == "none" or not s[Stat.LEARNING_IN_IMAGE]:
        return render.variance
    n = int(s[Stat.N])
    variance_at(s, N)   # its checks
    return (n * render.variance + (N - n) * render.variance_render) / N


def _pooled(seed: Seed) -> bool:
    """Whether the render's pixels share learning (a pooled learner)."""
    s = seed.render.stats
    return s[Stat.LEARNING] != "none" and LEARNERS[s[Stat.LEARNER]].pooled


def _estimate(key: str, values: np.ndarray, seeds: Sequence[Seed]) -> replication.Estimate:
    """A key's mean over ``seeds`` (``values``, each seed's from its stats), with the
    pixel-wise standard error where the key has per-pixel parts, else the seeds' spread
    with n − 1 degrees of freedom; NaN for both with one seed, or without the maps."""
    n, mean = len(values), float(values.mean())
    if n < 2:
        return replication.Estimate(mean, math.nan, math.nan)
    if key in SEEDS_ONLY:
        return replication.Estimate(mean, float(values.std(ddof=1) / math.sqrt(n)), float(n - 1))
    maps = [ratio_maps(key, s) for s in seeds]
    if any(m is None for m in maps):
        return replication.Estimate(mean, math.nan, math.nan)
    e = replication.ratio_over_seeds(np.stack([a for a, _ in maps]), np.stack([b for _, b in maps]),
                                     _pooled(seeds[0]))
    return replication.Estimate(mean, e.se, e.df)


# The keys with no per-pixel parts (a clock, a count): their error is the seeds' spread
SEEDS_ONLY = (Row.T_JOB_CLOCK, Row.RAYS, Row.EPSILON_REL_JOB_CLOCK)


def summarise(rows: Sequence[dict], seeds: Mapping[tuple, Sequence[Seed]]) -> list[dict]:
    """Rows of several seeds -> one row per (scene, name): the mean of every SUMMARISED
    value, its standard error (``<key>_se``) and degrees of freedom (``<key>_df``): read
    pixel by pixel from ``seeds`` ({(scene, name): each row's Seed, in the rows' order})
    where the value has per-pixel parts (replication.py), else over the seeds (NaN for
    one seed); for HELD_OUT keys also the mean, error and degrees of freedom over the
    seeds after the first; the seed count, whether it is a reference and whether every
    seed agreed with the ground truth; first-seen order."""
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row[Row.SCENE], row[Row.NAME]), []).append(row)
    out = []
    for group_key, group in groups.items():
        row = {k: v for k, v in group[0].items() if k not in SUMMARISED and k not in _PER_SEED}
        row[Row.REFERENCE] = row[Row.LEARNING] == "none"
        row[Row.SEEDS] = len(group)
        row[Row.VALID] = all(r[Row.VALID] for r in group)
        row[Row.Z_MAX] = max((r[Row.Z] for r in group), key=abs)
        order = np.argsort([r[Row.SEED] for r in group], kind="stable")
        folders = [seeds[group_key][i] for i in order]
        for key in SUMMARISED:
            values = np.array([group[i][key] for i in order], dtype=np.float64)
            estimates = {key: _estimate(key, values, folders)}
            if key in HELD_OUT:
                estimates[key + Row.HELD_OUT] = _estimate(key, values[1:], folders[1:])
            for name, e in estimates.items():
                row[name], row[name + Row.SE], row[name + Row.DF] = e.value, e.se, e.df
        out.append(row)
    return out


# Timed ε_rel (eq. 2's V and the image's) -> the per-sample ε_rel it divides by the time ratio
TIMED = {Row.EPSILON_REL: Row.EPSILON_REL_PER_SAMPLE, Row.EPSILON_REL_IMAGE: Row.EPSILON_REL_IMAGE_PER_SAMPLE}


@dataclass(frozen=True)
class TimeRatio:
    """T/T_ref of a render from the timing stage: the median over its rounds, that
    median's standard error, and the error's degrees of freedom (the rounds less one)."""

    value: float
    se: float
    df: float


def with_time_ratio(row: dict, ratio: TimeRatio | None) -> dict:
    """The row with its timed ε_rel = ε_rel per sample / (T/T_ref) from the timing stage,
    or marked untimed (None values) for a render it does not time. Where the row has
    standard errors over the seeds, the timed one combines them with the ratio's (relative
    errors in quadrature), with Welch–Satterthwaite's degrees of freedom; NaN stays NaN."""
    out = dict(row)
    out[Row.TIMED] = ratio is not None
    keys = [Row.TIME_RATIO, *TIMED]
    if ratio is None:
        for key in keys:
            out[key] = out[key + Row.SE] = out[key + Row.DF] = None
        return out
    out[Row.TIME_RATIO], out[Row.TIME_RATIO + Row.SE], out[Row.TIME_RATIO + Row.DF] = ratio.value, ratio.se, ratio.df
    for key, per_sample in TIMED.items():
        value = row[per_sample] / ratio.value
        errors = (row[per_sample + Row.SE] / row[per_sample], ratio.se / ratio.value)
        out[key] = value
        out[key + Row.SE] = value * math.hypot(*errors)
        out[key + Row.DF] = replication.welch_satterthwaite(errors, (row[per_sample + Row.DF], ratio.df))
    return out


def time_ratio(timing: dict, folder: str) -> TimeRatio:
    """The TimeRatio of a render folder in the JSON of `localbalance time`; KeyError
    naming the folder when the timing did not time it."""
    folders = {os.path.normpath(k): v for k, v in timing[Timed.FOLDERS].items()}
    try:
        entry = folders[os.path.normpath(folder)]
    except KeyError:
        raise KeyError(f"the timing has no folder {folder!r}; it timed {sorted(folders)}") from None
    return TimeRatio(float(entry[Timed.RATIO]), float(entry[Timed.RATIO_SE]), float(timing[Timed.ROUNDS] - 1))


@dataclass(frozen=True)
class MeasuredRender:
    """The folders one render and seed of a table reads (pipeline.layout.measured gives
    their fields, as plain data for its rule's params)."""

    scene: str
    name: str
    seed: int
    render: str
    reference: str
    equal_weights: list[str]   # the equal weights of its scene, seed, strategy count and film, pooled
    groundtruth: str
    timing: str | None         # a JSON of `localbalance time`; None: not timed
    timed_folder: str | None   # the folder it timed (the first seed's render)


def table_rows(specs: Sequence[MeasuredRender], false_alarm_rate: float, summarised: bool) -> list[dict]:
    """The rows of a figure's table (``summarised``: one per render over its seeds, timed
    where the timing stage timed it) or of the validation (one per render and seed); the
    equal weights are pooled for the weights' ε_rel."""
    folders: dict[str, RenderFolder] = {}

    def render(path: str) -> RenderFolder:
        return folders.setdefault(path, RenderFolder(path))

    rows = [{Row.SCENE: s.scene, Row.NAME: s.name,
             **table_row(render(s.render), render(s.reference), render(s.groundtruth),
                         false_alarm_rate, pooled_variance([render(p) for p in s.equal_weights]))}
            for s in specs]
    if not summarised:
        return rows
    seeds: dict[tuple, list[Seed]] = {}
    for s in specs:
        seeds.setdefault((s.scene, s.name), []).append(
            Seed(render(s.render), render(s.reference), tuple(render(p) for p in s.equal_weights)))
    timings: dict[str, dict] = {}
    timing = {}
    for s in specs:
        if s.timing:
            if s.timing not in timings:
                with open(s.timing, encoding="utf-8") as f:
                    timings[s.timing] = json.load(f)
            timing[s.scene, s.name] = time_ratio(timings[s.timing], s.timed_folder)
    return [with_time_ratio(r, timing.get((r[Row.SCENE], r[Row.NAME]))) for r in summarise(rows, seeds)]
