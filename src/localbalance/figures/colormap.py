"""The colour map of the weights (the supplemental's, drawn by the colormap kind).

Weights (w_light, w_brdf, w_uniform) map to ``w / max(w)`` as RGB: pure light sampling
is red, pure BRDF green, pure uniform blue, equal weights white. Two strategies
(w_uniform = 0) lie on the red–yellow–green diagonal, α = 0.5 yellow. Weights below
the clamp (0.1) are the region the learning excludes (hatched in its figure).
"""

from __future__ import annotations

import numpy as np

from ..defaults import W_MIN as CLAMP  # the learning's clamp, drawn hatched


def weights_to_rgb(weights: np.ndarray) -> np.ndarray:
    """(..., S) weights in the order light, brdf[, uniform] -> (..., 3) RGB in [0, 1]."""
    w = np.clip(np.asarray(weights, dtype=np.float64), 0.0, None)
    if w.shape[-1] == 2:
        w = np.concatenate([w, np.zeros(w.shape[:-1] + (1,))], axis=-1)
    top = w.max(axis=-1, keepdims=True)
    return np.divide(w, top, out=np.zeros_like(w), where=top > 0)


def alpha_to_rgb(alpha: np.ndarray) -> np.ndarray:
    """Two strategies: α (the BRDF weight) -> RGB, 0 red, 0.5 yellow, 1 green."""
    alpha = np.asarray(alpha, dtype=np.float64)
    return weights_to_rgb(np.stack([1.0 - alpha, alpha], axis=-1))


def excluded(weights: np.ndarray, clamp: float = CLAMP) -> np.ndarray:
    """Where some weight lies below the clamp, (...) bool (S = 3 strategies)."""
    return (np.asarray(weights) < clamp - 1e-9).any(axis=-1)


def simplex(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The triangle of three weights on an n×n grid: (n, n, 3) weights and inside mask.

    Corners: light bottom left (0, 0), BRDF bottom right (1, 0), uniform top (0.5, √3/2).
    """
    x, y = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, np.sqrt(3) / 2, n))
    w_uniform = y / (np.sqrt(3) / 2)
    w_brdf = x - 0.5 * w_uniform
    w = np.stack([1.0 - w_brdf - w_uniform, w_brdf, w_uniform], axis=-1)
    return w, (w >= -1e-9).all(axis=-1)
