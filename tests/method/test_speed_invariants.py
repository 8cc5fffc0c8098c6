"""What the in-kernel sample loop of a pass (passes.sample_pixels) must keep: every sample
of every pixel exactly once, pairs that share their camera ray, and memory that does not
grow with spp."""

import drjit as dr
import mitsuba as mi
import numpy as np
import pytest

from conftest import load_cornell
from localbalance.method import run as render
from localbalance.method.passes import chunks_per_pixel, sample_pixels


def camera_only(sampler, ray, pixel, hit):
    """A sample that is its camera ray's direction (so a pair's two samples are equal), and
    one 1 per sample."""
    return mi.Color3f(ray.d.x + 1.0, ray.d.y + 1.0, ray.d.z), {"one": [mi.Float(1.0)]}, \
        {"emitter_scene": mi.Float(0.0), "shadow": mi.Float(0.0), "closest_hit": mi.Float(0.0)}


@pytest.mark.parametrize("spp,size,max_lanes", [(14, 4, 16), (14, 4, 1 << 20), (64, 6, 100), (4, 5, 7)])
def test_every_sample_once_and_pairs_share_their_camera_ray(spp, size, max_lanes):
    """Chunks of unequal length (7 pairs over 4 or 3 lanes), one lane per pair, one lane per
    pixel: each pixel sums exactly spp samples; the two samples of a pair are the same ray
    (their spread is 0), and the pairs are not (the pass's spread is not).

    Caught: a chunk's end at its start plus ⌊G/C⌋ (the remainder of G/C dropped: 12 of 14
    samples); the camera ray keyed on the sample rather than its pair (pairs > 0)."""
    scene = load_cornell(size)
    sums = sample_pixels(scene, scene.sensors()[0], 5, spp, camera_only, {"one": 1}, max_lanes=max_lanes)
    np.testing.assert_array_equal(sums["one"], spp)
    np.testing.assert_array_equal(sums["pairs"], 0.0)
    spread = sums["yy"] - sums["y"] ** 2 / spp
    assert np.all(spread > 0), "the pairs of a pixel trace different camera rays"
    np.testing.assert_array_equal(sums["rays_by_type"][:, 0], spp // 2)


def test_a_pass_memory_does_not_grow_with_spp():
    """The kernel that traces a pass's samples is as wide at 1024 samples per pixel as at 64:
    at most the lane budget (passes.chunks_per_pixel), not one lane per sample.

    Caught: the per-sample evaluation of the old pass (dr.eval of every sample's values
    before the block sums: kernels of P·spp lanes)."""
    scene = load_cornell(16)
    P, max_lanes = 256, 1 << 12
    config = render.Configuration(spp=64)
    integrator = render.make_integrator(config, max_lanes=max_lanes)
    weights = np.full((P, 2), 0.5, np.float32)
    widths = {}
    for spp in (64, 1024):
        dr.set_flag(dr.JitFlag.KernelHistory, True)
        dr.kernel_history()   # clears it
        integrator.sample_pass(scene, scene.sensors()[0], weights, 1, spp, "global")
        kernels = [k for k in dr.kernel_history() if k["type"] == dr.KernelType.JIT]
        widths[spp] = max(kernels, key=lambda k: k["operation_count"])["size"]   # the one that traces
        dr.set_flag(dr.JitFlag.KernelHistory, False)
    assert widths[64] == widths[1024] == P * chunks_per_pixel(spp // 2, P, max_lanes) <= max_lanes, widths
