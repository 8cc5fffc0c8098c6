"""The standard error over seeds read pixel by pixel (measure/replication.py): a case
worked by hand, and its calibration on images whose pixels' variances are known, as
statistical assertions with fixed seeds."""

import math

import numpy as np
import pytest
from scipy.stats import t as student_t

from localbalance.measure.replication import POOLED_BLOCK, ratio_over_seeds, welch_satterthwaite

RATE = 0.01   # the verdicts' false-alarm rate per bound


def test_a_case_worked_by_hand():
    """Two seeds of a 1x2 image over a denominator of ones: the numerators (1, 3) and
    (3, 1) give R = 2 on both seeds; u = a − 2 has a variance of 2 over the seeds in each
    pixel, so Var(R_s) = 4 / 2², the mean of two seeds' SE √(1/2), and Satterthwaite's
    degrees of freedom 4² / (2² + 2²) = 2. Caught: the variances' sum divided by P, not P²."""
    a = np.array([[[1.0, 3.0]], [[3.0, 1.0]]])
    e = ratio_over_seeds(a, np.ones_like(a))
    assert (e.value, e.se, e.df) == pytest.approx((2.0, math.sqrt(0.5), 2.0))
    one = ratio_over_seeds(a[:1], np.ones_like(a[:1]))
    assert one.value == 2.0 and math.isnan(one.se) and math.isnan(one.df)
    with pytest.raises(ValueError, match="the same"):
        ratio_over_seeds(a, np.ones((2, 2, 2)))


def _images(rng, replications, seeds, sigma, correlated=0):
    """Numerators (ref. variance, about 2 per pixel) and denominators (about 1) of a ratio
    whose true value is 2: per pixel independent noise of standard deviation ``sigma``
    (H, W) on each, a tenth of the denominator's shared with the numerator; with
    ``correlated`` R, each pixel's noise is the mean of its (2R+1)² neighbours' (a pooled
    learner's reach)."""
    shape = (replications, seeds, *sigma.shape)
    noise_a, noise_b = rng.standard_normal(shape), rng.standard_normal(shape)
    if correlated:
        k = 2 * correlated + 1
        for noise in (noise_a, noise_b):
            padded = np.pad(noise, ((0, 0), (0, 0), (correlated,) * 2, (correlated,) * 2))
            noise[...] = sum(padded[..., dy:dy + sigma.shape[0], dx:dx + sigma.shape[1]]
                             for dy in range(k) for dx in range(k)) / k
    b = 1.0 + sigma * noise_b
    a = 2.0 + 2.0 * sigma * (noise_a + 0.1 * noise_b)
    return a, b


def _calibration(a, b, pooled=False):
    """Over the replications: the mean predicted variance of one seed's ratio (n·SE²) over
    the replications' spread of one seed's ratio, and the share of 3-seed bands (Student's
    t at the estimate's degrees of freedom, RATE per bound) that hold the true mean of R."""
    estimates = [ratio_over_seeds(a[r], b[r], pooled) for r in range(a.shape[0])]
    seeds = a.shape[1]
    ratios = (a.mean(axis=(2, 3)) / b.mean(axis=(2, 3)))
    truth = ratios.mean()
    predicted = np.mean([seeds * e.se ** 2 for e in estimates])
    covered = np.mean([abs(e.value - truth) <= student_t.ppf(1 - RATE, e.df) * e.se for e in estimates])
    return predicted / ratios.var(ddof=1), covered


def test_the_error_predicts_the_seeds_spread_where_a_few_pixels_carry_it():
    """1000 replications of 3 seeds on a 16x16 image where 4 pixels carry most of the
    variance (few degrees of freedom): n·SE² averages to one seed's variance within 10 %,
    and the 98 % band holds the truth in at least 97 % of them. Caught: SE² divided by the
    seeds' count twice (×1/3) and not at all (×3), the degrees of freedom (n − 1)·P (bands
    too narrow: 96.8 % coverage)."""
    rng = np.random.default_rng(20201009)
    sigma = np.full((16, 16), 0.02)
    sigma[3, 5] = sigma[9, 2] = sigma[12, 12] = sigma[0, 15] = 0.3
    ratio, covered = _calibration(*_images(rng, 1000, 3, sigma))
    assert ratio == pytest.approx(1.0, rel=0.1)
    assert covered >= 0.97


def test_the_degrees_of_freedom_follow_where_the_variance_is():
    """Equal pixels: many degrees of freedom (about P(n − 1)/(1 + 2/(n − 1)) = P for
    3 seeds); one pixel carrying all of it: about n − 1. Caught: the seeds less one."""
    rng = np.random.default_rng(7)
    even = np.full((16, 16), 0.05)
    heavy = np.full((16, 16), 1e-4)
    heavy[8, 8] = 0.3
    a, b = _images(rng, 1, 3, even)
    assert ratio_over_seeds(a[0], b[0]).df > 150
    a, b = _images(rng, 1, 3, heavy)
    assert ratio_over_seeds(a[0], b[0]).df < 3


def test_a_pooled_render_counts_the_neighbours_it_shares_with():
    """Noise shared within a pooled learner's reach: read pixel by pixel, the seeds'
    variance is under-predicted (by about the window's (2R+1)² = 25 neighbours); read
    in blocks with their neighbours' covariances, it is predicted within 20 %, with the
    98 % band's coverage at least 96 %. Caught: the blocks without their neighbours'
    covariances (×0.39, 88 % coverage)."""
    rng = np.random.default_rng(11)
    sigma = np.full((32, 32), 0.05)
    a, b = _images(rng, 400, 3, sigma, correlated=2)
    assert POOLED_BLOCK == 4
    ratio, covered = _calibration(a, b, pooled=True)
    assert ratio == pytest.approx(1.0, rel=0.2) and covered >= 0.96
    independent, _ = _calibration(a, b)
    assert independent < 0.2


def test_welch_satterthwaite_worked_by_hand():
    """Two equal errors of ν degrees of freedom: 2ν; an exact term adds none; a term of
    infinite degrees of freedom leaves the other's scaled by its share; NaN stays NaN.
    Caught: the smaller of the two (ν) in place of 2ν."""
    assert welch_satterthwaite((0.1, 0.1), (2, 2)) == pytest.approx(4.0)
    assert welch_satterthwaite((0.1, 0.0), (2, 14)) == pytest.approx(2.0)
    assert welch_satterthwaite((0.1, 0.1), (2, math.inf)) == pytest.approx(8.0)
    assert welch_satterthwaite((0.0, 0.0), (2, 2)) == math.inf
    assert math.isnan(welch_satterthwaite((0.1, 0.1), (math.nan, 2)))
