"""Every configuration's image mean matches Mitsuba's own ``path`` integrator run by Mitsuba
itself (``mi.render``, box filter; docs/method.md §1).

Tolerance: 4 combined standard errors (false-alarm rate about 6e-5 per comparison), ours
from the render's own variances, path's from the spread of its replicates
(tests/reference.py).
"""

import os

import mitsuba as mi
import numpy as np
import pytest
import yaml

from conftest import UNBIASED_SIZE as SIZE
from localbalance.files.scenes import load_scene
from localbalance.measure import metrics
from localbalance.method import integrator as integ
from localbalance.method import run as render
from reference import Z as Z_MAX
from reference import compare, of_render, path_replicates, z_score


def weights_for(strategies, α):
    """Two strategies: (1 − α, α); three: BRDF weight α, the rest split between light and uniform
    (α = 0.9 would leave 0.05 each, outside the region, so three strategies use 0.8)."""
    α = min(α, 0.8) if strategies == 3 else α
    return (1 - α, α) if strategies == 2 else ((1 - α) / 2, α, (1 - α) / 2)


@pytest.mark.slow
@pytest.mark.parametrize("scene_name", ["cornell", "envmap"])
@pytest.mark.parametrize("depth", [2, 6])
@pytest.mark.parametrize("strategies", [2, 3])
def test_fixed_weights_match_path(scenes, mitsuba_path, scene_name, depth, strategies):
    """Fixed weights, both strategy counts, direct and global illumination, α = 0.1 … 0.9.

    Caught: p_U = 1.1/(2π) in integrator._sample_paths, on the Cornell box at max_depth 6
    (z = −4.05; the environment-lit scene passed it: test_against_path.py's per-pixel test under
    a constant sky is the one that resolves it everywhere)."""
    for α in (0.1, 0.5, 0.9):
        config = render.Configuration(strategies=strategies, weights0=weights_for(strategies, α),
                                      spp=2048, max_depth=depth, seed=7)
        stats = render.run(scenes[scene_name], config, progress=False).stats
        z = z_score(stats, mitsuba_path[scene_name, depth])
        assert abs(z) < Z_MAX, f"α={α}: mean {stats['mean_luminance']:.5f} vs path " \
                               f"{mitsuba_path[scene_name, depth]['mean_luminance']:.5f} (z={z:.2f})"
        assert stats["invalid_samples"] == 0


@pytest.mark.slow
@pytest.mark.parametrize("scene_name", ["cornell", "envmap"])
def test_bsdf_sampling_only_at_deeper_vertices_matches_path(scenes, mitsuba_path, scene_name):
    """``next_event`` off (the indirect Cornell box's experiment): deeper vertices by BSDF
    sampling alone, still unbiased."""
    config = render.Configuration(weights0=(0.3, 0.7), spp=4096, max_depth=6, seed=13)
    integrator = render.make_integrator(config, next_event=False)
    stats = render.run(scenes[scene_name], config, progress=False, integrator=integrator).stats
    assert abs(z_score(stats, mitsuba_path[scene_name, 6])) < Z_MAX
    with_nee = render.run(scenes[scene_name], config, progress=False).stats
    assert stats["variance"] != with_nee["variance"], "the flag changes the estimator"


@pytest.mark.slow
@pytest.mark.parametrize("scene_name", ["cornell", "envmap"])
@pytest.mark.parametrize("mode", ["direct", "global"])
def test_learned_weights_match_path(scenes, mitsuba_path, scene_name, mode):
    config = render.Configuration(learning=mode, iterations=3, learn_spp=64, spp=2048, max_depth=6, seed=11)
    stats = render.run(scenes[scene_name], config, progress=False).stats
    assert abs(z_score(stats, mitsuba_path[scene_name, 6])) < Z_MAX


def test_back_facing_light_samples_fail(scenes):
    """The consistency rule (docs/method.md §1): Mitsuba's sampler reports ds.pdf > 0 at back-facing
    points of the one-sided light (seen from the ceiling) where pdf_emitter_direction is 0;
    such samples count as failed and p_L is 0 for their directions, whoever sampled them."""
    scene = scenes["cornell"]
    n = 4096
    sampler = mi.load_dict({"type": "independent"})
    sampler.seed(5, n)
    # points on the ceiling (y = 1), above the light (y = 0.99, facing down)
    origin = mi.Point3f(sampler.next_1d() * 1.6 - 0.8, 0.5, sampler.next_1d() * 1.6 - 0.8)
    si = scene.ray_intersect(mi.Ray3f(origin, mi.Vector3f(0, 1, 0)))
    ds, _ = scene.sample_emitter_direction(si, sampler.next_2d(), False)
    si_z = scene.ray_intersect(si.spawn_ray(ds.d))
    p_L, produced, _ = integ.LocalBalanceIntegrator()._light_density(scene, si, ds.d, ds, mi.Bool(True), True, si_z,
                                                                     mi.Bool(True))
    ceiling = si.is_valid().numpy() & (si.p.y.numpy() > 0.995)
    back = ceiling & (ds.pdf.numpy() > 0) & (scene.pdf_emitter_direction(si, ds).numpy() == 0)
    assert back.sum() > n // 2, "the ceiling should see the light's back"
    assert not produced.numpy()[back].any()
    assert np.all(p_L.numpy()[back] == 0)


class MixedDensities(integ.LocalBalanceIntegrator):
    """Two functions for one density, the pitfall of docs/method.md §1: p_L found by intersecting
    the full scene (0 where an occluder hides the emitter), while a light sample counts as
    produced wherever the sampler's own point has a density."""

    def emitter_scene(self, scene):
        return scene

    def _light_density(self, scene, si, ω, ds_L, pick_L, active, si_z, traced_z):
        p_L, _, traced = super()._light_density(scene, si, ω, ds_L, pick_L, active, si_z, traced_z)
        return p_L, pick_L & (scene.pdf_emitter_direction(si, ds_L, active) > 0), traced


class VisibleLightDensity(MixedDensities):
    """The same full-scene p_L with its own success rule: consistent again, so unbiased."""

    _light_density = integ.LocalBalanceIntegrator._light_density


@pytest.mark.slow
def test_one_function_per_density(scenes, mitsuba_path):
    """Blocked directions have f ≠ 0 under global illumination: mixing two functions for p_L is
    biased far beyond the standard error; either function alone, used everywhere, is not."""
    config = render.Configuration(weights0=(0.85, 0.15), spp=4096, max_depth=6, seed=3)
    for integrator, biased in ((integ.LocalBalanceIntegrator, False), (VisibleLightDensity, False),
                               (MixedDensities, True)):
        z = z_score(render.run(scenes["cornell"], config, progress=False,
                               integrator=render.make_integrator(config, integrator)).stats,
                    mitsuba_path["cornell", 6])
        assert (z > Z_MAX) if biased else (abs(z) < Z_MAX), f"{integrator.__name__}: z = {z:.1f}"


@pytest.mark.slow
def test_consistent_densities_unbiased_at_alpha_015(scenes):
    """The case where two density functions once gave a bias: α = 0.15, global illumination, where the mix of the two densities
    measured +1.2 %; the standard error here resolves a 1.2 % bias at more than 4σ (the pairs
    that share a camera ray count the footprint's variance twice in the mean: hence 65536 spp)."""
    config = render.Configuration(weights0=(0.85, 0.15), spp=65536, max_depth=6, seed=3)
    stats = render.run(scenes["cornell"], config, progress=False).stats
    path = path_replicates(scenes["cornell"], 6, 64, 1024, seed=4000).stats
    se = np.hypot(stats["standard_error"], path["standard_error"])
    assert 0.012 * stats["mean_luminance"] > Z_MAX * se
    assert abs(z_score(stats, path)) < Z_MAX


@pytest.mark.slow
def test_scene_files_can_name_the_integrator(scenes, mitsuba_path):
    """``<integrator type="localbalance">``: Mitsuba's own mi.render goes through render()."""
    scene = scenes["cornell"]
    integrator = mi.load_dict({"type": "localbalance", "max_depth": 6, "alpha": 0.3})
    image = mi.render(scene, integrator=integrator, spp=2048, seed=9).numpy()
    # its standard error: that of the same configuration through render.run
    se = render.run(scene, render.Configuration(weights0=(0.7, 0.3), spp=2048, seed=10),
                    progress=False).stats["standard_error"]
    mean = float(metrics.luminance(image).mean())
    z = (mean - mitsuba_path["cornell", 6]["mean_luminance"]) / np.hypot(se, mitsuba_path["cornell", 6]["standard_error"])
    assert image.shape == (SIZE, SIZE, 3) and abs(z) < Z_MAX


ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCENES = os.path.join(ROOT, "scenes")
CONFIGURED = yaml.safe_load(open(os.path.join(ROOT, "config", "config.yaml"), encoding="utf-8"))["scenes"]
# (resolution, spp) of the scenes that need more than (24, 8192) to resolve what they test
COUNTS = {"statue": (24, 16384), "bathroom": (32, 16384)}
R_PATH = 32   # mi.render(path) replicates, spp / R_PATH samples each


@pytest.mark.slow
@pytest.mark.parametrize("name", CONFIGURED)
def test_project_scenes_match_path(name):
    """The configured scenes, light-heavy weights (where failed light samples matter most),
    both strategy counts, image mean and every pixel (Welch t, Bonferroni over both
    configurations' pixels) against mi.render(path), and no NaN sample (a zero-throughput
    light sample's continuation from a back face of the statue was NaN, and dropped). The
    bathroom's small sphere lamp caught light samples at grazing directions that missed it;
    its counts resolve that. The statue's sun makes some pixels' variance heavy-tailed
    (estimates from 7 to 183 across seeds at 8192 spp), hence its counts.

    Caught, against mi.render(path): p_U = 1.1/(2π) (cornell-box's three-strategy image mean
    at z = −4.7). Failed light samples counted (``produced`` dropped) pass here, as these
    scenes' emitters are black behind; tests/data/cornell.xml's two-sided light catches it
    (test_against_path.py)."""
    size, spp = COUNTS.get(name, (24, 8192))
    scene = load_scene(os.path.join(SCENES, name, "scene.xml"), (size, size))
    path = path_replicates(scene, 6, R_PATH, spp // R_PATH, seed=21000)
    tests = 2 * size * size
    for strategies, weights in ((2, (0.9, 0.1)), (3, (0.45, 0.1, 0.45))):
        config = render.Configuration(strategies=strategies, weights0=weights, spp=spp, max_depth=6, seed=22)
        result = render.run(scene, config, progress=False)
        assert result.stats["invalid_samples"] == 0
        z = z_score(result.stats, path.stats)
        assert abs(z) < Z_MAX, f"{name}, {weights}: image mean z = {z:.2f}"
        c = compare(of_render(result), path, tests)
        assert c.passes(), f"{name}, {weights}: {c.worst()}"
