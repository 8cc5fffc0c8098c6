"""Timed ε_rel of ``--objective efficiency`` against ``--objective variance``, side by side.

Per repeat (a seed): the reference (α = 0.5) and one learner under each objective, in
turn, so that the machine's load falls on all alike. Two timed efficiencies:

- the weights alone: 1 / (V_render · t), V_render eq. 2's V of the final render and t
  its time per sample (the learning samples left out);
- the whole run's: 1 / (V · T/N), V of the image (learning in it) and T/N the run's time
  per sample, learning included (per sample, as the reference has fewer samples).

Both relative to the reference of the same seed; mean ± standard error over the repeats.

    python benchmarks/objective.py [--scene scenes/cornell-indirect/scene.xml] [--repeats 4]
"""

from __future__ import annotations

import numpy as np

import common
from localbalance.vocabulary import OBJECTIVES


def efficiencies(stats: dict) -> tuple[float, float]:
    """(1/(V_render·t_render per sample), 1/(V·T/N)) of one render."""
    N_render = stats["spp"] - (stats["iterations"] * stats["learn_spp"] if stats["learning"] != "none" else 0)
    per_sample = stats["time_render_s"] / N_render
    return (1.0 / (stats["variance_render"] * per_sample),
            1.0 / (stats["variance"] * stats["time_s"] / stats["spp"]))


def main() -> None:
    ap = common.parser(__doc__.splitlines()[0], scene=common.scene_path("cornell-indirect"))
    ap.add_argument("--strategies", type=int, default=2)
    ap.add_argument("--learner", default="grid-reuse-pooled")
    ap.add_argument("--learn-spp", type=int, default=128)
    ap.add_argument("--iterations", type=int, default=8)
    ap.add_argument("--image-spp", type=int, default=2048)
    ap.add_argument("--repeats", type=int, default=4)
    args = ap.parse_args()
    common.start(args)
    from localbalance.method.run import Configuration, run

    scene = common.load(args.scene, args.resolution, args)
    N = args.iterations * args.learn_spp + args.image_spp

    def learned(objective):
        return lambda seed: run(scene, Configuration(
            strategies=args.strategies, learning="global", iterations=args.iterations, learn_spp=args.learn_spp,
            spp=N, seed=seed, learner=args.learner, objective=objective, max_depth=args.max_depth), progress=False)

    def reference(seed):
        return run(scene, Configuration(strategies=args.strategies, spp=args.image_spp, seed=seed,
                                        max_depth=args.max_depth), progress=False)

    # a run's T leaves the kernels' compilation out: no warm-up round
    runs = common.interleaved({"reference": reference, **{o: learned(o) for o in OBJECTIVES}}, args.repeats,
                              warm_up=False)
    ratios = {o: [np.array(efficiencies(r.stats)) / np.array(efficiencies(ref.stats))
                  for r, ref in zip(runs[o], runs["reference"])] for o in OBJECTIVES}
    alpha = {o: [float(r.weights[..., 1].mean()) for r in runs[o]] for o in OBJECTIVES}

    print(f"{args.scene} {args.resolution}², {args.learner}, M = {args.learn_spp}, K = {args.iterations}, "
          f"{args.image_spp} image samples, {args.repeats} repeats; timed ε_rel, mean ± standard error")
    print(f"{'objective':<12} {'weights alone':>16} {'whole run':>16} {'mean α':>8}")
    for objective, values in ratios.items():
        mean, se = common.mean_se(values)
        print(f"{objective:<12} {mean[0]:8.3f} ± {se[0]:.3f} {mean[1]:8.3f} ± {se[1]:.3f} "
              f"{np.mean(alpha[objective]):8.3f}")
    mean, se = common.mean_se(np.array(ratios["efficiency"]) / np.array(ratios["variance"]))
    print(f"efficiency / variance: weights alone {mean[0]:.3f} ± {se[0]:.3f}, "
          f"whole run {mean[1]:.3f} ± {se[1]:.3f} (paired by seed)")


if __name__ == "__main__":
    main()
