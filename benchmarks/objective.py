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

import argparse

import numpy as np

import localbalance  # noqa: F401  (points Dr.Jit at a working libLLVM: before drjit loads)
import mitsuba as mi

mi.set_variant("llvm_ad_rgb")

from localbalance.vocabulary import OBJECTIVES  # noqa: E402
from localbalance.method.run import Configuration, run  # noqa: E402
from localbalance.files.scenes import load_scene  # noqa: E402


def efficiencies(stats: dict) -> tuple[float, float]:
    """(1/(V_render·t_render per sample), 1/(V·T/N)) of one render."""
    N_render = stats["spp"] - (stats["iterations"] * stats["learn_spp"] if stats["learning"] != "none" else 0)
    per_sample = stats["time_render_s"] / N_render
    return (1.0 / (stats["variance_render"] * per_sample),
            1.0 / (stats["variance"] * stats["time_s"] / stats["spp"]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/cornell-indirect/scene.xml")
    ap.add_argument("--resolution", type=int, default=64)
    ap.add_argument("--strategies", type=int, default=2)
    ap.add_argument("--learner", default="grid-reuse-pooled")
    ap.add_argument("--learn-spp", type=int, default=128)
    ap.add_argument("--iterations", type=int, default=8)
    ap.add_argument("--image-spp", type=int, default=2048)
    ap.add_argument("--repeats", type=int, default=4)
    args = ap.parse_args()

    scene = load_scene(args.scene, (args.resolution,) * 2)
    N = args.iterations * args.learn_spp + args.image_spp
    ratios = {objective: [] for objective in OBJECTIVES}
    alpha = {}
    for seed in range(1, args.repeats + 1):
        reference = efficiencies(run(scene, Configuration(strategies=args.strategies, spp=args.image_spp,
                                                          seed=seed), progress=False).stats)
        for objective in OBJECTIVES:
            config = Configuration(strategies=args.strategies, learning="global", iterations=args.iterations,
                                   learn_spp=args.learn_spp, spp=N, seed=seed, learner=args.learner,
                                   objective=objective)
            result = run(scene, config, progress=False)
            ratios[objective].append(np.array(efficiencies(result.stats)) / np.array(reference))
            alpha.setdefault(objective, []).append(float(result.weights[..., 1].mean()))
        print(f"seed {seed}:", {k: np.round(v[-1], 3).tolist() for k, v in ratios.items()}, flush=True)

    print(f"{args.scene} {args.resolution}², {args.learner}, M = {args.learn_spp}, K = {args.iterations}, "
          f"{args.image_spp} image samples, {args.repeats} repeats; timed ε_rel, mean ± standard error")
    print(f"{'objective':<12} {'weights alone':>16} {'whole run':>16} {'mean α':>8}")
    for objective, values in ratios.items():
        v = np.array(values)
        se = v.std(axis=0, ddof=1) / np.sqrt(len(v))
        print(f"{objective:<12} {v[:, 0].mean():8.3f} ± {se[0]:.3f} {v[:, 1].mean():8.3f} ± {se[1]:.3f} "
              f"{np.mean(alpha[objective]):8.3f}")
    gain = np.array(ratios["efficiency"]) / np.array(ratios["variance"])
    se = gain.std(axis=0, ddof=1) / np.sqrt(len(gain))
    print(f"efficiency / variance: weights alone {gain[:, 0].mean():.3f} ± {se[0]:.3f}, "
          f"whole run {gain[:, 1].mean():.3f} ± {se[1]:.3f} (paired by seed)")


if __name__ == "__main__":
    main()
