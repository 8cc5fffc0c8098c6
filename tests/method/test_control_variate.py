"""Optimal MIS's control variate at the primary hit (learning/control.py): the estimate
F_a = F − Σ_k a_k (h_k − 1) against Mitsuba's own ``path`` run by ``mi.render``, pixel by pixel,
with fixed coefficients and with learned ones (learner newton-cv), and the analytic scene
where the learned control variate removes all the variance.

Statistics (tests/reference.py): seeds are fixed; every tolerance comes from standard errors
that the test measures itself (the spread of R independent renders on each side, Bonferroni
over a test's pixels), and every test for the absence of a bias asserts its power (the bias
it resolves). Each docstring names the deliberate bug the test caught.
"""

import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell, sky_scene, thin_lens_scene
from localbalance.method import run as render
from reference import Z, assert_agrees, from_replicates, path_replicates, run_replicates

SIZE = 16
P = SIZE * SIZE
DEPTH = 6

R_PATH, SPP_PATH = 32, 1024    # mi.render(path) replicates: 32768 samples per pixel
R_OURS, SPP_OURS = 16, 256     # mi.render(localbalance) replicates with fixed a: 4096 per pixel


@pytest.fixture(scope="module")
def cornell():
    return load_cornell(SIZE)


@pytest.fixture(scope="module")
def cornell_path(cornell):
    """The module's reference: mi.render(path), max_depth 6, 32 × 1024 samples per pixel
    (test_against_path.py's pattern; its variance is an eighth of ours at most)."""
    return path_replicates(cornell, DEPTH, R_PATH, SPP_PATH, seed=1000)


def fixed_coefficients(scene, strategies, seed):
    """Coefficients fixed apart from every test sample, neither 0 nor optimal: per pixel,
    strategy and channel U(0.1, 0.5) times the pixel's value (a 64-sample mi.render(path)
    of its own seed) plus 5 % of the image mean, so that a pixel that sees nothing gets a ≠ 0
    too. All positive: Σ_k a_k, the control variate's mean, is 0.2 … 1.5 of a pixel's value."""
    path = mi.load_dict({"type": "path", "max_depth": 2})
    value = mi.render(scene, integrator=path, spp=64, seed=90_000 + seed).numpy().reshape(-1, 3)
    rng = np.random.default_rng(seed)
    scale = value + 0.05 * value.mean(axis=0)
    return rng.uniform(0.1, 0.5, (len(value), strategies, 3)) * scale[:, None, :]


def fixed_replicates(scene, strategies, a, weights, R, spp, seed, depth):
    """R images of mi.render with the localbalance integrator at fixed per-pixel ``weights``
    (every pixel's) and the control variate's fixed coefficients ``a``, seeds seed … seed + R − 1."""
    integrator = render.make_integrator(render.Configuration(strategies=strategies, max_depth=depth))
    integrator.set_weights(np.tile(np.asarray(weights, np.float32), (len(a), 1)))
    integrator.set_coefficients(a)
    return from_replicates([mi.render(scene, integrator=integrator, spp=spp, seed=seed + r).numpy()
                            for r in range(R)])


# ------------------------------------------------ 1a. fixed coefficients

CORNELL_FIXED = [(2, (0.5, 0.5)), (3, (0.3, 0.4, 0.3))]


@pytest.mark.slow
def test_fixed_coefficients_match_mitsuba_path_pixel_by_pixel(cornell, cornell_path):
    """Fixed coefficients a (non-zero, not optimal, varying per pixel and channel; two and three
    strategies; max_depth 6), set on the integrator and rendered by mi.render, against
    mi.render(path) on the Cornell box, every pixel (Bonferroni over 2 × 256) and the image mean.

    Caught: the control variate's mean left out (−Σ a_k h_k in place of −Σ a_k (h_k − 1) in
    integrator._sample_paths): a bias of −Σ a_k, −20 … −150 % of every pixel (t = −57 at the
    worst); failed samples given h = 0 (in place of [k = j]/w_j): +45 % on the light, whose own
    light samples all fail (t = 28); the control variate applied outside the mixture (the
    select on ``mixture`` dropped): +34 % in a corner pixel, whose camera rays partly leave the
    open box (t = 13). Power: each comparison resolves a bias of 30 % of the value at its median
    pixel and 3 % of the image mean (asserted)."""
    tests = len(CORNELL_FIXED) * P
    for S, w in CORNELL_FIXED:
        a = fixed_coefficients(cornell, S, seed=S)
        ours = fixed_replicates(cornell, S, a, w, R_OURS, SPP_OURS, 2000 + 100 * S, DEPTH)
        assert_agrees(ours, cornell_path, tests, median=0.30, image=0.03, label=f"S={S}:")


@pytest.mark.slow
def test_fixed_coefficients_under_a_constant_sky_and_through_a_thin_lens_pixel_by_pixel():
    """Fixed coefficients against mi.render(path), max_depth 2 (direct light: the control variate
    acts at the primary hit alone, and the smaller variance sharpens the test), every pixel
    (Bonferroni over 3 × 256) and the image mean:

    - a constant sky over rough metal and diffuse spheres, two and three strategies: half the
      light samples (the constant emitter samples the whole sphere) fall below the horizon,
      where f = 0 but h = (1/w_L, 0, 0) ≠ 0; and rough-metal BSDF samples that leave the
      hemisphere fail (h_B = 1/w_B).
    - the thin-lens camera (aperture and pixel jitter move the primary hit; misses of the
      black background keep no control variate, though their a ≠ 0).

    Caught: the densities not computed where f is zero (h = 0 for every sample with f = 0 in
    integrator._sample_paths): under the sky E[h_L] = 1/2, a bias of +a_L/2 (+5 … +25 % of
    each pixel; t = 58 at the worst pixel, the image mean's z = 229); failed samples given
    h = 0: under the sky the image mean's z = 5.0; the control variate applied outside the
    mixture (the select on ``mixture`` dropped): through the thin lens a background pixel
    of path's 0 gets 0.0036 (t = ∞), the image mean's z = 13. Power (asserted): a bias of 15 %
    of the value at the median pixel and 1 % of the image mean under the sky, 30 % and 4 %
    through the thin lens."""
    tests = 3 * P
    sky = sky_scene(SIZE)
    reference = path_replicates(sky, 2, R_PATH, SPP_PATH, seed=5000)
    for S, w in ((2, (0.5, 0.5)), (3, (0.4, 0.3, 0.3))):
        a = fixed_coefficients(sky, S, seed=10 + S)
        ours = fixed_replicates(sky, S, a, w, R_OURS, SPP_OURS, 6000 + 100 * S, 2)
        assert_agrees(ours, reference, tests, median=0.15, image=0.01, label=f"sky S={S}:")

    lens = thin_lens_scene(SIZE)
    assert lens.sensors()[0].needs_aperture_sample()
    reference = path_replicates(lens, 2, R_PATH, SPP_PATH, seed=5000)
    a = fixed_coefficients(lens, 2, seed=20)
    ours = fixed_replicates(lens, 2, a, (0.5, 0.5), R_OURS, SPP_OURS, 7000, 2)
    assert_agrees(ours, reference, tests, median=0.30, image=0.04, label="thin lens:")


# ------------------------------------------------ 1b. learned coefficients

# (strategies, learning, K, M, N, R). With M = 4 the coefficients are so noisy (A from 4 or 8
# samples, often ill-conditioned) that a pixel resolves only several times its value, but the
# image mean, 256 pixels of learning passes, resolves the bias of coefficients fitted to their
# own samples. The per-pixel configurations take their power from a render of 8² pixels whose
# samples are mostly the final render's: replicates of a few samples each are too skewed by
# the indirect light (a skewness of 2 at the median pixel, 24 samples, max_depth 6) for a
# Bonferroni bound over 256 pixels (at other seeds, 1 false alarm in 16 runs of 16² configurations
# of 24 … 64 samples per replicate; none in 24 runs of these).
SMALL_M = (2, "global", 2, 4, 12, 64)
LEARNED = [(3, "global", 2, 8, 272, 32), (2, "direct", 2, 8, 272, 32), (3, "direct", 2, 16, 288, 32)]


@pytest.fixture(scope="module")
def cornell8():
    return load_cornell(8)


@pytest.fixture(scope="module")
def cornell8_path(cornell8):
    """mi.render(path) of the 8² Cornell box, max_depth 6, 32 × 2048 samples per pixel."""
    return path_replicates(cornell8, DEPTH, R_PATH, 2048, seed=1000)


@pytest.mark.slow
def test_coefficients_learned_from_few_samples_keep_the_image_unbiased(cornell, cornell_path):
    """render.run with the learner newton-cv, two strategies, global learning, K = 2 iterations of
    M = 4 samples and 4 more for the render (2/3 of every pixel's samples are learning samples,
    in the image), max_depth 6: 64 replicates, each learning its own weights and coefficients,
    against mi.render(path), every pixel (Bonferroni over 256) and the image mean. Every learning
    pass applies the coefficients of the passes before it (none for the first), the final render
    those of both: each is independent of the samples it corrects, so the image is unbiased
    however noisy a is.

    Caught: the coefficients solved from a pass's own moments and applied to that same pass
    (run_series rerunning the pass with its seed, the in-sample least-squares fit): the image
    mean moves by +98 % (z = 12.6); the control variate's mean left out: t = −33 at the worst
    pixel. Power (asserted): a bias of 50 % of the image mean; a pixel
    resolves only 10 times its value (asserted; the learned per-pixel tests below have the
    power per pixel)."""
    S, learning, K, M, N, R = SMALL_M
    ours = run_replicates(cornell, R, 11_000 + 1000 * S + 100 * M, strategies=S, learner="newton-cv",
                          learning=learning, iterations=K, learn_spp=M, spp=N, max_depth=DEPTH)
    assert_agrees(ours, cornell_path, P, median=10.0, image=0.50, label=f"S={S} {learning} M={M}:")


@pytest.mark.slow
@pytest.mark.parametrize("S,learning,K,M,N,R", LEARNED, ids=[f"S{c[0]}-{c[1]}-M{c[3]}" for c in LEARNED])
def test_learned_coefficients_match_mitsuba_path_pixel_by_pixel(cornell8, cornell8_path, S, learning, K, M, N, R):
    """render.run with the learner newton-cv (two and three strategies, global and direct
    learning: direct fits a to the direct light, and the render applies it to all of F; K = 2
    iterations of M = 8 or 16 samples, the learning samples in the image; max_depth 6) on the 8²
    Cornell box, R = 32 replicates each learning its own weights and coefficients, against
    mi.render(path): every pixel (Bonferroni over 64) and the image mean.

    Caught: the control variate's mean left out (−Σ a_k h_k): t = −27 … −55 at the worst pixel;
    the densities not computed where f = 0 (h = 0 there): t = 8 … 19; the control variate
    applied outside the mixture: t = 7 … 11 in the edge pixels, whose camera rays partly leave
    the open box; p_α in place of p_α² in the moments (a still unbiased, but worse): three
    strategies, global, resolves only 49 % at the median pixel. Power (asserted): a bias of 35 %
    of the value at the median pixel and 15 % of the image mean (measured over 8 other seeds:
    14 … 27 % and 4 … 12 %; a rare ill-conditioned A inflates the image's standard error)."""
    ours = run_replicates(cornell8, R, 21_000 + 1000 * S + 100 * M, strategies=S, learner="newton-cv",
                          learning=learning, iterations=K, learn_spp=M, spp=N, max_depth=DEPTH)
    assert_agrees(ours, cornell8_path, 64, median=0.35, image=0.15, label=f"S={S} {learning} M={M}:")


# ------------------------------------------------ 2. the analytic case: f = k·p_B

RHO, SKY = (0.8, 0.5, 0.3), (1.0, 2.0, 0.5)


def lambertian_plane(size=8):
    """A diffuse rectangle filling the view under a constant sky: at every primary hit
    f(ω)·L = ρ·L·cos θ/π = ρ·L·p_B(ω) exactly (max_depth 2), so F = ρ·L·h_B and a = (0, ρ·L)
    (0, ρ·L, 0 with three strategies) makes F_a = ρ·L in every sample."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 30,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0, 2], [0, 0, 0], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}}},
        "sky": {"type": "constant", "radiance": {"type": "rgb", "value": list(SKY)}},
        "plane": {"type": "rectangle", "to_world": mi.ScalarTransform4f().scale(5),
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": list(RHO)}}},
    })


@pytest.mark.parametrize("S", [2, 3])
def test_learned_control_variate_removes_the_variance_where_f_is_a_multiple_of_p_B(S):
    """Where f = k·p_B at every pixel, newton-cv's final render (global learning, 2 iterations of
    64 samples, the learning samples kept out of the image) has no variance left: V_render is
    zero within its standard error (the spread of its 64 pixels' V) and float32 rounding (1e-10
    of the value squared), and every pixel equals ρ·L, with no pixel fallen back to a = 0;
    newton's V_render (its learned weights alone) is resolved above zero, by more than Z
    standard errors.

    Caught: p_α in place of p_α² in the moments (cv_hh and cv_Fh summed from h·p_w = p_k, in place
    of h = p_k/p_w): V_render 69 and 4.9 (two, three strategies) against newton's 0.045 and
    0.056; the control variate's mean left out (−Σ a_k h_k): no variance either, but every pixel
    0 in place of ρ·L; the densities not computed where f = 0 (h = 0 there): with three
    strategies p_L and p_U are both constant above the horizon, so h_L ∝ h_U in every sample
    but the light samples below it; with those zeroed A is singular in all 64 pixels, a = 0
    (V_render = newton's). Power (asserted): a
    V_render of a millionth of newton's fails."""
    scene = lambertian_plane()
    value = np.asarray(RHO) * np.asarray(SKY)
    V, SE, results = {}, {}, {}
    for learner in ("newton", "newton-cv"):
        config = render.Configuration(strategies=S, learner=learner, learning="global", iterations=2, learn_spp=64,
                                      spp=128 + 256, max_depth=2, seed=3, learning_in_image=False)
        results[learner] = render.run(scene, config, progress=False)
        V[learner] = results[learner].stats["variance_render"]
        SE[learner] = results[learner].variance.std(ddof=1) / np.sqrt(results[learner].variance.size)
    print(f"S={S}: V_render newton {V['newton']:.3g} ± {SE['newton']:.2g}, "
          f"newton-cv {V['newton-cv']:.3g} ± {SE['newton-cv']:.2g}")
    rounding = 1e-10 * np.sum(value ** 2)   # float32 estimates: a relative error of 1e-7 is a variance of 1e-14
    assert V["newton-cv"] <= Z * SE["newton-cv"] + rounding, \
        f"newton-cv: V_render {V['newton-cv']:.3g} ± {SE['newton-cv']:.2g}"
    assert V["newton"] > Z * SE["newton"], f"newton: V_render {V['newton']:.3g} ± {SE['newton']:.2g} not resolved"
    assert Z * SE["newton-cv"] + rounding < 1e-6 * V["newton"], "power: a V_render of a millionth of newton's fails"
    image = results["newton-cv"].image.reshape(-1, 3)
    np.testing.assert_allclose(image, np.tile(value, (len(image), 1)), rtol=1e-5, err_msg="F_a = ρ·L in every sample")
    assert results["newton-cv"].stats["control_variate_fallback_pixels"] == 0
