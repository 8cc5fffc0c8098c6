"""The learners: how each pixel's weights follow from the learning samples (docs/learners.md).

Every learner reads the same learning passes (per-pixel sums, sums.sample_terms) and
takes one step per iteration; they differ in what they estimate from the sums and which
samples they use:

- newton: the paper's Newton step on V, from the iteration's M samples, per pixel.
- grid: the second moment E[F²] at every candidate weight of a grid
  (sums.candidates), estimated from the iteration's samples drawn at the current
  weights w by E_w[F² p_w / p_g] = ∫ f² / p_g, and its minimum (refined between grid
  points by a parabola per axis).
- reuse: a sample drawn with any earlier weights w_k estimates ∫ f²/p_g just as well, so
  ``*-reuse`` adds every iteration's grid sums: iteration k uses all k·M samples.
- pooling: ``*-pooled`` adds the neighbours' sums, cross-bilaterally weighted (pooling.py).
- adam: the path-guiding baseline: the weights as softmax(θ) (logistic for two
  strategies), one Adam step per iteration on ∇_θ J from the iteration's samples.
- control variate: ``*-cv`` learns the weights as its estimate does, and alongside them
  the coefficients of optimal MIS's control variate (control.py) from the same learning
  passes; each pass applies those of the passes before it, the final render those of all.

The objective J is V (``variance``, the paper's) or, for ``efficiency``, the pixel's share of
the image's V̄·c̄ (newton.Efficiency): c̄·V(w) + V̄·c(w), c(w) = Σ_s w_s c_s with c_s the
mean number of rays traced by a sample that picked strategy s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..defaults import W_MIN
from ..vocabulary import OBJECTIVES, PAPER_OBJECTIVE
from . import newton, pooling
from .sums import DERIVATIVE_SUMS, GRID_STEP, SUM_GROUPS, candidates, cost_per_strategy

# Adam (Kingma and Ba 2015) on θ: the first steps move each θ_s by about the rate, so α =
# logistic(θ_B − θ_L) crosses from 0.5 to the clamp (θ_B − θ_L = ±2.2) in about 8 steps.
ADAM_RATE, ADAM_BETAS, ADAM_EPSILON = 0.15, (0.9, 0.999), 1e-8


# What a learner estimates from the sums, each taking its step by a method of Learner.
ESTIMATES = ("newton", "grid", "adam")


@dataclass(frozen=True)
class Spec:
    """One learner: its estimate (one of ESTIMATES), whether it reuses earlier iterations,
    pools neighbours and learns the control variate's coefficients, and a line for --help."""

    estimate: str
    reuse: bool = False
    pooled: bool = False
    summary: str = ""
    control_variate: bool = False

    def __post_init__(self):
        if self.estimate not in ESTIMATES:
            raise ValueError(f"learner estimate: must be one of {', '.join(ESTIMATES)}, got {self.estimate!r}")


# The paper's learner with the control variate: the figure of the control variate compares the two.
CONTROL_VARIATE = "newton-cv"

LEARNERS = {
    "newton": Spec("newton", summary="the paper's Newton step, per pixel, on the iteration's samples"),
    "newton-pooled": Spec("newton", pooled=True, summary="Newton on the sums pooled over similar neighbours"),
    "grid": Spec("grid", summary="the best of a grid of candidate weights, on the iteration's samples"),
    "grid-reuse": Spec("grid", reuse=True, summary="the grid on every iteration's samples, reweighted"),
    "grid-reuse-pooled": Spec("grid", reuse=True, pooled=True,
                              summary="the grid on every iteration's samples, pooled over similar neighbours"),
    "adam": Spec("adam", summary="Adam on softmax(θ) (Müller et al.'s BSDF-sampling fraction)"),
    CONTROL_VARIATE: Spec("newton", control_variate=True,
                          summary="Newton's weights with optimal MIS's control variate, learned from the same samples"),
}

# Sums added over every iteration: those that do not depend on the weights (the guides,
# the cost per strategy) whatever the learner; with reuse also the grid's.
_COST = ("picks", "rays")
_ALWAYS_ADDED = ("count",) + _COST + SUM_GROUPS["guides"]
_REUSED = ("grid",)


def unknown(learner: str, objective: str) -> tuple[str, str] | None:
    """(field, what it allows) for the first of the names that is not a learner or an
    objective; None when both are."""
    for field, name, allowed in (("learner", learner, LEARNERS), ("objective", objective, OBJECTIVES)):
        if name not in allowed:
            return field, f"must be one of {', '.join(allowed)}, got {name!r}"
    return None


class Learner:
    """One learner's state over the iterations of one run (P pixels, ``size`` = (W, H))."""

    def __init__(self, name: str, strategies: int, size: tuple[int, int], objective: str = PAPER_OBJECTIVE):
        bad = unknown(name, objective)
        if bad:
            raise ValueError(": ".join(bad))
        self.spec, self.objective = LEARNERS[name], objective
        self.strategies, self.size = strategies, size
        self.candidates, self.coordinates = candidates(strategies)
        # grid coordinates (offset by 1, so that every neighbour has a cell) -> candidate, or −1
        self._table = np.full((self.coordinates.max() + 3,) * self.coordinates.shape[1], -1)
        self._table[tuple((self.coordinates + 1).T)] = np.arange(len(self.coordinates))
        self.added: dict[str, np.ndarray] = {}   # sums over every iteration
        self.adam = None
        # the sums its step reads (those that pooling filters)
        estimate = ("grid",) if self.spec.estimate == "grid" else DERIVATIVE_SUMS[strategies] + ("F2",)
        self._read = estimate + ("count",) + (_COST if objective == "efficiency" else ())

    @property
    def groups(self) -> frozenset:
        """The sum groups (SUM_GROUPS) its learning passes must compute."""
        return frozenset({"grid"} if self.spec.estimate == "grid" else set()) | \
            frozenset({"guides"} if self.spec.pooled else set()) | \
            frozenset({"control"} if self.spec.control_variate else set())

    def step(self, weights: np.ndarray, sums: dict[str, np.ndarray], M: int) -> np.ndarray:
        """The weights (P, S) after an iteration of M samples per pixel at ``weights``."""
        sums = dict(sums, count=np.full(len(weights), float(M)))
        for key in _ALWAYS_ADDED + (_REUSED if self.spec.reuse else ()):
            if key in sums:
                self.added[key] = self.added.get(key, 0.0) + sums[key]
        # the cost per strategy does not depend on the weights: from every iteration's samples
        data = dict(sums, **{k: v for k, v in self.added.items() if self.spec.reuse or k in _COST})
        if self.spec.pooled:
            used = {k: data[k] for k in self._read}
            data = pooling.pool(used, pooling.kernel(pooling.guides(self.added), self.size), self.size)
        efficiency = (newton.Efficiency.of(weights, sums, M, cost_per_strategy(data))
                      if self.objective == "efficiency" else None)
        step = {"newton": self._newton_step, "grid": self._grid_step, "adam": self._adam_step}[self.spec.estimate]
        return step(weights, data, efficiency).astype(np.float32)

    def _newton_step(self, weights, data, efficiency):
        """The paper's Newton step (newton.newton_step), on the iteration's (or pooled) sums."""
        return newton.newton_step(weights, data, data["count"], efficiency)

    # ------------------------------------------------------------------ grid

    def _grid_step(self, weights, data, efficiency):
        """The candidate of least J, moved to the vertex of the parabola through it and its
        two neighbours along each axis of the grid. J = E[F²] (V but for I², the same for
        every candidate), or c̄·E[F²] + V̄·c for the efficiency objective."""
        J = data["grid"] / data["count"][:, None]
        if efficiency is not None:
            J = efficiency.c_mean * J + efficiency.V_mean * (efficiency.cost @ self.candidates.T)
        informed = np.all(np.isfinite(J), axis=1) & (J.max(axis=1) > J.min(axis=1))
        J = np.where(informed[:, None], J, 0.0)
        best = np.argmin(J, axis=1)
        free = slice(1, 2) if self.strategies == 2 else slice(0, 2)   # (w_B) or (w_L, w_B)
        x = self.candidates[best][:, free].copy()
        rows = np.arange(len(J))
        for axis, step in enumerate(np.eye(self.coordinates.shape[1], dtype=int)):
            lower = self._table[tuple((self.coordinates[best] + 1 - step).T)]
            upper = self._table[tuple((self.coordinates[best] + 1 + step).T)]
            both = (lower >= 0) & (upper >= 0)
            a, b, c = J[rows, np.where(both, lower, best)], J[rows, best], J[rows, np.where(both, upper, best)]
            curvature = a - 2 * b + c
            x[:, axis] += np.divide(0.5 * GRID_STEP[self.strategies] * (a - c), curvature,
                                    out=np.zeros(len(J)), where=both & (curvature > 0))
        if self.strategies == 2:
            α = np.clip(x[:, 0], W_MIN, 1 - W_MIN)
            out = np.stack([1 - α, α], axis=1)
        else:
            out = newton.project_weights(np.concatenate([x, 1 - x.sum(axis=1, keepdims=True)], axis=1))
        return np.where(informed[:, None], out, weights)

    # ------------------------------------------------------------------ adam

    def _adam_step(self, weights, data, efficiency):
        """One Adam step on θ, w = softmax(θ), with ∂J/∂θ_j = w_j (g_j − Σ_i w_i g_i)."""
        n = data["count"]
        if self.strategies == 2:
            dJ = -data["F2r"] / n
            if efficiency is not None:
                dJ = efficiency.c_mean * dJ + efficiency.gradient()[:, 0]
            g = np.stack([np.zeros_like(dJ), dJ], axis=1)
        else:
            grad, _ = newton.gradient_hessian(data, n, efficiency)
            g = np.concatenate([grad, np.zeros((len(grad), 1))], axis=1)
        # dimensionless: the same rate for every pixel, whatever its brightness
        scale = data["F2"] / n * (1.0 if efficiency is None else efficiency.c_mean)
        g = np.divide(g, scale[:, None], out=np.zeros_like(g), where=scale[:, None] > 0)
        w = weights.astype(np.float64)
        g_θ = w * (g - np.sum(w * g, axis=1, keepdims=True))
        if self.adam is None:
            self.adam = {"θ": np.log(w), "m": np.zeros_like(w), "v": np.zeros_like(w), "t": 0}
        s, (β1, β2) = self.adam, ADAM_BETAS
        s["t"] += 1
        s["m"] = β1 * s["m"] + (1 - β1) * g_θ
        s["v"] = β2 * s["v"] + (1 - β2) * g_θ ** 2
        m_hat, v_hat = s["m"] / (1 - β1 ** s["t"]), s["v"] / (1 - β2 ** s["t"])
        θ = s["θ"] - ADAM_RATE * m_hat / (np.sqrt(v_hat) + ADAM_EPSILON)
        e = np.exp(θ - θ.max(axis=1, keepdims=True))
        out = newton.project_weights(e / e.sum(axis=1, keepdims=True))
        s["θ"] = np.log(out)
        return out
