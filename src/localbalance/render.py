"""One configuration, start to end: learn the weights, render, measure, write (method.md §2–3).

The total budget N includes the K·M learning samples; each learning iteration is a phase
of M samples with that iteration's weights, the final render a phase of N − K·M samples
with the learned ones. Every phase is unbiased, so by default all are averaged into the
image and their variances are pooled by sample count.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field

import drjit as dr
import mitsuba as mi
import numpy as np

from . import exr, learning, metrics
from .integrator import LEARNING_MODES, STRATEGIES, LocalBalanceIntegrator, accumulate, sample_pixels


class ConfigError(ValueError):
    """A configuration value outside what is allowed; the message names the option."""


@dataclass(frozen=True)
class Configuration:
    """What one render does; ``weights0`` in the order of integrator.STRATEGIES."""

    strategies: int = 2
    learning: str = "none"
    iterations: int = 0
    learn_spp: int = 0
    weights0: tuple[float, ...] | None = None
    spp: int = 64
    max_depth: int = 6
    seed: int = 0
    learning_in_image: bool = True
    max_wavefront: int = 1 << 22

    @property
    def initial_weights(self) -> tuple[float, ...]:
        """weights0, or the reference: α = 0.5 (two strategies), 1/3 each (three)."""
        if self.weights0 is not None:
            return tuple(self.weights0)
        return (0.5, 0.5) if self.strategies == 2 else (1 / 3,) * 3

    @property
    def learn_budget(self) -> int:
        return self.iterations * self.learn_spp if self.learning != "none" else 0

    def validate(self) -> None:
        """Raise ConfigError naming the option and what it allows."""
        if self.strategies not in STRATEGIES:
            raise ConfigError(f"--strategies: must be 2 or 3, got {self.strategies}")
        if self.learning not in LEARNING_MODES:
            raise ConfigError(f"--learning: must be one of {', '.join(LEARNING_MODES)}, got {self.learning!r}")
        if self.spp <= 0:
            raise ConfigError(f"--spp: must be a positive integer, got {self.spp}")
        if self.iterations < 0 or self.learn_spp < 0:
            raise ConfigError("--iterations and --learn-spp: must be non-negative integers")
        if self.learning != "none" and (self.iterations == 0 or self.learn_spp < 2):
            raise ConfigError(f"--learning {self.learning}: needs --iterations >= 1 and --learn-spp >= 2")
        if self.learn_budget > self.spp:
            raise ConfigError(f"--spp: the total budget ({self.spp}) must be at least the learning budget "
                              f"--iterations x --learn-spp = {self.learn_budget}")
        if self.max_depth < -1 or self.max_depth == 0:
            raise ConfigError(f"--max-depth: must be -1 (infinite) or >= 1, got {self.max_depth}")
        w = self.initial_weights
        if len(w) != self.strategies:
            raise ConfigError(f"--weights0: needs {self.strategies} weights (light,brdf"
                              f"{',uniform' if self.strategies == 3 else ''}), got {len(w)}")
        try:
            learning.check_weights(w)
        except ValueError as e:
            option = "--alpha0" if self.strategies == 2 else "--weights0"
            raise ConfigError(f"{option}: {e}" + (" (allowed: 0.1 <= alpha0 <= 0.9)" if self.strategies == 2 else "")) from None


@dataclass
class Result:
    """What a render produced; arrays are per pixel, (H, W, ...)."""

    image: np.ndarray
    variance: np.ndarray
    weights: np.ndarray
    history: np.ndarray
    strategies: tuple[str, ...]
    stats: dict = field(default_factory=dict)


class Progress:
    """Passes done, samples per second and time left, on a terminal only."""

    def __init__(self, total_samples: int, stream=sys.stderr):
        self.total, self.done, self.start = total_samples, 0, time.perf_counter()
        self.stream = stream if stream is not None and stream.isatty() else None
        self.passes = 0

    def update(self, samples: int) -> None:
        self.done += samples
        self.passes += 1
        if self.stream is None:
            return
        elapsed = time.perf_counter() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("inf")
        self.stream.write(f"\r  pass {self.passes}: {100 * self.done / self.total:5.1f} %, "
                          f"{rate / 1e6:6.2f} M samples/s, {left:6.1f} s left ")
        if self.done >= self.total:
            self.stream.write("\n")
        self.stream.flush()


def film_size(scene: mi.Scene) -> tuple[int, int]:
    """(width, height) of the scene's first sensor."""
    w, h = scene.sensors()[0].film().crop_size()
    return int(w), int(h)


def measurements(image: np.ndarray, variance: np.ndarray, N: int, N_image: int, T: float,
                 size: tuple[int, int]) -> dict:
    """V, T, ε, 1/(V·N) and the image mean with its standard error (method.md §3)."""
    V = float(variance.mean())
    return {"variance": V, "time_s": T, "efficiency": metrics.efficiency(V, T),
            "efficiency_per_sample": metrics.efficiency(V, N), "spp": N, "spp_image": N_image,
            "resolution": list(size), "samples_per_second": N * variance.size / T if T > 0 else None,
            "mean_luminance": float(metrics.luminance(image).mean()),
            "standard_error": metrics.standard_error_of_mean(variance, N_image)}


def run(scene: mi.Scene, config: Configuration, progress: bool = True) -> Result:
    """Learn (K Newton iterations of M samples), then render the rest of the budget."""
    config.validate()
    props = mi.Properties()
    props["max_depth"] = config.max_depth
    props["strategies"] = config.strategies
    integrator = LocalBalanceIntegrator(props)
    sensor = scene.sensors()[0]
    width, height = film_size(scene)
    P = width * height
    S = config.strategies
    K = config.iterations if config.learning != "none" else 0
    M = config.learn_spp
    N_render = config.spp - K * M

    def passes(mode, weights):
        return lambda seed, spp: integrator.sample_pass(scene, sensor, weights, seed, spp, mode)

    weights = np.tile(np.asarray(config.initial_weights, np.float32), (P, 1))

    # ----------------------- Warm-up: compile every kernel this run uses (timed apart)
    t0 = time.perf_counter()
    for mode in ({"none"} | ({config.learning} if K else set())):
        passes(mode, weights)(0xFFFFFFFF, 1)
    time_compile = time.perf_counter() - t0

    meter = Progress(config.spp * P) if progress else None
    history = [weights]
    phases, counts = [], []

    # ----------------------- Learning: K Newton iterations, M samples each
    t0 = time.perf_counter()
    for k in range(K):
        sums = accumulate(passes(config.learning, weights), M, P, config.max_wavefront,
                          config.seed, phase=1 + k, progress=meter)
        weights = learning.newton_step(weights, sums, M).astype(np.float32)
        history.append(weights)
        if config.learning_in_image:
            phases.append(sums)
            counts.append(M)
    dr.sync_thread()
    time_learn = time.perf_counter() - t0

    # ----------------------- Render the rest of the budget with the learned weights
    t0 = time.perf_counter()
    if N_render > 0:
        phases.append(accumulate(passes("none", weights), N_render, P, config.max_wavefront,
                                 config.seed, phase=0, progress=meter))
        counts.append(N_render)
    dr.sync_thread()
    time_render = time.perf_counter() - t0
    if not phases:
        raise ConfigError("--spp: no sample is left for the image; keep learning samples in it "
                          "or raise --spp above --iterations x --learn-spp")

    # ----------------------- Measurements (method.md §3)
    N_image = sum(counts)
    image = sum(p["rgb"] for p in phases) / N_image
    variance = metrics.pooled_variance(phases, counts)
    invalid = int(sum(p["invalid"].sum() for p in phases))
    stats = {
        **measurements(image, variance, config.spp, N_image, time_learn + time_render, (width, height)),
        "time_learn_s": time_learn, "time_render_s": time_render, "time_compile_s": time_compile,
        "learn_spp": M, "iterations": K, "learning": config.learning,
        "learning_in_image": config.learning_in_image, "strategies": list(STRATEGIES[S]),
        "alpha0": float(config.initial_weights[1]), "weights0": list(map(float, config.initial_weights)),
        "max_depth": config.max_depth, "invalid_samples": invalid, "seed": config.seed,
    }
    return Result(image=image.reshape(height, width, 3), variance=variance.reshape(height, width),
                  weights=weights.reshape(height, width, S),
                  history=np.stack(history).reshape(K + 1, height, width, S),
                  strategies=STRATEGIES[S], stats=stats)


def groundtruth(scene: mi.Scene, spp: int, max_depth: int, seed: int = 0,
                max_wavefront: int = 1 << 22, progress: bool = True) -> Result:
    """Mitsuba's own ``path`` integrator, with the same per-pixel sums and measurements."""
    if spp < 2:
        raise ConfigError(f"--spp: must be at least 2, got {spp}")
    path = mi.load_dict({"type": "path", "max_depth": max_depth})
    sensor = scene.sensors()[0]
    width, height = film_size(scene)
    P = width * height

    def estimate(sampler, ray, pixel):
        L = path.sample(scene, sampler, ray, None, True)[0]
        return L, L, ()

    def pass_fn(s, n):
        return sample_pixels(scene, sensor, s, n, estimate)

    pass_fn(0xFFFFFFFF, 1)
    t0 = time.perf_counter()
    sums = accumulate(pass_fn, spp, P, max_wavefront, seed, phase=0,
                      progress=Progress(spp * P) if progress else None)
    dr.sync_thread()
    T = time.perf_counter() - t0
    variance = metrics.pooled_variance([sums], [spp])
    image = sums["rgb"] / spp
    stats = {**measurements(image, variance, spp, spp, T, (width, height)), "max_depth": max_depth,
             "invalid_samples": int(sums["invalid"].sum()), "seed": seed, "integrator": "path"}
    return Result(image=image.reshape(height, width, 3), variance=variance.reshape(height, width),
                  weights=np.zeros((height, width, 0)), history=np.zeros((0, height, width, 0)),
                  strategies=(), stats=stats)


def write_result(result: Result, out_dir: str, extra_stats: dict | None = None) -> None:
    """Write the outputs into ``out_dir`` whole or not at all; stats.json comes last."""
    parent = os.path.dirname(os.path.abspath(out_dir))
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix=f".{os.path.basename(os.path.abspath(out_dir))}.partial-", dir=parent)
    try:
        exr.write_rgb(os.path.join(tmp, "image.exr"), result.image)
        exr.write_exr(os.path.join(tmp, "variance.exr"), {"Y": result.variance})
        if result.strategies:
            exr.write_exr(os.path.join(tmp, "weights.exr"),
                          {name: result.weights[..., i] for i, name in enumerate(result.strategies)})
            np.savez_compressed(os.path.join(tmp, "weights_history.npz"), weights=result.history,
                                strategies=np.array(result.strategies))
        stats = {**result.stats, **(extra_stats or {})}
        with open(os.path.join(tmp, "stats.json"), "w", encoding="utf-8") as f:
            json.dump(stats, f, indent=2, sort_keys=True)
        os.makedirs(out_dir, exist_ok=True)
        names = sorted(os.listdir(tmp), key=lambda n: n == "stats.json")
        for name in names:
            os.replace(os.path.join(tmp, name), os.path.join(out_dir, name))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def versions() -> dict:
    """Versions and variant, for stats.json."""
    return {"mitsuba": mi.__version__, "drjit": dr.__version__, "variant": mi.variant()}

