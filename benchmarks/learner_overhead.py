"""Each learner's overhead per iteration over Newton's, as a fraction of Newton's iteration.

An iteration is a learning pass of M samples per pixel plus the learner's step; a learner
adds sums to the pass (the grid, the guides) and work to the step (the grid's minimum,
the filter). Repeats are interleaved, learner by learner, so that the machine's load
falls on all of them alike; the medians are reported.

    python benchmarks/learner_overhead.py [--scene S] [--resolution 64] [--learn-spp 128]
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import common


def main() -> None:
    ap = common.parser(__doc__.splitlines()[0])
    ap.add_argument("--learn-spp", type=int, default=128)
    ap.add_argument("--strategies", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    common.start(args)
    from localbalance.learning import learners
    from localbalance.method import run as render
    from localbalance.method.passes import accumulate

    scene = common.load(args.scene, args.resolution, args)
    config = render.Configuration(strategies=args.strategies, learning="global", iterations=1,
                                  learn_spp=args.learn_spp, spp=args.learn_spp, max_depth=args.max_depth)
    integrator = render.make_integrator(config)
    sensor = scene.sensors()[0]
    size = render.film_size(scene)
    P = size[0] * size[1]
    weights = np.tile(np.asarray(config.initial_weights, np.float32), (P, 1))

    def iteration(name, seed):
        """Seconds of the whole iteration, and of the learner's step alone."""
        learner = learners.Learner(name, args.strategies, size)
        t_pass, sums = common.seconds(lambda: accumulate(
            lambda s, n: integrator.sample_pass(scene, sensor, weights, s, n, "global", sums=learner.groups),
            args.learn_spp, P, config.max_wavefront, seed, phase=1))
        t0 = time.perf_counter()
        learner.step(weights, sums, args.learn_spp)
        t_step = time.perf_counter() - t0
        return t_pass + t_step, t_step

    names = list(learners.LEARNERS)
    times = common.interleaved({name: (lambda r, name=name: iteration(name, r)) for name in names}, args.repeats)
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
