"""Learning (docs/method.md §2): the derivative estimates, the Newton steps, the weight region.

Statistical checks compare against brute force with replicate renders (different seeds);
tolerances are 4 standard errors of the replicate means.
"""

import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.method import integrator as integ
from localbalance import defaults
from localbalance.learning import newton
from localbalance.measure import metrics
from localbalance.method import run as render

Z = 4.0
R = 4          # replicates
SIZE = 16
P = SIZE * SIZE


@pytest.fixture(scope="module")
def cornell():
    return load_cornell(SIZE)


def one_pass(scene, α, seed, spp, depth, mode):
    """Per-pixel variance (eq. 2's), V' and V'' estimates at a fixed BRDF weight α."""
    props = mi.Properties()
    props["max_depth"] = depth
    weights = np.tile(np.array([1 - α, α], np.float32), (P, 1))
    sums = integ.LocalBalanceIntegrator(props).sample_pass(scene, scene.sensors()[0], weights, seed, spp, mode)
    return metrics.variances([sums], [spp])[0], -sums["F2r"] / spp, 2 * sums["F2rr"] / spp


def richardson(d_h, d_2h):
    """Finite difference with its h² error removed."""
    return (4 * d_h - d_2h) / 3


@pytest.mark.slow
@pytest.mark.parametrize("mode,depth", [("direct", 2), ("global", 6)])
def test_derivative_estimates_match_finite_differences(cornell, mode, depth):
    """Image-mean V'(0.5) and V''(0.5): estimates from learning samples against Richardson-
    extrapolated central differences of the brute-force variance at α = 0.4 … 0.6 (common
    random numbers within a replicate). The supplemental's eq. 4 without its minus sign fails."""
    h = 0.05
    spp = 2048
    fd1, fd2, est1, est2 = [], [], [], []
    for r in range(R):
        V = {k: one_pass(cornell, 0.5 + k * h, r, spp, depth, mode)[0].mean() for k in (-2, -1, 1, 2)}
        V0, d1, d2 = one_pass(cornell, 0.5, r, spp, depth, mode)
        V[0] = V0.mean()
        fd1.append(richardson((V[1] - V[-1]) / (2 * h), (V[2] - V[-2]) / (4 * h)))
        fd2.append(richardson((V[1] - 2 * V[0] + V[-1]) / h**2, (V[2] - 2 * V[0] + V[-2]) / (4 * h**2)))
        est1.append(d1.mean())
        est2.append(d2.mean())

    def check(est, fd, name):
        est, fd = np.array(est), np.array(fd)
        se = np.hypot(est.std(ddof=1), fd.std(ddof=1)) / np.sqrt(R)
        assert abs(est.mean() - fd.mean()) < Z * se, f"{name}: estimate {est.mean():.5g} vs finite difference {fd.mean():.5g} (SE {se:.2g})"
        return est.mean(), fd.mean(), se

    est, fd, se = check(est1, fd1, "V'")
    check(est2, fd2, "V''")
    assert abs(fd) > Z * se, "V'(0.5) should be resolved here, or the sign test below says nothing"
    assert abs(-est - fd) > Z * se, "V' with the sign of the supplemental's eq. 4 should disagree"
    assert np.mean(est2) > 0, "V is convex in α"


@pytest.mark.slow
def test_newton_reaches_each_pixels_brute_force_minimum(cornell):
    """After 4 Newton iterations (direct lighting) the learned α of each lit pixel is within its
    uncertainty of the argmin of its brute-force V(α) on a grid of step 0.05."""
    grid = np.round(np.arange(0.1, 0.9001, 0.05), 2)
    spp = 4096
    V = np.stack([one_pass(cornell, α, 99, spp, 2, "direct")[0] for α in grid])          # (A, P)
    V_replicate = np.stack([one_pass(cornell, α, 98, spp, 2, "direct")[0] for α in grid])
    α_best = grid[np.argmin(V + V_replicate, axis=0)]
    # uncertainty of the brute-force argmin: how far the two replicates' argmins lie apart
    α_spread = np.abs(grid[np.argmin(V, axis=0)] - grid[np.argmin(V_replicate, axis=0)])

    learned = []
    for r in range(R):
        config = render.Configuration(learning="direct", iterations=4, learn_spp=256, spp=1024,
                                      max_depth=2, seed=200 + r)
        learned.append(render.run(cornell, config, progress=False).weights.reshape(P, 2)[:, 1])
    learned = np.array(learned)
    α_learned = learned.mean(axis=0)
    se = learned.std(axis=0, ddof=1) / np.sqrt(R)

    lit = V.min(axis=0) > 0
    tolerance = Z * np.hypot(se, α_spread / 2) + 0.025     # + half a grid step
    near = np.abs(α_learned - α_best) <= tolerance
    assert lit.sum() > P // 2
    assert near[lit].mean() >= 0.95, f"{(~near[lit]).sum()} of {lit.sum()} lit pixels are far from their minimum"
    # learning moved the weights: the direct-lighting optimum is not 0.5 everywhere
    assert np.mean(np.abs(α_best[lit] - 0.5)) > 0.1


# ------------------------------------------------------------------ Newton steps and region

def test_newton_two_step_clamp_and_no_information():
    w = np.array([[0.5, 0.5]] * 4)
    sums = {"F2r": np.array([0.2, 10.0, -10.0, 0.0]), "F2rr": np.array([1.0, 1.0, 1.0, 0.0])}
    out = newton.newton_two(w, sums, M=8)
    # α − V'/V'' = 0.5 + g / (2h)
    np.testing.assert_allclose(out[:, 1], [0.6, 0.9, 0.1, 0.5])
    np.testing.assert_allclose(out.sum(axis=1), 1.0)


def test_newton_step_minimises_a_quadratic_exactly():
    """For V(α) = a (α − α*)² the Newton step lands on α* in one step."""
    α, α_star, a, M = 0.3, 0.62, 2.0, 16
    # V' = 2a(α − α*) = −g/M, V'' = 2a = 2h/M
    sums = {"F2r": np.array([-M * 2 * a * (α - α_star)]), "F2rr": np.array([M * a])}
    np.testing.assert_allclose(newton.newton_two(np.array([[1 - α, α]]), sums, M)[0, 1], α_star)


def test_projection_stays_in_region_and_is_nearest():
    rng = np.random.default_rng(0)
    w = rng.normal(1 / 3, 0.6, size=(2000, 3))
    proj = newton.project_weights(w)
    assert np.all(proj >= defaults.W_MIN - 1e-12)
    np.testing.assert_allclose(proj.sum(axis=1), 1.0)
    np.testing.assert_allclose(newton.project_weights(proj), proj, atol=1e-12)
    # nearest: no point of a fine grid of the region is closer
    a, b = np.meshgrid(np.linspace(0.1, 0.8, 141), np.linspace(0.1, 0.8, 141))
    region = np.stack([a.ravel(), b.ravel(), 1 - a.ravel() - b.ravel()], axis=1)
    region = region[region[:, 2] >= 0.1 - 1e-12]
    for x, p in zip(w[:50], proj[:50]):
        assert np.linalg.norm(x - p) <= np.min(np.linalg.norm(region - x, axis=1)) + 1e-9


def test_three_strategies_hessian_positive_definite_and_weights_in_region(cornell):
    config = render.Configuration(strategies=3, learning="global", iterations=3, learn_spp=64, spp=256,
                                  max_depth=6, seed=1)
    result = render.run(cornell, config, progress=False)
    history = result.history.reshape(4, P, 3)
    assert np.all(history >= defaults.W_MIN - 1e-6)
    np.testing.assert_allclose(history.sum(axis=2), 1.0, atol=1e-5)
    assert np.any(np.abs(history[-1] - 1 / 3) > 0.05), "learning moved the weights"

    props = mi.Properties()
    props["strategies"] = 3
    sums = integ.LocalBalanceIntegrator(props).sample_pass(
        cornell, cornell.sensors()[0], history[0].astype(np.float32), 5, 64, "global")
    _, H = newton.gradient_hessian(sums, 64)
    signal = sums["y"] > 0
    det = H[:, 0, 0] * H[:, 1, 1] - H[:, 0, 1] ** 2
    assert signal.sum() > P // 2
    assert np.all(det[signal] > 0) and np.all(H[signal, 0, 0] + H[signal, 1, 1] > 0)


@pytest.mark.slow
def test_step_minimises_its_quadratic_model_over_the_region():
    """newton_three's default step: the minimum of ∇V·d + ½ dᵀHd over the region, against a
    fine grid of the region, for random positive-definite H (ill-conditioned ones included)."""
    rng = np.random.default_rng(3)
    n = 400
    A = rng.normal(size=(n, 2, 2)) * np.array([1.0, 1e-3])[None, :, None] ** rng.integers(0, 2, (n, 1, 1))
    H = A @ A.transpose(0, 2, 1) + 1e-6 * np.eye(2)
    grad = rng.normal(size=(n, 2))
    x0 = newton.project_weights(rng.dirichlet((1, 1, 1), n))[:, :2]
    sums = {"F2d1": grad[:, 0], "F2d2": grad[:, 1], "F2d1d1": H[:, 0, 0] / 2,
            "F2d1d2": H[:, 0, 1] / 2, "F2d2d2": H[:, 1, 1] / 2}        # M = 1
    w0 = np.concatenate([x0, 1 - x0.sum(axis=1, keepdims=True)], axis=1)
    out = newton.newton_three(w0, sums, 1)[:, :2]
    a, b = np.meshgrid(np.linspace(0.1, 0.8, 281), np.linspace(0.1, 0.8, 281))
    grid = np.stack([a.ravel(), b.ravel()], axis=1)
    grid = grid[grid.sum(axis=1) <= 0.9 + 1e-12]

    def q(x, i):
        d = x - x0[i]
        return d @ grad[i] + 0.5 * np.einsum("...i,ij,...j->...", d, H[i], d)

    for i in range(n):
        assert q(out[i], i) <= q(grid, i).min() + 1e-9 * (1 + abs(q(grid, i).min()))
    assert np.all(out >= 0.1 - 1e-12) and np.all(out.sum(axis=1) <= 0.9 + 1e-12)
