"""One configuration, start to end: learn the weights, render, measure, write (docs/method.md §2–3).

The total budget N includes the K·M learning samples; each learning iteration is a phase
of M samples with that iteration's weights, the final render a phase of N − K·M samples
with the learned ones. Every phase is unbiased, so by default all are averaged into the
image and their variances are pooled by sample count.

With a stride S, only the lattice of the film's pixels is rendered and measured (in each
S×S block the pixel at offset (⌊S/2⌋, ⌊S/2⌋), sampled over its own film pixel), and
every output is (W/S)×(H/S): the lattice is a systematic sample of the film's pixels, one
per block, so its mean V estimates the film's.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

import drjit as dr
import mitsuba as mi
import numpy as np

from .. import defaults
from ..defaults import MAX_DEPTH, MAX_LANES, MAX_WAVEFRONT, PAIR, STRIDE
from ..files.outputs import Result
from ..files.scenes import lattice_size
from ..learning import control, learners
from ..measure import metrics
from ..vocabulary import MODES, PAPER_LEARNER, PAPER_OBJECTIVE, RAY_TYPES, STRATEGIES, Stat, reference_weights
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


def check_stride(stride: int, film: tuple[int, int] | None = None) -> None:
    """Raise ConfigError unless ``stride`` is allowed on a film of size ``film`` (defaults.check_stride)."""
    try:
        defaults.check_stride(stride, film)
    except ValueError as e:
        raise ConfigError("stride", str(e)) from None


@dataclass(frozen=True)
class Configuration:
    """What one render does; ``weights0`` in the order of vocabulary.STRATEGIES.

    ``pixel_jitter=False`` traces every camera sample through its pixel's centre (an
    aliased image whose variance is eq. 2's at the centre; for tests and experiments).
    ``stride`` S renders the lattice of every S-th film pixel each way (it must divide the
    film's width and height).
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
    stride: int = STRIDE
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
        check_stride(self.stride)
        if self.iterations < 0:
            raise ConfigError("iterations", f"must be a non-negative integer, got {self.iterations}")
        if self.learn_spp < 0 or self.learn_spp % PAIR:
            raise ConfigError("learn_spp", f"must be a non-negative even number, got {self.learn_spp}")
        if self.learning != "none" and self.iterations == 0:
            raise ConfigError("iterations", f"learning {self.learning} needs at least 1 iteration")
        if self.learning != "none" and self.learn_spp < PAIR:
            raise ConfigError("learn_spp", f"learning {self.learning} needs at least {PAIR} samples")
        try:
            defaults.check_learning_budget(self.spp, self.learn_spp, self.iterations if self.learning != "none" else 0)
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
    """(width, height) of the scene's first sensor's film."""
    w, h = scene.sensors()[0].film().crop_size()
    return int(w), int(h)


def reconstruction_filter(scene: mi.Scene) -> str:
    """The name of the film's reconstruction filter; a line on stderr unless it is a box:
    the per-pixel estimates are box-filter means whatever the film says."""
    rfilter = scene.sensors()[0].film().rfilter()
    name = rfilter.class_name()
    if not rfilter.is_box_filter():
        print(f"localbalance: warning: the film's reconstruction filter {name} is ignored: "
              "every pixel is the plain (box-filter) mean of its samples", file=sys.stderr)
    return name


def result_of(phases: list[dict], counts: list[int], N: int, T: float, size: tuple[int, int],
            strategies: tuple[str, ...] = (), weights=None, history=None, rendered: bool = True,
            rays: np.ndarray | None = None, **stats) -> Result:
    """The image, eq. 2's and the image's variances, and their V, ε, 1/(V·N) (docs/method.md §3),
    on an output of ``size`` (W, H); ``stats`` are added to the measurements (``strategies``
    as their names). ``rendered``: the last phase is a render with the final weights, whose
    own V is measured apart (the weights without the learning samples). ``rays`` (P,
    len(RAY_TYPES)): the rays the run's N samples per pixel traced, by type."""
    width, height = size
    N_image = sum(counts)
    image = sum(p["rgb"] for p in phases) / N_image
    V_eq2, V_image = metrics.variances(phases, counts)
    V, V_img = float(V_eq2.mean()), float(V_image.mean())
    V_render_map = (metrics.variances(phases[-1:], counts[-1:])[0]
                    if rendered and counts and counts[-1] >= 4 else None)
    V_render = None if V_render_map is None else float(V_render_map.mean())
    if rays is not None:
        per_type = rays.mean(axis=0) / N
        stats = {Stat.RAYS_PER_SAMPLE: float(per_type.sum()),
                 Stat.RAYS_PER_SAMPLE_BY_TYPE: dict(zip(RAY_TYPES, map(float, per_type))), **stats}
    stats = {
        Stat.V: V, Stat.V_IMAGE: V_img, Stat.V_RENDER: V_render,
        Stat.JOB_CLOCK: T, Stat.N: N, Stat.N_IMAGE: N_image,
        Stat.EFFICIENCY_JOB_CLOCK: metrics.efficiency(V, T),
        Stat.EFFICIENCY_PER_SAMPLE: metrics.efficiency(V, N),
        Stat.EFFICIENCY_IMAGE_JOB_CLOCK: metrics.efficiency(V_img, T),
        Stat.EFFICIENCY_IMAGE_PER_SAMPLE: metrics.efficiency(V_img, N),
        Stat.RESOLUTION: [width, height], Stat.SAMPLES_PER_CAMERA_RAY: PAIR,
        Stat.SAMPLES_PER_SECOND: N * V_eq2.size / T if T > 0 else None,
        Stat.MEAN_LUMINANCE: float(metrics.luminance(image).mean()),
        Stat.STANDARD_ERROR: metrics.standard_error_of_mean(
            metrics.variance_of_mean(V_eq2, V_image), N_image),
        Stat.INVALID: int(sum(p["invalid"].sum() for p in phases)),
        Stat.STRATEGIES: list(strategies), **stats,
    }
    S = len(strategies)
    return Result(image=image.reshape(height, width, 3), variance=V_eq2.reshape(height, width),
                  variance_image=V_image.reshape(height, width),
                  variance_render=None if V_render_map is None else V_render_map.reshape(height, width),
                  weights=np.zeros((height, width, 0)) if weights is None else weights.reshape(height, width, S),
                  history=np.zeros((0, height, width, 0)) if history is None
                  else np.stack(history).reshape(len(history), height, width, S),
                  strategies=strategies, stats=stats)


def lattice(scene: mi.Scene, stride: int) -> tuple[tuple[int, int], tuple[int, int], dict]:
    """The film's size, the lattice's, and the stats that describe them (ConfigError for a
    stride that does not divide the film)."""
    film = film_size(scene)
    check_stride(stride, film)
    return film, lattice_size(film, stride), {Stat.FILM_RESOLUTION: list(film), Stat.STRIDE: stride,
                                              Stat.RECONSTRUCTION_FILTER: reconstruction_filter(scene)}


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
    the learning time up to iteration K (each iteration's in T_LEARN_ITERATIONS) plus its
    own render time. ``render_spp`` renders at most that many samples per K instead
    (method.timing times the render on fewer).
    """
    ks = sorted(set(iterations))
    if config.learning == "none" and ks != [0]:
        raise ConfigError("iterations", f"must be 0 without learning, got {','.join(map(str, ks))}")
    for k in ks:
        replace(config, iterations=k).validate()
        if not config.learning_in_image and config.spp - k * config.learn_spp < 4:
            raise ConfigError("spp", "fewer than 4 samples per pixel are left for the image; keep the "
                                     "learning samples in it or raise spp above iterations x learn_spp")
    _, (width, height), lattice_stats = lattice(scene, config.stride)
    integrator = integrator or make_integrator(config)
    sensor = scene.sensors()[0]
    P = width * height
    M = config.learn_spp

    learner = learners.Learner(config.learner, config.strategies, (width, height), config.objective)
    # the control variate's coefficients: those of the learning passes so far, a = 0 before any
    learned_coefficients = control.Coefficients(config.strategies, P) if learner.spec.control_variate else None
    def passes(mode, weights, a):
        groups = learner.groups if mode != "none" else frozenset()
        return lambda seed, spp: integrator.sample_pass(scene, sensor, weights, seed, spp, mode,
                                                         jitter=config.pixel_jitter, sums=groups,
                                                         stride=config.stride, coefficients=a)

    weights = np.tile(np.asarray(config.initial_weights, np.float32), (P, 1))
    a, fallback = learned_coefficients.solve() if learned_coefficients else (None, None)

    # ----------------------- Warm-up: compile every kernel this run uses (timed apart)
    t0 = time.perf_counter()
    for mode in ({"none"} | ({config.learning} if ks[-1] else set())):
        passes(mode, weights, a)(0xFFFFFFFF, PAIR)
    time_compile = time.perf_counter() - t0

    history, learned, counts_learned = [weights], [], []
    rays_learned = np.zeros((P, len(RAY_TYPES)))
    time_learn, time_iterations, results = 0.0, [], []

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
                rays = rays_learned
                if N_render > 0:
                    phases.append(accumulate(passes("none", weights, a), N_render, P, config.max_wavefront,
                                             config.seed, phase=0, progress=meter))
                    counts.append(N_render)
                    rays = rays + phases[-1]["rays_by_type"]
                dr.sync_thread()
                time_render = time.perf_counter() - t0
                results.append(result_of(
                    phases, counts, config.spp, time_learn + time_render, (width, height),
                    STRATEGIES[config.strategies], weights, history, N_render > 0, rays,
                    **{Stat.M: M, Stat.K: k, Stat.LEARNING: config.learning, Stat.SEED: config.seed,
                       Stat.ALPHA0: float(config.initial_weights[1]), Stat.LEARNER: config.learner,
                       Stat.OBJECTIVE: config.objective, Stat.T_LEARN: time_learn,
                       Stat.T_LEARN_ITERATIONS: list(time_iterations),
                       Stat.T_RENDER: time_render, Stat.T_COMPILE: time_compile, **lattice_stats},
                    **{Stat.CONTROL_VARIATE_FALLBACK: None if fallback is None else int(fallback.sum())},
                    learning_in_image=config.learning_in_image,
                    weights0=list(map(float, config.initial_weights)),
                    max_depth=config.max_depth, pixel_jitter=config.pixel_jitter))
            if k == ks[-1]:
                break
            # ----------------------- Learning iteration k + 1: M samples, one learner step
            t0 = time.perf_counter()
            sums = accumulate(passes(config.learning, weights, a), M, P, config.max_wavefront,
                              config.seed, phase=1 + k, progress=meter)
            weights = learner.step(weights, sums, M)
            if learned_coefficients is not None:
                learned_coefficients.add(sums)
                a, fallback = learned_coefficients.solve()
            dr.sync_thread()
            time_iterations.append(time.perf_counter() - t0)
            time_learn += time_iterations[-1]
            history.append(weights)
            learned.append(sums)
            counts_learned.append(M)
            rays_learned = rays_learned + sums["rays_by_type"]
    return results


def groundtruth(scene: mi.Scene, spp: int, max_depth: int, seed: int = 0,
                max_wavefront: int = MAX_WAVEFRONT, progress: bool = True, stride: int = STRIDE,
                max_lanes: int = MAX_LANES) -> Result:
    """Mitsuba's own ``path`` integrator through the project's (lattice) camera, with the
    same per-pixel sums and measurements (no ray counts: ``path`` traces its own)."""
    check_spp(spp)
    _, (width, height), lattice_stats = lattice(scene, stride)
    path = mi.load_dict({"type": "path", "max_depth": max_depth})
    sensor = scene.sensors()[0]
    P = width * height

    def estimate(sampler, ray, pixel, hit):
        return path.sample(scene, sampler, ray, None, True)[0], {}, {}

    def pass_fn(s, n):
        return sample_pixels(scene, sensor, s, n, estimate, {}, stride=stride, max_lanes=max_lanes,
                             primary_hits=False)

    pass_fn(0xFFFFFFFF, PAIR)
    t0 = time.perf_counter()
    with Progress(spp * P) if progress else contextlib.nullcontext() as meter:
        sums = accumulate(pass_fn, spp, P, max_wavefront, seed, phase=0, progress=meter)
    dr.sync_thread()
    T = time.perf_counter() - t0
    return result_of([sums], [spp], spp, T, (width, height), max_depth=max_depth, seed=seed,
                     integrator="path", **lattice_stats)


def versions() -> dict:
    """Versions and variant, for stats.json."""
    return {Stat.MITSUBA: mi.__version__, Stat.DRJIT: dr.__version__, Stat.VARIANT: mi.variant()}
