"""Per-pixel Newton steps on the variance of the one-sample mixture, and the efficiency
objective, from the sums of a learning pass (sums.py).

Weights are (P, S) arrays in the order (light, BRDF[, uniform]).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import W_MIN
from .sums import variance

@dataclass(frozen=True)
class Efficiency:
    """The efficiency objective. The image's ε = 1/(V̄·c̄) (means over the pixels of V and of
    a sample's cost c) changes with a pixel's weights by c̄·dV + V̄·dc, so each pixel
    minimises J(w) = c̄·V(w) + V̄·c(w), c(w) = Σ_s w_s c_s; V̄ and c̄ at the current weights."""

    cost: np.ndarray      # c_s (P, S): rays per sample of each strategy
    V_mean: float         # V̄
    c_mean: float         # c̄

    @classmethod
    def of(cls, weights: np.ndarray, sums: dict[str, np.ndarray], M: int,
           cost: np.ndarray) -> Efficiency:
        """The objective at ``weights``, from an iteration's own sums of M samples per pixel."""
        return cls(cost, float(np.mean(variance(sums, M))), float(np.mean(np.sum(weights * cost, axis=1))))

    def gradient(self) -> np.ndarray:
        """V̄ ∇c (P, S − 1): in α = w_B (two strategies) or in (w_L, w_B), w_U = the rest."""
        c = self.cost
        return self.V_mean * (c[:, 1:2] - c[:, :1] if c.shape[1] == 2 else c[:, :2] - c[:, 2:3])


def newton_two(weights: np.ndarray, sums: dict[str, np.ndarray], M,
               efficiency: Efficiency | None = None) -> np.ndarray:
    """One 1-D Newton step on α = w_B: α − J'/J'', clamped to [0.1, 0.9].

    J = V, with V' ≈ −(1/M) Σ F² r and V'' ≈ (2/M) Σ F² r²; or the ``efficiency``
    objective, J' = c̄ V' + V̄ c', J'' = c̄ V'' (c is linear). Pixels with J'' ≤ 0 (no
    information) keep their α. M is a sample count, per pixel or for all.
    """
    α = weights[:, 1].astype(np.float64)
    dJ = -sums["F2r"] / M
    d2J = 2.0 * sums["F2rr"] / M
    if efficiency is not None:
        c = efficiency.c_mean
        dJ, d2J = c * dJ + efficiency.gradient()[:, 0], c * d2J
    informed = np.isfinite(dJ) & np.isfinite(d2J) & (d2J > 0)
    step = np.divide(dJ, d2J, out=np.zeros_like(α), where=informed)
    α_next = np.where(informed, np.clip(α - step, W_MIN, 1 - W_MIN), α)
    return np.stack([1 - α_next, α_next], axis=1)


def gradient_hessian(sums: dict[str, np.ndarray], M,
                     efficiency: Efficiency | None = None) -> tuple[np.ndarray, np.ndarray]:
    """∇J (P, 2) and its Hessian H (P, 2, 2) in (α, β) = (w_L, w_B), w_U = 1 − α − β.

    J = V; or the ``efficiency`` objective: ∇J = c̄ ∇V + V̄ ∇c, H_J = c̄ H.
    """
    M = np.asarray(M, dtype=np.float64).reshape(-1, 1)
    grad = np.stack([sums["F2d1"], sums["F2d2"]], axis=1) / M
    H = 2.0 / M[:, :, None] * np.stack([np.stack([sums["F2d1d1"], sums["F2d1d2"]], axis=1),
                                       np.stack([sums["F2d1d2"], sums["F2d2d2"]], axis=1)], axis=1)
    if efficiency is not None:
        grad, H = efficiency.c_mean * grad + efficiency.gradient(), efficiency.c_mean * H
    return grad, H


def newton_three(weights: np.ndarray, sums: dict[str, np.ndarray], M,
                 region: str = "model", efficiency: Efficiency | None = None) -> np.ndarray:
    """One 2-D Newton step on (w_L, w_B), kept in the region {w ≥ 0.1, Σ w = 1}; on J = V,
    or on the ``efficiency`` objective (gradient_hessian).

    The step is taken only where the Hessian is positive definite (det > 0, trace > 0).
    ``region="model"``: the minimum of the step's quadratic model over the region (where
    the model's minimum lies outside it, on the nearest edge in H's metric).
    ``region="project"``: the model's minimum, then the Euclidean projection onto the
    region, as the supplemental writes it (docs/method.md §2). They agree where the minimum is inside; on the
    boundary, where direct lighting puts every pixel's optimum (w_U = 0.1), a nearly
    singular H makes the projection give up the light weight (tests/learning/test_newton.py
    measures it), so the model's minimum is the default.
    """
    grad, H = gradient_hessian(sums, M, efficiency)
    det = H[:, 0, 0] * H[:, 1, 1] - H[:, 0, 1] ** 2
    trace = H[:, 0, 0] + H[:, 1, 1]
    informed = (det > 0) & (trace > 0) & np.all(np.isfinite(grad), axis=1)
    safe_det = np.where(informed, det, 1.0)
    x0 = weights[:, :2].astype(np.float64)
    # H⁻¹ ∇V for a symmetric 2×2 H
    step = np.stack([H[:, 1, 1] * grad[:, 0] - H[:, 0, 1] * grad[:, 1],
                     H[:, 0, 0] * grad[:, 1] - H[:, 0, 1] * grad[:, 0]], axis=1) / safe_det[:, None]
    ab = x0 - np.where(informed[:, None], step, 0.0)
    if region == "model":
        ab = minimise_in_region(x0, grad, np.where(informed[:, None, None], H, np.eye(2)), ab)
    elif region != "project":
        raise ValueError(f"region: must be 'model' or 'project', got {region!r}")
    stepped = np.concatenate([ab, 1 - ab.sum(axis=1, keepdims=True)], axis=1)
    return np.where(informed[:, None], project_weights(stepped), weights)


def minimise_in_region(x0: np.ndarray, grad: np.ndarray, H: np.ndarray, x_free: np.ndarray,
                       w_min: float = W_MIN) -> np.ndarray:
    """Per row, the minimum over the region (a triangle in (w_L, w_B)) of the convex quadratic
    q(x) = ∇V·(x − x0) + ½ (x − x0)ᵀ H (x − x0), whose free minimum is ``x_free``.

    The free minimum where it lies inside; else the best point of the three edges, each
    the 1-D minimum of q along the edge clamped to it.
    """
    hi = 1.0 - 2.0 * w_min
    corners = np.array([[w_min, w_min], [hi, w_min], [w_min, hi]])

    def q(x):
        d = x - x0
        return np.einsum("pi,pi->p", grad, d) + 0.5 * np.einsum("pi,pij,pj->p", d, H, d)

    best, best_q = x_free, np.full(len(x0), np.inf)
    inside = (x_free >= w_min - 1e-12).all(axis=1) & (x_free.sum(axis=1) <= 1.0 - w_min + 1e-12)
    best_q = np.where(inside, q(x_free), best_q)
    for i in range(3):
        a, b = corners[i], corners[(i + 1) % 3]
        e = b - a
        slope = np.einsum("pi,i->p", grad + np.einsum("pij,pj->pi", H, a - x0), e)
        curvature = np.einsum("i,pij,j->p", e, H, e)
        t = np.clip(np.divide(-slope, curvature, out=np.zeros_like(slope), where=curvature > 0), 0.0, 1.0)
        x = a + t[:, None] * e
        qx = q(x)
        better = ~inside & (qx < best_q)
        best = np.where(better[:, None], x, best)
        best_q = np.where(better, qx, best_q)
    return best


def project_weights(w: np.ndarray, w_min: float = W_MIN) -> np.ndarray:
    """Euclidean projection of each row onto {w_i ≥ w_min, Σ w_i = 1}.

    The set is w_min + the simplex of mass 1 − S·w_min; the simplex projection is the
    sort-based one of Held, Wolfe and Crowder (1974).
    """
    w = np.asarray(w, dtype=np.float64)
    S = w.shape[1]
    mass = 1.0 - S * w_min
    v = w - w_min
    u = -np.sort(-v, axis=1)
    css = np.cumsum(u, axis=1) - mass
    k = np.arange(1, S + 1)
    rho = np.count_nonzero(u - css / k > 0, axis=1)
    θ = css[np.arange(len(w)), rho - 1] / rho
    return w_min + np.maximum(v - θ[:, None], 0.0)


def newton_step(weights: np.ndarray, sums: dict[str, np.ndarray], M,
                efficiency: Efficiency | None = None) -> np.ndarray:
    """The Newton step for the strategy count of ``weights`` (2 or 3 columns), on V or on
    the ``efficiency`` objective."""
    if weights.shape[1] == 2:
        return newton_two(weights, sums, M, efficiency)
    return newton_three(weights, sums, M, efficiency=efficiency)
