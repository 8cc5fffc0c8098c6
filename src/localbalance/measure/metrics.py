"""Per-pixel variances, image variance V and efficiency ε = 1/(V·T) (docs/method.md §3).

Each camera ray is shared by a pair of samples (passes.py), so a pass yields two
per-pixel variances of one sample's luminance F:

- eq. 2's, ``E_x[Var(F | x)]``, at a fixed primary hit x: the spread within pairs. It is
  what the supplemental's V measures and what the weights change;
- the jittered image's, ``Var(F) = E_x[Var(F | x)] + Var_x(I(x))``, which adds the
  spread of I over the pixel's footprint: what independent jittered samples show.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np


@functools.cache
def luminance_weights() -> np.ndarray:
    """Mitsuba's luminance weights, mi.luminance of the unit colours (in its scalar RGB
    variant, whatever variant is set): the luminance the passes sum, so that an image's
    mean and the variances of its samples take the same weights."""
    import mitsuba   # loaded once, where a luminance is first asked for

    scalar = mitsuba.scalar_rgb
    return np.array([scalar.luminance(scalar.Color3f(*unit)) for unit in np.eye(3)])


def luminance(rgb: np.ndarray) -> np.ndarray:
    """Luminance of RGB values (last axis), the scalar ``f`` of docs/method.md §2: mi.luminance."""
    return np.asarray(rgb) @ luminance_weights()


def variances(phases: Sequence[dict[str, np.ndarray]], counts: Sequence[int]
              ) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel per-sample variances (eq. 2's, the jittered image's) over phases.

    A phase has one set of weights and ``n`` samples per pixel in ``n/2`` pairs. With
    W = E_x[Var(F | x)] and B = Var_x(I(x)) (which no weight changes), a phase's sums
    have E[Σ pairs] = (n/2)·W_phase and E[yy − y²/n] = (n − 2)·B + (n − 1)·W_phase; so
    W pools the pairs of every phase, B pools the rest, and both are unbiased.
    """
    pairs = sum(p["pairs"] for p in phases)
    n_pairs = sum(n // 2 for n in counts)
    W = pairs / n_pairs
    within = sum((p["yy"] - p["y"] ** 2 / n) - (n - 1) * p["pairs"] / (n // 2)
                 for p, n in zip(phases, counts))
    dof = sum(n - 2 for n in counts)
    if dof <= 0:
        raise ValueError("variances: needs a phase of at least 4 samples per pixel")
    B = within / dof
    return np.maximum(W, 0.0), np.maximum(W + B, 0.0)


def variance_of_mean(V_eq2: np.ndarray, V_image: np.ndarray) -> np.ndarray:
    """N times the variance of a pixel's mean of N samples in pairs: 2·Var(F) − W.

    The two samples of a pair share their footprint term B, so the mean counts it
    twice as often as independent samples would: (2B + W)/N = (2·V_image − V_eq2)/N.
    """
    return np.maximum(2.0 * V_image - V_eq2, 0.0)


def efficiency(V: float, T: float) -> float:
    """ε = 1 / (V · T), T a time or a sample count; inf where V is 0 (nothing varies).
    ValueError for T ≤ 0: a clock that read no time is a fault, not an infinite efficiency."""
    if not T > 0:
        raise ValueError(f"efficiency 1/(V·T) needs T > 0, got T = {T}")
    return float(1.0 / (V * T)) if V > 0 else float("inf")


def standard_error_of_mean(variance: np.ndarray, spp: int) -> float:
    """Standard error of the image-mean luminance from per-pixel (N × variance of the mean)."""
    return float(np.sqrt(np.sum(variance) / spp) / variance.size)
