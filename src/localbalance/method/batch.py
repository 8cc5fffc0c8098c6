"""Several series of one scene in one process (``localbalance batch``).

Each series is what ``localbalance render`` would run (a Configuration, its K list and its
film); the batch loads the scene once per film size and keeps one integrator per strategy
count and depth, so that the scene load, the imports and the compiled kernels are paid
once. Every series keeps its own seeds, so its results are those of a separate run, bit
for bit (only the clocks differ).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..files.outputs import Result
from .run import ConfigError, Configuration, make_integrator, run_series


class SeriesError(ValueError):
    """A series' configuration error, with the index of the series in the batch."""

    def __init__(self, index: int, error: ConfigError):
        super().__init__(f"series {index + 1}: {error}")
        self.index, self.error = index, error


@dataclass(frozen=True)
class Series:
    """One series of a batch: its configuration, the K it renders and its film size
    (W, H), None for the scene file's own."""

    config: Configuration
    iterations: tuple[int, ...]
    size: tuple[int, int] | None = None


def run_batch(load: Callable[[tuple[int, int] | None], object], series: Sequence[Series],
              progress: bool = True, loaded: Callable[[], None] | None = None) -> list[list[Result]]:
    """The results of every series, in order (per series, one Result per K); SeriesError
    for a configuration that run_series refuses.

    ``load(size)`` loads the scene at a film size (once per size, every size before the
    first series); ``loaded`` runs after the loads (the CLI sets the thread count there:
    Mitsuba deadlocks loading an EXR on one thread, see backend.set_threads).
    """
    scenes = {size: load(size) for size in dict.fromkeys(s.size for s in series)}
    if loaded is not None:
        loaded()
    integrators: dict = {}
    out = []
    for i, s in enumerate(series):
        key = (s.config.strategies, s.config.max_depth)   # what make_integrator reads
        if key not in integrators:
            integrators[key] = make_integrator(s.config)
        try:
            out.append(run_series(scenes[s.size], s.config, s.iterations, progress, integrators[key]))
        except ConfigError as e:
            raise SeriesError(i, e) from None
    return out
