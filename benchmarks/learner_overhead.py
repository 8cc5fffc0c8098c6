"""Each learner's overhead per iteration over Newton's, as a fraction of Newton's iteration.

An iteration is a learning pass of M samples per pixel plus the learner's step; a learner
adds sums to the pass (the grid, the guides) and work to the step (the grid's minimum,
the filter). Repeats are interleaved, learner by learner, so that the machine's load
falls on all of them alike; the medians are reported.

    python benchmarks/learner_overhead.py [--scene S] [--resolution 64] [--learn-spp 128]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import localbalance  # noqa: F401  (points Dr.Jit at a working libLLVM: before drjit loads)
import drjit as dr
import mitsuba as mi

mi.set_variant("llvm_ad_rgb")

from localbalance.learning import learners
from localbalance.method import run as render  # noqa: E402
from localbalance.method.passes import accumulate  # noqa: E402
from localbalance.files.scenes import load_scene  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/cornell-box/scene.xml")
    ap.add_argument("--resolution", type=int, default=64)
    ap.add_argument("--learn-spp", type=int, default=128)
    ap.add_argument("--strategies", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()

    scene = load_scene(args.scene, (args.resolution,) * 2)
    config = render.Configuration(strategies=args.strategies, learning="global", iterations=1,
                                  learn_spp=args.learn_spp, spp=args.learn_spp)
    integrator = render.make_integrator(config)
    sensor = scene.sensors()[0]
    size = render.film_size(scene)
    P = size[0] * size[1]
    weights = np.tile(np.asarray(config.initial_weights, np.float32), (P, 1))

    def iteration(name, seed):
        """Seconds of the whole iteration, and of the learner's step alone."""
        learner = learners.Learner(name, args.strategies, size)
        t0 = time.perf_counter()
        sums = accumulate(lambda s, n: integrator.sample_pass(scene, sensor, weights, s, n, "global",
                                                              sums=learner.groups),
                          args.learn_spp, P, config.max_wavefront, seed, phase=1)
        dr.sync_thread()
        t1 = time.perf_counter()
        learner.step(weights, sums, args.learn_spp)
        t2 = time.perf_counter()
        return t2 - t0, t2 - t1

    names = list(learners.LEARNERS)
    for name in names:   # compile every kernel
        iteration(name, 0)
    times = {name: [] for name in names}
    for r in range(args.repeats):
        for name in names:
            times[name].append(iteration(name, 1 + r))
    base = statistics.median(t for t, _ in times["newton"])
    print(f"{args.scene} {size[0]}x{size[1]}, M = {args.learn_spp}, {args.strategies} strategies, "
          f"{args.repeats} interleaved repeats; Newton's iteration {1e3 * base:.1f} ms (median). "
          f"Overhead: the median over repeats of the iteration over Newton's of the same repeat; the "
          f"step alone over Newton's iteration")
    print(f"{'learner':<20} {'iteration ms':>12} {'overhead':>9} {'step ms':>8} {'step':>7}")
    for name in names:
        t = statistics.median(t for t, _ in times[name])
        paired = statistics.median(a / b for (a, _), (b, _) in zip(times[name], times["newton"]))
        step = statistics.median(s for _, s in times[name])
        print(f"{name:<20} {1e3 * t:12.1f} {100 * (paired - 1):8.1f}% {1e3 * step:8.2f} {100 * step / base:6.2f}%")


if __name__ == "__main__":
    main()
