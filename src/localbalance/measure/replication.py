"""The standard error over seeds of an image-level ratio, read pixel by pixel.

A table's value of a render is the mean over its seeds of R_s = A_s / B_s, the ratio of
two image means (for ε_rel per sample, the reference's V over the render's). Every
pixel learns its weights and renders from samples of its own, so a seed's deviation is,
to first order (the delta method), a mean of independent per-pixel parts:

    R_s − R ≈ (1/P) Σ_p u_sp / B,    u_sp = a_sp − R·b_sp,

and Var(R_s) ≈ Σ_p Var(u_p) / (P·B)². Each Var(u_p) is estimated from the spread of
u_p over the seeds, with n − 1 degrees of freedom; their sum has Satterthwaite's
effective degrees of freedom, (Σ s²_p)² / Σ (s²_p)² / (n − 1): many where the variance
is spread over the pixels, few where a few pixels carry it. Three seeds with 2 degrees
of freedom each thus give a band near the normal one on most scenes.

Where pixels share learning (a pooled learner adds its neighbours' sums, within
``pooling.RADIUS``), the units are square blocks of side 2·RADIUS: two pixels further
apart than that share no sums, so a block's sum correlates only with its 8 neighbours',
and those covariances are added (estimated over the seeds like the variances).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..learning.pooling import RADIUS

POOLED_BLOCK = 2 * RADIUS   # the side of a pooled render's unit, in lattice pixels


@dataclass(frozen=True)
class Estimate:
    """The mean over the seeds of a per-seed value, its standard error and the error's
    degrees of freedom (NaN for both with one seed)."""

    value: float
    se: float
    df: float


def _block_sums(u: np.ndarray, block: int) -> np.ndarray:
    """(n, H, W) -> (n, H/block, W/block) sums over square blocks (ValueError where the
    lattice is no whole number of blocks)."""
    n, H, W = u.shape
    if H % block or W % block:
        raise ValueError(f"a {H}x{W} lattice is no whole number of {block}x{block} blocks")
    return u.reshape(n, H // block, block, W // block, block).sum(axis=(2, 4))


def _neighbour_products(e: np.ndarray) -> np.ndarray:
    """(n, h, w) centred block sums -> per block and seed the sum of its products with
    itself and its 8 neighbours (zero beyond the lattice)."""
    padded = np.pad(e, ((0, 0), (1, 1), (1, 1)))
    h, w = e.shape[1:]
    around = sum(padded[:, 1 + dy:1 + dy + h, 1 + dx:1 + dx + w] for dy in (-1, 0, 1) for dx in (-1, 0, 1))
    return e * around


def ratio_over_seeds(numerators: np.ndarray, denominators: np.ndarray, pooled: bool = False) -> Estimate:
    """The mean over the seeds of A_s / B_s, A_s and B_s the image means of per-pixel
    ``numerators`` and ``denominators`` (n, H, W), each seed's pair from the same
    samples; its standard error and degrees of freedom from the pixels' spread over the
    seeds (module docstring). ``pooled``: pixels share learning within pooling.RADIUS."""
    a, b = np.asarray(numerators, np.float64), np.asarray(denominators, np.float64)
    if a.shape != b.shape or a.ndim != 3:
        raise ValueError(f"ratio_over_seeds: numerators {a.shape} and denominators {b.shape}; "
                         "allowed: the same (seeds, H, W)")
    n, P = a.shape[0], a[0].size
    A, B = a.mean(axis=(1, 2)), b.mean(axis=(1, 2))
    value = float(np.mean(A / B))
    if n < 2:
        return Estimate(value, math.nan, math.nan)
    B_mean = float(B.mean())
    u = a - value * b
    if pooled:
        e = _block_sums(u, POOLED_BLOCK)
        e = e - e.mean(axis=0)
        parts = (_neighbour_products(e).sum(axis=0) / (n - 1)).ravel()
    else:
        parts = u.reshape(n, -1).var(axis=0, ddof=1)
    total = float(parts.sum())
    if not total > 0:   # every seed the same: no spread to measure
        return Estimate(value, 0.0 if total == 0 else math.nan, math.nan)
    se = math.sqrt(total / n) / (P * abs(B_mean))
    df = total ** 2 / float(np.sum(parts ** 2) / (n - 1))
    return Estimate(value, se, df)


def welch_satterthwaite(relative_errors: tuple[float, ...], dfs: tuple[float, ...]) -> float:
    """The degrees of freedom of a product or ratio of independent estimates with these
    relative standard errors and degrees of freedom (of a sum or difference with these
    standard errors), Welch–Satterthwaite: (Σ e²)² / Σ e⁴/ν. NaN where any is NaN; an
    error of zero counts for nothing, an infinite ν for no term."""
    if any(math.isnan(x) for x in (*relative_errors, *dfs)):
        return math.nan
    total = sum(e * e for e in relative_errors)
    if total == 0:
        return math.inf
    denominator = sum(e ** 4 / nu for e, nu in zip(relative_errors, dfs, strict=True) if math.isfinite(nu) and e)
    return math.inf if denominator == 0 else total ** 2 / denominator
