"""The reference of every unbiasedness test, Mitsuba's own ``path`` integrator run by
Mitsuba itself (``mi.render``), and the statistics of comparing with it.

Seeds are fixed; every tolerance comes from standard errors that the test measures. The
variance of a reference's pixel means comes from the spread of R independent renders with
different seeds, so that it holds whatever a render does inside. Per pixel, the difference
of two pixel means over its Welch standard error is held against the Student-t bound of a
two-sided test whose false-alarm rate FALSE_ALARM is shared by all the pixel comparisons of
a test (Bonferroni); image means are compared by z_score within Z standard errors.
"""

import functools
import math
from dataclasses import dataclass

import mitsuba as mi
import numpy as np

from localbalance.measure import metrics
from localbalance.method import run as render

Z = 4.0                  # two-sided, for single comparisons of means (false alarm 6.3e-5)
FALSE_ALARM = 6.3e-5     # of a whole test's pixel comparisons together


def z_score(a, b):
    """(mean a − mean b) over the combined standard error of two renders' stats."""
    return (a["mean_luminance"] - b["mean_luminance"]) / np.hypot(a["standard_error"], b["standard_error"])


# ------------------------------------------------------------ Student's t (no scipy here)

def _betacf(a, b, x):
    """Continued fraction of the incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1.0)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        for aa in (m * (b - m) * x / ((a - 1.0 + 2 * m) * (a + 2 * m)),
                   -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 1.0 + 2 * m))):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return h


def _betainc(a, b, x):
    """Regularised incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_tail(t, dof):
    """P(|T| > t) for Student's t with ``dof`` degrees of freedom."""
    return _betainc(dof / 2.0, 0.5, dof / (dof + t * t))


@functools.lru_cache(maxsize=None)
def t_bound(rate, dof):
    """|t| bound of a two-sided test with false-alarm rate ``rate``."""
    lo, hi = 0.0, 1e4
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_tail(mid, dof) > rate else (lo, mid)
    return 0.5 * (lo + hi)


# ---------------------------------------------------------------- per-pixel comparisons

@dataclass(frozen=True)
class PixelMeans:
    """Per-pixel mean luminance (flattened), the variance of that mean and its degrees of
    freedom: of R independent renders (from their spread), or of one render of ours."""

    mean: np.ndarray
    var: np.ndarray
    dof: float
    width: int

    @property
    def stats(self) -> dict:
        """The image mean and its standard error, as the keys of a render's stats (z_score)."""
        return {"mean_luminance": float(self.mean.mean()),
                "standard_error": float(np.sqrt(self.var.sum()) / self.mean.size)}


def from_replicates(images) -> PixelMeans:
    Y = np.stack([metrics.luminance(np.asarray(im, np.float64)).ravel() for im in images])
    return PixelMeans(Y.mean(axis=0), Y.var(axis=0, ddof=1) / len(Y), len(Y) - 1, np.shape(images[0])[1])


def of_render(result) -> PixelMeans:
    """One render.run result: its pixel means and their variance from its own per-pixel
    variances (metrics.variance_of_mean; tests/method/test_render.py checks them against the
    spread of independent renders), with the degrees of freedom of its N/2 pairs."""
    N = result.stats["spp_image"]
    return PixelMeans(metrics.luminance(result.image).ravel(),
                      metrics.variance_of_mean(result.variance, result.variance_image).ravel() / N,
                      N / 2 - 1, result.image.shape[1])


def run_replicates(scene, R, seed, **config) -> PixelMeans:
    """R render.run images of one configuration, seeds seed … seed + R − 1."""
    return from_replicates([render.run(scene, render.Configuration(seed=seed + r, **config),
                                       progress=False).image for r in range(R)])


def path_replicates(scene, depth, R, spp, seed) -> PixelMeans:
    """R images of Mitsuba's own path integrator run by Mitsuba itself (mi.render; the test
    scenes' box filter makes a pixel the plain mean of its samples), seeds seed … seed + R − 1."""
    path = mi.load_dict({"type": "path", "max_depth": depth})
    return from_replicates([mi.render(scene, integrator=path, spp=spp, seed=seed + r).numpy()
                            for r in range(R)])


@dataclass
class Comparison:
    t: np.ndarray          # per pixel, difference / Welch standard error
    tail: np.ndarray       # two-sided p-value of each pixel
    bound: np.ndarray      # per-pixel |t| bound (Bonferroni over ``tests``)
    se: np.ndarray         # standard error of the difference
    rate: float
    ours: PixelMeans
    ref: PixelMeans
    width: int             # of the image, to name a pixel (row, column)

    def resolvable(self) -> np.ndarray:
        """Per pixel, the bias that this test resolves, relative to the pixel's value."""
        return self.bound * self.se / np.maximum(np.abs(self.ref.mean), 1e-12)

    def image_z(self) -> tuple[float, float]:
        """(z, standard error) of the image-mean difference (pixels are independent)."""
        se = float(np.sqrt(np.sum(self.se ** 2)) / self.se.size)
        return float((self.ours.mean - self.ref.mean).mean() / se), se

    def worst(self) -> str:
        i = int(np.argmin(self.tail))
        return (f"pixel {divmod(i, self.width)}: {self.ours.mean[i]:.5f} vs path {self.ref.mean[i]:.5f} "
                f"(t = {self.t[i]:.2f}, bound {self.bound[i]:.2f}, p = {self.tail[i]:.2g} "
                f"< {self.rate:.2g})")

    def passes(self) -> bool:
        return bool(np.all(self.tail > self.rate))

    def summary(self) -> str:
        i = int(np.argmin(self.tail))
        z, se = self.image_z()
        return (f"max |t|/bound {abs(self.t[i]) / self.bound[i]:.2f} at {divmod(i, self.width)}, "
                f"median resolvable {np.median(self.resolvable()):.3f}, image z {z:.2f} (SE {se:.2g})")


def compare(ours: PixelMeans, ref: PixelMeans, tests: int) -> Comparison:
    """Welch t per pixel; ``tests``: how many pixel comparisons share FALSE_ALARM."""
    d = ours.mean - ref.mean
    v = ours.var + ref.var
    rate = FALSE_ALARM / tests
    spread = v > 0                      # a pixel without spread (constant on both sides) must agree exactly
    safe = np.where(spread, v, 1.0)
    dof = (ours.var ** 2 / ours.dof + ref.var ** 2 / ref.dof)
    dof = np.where(spread, safe ** 2 / np.where(spread, dof, 1.0), 1e9)     # Welch–Satterthwaite
    t = np.where(spread, d / np.sqrt(safe), np.where(d == 0, 0.0, np.inf))
    tail = np.array([t_tail(abs(ti), ni) if np.isfinite(ti) else 0.0 for ti, ni in zip(t, dof)])
    bound = np.array([t_bound(rate, float(ni)) for ni in np.floor(np.minimum(dof, 1e9))])
    return Comparison(t, tail, bound, np.sqrt(v), rate, ours, ref, ours.width)


def assert_agrees(ours: PixelMeans, ref: PixelMeans, tests: int, median: float, image: float,
                  label: str = "") -> None:
    """Every pixel and the image mean agree (Bonferroni over ``tests`` comparisons), and the
    comparison resolves a bias of ``median`` of the value at its median pixel and of
    ``image`` of the image mean (its power)."""
    c = compare(ours, ref, tests)
    z, se = c.image_z()
    print(label, c.summary())
    assert c.passes(), f"{label} {c.worst()}"
    assert abs(z) < Z, f"{label} image mean {ours.mean.mean():.5f} vs path {ref.mean.mean():.5f} (z = {z:.2f})"
    assert np.median(c.resolvable()) < median, f"{label} resolves {np.median(c.resolvable()):.3f} at the median pixel"
    assert image * ref.mean.mean() > Z * se, f"{label} image-mean standard error {se:.2g}"
