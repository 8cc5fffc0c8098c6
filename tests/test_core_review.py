"""Review tests of the core (docs/method.md §1–2): each catches a deliberate bug that the rest
of the suite let through (named in its docstring).

Statistics (tests/reference.py): seeds are fixed; every tolerance comes from standard
errors that the test measures itself, and every test for the absence of a bias asserts its
power (the bias it resolves). Per-pixel comparisons are with Mitsuba's own ``path``
integrator run by ``mi.render``, each side's variance from the spread of R independent
renders, Bonferroni over a test's pixels.
"""

import os

import drjit as dr
import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.learning import newton
from localbalance.learning.sums import DERIVATIVE_SUMS
from localbalance.method import integrator as integ
from localbalance.method import run as render
from localbalance.method.passes import accumulate
from reference import (FALSE_ALARM, Z, assert_agrees, compare, from_replicates, of_render, path_replicates,
                       run_replicates, t_bound)

# Learning sums by strategy count (docs/method.md §2): two, (Σ F² r, Σ F² r²); three, (Σ F² d1,
# Σ F² d2, Σ F² d1², Σ F² d1 d2, Σ F² d2²).
SUMS_TWO, SUMS_THREE = DERIVATIVE_SUMS[2], DERIVATIVE_SUMS[3]
Y_SUM, YY_SUM = "y", "yy"          # Σ luminance, Σ luminance² of a pass (passes.sample_pixels)

SIZE = 16
P = SIZE * SIZE
DEPTH = 6

R_OURS, SPP_OURS = 64, 64       # render.run replicates: 4096 samples per pixel
R_PATH, SPP_PATH = 32, 2048     # mi.render(path) replicates: 65536 samples per pixel


# ------------------------------------------------------------ the statistics

def test_student_t_helpers():
    """Table values: t_{10, 0.975} = 2.228, t_{30, 0.9995} = 3.646; the normal limit."""
    assert t_bound(0.05, 10) == pytest.approx(2.2281, abs=1e-4)
    assert t_bound(0.001, 30) == pytest.approx(3.6460, abs=1e-4)
    assert t_bound(FALSE_ALARM, 1e9) == pytest.approx(Z, abs=2e-3)


@pytest.fixture(scope="module")
def cornell():
    return load_cornell(SIZE)


@pytest.fixture(scope="module")
def cornell_path(cornell):
    """The shared reference: mi.render(path), max_depth 6, 32 × 2048 samples per pixel."""
    return path_replicates(cornell, DEPTH, R_PATH, SPP_PATH, seed=1000)


# ------------------------------------------------ 1. one reference, Mitsuba's own path tracer

FIXED = [(2, (0.85, 0.15)), (2, (0.15, 0.85)), (3, (0.425, 0.15, 0.425)), (3, (0.1, 0.8, 0.1))]


@pytest.mark.slow
def test_fixed_weights_match_mitsuba_path_pixel_by_pixel(cornell, cornell_path):
    """render.run with fixed weights (α = 0.15 and 0.85; two and three strategies; max_depth 6)
    against mi.render(path), every pixel (Bonferroni over 4 × 256 pixels) and the image mean.

    Caught: a camera sample shifted inside sample_pixels (pos + 0.25), which also shifts the
    project's own ground truth (render.groundtruth goes through the same camera rays) and so
    passed every comparison with it (per pixel it moves values by −60 … +6000 %, the image
    mean by +0.4 %). Power: each comparison resolves a bias of 35 % of the value at its
    median pixel and 4 % of the image mean (asserted)."""
    tests = len(FIXED) * P
    for seed, (S, w) in enumerate(FIXED):
        ours = run_replicates(cornell, R_OURS, 3000 + 100 * seed, strategies=S, weights0=w,
                              spp=SPP_OURS, max_depth=DEPTH)
        assert_agrees(ours, cornell_path, tests, median=0.35, image=0.04, label=f"{w}:")


@pytest.mark.slow
def test_the_ground_truth_matches_mitsuba_path_pixel_by_pixel(cornell, cornell_path):
    """render.groundtruth (Mitsuba's path integrator through the project's camera rays and
    sums: the pipeline's ground truth) against mi.render(path), every pixel and the image
    mean; its per-pixel variances are its own (reference.of_render). This pins the
    pipeline's ground truth to Mitsuba's render.

    Caught: the camera sample shifted inside sample_pixels (pos + 0.25), which moves the
    ground truth with every render of the project. Power: a bias of 35 % of the value at the
    median pixel, 4 % of the image mean (asserted)."""
    truth = render.groundtruth(cornell, spp=16384, max_depth=DEPTH, seed=77, progress=False)
    assert_agrees(of_render(truth), cornell_path, P, median=0.35, image=0.04)


# ------------------------------------------------ 2. three strategies: the Newton step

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
    grid step), as the two-strategy test of test_core_learning.py asks of 95 % of lit pixels.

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


@pytest.mark.slow
def test_three_strategy_learned_weights_match_mitsuba_path_pixel_by_pixel(cornell, cornell_path):
    """Global learning, three strategies (2 iterations of 32 samples, 128 in all, learning samples
    in the image): every pixel against mi.render(path). Each replicate learns its own weights.
    Power: a bias of 20 % of the value at the median pixel, 3 % of the image mean (asserted)."""
    ours = run_replicates(cornell, R_OURS, 7000, strategies=3, learning="global", iterations=2,
                          learn_spp=32, spp=128, max_depth=DEPTH)
    assert_agrees(ours, cornell_path, P, median=0.20, image=0.03)


# ------------------------------------------------ 3. direct learning beyond direct lighting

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


# ------------------------------------------------ 4. densities and failed samples, per pixel

def sky_scene(size=SIZE):
    """Diffuse and rough-metal spheres on a diffuse ground under a constant sky, filling the
    view: light comes from every direction, so the uniform strategy's density matters in
    every sample."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 40,
                   "to_world": mi.ScalarTransform4f().look_at([0, 3, 2.5], [0, 0.3, 0], [0, 1, 0]),
                   "sampler": {"type": "independent"},
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": [1.0, 0.9, 0.8]}},
        "ground": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(10),
                   "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}}},
        "ball": {"type": "sphere", "center": [-0.6, 0.5, 0], "radius": 0.5,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.7, 0.3, 0.2]}}},
        "metal": {"type": "sphere", "center": [0.6, 0.5, 0], "radius": 0.5,
                  "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.3, "material": "Al"}},
    })


@pytest.mark.slow
def test_failed_light_samples_and_uniform_density_pixel_by_pixel(cornell, cornell_path):
    """Per pixel against mi.render(path), max_depth 6 (Bonferroni over both configurations):

    - light-heavy two strategies (0.9, 0.1) on the Cornell box: its ceiling sees the one-sided
      light only from behind, where every light sample fails. Power (asserted): a bias of 50 %
      in every pixel of the top image row (the ceiling), 15 % at the median pixel.
    - three strategies with the largest uniform weight (0.1, 0.1, 0.8) under a constant sky,
      where every direction is lit. Power (asserted): a bias of 4 % at the median pixel, 8 % in
      every pixel.

    Caught: light samples that fail (back-facing emitter points) not zeroed (``produced``
    dropped from ``active``: +40–100 % on the ceiling), and p_U = 1.1/(2π) in place of
    1/(2π) in integrator._sample_paths (−7 % everywhere under the sky); the suite's image-mean
    tests passed both."""
    tests = 2 * P
    ours = run_replicates(cornell, R_OURS, 4000, weights0=(0.9, 0.1), spp=512, max_depth=DEPTH)
    c = compare(ours, cornell_path, tests)
    ceiling = c.resolvable().reshape(SIZE, SIZE)[0]
    print("(0.9, 0.1)", c.summary(), "ceiling", np.round(ceiling, 2))
    assert c.passes(), f"(0.9, 0.1): {c.worst()}"
    assert ceiling.max() < 0.50 and np.median(c.resolvable()) < 0.15, \
        f"resolves {ceiling.max():.2f} on the ceiling, {np.median(c.resolvable()):.2f} at the median pixel"

    sky = sky_scene()
    reference = path_replicates(sky, DEPTH, R_PATH, 1024, seed=5000)
    ours = run_replicates(sky, R_OURS, 6000, strategies=3, weights0=(0.1, 0.1, 0.8), spp=256, max_depth=DEPTH)
    c = compare(ours, reference, tests)
    print("sky", c.summary(), "max resolvable", c.resolvable().max())
    assert c.passes(), f"(0.1, 0.1, 0.8) under the sky: {c.worst()}"
    assert np.median(c.resolvable()) < 0.04 and c.resolvable().max() < 0.08, \
        f"resolves {np.median(c.resolvable()):.3f} at the median pixel, {c.resolvable().max():.3f} in the worst"


# ------------------------------------------------ 5. every pass its own random numbers

@pytest.mark.slow
def test_passes_have_their_own_seeds(cornell):
    """Passes of a split wavefront draw their own random numbers.

    - 12 renders split into 8 passes of 4 samples (max_wavefront = 4 pixels' worth) against 12
      unsplit ones, 32 samples per pixel: the per-pixel spread of the pixel means over the
      seeds, and the per-pixel estimate of the (jittered) image variance, agree (mean over the
      pixels of the log-ratio, whose split and unsplit terms are identically distributed, so it
      is 0 in expectation; 4σ of its spread over the pixels). Power (asserted): a 50 %
      difference in either (the spread of the pixel means, over 12 replicates of the
      Cornell box, measures an SE of its log-ratio of 0.069, so 30 % is out of reach).
    - The seeds that accumulate hands its passes differ across passes and phases.

    Caught: pass_seed ignoring the pass index (every pass of a phase identical: the mean of a
    split render is that of 4 samples, 8 times the variance)."""
    R, N = 12, 32
    split, whole = ([render.run(cornell, render.Configuration(spp=N, seed=900 + 50 * k + r, max_wavefront=wavefront),
                                progress=False) for r in range(R)]
                    for k, wavefront in ((0, 4 * P), (1, 1 << 21)))

    def image_variance(results):
        return np.mean([x.variance_image for x in results], axis=0).ravel()

    for name, a, b in (("spread of the pixel means", from_replicates([x.image for x in split]).var,
                        from_replicates([x.image for x in whole]).var),
                       ("image variance estimate", image_variance(split), image_variance(whole))):
        ok = (a > 0) & (b > 0)
        log_ratio = np.log(a[ok] / b[ok])
        se = log_ratio.std(ddof=1) / np.sqrt(log_ratio.size)
        assert abs(log_ratio.mean()) < Z * se, \
            f"{name}: split / unsplit = {np.exp(log_ratio.mean()):.3f} (log-ratio {log_ratio.mean():.3f} ± {se:.3f})"
        assert ok.sum() > P // 2 and Z * se < np.log(1.5), f"{name}: SE of the log-ratio {se:.3f}"

    seen = []
    for phase in (0, 1):
        accumulate(lambda s, n: seen.append(s) or {Y_SUM: np.zeros(1)}, 64, P, 2 * P, 5, phase)
    assert len(seen) == 64 and len(set(seen)) == 64, f"{len(set(seen))} distinct seeds of 64 passes"


# ------------------------------------------------ 6. determinism

@pytest.mark.slow
def test_same_seed_same_bits_across_runs_and_thread_counts():
    """64² × 256 samples, global learning (2 iterations of 32): two runs with one seed give the
    same bits (image, variances, weights, history), and so does a run on one thread."""
    scene = load_cornell(64)
    config = render.Configuration(learning="global", iterations=2, learn_spp=32, spp=256, seed=17)
    threads, many = dr.thread_count(), max(2, os.cpu_count())   # the session may run on one (xdist)
    try:
        dr.set_thread_count(many)
        a = render.run(scene, config, progress=False)
        b = render.run(scene, config, progress=False)
        dr.set_thread_count(1)
        c = render.run(scene, config, progress=False)
    finally:
        dr.set_thread_count(threads)
    for other, label in ((b, "same seed, second run"), (c, "one thread vs %d" % many)):
        for f in ("image", "variance", "variance_image", "weights", "history"):
            x, y = getattr(a, f), getattr(other, f)
            assert np.array_equal(x, y), f"{label}: {f} differs, max |Δ| = {np.max(np.abs(x - y)):.3g}"


# ------------------------------------------------ 7. cameras: rays from the sensor itself

def thin_lens_scene():
    """Two spheres under an area light, seen through a wide-aperture thin lens focused on the
    near one: the far one is blurred, so a render that ignores the aperture sample differs."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "thinlens", "fov": 40, "aperture_radius": 0.25, "focus_distance": 3.0,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0.5, 4], [0, 0.3, 0], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": SIZE, "height": SIZE, "rfilter": {"type": "box"}}},
        "light": {"type": "rectangle",
                  "to_world": mi.ScalarTransform4f().translate([0, 3, 1]).rotate([1, 0, 0], 90).scale(0.8),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [8.0, 8.0, 8.0]}}},
        "floor": {"type": "rectangle", "to_world": mi.ScalarTransform4f().rotate([1, 0, 0], -90).scale(4),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.6, 0.6, 0.6]}}},
        "near": {"type": "sphere", "center": [-0.5, 0.4, 1.0], "radius": 0.4,
                 "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.2, 0.2]}}},
        "far": {"type": "sphere", "center": [0.8, 0.6, -2.0], "radius": 0.6,
                "bsdf": {"type": "roughconductor", "distribution": "ggx", "alpha": 0.2, "material": "Au"}},
    })


@pytest.mark.slow
def test_thin_lens_matches_mitsuba_path_pixel_by_pixel():
    """A thin-lens camera: render.run (α = 0.5, max_depth 6) against mi.render(path) pixel by pixel.

    Caught: the aperture sample fixed at the lens centre (sample3 = 0.5, the pinhole of the
    old sample_pixels), which moves the defocused pixels far beyond their standard errors.
    Power: a bias of 35 % of the value at the median pixel, 4 % of the image mean (asserted)."""
    scene = thin_lens_scene()
    assert scene.sensors()[0].needs_aperture_sample()
    ref = path_replicates(scene, DEPTH, R_PATH, SPP_PATH, seed=5000)
    ours = run_replicates(scene, R_OURS, 6000, spp=SPP_OURS, max_depth=DEPTH)
    assert_agrees(ours, ref, P, median=0.35, image=0.04)
