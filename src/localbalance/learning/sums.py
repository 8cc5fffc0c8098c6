"""The per-pixel sums of a learning pass, which every learner (learners.py) reads.

A learning pass sums per pixel what each sample tells the learners (``sample_terms`` of a
``LearningSample``); the names of the sums say what they sum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import W_MIN
from . import control

# The per-pixel sums of a learning pass, by strategy count. Two strategies (α = w_B):
#   F2r  = Σ F² r   = −M V'(α),   F2rr = Σ F² r² = M V''(α) / 2,   r = (p_B − p_L) / p_α.
# Three, in (α, β) = (w_L, w_B), d_1 = (p_U − p_L)/p, d_2 = (p_U − p_B)/p:
#   (F2d1, F2d2) = M ∇V,   [[F2d1d1, F2d1d2], [F2d1d2, F2d2d2]] = M H / 2.
DERIVATIVE_SUMS = {2: ("F2r", "F2rr"), 3: ("F2d1", "F2d2", "F2d1d1", "F2d1d2", "F2d2d2")}


# Further sums a learner may ask a learning pass for (``sample_terms``), by group:
#   grid:   Σ F² p_w / p_g per candidate g of ``candidates`` (the second moment at g, reused),
#   guides: Σ normal, Σ BSDF id, Σ depth at the primary hit, Σ [light sample reached its emitter],
#   control: Σ h hᵀ and Σ F h, the moments of the control variate's coefficients (control.py).
# Every learning pass also sums F², Y (the luminance of F), and per strategy s the samples
# that picked it (picks) and the rays they traced (rays).
SUM_GROUPS = {"grid": ("grid",), "guides": ("normal", "material", "depth", "lit"), "control": ("cv_hh", "cv_Fh")}

# The candidate grid's spacing: 17 values of α for two strategies, 36 weight triples for three.
GRID_STEP = {2: 0.05, 3: 0.1}


@dataclass
class LearningSample:
    """What one primary-hit sample tells the learners: Dr.Jit arrays, one lane per sample."""

    F2: object       # (luminance of the learning integrand F)²
    Y: object        # the luminance of F
    r: tuple         # the density ratios of DERIVATIVE_SUMS (0 for delta lobes, failed samples)
    p_s: tuple       # each strategy's density of the sampled direction, order of STRATEGIES
    p: object        # the mixture's density, p_w = Σ_s w_s p_s
    delta: object    # a delta lobe at x: BSDF sampling only, the weights do not act
    pick: object     # the index of the strategy that sampled
    rays: object     # the rays the sample traced: its cost
    normal: object   # at the primary hit, on the camera's side (0 for a miss)
    material: object # the BSDF's number there (integrator.material_numbers; 0 for a miss)
    depth: object    # the distance to it
    lit: object      # a light sample that reached its emitter
    h: tuple         # the control variate's h_k per strategy (control.py; 0 where x is no mixture's)
    F: object        # the learning integrand's RGB estimate


def candidates(strategies: int) -> tuple[np.ndarray, np.ndarray]:
    """The candidate weights (G, S) of the grid learners, and their integer grid coordinates:
    (G, 1) for two strategies (of α = w_B), (G, 2) for three (of (w_L, w_B); w_U the rest)."""
    h = GRID_STEP[strategies]
    n = int(round((1 - strategies * W_MIN) / h))
    if strategies == 2:
        index = np.arange(n + 1)[:, None]
        α = W_MIN + h * index[:, 0]
        return np.stack([1 - α, α], axis=1), index
    index = np.array([(i, j) for i in range(n + 1) for j in range(n + 1 - i)])
    w = W_MIN + h * index
    return np.concatenate([w, 1 - w.sum(axis=1, keepdims=True)], axis=1), index


def sample_terms(sample: LearningSample, groups=frozenset()) -> dict[str, list]:
    """Per-sample terms of a learning pass (Dr.Jit arrays): DERIVATIVE_SUMS, F2, Y, picks and
    rays, and those of the ``groups`` of SUM_GROUPS."""
    import drjit as dr   # the sums' arithmetic only; this module stays importable without a variant

    F2, r = sample.F2, sample.r
    if len(r) == 1:
        terms = {"F2r": [F2 * r[0]], "F2rr": [F2 * r[0] * r[0]]}
    else:
        d1, d2 = r
        terms = {"F2d1": [F2 * d1], "F2d2": [F2 * d2],
                 "F2d1d1": [F2 * d1 * d1], "F2d1d2": [F2 * d1 * d2], "F2d2d2": [F2 * d2 * d2]}
    S = len(sample.p_s)
    picked = [sample.pick == s for s in range(S)]
    terms |= {"F2": [F2], "Y": [sample.Y],
              "picks": [dr.select(k, 1.0, 0.0) for k in picked],
              "rays": [dr.select(k, sample.rays, 0.0) for k in picked]}
    if "grid" in groups:
        grid = []
        for w_g in candidates(S)[0]:
            p_g = sum(float(w) * p for w, p in zip(w_g, sample.p_s))
            grid.append(F2 * dr.select(sample.delta, 1.0, dr.select(p_g > 0, sample.p * dr.rcp(p_g), 0.0)))
        terms["grid"] = grid
    if "control" in groups:
        terms |= control.moment_terms(sample.h, sample.F)
    if "guides" in groups:
        terms |= {"normal": list(sample.normal), "material": [sample.material],
                  "depth": [sample.depth], "lit": [dr.select(sample.lit, 1.0, 0.0)]}
    return terms


def variance(sums: dict[str, np.ndarray], M) -> np.ndarray:
    """V at the pass's weights, per pixel, from its F² and F sums over M samples."""
    return sums["F2"] / M - (sums["Y"] / M) ** 2


def cost_per_strategy(sums: dict[str, np.ndarray]) -> np.ndarray:
    """c_s (P, S): the mean rays of a sample that picked strategy s, per pixel; the image's
    mean for s where a pixel has no such sample."""
    picks, rays = np.atleast_2d(sums["picks"]), np.atleast_2d(sums["rays"])
    overall = rays.sum(axis=0) / np.maximum(picks.sum(axis=0), 1)
    return np.where(picks > 0, rays / np.maximum(picks, 1e-300), overall)
