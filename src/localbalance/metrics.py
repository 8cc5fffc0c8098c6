"""Per-pixel variance, image variance V and efficiency ε = 1/(V·T) (method.md §3)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


# Rec. 709 luminance, as mi.luminance
LUMINANCE = np.array([0.212671, 0.715160, 0.072169])


def luminance(rgb: np.ndarray) -> np.ndarray:
    """Luminance of RGB values (last axis), the scalar ``f`` of method.md §2."""
    return np.asarray(rgb) @ LUMINANCE


def pooled_variance(phases: Sequence[dict[str, np.ndarray]], counts: Sequence[int]) -> np.ndarray:
    """Per-pixel per-sample variance of the luminance over phases of different weights.

    Each phase (one set of weights, ``n`` samples per pixel) contributes its own squared
    deviations about its own mean; the pooled estimate divides by Σ n − #phases, so it is
    unbiased whenever every phase is.
    """
    deviations = sum(p["yy"] - p["y"] ** 2 / n for p, n in zip(phases, counts))
    dof = sum(counts) - len(counts)
    if dof <= 0:
        raise ValueError("pooled_variance: needs at least two samples per pixel in one phase")
    return np.maximum(deviations, 0.0) / dof


def efficiency(V: float, T: float) -> float:
    """ε = 1 / (V · T)."""
    return float(1.0 / (V * T)) if V > 0 and T > 0 else float("inf")


def standard_error_of_mean(variance: np.ndarray, spp: int) -> float:
    """Standard error of the image-mean luminance from per-pixel per-sample variances."""
    return float(np.sqrt(np.sum(variance) / spp) / variance.size)
