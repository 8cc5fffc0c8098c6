"""The passes' random numbers (docs/method.md §1): every pass of a split wavefront draws its
own, and one seed gives the same bits across runs and thread counts.

Statistics (tests/reference.py): seeds are fixed; every tolerance comes from standard
errors that the test measures itself, and every test for the absence of a bias asserts its
power (the bias it resolves).
"""

import os

import drjit as dr
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.method import run as render
from localbalance.method.passes import accumulate
from reference import Z, from_replicates

Y_SUM = "y"     # Σ luminance of a pass (passes.sample_pixels)
SIZE = 16
P = SIZE * SIZE


@pytest.fixture(scope="module")
def cornell():
    return load_cornell(SIZE)


# ------------------------------------------------ 1. every pass its own random numbers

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


# ------------------------------------------------ 2. determinism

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
