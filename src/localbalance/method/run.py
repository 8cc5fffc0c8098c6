"""One configuration, start to end: learn the weights, render, measure, write (method.md §2–3).

The total budget N includes the K·M learning samples; each learning iteration is a phase
of M samples with that iteration's weights, the final render a phase of N − K·M samples
with the learned ones. Every phase is unbiased, so by default all are averaged into the
image and their variances are pooled by sample count.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import drjit as dr
import mitsuba as mi
import numpy as np

from .. import defaults
from ..defaults import MAX_DEPTH, MAX_WAVEFRONT, PAIR
from ..files.outputs import Result
from ..learning import learners
from ..measure import metrics
from ..vocabulary import MODES, PAPER_LEARNER, PAPER_OBJECTIVE, STRATEGIES, Stat, reference_weights
from . import integrator as integrator_module   # its class: looked up per call (a variant switch rebinds it)
from .passes import accumulate, sample_pixels
from .progress import Progress


class ConfigError(ValueError):
    """A configuration value outside what is allowed; ``parameter`` names the field."""

    def __init__(self, parameter: str, message: str):
        super().__init__(f"{parameter}: {message}")
        self.parameter, self.message = parameter, message


def check_spp(spp: int) -> None:
    """Raise ConfigError unless ``spp`` is allowed (defaults.check_spp)."""
    try:
        defaults.check_spp(spp)
    except ValueError as e:
        raise ConfigError("spp", str(e)) from None


@dataclass(frozen=True)
class Configuration:
    """What one render does; ``weights0`` in the order of vocabulary.STRATEGIES.

    ``pixel_jitter=False`` traces every camera sample through its pixel's centre (an
    aliased image whose variance is eq. 2's at the centre; for tests and experiments).
    """

    strategies: int = 2
    learning: str = "none"
    iterations: int = 0
    learn_spp: int = 0
    weights0: tuple[float, ...] | None = None
    spp: int = 64
    max_depth: int = MAX_DEPTH
    seed: int = 0
    learning_in_image: bool = True
    max_wavefront: int = MAX_WAVEFRONT
    pixel_jitter: bool = True
    learner: str = PAPER_LEARNER
    objective: str = PAPER_OBJECTIVE

    @property
    def initial_weights(self) -> tuple[float, ...]:
        """weights0, or the reference: α = 0.5 (two strategies), 1/3 each (three)."""
        if self.weights0 is not None:
            return tuple(self.weights0)
        return reference_weights(self.strategies)

    @property
    def learn_budget(self) -> int:
        return self.iterations * self.learn_spp if self.learning != "none" else 0

    def validate(self) -> None:
        """Raise ConfigError naming the field and what it allows."""
        if self.strategies not in STRATEGIES:
            raise ConfigError("strategies", f"must be 2 or 3, got {self.strategies}")
        if self.learning not in MODES:
            raise ConfigError("learning", f"must be one of {', '.join(MODES)}, got {self.learning!r}")
        bad = learners.unknown(self.learner, self.objective)
        if bad:
            raise ConfigError(*bad)
        check_spp(self.spp)
        if self.iterations < 0:
            raise ConfigError("iterations", f"must be a non-negative integer, got {self.iterations}")
        if self.learn_spp < 0 or self.learn_spp % PAIR:
            raise ConfigError("learn_spp", f"must be a non-negative even number, got {self.learn_spp}")
        if self.learning != "none" and self.iterations == 0:
            raise ConfigError("iterations", f"learning {self.learning} needs at least 1 iteration")
        if self.learning != "none" and self.learn_spp < PAIR:
            raise ConfigError("learn_spp", f"learning {self.learning} needs at least {PAIR} samples")
        try:
            defaults.check_budget(self.spp, self.learn_spp, self.iterations if self.learning != "none" else 0)
        except ValueError as e:
            raise ConfigError("spp", str(e)) from None
        if self.max_depth < -1 or self.max_depth == 0:
            raise ConfigError("max_depth", f"must be -1 (infinite) or >= 1, got {self.max_depth}")
        w = self.initial_weights
        if len(w) != self.strategies:
            raise ConfigError("weights0", f"needs {self.strategies} weights "
                                          f"({','.join(STRATEGIES[self.strategies])}), got {len(w)}")
        try:
            defaults.check_weights(w)
        except ValueError as e:
            raise ConfigError("weights0", str(e)) from None


def film_size(scene: mi.Scene) -> tuple[int, int]:
    """(width, height) of the scene's first sensor."""
    w, h = scene.sensors()[0].film().crop_size()
    return int(w), int(h)


def measure(phases: list[dict], counts: list[int], N: int, T: float, size: tuple[int, int],
            strategies: tuple[str, ...] = (), weights=None, history=None, rendered: bool = True,
            **stats) -> Result:
    """The image, eq. 2's and the image's variances, and their V, ε, 1/(V·N) (method.md §3);
    ``stats`` are added to the measurements (``strategies`` as their names). ``rendered``:
    the last phase is a render with the final weights, whose own V is measured apart (the
    weights without the learning samples)."""
    width, height = size
    N_image = sum(counts)
    image = sum(p["rgb"] for p in phases) / N_image
    V_eq2, V_image = metrics.variances(phases, counts)
    V, V_img = float(V_eq2.mean()), float(V_image.mean())
    V_render = (float(metrics.variances(phases[-1:], counts[-1:])[0].mean())
                if rendered and counts and counts[-1] >= 4 else None)
    stats = {
        Stat.V: V, Stat.V_IMAGE: V_img, Stat.V_RENDER: V_render,
        Stat.T: T, Stat.N: N, Stat.N_IMAGE: N_image,
        Stat.EFFICIENCY: metrics.efficiency(V, T), Stat.EFFICIENCY_PER_SAMPLE: metrics.efficiency(V, N),
        Stat.EFFICIENCY_IMAGE: metrics.efficiency(V_img, T),
        Stat.EFFICIENCY_IMAGE_PER_SAMPLE: metrics.efficiency(V_img, N),
        "resolution": [width, height], "samples_per_camera_ray": PAIR,
        "samples_per_second": N * V_eq2.size / T if T > 0 else None,
        "mean_luminance": float(metrics.luminance(image).mean()),
        "standard_error": metrics.standard_error_of_mean(
            metrics.variance_of_mean(V_eq2, V_image), N_image),
        "invalid_samples": int(sum(p["invalid"].sum() for p in phases)),
        Stat.STRATEGIES: list(strategies), **stats,
    }
    S = len(strategies)
    return Result(image=image.reshape(height, width, 3), variance=V_eq2.reshape(height, width),
                  variance_image=V_image.reshape(height, width),
                  weights=np.zeros((height, width, 0)) if weights is None else weights.reshape(height, width, S),
                  history=np.zeros((0, height, width, 0)) if history is None
                  else np.stack(history).reshape(len(history), height, width, S),
                  strategies=strategies, stats=stats)


def make_integrator(config: Configuration, cls=None, **parameters):
    """The integrator (``cls``, default the current variant's LocalBalanceIntegrator) of a
    configuration's max_depth and strategy count, with further plugin ``parameters``
    (e.g. ``next_event=False``)."""
    cls = cls or integrator_module.LocalBalanceIntegrator
    props = mi.Properties()
    props["max_depth"] = config.max_depth
    props["strategies"] = config.strategies
    for name, value in parameters.items():
        props[name] = value
    return cls(props)


def run(scene: mi.Scene, config: Configuration, progress: bool = True,
        integrator=None) -> Result:
    """Learn (K Newton iterations of M samples), then render the rest of the budget."""
    return run_series(scene, config, [config.iterations], progress, integrator)[0]


def run_series(scene: mi.Scene, config: Configuration, iterations: Sequence[int],
               progress: bool = True, integrator=None, render_spp: int | None = None) -> list[Result]:
    """One learning run of max(iterations) Newton iterations, and after each K of
    ``iterations`` a render of the rest of the budget, N − K·M, with the weights of K.

    The result for K is the one ``run`` gives with ``iterations=K`` and the same seed,
    bit for bit: learning iterations and final renders keep their own seeds. Its T is
    the learning time up to iteration K plus its own render time. ``render_spp`` renders
    at most that many samples per K instead (method.timing times the render on fewer).
    """
    ks = sorted(set(iterations))
    if config.learning == "none" and ks != [0]:
        raise ConfigError("iterations", f"must be 0 without learning, got {','.join(map(str, ks))}")
    for k in ks:
        replace(config, iterations=k).validate()
        if not config.learning_in_image and config.spp - k * config.learn_spp < 4:
            raise ConfigError("spp", "fewer than 4 samples per pixel are left for the image; keep the "
                                     "learning samples in it or raise spp above iterations x learn_spp")
    integrator = integrator or make_integrator(config)
    sensor = scene.sensors()[0]
    width, height = film_size(scene)
    P = width * height
    M = config.learn_spp

    learner = learners.Learner(config.learner, config.strategies, (width, height), config.objective)

    def passes(mode, weights):
        groups = learner.groups if mode != "none" else frozenset()
        return lambda seed, spp: integrator.sample_pass(scene, sensor, weights, seed, spp, mode,
                                                         jitter=config.pixel_jitter, sums=groups)

    weights = np.tile(np.asarray(config.initial_weights, np.float32), (P, 1))

    # ----------------------- Warm-up: compile every kernel this run uses (timed apart)
    t0 = time.perf_counter()
    for mode in ({"none"} | ({config.learning} if ks[-1] else set())):
        passes(mode, weights)(0xFFFFFFFF, PAIR)
    time_compile = time.perf_counter() - t0

    history, learned, counts_learned = [weights], [], []
    time_learn, results = 0.0, []

    def render_count(k):
        return min(config.spp - k * M, render_spp or config.spp)

    total = (ks[-1] * M + sum(render_count(k) for k in ks)) * P
    with Progress(total) if progress else contextlib.nullcontext() as meter:
        for k in range(ks[-1] + 1):
            if k in ks:
                # ------------------- Render the rest of the budget with the weights of K = k
                t0 = time.perf_counter()
                N_render = render_count(k)
                phases = list(learned) if config.learning_in_image else []
                counts = list(counts_learned) if config.learning_in_image else []
                if N_render > 0:
                    phases.append(accumulate(passes("none", weights), N_render, P, config.max_wavefront,
                                             config.seed, phase=0, progress=meter))
                    counts.append(N_render)
                dr.sync_thread()
                time_render = time.perf_counter() - t0
                results.append(measure(
                    phases, counts, config.spp, time_learn + time_render, (width, height),
                    STRATEGIES[config.strategies], weights, history, N_render > 0,
                    **{Stat.M: M, Stat.K: k, Stat.LEARNING: config.learning, Stat.SEED: config.seed,
                       Stat.ALPHA0: float(config.initial_weights[1]), Stat.LEARNER: config.learner,
                       Stat.OBJECTIVE: config.objective},
                    time_learn_s=time_learn, time_render_s=time_render, time_compile_s=time_compile,
                    learning_in_image=config.learning_in_image,
                    weights0=list(map(float, config.initial_weights)),
                    max_depth=config.max_depth, pixel_jitter=config.pixel_jitter))
            if k == ks[-1]:
                break
            # ----------------------- Learning iteration k + 1: M samples, one learner step
            t0 = time.perf_counter()
            sums = accumulate(passes(config.learning, weights), M, P, config.max_wavefront,
                              config.seed, phase=1 + k, progress=meter)
            weights = learner.step(weights, sums, M)
            dr.sync_thread()
            time_learn += time.perf_counter() - t0
            history.append(weights)
            learned.append(sums)
            counts_learned.append(M)
    return results


def groundtruth(scene: mi.Scene, spp: int, max_depth: int, seed: int = 0,
                max_wavefront: int = MAX_WAVEFRONT, progress: bool = True) -> Result:
    """Mitsuba's own ``path`` integrator, with the same per-pixel sums and measurements."""
    check_spp(spp)
    path = mi.load_dict({"type": "path", "max_depth": max_depth})
    sensor = scene.sensors()[0]
    width, height = film_size(scene)
    P = width * height

    def estimate(sampler, ray, pixel):
        return path.sample(scene, sampler, ray, None, True)[0], {}

    def pass_fn(s, n):
        return sample_pixels(scene, sensor, s, n, estimate)

    pass_fn(0xFFFFFFFF, PAIR)
    t0 = time.perf_counter()
    with Progress(spp * P) if progress else contextlib.nullcontext() as meter:
        sums = accumulate(pass_fn, spp, P, max_wavefront, seed, phase=0, progress=meter)
    dr.sync_thread()
    T = time.perf_counter() - t0
    return measure([sums], [spp], spp, T, (width, height), max_depth=max_depth, seed=seed,
                   integrator="path")


def versions() -> dict:
    """Versions and variant, for stats.json."""
    return {"mitsuba": mi.__version__, "drjit": dr.__version__, "variant": mi.variant()}
