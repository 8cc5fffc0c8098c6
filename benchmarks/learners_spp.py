"""Does the learners' figure (Fig. 15) need the budget's N? Its panel (a) shows ε_rel per
sample of each learner's weights alone, V_ref / V of the final render: the learned
weights do not depend on N (every learning iteration keeps its own seed), only the
samples that measure their V do. This renders the figure's learners at two N, side by
side on the same seeds, and prints ε_rel of the weights alone at each, mean ± standard
error over the seeds, and the per-seed differences.

    python benchmarks/learners_spp.py [--scene scenes/statue/scene.xml] [--spp 4096 8192]
        [--seeds 1 2 3] [--learn-spp 128] [--resolution 512 --stride 16]
"""

from __future__ import annotations

import math
import os
import statistics
import sys

import numpy as np

import common

LEARNERS = ("newton", "grid", "grid-reuse", "grid-reuse-pooled", "adam")


def main(argv=None) -> int:
    p = common.parser(__doc__.splitlines()[0], scene=common.scene_path("statue"), resolution=512)
    p.add_argument("--spp", type=int, nargs=2, default=[4096, 8192], help="the two N compared")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--learn-spp", type=int, default=128)
    p.add_argument("--iterations", type=int, nargs="+", default=[1, 8, 16])
    p.add_argument("--strategies", type=int, default=2)
    p.add_argument("--stride", type=int, default=16)
    args = p.parse_args(argv)

    from localbalance import backend

    common.start(args)
    from localbalance.files.scenes import load_scene
    from localbalance.method.batch import Series, run_batch
    from localbalance.method.run import Configuration
    from localbalance.vocabulary import Stat

    size = (args.resolution, args.resolution)

    def loaded():
        if args.threads:
            backend.set_threads(args.threads)

    V_render, V_ref = {}, {}   # (learner, K, N, seed) -> V of the final render; (N, seed) -> V
    for seed in args.seeds:
        series = [Series(Configuration(strategies=args.strategies, spp=N, max_depth=args.max_depth, seed=seed,
                                       stride=args.stride), (0,), size) for N in args.spp]
        series += [Series(Configuration(strategies=args.strategies, learning="global", learner=learner,
                                        iterations=max(args.iterations), learn_spp=args.learn_spp, spp=N,
                                        max_depth=args.max_depth, seed=seed, stride=args.stride),
                          tuple(args.iterations), size) for N in args.spp for learner in LEARNERS]
        results = run_batch(lambda s: load_scene(args.scene, s), series, progress=False, loaded=loaded)
        for s, rs in zip(series, results):
            if s.config.learning == "none":
                V_ref[s.config.spp, seed] = rs[0].stats[Stat.V]
                continue
            for K, r in zip(s.iterations, rs):
                V_render[s.config.learner, K, s.config.spp, seed] = r.stats[Stat.V_RENDER]
        print(f"seed {seed} done", file=sys.stderr, flush=True)

    def mean_se(values):
        se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else math.nan
        return statistics.fmean(values), se

    a, b = args.spp
    print(f"scene {os.path.basename(os.path.dirname(args.scene))}, M = {args.learn_spp}, "
          f"{args.resolution // args.stride}^2 lattice of a {args.resolution}^2 film, seeds {args.seeds}")
    print(f"ε_rel of the weights alone (%), mean ± se over the seeds; the difference N={a} − N={b}, paired")
    print(f"{'learner':<18} {'K':>3} {'N = ' + str(a):>14} {'N = ' + str(b):>14} {'difference':>14}")
    for learner in LEARNERS:
        for K in args.iterations:
            eps = {N: [V_ref[N, s] / V_render[learner, K, N, s] for s in args.seeds] for N in args.spp}
            (ma, sa), (mb, sb) = mean_se(eps[a]), mean_se(eps[b])
            md, sd = mean_se(list(np.subtract(eps[a], eps[b])))
            print(f"{learner:<18} {K:>3} {100 * ma:>8.1f} ± {100 * sa:<4.1f} {100 * mb:>8.1f} ± {100 * sb:<4.1f}"
                  f" {100 * md:>+8.1f} ± {100 * sd:<4.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
