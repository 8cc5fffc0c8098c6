"""What every benchmark shares: its arguments (scene, resolution, max_depth, variant,
threads), the variant set from them before Mitsuba's types are used, scene loading (any
scene file, at the resolution asked), the configuration's scenes, and interleaved timing.

A benchmark builds its parser with ``parser``, adds its own arguments, then calls
``start(args)`` and imports what needs a variant (``localbalance.method``) after it.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from localbalance import backend, defaults
from localbalance.pipeline.settings import CONFIG, ROOT, read_config  # noqa: F401 (the benchmarks' ROOT and CONFIG)

CORNELL = "cornell-box"   # the default scene of the benchmarks that time one scene


def scene_path(name: str) -> str:
    """The scene file of a scene of the configuration (scenes/<name>/scene.xml)."""
    return str(ROOT / "scenes" / name / "scene.xml")


def configured_scenes() -> dict[str, int]:
    """{scene: strategy count of its renders in the learners' figure} of config/config.yaml,
    in its order: the scenes of the pipeline, so that a scene added there is benchmarked too."""
    config = read_config(CONFIG)
    settings = config["scene_settings"]
    return {name: settings[name]["learner_strategies"] for name in config["scenes"]}


def parser(description: str, scene: str | None = scene_path(CORNELL), resolution: int = 64,
           resolutions: bool = False) -> argparse.ArgumentParser:
    """The arguments every benchmark has: --scene (unless ``scene`` is None), --resolution
    (several with ``resolutions``), --max-depth, --variant, --threads."""
    p = argparse.ArgumentParser(description=description)
    if scene is not None:
        p.add_argument("--scene", default=scene, help="Mitsuba scene file (default %(default)s)")
    p.add_argument("--resolution", type=int, default=[resolution] if resolutions else resolution,
                   nargs="+" if resolutions else None, help="image width and height (default %(default)s)")
    p.add_argument("--max-depth", type=int, default=defaults.MAX_DEPTH, help="(default %(default)s)")
    p.add_argument("--variant", default=backend.VARIANTS[0], choices=backend.VARIANTS,
                   help="Mitsuba variant (default %(default)s)")
    p.add_argument("--threads", type=int, help="CPU threads for Dr.Jit (default: all cores)")
    return p


def start(args: argparse.Namespace) -> str:
    """Set the Mitsuba variant of ``args`` (the thread count waits for ``load``); the variant set."""
    return backend.set_variant(args.variant)


def load(path: str, resolution: int, args: argparse.Namespace | None = None):
    """The scene at resolution², as the renders load it; then the thread count of ``args``
    (after loading: Mitsuba deadlocks reading an EXR with one thread, see backend.set_threads)."""
    from localbalance.files.scenes import load_scene

    scene = load_scene(path, (resolution, resolution))
    if args is not None and args.threads is not None:
        backend.set_threads(args.threads)
    return scene


def seconds(fn: Callable[[], object]) -> tuple[float, object]:
    """Wall-clock seconds of ``fn()`` with Dr.Jit's queue drained at both ends, and its result."""
    import drjit as dr

    dr.sync_thread()
    t0 = time.perf_counter()
    out = fn()
    dr.sync_thread()
    return time.perf_counter() - t0, out


def interleaved(cases: dict[str, Callable[[int], object]], repeats: int, warm_up: bool = True) -> dict[str, list]:
    """Each case's results over ``repeats`` rounds of A B C … (``case(r)`` for round r = 1 …),
    so that the machine's load falls on all alike; round 0, unrecorded, compiles the kernels."""
    for case in cases.values() if warm_up else ():
        case(0)
    out = {name: [] for name in cases}
    for r in range(1, repeats + 1):
        for name, case in cases.items():
            out[name].append(case(r))
    return out


def median_spread(values) -> str:
    """``median [min, max]`` of some ratios or times, for a report."""
    values = list(values)
    return f"{statistics.median(values):.3f} [{min(values):.3f}, {max(values):.3f}]"


def mean_se(values) -> tuple:
    """Mean and standard error over the first axis (replicates, seeds); NaN error for one."""
    v = np.asarray(values, dtype=np.float64)
    se = v.std(axis=0, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.full(v.shape[1:], np.nan)
    return v.mean(axis=0), se
