"""The learners' targets (issue 8): ε_rel per sample of each learner's weights, against α = 0.5.

Per scene and seed: a reference, every learner at each M (one series of K), and the
converged ceiling (Newton at a large M). The weights are compared by eq. 2's V of the
final render alone (stats.json ``variance_render``: the learning samples left out),
beside the paper's budget with the learning samples in the image (``variance``). Every
K renders ``--image-spp`` samples, so N = K_max·M + image spp. Rows go to a JSON-lines
file as they finish (a rerun skips those already there); the table is printed at the end.

    python benchmarks/learners.py --out results/bench/learners.jsonl [--resolution 64] [--seeds 1,2]
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

import localbalance  # noqa: F401  (points Dr.Jit at a working libLLVM: before drjit loads)
import mitsuba as mi

mi.set_variant("llvm_ad_rgb")

from localbalance.learning import learners  # noqa: E402
from localbalance.method.run import Configuration, run_series  # noqa: E402
from localbalance.files.scenes import load_scene  # noqa: E402

SCENES = {"cornell-box": 2, "statue": 2, "cornell-indirect": 2, "bathroom": 3}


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
    S = SCENES[scene_name]
    scene = load_scene(f"scenes/{scene_name}/scene.xml", (args.resolution,) * 2)
    if name == "none":
        config, ks = Configuration(strategies=S, spp=args.image_spp, seed=seed), [0]
    else:
        ks = [args.ceiling_iterations] if name == "ceiling" else list(map(int, args.iterations.split(",")))
        config = Configuration(strategies=S, learning="global", iterations=max(ks), learn_spp=M,
                               spp=max(ks) * M + args.image_spp, seed=seed,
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
        v = np.array(values)
        se = v.std(axis=0, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.zeros(2)
        print(f"{scene:<17} {name:<18} {M:>5} {K:>3}  {v[:, 0].mean():6.3f} ± {se[0]:.3f}  "
              f"{v[:, 1].mean():9.3f} ± {se[1]:.3f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--scenes", default=",".join(SCENES))
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--learners", default=",".join(learners.LEARNERS))
    ap.add_argument("--learn-spp", default="32,128")
    ap.add_argument("--iterations", default="1,8,16")
    ap.add_argument("--resolution", type=int, default=64)
    ap.add_argument("--image-spp", type=int, default=2048)
    ap.add_argument("--ceiling-spp", type=int, default=1024)
    ap.add_argument("--ceiling-iterations", type=int, default=6)
    args = ap.parse_args()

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
