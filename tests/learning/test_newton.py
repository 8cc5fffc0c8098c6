"""The Newton step and its learning sums (docs/method.md §2): one step on a quadratic, the
three-strategy sums against finite differences, the learned weights against each pixel's
brute-force minimum, and direct learning beyond direct lighting. Each catches a deliberate
bug that the rest of the suite let through (named in its docstring).

Statistics (tests/reference.py): seeds are fixed; every tolerance comes from standard
errors that the test measures itself, and every test for the absence of a bias asserts its
power (the bias it resolves).
"""

import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell, sky_scene
from localbalance.learning import newton
from localbalance.learning.sums import DERIVATIVE_SUMS
from localbalance.method import integrator as integ
from localbalance.method import run as render
from reference import Z

# Learning sums by strategy count (docs/method.md §2): two, (Σ F² r, Σ F² r²); three, (Σ F² d1,
# Σ F² d2, Σ F² d1², Σ F² d1 d2, Σ F² d2²).
SUMS_TWO, SUMS_THREE = DERIVATIVE_SUMS[2], DERIVATIVE_SUMS[3]
Y_SUM, YY_SUM = "y", "yy"          # Σ luminance, Σ luminance² of a pass (passes.sample_pixels)

SIZE = 16
P = SIZE * SIZE
DEPTH = 6


@pytest.fixture(scope="module")
def cornell():
    return load_cornell(SIZE)


# ------------------------------------------------ 1. three strategies: the Newton step

def test_newton_three_lands_on_the_minimum_of_a_quadratic():
    """For V(α, β) = ½ (x − x*)ᵀ A (x − x*) with x* inside the region, one 2-D Newton step from
    any x0 lands on x* exactly; where H is not positive definite the weights stay.

    Caught: the gradient's sign flipped in newton_three (x0 + H⁻¹∇V lands on 2·x0 − x*);
    every learning test of the suite passed with it."""
    M = 64
    A = np.array([[2.0, 0.6], [0.6, 1.0]])
    x_star = np.array([0.30, 0.45])
    x0 = np.array([[0.50, 0.20], [0.20, 0.30], [0.15, 0.70], [0.40, 0.40]])
    grad = (x0 - x_star) @ A.T                                  # ∇V(x0), (P, 2)
    H = np.broadcast_to(A, (len(x0), 2, 2)).copy()
    H[3] = [[1.0, 2.0], [2.0, 1.0]]                             # indefinite: no step
    g1, g2, h11, h12, h22 = SUMS_THREE
    sums = {g1: M * grad[:, 0], g2: M * grad[:, 1],             # ∇V = Σ F² d / M
            h11: M * H[:, 0, 0] / 2, h12: M * H[:, 0, 1] / 2, h22: M * H[:, 1, 1] / 2}   # H = 2 Σ/M
    weights = np.concatenate([x0, 1 - x0.sum(axis=1, keepdims=True)], axis=1)
    grad_back, H_back = newton.gradient_hessian(sums, M)
    np.testing.assert_allclose(grad_back, grad)
    np.testing.assert_allclose(H_back, H)
    out = newton.newton_step(weights, sums, M)
    np.testing.assert_allclose(out[:3, :2], np.tile(x_star, (3, 1)), atol=1e-12,
                               err_msg="one Newton step on a quadratic lands on its minimum")
    np.testing.assert_allclose(out[3], weights[3], err_msg="H indefinite: the weights stay")
    np.testing.assert_allclose(out.sum(axis=1), 1.0)


def _variance(sums, n):
    """Per-pixel per-sample variance of the luminance from one pass's sums. Samples that
    share a camera ray shift it by a term that does not depend on the weights, so its
    derivatives in the weights are those of the variance the learning sums estimate."""
    return (sums[YY_SUM] - sums[Y_SUM] ** 2 / n) / (n - 1)


def _integrator(depth, strategies):
    props = mi.Properties()
    props["max_depth"] = depth
    props["strategies"] = strategies
    return integ.LocalBalanceIntegrator(props)


def _tile(w):
    return np.tile(np.asarray(w, np.float32), (P, 1))


def richardson(d_h, d_2h):
    return (4 * d_h - d_2h) / 3


@pytest.mark.slow
def test_three_strategy_derivative_sums_match_finite_differences():
    """∇V and H in (α, β) = (w_L, w_B) from the learning sums of ``sample_pass(..., "global")``
    at (0.3, 0.3, 0.4), against Richardson-extrapolated central differences (and the mixed
    difference) of the brute-force image variance along both weight directions (common random
    numbers within a replicate; 4σ of 4 replicates). The scene: spheres under a constant sky,
    max_depth 3, where moving weight towards the BRDF (the zero-variance strategy of a diffuse
    surface under a constant sky) and towards the light both change V.

    Caught: the sign of either gradient component (both resolved at > 4σ, asserted) and d₁/d₂
    swapped (their gradients have opposite signs, asserted).

    On the Cornell box (tests/data/cornell.xml, max_depth 6) the sums agree too (every
    component within 1.4 standard errors over 64 replicates of 32² × 2048 spp:
    ``benchmarks/derivatives.py --scene tests/data/cornell.xml``), but there a replicate's
    finite difference of d²V/dw_B² spreads by about 3.5 times the value itself, so that 12
    replicates did not settle it, and some 60 would: minutes of rendering, not a test."""
    R, spp, h = 4, 256, 0.05
    a, b = 0.3, 0.3
    scene = sky_scene()
    integrator = _integrator(3, 3)
    sensor = scene.sensors()[0]
    fd, est = [], []
    for r in range(R):
        def V(da, db):
            w = (a + da, b + db, 1 - a - b - da - db)
            return _variance(integrator.sample_pass(scene, sensor, _tile(w), 40 + r, spp, "none"), spp).mean()
        V0 = V(0, 0)
        Va = {k: V(k * h, 0) for k in (-2, -1, 1, 2)}
        Vb = {k: V(0, k * h) for k in (-2, -1, 1, 2)}
        Vab = {(i, j): V(i * h, j * h) for i in (-1, 1) for j in (-1, 1)}
        fd.append([richardson((Va[1] - Va[-1]) / (2 * h), (Va[2] - Va[-2]) / (4 * h)),
                   richardson((Vb[1] - Vb[-1]) / (2 * h), (Vb[2] - Vb[-2]) / (4 * h)),
                   richardson((Va[1] - 2 * V0 + Va[-1]) / h**2, (Va[2] - 2 * V0 + Va[-2]) / (4 * h**2)),
                   (Vab[1, 1] - Vab[1, -1] - Vab[-1, 1] + Vab[-1, -1]) / (4 * h**2),
                   richardson((Vb[1] - 2 * V0 + Vb[-1]) / h**2, (Vb[2] - 2 * V0 + Vb[-2]) / (4 * h**2))])
        sums = integrator.sample_pass(scene, sensor, _tile((a, b, 1 - a - b)), 80 + r, spp, "global")
        grad, H = newton.gradient_hessian(sums, spp)
        est.append([grad[:, 0].mean(), grad[:, 1].mean(), H[:, 0, 0].mean(), H[:, 0, 1].mean(), H[:, 1, 1].mean()])
    fd, est = np.array(fd), np.array(est)
    se = np.hypot(fd.std(axis=0, ddof=1), est.std(axis=0, ddof=1)) / np.sqrt(R)
    names = ("dV/dw_L", "dV/dw_B", "d²V/dw_L²", "d²V/dw_L dw_B", "d²V/dw_B²")
    print(" ".join(f"{n}: {e:.4g} vs {f:.4g} ± {s:.2g};" for n, e, f, s in zip(names, est.mean(0), fd.mean(0), se)))
    for i, name in enumerate(names):
        assert abs(est[:, i].mean() - fd[:, i].mean()) < Z * se[i], \
            f"{name}: sums {est[:, i].mean():.5g} vs finite difference {fd[:, i].mean():.5g} (SE {se[i]:.2g})"
    for i in (0, 1):
        assert abs(fd[:, i].mean()) > Z * se[i], f"{names[i]} is resolved, or its sign is untested"
    assert fd[:, 0].mean() * fd[:, 1].mean() < 0, "the two directions differ in sign: d1 and d2 are told apart"


@pytest.mark.slow
def test_three_strategy_newton_reaches_each_pixels_brute_force_minimum(cornell):
    """Direct lighting (max_depth 2), three strategies: after 4 Newton iterations of 256 samples
    (4 replicates), each lit pixel's learned (w_L, w_B) lies within its uncertainty of the argmin
    of its brute-force V on the grid of weight triples of step 0.1 in the region (two brute-force
    replicates; tolerance 4σ of the learned weights, half the replicates' argmin spread, half a
    grid step), as the two-strategy test of test_learning.py asks of 95 % of lit pixels.

    Caught: the gradient's sign flipped in newton_three (weights run away from the minimum), and
    the Euclidean projection of the step's free minimum (the supplemental's step as written, region=
    "project"): with f concentrated on the light's directions, d₁ and d₂ are nearly collinear
    and H nearly singular, the step overshoots along the valley of V, and the projection gives
    up w_L (learned (0.1, 0.8, 0.1) where the argmin is (0.8, 0.1, 0.1); 148 of 200 pixels far,
    median V 10.6 times the minimum). Minimising the step's quadratic model over the region
    (the default) finds it."""
    step = 0.1
    ticks = np.round(np.arange(0.1, 0.8001, step), 3)
    grid = np.array([(l, bb, 1 - l - bb) for l in ticks for bb in ticks if 1 - l - bb >= 0.1 - 1e-9])
    spp = 512
    integrator = _integrator(2, 3)
    sensor = cornell.sensors()[0]
    V = np.array([[_variance(integrator.sample_pass(cornell, sensor, _tile(w), seed, spp, "none"), spp)
                   for w in grid] for seed in (99, 98)])                        # (2, G, P)
    best = grid[np.argmin(V.sum(axis=0), axis=0)]
    spread = np.abs(grid[np.argmin(V[0], axis=0)] - grid[np.argmin(V[1], axis=0)])

    R = 4
    learned = np.array([render.run(cornell, render.Configuration(
        strategies=3, learning="direct", iterations=4, learn_spp=256, spp=1024, max_depth=2, seed=300 + r),
        progress=False).weights.reshape(P, 3) for r in range(R)])
    mean = learned.mean(axis=0)
    se = learned.std(axis=0, ddof=1) / np.sqrt(R)
    tolerance = Z * np.hypot(se, spread / 2) + step / 2
    near = np.all(np.abs(mean - best)[:, :2] <= tolerance[:, :2], axis=1)
    lit = V.min(axis=(0, 1)) > 0
    assert lit.sum() > P // 2
    # what the learned weights cost: their V relative to the brute-force minimum (nearest grid point)
    nearest = np.argmin(((grid[:, None, :2] - mean[None, :, :2]) ** 2).sum(axis=-1), axis=0)
    excess = V.sum(axis=0)[nearest, np.arange(P)][lit] / V.sum(axis=0).min(axis=0)[lit]
    far = np.flatnonzero(lit & ~near)
    example = (f"; e.g. pixel {divmod(int(far[0]), SIZE)}: learned {np.round(mean[far[0]], 2)}, "
               f"brute-force argmin {best[far[0]]}") if far.size else ""
    assert near[lit].mean() >= 0.95, (
        f"{(~near[lit]).sum()} of {lit.sum()} lit pixels are far from their brute-force minimum; "
        f"median V(learned)/V(min) = {np.median(excess):.2f}{example}")



# ------------------------------------------------ 2. direct learning beyond direct lighting

@pytest.mark.slow
def test_direct_learning_at_depth_6_follows_the_direct_lighting_variance(cornell):
    """At max_depth 6, ``sample_pass(..., "direct")``'s V'(0.5) and V''(0.5) (two strategies)
    match Richardson-extrapolated finite differences of the brute-force variance of *direct
    lighting* (max_depth 2 renders, common random numbers; 4σ of 4 replicates), and the global
    mode's differ from those beyond 4σ (asserted: the test tells the modes apart).

    Caught: the learning mode ignored (F_learn = F_global in both modes), which passes every
    direct-learning test run at max_depth 2, where direct and global coincide."""
    R, spp, h, α = 4, 512, 0.05, 0.5
    depth2, depth6 = _integrator(2, 2), _integrator(DEPTH, 2)
    sensor = cornell.sensors()[0]
    g, hh = SUMS_TWO
    rows = []
    for r in range(R):
        V = {k: _variance(depth2.sample_pass(cornell, sensor, _tile((1 - α - k * h, α + k * h)), r, spp, "none"),
                          spp).mean() for k in (-2, -1, 0, 1, 2)}
        fd1 = richardson((V[1] - V[-1]) / (2 * h), (V[2] - V[-2]) / (4 * h))
        fd2 = richardson((V[1] - 2 * V[0] + V[-1]) / h**2, (V[2] - 2 * V[0] + V[-2]) / (4 * h**2))
        row = [fd1, fd2]
        for mode in ("direct", "global"):
            sums = depth6.sample_pass(cornell, sensor, _tile((1 - α, α)), 50 + r, spp, mode)
            row += [-sums[g].mean() / spp, 2 * sums[hh].mean() / spp]     # V' = −Σ F² r / M, V'' = 2 Σ F² r² / M
        rows.append(row)
    rows = np.array(rows)
    m, s = rows.mean(axis=0), rows.std(axis=0, ddof=1) / np.sqrt(R)
    for i, name in ((0, "V'"), (1, "V''")):
        se_direct, se_global = np.hypot(s[i], s[2 + i]), np.hypot(s[i], s[4 + i])
        assert abs(m[2 + i] - m[i]) < Z * se_direct, \
            f"direct {name}: sums {m[2 + i]:.5g} vs direct-lighting finite difference {m[i]:.5g} (SE {se_direct:.2g})"
        assert abs(m[4 + i] - m[i]) > Z * se_global, \
            f"global {name} {m[4 + i]:.5g} should differ from direct lighting's {m[i]:.5g} (SE {se_global:.2g})"


