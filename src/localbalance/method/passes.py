"""Passes of samples over the pixels: camera rays, per-pixel sums, pass scheduling.

Each camera ray is shared by a *pair* of primary-hit samples (method.md §3): the
spread within a pair estimates the variance of eq. 2, Var(F | x), at a fixed primary
hit, while the camera sample is still jittered over the pixel (and the lens and the
shutter), so the image stays anti-aliased. Sums over a pixel's samples are block sums
over contiguous lanes, so they do not depend on the thread count or the scheduling.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..defaults import PAIR


def camera_rays(sensor: mi.Sensor, seed, spp: int, group: int, jitter: bool = True):
    """Camera rays of ``spp`` samples for every pixel; consecutive ``group`` lanes share one.

    Lanes are ordered pixel by pixel (a pixel's samples are contiguous). The film
    position, the aperture sample and the time come from the sensor as in Mitsuba's
    ``ADIntegrator.sample_rays``, drawn from a generator keyed on the lane's group, so
    that lanes of one group trace the same ray. ``jitter=False`` puts every camera
    sample at its centre (pixel centre, lens centre, shutter opening). Returns the
    ray, its weight and the pixel index of every lane.
    """
    film = sensor.film()
    width, height = (int(v) for v in film.crop_size())
    idx = dr.arange(mi.UInt32, width * height * spp)
    pixel = idx // dr.opaque(mi.UInt32, spp)
    rng = mi.PCG32()
    rng.seed(initstate=mi.sample_tea_64(idx // group, seed), initseq=mi.UInt64(0xDA3E39CB94B95BDB))

    def sample_2d():
        return mi.Point2f(rng.next_float32(), rng.next_float32()) if jitter else mi.Point2f(0.5)

    row = pixel // width
    pos = mi.Vector2f(mi.Float(pixel - row * width), mi.Float(row)) + sample_2d()
    film_uv = pos * dr.rcp(mi.ScalarVector2f(width, height))   # over the crop window
    aperture = sample_2d() if sensor.needs_aperture_sample() else mi.Point2f(0.5)
    time = mi.Float(sensor.shutter_open())
    if sensor.shutter_open_time() > 0 and jitter:
        time += rng.next_float32() * sensor.shutter_open_time()
    ray, weight = sensor.sample_ray_differential(time=time, sample1=0.0, sample2=film_uv,
                                                 sample3=aperture)
    return ray, weight, pixel


def sample_pixels(scene: mi.Scene, sensor: mi.Sensor, seed: int, spp: int, estimate,
                  group: int = PAIR, jitter: bool = True) -> dict[str, np.ndarray]:
    """One pass of ``spp`` samples per pixel, reduced to per-pixel float64 sums.

    ``estimate(sampler, ray, pixel)`` returns per sample its RGB estimate and a dict of
    further per-sample terms to sum (the learning's, or none). Keys of the result:
    ``rgb`` (P, 3), ``y`` and ``yy`` (the luminance and its square), with pairs
    (``group`` = 2) ``pairs`` (Σ over pairs of (Y_a − Y_b)² / 2), ``invalid`` (samples
    with a NaN/Inf value, which are dropped) and every term of ``estimate``.
    """
    if group not in (1, PAIR) or spp % group:
        raise ValueError(f"sample_pixels: spp ({spp}) must be a multiple of the group ({group}), "
                         f"which must be 1 or {PAIR}")
    with dr.suspend_grad():
        width, height = (int(v) for v in sensor.film().crop_size())
        n = width * height * spp
        sampler = sensor.sampler().clone()
        sampler.set_sample_count(spp)
        sampler.set_samples_per_wavefront(spp)
        sampler.seed(dr.opaque(mi.UInt32, seed), n)
        # the camera's own generator: another stream of the same pass seed
        ray, ray_weight, pixel = camera_rays(sensor, dr.opaque(mi.UInt32, seed ^ 0x5BD1E995),
                                             spp, group, jitter)

        sample, terms = estimate(sampler, ray, pixel)
        sample *= ray_weight

        # ------------------- Drop NaN/Inf samples, count them
        Y = mi.luminance(sample)
        valid = dr.isfinite(Y) & dr.all(dr.isfinite(sample))
        for channels in terms.values():
            for value in channels:
                valid &= dr.isfinite(value)
        values = {name: [dr.select(valid, v, 0.0) for v in channels] for name, channels in
                  {"rgb": [sample.x, sample.y, sample.z], "y": [Y], "yy": [dr.square(Y)],
                   **terms}.items()}
        values["invalid"] = [dr.select(valid, 0.0, 1.0)]

        # ------------------- Per-pixel sums (and the spread within each pair)
        dr.eval(values)   # one kernel traces every sample; the block sums then read its outputs
        sums = {name: [dr.block_sum(v, spp, mode="evaluated") for v in channels]
                for name, channels in values.items()}
        if group == PAIR:
            sign = dr.select((dr.arange(mi.UInt32, n) & 1) == 0, 1.0, -1.0)
            difference = dr.block_sum(values["y"][0] * sign, PAIR, mode="evaluated")
            sums["pairs"] = [dr.block_sum(0.5 * dr.square(difference), spp // PAIR, mode="evaluated")]
        dr.eval(sums)
    out = {}
    for name, targets in sums.items():
        array = np.stack([t.numpy() for t in targets], axis=1).astype(np.float64)
        out[name] = array[:, 0] if len(targets) == 1 else array
    return out


def pass_sizes(spp: int, n_pixels: int, max_wavefront: int, multiple: int = PAIR) -> list[int]:
    """Split ``spp`` samples per pixel into passes of at most ``max_wavefront`` samples,
    each a multiple of ``multiple`` samples per pixel (so pairs never straddle passes)."""
    if spp % multiple:
        raise ValueError(f"pass_sizes: spp ({spp}) must be a multiple of {multiple}")
    per_pass = max(multiple, min(spp, max_wavefront // max(n_pixels, 1)) // multiple * multiple)
    full, rest = divmod(spp, per_pass)
    return [per_pass] * full + ([rest] if rest else [])


def pass_seed(seed: int, phase: int, index: int) -> int:
    """A 32-bit seed per (run seed, phase, pass), decorrelated by Mitsuba's TEA hash."""
    return int(mi.sample_tea_32(mi.UInt32(seed), mi.UInt32((phase << 16) | index))[0].numpy()[0])


def accumulate(pass_fn, spp: int, n_pixels: int, max_wavefront: int, seed: int, phase: int,
               progress=None, multiple: int = PAIR) -> dict[str, np.ndarray]:
    """Sum ``pass_fn(seed, spp)`` over passes of bounded wavefront covering ``spp`` samples.

    ``progress.update(samples)``, if given, is told after each pass.
    """
    total = None
    for index, count in enumerate(pass_sizes(spp, n_pixels, max_wavefront, multiple)):
        sums = pass_fn(pass_seed(seed, phase, index), count)
        total = sums if total is None else {k: total[k] + v for k, v in sums.items()}
        if progress is not None:
            progress.update(count * n_pixels)
    return total
