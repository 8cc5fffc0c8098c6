"""The clock as ratios: render configurations re-timed against their scene's reference,
side by side in one process.

The paper's ε = 1/(V·T) has T the whole run's time, learning included. A job's own wall
clock carries whatever else the machine did meanwhile; here every configuration of a set
of render folders is run again in one process, interleaved over R rounds, and each round
gives one ratio T / T_ref against the reference's T of the same round:

- a warm-up round first, untimed, compiles every kernel (compilation is not part of T):
  every run at its first K, whose learning and render passes are those of the rest;
- the rounds alternate their order (A B C …, then … C B A), so that a drift of the
  machine's speed within a round falls alike on every configuration;
- folders that are K's of one learning series (one configuration but K) share one
  learning run per round, as their renders did: T(K) is the time of the first K
  iterations plus K's render (``run_series``);
- the render phase may be timed on fewer samples than it had (``render_spp``): a render
  pass costs a fixed time (tracing the kernel, launching it, the sums' transfers) plus a
  time per sample, both solved from that render and one pass of MIN_SPP samples of the same
  kernel, and the render of N − K·M samples is as many passes as it had and N − K·M
  samples' time (``Clocked.seconds``; benchmarks/timing_subsample.py measures that the
  ratio stays that of the whole run);
- a folder's ``time_ratio`` is the median of its rounds' ratios, ``time_ratio_se`` that
  median's standard error 1.2533·σ/√R (σ the rounds' standard deviation: the median's
  for normally distributed ratios);
- with a ``target_se`` and ``max_rounds``, the rounds go on after the first R, two at a
  time (one of each order), until every folder's ratio has a standard error of at most
  ``target_se`` of the ratio, or ``max_rounds`` were run: a quiet machine stops at R, a
  noisy one measures longer (the report's ``rounds`` are those run).
"""

from __future__ import annotations

import itertools
import math
import os
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

from .. import defaults
from ..defaults import MIN_SPP, check_max_rounds
from ..files.outputs import STATS, RenderFolder
from ..host import machine
from ..vocabulary import Stat, Timed

MEDIAN_SE = math.sqrt(math.pi / 2)   # SE(median) = 1.2533·σ/√R for normal data
SE_DEFINITION = f"{MEDIAN_SE:.4f}·σ/√R, σ the standard deviation of the rounds' ratios"
ORDER = "a warm-up round (every run at its first K), then R rounds alternating A B C … and … C B A"

# stats.json keys a render folder's configuration is read from
CONFIGURATION_STATS = (Stat.SCENE, Stat.FILM_RESOLUTION, Stat.STRIDE, Stat.N, Stat.MAX_DEPTH, Stat.STRATEGIES, Stat.LEARNING,
                 Stat.M, Stat.K, Stat.WEIGHTS0, Stat.SEED, Stat.LEARNER, Stat.OBJECTIVE,
                 Stat.LEARNING_IN_IMAGE, Stat.PIXEL_JITTER, Stat.VARIANT)
# ... and those every folder must share with the reference
SHARED = (Stat.SCENE, Stat.FILM_RESOLUTION, Stat.STRIDE, Stat.N, Stat.MAX_DEPTH, Stat.VARIANT)


class TimingError(ValueError):
    """Bad input: the message names the folder or option and what is allowed."""


# ----------------------------------------------------------------- the folders


def read_stats(folder: str) -> dict:
    """The stats of a render folder of `localbalance render`, with every CONFIGURATION_STATS key."""
    if not os.path.isfile(os.path.join(folder, STATS)):
        raise TimingError(f"{folder}: not a render folder (no {STATS})")
    try:
        stats = RenderFolder(folder).stats
    except ValueError as e:   # json.JSONDecodeError
        raise TimingError(f"{folder}: {STATS} is not JSON ({e})") from None
    if stats.get(Stat.INTEGRATOR) == "path":
        raise TimingError(f"{folder}: a ground truth of Mitsuba's path; only folders of "
                          "`localbalance render` are timed")
    missing = [key for key in CONFIGURATION_STATS if key not in stats]
    if missing:
        raise TimingError(f"{folder}: {STATS} lacks {', '.join(missing)} (not a folder of `localbalance render`)")
    return stats


def configuration(stats: dict):
    """The Configuration that rendered a folder (its stats)."""
    from .run import Configuration

    return Configuration(strategies=len(stats[Stat.STRATEGIES]), learning=stats[Stat.LEARNING],
                         iterations=int(stats[Stat.K]), learn_spp=int(stats[Stat.M]),
                         weights0=tuple(stats[Stat.WEIGHTS0]), spp=int(stats[Stat.N]),
                         max_depth=int(stats[Stat.MAX_DEPTH]), seed=int(stats[Stat.SEED]),
                         learning_in_image=bool(stats[Stat.LEARNING_IN_IMAGE]),
                         pixel_jitter=bool(stats[Stat.PIXEL_JITTER]), learner=stats[Stat.LEARNER],
                         objective=stats[Stat.OBJECTIVE], stride=int(stats[Stat.STRIDE]))


@dataclass(frozen=True)
class TimedRun:
    """One run to time per round: a configuration (its K the largest) and, per K, its folders."""

    config: object                          # method.run.Configuration
    folders: dict[int, tuple[str, ...]]     # K -> the folders of that K

    @property
    def ks(self) -> list[int]:
        return sorted(self.folders)


def check_folders(reference: str, folders: Sequence[str]) -> dict[str, dict]:
    """Every folder's stats (the reference first, each folder once); TimingError unless the
    reference has fixed weights and every folder shares its scene, film, N, depth and variant."""
    stats = {reference: read_stats(reference)}
    for folder in folders:
        if folder not in stats:
            stats[folder] = read_stats(folder)
    ref = stats[reference]
    if ref[Stat.LEARNING] != "none":
        raise TimingError(f"{reference}: the reference must have fixed weights (learning none), "
                          f"got learning {ref[Stat.LEARNING]}")
    for folder, s in stats.items():
        for key in SHARED:
            if s[key] != ref[key]:
                raise TimingError(f"{folder}: {key} {s[key]!r} differs from the reference's {ref[key]!r} "
                                  f"({reference}); the folders must share its {'/'.join(SHARED)}")
    return stats


def group(stats: dict[str, dict]) -> list[TimedRun]:
    """The runs to time: folders of one configuration but K share one (first-seen order)."""
    series: dict[object, dict[int, list[str]]] = {}
    for folder, s in stats.items():
        config = configuration(s)
        series.setdefault(replace(config, iterations=0), {}).setdefault(config.iterations, []).append(folder)
    return [TimedRun(replace(config, iterations=max(ks)), {k: tuple(f) for k, f in ks.items()})
            for config, ks in series.items()]


# ----------------------------------------------------------------- the clock


@dataclass(frozen=True)
class Clocked:
    """What one round measured of one K: the learning's time, the render's of ``rendered``
    of its ``full`` = N − K·M samples per pixel, and a render pass of MIN_SPP samples of the
    same kernel (``pass_time``); with the passes each render takes."""

    learn: float
    render: float
    rendered: int
    full: int
    pass_time: float
    passes_rendered: int
    passes_full: int

    @property
    def reduced(self) -> bool:
        return self.rendered < self.full

    @property
    def per_sample(self) -> float:
        """The render's time per sample per pixel: the two renders' difference over their samples'."""
        return ((self.render - self.passes_rendered * self.pass_time)
                / (self.rendered - self.passes_rendered * MIN_SPP))

    def seconds(self, per_pass: float) -> float:
        """The whole run's T, a render pass costing ``per_pass`` and then a time per sample:
        the learning, and the render of ``full`` samples, as many passes and samples, from
        the one of ``rendered`` (no time per sample where it was not longer than its passes)."""
        if not self.reduced:
            return self.learn + self.render
        per_sample = max(self.render - self.passes_rendered * per_pass, 0.0) / self.rendered
        return self.learn + self.passes_full * per_pass + self.full * per_sample


def fixed_cost_per_pass(measured: Sequence[Clocked]) -> float:
    """A render pass's fixed cost (tracing, launching, the sums' transfers), from reduced
    renders of one kernel: the median pass of MIN_SPP samples, less those samples' time
    at the median time per sample (medians over every round and run: each alone is noisy)."""
    reduced = [c for c in measured if c.reduced]
    if not reduced:
        return 0.0
    per_sample = statistics.median(c.per_sample for c in reduced)
    return statistics.median(c.pass_time for c in reduced) - MIN_SPP * per_sample


def render_spp_timed(config, render_spp: int | None) -> int:
    """Render samples per pixel a run of ``config`` times: N − K·M, at most ``render_spp``."""
    N_render = config.spp - config.learn_budget
    return N_render if render_spp is None else min(N_render, render_spp)


def render_kernel(config) -> tuple:
    """What a render pass's kernel depends on: configurations alike in it share its fixed cost."""
    return config.strategies, config.max_depth, config.pixel_jitter


def fixed_costs(configs: Sequence, measured: Sequence[dict[int, list[Clocked]]]) -> list[float]:
    """Per run (its configuration, what ``clock`` measured of it), its render kernel's fixed
    cost per pass, pooled over the runs of that kernel."""
    kernels = [render_kernel(config) for config in configs]
    pooled: dict[tuple, list[Clocked]] = {}
    for key, runs in zip(kernels, measured):
        pooled.setdefault(key, []).extend(c for clocked in runs.values() for c in clocked)
    cost = {key: fixed_cost_per_pass(clocked) for key, clocked in pooled.items()}
    return [cost[key] for key in kernels]


def time_series(scene, series: TimedRun, render_spp: int | None, integrator) -> dict[int, Clocked]:
    """One round of one run: what was measured of every K."""
    from .passes import pass_sizes
    from .run import run_series

    results = run_series(scene, series.config, series.ks, progress=False, integrator=integrator,
                         render_spp=render_spp)
    pass_time = 0.0
    if render_spp is not None:   # one pass of MIN_SPP samples of the same render kernel
        fixed = replace(series.config, learning="none", iterations=0, learn_spp=0)
        pass_time = run_series(scene, fixed, [0], progress=False, integrator=integrator,
                               render_spp=MIN_SPP)[0].stats[Stat.T_RENDER]
    out = {}
    for k, result in zip(series.ks, results):
        config = replace(series.config, iterations=k)
        pixels = math.prod(result.stats[Stat.RESOLUTION])
        full, rendered = config.spp - config.learn_budget, render_spp_timed(config, render_spp)
        out[k] = Clocked(result.stats[Stat.T_LEARN], result.stats[Stat.T_RENDER], rendered, full, pass_time,
                         *(len(pass_sizes(n, pixels, config.max_wavefront)) for n in (rendered, full)))
    return out


def median_and_error(values: Sequence[float]) -> tuple[float, float]:
    """The median of the rounds' values and its standard error (SE_DEFINITION)."""
    return statistics.median(values), MEDIAN_SE * statistics.stdev(values) / math.sqrt(len(values))


def clock(scene, runs: Sequence[tuple[TimedRun, int | None]], rounds: int, log=sys.stderr,
          enough=None, max_rounds: int | None = None):
    """Time every (series, render_spp) run over ``rounds`` rounds after an untimed warm-up
    round (each at its first K: the same kernels), in alternating order, and then two
    rounds at a time up to ``max_rounds`` until ``enough(measured)``: per run, K -> what
    every round measured (Clocked), and the run's wall time of every round."""
    from .run import make_integrator

    integrators = [make_integrator(series.config) for series, _ in runs]
    measured = [{k: [] for k in series.ks} for series, _ in runs]
    wall = [[] for _ in runs]
    warm_up = [(TimedRun(replace(s.config, iterations=s.ks[0]), {s.ks[0]: s.folders[s.ks[0]]}), n) for s, n in runs]
    last = max_rounds or rounds
    for r in itertools.count():   # round 0 compiles (each run at its first K): not kept
        t0 = time.perf_counter()
        for i in (range(len(runs)) if r % 2 else reversed(range(len(runs)))):
            t1 = time.perf_counter()
            times = time_series(scene, *(runs if r else warm_up)[i], integrators[i])
            if r:
                wall[i].append(time.perf_counter() - t1)
                for k, clocked in times.items():
                    measured[i][k].append(clocked)
        print(f"round {r}/{rounds if r <= rounds else last}{' (warm-up)' if r == 0 else ''}: "
              f"{time.perf_counter() - t0:.1f} s", file=log, flush=True)
        if r >= last or r >= rounds and (r - rounds) % 2 == 0 and (enough is None or enough(measured)):
            return measured, wall


def check_rounds(rounds: int, max_rounds: int | None = None, target_se: float | None = None) -> None:
    """TimingError unless R ≥ 2 and, where the rounds go on to a target, both the target
    (a positive relative standard error) and max_rounds ≥ R are given."""
    if rounds < 2:
        raise TimingError(f"--rounds: must be at least 2 (a standard error needs two rounds), got {rounds}")
    if (max_rounds is None) != (target_se is None):
        raise TimingError("--max-rounds and --target-se: give both (rounds go on to a target) or neither")
    if max_rounds is not None:
        try:
            check_max_rounds(max_rounds, rounds)
        except ValueError as e:
            raise TimingError(f"--max-rounds: {e}") from None
    if target_se is not None and not target_se > 0:
        raise TimingError(f"--target-se: must be a positive relative standard error, got {target_se:g}")


def prepare(reference: str, folders: Sequence[str], rounds: int, render_spp: int | None,
            threads: int | None = None, max_rounds: int | None = None, target_se: float | None = None):
    """Check the input, set the folders' variant and ``threads``, load the scene: (the
    folders' stats, the runs to time, the scene, the variant). TimingError on bad input."""
    from .. import backend
    from ..files.scenes import SceneLoadError, load_scene

    check_rounds(rounds, max_rounds, target_se)
    if render_spp is not None:
        try:
            defaults.check_spp(render_spp)
        except ValueError as e:
            raise TimingError(f"--render-spp: {e}") from None
    stats = check_folders(reference, folders)
    ref = stats[reference]
    try:
        variant = backend.set_variant(ref[Stat.VARIANT])
    except backend.BackendError as e:
        raise TimingError(f"{reference}: variant {ref[Stat.VARIANT]}: {e}") from None
    from .run import ConfigError   # needs the variant

    plan = group(stats)
    for series in plan:
        try:
            series.config.validate()
        except ConfigError as e:
            raise TimingError(f"{series.folders[series.ks[-1]][0]}: {e}") from None
    try:
        scene = load_scene(ref[Stat.SCENE], tuple(ref[Stat.FILM_RESOLUTION]))
    except SceneLoadError as e:
        raise TimingError(f"{reference}: {e}") from None
    if threads is not None:   # after loading: see backend.set_threads
        backend.set_threads(threads)
    return stats, plan, scene, variant


def ratios(plan: Sequence[TimedRun], measured, reference: str) -> tuple[list[float], dict[tuple[int, int], tuple]]:
    """Each run's fixed cost per pass, and per (run, K) the rounds' whole-run T and their
    ratios to the reference's T of the same round."""
    per_pass = fixed_costs([series.config for series in plan], measured)
    ref_index = next(i for i, s in enumerate(plan) if reference in s.folders.get(0, ()))
    T_ref = [clocked.seconds(per_pass[ref_index]) for clocked in measured[ref_index][0]]
    out = {}
    for i, series in enumerate(plan):
        for k in series.ks:
            T = [clocked.seconds(per_pass[i]) for clocked in measured[i][k]]
            out[i, k] = T, [t / t_ref for t, t_ref in zip(T, T_ref)]
    return per_pass, out


def time_folders(reference: str, folders: Sequence[str], rounds: int,
                 render_spp: int | None = defaults.TIMING_RENDER_SPP, threads: int | None = None,
                 log=sys.stderr, max_rounds: int | None = None, target_se: float | None = None) -> dict:
    """Time every folder's configuration against the reference's, over ``rounds`` rounds
    (and on to ``max_rounds`` until every ratio's SE is at most ``target_se`` of it): the
    JSON report (vocabulary.Timed). Sets the folders' Mitsuba variant and ``threads``."""
    stats, plan, scene, variant = prepare(reference, folders, rounds, render_spp, threads, max_rounds, target_se)
    import drjit as dr

    def enough(measured) -> bool:
        """Whether every time ratio's standard error is at most target_se of the ratio."""
        errors = (median_and_error(values) for _, values in ratios(plan, measured, reference)[1].values())
        return all(error <= target_se * ratio for ratio, error in errors)

    load, start = os.getloadavg(), time.perf_counter()
    measured, wall = clock(scene, [(series, render_spp) for series in plan], rounds, log,
                           enough if target_se else None, max_rounds)
    stage = time.perf_counter() - start
    per_pass, timed = ratios(plan, measured, reference)
    report = {}
    for (i, k), (T, values) in timed.items():
        ratio, se = median_and_error(values)
        entry = {Timed.RATIO: ratio, Timed.RATIO_SE: se, Timed.SECONDS: statistics.median(T),
                 Timed.ROUND_RATIOS: values, Timed.ROUND_SECONDS: T, Timed.WALL: statistics.median(wall[i]),
                 Timed.PER_PASS: per_pass[i],
                 Timed.RENDER_SPP_TIMED: render_spp_timed(replace(plan[i].config, iterations=k), render_spp)}
        for name in plan[i].folders[k]:
            report[name] = entry
    return {Timed.REFERENCE: reference, Timed.ROUNDS: len(wall[0]), Timed.MIN_ROUNDS: rounds,
            Timed.MAX_ROUNDS: max_rounds or rounds, Timed.TARGET_SE: target_se, Timed.RENDER_SPP: render_spp,
            Timed.STANDARD_ERROR: SE_DEFINITION, Timed.ORDER: ORDER,
            "variant": variant, "threads": dr.thread_count(), "machine": machine(),
            "load_average_before": list(load), "load_average_after": list(os.getloadavg()),
            "stage_seconds": stage, Timed.FOLDERS: {f: report[f] for f in stats}}
