"""ε_rel of global learning over the reference on one scene, for a grid of budgets: the
controlled measurements behind docs/results.md's explanations (change one thing at a time).

For every resolution × N in the grid and every seed: the reference (α = 0.5, or 1/3 each)
and global learning (M, K), both with the same seed; ε_rel per sample, 1/(V·N), with eq.
2's V and with the image's, mean ± standard error over the seeds. ``--region project``
takes three-strategy Newton steps by the supplemental's Euclidean projection instead of the
minimum of the step's model over the region. Prints a JSON report.

    python benchmarks/gain.py --scene scenes/statue/scene.xml --resolution 32 64 --spp 2048 8192 \\
        [--learn-spp 128] [--iterations 8] [--strategies 2] [--seeds 1 2] [--region model]
"""

import functools
import json
import sys

import common


def main():
    p = common.parser(__doc__.splitlines()[0], resolution=32, resolutions=True)
    p.add_argument("--spp", type=int, nargs="+", default=[8192])
    p.add_argument("--learn-spp", type=int, default=128)
    p.add_argument("--iterations", type=int, default=8)
    p.add_argument("--strategies", type=int, default=2, choices=(2, 3))
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    p.add_argument("--region", choices=("model", "project"), default="model")
    args = p.parse_args()
    common.start(args)
    from localbalance.learning import newton
    from localbalance.method import run as render

    if args.region != "model":   # the supplemental's step as written, for this measurement only
        newton.newton_three = functools.partial(newton.newton_three, region=args.region)
    report = {**vars(args), "cases": []}
    for resolution in args.resolution:
        scene = common.load(args.scene, resolution, args)
        for N in args.spp:
            gains = {"eq2": [], "image": []}
            for seed in args.seeds:
                stats = {learning_mode: render.run(scene, render.Configuration(
                    strategies=args.strategies, learning=learning_mode, spp=N, max_depth=args.max_depth,
                    seed=seed, iterations=args.iterations if learning_mode != "none" else 0,
                    learn_spp=args.learn_spp if learning_mode != "none" else 0), progress=False).stats
                    for learning_mode in ("none", "global")}
                for name, key in (("eq2", "efficiency_per_sample"), ("image", "efficiency_image_per_sample")):
                    gains[name].append(stats["global"][key] / stats["none"][key])
            case = {"resolution": resolution, "spp": N,
                    **{f"epsilon_rel_per_sample_{k}": tuple(map(float, common.mean_se(v))) for k, v in gains.items()}}
            report["cases"].append(case)
            print(f"{resolution}², N = {N}: eq. 2 {case['epsilon_rel_per_sample_eq2'][0]:.3f} "
                  f"± {case['epsilon_rel_per_sample_eq2'][1]:.3f}, image "
                  f"{case['epsilon_rel_per_sample_image'][0]:.3f}", file=sys.stderr)
    json.dump(report, sys.stdout, indent=2)
    print()


if __name__ == "__main__":
    main()
