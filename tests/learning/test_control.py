"""The control variate's coefficients (learning/control.py): the per-pixel solve of A a = b
and its fallback, the order in which a run learns and applies them, and the coefficients a
run learns against a brute-force least-squares fit of F on h on independent samples.

Statistics (tests/reference.py): seeds are fixed; the tolerance comes from the OLS
(heteroscedasticity-robust) standard errors of the brute-force fit, Bonferroni over every
pixel, strategy and channel, and the test asserts its power (the difference it resolves).
Each docstring names the deliberate bug the test caught.
"""

import drjit as dr
import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.learning import control
from localbalance.method import run as render
from localbalance.method.passes import camera_ray
from reference import FALSE_ALARM, t_bound

WARM_UP = 0xFFFFFFFF   # run_series's seed of the passes that only compile its kernels


# ------------------------------------------------ 1. the solve

def sums_of(A, b):
    """The sums ``cv_hh`` (P, S(S+1)/2, order of control.pairs) and ``cv_Fh`` (P, 3S: strategy by
    strategy, channel by channel) of a (P, S, S) A and a (P, S, 3) b."""
    S = A.shape[1]
    return np.stack([A[:, i, k] for i, k in control.pairs(S)], axis=1), b.reshape(len(b), 3 * S)


def test_the_sums_are_laid_out_as_solve_reads_them():
    """moment_terms (what a learning pass sums per sample) against the layout solve reads:
    cv_hh the pairs (0,0), (0,1), (1,1) (two strategies), cv_Fh F_c h_k at 3k + c.

    Caught: cv_Fh summed channel by channel in moment_terms (F_c h_k at S·c + k), which the
    brute-force fit below also caught (the median |t| 35 and 51)."""
    h = (mi.Float(2.0), mi.Float(3.0))
    terms = control.moment_terms(h, mi.Color3f(1.0, 10.0, 100.0))
    assert control.pairs(2) == [(0, 0), (0, 1), (1, 1)]
    assert [v[0] for v in map(np.asarray, terms["cv_hh"])] == [4.0, 6.0, 9.0]
    assert [v[0] for v in map(np.asarray, terms["cv_Fh"])] == [2.0, 20.0, 200.0, 3.0, 30.0, 300.0]
    assert len(control.pairs(3)) == 6 and len(control.moment_terms(h + (mi.Float(1.0),), mi.Color3f(1.0))["cv_Fh"]) == 9


@pytest.mark.parametrize("S", [2, 3])
def test_solve_recovers_exactly_known_coefficients(S):
    """A well-conditioned A (P, S, S) and b = A a: solve gives a back to rounding, per pixel and
    channel, and no pixel falls back; Coefficients adds two passes' sums before solving.

    Caught: b read channel by channel (Fh.reshape(P, 3, S) transposed, in control.solve) in
    place of strategy by strategy: every coefficient wrong (by up to 22 in a of order 1)."""
    rng = np.random.default_rng(S)
    P = 7
    B = rng.normal(size=(P, S, S))
    A = B @ B.transpose(0, 2, 1) + np.eye(S)
    a_true = rng.normal(size=(P, S, 3))
    hh, Fh = sums_of(A, A @ a_true)
    a, fallback = control.solve(hh, Fh, S)
    np.testing.assert_allclose(a, a_true, rtol=1e-9, atol=1e-12)
    assert not fallback.any()

    coefficients = control.Coefficients(S, P)
    coefficients.add({"cv_hh": 0.25 * hh, "cv_Fh": 0.25 * Fh})
    coefficients.add({"cv_hh": 0.75 * hh, "cv_Fh": 0.75 * Fh})
    a, fallback = coefficients.solve()
    np.testing.assert_allclose(a, a_true, rtol=1e-9, atol=1e-12)
    assert not fallback.any()


def test_singular_ill_conditioned_and_nan_pixels_fall_back_to_zero():
    """Per pixel (two strategies): a regular A is solved; a singular one (no sample: A = 0, or
    the strategies' densities coinciding: h = (1, 1) in every sample), one whose condition is
    above control.MAX_CONDITION, and one with a NaN or an infinity in A or b fall back, a = 0,
    and are flagged; the others are untouched by them. A condition just below the bound is
    solved.

    Caught: the condition bound dropped (solvable = finite & np.isfinite(condition)): the pixel
    of condition 1e9 solved; the check for NaN/Inf dropped: np.linalg.cond raises on the NaN
    pixel (LinAlgError: SVD did not converge)."""
    cases = {
        "regular": (np.array([[2.0, 0.5], [0.5, 1.0]]), True),
        "no sample": (np.zeros((2, 2)), False),
        "coinciding densities": (np.ones((2, 2)), False),
        "condition 10 × the bound": (np.diag([1.0, 0.1 / control.MAX_CONDITION]), False),
        "condition 0.1 × the bound": (np.diag([1.0, 10.0 / control.MAX_CONDITION]), True),
        "NaN in A": (np.array([[1.0, np.nan], [np.nan, 1.0]]), False),
        "infinite b": (np.eye(2), False),
    }
    A = np.stack([A for A, _ in cases.values()])
    b = np.ones((len(cases), 2, 3))
    b[list(cases).index("infinite b"), 1, 2] = np.inf
    hh, Fh = sums_of(A, b)
    a, fallback = control.solve(hh, Fh, 2)
    for i, (name, (A_i, solved)) in enumerate(cases.items()):
        assert fallback[i] == (not solved), name
        expected = np.linalg.solve(A_i, b[i]) if solved else np.zeros((2, 3))
        np.testing.assert_allclose(a[i], expected, rtol=1e-9, err_msg=name)
    assert np.all(np.isfinite(a))


# ------------------------------------------------ 2. what a run learns, and where it applies it

def recorder():
    """A LocalBalanceIntegrator (of the current variant) that keeps every pass run_series asks
    of it but the warm-up: its learning mode, weights, coefficients and sums."""
    class Recorder(render.integrator_module.LocalBalanceIntegrator):
        def __init__(self, props):
            super().__init__(props)
            self.passes = []

        def sample_pass(self, scene, sensor, weights, seed, spp, learning="none", *args, coefficients=None, **kw):
            sums = super().sample_pass(scene, sensor, weights, seed, spp, learning, *args,
                                       coefficients=coefficients, **kw)
            if seed != WARM_UP:
                self.passes.append({"learning": learning, "weights": np.array(weights), "sums": sums,
                                    "a": None if coefficients is None else np.array(coefficients)})
            return sums
    return Recorder


def learned_run(scene, **config):
    """render.run with the learner newton-cv through a recorder: (its result, its learning passes,
    its render passes)."""
    config = render.Configuration(learner="newton-cv", **config)
    integrator = render.make_integrator(config, cls=recorder())
    result = render.run(scene, config, progress=False, integrator=integrator)
    learning = [p for p in integrator.passes if p["learning"] != "none"]
    rendering = [p for p in integrator.passes if p["learning"] == "none"]
    return result, learning, rendering


@pytest.mark.parametrize("S", [2, 3])
def test_each_pass_applies_the_coefficients_of_the_passes_before_it(S):
    """A run of K = 3 iterations (8 samples, a Cornell box of 8²): learning pass k applies
    exactly control.solve of the moments of passes 1 … k − 1 (a = 0 for the first), the final
    render those of all K, and the stats count that solve's fallback pixels.

    Caught: the coefficients solved from a pass's own moments and applied to that same pass
    (run_series rerunning it with its seed): 6 learning passes in place of 3, the second of each
    iteration applying coefficients that include its own samples."""
    result, learning, rendering = learned_run(load_cornell(8), strategies=S, learning="global", iterations=3,
                                              learn_spp=8, spp=64, max_depth=6, seed=4)
    assert len(learning) == 3 and len(rendering) == 1
    P = 64
    coefficients = control.Coefficients(S, P)
    for k, p in enumerate(learning + rendering):
        a, fallback = coefficients.solve()
        assert p["a"] is not None and np.array_equal(p["a"], a), f"pass {k + 1}: not the coefficients of passes 1 … {k}"
        if k < len(learning):
            coefficients.add(p["sums"])
    assert not learning[0]["a"].any()
    assert result.stats["control_variate_fallback_pixels"] == int(fallback.sum())
    assert np.abs(rendering[0]["a"]).max() > 0


def primary_samples(scene, weights, n, seed, learning, max_depth):
    """n samples per pixel at per-pixel ``weights`` (P, S), each through its own jittered camera
    ray, straight from integrator._sample_paths: per sample its h (n, P, S) and F (n, P, 3)
    (the learning integrand's RGB, which the moments sum), NaN/Inf samples dropped as the
    passes drop them (rows of zeros)."""
    S = weights.shape[1]
    integrator = render.make_integrator(render.Configuration(strategies=S, max_depth=max_depth))
    sensor = scene.sensors()[0]
    width, height = (int(v) for v in sensor.film().crop_size())
    P = width * height
    with dr.suspend_grad():
        index = dr.arange(mi.UInt32, n * P)
        pixel = index % P
        film_pixel = mi.Vector2u(pixel % width, pixel // width)
        sampler = mi.load_dict({"type": "independent"})
        sampler.seed(seed, n * P)
        ray, _ = camera_ray(sensor, index, mi.UInt32(seed ^ 0x5BD1E995), film_pixel)
        hit = scene.ray_intersect_preliminary(ray, coherent=True)
        w = [dr.gather(mi.Float, mi.Float(weights[:, s]), pixel) for s in range(S)]
        _, sample, _ = integrator._sample_paths(scene, sampler, ray, hit, w, learning, control=True)
        h = np.stack([np.asarray(h_k) for h_k in sample.h], axis=-1).astype(np.float64).reshape(n, P, S)
        F = np.asarray(sample.F).T.astype(np.float64).reshape(n, P, 3)
    valid = np.all(np.isfinite(h), axis=2) & np.all(np.isfinite(F), axis=2)
    return np.where(valid[..., None], h, 0.0), np.where(valid[..., None], F, 0.0)


def least_squares(h, F):
    """Per pixel and channel, np.linalg.lstsq of F on h (samples on axis 0) and the
    heteroscedasticity-robust (sandwich, HC0) standard errors of its coefficients: (P, S, 3) each."""
    n, P, S = h.shape
    a, se = np.zeros((P, S, 3)), np.zeros((P, S, 3))
    for p in range(P):
        H, y = h[:, p], F[:, p]
        a[p] = np.linalg.lstsq(H, y, rcond=None)[0]
        bread = np.linalg.pinv(H.T @ H)
        e = y - H @ a[p]
        for c in range(3):
            meat = (H * e[:, c:c + 1] ** 2).T @ H
            se[p, :, c] = np.sqrt(np.maximum(np.diag(bread @ meat @ bread), 0.0))
    return a, se


@pytest.mark.slow
@pytest.mark.parametrize("S", [2, 3])
def test_learned_coefficients_match_a_brute_force_least_squares_fit(S):
    """The coefficients of newton-cv's final render (K = 2 learning passes of M = 1024 samples,
    global learning, max_depth 2, the Cornell box 16²; the weights move between the passes)
    against np.linalg.lstsq of F on h, per pixel and channel, over N = 4096 independent samples
    (other seeds) at each pass's weights, straight from integrator._sample_paths. Both estimate
    the same least-squares coefficients; the difference's standard error is the brute-force fit's
    robust (sandwich) one times √(1 + N/M) (the learned fit's is the same samples' spread over M:
    the spread of 16 learned fits measured 1.04 times it), Bonferroni over every pixel, strategy
    and channel; no pixel may fall back.

    Caught: p_α in place of p_α² in the moments (the terms of cv_hh and cv_Fh summed from h·p_w =
    p_k, in place of h = p_k/p_w, in learning/sums.py): the median |t| 103 (two strategies) and
    157 (three), a off by 90 % of the pixel's value at the median; b read channel by channel in
    control.solve: the median |t| 33 and 51. (Fallen-back pixels also fail it, for h = 0 given
    to failed samples or to those where f = 0.) Power (asserted): a difference of 15 % of the
    pixel's value (Σ_k a_k) in the least resolved coefficient of the median pixel and channel
    (measured 7.5 % and 9.4 %)."""
    scene = load_cornell(16)
    P, M, N = 256, 1024, 4096
    result, learning, rendering = learned_run(scene, strategies=S, learning="global", iterations=2, learn_spp=M,
                                              spp=2 * M + 64, max_depth=2, seed=21)
    assert not np.array_equal(learning[0]["weights"], learning[1]["weights"]), "the weights should move"
    learned = rendering[0]["a"]
    samples = [primary_samples(scene, p["weights"], N, 500 + k, "global", 2) for k, p in enumerate(learning)]
    brute, se = least_squares(np.concatenate([h for h, _ in samples]), np.concatenate([F for _, F in samples]))
    se_difference = se * np.sqrt(1 + N / M)
    tests = P * S * 3
    bound = t_bound(FALSE_ALARM / tests, 1e9)
    # a pixel whose F is 0 in every sample (the ceiling, lit only indirectly) has a = 0 with no
    # spread: both fits must give it to rounding
    exact = se_difference == 0
    difference = learned - brute
    t = np.where(exact, np.where(np.abs(difference) <= 1e-6 * np.abs(brute).max(), 0.0, np.inf),
                 difference / np.where(exact, 1.0, se_difference))
    worst = np.unravel_index(np.argmax(np.abs(t)), t.shape)
    # the scale of a: Σ_k a_k ≈ I, the pixel's value (E[F − a·h] = 0 at the least-squares a, as w·h = 1)
    value = np.abs(brute.sum(axis=1, keepdims=True))
    lit = ~exact & (value > 0)
    relative = np.where(lit, bound * se_difference / np.where(lit, value, 1.0), 0.0)
    resolvable = np.median(relative.max(axis=1)[lit[:, 0]])   # per pixel and channel, its least resolved a_k
    off = np.median((np.abs(difference) / np.where(lit, value, 1.0))[lit])
    print(f"S={S}: max |t| {np.abs(t).max():.2f} (bound {bound:.2f}) at pixel/strategy/channel {worst}, "
          f"median |t| {np.median(np.abs(t)):.2f}, resolves {resolvable:.3f} of the pixel's value at the median "
          f"pixel and channel, {exact.sum()} exact, median |difference| / value {off:.3f}")
    assert np.abs(t).max() < bound, \
        f"pixel/strategy/channel {worst}: learned {learned[worst]:.4g} vs lstsq {brute[worst]:.4g} (t = {t[worst]:.2f})"
    assert resolvable < 0.15, f"resolves {resolvable:.3f} of the pixel's value at the median coefficient"
    assert result.stats["control_variate_fallback_pixels"] == 0
