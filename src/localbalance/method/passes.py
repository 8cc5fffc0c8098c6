"""Passes of samples over the pixels: camera rays, per-pixel sums, pass scheduling.

Each camera ray is shared by a *pair* of primary-hit samples (docs/method.md §3): the
spread within a pair estimates the variance of eq. 2, Var(F | x), at a fixed primary
hit, while the camera sample is still jittered over the pixel (and the lens and the
shutter), so the image stays anti-aliased.

A pass runs lanes over (pixel, chunk): each lane loops over its chunk of the pixel's
samples inside the kernel and keeps its sums in registers, so a pass stores no
per-sample values and its memory does not grow with spp. A block sum over a pixel's
chunks then gives its sums. Lanes, chunks and their random numbers depend only on the
pass's seed, spp and pixel count, so the sums do not depend on the thread count.

The pixels are those of a *lattice* of the film (``stride`` S): in each S×S block, the
pixel at offset (⌊S/2⌋, ⌊S/2⌋). Each lattice pixel is sampled over its own film pixel, as
the full film would be, so the lattice is a systematic sample of the film's pixels.
"""

from __future__ import annotations

import drjit as dr
import mitsuba as mi
import numpy as np

from ..defaults import MAX_LANES, PAIR
from ..files.scenes import lattice_size
from ..vocabulary import RAY_TYPES


def chunks_per_pixel(groups: int, n_pixels: int, max_lanes: int) -> int:
    """Lanes per pixel of a pass of ``groups`` camera rays per pixel: as many as fit in
    ``max_lanes`` lanes, at least one, at most one per camera ray."""
    return max(1, min(groups, max_lanes // max(n_pixels, 1)))


def camera_ray(sensor: mi.Sensor, key, seed, film_pixel, jitter: bool = True):
    """The camera ray of camera sample ``key`` through film pixel ``film_pixel`` (Vector2u).

    The film position, the aperture sample and the time come from the sensor as in
    Mitsuba's ``ADIntegrator.sample_rays``, drawn from a generator seeded with the key, so
    that every lane given one key traces the same ray. ``jitter=False`` puts every camera
    sample at its centre (pixel centre, lens centre, shutter opening). Returns the ray and
    its weight.
    """
    width, height = (int(v) for v in sensor.film().crop_size())
    rng = mi.PCG32()
    rng.seed(initstate=mi.sample_tea_64(key, seed), initseq=mi.UInt64(0xDA3E39CB94B95BDB))

    def sample_2d():
        return mi.Point2f(rng.next_float32(), rng.next_float32()) if jitter else mi.Point2f(0.5)

    pos = mi.Vector2f(film_pixel) + sample_2d()
    film_uv = pos * dr.rcp(mi.ScalarVector2f(width, height))   # over the crop window
    aperture = sample_2d() if sensor.needs_aperture_sample() else mi.Point2f(0.5)
    time = mi.Float(sensor.shutter_open())
    if sensor.shutter_open_time() > 0 and jitter:
        time += rng.next_float32() * sensor.shutter_open_time()
    return sensor.sample_ray_differential(time=time, sample1=0.0, sample2=film_uv, sample3=aperture)


def sample_pixels(scene: mi.Scene, sensor: mi.Sensor, seed: int, spp: int, estimate, channels: dict[str, int],
                  group: int = PAIR, jitter: bool = True, stride: int = 1, max_lanes: int = MAX_LANES,
                  primary_hits: bool = True) -> dict[str, np.ndarray]:
    """One pass of ``spp`` samples per lattice pixel, reduced to per-pixel float64 sums.

    ``estimate(sampler, ray, pixel, hit)`` returns per sample its RGB estimate, a dict of
    further per-sample terms to sum (``channels`` gives their names and channel counts)
    and a dict of the rays it traced by type (RAY_TYPES but the camera's). ``hit`` is the
    camera ray's primary hit (a PreliminaryIntersection3f), traced once per camera ray and
    shared by its ``group``; with ``primary_hits=False`` it is None, the estimate traces
    its own (Mitsuba's ``path``) and counts nothing. Keys of the result: ``rgb`` (P, 3),
    ``y`` and ``yy`` (the luminance and its square), with pairs (``group`` = 2) ``pairs``
    (Σ over pairs of (Y_a − Y_b)² / 2), ``invalid`` (samples with a NaN/Inf value, which
    are dropped), with ``primary_hits`` ``rays_by_type`` (P, len(RAY_TYPES)), and every term.
    """
    if group not in (1, PAIR) or spp % group:
        raise ValueError(f"sample_pixels: spp ({spp}) must be a multiple of the group ({group}), "
                         f"which must be 1 or {PAIR}")
    width, height = lattice_size(tuple(int(v) for v in sensor.film().crop_size()), stride)
    P = width * height
    groups = spp // group
    C = chunks_per_pixel(groups, P, max_lanes)
    names = {"rgb": 3, "y": 1, "yy": 1, "invalid": 1, **channels, **({"pairs": 1} if group == PAIR else {})}
    counted = RAY_TYPES[1:] if primary_hits else ()
    with dr.suspend_grad():
        lane = dr.arange(mi.UInt32, P * C)
        pixel = lane // dr.opaque(mi.UInt32, C)
        chunk = lane - pixel * dr.opaque(mi.UInt32, C)
        row = pixel // dr.opaque(mi.UInt32, width)
        S, offset = dr.opaque(mi.UInt32, stride), dr.opaque(mi.UInt32, stride // 2)
        film_pixel = mi.Vector2u((pixel - row * dr.opaque(mi.UInt32, width)) * S + offset, row * S + offset)
        # chunk c of a pixel traces its camera rays ⌊c·G/C⌋ … ⌊(c+1)·G/C⌋ − 1 of G
        G = dr.opaque(mi.UInt32, groups)
        first = (pixel * G + (chunk * G) // dr.opaque(mi.UInt32, C)) * group
        end = (pixel * G + ((chunk + 1) * G) // dr.opaque(mi.UInt32, C)) * group
        sampler = mi.load_dict({"type": "independent"})   # its numbers depend on no sample index
        sampler.seed(dr.opaque(mi.UInt32, seed), P * C)
        camera_seed = dr.opaque(mi.UInt32, seed ^ 0x5BD1E995)   # another stream of the pass seed

        def body(j, sampler, hit, Y_first, sums, rays):
            # ------------------- The camera ray of sample j, its primary hit once per group
            ray, ray_weight = camera_ray(sensor, j // group, camera_seed, film_pixel, jitter)
            opens = (j % group) == 0
            if primary_hits:
                hit = dr.select(opens, scene.ray_intersect_preliminary(ray, coherent=True, active=opens), hit)
            sample, terms, traced = estimate(sampler, ray, pixel, hit if primary_hits else None)
            sample *= ray_weight

            # ------------------- Drop NaN/Inf samples, count them
            Y = mi.luminance(sample)
            valid = dr.isfinite(Y) & dr.all(dr.isfinite(sample))
            for values in terms.values():
                for value in values:
                    valid &= dr.isfinite(value)
            values = {"rgb": [sample.x, sample.y, sample.z], "y": [Y], "yy": [dr.square(Y)], **terms}
            values = {name: [dr.select(valid, v, 0.0) for v in channel] for name, channel in values.items()}
            values["invalid"] = [dr.select(valid, 0.0, 1.0)]
            if group == PAIR:   # the second sample of a pair closes it
                Y = values["y"][0]
                values["pairs"] = [dr.select(opens, 0.0, 0.5 * dr.square(Y - Y_first))]
                Y_first = Y
            sums = tuple(s + mi.Float64(v) for s, v in zip(sums, _flat(names, values)))
            rays = tuple(r + mi.Float64(traced[t]) for r, t in zip(rays, counted))
            return j + 1, sampler, hit, Y_first, sums, rays

        zero = dr.zeros(mi.Float64, P * C)
        state = (first, sampler, dr.zeros(mi.PreliminaryIntersection3f, P * C) if primary_hits else None,
                 mi.Float(0.0), tuple(zero for count in names.values() for _ in range(count)),
                 tuple(zero for _ in counted))
        def traced(*state):   # the loops of the path inside are optimised as usual
            with dr.scoped_set_flag(dr.JitFlag.OptimizeLoops, True):
                return body(*state)

        # Every state variable of the sample loop changes, so optimising it would only trace
        # its body (the whole integrator) a second time.
        with dr.scoped_set_flag(dr.JitFlag.OptimizeLoops, False):
            *_, lane_sums, lane_rays = dr.while_loop(state, lambda j, *_: j < end, traced,
                                                     label="localbalance pass")

        # ------------------- Per-pixel sums: a block sum over each pixel's chunks
        lanes = lane_sums + lane_rays
        dr.eval(lanes)   # one kernel for every channel (a block sum evaluates only its own input)
        sums = [dr.block_sum(s, C, mode="evaluated") for s in lanes]
        dr.eval(sums)
    arrays = [s.numpy() for s in sums]
    out, i = {}, 0
    for name, count in names.items():
        out[name] = arrays[i] if count == 1 else np.stack(arrays[i:i + count], axis=1)
        i += count
    if primary_hits:   # camera rays: one per group
        out["rays_by_type"] = np.stack([np.full(P, groups, np.float64)] + arrays[i:], axis=1)
    return out


def _flat(names: dict[str, int], values: dict[str, list]) -> list:
    """Every channel's value, in the order of ``names`` (the channels it declares)."""
    flat = []
    for name, count in names.items():
        if len(values[name]) != count:
            raise ValueError(f"sample_pixels: {name} has {len(values[name])} channels, declared {count}")
        flat += values[name]
    return flat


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
    """Sum ``pass_fn(seed, spp)`` over passes of at most ``max_wavefront`` samples covering ``spp``.

    ``progress.update(samples)``, if given, is told after each pass.
    """
    total = None
    for index, count in enumerate(pass_sizes(spp, n_pixels, max_wavefront, multiple)):
        sums = pass_fn(pass_seed(seed, phase, index), count)
        total = sums if total is None else {k: total[k] + v for k, v in sums.items()}
        if progress is not None:
            progress.update(count * n_pixels)
    return total
