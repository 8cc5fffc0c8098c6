"""The control variate of optimal MIS at the primary hit (Kondapaneni et al. 2019), per pixel
(docs/learners.md, "Beyond any α").

For one sample of the mixture p_w = Σ_k w_k p_k, let h_k = p_k(ω) / p_w(ω) when the picked
strategy j produced a direction ω, and h_k = [k = j] / w_j when it failed (no direction,
or one its own density gives zero). Every strategy's density, with its failures as one
more outcome, integrates to 1, so E[h_k] = 1 whatever the scene, and for any coefficients
a fixed apart from the sample

    F_a = F − Σ_k a_k (h_k − 1)

is unbiased (a = 0: the paper's estimator). Its second moment is least for A a = b,
A = E[h hᵀ], b = E[F h] (per RGB channel): the least-squares fit of F by a · h. A learning
pass sums h hᵀ and F h per pixel (``moment_terms``); ``Coefficients`` adds them over the
iterations and solves, and a pixel whose A is singular or ill-conditioned (no sample
landed, or the densities coincide) keeps a = 0.
"""

from __future__ import annotations

import numpy as np

# A pixel's A with a condition number above this is ill-conditioned: its a stays 0.
MAX_CONDITION = 1e8
CHANNELS = 3   # the coefficients are RGB, as F is


def pairs(strategies: int) -> list[tuple[int, int]]:
    """The (i, k ≥ i) entries of the symmetric A, in the order of the ``cv_hh`` sums."""
    return [(i, k) for i in range(strategies) for k in range(i, strategies)]


def moment_terms(h: tuple, F) -> dict[str, list]:
    """Per sample, the terms of A and b (Dr.Jit arrays): ``cv_hh`` the entries h_i h_k of
    ``pairs``, ``cv_Fh`` the products F_c h_k, strategy by strategy, channel by channel."""
    return {"cv_hh": [h[i] * h[k] for i, k in pairs(len(h))],
            "cv_Fh": [F[c] * h_k for h_k in h for c in range(CHANNELS)]}


def solve(hh: np.ndarray, Fh: np.ndarray, strategies: int) -> tuple[np.ndarray, np.ndarray]:
    """a (P, S, 3) from the sums ``hh`` (P, S(S+1)/2) and ``Fh`` (P, 3S), and the mask (P,)
    of the pixels that fell back to a = 0 (A singular or its condition above MAX_CONDITION)."""
    P, S = len(hh), strategies
    A = np.zeros((P, S, S))
    for column, (i, k) in enumerate(pairs(S)):
        A[:, i, k] = A[:, k, i] = hh[:, column]
    b = Fh.reshape(P, S, CHANNELS)
    finite = np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(b), axis=(1, 2))
    condition = np.full(P, np.inf)
    condition[finite] = np.linalg.cond(A[finite])
    solvable = finite & (condition <= MAX_CONDITION)
    a = np.zeros((P, S, CHANNELS))
    a[solvable] = np.linalg.solve(A[solvable], b[solvable])
    return a, ~solvable


class Coefficients:
    """The coefficients learned so far in one run: the moments of every learning pass
    added (each taken at its own weights, so the fit is the least-squares one over all of
    them), solved on demand."""

    def __init__(self, strategies: int, pixels: int):
        self.strategies = strategies
        self.hh = np.zeros((pixels, len(pairs(strategies))))
        self.Fh = np.zeros((pixels, CHANNELS * strategies))

    def add(self, sums: dict[str, np.ndarray]) -> None:
        """Add one learning pass's ``cv_hh`` and ``cv_Fh`` sums."""
        self.hh += np.asarray(sums["cv_hh"]).reshape(self.hh.shape)
        self.Fh += np.asarray(sums["cv_Fh"]).reshape(self.Fh.shape)

    def solve(self) -> tuple[np.ndarray, np.ndarray]:
        """(a (P, S, 3), the pixels that fell back to a = 0): ``solve`` of the sums so far."""
        return solve(self.hh, self.Fh, self.strategies)
