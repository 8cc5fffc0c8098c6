"""Rays traced per sample, by type (stats.json ``rays_per_sample``, ``rays_per_sample_by_type``).

In a furnace (the camera inside a closed diffuse sphere that emits inwards, no Russian
roulette before max_depth) every path has the same length, so the counts are known
exactly: per sample ½ camera ray (one per pair), one emitter-scene ray (p_L) from the
primary hit when max_depth ≥ 2, and max_depth − 2 next-event shadow rays and
max_depth − 1 closest-hit rays (x → z, then the path's BSDF samples).
"""

import mitsuba as mi
import numpy as np
import pytest

from localbalance.learning import sums
from localbalance.method import run as render
from localbalance.vocabulary import RAY_TYPES


def furnace():
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 60,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0, 0], [0, 0, 1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": 8, "height": 8, "rfilter": {"type": "box"}}},
        "walls": {"type": "sphere", "radius": 2.0, "flip_normals": True,
                  "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}},
                  "emitter": {"type": "area", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}}},
    })


def expected(depth):
    """Rays per sample by type in the furnace, RAY_TYPES order."""
    return (0.5, float(depth >= 2), max(depth - 2, 0), max(depth - 1, 0))


@pytest.mark.parametrize("depth", [1, 2, 5])
def test_rays_per_sample_by_type_in_a_furnace(depth):
    """Learning included (global, 2 iterations of 8 of the 32 samples): every type exact,
    their sum the total, and the learners' cost per strategy (sums.cost_per_strategy: the
    mean rays of a sample that picked it) the same total for both strategies.

    Caught: the emitter-scene ray counted for every valid primary hit (the old count: 1 per
    sample at max_depth 1, where it is not traced); the learning passes' rays left out of the
    run's (rays_per_sample 0.5 of the count); the camera ray counted once per sample, not per pair."""
    config = render.Configuration(learning="global", iterations=2, learn_spp=8, spp=32, max_depth=depth, seed=1)
    integrator = render.make_integrator(config, rr_depth=depth + 1)
    result = render.run(furnace(), config, progress=False, integrator=integrator)
    by_type = result.stats["rays_per_sample_by_type"]
    assert list(by_type) == list(RAY_TYPES)
    np.testing.assert_allclose([by_type[t] for t in RAY_TYPES], expected(depth), rtol=1e-6)
    assert result.stats["rays_per_sample"] == pytest.approx(sum(expected(depth)), rel=1e-6)
    weights = np.tile(np.float32([0.5, 0.5]), (64, 1))
    learning = integrator.sample_pass(furnace(), furnace().sensors()[0], weights, 3, 16, "global")
    np.testing.assert_allclose(sums.cost_per_strategy(learning), sum(expected(depth)), rtol=1e-6)


def test_groundtruth_counts_no_rays():
    """Mitsuba's path traces its own rays, which the pass cannot count: no ray stats."""
    result = render.groundtruth(furnace(), 4, 3, progress=False)
    assert "rays_per_sample" not in result.stats and "rays_per_sample_by_type" not in result.stats
