"""Measurements of renders (method.md §3): efficiency, relative efficiency over the
reference of the same seed, its mean and standard error over seeds, per-pixel
efficiency maps, and the check of each render against the ground truth.

Two definitions of V stand side by side: eq. 2's (``variance``, at a fixed primary
hit: the supplemental's) and the jittered image's (``variance_image``); see metrics.py.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Sequence

import numpy as np

from ..files.outputs import Render
from ..vocabulary import PAPER_LEARNER, PAPER_OBJECTIVE, Stat
from .metrics import luminance, standard_error_of_mean, variance_of_mean

# ε_rel columns -> the stats key of their ε: eq. 2's V or the image's, timed or per sample
EFFICIENCIES = {
    "epsilon_rel": Stat.EFFICIENCY_JOB_CLOCK,
    "epsilon_rel_per_sample": Stat.EFFICIENCY_PER_SAMPLE,
    "epsilon_rel_image": Stat.EFFICIENCY_IMAGE_JOB_CLOCK,
    "epsilon_rel_image_per_sample": Stat.EFFICIENCY_IMAGE_PER_SAMPLE,
}


def mean_and_error(render: Render) -> tuple[float, float]:
    """Image mean luminance and its standard error.

    Pixels are independent; a pixel's mean of N samples in pairs has the variance
    metrics.variance_of_mean / N, from both of its variances.
    """
    per_sample = variance_of_mean(render.variance, render.variance_image)
    return float(luminance(render.image).mean()), standard_error_of_mean(per_sample, render.spp)


def z_score(render: Render, groundtruth: Render) -> float:
    """(mean − ground-truth mean) in units of the combined standard error of both."""
    mean, err = mean_and_error(render)
    gt_mean, gt_err = mean_and_error(groundtruth)
    combined = math.hypot(err, gt_err)
    if combined == 0.0:
        return 0.0 if mean == gt_mean else math.inf
    return (mean - gt_mean) / combined


def z_threshold(false_alarm_rate: float) -> float:
    """|z| bound of a two-sided test that fails a correct render with this probability."""
    return statistics.NormalDist().inv_cdf(1.0 - false_alarm_rate / 2.0)


def relative_efficiency(render: Render, reference: Render, column: str = "epsilon_rel") -> float:
    """ε_rel = ε / ε_reference of one EFFICIENCIES column (ε = 1/(V·T) or 1/(V·N))."""
    key = EFFICIENCIES[column]
    return float(render.stats[key]) / float(reference.stats[key])


def efficiency_map(render: Render, reference: Render, image: bool = False) -> np.ndarray:
    """Per-pixel ε_rel = (s²_ref·T_ref) / (s²·T) of eq. 2's V (or the image's);
    NaN where either variance is 0 (no signal)."""
    def variance(r):
        return r.variance_image if image else r.variance

    num = variance(reference) * float(reference.stats[Stat.JOB_CLOCK])
    den = variance(render) * float(render.stats[Stat.JOB_CLOCK])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = num / den
    ratio[(num <= 0) | (den <= 0) | ~np.isfinite(ratio)] = np.nan
    return ratio


def weights_efficiency(render: Render, reference: Render) -> float:
    """ε_rel of the learned weights alone, per sample: V_reference / V of the final render
    (eq. 2's V, the learning samples left out); NaN where the render has no final phase."""
    V = render.stats.get(Stat.V_RENDER)
    return float(reference.stats[Stat.V]) / float(V) if V else math.nan


def mean_weights(history: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """(K+1, S) mean weight per iteration over the pixels of ``mask`` (all when None)."""
    if mask is None:
        return history.mean(axis=(1, 2))
    return history[:, mask].mean(axis=1)


def measure(render: Render, reference: Render, groundtruth: Render, false_alarm_rate: float) -> dict:
    """One table row of one seed: configuration, V (both), T, ε, every ε_rel, z, pass."""
    s = render.stats
    z = z_score(render, groundtruth)
    return {
        "strategies": len(s[Stat.STRATEGIES]),
        "learning": s[Stat.LEARNING],
        "learn_spp": int(s[Stat.M]),
        "iterations": int(s[Stat.K]),
        "alpha0": s.get(Stat.ALPHA0),
        "learner": s.get(Stat.LEARNER, PAPER_LEARNER) if s[Stat.LEARNING] != "none" else "",
        "objective": s.get(Stat.OBJECTIVE, PAPER_OBJECTIVE) if s[Stat.LEARNING] != "none" else "",
        "seed": int(s[Stat.SEED]),
        "spp": render.spp,
        "V": float(s[Stat.V]),
        "V_image": float(s[Stat.V_IMAGE]),
        "T": float(s[Stat.JOB_CLOCK]),
        "epsilon": float(s[Stat.EFFICIENCY_JOB_CLOCK]),
        **{column: relative_efficiency(render, reference, column) for column in EFFICIENCIES},
        "epsilon_rel_weights": weights_efficiency(render, reference),
        "z": z,
        "valid": bool(abs(z) < z_threshold(false_alarm_rate)),
    }


SUMMARISED = ("V", "V_image", "T", "epsilon", *EFFICIENCIES, "epsilon_rel_weights")


def summarise(rows: Sequence[dict]) -> list[dict]:
    """Rows of several seeds -> one row per (scene, name): the mean of every SUMMARISED
    value, its standard error over the seeds (``<key>_se``, NaN for one seed), the seed
    count, whether it is a reference and whether every seed agreed with the ground
    truth; first-seen order."""
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["scene"], row["name"]), []).append(row)
    out = []
    for group in groups.values():
        row = {k: v for k, v in group[0].items() if k not in SUMMARISED and k not in ("seed", "z")}
        row["reference"] = row["learning"] == "none"
        row["seeds"] = len(group)
        row["valid"] = all(r["valid"] for r in group)
        row["z_max"] = max((r["z"] for r in group), key=abs)
        for key in SUMMARISED:
            values = np.array([r[key] for r in group], dtype=np.float64)
            row[key] = float(values.mean())
            row[f"{key}_se"] = (float(values.std(ddof=1) / math.sqrt(len(values)))
                                if len(values) > 1 else math.nan)
        out.append(row)
    return out
