"""The learners' targets: ε_rel per sample of each learner's weights, against α = 0.5.

Per scene and seed: a reference, every learner at each M (one series of K), and the
converged ceiling (Newton at a large M). The weights are compared by eq. 2's V of the
final render alone (stats.json ``variance_render``: the learning samples left out),
beside the paper's budget with the learning samples in the image (``variance``). Every
K renders ``--image-spp`` samples, so N = K_max·M + image spp. Rows go to a JSON-lines
file as they finish (a rerun skips those already there); the table is printed at the end.

    python benchmarks/learners.py --out results/bench/learners.jsonl [--resolution 64] [--seeds 1,2]
"""

from __future__ import annotations

import json
import os

import common


def rows(args):
    """Every (scene, seed, learner, M) to run: the reference as M = 0, the ceiling as 'ceiling'."""
    for scene in args.scenes.split(","):
        for seed in map(int, args.seeds.split(",")):
            yield scene, seed, "none", 0
            yield scene, seed, "ceiling", args.ceiling_spp
            for name in args.learners.split(","):
                for M in map(int, args.learn_spp.split(",")):
                    yield scene, seed, name, M


def run_one(scene_name, seed, name, M, args):
    from localbalance.method.run import Configuration, run_series

    S = common.configured_scenes()[scene_name]
    scene = common.load(common.scene_path(scene_name), args.resolution, args)
    if name == "none":
        config, ks = Configuration(strategies=S, spp=args.image_spp, seed=seed, max_depth=args.max_depth), [0]
    else:
        ks = [args.ceiling_iterations] if name == "ceiling" else list(map(int, args.iterations.split(",")))
        config = Configuration(strategies=S, learning="global", iterations=max(ks), learn_spp=M,
                               spp=max(ks) * M + args.image_spp, seed=seed, max_depth=args.max_depth,
                               learner="newton" if name == "ceiling" else name)
    results = run_series(scene, config, ks, progress=False)
    return [{"scene": scene_name, "seed": seed, "learner": name, "M": M, "K": r.stats["iterations"],
             "variance": r.stats["variance"], "variance_render": r.stats["variance_render"],
             "time_s": r.stats["time_s"]} for r in results]


def table(records):
    """ε_rel per sample, mean ± standard error over the seeds, learned weights (learning in the image)."""
    ref = {(r["scene"], r["seed"]): r["variance"] for r in records if r["learner"] == "none"}
    groups = {}
    for r in records:
        if r["learner"] != "none":
            key = (r["scene"], r["learner"], r["M"], r["K"])
            base = ref[r["scene"], r["seed"]]
            groups.setdefault(key, []).append((base / r["variance_render"], base / r["variance"]))
    print(f"{'scene':<17} {'learner':<18} {'M':>5} {'K':>3}  {'weights':>14}  {'learning in image':>17}")
    for (scene, name, M, K), values in sorted(groups.items()):
        mean, se = common.mean_se(values)
        print(f"{scene:<17} {name:<18} {M:>5} {K:>3}  {mean[0]:6.3f} ± {se[0]:.3f}  "
              f"{mean[1]:9.3f} ± {se[1]:.3f}")


def main() -> None:
    from localbalance.learning import learners

    ap = common.parser(__doc__.splitlines()[0], scene=None)
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenes", default=",".join(common.configured_scenes()),
                    help="scenes of config/config.yaml, comma-separated (default: all of them)")
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--learners", default=",".join(learners.LEARNERS))
    ap.add_argument("--learn-spp", default="32,128")
    ap.add_argument("--iterations", default="1,8,16")
    ap.add_argument("--image-spp", type=int, default=2048)
    ap.add_argument("--ceiling-spp", type=int, default=1024)
    ap.add_argument("--ceiling-iterations", type=int, default=6)
    args = ap.parse_args()
    unknown = sorted(set(args.scenes.split(",")) - set(common.configured_scenes()))
    if unknown:
        ap.error(f"--scenes: {', '.join(unknown)} not in config/config.yaml; allowed: "
                 f"{', '.join(common.configured_scenes())}")
    common.start(args)

    records = []
    if os.path.exists(args.out):
        with open(args.out) as f:
            records = [json.loads(line) for line in f]
    done = {(r["scene"], r["seed"], r["learner"], r["M"]) for r in records}
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    for key in rows(args):
        if key in done:
            continue
        new = run_one(*key, args)
        with open(args.out, "a") as f:
            f.writelines(json.dumps(r) + "\n" for r in new)
        records += new
        print(*key, [f"{r['variance_render']:.4g}" for r in new], flush=True)
    table(records)


if __name__ == "__main__":
    main()
