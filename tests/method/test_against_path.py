"""The renders against Mitsuba's own ``path`` integrator run by ``mi.render``, pixel by
pixel (docs/method.md §1): fixed weights, the ground truth, learned three-strategy weights,
failed light samples and the uniform density, a thin-lens camera. Each catches a deliberate
bug that the image-mean tests let through (named in its docstring).

Statistics (tests/reference.py): seeds are fixed; every tolerance comes from standard
errors that the test measures itself, and every test for the absence of a bias asserts its
power (the bias it resolves). Each side's variance comes from the spread of R independent renders,
Bonferroni over a test's pixels.
"""

import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell, sky_scene, thin_lens_scene
from localbalance.method import run as render
from reference import assert_agrees, compare, of_render, path_replicates, run_replicates

SIZE = 16
P = SIZE * SIZE
DEPTH = 6

R_OURS, SPP_OURS = 64, 64       # render.run replicates: 4096 samples per pixel
R_PATH, SPP_PATH = 32, 2048     # mi.render(path) replicates: 65536 samples per pixel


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



# ------------------------------------------------ 2. three strategies, learned

@pytest.mark.slow
def test_three_strategy_learned_weights_match_mitsuba_path_pixel_by_pixel(cornell, cornell_path):
    """Global learning, three strategies (2 iterations of 32 samples, 128 in all, learning samples
    in the image): every pixel against mi.render(path). Each replicate learns its own weights.
    Power: a bias of 20 % of the value at the median pixel, 3 % of the image mean (asserted)."""
    ours = run_replicates(cornell, R_OURS, 7000, strategies=3, learning="global", iterations=2,
                          learn_spp=32, spp=128, max_depth=DEPTH)
    assert_agrees(ours, cornell_path, P, median=0.20, image=0.03)



# ------------------------------------------------ 3. densities and failed samples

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


# ------------------------------------------------ 4. cameras: rays from the sensor itself

@pytest.mark.slow
def test_thin_lens_matches_mitsuba_path_pixel_by_pixel():
    """A thin-lens camera: render.run (α = 0.5, max_depth 6) against mi.render(path) pixel by pixel.

    Caught: the aperture sample fixed at the lens centre (sample3 = 0.5, the pinhole of the
    old sample_pixels), which moves the defocused pixels far beyond their standard errors.
    Power: a bias of 35 % of the value at the median pixel, 4 % of the image mean (asserted)."""
    scene = thin_lens_scene(SIZE)
    assert scene.sensors()[0].needs_aperture_sample()
    ref = path_replicates(scene, DEPTH, R_PATH, SPP_PATH, seed=5000)
    ours = run_replicates(scene, R_OURS, 6000, spp=SPP_OURS, max_depth=DEPTH)
    assert_agrees(ours, ref, P, median=0.35, image=0.04)
