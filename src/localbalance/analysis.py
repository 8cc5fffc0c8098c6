"""Measurements of renders (method.md §3): efficiency, relative efficiency, per-pixel
efficiency maps, and the check of each render against the ground truth.

A render folder is what `localbalance render` / `groundtruth` writes: ``image.exr``
(RGB mean), ``variance.exr`` (``Y``: per-pixel per-sample variance of the
luminance), ``stats.json``, and for learned renders ``weights.exr`` and
``weights_history.npz``.
"""

from __future__ import annotations

import json
import math
import statistics
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np

from .exr import read_exr, read_rgb
from .metrics import luminance, standard_error_of_mean

STRATEGY_CHANNELS = ("light", "brdf", "uniform")


@dataclass(frozen=True)
class Render:
    """One render folder, read lazily."""

    path: Path

    @cached_property
    def stats(self) -> dict:
        return json.loads((Path(self.path) / "stats.json").read_text())

    @cached_property
    def image(self) -> np.ndarray:
        """(H, W, 3) mean radiance."""
        return read_rgb(Path(self.path) / "image.exr")

    @cached_property
    def variance(self) -> np.ndarray:
        """(H, W) per-sample variance of the luminance, s²."""
        return read_exr(Path(self.path) / "variance.exr")["Y"].astype(np.float64)

    @cached_property
    def weights(self) -> np.ndarray | None:
        """(H, W, S) final weights in the order light, brdf[, uniform]; None without learning."""
        path = Path(self.path) / "weights.exr"
        if not path.exists():
            return None
        channels = read_exr(path)
        return np.stack([channels[c] for c in STRATEGY_CHANNELS if c in channels], axis=-1)

    @cached_property
    def history(self) -> np.ndarray | None:
        """(K+1, H, W, S) weights before iteration 1 ... after iteration K; None without it."""
        path = Path(self.path) / "weights_history.npz"
        if not path.exists():
            return None
        with np.load(path) as data:
            return data["weights"]

    @property
    def spp(self) -> int:
        """Samples per pixel in the image (N, less the learning samples if they were left out)."""
        return int(self.stats.get("spp_image", self.stats["spp"]))


def mean_and_error(render: Render) -> tuple[float, float]:
    """Image mean luminance and its standard error sqrt(Σ s²/N) / n_pixels.

    Pixels are independent, each pixel mean has variance s²/N.
    """
    return float(luminance(render.image).mean()), standard_error_of_mean(render.variance, render.spp)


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


def relative_efficiency(render: Render, reference: Render, per_sample: bool = False) -> float:
    """ε_rel = ε / ε_reference, ε = 1/(V·T) (or the time-free 1/(V·N))."""
    key = "efficiency_per_sample" if per_sample else "efficiency"
    return float(render.stats[key]) / float(reference.stats[key])


def efficiency_map(render: Render, reference: Render) -> np.ndarray:
    """Per-pixel ε_rel = (s²_ref·T_ref) / (s²·T); NaN where either variance is 0 (no signal)."""
    num = reference.variance * float(reference.stats["time_s"])
    den = render.variance * float(render.stats["time_s"])
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = num / den
    ratio[(num <= 0) | (den <= 0) | ~np.isfinite(ratio)] = np.nan
    return ratio


def mean_weights(history: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """(K+1, S) mean weight per iteration over the pixels of ``mask`` (all when None)."""
    if mask is None:
        return history.mean(axis=(1, 2))
    return history[:, mask].mean(axis=1)


def measure(render: Render, reference: Render, groundtruth: Render, false_alarm_rate: float) -> dict:
    """One table row: configuration, V, T, ε, ε_rel (timed and per sample), z, pass."""
    s = render.stats
    z = z_score(render, groundtruth)
    return {
        "strategies": len(s["strategies"]),
        "learning": s["learning"],
        "learn_spp": int(s["learn_spp"]),
        "iterations": int(s["iterations"]),
        "alpha0": s.get("alpha0"),
        "spp": render.spp,
        "V": float(s["variance"]),
        "T": float(s["time_s"]),
        "epsilon": float(s["efficiency"]),
        "epsilon_rel": relative_efficiency(render, reference),
        "epsilon_rel_per_sample": relative_efficiency(render, reference, per_sample=True),
        "z": z,
        "valid": bool(abs(z) < z_threshold(false_alarm_rate)),
    }
