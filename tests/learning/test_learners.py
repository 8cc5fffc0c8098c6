"""The learners (learners.py), their sums (learning_sums.sample_terms' grid group) and the pooling
filter (pooling.py): real renders against Mitsuba's own ``path`` run by ``mi.render``, and
synthetic sums whose answer is known.

Statistics. Seeds are fixed; image means are compared within Z = 4 combined standard errors:
each learned render's own (``stats["standard_error"]``) and that of 64 ``mi.render(path)``
replicates run by Mitsuba (conftest's ``mitsuba_path``; false-alarm rate about 1e-4 per comparison),
and every test that looks for the absence of a bias asserts the bias it resolves. Each test's
docstring names the deliberate bug it was seen to catch.
"""

import os
import subprocess
import sys

import mitsuba as mi
import numpy as np
import pytest

from conftest import CORNELL, load_cornell
from localbalance.method import integrator as integ
from localbalance.learning import learners, newton
from localbalance import defaults
from localbalance.learning import sums as learning_sums
from localbalance import vocabulary
from localbalance.learning import pooling
from localbalance.method import run as render
from reference import z_score

Z = 4.0

# Learning budget of the unbiasedness renders: enough iterations for every learner to move
# the weights (asserted), few samples, so that the 12 renders fit the time budget.
SPP, LEARN_SPP, ITERATIONS = 1024, 32, 3
# The bias that the unbiasedness renders resolve at Z combined standard errors, relative to
# the image mean (asserted; measured 6.1–6.4 % on the Cornell box, 1.5–1.9 % on the envmap).
RESOLVED = 0.08


def assert_unbiased(result, reference, initial):
    stats = result.stats
    for s in (stats, reference):
        assert np.isfinite(s["standard_error"]) and s["standard_error"] > 0, "z needs each render's own SE"
    assert stats["invalid_samples"] == 0
    se = np.hypot(stats["standard_error"], reference["standard_error"])
    assert Z * se < RESOLVED * reference["mean_luminance"], f"resolves only {Z * se / reference['mean_luminance']:.1%}"
    # every iteration's weights in the region {w ≥ 0.1, Σ w = 1}: what the estimator's unbiasedness needs
    history = result.history.reshape(ITERATIONS + 1, -1, len(initial))
    assert np.all(history >= defaults.W_MIN - 1e-6)
    np.testing.assert_allclose(history.sum(axis=2), 1.0, atol=1e-5)
    moved = np.abs(history[-1] - np.asarray(initial)).max(axis=1)
    assert moved.mean() > 0.03, "the learner moved the weights (or the test compares fixed weights)"
    z = z_score(stats, reference)
    assert abs(z) < Z, f"mean {stats['mean_luminance']:.5f} vs path {reference['mean_luminance']:.5f} (z = {z:.2f})"


# ------------------------------------------------------------ 1. unbiased, every learner

# One real render per learner and objective, the strategy counts, learning modes and scenes
# spread over them so that each of those is met by several learners: what unbiasedness
# needs of a learner (weights in the region at every iteration) is checked on any sums
# below, so the renders check the rest (the weights reach the estimator as learned).
RENDERED = {name: combo for name, combo in zip(learners.LEARNERS, [
    (2, "direct", "cornell"), (3, "global", "envmap"), (2, "global", "envmap"),
    (3, "direct", "cornell"), (2, "global", "cornell"), (3, "global", "cornell"), (2, "direct", "envmap")])}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(learners.LEARNERS))
def test_every_learner_matches_path(scenes, mitsuba_path, name):
    """Every learner (its strategy count, learning mode and scene of RENDERED): the learned
    render (learning samples in the image, max_depth 6) has path's image mean within 4
    combined standard errors, no invalid sample, and weights in the region at every iteration.

    Caught: the grid's light weight left at the previous iteration's, (1 − α_old, α_new): weight
    sums from 0.2 to 1.8, out of the region, and a biased image (the envmap's mean at z = −6.9
    with global learning)."""
    strategies, mode, scene_name = RENDERED[name]
    config = render.Configuration(strategies=strategies, learning=mode, iterations=ITERATIONS,
                                  learn_spp=LEARN_SPP, spp=SPP, max_depth=6, seed=11, learner=name)
    result = render.run(scenes[scene_name], config, progress=False)
    assert result.stats["learner"] == name and result.stats["objective"] == "variance"
    assert_unbiased(result, mitsuba_path[scene_name, 6], config.initial_weights)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(learners.LEARNERS))
def test_every_learner_matches_path_with_the_efficiency_objective(scenes, mitsuba_path, name):
    """objective="efficiency" (J = V·c), global learning, the other strategy count than
    RENDERED's on the other scene: as above.

    Caught: the Newton step not clamped to [0.1, 0.9] (newton_two): with the efficiency
    objective the weights reach −11 … 12 and the Cornell box's mean z = −4.5 (newton and
    newton-pooled). Weights in the region give an unbiased image whatever the objective, so
    a wrong cost is test_efficiency_moves_the_weights_towards_the_cheaper_strategy's to catch."""
    strategies, _, scene_name = RENDERED[name]
    strategies, scene_name = 5 - strategies, {"cornell": "envmap", "envmap": "cornell"}[scene_name]
    config = render.Configuration(strategies=strategies, learning="global", iterations=ITERATIONS,
                                  learn_spp=LEARN_SPP, spp=SPP, max_depth=6, seed=12, learner=name,
                                  objective="efficiency")
    result = render.run(scenes[scene_name], config, progress=False)
    assert result.stats["objective"] == "efficiency"
    assert_unbiased(result, mitsuba_path[scene_name, 6], config.initial_weights)


@pytest.fixture(scope="module")
def real_sums():
    """One learning pass's sums per strategy count (8×8 Cornell box, 8 spp, every sum group):
    the shapes and structure of what a learner is fed."""
    scene = load_cornell(8)
    out = {}
    for S in (2, 3):
        integrator = render.make_integrator(render.Configuration(strategies=S))
        weights = np.tile(np.asarray(vocabulary.reference_weights(S), np.float32), (64, 1))
        out[S] = integrator.sample_pass(scene, scene.sensors()[0], weights, 3, 8, "global",
                                        sums=frozenset(learning_sums.SUM_GROUPS))
    return out


def perturbed(sums: dict, rng: np.random.Generator) -> dict:
    """The sums with every pixel's values scaled by random factors over 8 decades, the
    first derivatives' signs flipped at random and a tenth of the pixels emptied: sums no
    render need give, and which the weights must survive all the same."""
    out = {}
    empty = rng.random(len(sums["F2"])) < 0.1   # pixels along the first axis
    for key, value in sums.items():
        v = np.array(value, dtype=np.float64)
        factor = 10.0 ** rng.uniform(-4, 4, size=v.shape)
        if key in ("F2r", "F2d1", "F2d2", "F2d1d2"):
            factor *= rng.choice([-1.0, 1.0], size=v.shape)
        v = v * factor if key not in ("normal", "material", "depth", "lit", "picks") else v
        v[empty] = 0.0
        out[key] = v
    return out


@pytest.mark.parametrize("objective", list(vocabulary.OBJECTIVES))
@pytest.mark.parametrize("strategies", [2, 3])
@pytest.mark.parametrize("name", list(learners.LEARNERS))
def test_every_learner_keeps_the_weights_in_the_region_whatever_its_sums(real_sums, name, strategies, objective):
    """Five iterations of each learner on perturbed real sums (``perturbed``): every weight
    at least 0.1 and each pixel's weights summing to 1 after every step, no NaN; what the
    estimator's unbiasedness needs of the weights whatever the samples say.

    Caught: the grid's light weight left at the previous iteration's, (1 − α_old, α_new)
    (sums of the weights from 0.2 to 1.8)."""
    rng = np.random.default_rng(hash((name, strategies, objective)) % 2**32)
    learner = learners.Learner(name, strategies, (8, 8), objective)
    weights = np.tile(np.asarray(vocabulary.reference_weights(strategies), np.float32), (64, 1))
    for _ in range(5):
        weights = learner.step(weights, perturbed(real_sums[strategies], rng), 8)
        assert np.isfinite(weights).all()
        assert weights.min() >= defaults.W_MIN - 1e-6
        np.testing.assert_allclose(weights.sum(axis=1), 1.0, atol=1e-5)


# ------------------------------------------------------------ 2. the grid on known functions

def grid_sums(J_of_candidates, M=16):
    """Sums of M samples whose mean second moment at every candidate is J (P, G)."""
    return {"grid": M * np.asarray(J_of_candidates, np.float64)}, M


def test_grid_finds_the_minimum_between_grid_points_two_strategies():
    """Two strategies: (a) J = k (α − α*)² + c, a parabola, which the refinement recovers exactly;
    (b) J(α) = a/p_α(ω₁) + b/p_α(ω₂), exactly Σ f²/p_α of two samples with (p_L, p_B) = (2, ½)
    and (½, 2), whose minimum α* = (2√b − ½√a) / (1.5 (√a + √b)) the refinement finds within
    twice the leading-order error of a three-point parabola's vertex, h² |J'''| / (6 J'')
    (Taylor; max and min over [α* − h, α* + h]), which is below the distance from α* to the
    nearest grid point (asserted: the grid alone would fail); a minimum below the region gives
    α = 0.1; a flat J keeps the weights.

    Caught: the parabola's vertex on the wrong side (a − c → c − a in _grid_step)."""
    weights, _ = learning_sums.candidates(2)
    α_g = weights[:, 1]
    h = learning_sums.GRID_STEP[2]
    assert len(α_g) == 17 and np.isclose(α_g[0], 0.1) and np.isclose(α_g[-1], 0.9)

    # (a) parabolas
    α_star = np.array([0.137, 0.3, 0.4625, 0.58, 0.71, 0.8712])
    k = np.array([1.0, 30.0, 0.2, 5.0, 2.0, 7.0])
    J = k[:, None] * (α_g[None, :] - α_star[:, None]) ** 2 + 0.5
    # (b) two samples; a below-region minimum; a flat J
    a = np.array([1.0, 3.0, 0.5, 2.0])
    target = np.array([0.275, 0.425, 0.5372, 0.675])     # b for each: √b/√a = (½ + 1.5t)/(2 − 1.5t)
    b = a * ((0.5 + 1.5 * target) / (2 - 1.5 * target)) ** 2
    s_a, s_b = np.sqrt(a), np.sqrt(b)
    α_two = (2 * s_b - 0.5 * s_a) / (1.5 * (s_a + s_b))

    def two(α, d=0):   # d-th derivative of a/(2 − 1.5α) + b/(0.5 + 1.5α)
        fact = [1, 1, 2, 6][d]
        return (fact * 1.5 ** d * a[:, None] / (2 - 1.5 * α) ** (d + 1)
                + (-1) ** d * fact * 1.5 ** d * b[:, None] / (0.5 + 1.5 * α) ** (d + 1))

    J_two = two(α_g[None, :])
    below = 0.3 * (α_g - 0.02) ** 2 + 1.0            # minimum at α = 0.02, outside [0.1, 0.9]
    flat = np.full_like(α_g, 2.0)
    sums, M = grid_sums(np.concatenate([J, J_two, below[None], flat[None]]))
    P = len(sums["grid"])
    w0 = np.tile([0.5, 0.5], (P, 1))
    w0[-1] = (0.7, 0.3)
    out = learners.Learner("grid", 2, (P, 1)).step(w0, sums, M)

    assert out.dtype == np.float32 and out.shape == (P, 2)
    np.testing.assert_allclose(out.sum(axis=1), 1.0, atol=1e-6)
    np.testing.assert_allclose(out[:6, 1], α_star, atol=2e-6)

    np.testing.assert_allclose(α_two, target)
    window = α_two[:, None] + np.linspace(-h, h, 201)[None, :]
    bound = h ** 2 * np.abs(two(window, 3)).max(axis=1) / (3 * two(window, 2).min(axis=1))
    to_grid = np.abs(α_g[None, :] - α_two[:, None]).min(axis=1)
    assert np.all(bound < to_grid), f"the bound {bound} must tell the refinement from the grid ({to_grid})"
    error = np.abs(out[6:10, 1] - α_two)
    assert np.all(error <= bound), f"|α − α*| = {error}, bound {bound}"

    assert out[10, 1] == pytest.approx(defaults.W_MIN, abs=1e-7)
    np.testing.assert_array_equal(out[11], np.float32([0.7, 0.3]))


def test_grid_finds_the_minimum_of_a_bowl_three_strategies():
    """Three strategies: J = A_L (w_L − x_L)² + A_B (w_B − x_B)² + c, axis-aligned bowls with the
    minimum inside the region between grid points, which the per-axis parabolas recover
    exactly; a minimum beyond the w_L = 0.1 edge lands on the edge at its w_B.

    Caught: the parabola's vertex on the wrong side (a − c → c − a in _grid_step)."""
    weights, coordinates = learning_sums.candidates(3)
    assert weights.shape == (36, 3) and coordinates.shape == (36, 2)
    np.testing.assert_allclose(weights.sum(axis=1), 1.0)
    x_star = np.array([[0.33, 0.27], [0.17, 0.62], [0.52, 0.21], [0.25, 0.25], [0.05, 0.44]])
    A = np.array([[1.0, 3.0], [10.0, 0.5], [2.0, 2.0], [0.3, 8.0], [1.0, 1.0]])
    J = np.einsum("pi,pgi->pg", A, (weights[None, :, :2] - x_star[:, None, :]) ** 2) + 0.25
    sums, M = grid_sums(J)
    P = len(J)
    out = learners.Learner("grid", 3, (P, 1)).step(np.full((P, 3), 1 / 3), sums, M)
    expected = np.array([[0.33, 0.27], [0.17, 0.62], [0.52, 0.21], [0.25, 0.25], [0.1, 0.44]])
    np.testing.assert_allclose(out[:, :2], expected, atol=2e-6)
    np.testing.assert_allclose(out.sum(axis=1), 1.0, atol=1e-6)
    assert np.all(out >= defaults.W_MIN - 1e-6)


# ------------------------------------------------------------ 3. reuse: unbiased, accumulated

REUSE_SIZE, REUSE_R, REUSE_M = 8, 16, 32


def grid_pass(scene, strategies, w, seed, mode="direct", M=REUSE_M):
    """A learning pass with the grid sums at the weights w (one for all pixels, or (P, S))."""
    props = mi.Properties()
    props["max_depth"] = 2 if mode == "direct" else 6
    props["strategies"] = strategies
    P = REUSE_SIZE * REUSE_SIZE
    W = np.tile(np.asarray(w, np.float32), (P, 1)) if np.ndim(w) == 1 else np.asarray(w, np.float32)
    return integ.LocalBalanceIntegrator(props).sample_pass(scene, scene.sensors()[0], W, seed, M, mode,
                                                           sums=frozenset({"grid"}))


def test_the_material_guide_does_not_depend_on_the_scene_load():
    """The guides' sums of one pass are the same bits for two loads of one scene: the
    material guide numbers the BSDFs by their ids, not by their registry ids, which the
    second load's objects get anew (and Mitsuba's parallel loading orders differently in
    every process). Caught: the registry id as the guide (the pooled learners' weights
    then differed from run to run)."""
    props = mi.Properties()
    props["max_depth"] = 6
    W = np.full((8 * 8, 2), 0.5, np.float32)
    first, second = (integ.LocalBalanceIntegrator(props).sample_pass(
        scene, scene.sensors()[0], W, 7, 8, "global", sums=frozenset({"guides"})) for scene in
        (load_cornell(8), load_cornell(8)))
    assert np.unique(first["material"]).size > 2   # several BSDFs seen
    for key in ("material", "normal", "depth", "lit"):
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)


@pytest.mark.parametrize("strategies,w1,w2", [(2, (0.8, 0.2), (0.3, 0.7)),
                                              (3, (0.6, 0.2, 0.2), (0.2, 0.5, 0.3))])
@pytest.mark.slow
def test_grid_sums_estimate_the_same_moment_whatever_the_weights_drawn_at(strategies, w1, w2):
    """An 8² Cornell box, direct lighting: the grid sums Σ F² p_w/p_g of passes drawn at w1 and
    at w2 estimate the same ∫ f²/p_g at every candidate g (image totals within 4 standard errors,
    measured from the spread over 16 seeds per side); at g = w the sum is Σ F². Power
    (asserted): a bias of 20 % at any candidate, whose moments differ by more than 4×.

    Caught: the reweighting ratio flipped (p_g/p_w in learning_sums.sample_terms), z ≫ 4."""
    scene = load_cornell(REUSE_SIZE)
    G = len(learning_sums.candidates(strategies)[0])
    totals = {}
    for w in (w1, w2):
        runs = [grid_pass(scene, strategies, w, seed) for seed in range(REUSE_R)]
        for s in runs:
            assert s["grid"].shape == (REUSE_SIZE ** 2, G) and s["invalid"].sum() == 0
        own = np.flatnonzero(np.all(np.isclose(learning_sums.candidates(strategies)[0], w), axis=1))
        assert len(own) == 1, "w is a candidate"
        for s in runs:
            np.testing.assert_allclose(s["grid"][:, own[0]], s["F2"], rtol=1e-5)
        totals[w] = np.array([s["grid"].sum(axis=0) / REUSE_M for s in runs])     # (R, G)
    a, b = totals[w1], totals[w2]
    se = np.sqrt(a.var(axis=0, ddof=1) / REUSE_R + b.var(axis=0, ddof=1) / REUSE_R)
    z = (a.mean(axis=0) - b.mean(axis=0)) / se
    assert np.all(np.abs(z) < Z), f"candidates {np.flatnonzero(np.abs(z) >= Z)}: z = {z[np.abs(z) >= Z]}"
    # power: a bias of 20 % at any candidate is resolved, and the moments differ across g far more
    moment = 0.5 * (a.mean(axis=0) + b.mean(axis=0))
    assert np.all(Z * se < 0.2 * moment) and moment.max() > 4 * moment.min()


def test_grid_reuse_accumulates_every_iteration():
    """grid-reuse after two steps (global learning; the second pass drawn at the first step's
    weights) equals a grid learner fed the two passes' summed sums (2M samples), and differs
    from a grid learner fed the second pass alone.

    Caught: the reuse dropped (learners._REUSED empty: the second step reads its own pass only)."""
    scene = load_cornell(REUSE_SIZE)
    P = REUSE_SIZE * REUSE_SIZE
    size = (REUSE_SIZE, REUSE_SIZE)
    for strategies in (2, 3):
        w0 = np.tile(np.float32(vocabulary.reference_weights(strategies)), (P, 1))
        reuse = learners.Learner("grid-reuse", strategies, size)
        assert reuse.groups == frozenset({"grid"})
        s1 = grid_pass(scene, strategies, w0, 3, "global")
        w1 = reuse.step(w0, s1, REUSE_M)
        s2 = grid_pass(scene, strategies, w1, 4, "global")
        w2 = reuse.step(w1, s2, REUSE_M)
        summed = {k: s1[k] + s2[k] for k in s1}
        pooled_by_hand = learners.Learner("grid", strategies, size).step(w1, summed, 2 * REUSE_M)
        np.testing.assert_allclose(w2, pooled_by_hand, atol=1e-6)
        alone = learners.Learner("grid", strategies, size).step(w1, s2, REUSE_M)
        assert np.abs(alone - w2).max() > 0.02, "reuse changes the step"


# ------------------------------------------------------------ 4. pooling: guide edges

POOL_W, POOL_H, EDGE = 9, 7, 4     # not square; the edge between columns 3 and 4


def guide_sums(M=32, **right):
    """Per-pixel sums of M learning samples, uniform guides except those of ``right`` on the
    right of the edge (columns ≥ EDGE): a normal, a BSDF id, a depth, a lit fraction."""
    P = POOL_W * POOL_H
    x = np.arange(P) % POOL_W
    side = x >= EDGE
    value = {"normal": np.array([0.0, 1.0, 0.0]), "material": 3.0, "depth": 2.0, "lit": 1.0}
    per_pixel = {k: np.where(side[:, None] if np.ndim(v) else side, right.get(k, v), v)
                 for k, v in value.items()}
    light = M / 2                      # samples that picked the light
    sums = {"count": np.full(P, float(M)), "picks": np.tile([light, M - light], (P, 1)),
            "normal": M * np.broadcast_to(per_pixel["normal"], (P, 3)),
            "material": M * per_pixel["material"], "depth": M * per_pixel["depth"],
            "lit": light * per_pixel["lit"]}
    return sums, side


def box_sum(field):
    """The plain sum over each pixel's (2R + 1)² window, clipped at the image border."""
    R = pooling.RADIUS
    f = field.reshape(POOL_H, POOL_W, -1)
    out = np.zeros_like(f)
    for y in range(POOL_H):
        for x in range(POOL_W):
            out[y, x] = f[max(y - R, 0):y + R + 1, max(x - R, 0):x + R + 1].sum(axis=(0, 1))
    return out.reshape(field.shape)


@pytest.mark.parametrize("guide,right", [("lit", 0.0), ("material", 7.0), ("normal", np.array([1.0, 0.0, 0.0])),
                                         ("depth", 1.0)])
def test_pooling_never_mixes_across_a_guide_edge(guide, right):
    """A step in one guide (a shadow boundary: lit 1 | 0; two BSDF ids; a floor and a wall; depth
    2 | 1): the pooled value of each pixel is its own side's pixels' (weight across < 1e-3 of the
    total), and within a side the plain box sum over the side's part of the window.

    Caught: the lit guide left out of the filter (SCALE without "lit"): weights across ≈ 1."""
    size = (POOL_W, POOL_H)
    sums, side = guide_sums(**{guide: right})
    weights = pooling.kernel(pooling.guides(sums), size)
    left_f, right_f = (~side).astype(float), side.astype(float)
    field = np.where(side, 2.0, 1.0)
    pooled = pooling.pool({"left": left_f, "right": right_f, "field": field}, weights, size)
    total = pooled["left"] + pooled["right"]
    across = np.where(side, pooled["left"], pooled["right"])
    assert np.all(across < 1e-3 * total), f"max weight across {np.max(across / total):.2g} of the total"
    np.testing.assert_allclose(np.where(side, pooled["right"], pooled["left"]),
                               np.where(side, box_sum(right_f), box_sum(left_f)), rtol=1e-5)
    mean = pooled["field"] / total
    np.testing.assert_allclose(mean, np.where(side, 2.0, 1.0), rtol=1e-3)


def test_pooling_with_uniform_guides_is_the_box_sum():
    """Uniform guides: every sum, per-pixel (P,) or (P, C), pooled into the plain sum over the
    (2R + 1)² window clipped at the border (a 9 × 7 image, so that rows and columns differ).

    Caught: the pooled planes read one column off (_pixels from R − 1)."""
    size = (POOL_W, POOL_H)
    sums, _ = guide_sums()
    weights = pooling.kernel(pooling.guides(sums), size)
    rng = np.random.default_rng(5)
    P = POOL_W * POOL_H
    fields = {"a": rng.uniform(0, 1, P), "b": rng.uniform(0, 10, (P, 3)), "c": rng.uniform(0, 1, (P, 2))}
    pooled = pooling.pool(fields, weights, size)
    for k, v in fields.items():
        assert pooled[k].shape == v.shape and pooled[k].dtype == np.float64
        np.testing.assert_allclose(pooled[k], box_sum(v), rtol=1e-5)


# ------------------------------------------------------------ 5. efficiency: the cheaper strategy

def synthetic_two(α0, V, dV, d2V, μ, cost, M=32):
    """Two-strategy sums of M samples at α0 for V(α) (its value, V', V'' at α0 and on the
    grid) and a mean μ; ``cost`` (c_L, c_B) as picks and rays (half the samples each)."""
    P = len(cost)
    picks = np.full((P, 2), M / 2)
    return {"F2r": -M * dV, "F2rr": M * d2V / 2, "F2": M * (V(α0) + μ ** 2), "Y": M * μ,
            "grid": M * (V(learning_sums.candidates(2)[0][:, 1])[None, :] + μ[:, None] ** 2),
            "picks": picks, "rays": picks * np.asarray(cost, float)}, M


@pytest.mark.parametrize("name", ["grid", "newton"])
def test_efficiency_moves_the_weights_towards_the_cheaper_strategy(name):
    """V(α) = 1 + ½ (α − 0.55)², flat-ish, μ = 1, two strategies; costs (c_L, c_B) = (2, 6): with
    "efficiency" α lies below "variance"'s (0.55), on the edge 0.1 where c̄·V + V̄·c is least; with
    (6, 2) above, on 0.9; with equal costs on it.
    Three strategies: a flat-ish bowl in (w_L, w_B) and the BRDF the expensive strategy: w_B lower.

    Caught: the cost per strategy reversed (learning_sums.cost_per_strategy's columns swapped)."""
    V = lambda α: 1 + 0.5 * (α - 0.55) ** 2     # noqa: E731
    α0 = 0.5
    costs = [(2.0, 6.0), (6.0, 2.0), (4.0, 4.0)]
    μ = np.ones(3)
    sums, M = synthetic_two(α0, V, np.full(3, α0 - 0.55), np.full(3, 1.0), μ, costs)
    w0 = np.tile([1 - α0, α0], (3, 1))
    α = {objective: learners.Learner(name, 2, (3, 1), objective).step(w0, sums, M)[:, 1]
         for objective in learners.OBJECTIVES}
    np.testing.assert_allclose(α["variance"], 0.55, atol=2e-6)
    # c̄·V + V̄·c is monotonic in α over the region for these costs: the optimum is the region's edge
    assert α["efficiency"][0] < α["variance"][0] - 0.1, α
    assert α["efficiency"][1] > α["variance"][1] + 0.1, α
    np.testing.assert_allclose(α["efficiency"][:2], [defaults.W_MIN, 1 - defaults.W_MIN], atol=1e-6)
    np.testing.assert_allclose(α["efficiency"][2], α["variance"][2], atol=2e-6)

    # three strategies: V = 1 + (k/2)|x − x*|², x = (w_L, w_B), costs (c_L, c_B, c_U) = (2, 6, 2)
    x_star, k = np.array([0.3, 0.4]), 1.0
    cand = learning_sums.candidates(3)[0]
    x0 = np.full(2, 1 / 3)
    V3 = lambda x: 1 + 0.5 * k * np.sum((x - x_star) ** 2, axis=-1)    # noqa: E731
    picks = np.full((1, 3), M / 3)
    grad, H = k * (x0 - x_star), k * np.eye(2)
    sums3 = {"F2d1": M * grad[:1], "F2d2": M * grad[1:], "F2d1d1": M * H[0, :1] / 2, "F2d1d2": M * H[0, 1:] / 2,
             "F2d2d2": M * H[1, 1:] / 2, "F2": M * (V3(x0)[None] + 1.0), "Y": np.full(1, float(M)),
             "grid": M * (V3(cand[:, :2])[None, :] + 1.0), "picks": picks, "rays": picks * [2.0, 6.0, 2.0]}
    w3 = np.full((1, 3), 1 / 3)
    out = {objective: learners.Learner(name, 3, (1, 1), objective).step(w3, sums3, M)[0]
           for objective in learners.OBJECTIVES}
    np.testing.assert_allclose(out["variance"][:2], x_star, atol=2e-6)
    assert out["efficiency"][1] < out["variance"][1] - 0.05, out


# ------------------------------------------------------------ 6. adam

def test_adam_moves_downhill_by_about_the_rate():
    """Two strategies at α = 0.5: where V'(0.5) > 0 one Adam step lowers α, to exactly
    logistic(−2·ADAM_RATE) (Adam's first step moves each θ by the rate, θ_L up and θ_B down:
    Δα ≈ −ADAM_RATE/2), whatever the pixel's brightness; where V' < 0 it raises α as much; a
    second step goes on downhill. Three strategies: the first step lowers J to first order.

    Caught: the gradient's sign flipped in _adam_step (dJ = +F2r/n): α rises."""
    M = 32
    dV = np.array([0.2, 0.2, -0.2, 0.0])             # V'(0.5), per pixel
    brightness = np.array([1.0, 1e4, 1.0, 1.0])     # F² / M: the step is dimensionless
    sums = {"F2r": -M * dV * brightness, "F2rr": M * brightness, "F2": M * brightness, "Y": np.zeros(4)}
    w0 = np.tile([0.5, 0.5], (4, 1))
    adam = learners.Learner("adam", 2, (4, 1))
    assert adam.groups == frozenset()
    w1 = adam.step(w0, sums, M)
    down = 1 / (1 + np.exp(2 * learners.ADAM_RATE))
    np.testing.assert_allclose(w1[:, 1], [down, down, 1 - down, 0.5], atol=1e-6)
    assert 0.5 - down == pytest.approx(learners.ADAM_RATE / 2, rel=0.02)
    w2 = adam.step(w1, sums, M)
    assert w2[0, 1] < w1[0, 1] - 0.03 and w2[2, 1] > w1[2, 1] + 0.03
    np.testing.assert_allclose(w2.sum(axis=1), 1.0, atol=1e-6)

    # three strategies at 1/3 each: ∇V in (w_L, w_B)
    grad = np.array([[0.3, -0.2], [-0.1, -0.4], [0.05, 0.5]])
    sums3 = {"F2d1": M * grad[:, 0], "F2d2": M * grad[:, 1], "F2d1d1": np.full(3, M / 2.0),
             "F2d1d2": np.zeros(3), "F2d2d2": np.full(3, M / 2.0), "F2": np.full(3, float(M)), "Y": np.zeros(3)}
    w0 = np.full((3, 3), 1 / 3)
    w1 = learners.Learner("adam", 3, (3, 1)).step(w0, sums3, M)
    step = w1[:, :2] - w0[:, :2]
    assert np.all(np.einsum("pi,pi->p", grad, step) < -0.01), step
    assert np.all(np.abs(step).max(axis=1) > learners.ADAM_RATE / 4)
    np.testing.assert_allclose(w1.sum(axis=1), 1.0, atol=1e-6)


# ------------------------------------------------------------ 7. validation

@pytest.mark.parametrize("field", ["learner", "objective"])
def test_unknown_learner_or_objective_is_refused(field, tmp_path):
    """Configuration.validate names the field; the console script ends with status 2, one line
    on stderr naming the option, and writes nothing.

    Caught: validate without its learner/objective check (render.run would fail later, with
    the Learner's bare ValueError); the CLI creating --out before it parses the options."""
    with pytest.raises(render.ConfigError) as e:
        render.Configuration(**{field: "nope"}).validate()
    assert e.value.parameter == field and "nope" in str(e.value)
    for name in learners.LEARNERS:
        for objective in learners.OBJECTIVES:
            render.Configuration(learner=name, objective=objective).validate()

    script = os.path.join(os.path.dirname(sys.executable), "localbalance")
    out = tmp_path / "out"
    proc = subprocess.run([script, "render", CORNELL, "--out", str(out), f"--{field}", "nope"],
                          capture_output=True, text=True, timeout=120)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert f"--{field}" in lines[0] and "nope" in lines[0] and "Traceback" not in proc.stderr
    assert not out.exists() and os.listdir(tmp_path) == []


def test_an_unknown_estimate_is_refused_not_run_as_another():
    """A learner's estimate must be one of ESTIMATES, each with its own step: an unknown one
    is a ValueError naming the allowed ones when the learner is declared, and every learner
    takes the step of its own estimate (the Newton step of newton.newton_step for newton).

    Caught: the old dispatch, which ran Adam for any estimate it did not know (a learner
    declared with the misspelt estimate "Newton" learned by Adam, and nothing failed)."""
    with pytest.raises(ValueError, match="newton, grid, adam.*'Newton'"):
        learners.Spec("Newton")
    assert {spec.estimate for spec in learners.LEARNERS.values()} == set(learners.ESTIMATES)
    M = 64
    weights = np.full((3, 2), 0.5)
    sums = {"F2r": np.array([8.0, -8.0, 0.0]), "F2rr": np.full(3, 16.0), "F2": np.full(3, float(M)),
            "Y": np.zeros(3)}
    np.testing.assert_allclose(learners.Learner("newton", 2, (3, 1)).step(weights, sums, M),
                               newton.newton_step(weights, sums, M), rtol=1e-6)
