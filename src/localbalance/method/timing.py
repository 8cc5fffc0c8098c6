"""The clock as ratios: render configurations re-timed against their scene's reference,
side by side in one process (issue 13, "The clock").

The paper's ε = 1/(V·T) has T the whole run's time, learning included. A job's own wall
clock carries whatever else the machine did meanwhile; here every configuration of a set
of render folders is run again in one process, interleaved over R rounds, and each round
gives one ratio T / T_ref against the reference's T of the same round:

- a warm-up round first, untimed, compiles every kernel (compilation is not part of T);
- the rounds alternate their order (A B C …, then … C B A), so that a drift of the
  machine's speed within a round falls alike on every configuration;
- folders that are K's of one learning series (one configuration but K) share one
  learning run per round, as their renders did: T(K) is the time of the first K
  iterations plus K's render (``run_series``);
- the render phase may be timed on fewer samples than it had (``render_spp``): its time
  is scaled by its sample count, N − K·M over the samples timed, which
  benchmarks/timing_subsample.py shows keeps the ratio of the whole run;
- a folder's ``time_ratio`` is the median of its rounds' ratios, ``time_ratio_se`` that
  median's standard error 1.2533·σ/√R (σ the rounds' standard deviation: the median's
  for normally distributed ratios).
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace

from .. import defaults
from ..files.outputs import STATS, Render
from ..vocabulary import STRATEGIES, Stat, Timed

MEDIAN_SE = math.sqrt(math.pi / 2)   # SE(median) = 1.2533·σ/√R for normal data
STANDARD_ERROR = f"{MEDIAN_SE:.4f}·σ/√R, σ the standard deviation of the rounds' ratios"
ORDER = "a warm-up round, then R rounds alternating A B C … and … C B A"

# stats.json keys a render folder's configuration is read from
CONFIGURATION = (Stat.SCENE, Stat.FILM_RESOLUTION, Stat.STRIDE, Stat.N, Stat.MAX_DEPTH, Stat.STRATEGIES, Stat.LEARNING,
                 Stat.M, Stat.K, Stat.WEIGHTS0, Stat.SEED, Stat.LEARNER, Stat.OBJECTIVE,
                 Stat.LEARNING_IN_IMAGE, Stat.PIXEL_JITTER, Stat.VARIANT)
# ... and those every folder must share with the reference
SHARED = (Stat.SCENE, Stat.FILM_RESOLUTION, Stat.STRIDE, Stat.N, Stat.MAX_DEPTH, Stat.VARIANT)


class TimingError(ValueError):
    """Bad input: the message names the folder or option and what is allowed."""


# ----------------------------------------------------------------- the folders


def read_stats(folder: str) -> dict:
    """The stats of a render folder of `localbalance render`, with every CONFIGURATION key."""
    if not os.path.isfile(os.path.join(folder, STATS)):
        raise TimingError(f"{folder}: not a render folder (no {STATS})")
    try:
        stats = Render(folder).stats
    except ValueError as e:   # json.JSONDecodeError
        raise TimingError(f"{folder}: {STATS} is not JSON ({e})") from None
    if stats.get(Stat.INTEGRATOR) == "path":
        raise TimingError(f"{folder}: a ground truth of Mitsuba's path; only folders of `localbalance render` are timed")
    missing = [key for key in CONFIGURATION if key not in stats]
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
class Series:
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


def group(stats: dict[str, dict]) -> list[Series]:
    """The runs to time: folders of one configuration but K share one (first-seen order)."""
    series: dict[object, dict[int, list[str]]] = {}
    for folder, s in stats.items():
        config = configuration(s)
        series.setdefault(replace(config, iterations=0), {}).setdefault(config.iterations, []).append(folder)
    return [Series(replace(config, iterations=max(ks)), {k: tuple(f) for k, f in ks.items()})
            for config, ks in series.items()]


# ----------------------------------------------------------------- the clock


def whole_run_seconds(stats: dict, config, render_spp_timed: int) -> float:
    """T of the whole run from one timed at ``render_spp_timed`` render samples: the
    learning's time plus the render's, scaled to N − K·M samples."""
    N_render = config.spp - config.learn_budget
    render = stats[Stat.T_RENDER] * N_render / render_spp_timed if N_render else 0.0
    return stats[Stat.T_LEARN] + render


def render_spp_timed(config, render_spp: int | None) -> int:
    """Render samples per pixel a run of ``config`` times: N − K·M, at most ``render_spp``."""
    N_render = config.spp - config.learn_budget
    return N_render if render_spp is None else min(N_render, render_spp)


def time_series(scene, series: Series, render_spp: int | None, integrator) -> dict[int, float]:
    """One round of one run: the whole-run T of every K (seconds)."""
    from .run import run_series

    results = run_series(scene, series.config, series.ks, progress=False, integrator=integrator,
                         render_spp=render_spp)
    out = {}
    for k, result in zip(series.ks, results):
        config = replace(series.config, iterations=k)
        out[k] = whole_run_seconds(result.stats, config, render_spp_timed(config, render_spp))
    return out


def median_and_error(values: Sequence[float]) -> tuple[float, float]:
    """The median of the rounds' values and its standard error (STANDARD_ERROR)."""
    return statistics.median(values), MEDIAN_SE * statistics.stdev(values) / math.sqrt(len(values))


def machine() -> dict:
    """What the clock ran on."""
    return {"machine": platform.machine(), "processor": platform.processor() or platform.platform(),
            "cores": os.cpu_count(), "python": platform.python_version()}


def clock(scene, runs: Sequence[tuple[Series, int | None]], rounds: int, log=sys.stderr):
    """Time every (series, render_spp) run over ``rounds`` rounds after an untimed warm-up
    round, in alternating order: per run, K -> its whole-run T of every round, and the
    run's wall time of every round."""
    from .run import make_integrator

    integrators = [make_integrator(series.config) for series, _ in runs]
    seconds = [{k: [] for k in series.ks} for series, _ in runs]
    wall = [[] for _ in runs]
    for r in range(rounds + 1):   # round 0 compiles: not kept
        t0 = time.perf_counter()
        for i in (range(len(runs)) if r % 2 else reversed(range(len(runs)))):
            t1 = time.perf_counter()
            times = time_series(scene, runs[i][0], runs[i][1], integrators[i])
            if r:
                wall[i].append(time.perf_counter() - t1)
                for k, T in times.items():
                    seconds[i][k].append(T)
        print(f"round {r}/{rounds}{' (warm-up)' if r == 0 else ''}: {time.perf_counter() - t0:.1f} s",
              file=log, flush=True)
    return seconds, wall


def prepare(reference: str, folders: Sequence[str], rounds: int, render_spp: int | None,
            threads: int | None = None):
    """Check the input, set the folders' variant and ``threads``, load the scene: (the
    folders' stats, the runs to time, the scene, the variant). TimingError on bad input."""
    from .. import backend
    from ..files.scenes import SceneLoadError, load_scene

    if rounds < 2:
        raise TimingError(f"--rounds: must be at least 2 (a standard error needs two rounds), got {rounds}")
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


def time_folders(reference: str, folders: Sequence[str], rounds: int,
                 render_spp: int | None = defaults.TIMING_RENDER_SPP, threads: int | None = None,
                 log=sys.stderr) -> dict:
    """Time every folder's configuration against the reference's, over ``rounds`` rounds:
    the JSON report (vocabulary.Timed). Sets the folders' Mitsuba variant and ``threads``."""
    stats, plan, scene, variant = prepare(reference, folders, rounds, render_spp, threads)
    import drjit as dr

    load, start = os.getloadavg(), time.perf_counter()
    seconds, wall = clock(scene, [(series, render_spp) for series in plan], rounds, log)
    stage = time.perf_counter() - start
    T_ref = seconds[next(i for i, s in enumerate(plan) if reference in s.folders.get(0, ()))][0]
    report = {}
    for i, series in enumerate(plan):
        for k, names in series.folders.items():
            T = seconds[i][k]
            ratios = [t / t_ref for t, t_ref in zip(T, T_ref)]
            ratio, se = median_and_error(ratios)
            entry = {Timed.RATIO: ratio, Timed.RATIO_SE: se, Timed.SECONDS: statistics.median(T),
                     Timed.ROUND_RATIOS: ratios, Timed.ROUND_SECONDS: T, Timed.WALL: statistics.median(wall[i]),
                     Timed.RENDER_SPP_TIMED: render_spp_timed(replace(series.config, iterations=k), render_spp)}
            for name in names:
                report[name] = entry
    return {Timed.REFERENCE: reference, Timed.ROUNDS: rounds, Timed.RENDER_SPP: render_spp,
            Timed.STANDARD_ERROR: STANDARD_ERROR, Timed.ORDER: ORDER,
            "variant": variant, "threads": dr.thread_count(), **machine(),
            "load_average_before": list(load), "load_average_after": list(os.getloadavg()),
            "stage_seconds": stage, Timed.FOLDERS: {f: report[f] for f in stats}}
