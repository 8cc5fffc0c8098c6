"""Rays traced per sample, by type (stats.json ``rays_per_sample``, ``rays_per_sample_by_type``).

In a closed diffuse sphere (the camera inside, no Russian roulette before max_depth) every
path has the same length, so the counts are known exactly: per sample ½ camera ray (one
per pair), max_depth − 2 next-event shadow rays and max_depth − 1 closest-hit rays (x → z,
then the path's BSDF samples) when max_depth ≥ 2; and one emitter-scene ray (p_L) from
the primary hit, unless z is itself on an emitter (then z answers for p_L).
"""

import mitsuba as mi
import numpy as np
import pytest

from localbalance.learning import sums
from localbalance.method import run as render
from localbalance.vocabulary import RAY_TYPES

DIFFUSE = {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}}
EMITS = {"type": "area", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}}


def sphere_scene(walls_emit: bool):
    """The camera inside a sphere of diffuse walls, looking at them. ``walls_emit``: the walls
    emit inwards (every z is on the emitter); else the emitter is a small sphere inside an
    opaque shell behind the camera (every z is on an occluder: the walls or the shell), a
    rectangle facing the walls that the camera sees."""
    shapes = {"walls": {"type": "sphere", "radius": 2.0, "flip_normals": True, "bsdf": DIFFUSE,
                        **({"emitter": EMITS} if walls_emit else {})}}
    if not walls_emit:
        shapes |= {"shell": {"type": "sphere", "center": [0, 0, -1.2], "radius": 0.4, "bsdf": DIFFUSE},
                   "lamp": {"type": "rectangle", "emitter": EMITS,   # facing the walls the camera sees
                            "to_world": mi.ScalarTransform4f().translate([0, 0, -1.2]).scale(0.2)}}
    return mi.load_dict({
        "type": "scene",
        "sensor": {"type": "perspective", "fov": 60,
                   "to_world": mi.ScalarTransform4f().look_at([0, 0, 0], [0, 0, 1], [0, 1, 0]),
                   "film": {"type": "hdrfilm", "width": 8, "height": 8, "rfilter": {"type": "box"}}},
        **shapes})


def expected(depth, walls_emit):
    """Rays per sample by type, RAY_TYPES order."""
    return (0.5, float(depth >= 2 and not walls_emit), max(depth - 2, 0), max(depth - 1, 0))


@pytest.mark.parametrize("walls_emit", [True, False])
@pytest.mark.parametrize("depth", [1, 2, 5])
def test_rays_per_sample_by_type_in_a_closed_sphere(depth, walls_emit):
    """Learning included (global, 2 iterations of 8 of the 32 samples): every type exact,
    their sum the total, and the learners' cost per strategy (sums.cost_per_strategy: the
    mean rays of a sample that picked it) the same total for both strategies.

    Caught: the emitter-scene ray counted for every valid primary hit (the old count: 1 per
    sample at max_depth 1, where it is not traced, and where z is on the emitter); the
    learning passes' rays left out of the run's (rays_per_sample 0.5 of the count); the
    camera ray counted once per sample, not per pair."""
    scene = sphere_scene(walls_emit)
    config = render.Configuration(learning="global", iterations=2, learn_spp=8, spp=32, max_depth=depth, seed=1)
    integrator = render.make_integrator(config, rr_depth=depth + 1)
    result = render.run(scene, config, progress=False, integrator=integrator)
    by_type = result.stats["rays_per_sample_by_type"]
    assert list(by_type) == list(RAY_TYPES)
    np.testing.assert_allclose([by_type[t] for t in RAY_TYPES], expected(depth, walls_emit), rtol=1e-6)
    assert result.stats["rays_per_sample"] == pytest.approx(sum(expected(depth, walls_emit)), rel=1e-6)
    weights = np.tile(np.float32([0.5, 0.5]), (64, 1))
    learning = integrator.sample_pass(scene, scene.sensors()[0], weights, 3, 16, "global")
    np.testing.assert_allclose(sums.cost_per_strategy(learning), sum(expected(depth, walls_emit)), rtol=1e-6)


def test_groundtruth_counts_no_rays():
    """Mitsuba's path traces its own rays, which the pass cannot count: no ray stats."""
    result = render.groundtruth(sphere_scene(True), 4, 3, progress=False)
    assert "rays_per_sample" not in result.stats and "rays_per_sample_by_type" not in result.stats


def test_a_failed_bsdf_sample_ends_the_path():
    """From the back face of a one-sided diffuse plane under a sky every BSDF sample fails:
    the path's continuation traces no closest-hit ray for it and returns exactly zero (the
    shadow ray of next-event estimation is still traced: the BSDF is smooth).

    Caught: the ray of a failed BSDF sample traced and its emission added times β = 0 (one
    closest-hit ray per sample; the emission along a failed sample's direction was NaN on the
    statue, 1 sample in 9.4 M)."""
    scene = mi.load_dict({
        "type": "scene", "sky": {"type": "constant"},
        "plane": {"type": "rectangle", "bsdf": {"type": "diffuse"}}})
    n = 1024
    sampler = mi.load_dict({"type": "independent"})
    sampler.seed(7, n)
    origin = mi.Point3f(sampler.next_1d() - 0.5, sampler.next_1d() - 0.5, -1.0)
    si = scene.ray_intersect(mi.Ray3f(origin, mi.Vector3f(0, 0, 1)))
    assert np.all(si.is_valid().numpy()) and np.all(si.wi.z.numpy() < 0), "the plane's back face"
    integrator = render.make_integrator(render.Configuration(max_depth=6))
    L, shadow, closest = integrator._reflected(scene, sampler, si, mi.Bool(True))
    np.testing.assert_array_equal(L.numpy(), 0.0)
    np.testing.assert_array_equal(closest.numpy(), 0.0)
    np.testing.assert_array_equal(shadow.numpy(), 1.0)
