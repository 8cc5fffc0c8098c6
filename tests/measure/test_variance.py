"""Eq. 2's variance at a fixed primary hit, beside the jittered image's (docs/method.md §3).

Two samples share each camera ray; their spread measures E_x[Var(F | x)], the variance
the supplemental reports and the weights change, while the camera sample stays jittered.
"""

import os

import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.measure import metrics
from localbalance.method import run as render

Z = 4.0
SCENES = os.path.join(os.path.dirname(__file__), "..", "..", "scenes")


def emitter_edge_scene(size=16):
    """A pinhole looking at the edge of an area light on black: F is the emitted radiance
    at the primary hit, so nothing varies once x is fixed, while the footprint of the
    pixels on the edge straddles light and black."""
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 30,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0, 4], [0, 0, 0], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": size, "height": size, "rfilter": {"type": "box"}}},
        "light": {"type": "rectangle",
                  "to_world": mi.ScalarTransform4f().translate([0.61, 0.37, 0]).rotate([0, 0, 1], 20),
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [3.0, 2.0, 1.0]}}},
    })


def test_eq2_variance_is_zero_where_only_the_footprint_varies():
    scene = emitter_edge_scene()
    result = render.run(scene, render.Configuration(spp=256, seed=3), progress=False)
    edge = result.variance_image > 0
    assert edge.sum() >= 8, "the light's edge should cross several pixels"
    assert result.stats["variance_image"] > 0.01
    # pairs share x exactly: their spread is zero up to rounding
    assert result.stats["variance"] <= 1e-6 * result.stats["variance_image"]


@pytest.mark.slow
def test_eq2_variance_matches_pixel_centre_renders_on_the_cornell_box():
    """The mean eq. 2 variance of a jittered render is within 5 % of that of a render whose
    samples all pass through the pixel centres (the issue's criterion), while the image
    variance is far from both; three seeds each give the comparison's standard error."""
    scene = mi.load_file(os.path.join(SCENES, "cornell-box", "scene.xml"), resx=64, resy=64)
    seeds = (1, 2, 3)
    stats = {(jitter, seed): render.run(scene, render.Configuration(spp=1024, seed=seed, pixel_jitter=jitter),
                                        progress=False).stats
             for jitter in (True, False) for seed in seeds}
    V = {j: np.array([stats[j, s]["variance"] for s in seeds]) for j in (True, False)}
    ratio = V[True].mean() / V[False].mean()
    se = ratio * np.hypot(*(V[j].std(ddof=1) / np.sqrt(len(seeds)) / V[j].mean() for j in (True, False)))
    assert abs(ratio - 1) < 0.05, f"eq. 2's V jittered / at the centres = {ratio:.3f} ± {se:.3f}"
    assert se < 0.025, f"the comparison's standard error ({se:.3f}) should resolve 5 %"
    image = np.mean([stats[True, s]["variance_image"] for s in seeds])
    assert image > 2 * V[True].mean(), "the footprint term dominates the image variance here"
    centre = np.mean([stats[False, s]["variance_image"] for s in seeds])
    assert abs(centre / V[False].mean() - 1) < 0.05, "at the centres both variances are eq. 2's"


def test_image_variance_is_that_of_independent_jittered_samples():
    """V_image from pairs estimates Var(F) of one jittered sample: per pixel it agrees with
    the plain sample variance of a pass of independent samples (no pairs): their per-pixel
    differences average to 0 within the standard error of that mean (a mean of per-pixel
    ratios would not: the ratio of two noisy estimates is biased upwards)."""
    scene = load_cornell(16)
    config = render.Configuration(spp=4096, seed=4)
    integrator = render.make_integrator(config)
    weights = np.full((16 * 16, 2), 0.5, np.float32)
    single = integrator.sample_pass(scene, scene.sensors()[0], weights, 17, 4096, group=1)
    plain = (single["yy"] - single["y"] ** 2 / 4096) / 4095
    paired = render.run(scene, config, progress=False, integrator=integrator)
    lit = plain > 0
    difference = paired.variance_image.ravel()[lit] - plain[lit]
    se = difference.std(ddof=1) / np.sqrt(difference.size)
    assert abs(difference.mean()) < Z * se, \
        f"V_image − independent-sample variance = {difference.mean():.4f} ± {se:.4f} (of {plain.mean():.4f})"
    assert Z * se < 0.1 * plain[lit].mean(), "the comparison resolves 10 % of the variance"
    # and it is not eq. 2's: here the footprint term is a large part of it
    assert paired.stats["variance"] < 0.7 * paired.stats["variance_image"]


def test_variances_of_known_pairs():
    """The estimators on simulated samples whose variances are known: pairs sharing a
    footprint value I (Var_x I = B = 0.25) plus their own noise (W = 0.09). W from the pairs
    and W + B from the rest match the values drawn; N times the variance of the pixel mean,
    from both (variance_of_mean), matches the spread of the pixel means themselves over
    the pixels (each pixel an independent replicate), within 4 standard errors of each.

    Caught: variance_of_mean as the independent samples' W + B (0.34, where the pairs' shared
    footprint makes it 2B + W = 0.59)."""
    rng = np.random.default_rng(0)
    n_pixels, n = 40000, 8
    I = rng.normal(1.0, 0.5, size=(n_pixels, n // 2))
    F = np.repeat(I, 2, axis=1) + rng.normal(0, 0.3, size=(n_pixels, n))
    sums = {"y": F.sum(1), "yy": (F ** 2).sum(1), "pairs": 0.5 * ((F[:, ::2] - F[:, 1::2]) ** 2).sum(1)}
    W, total = metrics.variances([sums], [n])
    assert abs(W.mean() - 0.09) < Z * W.std() / np.sqrt(n_pixels)
    assert abs(total.mean() - 0.34) < Z * total.std() / np.sqrt(n_pixels)
    estimate = metrics.variance_of_mean(W, total)
    spread = n * F.mean(axis=1).var(ddof=1)          # relative standard error sqrt(2 / (n_pixels − 1))
    se = np.hypot(estimate.std() / np.sqrt(n_pixels), spread * np.sqrt(2 / (n_pixels - 1)))
    assert abs(estimate.mean() - spread) < Z * se, f"{estimate.mean():.4f} vs spread {spread:.4f} ± {se:.4f}"


def test_the_variance_at_the_supplementals_N_is_a_real_render_at_that_N():
    """A global learning run from a poor α₀ (0.1, so its learning phases are noisy) at
    N = 512 with K·M = 256 predicts its V at N = 32768 from its own phases
    (analysis.variance_at); a real render at N = 32768 with the same seed (the same
    learning phases, bit for bit) must agree within 4 standard errors of the difference,
    taken over the pixels, which only the two final renders' noise makes. The uncorrected
    V of the N = 512 run must lie outside that tolerance: the test tells the correction from none.
    Caught: V_render weighted by N − K·M instead of N − n (0.04041 against the pixels' 0.04010);
    variance_render pooled over every phase instead of the final render's (run.result_of:
    the final render alone at N = 32768 has V 0.0610, the pooled one 0.0398)."""
    from localbalance.measure.analysis import variance_at
    from localbalance.supplemental import N as N_stated

    scene = load_cornell(16)
    base = render.Configuration(learning="global", iterations=4, learn_spp=64, spp=512, seed=5,
                                weights0=(0.9, 0.1))
    short = render.run(scene, base, progress=False)
    render_only = render.run(scene, render.Configuration(**{**base.__dict__, "learning_in_image": False}),
                             progress=False)
    real = render.run(scene, render.Configuration(**{**base.__dict__, "spp": N_stated}), progress=False)
    np.testing.assert_array_equal(short.history, real.history)         # the same learning phases
    assert render_only.stats["variance"] == pytest.approx(short.stats["variance_render"], rel=1e-6)
    n = base.spp
    predicted = (n * short.variance + (N_stated - n) * render_only.variance) / N_stated   # per pixel
    diff = predicted - real.variance
    se = diff.std(ddof=1) / np.sqrt(diff.size)
    assert variance_at(short.stats, N_stated) == pytest.approx(predicted.mean(), rel=1e-6)
    assert abs(variance_at(short.stats, N_stated) - real.stats["variance"]) < Z * se
    assert abs(short.stats["variance"] - real.stats["variance"]) > Z * se   # the N = 512 V is not it
