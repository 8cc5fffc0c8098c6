"""Per-pixel Newton steps on the variance of the one-sample mixture (method.md §2).

Inputs are the per-pixel sums of a learning pass of M samples (``derivative_terms``,
named after what they sum); weights are (P, S) arrays in the order (light, BRDF[, uniform]).
"""

from __future__ import annotations

import numpy as np

W_MIN = 0.1   # every weight stays in [0.1, 1 − 0.1·(S−1)]: the supplemental's clamp

# The strategies at the primary hit, by count, in the order of every weight array.
STRATEGIES = {2: ("light", "brdf"), 3: ("light", "brdf", "uniform")}


def reference_weights(strategies: int) -> tuple[float, ...]:
    """The reference every efficiency is relative to: α = 0.5 (two), 1/3 each (three)."""
    return (0.5, 0.5) if strategies == 2 else (1 / 3,) * 3

# The per-pixel sums of a learning pass, by strategy count. Two strategies (α = w_B):
#   F2r  = Σ F² r   = −M V'(α),   F2rr = Σ F² r² = M V''(α) / 2,   r = (p_B − p_L) / p_α.
# Three, in (α, β) = (w_L, w_B), d_1 = (p_U − p_L)/p, d_2 = (p_U − p_B)/p:
#   (F2d1, F2d2) = M ∇V,   [[F2d1d1, F2d1d2], [F2d1d2, F2d2d2]] = M H / 2.
DERIVATIVE_SUMS = {2: ("F2r", "F2rr"), 3: ("F2d1", "F2d2", "F2d1d1", "F2d1d2", "F2d2d2")}


def derivative_terms(F2, r) -> dict[str, list]:
    """Per-sample terms of DERIVATIVE_SUMS from F² and the density ratios r (Dr.Jit arrays)."""
    if len(r) == 1:
        return {"F2r": [F2 * r[0]], "F2rr": [F2 * r[0] * r[0]]}
    d1, d2 = r
    return {"F2d1": [F2 * d1], "F2d2": [F2 * d2],
            "F2d1d1": [F2 * d1 * d1], "F2d1d2": [F2 * d1 * d2], "F2d2d2": [F2 * d2 * d2]}


def newton_two(weights: np.ndarray, sums: dict[str, np.ndarray], M: int) -> np.ndarray:
    """One 1-D Newton step on α = w_B: α − V'/V'', clamped to [0.1, 0.9].

    V' ≈ −(1/M) Σ F² r and V'' ≈ (2/M) Σ F² r²; pixels with V'' = 0 (no information)
    keep their α.
    """
    α = weights[:, 1].astype(np.float64)
    dV = -sums["F2r"] / M
    d2V = 2.0 * sums["F2rr"] / M
    informed = np.isfinite(dV) & np.isfinite(d2V) & (d2V > 0)
    step = np.divide(dV, d2V, out=np.zeros_like(α), where=informed)
    α_next = np.where(informed, np.clip(α - step, W_MIN, 1 - W_MIN), α)
    return np.stack([1 - α_next, α_next], axis=1)


def gradient_hessian(sums: dict[str, np.ndarray], M: int) -> tuple[np.ndarray, np.ndarray]:
    """∇V (P, 2) and H (P, 2, 2) in (α, β) = (w_L, w_B), w_U = 1 − α − β."""
    grad = np.stack([sums["F2d1"], sums["F2d2"]], axis=1) / M
    H = 2.0 / M * np.stack([np.stack([sums["F2d1d1"], sums["F2d1d2"]], axis=1),
                            np.stack([sums["F2d1d2"], sums["F2d2d2"]], axis=1)], axis=1)
    return grad, H


def newton_three(weights: np.ndarray, sums: dict[str, np.ndarray], M: int,
                 region: str = "model") -> np.ndarray:
    """One 2-D Newton step on (w_L, w_B), kept in the region {w ≥ 0.1, Σ w = 1}.

    The step is taken only where the Hessian is positive definite (det > 0, trace > 0).
    ``region="model"``: the minimum of the step's quadratic model over the region (where
    the model's minimum lies outside it, on the nearest edge in H's metric).
    ``region="project"``: the model's minimum, then the Euclidean projection onto the
    region, as method.md §2 writes it. They agree where the minimum is inside; on the
    boundary, where direct lighting puts every pixel's optimum (w_U = 0.1), a nearly
    singular H makes the projection give up the light weight (tests/test_core_review.py
    measures it), so the model's minimum is the default.
    """
    grad, H = gradient_hessian(sums, M)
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


def newton_step(weights: np.ndarray, sums: dict[str, np.ndarray], M: int) -> np.ndarray:
    """The Newton step for the strategy count of ``weights`` (2 or 3 columns)."""
    step = newton_two if weights.shape[1] == 2 else newton_three
    return step(weights, sums, M)


def check_budget(spp: int, learn_spp: int, iterations: int) -> None:
    """Raise ValueError unless the learning budget M·K fits in the total budget N."""
    if learn_spp * iterations > spp:
        raise ValueError(f"the total budget N = {spp} must be at least the learning budget "
                         f"M*K = {learn_spp}*{iterations} = {learn_spp * iterations}")


def check_weights(weights: tuple[float, ...]) -> None:
    """Raise ValueError unless ``weights`` sum to 1 and each is ≥ 0.1 (the clamp region)."""
    if abs(sum(weights) - 1.0) > 1e-6:
        raise ValueError(f"weights must sum to 1, got {sum(weights):g}")
    if min(weights) < W_MIN - 1e-9:
        raise ValueError(f"each weight must be at least {W_MIN} (so at most {1 - W_MIN * (len(weights) - 1):g})")
